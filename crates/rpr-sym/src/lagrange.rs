//! The equations of motion by Lagrange's method, fully expanded and canonical:
//!
//! ```text
//! M(q)   = Σ_i m_i Jv_iᵀ Jv_i + Jw_iᵀ I_i Jw_i          (Jv_i at the COM, Jw_i in frame i)
//! C_kj   = Σ_i Γ_kji qd_i,  Γ_kji = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k)   (Christoffel)
//! G_j    = −Σ_i m_i gᵀ Jv_i,j                            (g: the gravity acceleration)
//! V      = C qd,   tau = M qdd + V + G + F
//! ```
//!
//! with the joints' drive terms as rpr-dyn includes them (`rpr_dyn::drive`): the armature
//! on M's diagonal, `M = M_rigid + diag(Ia)` (as `crba`; it is constant, so C is the rigid
//! bodies' Christoffel matrix, as `coriolis_matrix`), and the friction
//! `F_j = fv_j qd_j + fc_j sign(qd_j)` in tau only (V and G are the rigid bodies', as
//! `velocity_terms` and `gravity`). A joint without them contributes exact zeros.
//!
//! Jacobian columns in the world frame: revolute `Jv = z_j × (p − o_j)`, `Jw = z_j`;
//! prismatic `Jv = z_j`, `Jw = 0`, with `z_j` and `o_j` the axis and origin of joint j.
//! Every entry is a polynomial in `c_i, s_i` (revolute), `q_i` (prismatic), rates,
//! accelerations and the parameters, with `s_i² → 1 − c_i²`, so a zero entry is an exact
//! zero and θ-independence (M never depends on q1) is exact.

use rpr_dh::JointKind;

use crate::coef::Coef;
use crate::model::{PVec, SymRobot, SymTransform, cross, dot, motion, vsub};
use crate::poly::{Poly, Var};

/// Forward kinematics: every frame, axis and the tool, in the world frame.
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// `T(world, frame i)`, i = 1..n.
    pub frames: Vec<SymTransform>,
    /// Joint i's axis `z_i` (world frame).
    pub axes: Vec<PVec>,
    /// A point on joint i's axis (world frame).
    pub origins: Vec<PVec>,
    /// `T(world, tool)`.
    pub tool: SymTransform,
}

/// The equations of motion, expanded.
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// The mass matrix (symmetric; both halves filled), with the joints' armature on the
    /// diagonal.
    pub m: Vec<Vec<Poly>>,
    /// The Coriolis matrix of the Christoffel symbols.
    pub c: Vec<Vec<Poly>>,
    /// The velocity terms `C qd`.
    pub v: Vec<Poly>,
    /// The gravity torques.
    pub g: Vec<Poly>,
    /// The joint friction `F_j = fv_j qd_j + fc_j sign(qd_j)` (zero without friction).
    pub f: Vec<Poly>,
    /// `M qdd + V + G + F`.
    pub tau: Vec<Poly>,
}

/// The forward kinematics of the model.
pub fn kinematics(robot: &SymRobot) -> Kinematics {
    let mut t = robot.base.clone();
    let n = robot.dof();
    let (mut frames, mut axes, mut origins) =
        (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for (i, j) in robot.joints.iter().enumerate() {
        let w = t.mul(&j.pre);
        axes.push(w.column(2));
        origins.push(w.p.clone());
        t = w.mul(&motion(j.kind, i as u32)).mul(&j.post);
        frames.push(t.clone());
    }
    let tool = t.mul(&robot.tool);
    Kinematics { frames, axes, origins, tool }
}

/// The geometric Jacobian (6 × n, rows vx vy vz wx wy wz, world frame) of point `p`
/// moving with link `link` (0-based).
pub fn jacobian_at(robot: &SymRobot, kin: &Kinematics, link: usize, p: &PVec) -> Vec<[Poly; 6]> {
    (0..robot.dof())
        .map(|j| {
            if j > link {
                return std::array::from_fn(|_| Poly::zero());
            }
            let z = &kin.axes[j];
            let (v, w) = match robot.joints[j].kind {
                JointKind::Revolute => (cross(z, &vsub(p, &kin.origins[j])), z.clone()),
                JointKind::Prismatic => (z.clone(), [Poly::zero(), Poly::zero(), Poly::zero()]),
            };
            [v[0].clone(), v[1].clone(), v[2].clone(), w[0].clone(), w[1].clone(), w[2].clone()]
        })
        .collect()
}

/// The geometric Jacobian of the tool point, columns per joint.
pub fn tool_jacobian(robot: &SymRobot, kin: &Kinematics) -> Vec<[Poly; 6]> {
    jacobian_at(robot, kin, robot.dof() - 1, &kin.tool.p)
}

/// M, C, V, G and tau.
pub fn dynamics(robot: &SymRobot, kin: &Kinematics) -> Dynamics {
    let n = robot.dof();
    let mut m = vec![vec![Poly::zero(); n]; n];
    let mut g = vec![Poly::zero(); n];
    for (i, link) in robot.joints.iter().enumerate() {
        let frame = &kin.frames[i];
        let has_inertia = link.inertia.iter().flatten().any(|e| !e.is_zero());
        if link.mass.is_zero() && !has_inertia {
            continue;
        }
        let pc = frame.apply(&link.com);
        let jac = jacobian_at(robot, kin, i, &pc);
        let jv: Vec<PVec> = jac.iter().map(|c| [c[0].clone(), c[1].clone(), c[2].clone()]).collect();
        // angular velocity columns in frame i
        let jw: Vec<PVec> =
            jac.iter().map(|c| frame.rotate_back(&[c[3].clone(), c[4].clone(), c[5].clone()])).collect();
        let iw: Vec<PVec> = jw.iter().map(|w| std::array::from_fn(|r| dot(&link.inertia[r], w))).collect();
        for a in 0..=i {
            for b in a..=i {
                let mut e = link.mass.mul(&dot(&jv[a], &jv[b]));
                if has_inertia {
                    e.add_assign(&dot(&jw[a], &iw[b]));
                }
                m[a][b].add_assign(&e);
            }
            g[a].add_assign(&link.mass.mul(&dot(&robot.gravity, &jv[a])).neg());
        }
    }
    for a in 0..n {
        for b in 0..a {
            m[a][b] = m[b][a].clone();
        }
        m[a][a].add_assign(&robot.joints[a].armature);
    }
    // dM/dq_i
    let dm: Vec<Vec<Vec<Poly>>> = (0..n)
        .map(|i| (0..n).map(|a| (0..n).map(|b| m[a][b].diff_q(i as u32)).collect()).collect())
        .collect();
    let half = Coef::rat(1, 2);
    let mut c = vec![vec![Poly::zero(); n]; n];
    for k in 0..n {
        for j in 0..n {
            let mut s = Poly::zero();
            for i in 0..n {
                let mut gamma = dm[i][k][j].add(&dm[j][k][i]);
                gamma = gamma.sub(&dm[k][i][j]);
                if !gamma.is_zero() {
                    s.add_assign(&gamma.scale(half).mul(&Poly::var(Var::Vel(i as u32))));
                }
            }
            c[k][j] = s;
        }
    }
    let v: Vec<Poly> = (0..n)
        .map(|k| {
            let mut s = Poly::zero();
            for j in 0..n {
                s.add_assign(&c[k][j].mul(&Poly::var(Var::Vel(j as u32))));
            }
            s
        })
        .collect();
    let f: Vec<Poly> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let mut s = j.viscous.mul(&Poly::var(Var::Vel(k as u32)));
            s.add_assign(&j.coulomb.mul(&Poly::var(Var::Sign(k as u32))));
            s
        })
        .collect();
    let tau = (0..n)
        .map(|k| {
            let mut s = v[k].add(&g[k]);
            s.add_assign(&f[k]);
            for j in 0..n {
                s.add_assign(&m[k][j].mul(&Poly::var(Var::Acc(j as u32))));
            }
            s
        })
        .collect();
    Dynamics { m, c, v, g, f, tau }
}
