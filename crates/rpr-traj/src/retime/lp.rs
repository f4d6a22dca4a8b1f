//! Two-variable linear programs in closed form, by Fourier–Motzkin elimination.
//!
//! Every stage of TOPP-RA asks for the range of one variable `z` over a polygon
//! `{(w, z) : w_k w + z_k z <= r_k for all rows k}` (the other variable `w` free). The ends
//! of that range are the optima of the two LPs `min z` and `max z` over the polygon, and
//! they follow without an LP solver: divide each row by `|w_k|`, so that it reads
//! `w <= (r_k - z_k z) / w_k` (an upper bound on `w`, `w_k > 0`) or `w >= ...` (a lower
//! bound, `w_k < 0`). Some `w` exists exactly when every lower bound is below every upper
//! bound, and each such pair (p, q) is one linear inequality in `z` alone:
//!
//! ```text
//! (z_p / w_p + z_q / |w_q|) z <= r_p / w_p + r_q / |w_q|
//! ```
//!
//! Together with the rows that do not involve `w`, these inequalities bound `z` to an
//! interval: the exact answer of both LPs, in `O(m²)` flops for `m` rows (a few dozen for a
//! 3-joint arm), with no tolerance on vertex feasibility and no iteration. No LP crate is
//! needed.

/// One half-plane `w * W + z * Z <= r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Row {
    /// Coefficient of the eliminated variable.
    pub w: f64,
    /// Coefficient of the variable whose range is wanted.
    pub z: f64,
    /// Right-hand side.
    pub r: f64,
}

/// A row whose `w` coefficient is negligible against its other entries involves `z` only.
#[inline]
fn w_free(row: &Row) -> bool {
    row.w.abs() <= 1e-13 * (row.z.abs() + row.r.abs())
}

/// Applies `c z <= r` to `[lo, hi]`; false when it cannot hold for any z.
#[inline]
fn apply(c: f64, r: f64, scale: f64, lo: &mut f64, hi: &mut f64) -> bool {
    if c.abs() <= 1e-14 * scale {
        // 0 z <= r: holds for every z, or for none.
        r >= -1e-12 * (1.0 + r.abs())
    } else if c > 0.0 {
        *hi = hi.min(r / c);
        true
    } else {
        *lo = lo.max(r / c);
        true
    }
}

/// The interval of `z` over which some `w` satisfies every row, or `None` when the
/// polygon is empty. Unbounded ends are infinite.
pub(crate) fn z_range(rows: &[Row]) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for row in rows.iter().filter(|r| w_free(r)) {
        if !apply(row.z, row.r, row.z.abs(), &mut lo, &mut hi) {
            return None;
        }
    }
    for p in rows.iter().filter(|r| !w_free(r) && r.w > 0.0) {
        let (pz, pr) = (p.z / p.w, p.r / p.w);
        for q in rows.iter().filter(|r| !w_free(r) && r.w < 0.0) {
            let (qz, qr) = (q.z / -q.w, q.r / -q.w);
            if !apply(pz + qz, pr + qr, pz.abs() + qz.abs(), &mut lo, &mut hi) {
                return None;
            }
        }
    }
    let tol = 1e-12 * (1.0 + lo.abs().min(hi.abs()));
    if lo > hi + tol {
        return None;
    }
    Some((lo, hi.max(lo)))
}

/// The interval of `w` satisfying every row at a fixed `z` (possibly inverted, `lo > hi`,
/// when the rows are inconsistent there). Rows without `w` are ignored.
pub(crate) fn w_range(rows: &[Row], z: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for row in rows.iter().filter(|r| !w_free(r)) {
        let bound = (row.r - row.z * z) / row.w;
        if row.w > 0.0 {
            hi = hi.min(bound);
        } else {
            lo = lo.max(bound);
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(w: f64, z: f64, r: f64) -> Row {
        Row { w, z, r }
    }

    #[test]
    fn triangle() {
        // w >= 0, z >= 0, w + z <= 1: z in [0, 1]; at z = 0.25, w in [0, 0.75].
        let rows = [row(-1.0, 0.0, 0.0), row(0.0, -1.0, 0.0), row(1.0, 1.0, 1.0)];
        assert_eq!(z_range(&rows), Some((0.0, 1.0)));
        assert_eq!(w_range(&rows, 0.25), (0.0, 0.75));
    }

    #[test]
    fn empty_and_unbounded() {
        // z >= 2 and w + z <= 1 with w >= 0: empty.
        assert_eq!(z_range(&[row(0.0, -1.0, -2.0), row(1.0, 1.0, 1.0), row(-1.0, 0.0, 0.0)]), None);
        // w free below: z unbounded below, <= 3 from z <= 3.
        assert_eq!(z_range(&[row(1.0, 1.0, 1.0), row(0.0, 1.0, 3.0)]), Some((f64::NEG_INFINITY, 3.0)));
        // 0 <= -1: never.
        assert_eq!(z_range(&[row(0.0, 0.0, -1.0)]), None);
    }

    #[test]
    fn band_against_brute_force() {
        // |w + 2 z - 1| <= 1, |w| <= 0.5: z in [-0.25, 1.25].
        let rows = [row(1.0, 2.0, 2.0), row(-1.0, -2.0, 0.0), row(1.0, 0.0, 0.5), row(-1.0, 0.0, 0.5)];
        let (lo, hi) = z_range(&rows).unwrap();
        assert!((lo + 0.25).abs() < 1e-15 && (hi - 1.25).abs() < 1e-15);
        // Brute force on a fine grid agrees.
        let feasible = |w: f64, z: f64| rows.iter().all(|r| r.w * w + r.z * z <= r.r + 1e-12);
        let mut best = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=400 {
            for k in 0..=400 {
                let (w, z) = (-1.0 + 2.0 * f64::from(i) / 400.0, -1.0 + 3.0 * f64::from(k) / 400.0);
                if feasible(w, z) {
                    best = (best.0.min(z), best.1.max(z));
                }
            }
        }
        assert!((best.0 - lo).abs() < 0.01 && (best.1 - hi).abs() < 0.01);
    }
}
