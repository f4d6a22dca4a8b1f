//! Forward dynamics `qdd = (M(q) + Ia)⁻¹ (tau − V(q, qd) − G(q) − F(qd))`, with the joints'
//! armature `Ia` and friction `F` of [`crate::drive`] (none for most robots: then skipped).
//!
//! One placement of the joint frames is shared by the RNEA pass that gives the
//! nonlinear effects `b = RNEA(q, qd, 0) = V + G` and by the CRBA that gives `M`; then
//! `M = L Lᵀ` is factorised in place (Cholesky, in the `DynData`) and `L Lᵀ qdd = tau − b`
//! is solved by forward and back substitution. O(n³) in the factorisation, which for the
//! chains this crate targets (n ≤ 7) is cheaper than the O(n) articulated-body algorithm's
//! larger constant. Allocates nothing.

use rpr_dh::{Robot, check_len};

use crate::DynError;
use crate::crba::composite_in;
use crate::data::{DynData, by_dof, place_in, with_v3};
use crate::rnea::{inward, outward};

/// Joint accelerations (rad/s^2 or m/s^2) for torques `tau` (N m or N) at the state
/// `(q, qd)`, into the `DynData` (also [`DynData::qdd`]). Leaves `M(q)` in
/// [`DynData::mass_matrix`]. Allocates nothing.
///
/// Fails with [`DynError::NotPositiveDefinite`] when `M` is singular (a joint that moves
/// no mass) or the state is not finite.
///
/// ```
/// use rpr_dyn::{DynData, forward_dynamics, rnea};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = DynData::new(&robot);
/// let (q, qd, qdd) = ([0.3, 2.0, -0.4], [0.5, -0.2, 1.0], [1.0, 2.0, 3.0]);
/// let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
/// let back = forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap();
/// assert!((0..3).all(|i| (back[i] - qdd[i]).abs() < 1e-10));
/// ```
pub fn forward_dynamics<'w>(
    robot: &Robot,
    ws: &'w mut DynData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'w [f64], DynError> {
    ws.check(robot)?;
    let n = robot.dof();
    check_len("q", n, q.len())?;
    check_len("qd", n, qd.len())?;
    check_len("tau", n, tau.len())?;
    let a0 = -robot.motion_chain().gravity;
    let DynData { bodies, nodes, tau: b, qdd, mass, chol, drives, .. } = ws;
    let (mass, chol) = (mass.as_mut_slice(), chol.as_mut_slice());
    let solved = with_v3(
        #[inline(always)]
        || {
            by_dof!(n, |k| {
                let (bodies, nodes) = (&bodies[..k], &mut nodes[..k]);
                place_in(bodies, nodes, &q[..k]);
                outward::<true, false>(bodies, nodes, &qd[..k], &qd[..k], a0);
                inward(bodies, nodes, &mut b[..k]);
                composite_in(bodies, nodes, &mut mass[..k * k]);
                if drives.any {
                    drives.add_friction(&qd[..k], &mut b[..k]);
                    drives.add_armature_diagonal(&mut mass[..k * k]);
                }
                solve(&mass[..k * k], &mut chol[..k * k], &tau[..k], &b[..k], &mut qdd[..k])
            })
        },
    );
    match solved {
        Ok(()) => Ok(&ws.qdd),
        Err((index, pivot)) => {
            Err(DynError::NotPositiveDefinite { index, joint: robot.joints()[index].name.clone(), pivot })
        }
    }
}

/// The allocating twin of [`forward_dynamics`].
pub fn forward_dynamics_alloc(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<Vec<f64>, DynError> {
    let mut ws = DynData::new(robot);
    Ok(forward_dynamics(robot, &mut ws, q, qd, tau)?.to_vec())
}

/// `qdd = M⁻¹ (tau − b)` for `M` (n×n, column-major: `M_rc` at `r + c n`): the lower
/// Cholesky factor `L` into `chol` (same layout), then `L y = tau − b`, `Lᵀ qdd = y`.
/// Fails with the index of the first pivot that is not positive (or NaN) and that pivot.
#[inline(always)]
fn solve(m: &[f64], l: &mut [f64], tau: &[f64], b: &[f64], x: &mut [f64]) -> Result<(), (usize, f64)> {
    let n = x.len();
    for j in 0..n {
        let mut d = m[j + j * n];
        for k in 0..j {
            d -= l[j + k * n] * l[j + k * n];
        }
        if d.is_nan() || d <= 0.0 {
            return Err((j, d));
        }
        let ljj = d.sqrt();
        l[j + j * n] = ljj;
        for i in j + 1..n {
            let mut s = m[i + j * n];
            for k in 0..j {
                s -= l[i + k * n] * l[j + k * n];
            }
            l[i + j * n] = s / ljj;
        }
    }
    // L y = tau - b
    for i in 0..n {
        let mut s = tau[i] - b[i];
        for k in 0..i {
            s -= l[i + k * n] * x[k];
        }
        x[i] = s / l[i + i * n];
    }
    // Lᵀ qdd = y
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[k + i * n] * x[k];
        }
        x[i] = s / l[i + i * n];
    }
    Ok(())
}
