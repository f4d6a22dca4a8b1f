//! The joint (drive) terms beyond the rigid links: armature inertia and friction, as in the
//! Robotics Toolbox's `rne` (`Link.Jm G²`, `Link.B`, `Link.Tc`) and Pinocchio
//! (`model.armature` in CRBA, RNEA and ABA):
//!
//! ```text
//! tau = M(q) qdd + C(q, qd) qd + G(q) + Ia qdd + F(qd),    F_j = b_j qd_j + fc_j sign(qd_j)
//! ```
//!
//! with `Ia = diag(armature)` (kg m² or kg), `b` viscous (N m s/rad or N s/m) and `fc`
//! Coulomb friction (N m or N), read from the robot file ([`rpr_dh::Joint::armature`],
//! [`rpr_dh::Joint::friction`]); `sign(0) = 0`. The Coulomb term is discontinuous at
//! `qd = 0` and has no stiction: a joint at rest feels none of it, and an integrator stepping
//! across `qd = 0` sees a jump of `2 fc` (fixed steps chatter there, adaptive ones shrink).
//!
//! Which function includes which term:
//!
//! | function | rigid part | `Ia qdd` | `F(qd)` |
//! |---|---|---|---|
//! | [`crate::rnea`], [`crate::batch`], [`crate::RprClosedForm::tau`] | `M qdd + C qd + G` | yes | yes |
//! | [`crate::crba`], [`crate::RprClosedForm::mass_matrix`] | `M` | `+ Ia` on the diagonal | — |
//! | [`crate::nonlinear_effects`] (`RNEA(q, qd, 0)`) | `C qd + G` | — | yes |
//! | [`crate::velocity_terms`] (`V`), [`crate::coriolis_matrix`] (`C`) | `C qd`, `C` | — (constant) | no |
//! | [`crate::gravity`] (`G`) | `G` | — | no |
//! | [`joint_friction`] | — | — | `F(qd)` only |
//! | [`crate::forward_dynamics`], [`crate::simulate`] | `(M + Ia)⁻¹ (tau − C qd − G − F)` | yes | yes |
//! | [`crate::energy`] | `½ qdᵀ M qd + U` | `+ ½ qdᵀ Ia qd` | dissipates: `dE/dt = tau·qd − F·qd` |
//! | [`crate::regressor()`] | `Y π` | column `Ia` | columns `fv`, `fc` (with [`crate::RegressorOptions`]) |
//!
//! So `rnea = crba · qdd + velocity_terms + gravity + joint_friction` for every robot. A robot
//! whose joints have none of these terms (every robot file without `armature` or `friction`)
//! costs nothing extra: [`crate::DynData`] records at construction whether any joint has
//! armature or friction, and the hot paths skip the terms on that flag.

use rpr_dh::{Friction, Robot, check_len};

use crate::regressor::{
    JointTerm, LINK_PARAMETERS, RegressorOptions, set_standard_parameters, standard_parameters,
};
use crate::{DynData, DynError};

/// The drive terms of one robot, precomputed in its [`DynData`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Drives {
    /// `(armature, friction)` per joint.
    pub joints: Vec<(f64, Friction)>,
    /// Some joint has armature.
    pub armature: bool,
    /// Some joint has friction.
    pub friction: bool,
    /// Either (the one flag the hot paths test for a robot without any).
    pub any: bool,
}

impl Drives {
    pub fn of(robot: &Robot) -> Drives {
        let joints: Vec<(f64, Friction)> = robot.joints().iter().map(|j| (j.armature, j.friction)).collect();
        let armature = joints.iter().any(|(a, _)| *a != 0.0);
        let friction = joints.iter().any(|(_, f)| !f.is_zero());
        Drives { joints, armature, friction, any: armature || friction }
    }

    /// `tau += F(qd)` (lengths equal).
    #[inline(always)]
    pub fn add_friction(&self, qd: &[f64], tau: &mut [f64]) {
        for ((t, (_, f)), &v) in tau.iter_mut().zip(&self.joints).zip(qd) {
            *t += f.torque(v);
        }
    }

    /// `tau += Ia qdd` (lengths equal).
    #[inline(always)]
    pub fn add_armature(&self, qdd: &[f64], tau: &mut [f64]) {
        for ((t, (ia, _)), &a) in tau.iter_mut().zip(&self.joints).zip(qdd) {
            *t += ia * a;
        }
    }

    /// `M += Ia` on the diagonal of the column-major `n × n` matrix `m`.
    #[inline(always)]
    pub fn add_armature_diagonal(&self, m: &mut [f64]) {
        let n = self.joints.len();
        for (j, (ia, _)) in self.joints.iter().enumerate() {
            m[j + j * n] += ia;
        }
    }
}

/// The joint friction `F(qd) = b qd + fc sign(qd)` (N m or N per joint, `sign(0) = 0`) into
/// the `DynData` (see the [module docs](self) for the functions that include it). Allocates
/// nothing.
///
/// ```
/// use rpr_dyn::{DynData, joint_friction};
/// let robot = rpr_dh::Robot::from_toml_str(
///     "[[joint]]\nkind = \"revolute\"\nfriction = { viscous = 0.5, coulomb = 2.0 }\n[joint.link]\nmass = 1\ncom = [1, 0, 0]\n",
/// ).unwrap();
/// let mut ws = DynData::new(&robot);
/// assert_eq!(joint_friction(&robot, &mut ws, &[3.0]).unwrap(), &[0.5 * 3.0 + 2.0]);
/// assert_eq!(joint_friction(&robot, &mut ws, &[0.0]).unwrap(), &[0.0]);
/// ```
pub fn joint_friction<'w>(robot: &Robot, ws: &'w mut DynData, qd: &[f64]) -> Result<&'w [f64], DynError> {
    ws.check(robot)?;
    check_len("qd", robot.dof(), qd.len())?;
    ws.tau.fill(0.0);
    ws.drives.add_friction(qd, &mut ws.tau);
    Ok(&ws.tau)
}

/// The full parameter vector of `robot` for a regressor with the joint terms `opts`: the
/// `10 n` standard link parameters ([`standard_parameters`]), then the robot's viscous,
/// Coulomb and armature coefficients for the enabled terms (blocks of `n`, in the
/// regressor's column order), so that `Y(q, qd, qdd) · parameters(robot, ALL) = rnea`.
pub fn parameters(robot: &Robot, opts: RegressorOptions) -> Vec<f64> {
    let mut pi = standard_parameters(robot);
    pi.reserve(opts.columns(robot.dof()) - pi.len());
    for term in opts.terms() {
        pi.extend(robot.joints().iter().map(|j| term_value(j, term)));
    }
    pi
}

/// Joint `j`'s coefficient of `term`.
pub fn term_value(j: &rpr_dh::Joint, term: JointTerm) -> f64 {
    match term {
        JointTerm::Viscous => j.friction.viscous,
        JointTerm::Coulomb => j.friction.coulomb,
        JointTerm::Armature => j.armature,
    }
}

/// A copy of `robot` with the parameters `pi` (`opts.columns(n)` entries, the order of
/// [`parameters`]): the links from the first `10 n` ([`set_standard_parameters`]), the
/// enabled joint terms from the rest; joint terms not in `opts` keep the robot's values. The
/// copy is validated as a robot file is (a negative friction or armature is an error naming
/// the parameter and joint).
pub fn set_parameters(robot: &Robot, opts: RegressorOptions, pi: &[f64]) -> Result<Robot, DynError> {
    let n = robot.dof();
    check_len("parameters (n (10 + joint terms))", opts.columns(n), pi.len())?;
    let linked = set_standard_parameters(robot, &pi[..LINK_PARAMETERS * n])?;
    let mut joints = linked.joints().to_vec();
    for (block, term) in opts.terms().enumerate() {
        for (j, joint) in joints.iter_mut().enumerate() {
            let v = pi[n * (LINK_PARAMETERS + block) + j];
            if !(v.is_finite() && v >= 0.0) {
                return Err(DynError::InvalidParameter {
                    name: format!("{}{} (joint {:?})", term.prefix(), j + 1, joint.name),
                    value: v,
                    rule: "friction and armature must be finite and >= 0",
                });
            }
            match term {
                JointTerm::Viscous => joint.friction.viscous = v,
                JointTerm::Coulomb => joint.friction.coulomb = v,
                JointTerm::Armature => joint.armature = v,
            }
        }
    }
    Ok(linked.with_joints(joints)?)
}
