//! Mechanical energy and power.
//!
//! * kinetic `T = ½ qdᵀ (M(q) + Ia) qd`, J: the bodies'
//!   `Σ_i ½ (m_i v_i·v_i + 2 v_i·(w_i × h_i) + w_i·I_i w_i)`, summed over their velocities
//!   (an O(n) outward pass; no mass matrix), and the rotors' `Σ_j ½ Ia_j qd_j²` of the
//!   joints' armature;
//! * potential `U = −Σ_i m_i g·p_com_i`, J, with `g` = [`Robot::gravity`] and the COM in
//!   the base frame (zero at the base origin);
//! * total `E = T + U`, conserved when `tau = 0` and the joints have no friction;
//! * power `P = tau·qd`, W, and `dE/dt = P − F(qd)·qd` with the joint friction `F`
//!   ([`crate::drive`]), which only dissipates (`F·qd >= 0`).

use nalgebra::Vector3;
use rpr_dh::{Robot, check_len};

use crate::DynError;
use crate::data::{DynData, cross, place, place_world};

/// Kinetic, potential and total energy, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energy {
    /// `½ qdᵀ M qd`, J.
    pub kinetic: f64,
    /// `−Σ m_i g·p_com_i`, J.
    pub potential: f64,
    /// `kinetic + potential`, J.
    pub total: f64,
}

/// Kinetic energy `½ qdᵀ (M(q) + Ia) qd`, J (armature included). Allocates nothing.
pub fn kinetic_energy(robot: &Robot, ws: &mut DynData, q: &[f64], qd: &[f64]) -> Result<f64, DynError> {
    ws.check(robot)?;
    check_len("q", robot.dof(), q.len())?;
    check_len("qd", robot.dof(), qd.len())?;
    place(ws, q);
    Ok(kinetic_placed(ws, qd))
}

fn kinetic_placed(ws: &DynData, qd: &[f64]) -> f64 {
    let mut w = Vector3::zeros();
    let mut v = Vector3::zeros();
    let mut t = 0.0;
    for ((b, node), &qdi) in ws.bodies.iter().zip(&ws.nodes).zip(qd) {
        let vo = v + cross(&w, &node.p);
        w = b.rot_t(node, &w);
        v = b.rot_t(node, &vo);
        if b.revolute {
            w.z += qdi;
        } else {
            v.z += qdi;
        }
        t += 0.5 * (b.mass * v.norm_squared() + w.dot(&(b.io * w))) + v.dot(&cross(&w, &b.h));
    }
    if ws.drives.armature {
        t += ws.drives.joints.iter().zip(qd).map(|((ia, _), v)| 0.5 * ia * v * v).sum::<f64>();
    }
    t
}

/// Potential energy `U = −Σ m_i g·p_com_i`, J. Allocates nothing.
pub fn potential_energy(robot: &Robot, ws: &mut DynData, q: &[f64]) -> Result<f64, DynError> {
    ws.check(robot)?;
    check_len("q", robot.dof(), q.len())?;
    place(ws, q);
    place_world(ws);
    Ok(potential_world(robot, ws))
}

/// `U` with positions in the world frame: the base frame's part plus the base offset's.
fn potential_world(robot: &Robot, ws: &DynData) -> f64 {
    let chain = robot.motion_chain();
    let mass: f64 = ws.bodies.iter().map(|b| b.mass).sum();
    potential_placed(ws, &chain.gravity) - mass * robot.gravity().dot(&chain.base.translation.vector)
}

fn potential_placed(ws: &DynData, g: &Vector3<f64>) -> f64 {
    // Σ m p_com = Σ (m p_origin + R h)
    let mut first_moment = Vector3::zeros();
    for (b, node) in ws.bodies.iter().zip(&ws.nodes) {
        first_moment += node.pw * b.mass + node.rw * b.h;
    }
    -g.dot(&first_moment)
}

/// Kinetic, potential and total energy at `(q, qd)`. Allocates nothing.
///
/// ```
/// use rpr_dyn::{DynData, energy};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = DynData::new(&robot);
/// // At rest at q = 0 the COMs are at y = 0, 0 and 0: U = 0.
/// let e = energy(&robot, &mut ws, &[0.0, 0.0, 0.0], &[0.0; 3]).unwrap();
/// assert!(e.total.abs() < 1e-12);
/// // theta1 = pi/2 lifts the COMs to y = 0.4, 0.8 and 0.8 + 0.4 (d2 = 0).
/// let e = energy(&robot, &mut ws, &[std::f64::consts::FRAC_PI_2, 0.0, 0.0], &[0.0; 3]).unwrap();
/// assert!((e.potential - 9.81 * (0.4 + 0.8 + 1.2)).abs() < 1e-12);
/// ```
pub fn energy(robot: &Robot, ws: &mut DynData, q: &[f64], qd: &[f64]) -> Result<Energy, DynError> {
    ws.check(robot)?;
    check_len("q", robot.dof(), q.len())?;
    check_len("qd", robot.dof(), qd.len())?;
    place(ws, q);
    place_world(ws);
    let kinetic = kinetic_placed(ws, qd);
    let potential = potential_world(robot, ws);
    Ok(Energy { kinetic, potential, total: kinetic + potential })
}

/// Mechanical power delivered by the joints, `tau·qd`, W.
pub fn power(tau: &[f64], qd: &[f64]) -> Result<f64, DynError> {
    check_len("qd", tau.len(), qd.len())?;
    Ok(tau.iter().zip(qd).map(|(t, v)| t * v).sum())
}
