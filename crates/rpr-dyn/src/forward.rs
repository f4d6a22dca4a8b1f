//! Forward dynamics `qdd = M(q)⁻¹ (tau − V(q, qd) − G(q))`.
//!
//! One placement of the joint frames is shared by the RNEA pass that gives the
//! nonlinear effects `b = RNEA(q, qd, 0) = V + G` and by the CRBA that gives `M`; then
//! `M = L Lᵀ` is factorised in place (Cholesky, in the workspace) and `L Lᵀ qdd = tau − b`
//! is solved by forward and back substitution. O(n³) in the factorisation, which for the
//! chains this crate targets (n ≤ 7) is cheaper than the O(n) articulated-body algorithm's
//! larger constant. Allocates nothing.

use rpr_dh::{Robot, check_len};

use crate::DynError;
use crate::crba::composite;
use crate::rnea::{inward, outward};
use crate::workspace::{DynWorkspace, place};

/// Joint accelerations (rad/s^2 or m/s^2) for torques `tau` (N m or N) at the state
/// `(q, qd)`, into the workspace (also [`DynWorkspace::qdd`]). Leaves `M(q)` in
/// [`DynWorkspace::mass_matrix`]. Allocates nothing.
///
/// Fails with [`DynError::NotPositiveDefinite`] when `M` is singular (a joint that moves
/// no mass) or the state is not finite.
///
/// ```
/// use rpr_dyn::{DynWorkspace, forward_dynamics, rnea};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = DynWorkspace::new(&robot);
/// let (q, qd, qdd) = ([0.3, 2.0, -0.4], [0.5, -0.2, 1.0], [1.0, 2.0, 3.0]);
/// let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
/// let back = forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap();
/// assert!((0..3).all(|i| (back[i] - qdd[i]).abs() < 1e-10));
/// ```
pub fn forward_dynamics<'w>(
    robot: &Robot,
    ws: &'w mut DynWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'w [f64], DynError> {
    ws.check(robot)?;
    let n = robot.dof();
    check_len("q", n, q.len())?;
    check_len("qd", n, qd.len())?;
    check_len("tau", n, tau.len())?;
    place(ws, q);
    outward::<true, false>(ws, qd, qd, -robot.motion_chain().gravity);
    inward(ws);
    composite(ws);
    // rhs = tau - b
    for i in 0..n {
        ws.qdd[i] = tau[i] - ws.tau[i];
    }
    cholesky_in_place(robot, ws)?;
    let l = &ws.chol;
    let x = &mut ws.qdd;
    // L y = rhs
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    // Lᵀ qdd = y
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    Ok(&ws.qdd)
}

/// The allocating twin of [`forward_dynamics`].
pub fn forward_dynamics_alloc(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<Vec<f64>, DynError> {
    let mut ws = DynWorkspace::new(robot);
    Ok(forward_dynamics(robot, &mut ws, q, qd, tau)?.to_vec())
}

/// Lower Cholesky factor of `ws.mass` into the lower triangle of `ws.chol`.
fn cholesky_in_place(robot: &Robot, ws: &mut DynWorkspace) -> Result<(), DynError> {
    let n = ws.bodies.len();
    let m = &ws.mass;
    let l = &mut ws.chol;
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return Err(DynError::NotPositiveDefinite {
                index: j,
                joint: robot.joints()[j].name.clone(),
                pivot: d,
            });
        }
        let ljj = d.sqrt();
        l[(j, j)] = ljj;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    Ok(())
}
