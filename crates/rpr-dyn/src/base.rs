//! Base parameters: the identifiable linear combinations of the standard parameters.
//!
//! Many columns of the regressor `Y` are zero (a parameter that never acts on a joint)
//! or linear combinations of others at every state (a parameter that acts only together
//! with others), so `pi` itself cannot be identified from torques; only `b = rank W`
//! combinations of it can, where `W` is `Y` stacked over enough generic states. They are
//! found numerically (Gautier, "Numerical calculation of the base inertial parameters of
//! robots", 1991):
//!
//! 1. `W` stacked over random states (positions within the joint limits, velocities and
//!    accelerations generic), each column scaled to unit norm (columns whose norm is below
//!    `1e-10` of the largest are zero: those parameters do not act at all);
//! 2. the rank `b` from faer's column-pivoted QR of `W`: the number of diagonal entries of
//!    `R` above `1e-8 |R_00|`;
//! 3. the independent columns, chosen in an order of preference (link 1 first; within a
//!    link the inertia, then the first moments, then the mass; joint terms last): in the
//!    coordinates of the first `b` columns of the QR's `Q` (W's column space, without the
//!    rounding noise of the others), Gram–Schmidt keeps a column when its distance from
//!    the span of the ones kept before it exceeds `1e-8` of its norm. The preference is
//!    Khalil's regrouping: a later link's mass folds into the inertia and first moment of
//!    an earlier one, `Iyy_j` into `Ixx_j`, an armature into the inertia it turns with;
//! 4. the other columns as combinations of the independent ones, `W_2 = W_1 K`
//!    (least squares with faer's QR; entries below `1e-9` in unit-norm terms are zero).
//!
//! Then `Y pi = Y_1 pi_1 + Y_1 K pi_2 = Y_b beta` at every state, with
//!
//! ```text
//! beta = pi_1 + K pi_2 = C pi,    Y_b = Y[:, independent]  (n × b)
//! ```
//!
//! and each base parameter reads as the independent parameter plus the dependent ones
//! with their coefficients (numbers from the robot's geometry): `"m2 + m3"`,
//! `"Izz1 + Iyy2 + 0.64 m3"`.

use std::fmt;

use faer::prelude::SolveLstsq;
use faer::{Mat, MatRef};
use nalgebra::DMatrix;
use rpr_dh::{JointKind, Robot, check_len};

use crate::DynError;
use crate::regressor::{LINK_PARAMETERS, RegressorData, RegressorOptions, parameter_names, regressor_into};

/// Relative threshold of the rank and of the independent-column test (unit-norm columns).
const RANK_TOL: f64 = 1e-8;
/// Coefficients of `K` smaller than this (unit-norm columns) are structural zeros.
const COEFF_TOL: f64 = 1e-9;
/// Columns with a norm below this fraction of the largest do not act at all.
const ZERO_TOL: f64 = 1e-10;

/// The base parameters of a robot's regressor (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct BaseParameters {
    names: Vec<String>,
    independent: Vec<usize>,
    combination: DMatrix<f64>,
    unidentifiable: Vec<usize>,
    pivoted_rank: usize,
    opts: RegressorOptions,
    dof: usize,
}

impl BaseParameters {
    /// The base parameters of `robot`'s regressor with the joint terms `opts`, from `Y`
    /// stacked over `states` random states (drawn from `seed`: q uniform within the joint
    /// limits, ±pi or ±1 m where unbounded; qd uniform in ±2, qdd in ±5). `states` must give
    /// at least as many rows as columns (`states · n >= p`); a few times more is safer
    /// ([`BaseParameters::of`] picks a number).
    pub fn from_random_states(
        robot: &Robot,
        opts: RegressorOptions,
        states: usize,
        seed: u64,
    ) -> Result<BaseParameters, DynError> {
        let n = robot.dof();
        let p = opts.columns(n);
        if states * n < p {
            return Err(DynError::InvalidOption {
                name: "states",
                value: states as f64,
                rule: "the stacked regressor needs at least as many rows (states · n) as parameters",
            });
        }
        let mut rng = rpr_dh::rng::SplitMix64::new(seed);
        let mut ws = RegressorData::new(robot);
        let mut w = Mat::<f64>::zeros(states * n, p);
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for s in 0..states {
            for (j, joint) in robot.joints().iter().enumerate() {
                let l = &joint.limits;
                let wide = if joint.kind == JointKind::Revolute { std::f64::consts::PI } else { 1.0 };
                let lo = if l.lower.is_finite() { l.lower } else { -wide };
                let hi = if l.upper.is_finite() { l.upper } else { wide };
                q[j] = lo + (hi - lo) * rng.unit();
                qd[j] = 2.0 * (2.0 * rng.unit() - 1.0);
                qdd[j] = 5.0 * (2.0 * rng.unit() - 1.0);
            }
            regressor_into(robot, &mut ws, opts, &q, &qd, &qdd, w.as_mut().subrows_mut(s * n, n))?;
        }
        BaseParameters::from_stacked(w.as_ref(), n, opts)
    }

    /// [`BaseParameters::from_random_states`] with `max(40, 4 p / n)` states and a fixed
    /// seed: deterministic for a robot.
    pub fn of(robot: &Robot, opts: RegressorOptions) -> Result<BaseParameters, DynError> {
        let n = robot.dof();
        let states = (4 * opts.columns(n)).div_ceil(n).max(40);
        BaseParameters::from_random_states(robot, opts, states, 0x6261_7365)
    }

    /// The base parameters of a stacked regressor `w` (rows: states × joints, columns: the
    /// `opts.columns(dof)` standard parameters, else an error), which must span the states
    /// generically.
    pub fn from_stacked(
        w: MatRef<'_, f64>,
        dof: usize,
        opts: RegressorOptions,
    ) -> Result<BaseParameters, DynError> {
        let p = w.ncols();
        let names = parameter_names(dof, opts);
        check_len("stacked regressor columns", names.len(), p)?;
        let norms: Vec<f64> = (0..p).map(|k| w.col(k).norm_l2()).collect();
        let largest = norms.iter().fold(0.0f64, |m, &x| m.max(x));
        let acting: Vec<usize> = preference(dof, p)
            .into_iter()
            .filter(|&k| largest > 0.0 && norms[k] > ZERO_TOL * largest)
            .collect();
        let unidentifiable: Vec<usize> = (0..p).filter(|k| !acting.contains(k)).collect();
        // Unit-norm acting columns.
        let scaled =
            Mat::<f64>::from_fn(w.nrows(), acting.len(), |i, c| w[(i, acting[c])] / norms[acting[c]]);
        let (pivoted_rank, independent, combination) = if acting.is_empty() {
            (0, vec![], DMatrix::zeros(0, p))
        } else {
            let qr = scaled.col_piv_qr();
            let r = qr.thin_R();
            let d0 = r[(0, 0)].abs();
            let b = (0..r.nrows().min(r.ncols())).filter(|&i| r[(i, i)].abs() > RANK_TOL * d0).count();
            // The columns in the basis of W's column space (the first b columns of Q):
            // the same linear relations as W's columns, without the rounding noise of
            // the other directions.
            let q = qr.compute_thin_Q();
            let s_mat = q.get(.., ..b).transpose() * &scaled;
            let (kept, dropped) = first_independent(&s_mat, b);
            let independent: Vec<usize> = kept.iter().map(|&c| acting[c]).collect();
            let mut combination = DMatrix::zeros(independent.len(), p);
            for (k, &col) in independent.iter().enumerate() {
                combination[(k, col)] = 1.0;
            }
            if !dropped.is_empty() && !kept.is_empty() {
                let s1 = Mat::<f64>::from_fn(b, kept.len(), |i, c| s_mat[(i, kept[c])]);
                let s2 = Mat::<f64>::from_fn(b, dropped.len(), |i, c| s_mat[(i, dropped[c])]);
                let kt = s1.qr().solve_lstsq(&s2);
                for (d, &c) in dropped.iter().enumerate() {
                    let dep = acting[c];
                    for (k, &ind) in independent.iter().enumerate() {
                        let unit = kt[(k, d)];
                        if unit.abs() > COEFF_TOL {
                            // Back to physical units: W~ = W D^-1, so W2 = W1 K with
                            // K = D1^-1 K~ D2.
                            combination[(k, dep)] = unit * norms[dep] / norms[ind];
                        }
                    }
                }
            }
            (b, independent, combination)
        };
        Ok(BaseParameters { names, independent, combination, unidentifiable, pivoted_rank, opts, dof })
    }

    /// The number of base parameters `b`.
    pub fn count(&self) -> usize {
        self.independent.len()
    }

    /// The rank of the stacked regressor from the column-pivoted QR; equal to
    /// [`count`](Self::count) unless the states were too few or too special.
    pub fn pivoted_rank(&self) -> usize {
        self.pivoted_rank
    }

    /// The joint terms the regressor has.
    pub fn options(&self) -> RegressorOptions {
        self.opts
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The standard parameters' names ([`parameter_names`]).
    pub fn standard_names(&self) -> &[String] {
        &self.names
    }

    /// The independent standard columns, in the order of preference (module docs): base
    /// parameter k leads with standard parameter `independent()[k]`, and
    /// `Y_b = Y[:, independent]`.
    pub fn independent(&self) -> &[usize] {
        &self.independent
    }

    /// The standard parameters that do not act on any joint at any state.
    pub fn unidentifiable(&self) -> &[usize] {
        &self.unidentifiable
    }

    /// `C` (b × p): `beta = C pi`.
    pub fn combination(&self) -> &DMatrix<f64> {
        &self.combination
    }

    /// `beta = C pi` for a standard parameter vector of `p` entries.
    pub fn base_from_standard(&self, pi: &[f64]) -> Result<Vec<f64>, DynError> {
        check_len("standard parameters", self.names.len(), pi.len())?;
        Ok((0..self.count())
            .map(|k| self.combination.row(k).iter().zip(pi).map(|(c, x)| c * x).sum())
            .collect())
    }

    /// The base regressor `Y_b` (n × b, row-major) from the regressor `Y` (n × p,
    /// row-major, as [`crate::regressor()`] fills it): its independent columns. Allocates
    /// nothing.
    pub fn base_regressor(&self, y: &[f64], yb: &mut [f64]) -> Result<(), DynError> {
        let (n, p, b) = (self.dof, self.names.len(), self.count());
        check_len("regressor buffer (n × p)", n * p, y.len())?;
        check_len("base regressor buffer (n × b)", n * b, yb.len())?;
        for j in 0..n {
            for (k, &c) in self.independent.iter().enumerate() {
                yb[j * b + k] = y[j * p + c];
            }
        }
        Ok(())
    }

    /// Base parameter `k` as text: its independent standard parameter, then the dependent
    /// ones with their coefficients (10 significant digits, a coefficient of 1 left out),
    /// e.g. `"Izz1 + Iyy2 + 0.64 m3"` or `"Ixx2 - Iyy2"`.
    pub fn describe(&self, k: usize) -> String {
        let lead = self.independent[k];
        let mut s = self.names[lead].clone();
        for (col, &c) in self.combination.row(k).iter().enumerate() {
            if col == lead || c == 0.0 {
                continue;
            }
            let (sign, mag) = if c < 0.0 { (" - ", -c) } else { (" + ", c) };
            s.push_str(sign);
            let mag = significant(mag, 10);
            if mag != 1.0 {
                s.push_str(&format!("{mag} "));
            }
            s.push_str(&self.names[col]);
        }
        s
    }

    /// Every base parameter as text ([`describe`](Self::describe)).
    pub fn descriptions(&self) -> Vec<String> {
        (0..self.count()).map(|k| self.describe(k)).collect()
    }
}

impl fmt::Display for BaseParameters {
    /// One line per base parameter: `beta_k = ...`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for k in 0..self.count() {
            writeln!(f, "beta{} = {}", k + 1, self.describe(k))?;
        }
        Ok(())
    }
}

/// The order in which standard parameters are preferred as the lead of a base parameter:
/// link by link from the base, within a link the inertia (xx, xy, yy, xz, yz, zz), then
/// the first moments, then the mass; the joint terms last. So a later link's mass folds
/// into an earlier link's inertia and first moment (`Izz1 + 0.09 m2`, `m1*cx1 + 0.3 m2`),
/// a link's own mass into its own first moment and inertia when its frame is offset from
/// its joint (standard DH: `Izz2 + 0.186 m2`), and `Iyy_j` into `Ixx_j` (`Ixx2 - Iyy2`).
fn preference(dof: usize, p: usize) -> Vec<usize> {
    let link = [4, 5, 6, 7, 8, 9, 1, 2, 3, 0];
    let mut order: Vec<usize> = (0..dof).flat_map(|i| link.map(|k| LINK_PARAMETERS * i + k)).collect();
    order.extend(LINK_PARAMETERS * dof..p);
    order
}

/// The columns of `s` (in order) that are independent of the ones before them, by
/// Gram–Schmidt with reorthogonalisation: column k is kept when its distance from the
/// span of the kept ones exceeds `RANK_TOL` of its norm; at most `rank` are kept.
/// Returns (kept, the others).
fn first_independent(s: &Mat<f64>, rank: usize) -> (Vec<usize>, Vec<usize>) {
    let m = s.nrows();
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(rank);
    let (mut kept, mut dropped) = (Vec::new(), Vec::new());
    for c in 0..s.ncols() {
        let v: Vec<f64> = (0..m).map(|i| s[(i, c)]).collect();
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut r = v.clone();
        for _ in 0..2 {
            for u in &basis {
                let d: f64 = u.iter().zip(&r).map(|(a, b)| a * b).sum();
                r.iter_mut().zip(u).for_each(|(x, a)| *x -= d * a);
            }
        }
        let rn = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if kept.len() < rank && norm > 0.0 && rn > RANK_TOL * norm {
            r.iter_mut().for_each(|x| *x /= rn);
            basis.push(r);
            kept.push(c);
        } else {
            dropped.push(c);
        }
    }
    (kept, dropped)
}

/// `x > 0` rounded to `digits` significant digits.
fn significant(x: f64, digits: i32) -> f64 {
    let e = x.log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - e);
    (x * scale).round() / scale
}
