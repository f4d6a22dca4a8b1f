//! Inverse dynamics by the recursive Newton–Euler algorithm (RNEA), and its special cases:
//! the generalized gravity `G(q)`, the velocity terms `V(q, qd) = C(q, qd) qd` and the
//! nonlinear effects `RNEA(q, qd, 0) = V + G + F(qd)`. The joints' armature `Ia qdd` and
//! friction `F(qd)` are added to the rigid-body recursion's torques (see [`crate::drive`]
//! for which function includes which); `G` and `V` are the rigid bodies' alone.
//!
//! Each body is handled in its motion frame `J_i` (joint axis = z; see
//! [`DynData`]). Outward pass, for body i with parent quantities in `J_{i-1}`
//! (Craig, *Introduction to Robotics*, §6.5; Featherstone, *Rigid Body Dynamics
//! Algorithms*, §5.3), with `R`, `p` the rotation and origin of `J_i` in `J_{i-1}`:
//!
//! ```text
//! a'   = a_{i-1} + wd_{i-1} × p + w_{i-1} × (w_{i-1} × p)          origin acceleration, m/s^2
//! revolute:  w_i  = Rᵀ w_{i-1} + qd_i z
//!            wd_i = Rᵀ wd_{i-1} + (Rᵀ w_{i-1}) × qd_i z + qdd_i z
//!            a_i  = Rᵀ a'
//! prismatic: w_i  = Rᵀ w_{i-1},  wd_i = Rᵀ wd_{i-1}
//!            a_i  = Rᵀ a' + 2 w_i × qd_i z + qdd_i z
//! f_i = m a_i + wd_i × h + w_i × (w_i × h)                          net force, N
//! n_i = I_o wd_i + w_i × (I_o w_i) + h × a_i                        net moment about the origin, N m
//! ```
//!
//! with `h = m c` the first moment and `I_o` the inertia about the origin of `J_i`. Gravity
//! enters as a base acceleration `a_0 = -g` (`g` = [`Robot::gravity`], the gravity
//! acceleration). Inward pass: `F_i = f_i + R_{i+1} F_{i+1}`,
//! `N_i = n_i + R_{i+1} N_{i+1} + p_{i+1} × (R_{i+1} F_{i+1})`, and
//! `tau_i = N_i · z` (revolute, N m) or `F_i · z` (prismatic, N).

use nalgebra::Vector3;
use rpr_dh::{Robot, check_len};

use crate::DynError;
use crate::data::{Body, DynData, Node, by_dof, cross, place_in, with_v3};

/// Inverse dynamics `tau = M(q) qdd + C(q, qd) qd + G(q) + Ia qdd + F(qd)` by RNEA, into
/// the `DynData`: the rigid bodies' torques, plus the joints' armature and friction
/// ([`crate::drive`]; skipped for a robot that has none).
///
/// `q` (rad or m), `qd` (rad/s or m/s), `qdd` (rad/s^2 or m/s^2) have `robot.dof()`
/// entries each; the result holds the joint torques (N m) or forces (N) and stays in
/// `ws` (also [`DynData::tau`]). Allocates nothing.
///
/// ```
/// use rpr_dyn::{DynData, rnea};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = DynData::new(&robot);
/// // At rest, tau = G(q); G2 = -(m2 + m3) g cos(theta1) = -2 * 9.81 at theta1 = 0.
/// let tau = rnea(&robot, &mut ws, &[0.0, 2.0, 0.0], &[0.0; 3], &[0.0; 3]).unwrap();
/// assert!((tau[1] + 2.0 * 9.81).abs() < 1e-12);
/// ```
pub fn rnea<'w>(
    robot: &Robot,
    ws: &'w mut DynData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'w [f64], DynError> {
    check(robot, ws, q, qd, qdd)?;
    let a0 = -robot.motion_chain().gravity;
    with_v3(
        #[inline(always)]
        || pass::<true, true>(ws, q, qd, qdd, a0),
    );
    if ws.drives.any {
        ws.drives.add_armature(qdd, &mut ws.tau);
        ws.drives.add_friction(qd, &mut ws.tau);
    }
    Ok(&ws.tau)
}

/// The allocating twin of [`rnea`], for one-off calls.
pub fn rnea_alloc(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>, DynError> {
    let mut ws = DynData::new(robot);
    Ok(rnea(robot, &mut ws, q, qd, qdd)?.to_vec())
}

/// The generalized gravity `G(q) = RNEA(q, 0, 0)` (N m or N): the torques that hold the arm
/// still at `q`, `G = ∂U/∂q` with `U = -Σ m_i g·p_com_i`. Skips every velocity term.
/// Allocates nothing.
pub fn gravity<'w>(robot: &Robot, ws: &'w mut DynData, q: &[f64]) -> Result<&'w [f64], DynError> {
    ws.check(robot)?;
    check_len("q", robot.dof(), q.len())?;
    pass::<false, false>(ws, q, q, q, -robot.motion_chain().gravity);
    Ok(&ws.tau)
}

/// The allocating twin of [`gravity`].
pub fn gravity_alloc(robot: &Robot, q: &[f64]) -> Result<Vec<f64>, DynError> {
    let mut ws = DynData::new(robot);
    Ok(gravity(robot, &mut ws, q)?.to_vec())
}

/// The velocity (centrifugal and Coriolis) terms of the rigid bodies, `V(q, qd) = C(q, qd) qd
/// = RNEA(q, qd, 0) - G(q) - F(qd)`, computed as one RNEA pass with zero gravity and zero
/// acceleration; joint friction is not in it ([`crate::joint_friction`]). Allocates nothing.
pub fn velocity_terms<'w>(
    robot: &Robot,
    ws: &'w mut DynData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'w [f64], DynError> {
    check(robot, ws, q, qd, qd)?;
    pass::<true, false>(ws, q, qd, qd, Vector3::zeros());
    Ok(&ws.tau)
}

/// The allocating twin of [`velocity_terms`].
pub fn velocity_terms_alloc(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<Vec<f64>, DynError> {
    let mut ws = DynData::new(robot);
    Ok(velocity_terms(robot, &mut ws, q, qd)?.to_vec())
}

/// The nonlinear effects `RNEA(q, qd, 0) = V(q, qd) + G(q) + F(qd)` (Pinocchio's
/// `nonLinearEffects`, with the joint friction of [`crate::drive`]): the torque needed for
/// zero acceleration. Allocates nothing.
pub fn nonlinear_effects<'w>(
    robot: &Robot,
    ws: &'w mut DynData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'w [f64], DynError> {
    check(robot, ws, q, qd, qd)?;
    pass::<true, false>(ws, q, qd, qd, -robot.motion_chain().gravity);
    if ws.drives.friction {
        ws.drives.add_friction(qd, &mut ws.tau);
    }
    Ok(&ws.tau)
}

pub(crate) fn check(robot: &Robot, ws: &DynData, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<(), DynError> {
    ws.check(robot)?;
    let n = robot.dof();
    check_len("q", n, q.len())?;
    check_len("qd", n, qd.len())?;
    check_len("qdd", n, qdd.len())?;
    Ok(())
}

/// One RNEA pass. `VEL`: use `qd` (else qd = 0); `ACC`: use `qdd` (else qdd = 0).
/// `a0` is the base acceleration (`-g` for gravity). Result in `ws.tau`. Chains of up to
/// 8 joints run a copy compiled for their length (`data::by_dof`).
#[inline(always)]
pub(crate) fn pass<const VEL: bool, const ACC: bool>(
    ws: &mut DynData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    a0: Vector3<f64>,
) {
    let n = ws.bodies.len();
    let DynData { bodies, nodes, tau, .. } = ws;
    by_dof!(n, |k| {
        let (bodies, nodes) = (&bodies[..k], &mut nodes[..k]);
        place_in(bodies, nodes, &q[..k]);
        outward::<VEL, ACC>(bodies, nodes, &qd[..k], &qdd[..k], a0);
        inward(bodies, nodes, &mut tau[..k]);
    });
}

/// Outward pass on placed nodes (`s`, `c`, `p` filled): velocities, accelerations, body
/// forces. The first body, whose parent is the still base, is handled on its own.
#[inline(always)]
#[allow(clippy::redundant_closure)] // the closure is the point: see below
pub(crate) fn outward<const VEL: bool, const ACC: bool>(
    bodies: &[Body],
    nodes: &mut [Node],
    qd: &[f64],
    qdd: &[f64],
    a0: Vector3<f64>,
) {
    // A closure marked inline(always), not the function item: the item's `FnMut` shim was left
    // un-inlined, so the body forces ran outside the caller's AVX2+FMA context.
    outward_with::<VEL, ACC>(
        bodies,
        nodes,
        qd,
        qdd,
        a0,
        #[inline(always)]
        |b, node, w, wd, a| forces::<VEL, ACC>(b, node, w, wd, a),
    );
}

/// The outward pass's kinematics, handing each body's `w`, `wd`, `a` (in `J_i`) to `body`
/// ([`outward`] passes the body forces; the regressor only stores them).
#[inline(always)]
pub(crate) fn outward_with<const VEL: bool, const ACC: bool>(
    bodies: &[Body],
    nodes: &mut [Node],
    qd: &[f64],
    qdd: &[f64],
    a0: Vector3<f64>,
    mut body: impl FnMut(&Body, &mut Node, &Vector3<f64>, &Vector3<f64>, &Vector3<f64>),
) {
    let n = bodies.len();
    let mut w;
    let mut wd;
    let mut a;
    {
        // Body 1: w_0 = wd_0 = 0, a_0 = -g.
        let b = &bodies[0];
        let node = &mut nodes[0];
        let qdi = if VEL { qd[0] } else { 0.0 };
        let qddi = if ACC { qdd[0] } else { 0.0 };
        a = b.rot_t(node, &a0);
        if b.revolute {
            w = Vector3::new(0.0, 0.0, qdi);
            wd = Vector3::new(0.0, 0.0, qddi);
        } else {
            w = Vector3::zeros();
            wd = Vector3::zeros();
            a.z += qddi;
        }
        body(b, node, &w, &wd, &a);
    }
    for i in 1..n {
        let b = &bodies[i];
        let node = &mut nodes[i];
        let p = &node.p;
        let qdi = if VEL { qd[i] } else { 0.0 };
        let qddi = if ACC { qdd[i] } else { 0.0 };
        if VEL {
            let ap = a + cross(&wd, p) + cross(&w, &cross(&w, p));
            let [wl, wdl, al] = b.rot_t_n(node, [&w, &wd, &ap]);
            if b.revolute {
                w = Vector3::new(wl.x, wl.y, wl.z + qdi);
                wd = Vector3::new(wdl.x + wl.y * qdi, wdl.y - wl.x * qdi, wdl.z + qddi);
                a = al;
            } else {
                w = wl;
                wd = wdl;
                let k = 2.0 * qdi;
                a = Vector3::new(al.x + k * wl.y, al.y - k * wl.x, al.z + qddi);
            }
        } else if ACC {
            // No velocity: w = 0 throughout; wd and a only from qdd and gravity.
            let ap = a + cross(&wd, p);
            [wd, a] = b.rot_t_n(node, [&wd, &ap]);
            if b.revolute {
                wd.z += qddi;
            } else {
                a.z += qddi;
            }
        } else {
            a = b.rot_t(node, &a);
        }
        body(b, node, &w, &wd, &a);
    }
}

/// Net force and moment (about the origin) on a body from its motion.
#[inline(always)]
fn forces<const VEL: bool, const ACC: bool>(
    b: &Body,
    node: &mut Node,
    w: &Vector3<f64>,
    wd: &Vector3<f64>,
    a: &Vector3<f64>,
) {
    if VEL {
        let iw = b.io * w;
        node.f = a * b.mass + cross(wd, &b.h) + cross(w, &cross(w, &b.h));
        node.n = b.io * wd + cross(w, &iw) + cross(&b.h, a);
    } else if ACC {
        node.f = a * b.mass + cross(wd, &b.h);
        node.n = b.io * wd + cross(&b.h, a);
    } else {
        node.f = a * b.mass;
        node.n = cross(&b.h, a);
    }
    node.w = *w;
    node.wd = *wd;
    node.a = *a;
}

/// Inward pass: joint forces from body forces, into `tau`.
#[inline(always)]
pub(crate) fn inward(bodies: &[Body], nodes: &[Node], tau: &mut [f64]) {
    let n = bodies.len();
    let last = n - 1;
    let mut fc = nodes[last].f;
    let mut nc = nodes[last].n;
    tau[last] = if bodies[last].revolute { nc.z } else { fc.z };
    for i in (0..last).rev() {
        let node = &nodes[i];
        let (child, cb) = (&nodes[i + 1], &bodies[i + 1]);
        let [rf, rn] = cb.rot_n(child, [&fc, &nc]);
        let f = node.f + rf;
        let m = node.n + rn + cross(&child.p, &rf);
        tau[i] = if bodies[i].revolute { m.z } else { f.z };
        fc = f;
        nc = m;
    }
}
