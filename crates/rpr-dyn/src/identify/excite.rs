//! Exciting trajectories: a finite Fourier series per joint, within the joint limits,
//! with coefficients chosen to make the base regressor well conditioned.
//!
//! Joint j follows (Swevers et al., *Optimal robot excitation and identification*, IEEE
//! TRA 1997)
//!
//! ```text
//! q_j(t)   = q0_j + Σ_{k=1..K} [ a_jk / (k ω) sin(k ω t) − b_jk / (k ω) cos(k ω t) ]
//! qd_j(t)  = Σ_k [ a_jk cos(k ω t) + b_jk sin(k ω t) ]
//! qdd_j(t) = Σ_k k ω [ −a_jk sin(k ω t) + b_jk cos(k ω t) ]
//! ```
//!
//! with `ω = 2π / T`: periodic with period `T`, so it can be repeated and averaged, and
//! band-limited to `K / T` Hz. [`design`] chooses `q0`, `a`, `b` to minimise the condition
//! number of the base regressor stacked over a grid of `M` times in `[0, T)`:
//!
//! - **Limits by construction.** Each candidate's joint j is scaled (about `q0_j`) to the
//!   largest amplitude that keeps `q_j` within its position limits shrunk by the margin
//!   (5 % of the range at each end) and `|qd_j|` within the velocity limit (shrunk by the
//!   margin), checked on the grid; then, if some `|tau_j|` (RNEA on the grid) passes its effort
//!   limit, all joints' amplitudes shrink together by bisection until none does. A joint
//!   with no position limit uses ±π rad (revolute) or ±1 m (prismatic) about 0; no velocity
//!   limit, 2 rad/s or 1 m/s; no effort limit, no check.
//! - **Search.** Random restarts (coefficients uniform in [−1, 1], `q0` uniform in the
//!   middle half of the range), each followed by a coordinate search: every coefficient
//!   in turn is moved by ±step, a move is kept when it lowers the condition number, the
//!   step halves after a sweep without improvement. A fixed seed makes it deterministic
//!   ([`rpr_dh::rng::SplitMix64`], no global state).
//! - At the end the chosen series is checked on a grid ten times finer; should a peak
//!   between grid points break a limit, it shrinks until it does not.

use rpr_dh::{JointKind, Robot};

use crate::regressor::{RegressorData, RegressorOptions, regressor};
use crate::{DynData, DynError, rnea};
use rpr_dh::rng::SplitMix64;

/// A finite Fourier series per joint (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct Fourier {
    /// The period `T`, s.
    pub period: f64,
    /// Harmonics `K`.
    pub harmonics: usize,
    /// Offsets `q0_j` (rad or m).
    pub q0: Vec<f64>,
    /// `a_jk`, row-major `n × K` (rad/s or m/s).
    pub a: Vec<f64>,
    /// `b_jk`, row-major `n × K`.
    pub b: Vec<f64>,
}

impl Fourier {
    /// Joints.
    pub fn dof(&self) -> usize {
        self.q0.len()
    }

    /// `q`, `qd`, `qdd` at time `t` into the three slices (length `dof`).
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let w = std::f64::consts::TAU / self.period;
        let kk = self.harmonics;
        for j in 0..self.dof() {
            let (mut p, mut v, mut acc) = (self.q0[j], 0.0, 0.0);
            for k in 0..kk {
                let kw = (k + 1) as f64 * w;
                let (s, c) = (kw * t).sin_cos();
                let (a, b) = (self.a[j * kk + k], self.b[j * kk + k]);
                p += (a * s - b * c) / kw;
                v += a * c + b * s;
                acc += kw * (b * c - a * s);
            }
            q[j] = p;
            qd[j] = v;
            qdd[j] = acc;
        }
    }
}

/// Options of [`design`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExciteOptions {
    /// The period `T`, s.
    pub period: f64,
    /// Harmonics per joint `K`.
    pub harmonics: usize,
    /// Random restarts.
    pub restarts: usize,
    /// Condition-number evaluations per restart (the coordinate search's budget).
    pub evaluations: usize,
    /// Grid times `M` over the period for the condition number and the limits.
    pub grid: usize,
    /// Seed of the random restarts.
    pub seed: u64,
    /// The regressor's joint terms (friction, armature).
    pub terms: RegressorOptions,
}

impl Default for ExciteOptions {
    fn default() -> Self {
        ExciteOptions {
            period: 10.0,
            harmonics: 5,
            restarts: 4,
            evaluations: 600,
            grid: 200,
            seed: 1,
            terms: RegressorOptions::RIGID,
        }
    }
}

/// The designed excitation.
#[derive(Debug, Clone)]
pub struct Design {
    /// The series.
    pub fourier: Fourier,
    /// Condition number of the base regressor on the grid.
    pub condition: f64,
    /// Condition number of the best random start before the search.
    pub initial_condition: f64,
    /// Condition-number evaluations done.
    pub evaluations: usize,
    /// Peak |q_j − q0_j|, |qd_j|, |tau_j| on the fine grid, per joint.
    pub peaks: Vec<[f64; 3]>,
}

/// The limits a design keeps, per joint: (lower, upper, velocity, effort), shrunk by the margin.
fn bounds(robot: &Robot) -> Vec<[f64; 4]> {
    const MARGIN: f64 = 0.05;
    robot
        .joints()
        .iter()
        .map(|j| {
            let rev = j.kind == JointKind::Revolute;
            let (mut lo, mut hi) = (j.limits.lower, j.limits.upper);
            if !lo.is_finite() || !hi.is_finite() {
                let r = if rev { std::f64::consts::PI } else { 1.0 };
                lo = if lo.is_finite() { lo } else { hi.min(r) - 2.0 * r };
                hi = if hi.is_finite() { hi } else { lo + 2.0 * r };
            }
            let m = MARGIN * (hi - lo);
            let v = if j.limits.velocity.is_finite() {
                j.limits.velocity
            } else if rev {
                2.0
            } else {
                1.0
            };
            [lo + m, hi - m, v * (1.0 - MARGIN), j.limits.effort * (1.0 - MARGIN)]
        })
        .collect()
}

/// Evaluates candidates: scaling into the limits and the condition number.
struct Evaluator<'a> {
    robot: &'a Robot,
    opts: ExciteOptions,
    columns: &'a [usize],
    bounds: Vec<[f64; 4]>,
    rws: RegressorData,
    dws: DynData,
    y: Vec<f64>,
    stacked: faer::Mat<f64>,
    count: usize,
}

/// Raw coefficients: per joint `q0` then `a_1..a_K`, `b_1..b_K`.
fn unpack(x: &[f64], n: usize, k: usize, period: f64) -> Fourier {
    let per = 2 * k + 1;
    let mut f = Fourier { period, harmonics: k, q0: vec![0.0; n], a: vec![0.0; n * k], b: vec![0.0; n * k] };
    for j in 0..n {
        f.q0[j] = x[j * per];
        f.a[j * k..(j + 1) * k].copy_from_slice(&x[j * per + 1..j * per + 1 + k]);
        f.b[j * k..(j + 1) * k].copy_from_slice(&x[j * per + 1 + k..(j + 1) * per]);
    }
    f
}

impl Evaluator<'_> {
    /// Peaks (|q − q0|, |qd|) per joint on `m` grid times.
    fn kinematic_peaks(&self, f: &Fourier, m: usize) -> Vec<[f64; 2]> {
        let n = f.dof();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut peaks = vec![[0.0f64; 2]; n];
        for s in 0..m {
            f.eval(f.period * s as f64 / m as f64, &mut q, &mut qd, &mut qdd);
            for j in 0..n {
                peaks[j][0] = peaks[j][0].max((q[j] - f.q0[j]).abs());
                peaks[j][1] = peaks[j][1].max(qd[j].abs());
            }
        }
        peaks
    }

    /// Largest `|tau_j| / effort_j` on `m` grid times (0 when no joint has an effort limit).
    fn effort_ratio(&mut self, f: &Fourier, m: usize) -> Result<f64, DynError> {
        let n = f.dof();
        if self.bounds.iter().all(|b| !b[3].is_finite()) {
            return Ok(0.0);
        }
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut worst = 0.0f64;
        for s in 0..m {
            f.eval(f.period * s as f64 / m as f64, &mut q, &mut qd, &mut qdd);
            let tau = rnea(self.robot, &mut self.dws, &q, &qd, &qdd)?;
            for j in 0..n {
                if self.bounds[j][3].is_finite() {
                    worst = worst.max(tau[j].abs() / self.bounds[j][3]);
                }
            }
        }
        Ok(worst)
    }

    /// Scales the series into the limits on `m` grid times; None when even the offsets
    /// alone break an effort limit.
    fn fit_limits(&mut self, mut f: Fourier, m: usize) -> Result<Option<Fourier>, DynError> {
        let n = f.dof();
        let k = f.harmonics;
        for j in 0..n {
            let [lo, hi, _, _] = self.bounds[j];
            f.q0[j] = f.q0[j].clamp(lo, hi);
        }
        let peaks = self.kinematic_peaks(&f, m);
        for j in 0..n {
            let [lo, hi, v, _] = self.bounds[j];
            let room = (hi - f.q0[j]).min(f.q0[j] - lo);
            let mut s = f64::INFINITY;
            if peaks[j][0] > 0.0 {
                s = s.min(room / peaks[j][0]);
            }
            if peaks[j][1] > 0.0 {
                s = s.min(v / peaks[j][1]);
            }
            let s = if s.is_finite() { s } else { 0.0 };
            for c in 0..k {
                f.a[j * k + c] *= s;
                f.b[j * k + c] *= s;
            }
        }
        if self.effort_ratio(&f, m)? <= 1.0 {
            return Ok(Some(f));
        }
        let scaled = |f: &Fourier, s: f64| {
            let mut g = f.clone();
            g.a.iter_mut().chain(g.b.iter_mut()).for_each(|x| *x *= s);
            g
        };
        if self.effort_ratio(&scaled(&f, 0.0), m)? > 1.0 {
            return Ok(None);
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..12 {
            let mid = 0.5 * (lo + hi);
            if self.effort_ratio(&scaled(&f, mid), m)? <= 1.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(Some(scaled(&f, lo)))
    }

    /// Condition number of the base regressor stacked over the grid.
    fn condition(&mut self, f: &Fourier) -> Result<f64, DynError> {
        self.count += 1;
        let n = f.dof();
        let m = self.opts.grid;
        let p = self.opts.terms.columns(n);
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for s in 0..m {
            f.eval(f.period * s as f64 / m as f64, &mut q, &mut qd, &mut qdd);
            regressor(self.robot, &mut self.rws, self.opts.terms, &q, &qd, &qdd, &mut self.y)?;
            for j in 0..n {
                for (c, &col) in self.columns.iter().enumerate() {
                    self.stacked[(s * n + j, c)] = self.y[j * p + col];
                }
            }
        }
        let r = self.stacked.as_ref().qr();
        let sv = r.thin_R().singular_values().map_err(|_| DynError::NotExcited {
            parameter: "(the SVD did not converge)".into(),
            ratio: f64::NAN,
        })?;
        let (max, min) = sv.iter().fold((0.0f64, f64::INFINITY), |(a, b), &s| (a.max(s), b.min(s)));
        Ok(if min > 0.0 { max / min } else { f64::INFINITY })
    }

    /// Scales into the limits, then the condition number (infinite when infeasible).
    fn cost(&mut self, x: &[f64]) -> Result<(f64, Option<Fourier>), DynError> {
        let n = self.robot.dof();
        let f = unpack(x, n, self.opts.harmonics, self.opts.period);
        match self.fit_limits(f, self.opts.grid)? {
            Some(f) => Ok((self.condition(&f)?, Some(f))),
            None => Ok((f64::INFINITY, None)),
        }
    }
}

/// Designs an exciting trajectory for `robot` whose base regressor keeps the standard
/// regressor's columns `columns` (see the [module docs](self)).
pub fn design(robot: &Robot, columns: &[usize], opts: &ExciteOptions) -> Result<Design, DynError> {
    let n = robot.dof();
    check_options(n, columns, opts)?;
    let p = opts.terms.columns(n);
    let mut ev = Evaluator {
        robot,
        opts: *opts,
        columns,
        bounds: bounds(robot),
        rws: RegressorData::new(robot),
        dws: DynData::new(robot),
        y: vec![0.0; n * p],
        stacked: faer::Mat::zeros(opts.grid * n, columns.len()),
        count: 0,
    };
    let mut rng = SplitMix64::new(opts.seed ^ 0x5DEE_CE66_D1CE_5EED);
    let mut best: Option<(f64, Vec<f64>, Fourier)> = None;
    let mut initial = f64::INFINITY;
    for _ in 0..opts.restarts {
        let mut x = ev.random_start(&mut rng);
        let (fx, fser) = ev.cost(&x)?;
        initial = initial.min(fx);
        let (fx, fser) = ev.search(&mut x, fx, fser)?;
        if let Some(f) = fser {
            if best.as_ref().is_none_or(|b| fx < b.0) {
                best = Some((fx, x, f));
            }
        }
    }
    let Some((_, _, f)) = best else {
        return Err(DynError::InvalidOption {
            name: "effort",
            value: f64::NAN,
            rule: "no excitation keeps every joint within its effort limit: gravity alone needs more torque than the limits allow at every offset tried",
        });
    };
    // The fine check: ten times the grid.
    let fine = 10 * opts.grid;
    let f = ev.fit_limits(f, fine)?.ok_or(DynError::InvalidOption {
        name: "effort",
        value: f64::NAN,
        rule: "the chosen excitation breaks an effort limit between grid points",
    })?;
    let condition = ev.condition(&f)?;
    let peaks = ev.peaks(&f, fine)?;
    Ok(Design { fourier: f, condition, initial_condition: initial, evaluations: ev.count, peaks })
}

/// Refuses options [`design`] cannot work with, naming the first one that breaks its rule.
fn check_options(n: usize, columns: &[usize], opts: &ExciteOptions) -> Result<(), DynError> {
    let k = opts.harmonics;
    let checks: [(&'static str, f64, bool); 4] = [
        ("period", opts.period, opts.period.is_finite() && opts.period > 0.0),
        ("harmonics", k as f64, (1..=50).contains(&k)),
        ("grid", opts.grid as f64, opts.grid * n > columns.len() && opts.grid >= 4 * k),
        ("restarts", opts.restarts as f64, opts.restarts >= 1),
    ];
    for (name, value, ok) in checks {
        if !ok {
            return Err(DynError::InvalidOption {
                name,
                value,
                rule: "period > 0 s, 1..=50 harmonics, at least 4 grid times per harmonic and more grid rows than base parameters, at least one restart",
            });
        }
    }
    Ok(())
}

impl Evaluator<'_> {
    /// A random start: per joint `q0` uniform in the middle half of its range, then the
    /// coefficients uniform in [−1, 1].
    fn random_start(&self, rng: &mut SplitMix64) -> Vec<f64> {
        let (n, per) = (self.robot.dof(), 2 * self.opts.harmonics + 1);
        let mut x = vec![0.0; n * per];
        for j in 0..n {
            let [lo, hi, _, _] = self.bounds[j];
            let mid = 0.5 * (lo + hi);
            x[j * per] = rng.range(mid - 0.25 * (hi - lo), mid + 0.25 * (hi - lo));
            for c in 1..per {
                x[j * per + c] = rng.range(-1.0, 1.0);
            }
        }
        x
    }

    /// The coordinate search from `x` (cost `fx`, series `fser`) within the evaluation
    /// budget: each coordinate in turn moves by ±step, a move that lowers the cost is kept,
    /// the step halves after a sweep without one. `x` is left at the best point; its cost
    /// and series are returned.
    fn search(
        &mut self,
        x: &mut [f64],
        mut fx: f64,
        mut fser: Option<Fourier>,
    ) -> Result<(f64, Option<Fourier>), DynError> {
        let per = 2 * self.opts.harmonics + 1;
        let mut step = 0.5;
        let budget = self.count + self.opts.evaluations;
        'search: while step > 1e-3 {
            let mut improved = false;
            for i in 0..x.len() {
                // Offsets move in units of the joint's range, coefficients in their own.
                let unit = if i % per == 0 {
                    let [lo, hi, _, _] = self.bounds[i / per];
                    0.25 * (hi - lo)
                } else {
                    1.0
                };
                for dir in [1.0, -1.0] {
                    if self.count >= budget {
                        break 'search;
                    }
                    let old = x[i];
                    x[i] = old + dir * step * unit;
                    let (fy, ser) = self.cost(x)?;
                    if fy < fx {
                        fx = fy;
                        fser = ser;
                        improved = true;
                        break;
                    }
                    x[i] = old;
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        Ok((fx, fser))
    }

    /// Per joint the peaks |q − q0|, |qd| and |tau| (RNEA) of `f` on a grid of `fine` times.
    fn peaks(&mut self, f: &Fourier, fine: usize) -> Result<Vec<[f64; 3]>, DynError> {
        let n = self.robot.dof();
        let kin = self.kinematic_peaks(f, fine);
        let mut peaks: Vec<[f64; 3]> = kin.iter().map(|k| [k[0], k[1], 0.0]).collect();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for s in 0..fine {
            f.eval(f.period * s as f64 / fine as f64, &mut q, &mut qd, &mut qdd);
            let tau = rnea(self.robot, &mut self.dws, &q, &qd, &qdd)?;
            for j in 0..n {
                peaks[j][2] = peaks[j][2].max(tau[j].abs());
            }
        }
        Ok(peaks)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_derivatives_are_exact() {
        let f = Fourier { period: 4.0, harmonics: 2, q0: vec![0.3], a: vec![0.5, -0.2], b: vec![0.1, 0.4] };
        let (mut q, mut qd, mut qdd) = ([0.0], [0.0], [0.0]);
        let (mut qp, mut qm) = ([0.0], [0.0]);
        let h = 1e-5;
        for t in [0.0, 0.7, 2.9] {
            f.eval(t, &mut q, &mut qd, &mut qdd);
            let (mut v1, mut a1) = ([0.0], [0.0]);
            f.eval(t + h, &mut qp, &mut v1, &mut a1);
            let (mut v2, mut a2) = ([0.0], [0.0]);
            f.eval(t - h, &mut qm, &mut v2, &mut a2);
            assert!(((qp[0] - qm[0]) / (2.0 * h) - qd[0]).abs() < 1e-8);
            assert!(((v1[0] - v2[0]) / (2.0 * h) - qdd[0]).abs() < 1e-7);
        }
        // Periodic.
        let (mut q2, mut qd2, mut qdd2) = ([0.0], [0.0], [0.0]);
        f.eval(0.7 + 4.0, &mut q2, &mut qd2, &mut qdd2);
        f.eval(0.7, &mut q, &mut qd, &mut qdd);
        assert!((q2[0] - q[0]).abs() < 1e-12 && (qd2[0] - qd[0]).abs() < 1e-12);
    }
}
