//! C2 cubic spline through via points with given end velocities (the clamped spline),
//! solved for the knot velocities with the Thomas algorithm.
//!
//! With knots `t_0 < ... < t_n`, `T_k = t_k - t_{k-1}` and the velocities `v_0`, `v_n` given,
//! continuity of the acceleration at each interior knot k = 1..n-1 is the tridiagonal system
//!
//! ```text
//! T_{k+1} v_{k-1} + 2 (T_k + T_{k+1}) v_k + T_k v_{k+1}
//!     = 3 [ (T_k / T_{k+1}) (p_{k+1} - p_k) + (T_{k+1} / T_k) (p_k - p_{k-1}) ]
//! ```
//!
//! (Biagiotti & Melchiorri, *Trajectory Planning for Automatic Machines and Robots*, §4.4).
//! It is strictly diagonally dominant, so the Thomas algorithm (Gaussian elimination without
//! pivoting on the three diagonals, O(n)) is stable. The matrix is the same for every axis;
//! it is factored once and each axis is a forward and a back substitution. Each segment is
//! then the [`crate::Cubic`] with the knot positions and velocities at its ends.

/// Knot velocities of the clamped C2 cubic spline: `v[k][axis]` for knots `k = 0..=n`.
///
/// `times` (n + 1, strictly increasing), `points[k]` (each of length `dim`), `v_start`,
/// `v_end` (length `dim`). Validation of the inputs is the caller's ([`crate::Plan::through`]).
#[allow(clippy::needless_range_loop)] // the recurrences read best with indices
pub(crate) fn knot_velocities(
    times: &[f64],
    points: &[&[f64]],
    v_start: &[f64],
    v_end: &[f64],
) -> Vec<Vec<f64>> {
    let n = times.len() - 1;
    let dim = v_start.len();
    let mut v = vec![vec![0.0; dim]; n + 1];
    v[0].copy_from_slice(v_start);
    v[n].copy_from_slice(v_end);
    if n < 2 {
        return v;
    }
    let m = n - 1; // unknowns v_1..v_{n-1}
    let h = |k: usize| times[k] - times[k - 1]; // T_k
    // Tridiagonal rows r = 0..m for knot k = r + 1: sub[r] v_{k-1} + diag[r] v_k + sup[r] v_{k+1}.
    let sub: Vec<f64> = (1..n).map(|k| h(k + 1)).collect();
    let diag: Vec<f64> = (1..n).map(|k| 2.0 * (h(k) + h(k + 1))).collect();
    let sup: Vec<f64> = (1..n).map(h).collect();
    // Forward elimination of the matrix (shared by every axis): c'[r] and the pivots.
    let mut cp = vec![0.0; m];
    let mut piv = vec![0.0; m];
    piv[0] = diag[0];
    cp[0] = sup[0] / piv[0];
    for r in 1..m {
        piv[r] = diag[r] - sub[r] * cp[r - 1];
        cp[r] = sup[r] / piv[r];
    }
    let mut d = vec![0.0; m];
    for axis in 0..dim {
        for r in 0..m {
            let k = r + 1;
            let (tk, tk1) = (h(k), h(k + 1));
            let mut rhs = 3.0
                * ((tk / tk1) * (points[k + 1][axis] - points[k][axis])
                    + (tk1 / tk) * (points[k][axis] - points[k - 1][axis]));
            if r == 0 {
                rhs -= sub[0] * v_start[axis];
            }
            if r == m - 1 {
                rhs -= sup[m - 1] * v_end[axis];
            }
            d[r] = rhs;
        }
        d[0] /= piv[0];
        for r in 1..m {
            d[r] = (d[r] - sub[r] * d[r - 1]) / piv[r];
        }
        for r in (0..m - 1).rev() {
            d[r] -= cp[r] * d[r + 1];
        }
        for r in 0..m {
            v[r + 1][axis] = d[r];
        }
    }
    v
}
