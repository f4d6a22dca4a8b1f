//! TOPP-RA on a grid: path coefficients, backward (controllable) and forward (greedy)
//! passes, reachable sets, limit curves, time, and evaluation at any time. See the
//! [module docs](super) for the equations.

use rpr_dh::Robot;
use rpr_dyn::DynData;

use super::lp::{Row, w_range, z_range};
use super::path::{GeometricPath, PathEvaluator};
use super::{
    ActiveConstraint, Discretization, GridPoint, Piece, RetimeError, RetimeOptions, Retimed, RetimedSample,
};
use crate::law::Side;

/// Relative slack below which a limit counts as active.
const ACTIVE_RTOL: f64 = 1e-6;

/// The grid and the per-point coefficients, flat: point p's `q, q', q'', a, b, c` are the
/// six blocks of `n` values at `6 n p`.
struct Grid {
    n: usize,
    s: Vec<f64>,
    pose: Vec<[f64; 3]>,
    data: Vec<f64>,
    /// Velocity bound on x = sd² (infinite: none).
    xvel: Vec<f64>,
    /// The joint that sets it.
    vel_joint: Vec<usize>,
    /// Per piece: index of the first and last point.
    pieces: Vec<(usize, usize)>,
}

#[derive(Clone, Copy)]
enum Block {
    Q = 0,
    Dq = 1,
    Ddq = 2,
    A = 3,
    B = 4,
    C = 5,
}

impl Grid {
    #[inline]
    fn get(&self, p: usize, block: Block) -> &[f64] {
        let o = 6 * self.n * p + self.n * block as usize;
        &self.data[o..o + self.n]
    }
}

/// The limits, joint by joint.
struct Lims {
    effort: Vec<f64>,
    velocity: Vec<f64>,
    accel: Vec<f64>,
    interpolate: bool,
}

/// Which rows of a point to emit.
#[derive(Clone, Copy, PartialEq)]
enum Set {
    All,
    Torque,
    Joint(usize),
}

/// Rows of point `p` in the variables (u, x) of a stage whose x at `p` is `x + shift u`.
fn point_rows(rows: &mut Vec<Row>, g: &Grid, lim: &Lims, p: usize, shift: f64, set: Set) {
    let (a, b, c) = (g.get(p, Block::A), g.get(p, Block::B), g.get(p, Block::C));
    let (dq, ddq) = (g.get(p, Block::Dq), g.get(p, Block::Ddq));
    for j in 0..g.n {
        if let Set::Joint(k) = set {
            if k != j {
                continue;
            }
        }
        let f = lim.effort[j];
        if f.is_finite() {
            let aw = a[j] + shift * b[j];
            rows.push(Row { w: aw, z: b[j], r: f - c[j] });
            rows.push(Row { w: -aw, z: -b[j], r: f + c[j] });
        }
        let acc = lim.accel[j];
        if set != Set::Torque && acc.is_finite() {
            let aw = dq[j] + shift * ddq[j];
            rows.push(Row { w: aw, z: ddq[j], r: acc });
            rows.push(Row { w: -aw, z: -ddq[j], r: acc });
        }
    }
    if set != Set::Torque && g.xvel[p].is_finite() {
        rows.push(Row { w: shift, z: 1.0, r: g.xvel[p] });
    }
}

/// The rows of stage `i` (points i and, interpolating, i + 1), with x >= 0.
fn stage_rows(rows: &mut Vec<Row>, g: &Grid, lim: &Lims, i: usize, set: Set) {
    rows.clear();
    point_rows(rows, g, lim, i, 0.0, set);
    if lim.interpolate {
        point_rows(rows, g, lim, i + 1, 2.0 * (g.s[i + 1] - g.s[i]), set);
    }
    rows.push(Row { w: 0.0, z: -1.0, r: 0.0 });
}

/// `x + 2 Δ u ∈ [lo, hi]`.
fn target_rows(rows: &mut Vec<Row>, delta: f64, (lo, hi): (f64, f64)) {
    rows.push(Row { w: 2.0 * delta, z: 1.0, r: hi });
    rows.push(Row { w: -2.0 * delta, z: -1.0, r: -lo });
}

fn build_grid(robot: &Robot, path: &GeometricPath, options: &RetimeOptions) -> Result<Grid, RetimeError> {
    let n = robot.dof();
    let pieces = path.pieces();
    let counts: Vec<usize> =
        pieces.iter().map(|(a, b)| ((options.stages as f64 * (b - a)).round() as usize).max(2)).collect();
    let total: usize = counts.iter().map(|c| c + 1).sum();
    let mut g = Grid {
        n,
        s: Vec::with_capacity(total),
        pose: Vec::with_capacity(total),
        data: Vec::with_capacity(6 * n * total),
        xvel: Vec::with_capacity(total),
        vel_joint: Vec::with_capacity(total),
        pieces: Vec::with_capacity(pieces.len()),
    };
    let mut eval = PathEvaluator::new(robot, path)?;
    let mut ws = DynData::new(robot);
    let zeros = vec![0.0; n];
    let (mut c, mut f) = (vec![0.0; n], vec![0.0; n]);
    if let Some((j, joint)) = robot.joints().iter().enumerate().find(|(_, j)| j.friction.viscous != 0.0) {
        return Err(RetimeError::BadPath {
            what: format!(
                "joint {} ({:?}) has viscous friction {} (robot file `friction.viscous`)",
                j + 1,
                joint.name,
                joint.friction.viscous
            ),
            rule: "the time-optimal retiming writes each torque as a sdd + b sd^2 + c along the path, which viscous friction (linear in sd) is not; retime with a robot file without it (armature and Coulomb friction are supported)",
        });
    }
    for (&(s0, s1), &count) in pieces.iter().zip(&counts) {
        let first = g.s.len();
        for m in 0..=count {
            let s = if m == count { s1 } else { s0 + (s1 - s0) * m as f64 / count as f64 };
            let side = if m == count { Side::Left } else { Side::Right };
            let p = eval.eval(s, side)?;
            let dyn_err = |source| RetimeError::Dynamics { s, source };
            c.copy_from_slice(rpr_dyn::gravity(robot, &mut ws, &p.q).map_err(dyn_err)?);
            g.data.extend_from_slice(&p.q);
            g.data.extend_from_slice(&p.dq);
            g.data.extend_from_slice(&p.ddq);
            let a = rpr_dyn::rnea(robot, &mut ws, &p.q, &zeros, &p.dq).map_err(dyn_err)?;
            g.data.extend(a.iter().zip(&c).map(|(a, c)| a - c));
            // The joints' Coulomb friction fc sign(q' sd) = fc sign(q') for sd > 0 does not scale
            // with sd²: out of b, into c (viscous friction is refused above).
            f.copy_from_slice(rpr_dyn::joint_friction(robot, &mut ws, &p.dq).map_err(dyn_err)?);
            let b = rpr_dyn::rnea(robot, &mut ws, &p.q, &p.dq, &p.ddq).map_err(dyn_err)?;
            g.data.extend(b.iter().zip(&c).zip(&f).map(|((b, c), f)| b - c - f));
            g.data.extend(c.iter().zip(&f).map(|(c, f)| c + f));
            // Velocity limits: x <= (v_i / |q'_i|)^2 for the joints that move.
            let big = p.dq.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let (mut xv, mut jv) = (f64::INFINITY, usize::MAX);
            for (j, joint) in robot.joints().iter().enumerate() {
                let (v, rate) = (joint.limits.velocity, p.dq[j]);
                if !v.is_finite() || rate.abs() <= 1e-12 * big {
                    continue;
                }
                if v == 0.0 {
                    return Err(RetimeError::ZeroVelocity {
                        s,
                        pose: p.pose,
                        joint: j + 1,
                        name: joint.name.clone(),
                        rate,
                    });
                }
                let x = (v / rate) * (v / rate);
                if x < xv {
                    (xv, jv) = (x, j);
                }
            }
            g.s.push(s);
            g.pose.push(p.pose);
            g.xvel.push(xv);
            g.vel_joint.push(jv);
        }
        g.pieces.push((first, g.s.len() - 1));
    }
    Ok(g)
}

fn infeasible(robot: &Robot, g: &Grid, lim: &Lims, p: usize, joint: usize) -> RetimeError {
    let gravity = g.get(p, Block::C)[joint];
    let effort = lim.effort[joint];
    RetimeError::Infeasible {
        s: g.s[p],
        pose: g.pose[p],
        q: g.get(p, Block::Q).to_vec(),
        joint: joint + 1,
        name: robot.joint(joint).name.clone(),
        effort,
        gravity,
        reason: if gravity.abs() > effort {
            "gravity alone exceeds it there"
        } else {
            "no path speed and acceleration satisfy it there"
        },
    }
}

/// Which joint makes stage `i` (or, at a piece's start, `0 ∈ K_i`) infeasible.
fn diagnose(
    robot: &Robot,
    g: &Grid,
    lim: &Lims,
    i: usize,
    next: Option<(f64, f64)>,
    rows: &mut Vec<Row>,
) -> RetimeError {
    for j in 0..g.n {
        match next {
            Some(k) => {
                stage_rows(rows, g, lim, i, Set::Joint(j));
                target_rows(rows, g.s[i + 1] - g.s[i], k);
            }
            None => {
                rows.clear();
                point_rows(rows, g, lim, i, 0.0, Set::Joint(j));
                rows.push(Row { w: 0.0, z: -1.0, r: 0.0 });
            }
        }
        match z_range(rows) {
            None => return infeasible(robot, g, lim, i, j),
            Some((lo, _)) if next.is_some() && lo > 1e-12 && g.pieces.iter().any(|p| p.0 == i) => {
                return infeasible(robot, g, lim, i, j);
            }
            _ => {}
        }
    }
    let c = g.get(i, Block::C);
    let worst = (0..g.n)
        .max_by(|&a, &b| (c[a].abs() / lim.effort[a]).total_cmp(&(c[b].abs() / lim.effort[b])))
        .unwrap_or(0);
    infeasible(robot, g, lim, i, worst)
}

/// The time-optimal motion along `path` within `robot`'s effort and velocity limits (and
/// the optional acceleration limits of `options`), from rest to rest, stopping at every
/// junction. See the [module docs](super).
///
/// # Errors
/// Bad options; the path cannot be evaluated (unreachable, singular, outside the joint
/// position limits); the path is infeasible ([`RetimeError::Infeasible`],
/// [`RetimeError::ZeroVelocity`]); nothing bounds the speed; too many stages or samples.
pub fn retime(robot: &Robot, path: &GeometricPath, options: &RetimeOptions) -> Result<Retimed, RetimeError> {
    let lim = limits(robot, options)?;
    let g = build_grid(robot, path, options)?;
    let mut st = Stages::new(g.s.len(), robot.dof());
    let mut pieces = Vec::with_capacity(g.pieces.len());
    let mut clock = 0.0;
    for &(first, last) in &g.pieces {
        // At rest at both ends: gravity alone must be held there.
        for p in [first, last] {
            let c = g.get(p, Block::C);
            if let Some(j) = (0..g.n).find(|&j| c[j].abs() > lim.effort[j]) {
                return Err(infeasible(robot, &g, &lim, p, j));
            }
        }
        st.controllable_sets(robot, &g, &lim, first, last)?;
        st.forward_pass(&g, &lim, first, last)?;
        st.reachable_sets(&g, &lim, first, last);
        st.times(&g, first, last, clock)?;
        pieces.push(Piece {
            s: [g.s[first], g.s[last]],
            t: [clock, st.t[last]],
            stages: last - first,
            first,
        });
        clock = st.t[last];
    }
    let grid = st.grid_points(&g, &lim);
    let mut retimed = Retimed { duration: clock, grid, samples: Vec::new(), pieces, path: path.clone() };
    if let Some(dt) = options.dt {
        retimed.samples = resample(&retimed, robot, dt, options.max_samples)?;
    }
    Ok(retimed)
}

/// The option checks of [`retime`], and the limits joint by joint.
fn limits(robot: &Robot, options: &RetimeOptions) -> Result<Lims, RetimeError> {
    let n = robot.dof();
    if options.stages < 2 {
        return Err(RetimeError::BadOption {
            name: "stages",
            value: options.stages as f64,
            rule: "must be at least 2",
        });
    }
    if options.stages > options.max_stages {
        return Err(RetimeError::TooManyStages { stages: options.stages, max: options.max_stages });
    }
    if let Some(dt) = options.dt {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(RetimeError::BadOption {
                name: "dt",
                value: dt,
                rule: "must be positive and finite",
            });
        }
    }
    let accel = match &options.acceleration {
        None => vec![f64::INFINITY; n],
        Some(a) if a.len() != n => {
            return Err(RetimeError::BadOption {
                name: "acceleration",
                value: a.len() as f64,
                rule: "needs one limit per joint",
            });
        }
        Some(a) => {
            if let Some(&v) = a.iter().find(|v| v.is_nan() || **v < 0.0) {
                return Err(RetimeError::BadOption {
                    name: "acceleration",
                    value: v,
                    rule: "limits must be >= 0",
                });
            }
            a.clone()
        }
    };
    let lim = Lims {
        effort: robot.joints().iter().map(|j| j.limits.effort).collect(),
        velocity: robot.joints().iter().map(|j| j.limits.velocity).collect(),
        accel,
        interpolate: options.discretization == Discretization::Interpolation,
    };
    debug_assert_eq!(lim.velocity.len(), n);
    Ok(lim)
}

/// The passes' results at every grid point (x = sd², u = sdd), and the LP rows they share.
struct Stages {
    rows: Vec<Row>,
    /// Controllable set (x range) of each point.
    k: Vec<(f64, f64)>,
    x: Vec<f64>,
    u: Vec<f64>,
    /// Reachable set (x range) from rest, NaN where empty.
    reach: Vec<[f64; 2]>,
    active: Vec<ActiveConstraint>,
    t: Vec<f64>,
}

impl Stages {
    fn new(total: usize, n: usize) -> Stages {
        Stages {
            rows: Vec::with_capacity(8 * n + 8),
            k: vec![(0.0, 0.0); total],
            x: vec![0.0; total],
            u: vec![0.0; total],
            reach: vec![[f64::NAN; 2]; total],
            active: vec![ActiveConstraint::Rest; total],
            t: vec![0.0; total],
        }
    }

    /// Backward pass: the controllable sets of the piece `first..=last`, ending at rest.
    fn controllable_sets(
        &mut self,
        robot: &Robot,
        g: &Grid,
        lim: &Lims,
        first: usize,
        last: usize,
    ) -> Result<(), RetimeError> {
        let (k, rows) = (&mut self.k, &mut self.rows);
        k[last] = (0.0, 0.0);
        for i in (first..last).rev() {
            stage_rows(rows, g, lim, i, Set::All);
            target_rows(rows, g.s[i + 1] - g.s[i], k[i + 1]);
            match z_range(rows) {
                Some((lo, hi)) => k[i] = (lo.max(0.0), hi),
                None => return Err(diagnose(robot, g, lim, i, Some(k[i + 1]), rows)),
            }
        }
        if k[first].0 > 1e-12 * (1.0 + k[first].1.abs()) {
            return Err(diagnose(robot, g, lim, first, Some(k[first + 1]), rows));
        }
        Ok(())
    }

    /// Forward pass, greedy: the largest u at each stage that stays controllable.
    fn forward_pass(&mut self, g: &Grid, lim: &Lims, first: usize, last: usize) -> Result<(), RetimeError> {
        let (x, u, k) = (&mut self.x, &mut self.u, &self.k);
        x[first] = 0.0;
        for i in first..last {
            let delta = g.s[i + 1] - g.s[i];
            stage_rows(&mut self.rows, g, lim, i, Set::All);
            target_rows(&mut self.rows, delta, k[i + 1]);
            let (lo, hi) = w_range(&self.rows, x[i]);
            let ui = if hi >= lo { hi } else { 0.5 * (lo + hi) };
            let xn = (x[i] + 2.0 * delta * ui).clamp(k[i + 1].0, k[i + 1].1).max(0.0);
            if !xn.is_finite() {
                return Err(RetimeError::Unbounded { s: g.s[i] });
            }
            x[i + 1] = xn;
            u[i] = (xn - x[i]) / (2.0 * delta);
            self.active[i] = classify(g, lim, i, u[i], x[i], xn);
        }
        u[last] = u[last - 1];
        self.active[last] = ActiveConstraint::Rest;
        Ok(())
    }

    /// Reachable sets from rest, for the figures: y = x + 2 Δ u over (u, x) with x ∈ L_i.
    fn reachable_sets(&mut self, g: &Grid, lim: &Lims, first: usize, last: usize) {
        let (reach, rows) = (&mut self.reach, &mut self.rows);
        reach[first] = [0.0, 0.0];
        for i in first..last {
            let [rl, rh] = reach[i];
            if rl.is_nan() {
                break;
            }
            let h = 2.0 * (g.s[i + 1] - g.s[i]);
            stage_rows(rows, g, lim, i, Set::All);
            for r in rows.iter_mut() {
                *r = Row { w: r.z - r.w / h, z: r.w / h, r: r.r };
            }
            rows.push(Row { w: 1.0, z: 0.0, r: rh });
            rows.push(Row { w: -1.0, z: 0.0, r: -rl });
            reach[i + 1] = match z_range(rows) {
                Some((lo, hi)) if hi >= lo.max(0.0) => [lo.max(0.0), hi],
                _ => [f64::NAN; 2],
            };
        }
    }

    /// Time, from `clock` at the piece's start: exact for constant u over each stage.
    fn times(&mut self, g: &Grid, first: usize, last: usize, clock: f64) -> Result<(), RetimeError> {
        let (t, x) = (&mut self.t, &self.x);
        t[first] = clock;
        for i in first..last {
            let v = x[i].sqrt() + x[i + 1].sqrt();
            if v <= 0.0 {
                return Err(RetimeError::Stalled { s: g.s[i], pose: g.pose[i] });
            }
            t[i + 1] = t[i] + 2.0 * (g.s[i + 1] - g.s[i]) / v;
        }
        Ok(())
    }

    /// The grid points: the passes' results with the joint motion, torques and limit curves.
    fn grid_points(mut self, g: &Grid, lim: &Lims) -> Vec<GridPoint> {
        let n = g.n;
        let mut grid = Vec::with_capacity(g.s.len());
        for (piece, &(first, last)) in g.pieces.iter().enumerate() {
            for p in first..=last {
                let (q, dq, ddq) = (g.get(p, Block::Q), g.get(p, Block::Dq), g.get(p, Block::Ddq));
                let (a, b, c) = (g.get(p, Block::A), g.get(p, Block::B), g.get(p, Block::C));
                let (xp, up) = (self.x[p], self.u[p]);
                let sd_of = |v: f64| if v.is_nan() { f64::NAN } else { v.max(0.0).sqrt() };
                let mvc = |set: Set, rows: &mut Vec<Row>| {
                    rows.clear();
                    point_rows(rows, g, lim, p, 0.0, set);
                    rows.push(Row { w: 0.0, z: -1.0, r: 0.0 });
                    z_range(rows).map_or(0.0, |(_, hi)| hi)
                };
                grid.push(GridPoint {
                    s: g.s[p],
                    piece,
                    t: self.t[p],
                    sd: xp.sqrt(),
                    sdd: up,
                    pose: g.pose[p],
                    q: q.to_vec(),
                    dq: dq.to_vec(),
                    ddq: ddq.to_vec(),
                    qd: dq.iter().map(|v| v * xp.sqrt()).collect(),
                    qdd: (0..n).map(|j| dq[j] * up + ddq[j] * xp).collect(),
                    tau: (0..n).map(|j| a[j] * up + b[j] * xp + c[j]).collect(),
                    sd_velocity: g.xvel[p].sqrt(),
                    sd_torque: sd_of(mvc(Set::Torque, &mut self.rows)),
                    sd_mvc: sd_of(mvc(Set::All, &mut self.rows)),
                    controllable: [sd_of(self.k[p].0), sd_of(self.k[p].1)],
                    reachable: [sd_of(self.reach[p][0]), sd_of(self.reach[p][1])],
                    active: self.active[p],
                });
            }
        }
        grid
    }
}

/// Samples of the retimed motion every `dt` s from 0, and one at its end.
fn resample(
    retimed: &Retimed,
    robot: &Robot,
    dt: f64,
    max_samples: usize,
) -> Result<Vec<RetimedSample>, RetimeError> {
    let clock = retimed.duration;
    let count = (clock / dt).floor() + 2.0;
    if count > max_samples as f64 {
        return Err(RetimeError::TooManySamples { count, dt, duration: clock, max: max_samples });
    }
    let mut samples = Vec::with_capacity(count as usize);
    let mut ev = retimed.evaluator(robot)?;
    let mut m = 0usize;
    loop {
        let tm = m as f64 * dt;
        if tm >= clock - 1e-9 * dt {
            break;
        }
        samples.push(ev.eval(tm)?.clone());
        m += 1;
    }
    samples.push(ev.eval(clock)?.clone());
    Ok(samples)
}

/// The binding constraint of stage `i` at its chosen `(u, x)`, landing at `xn`.
fn classify(g: &Grid, lim: &Lims, i: usize, u: f64, x: f64, xn: f64) -> ActiveConstraint {
    let mut best: Option<(f64, ActiveConstraint)> = None;
    let mut consider = |slack: f64, c: ActiveConstraint| {
        if slack < ACTIVE_RTOL && best.is_none_or(|(b, _)| slack < b) {
            best = Some((slack, c));
        }
    };
    let points: &[(usize, f64)] = if lim.interpolate { &[(i, x), (i + 1, xn)] } else { &[(i, x)] };
    for &(p, xp) in points {
        let (a, b, c) = (g.get(p, Block::A), g.get(p, Block::B), g.get(p, Block::C));
        let (dq, ddq) = (g.get(p, Block::Dq), g.get(p, Block::Ddq));
        for j in 0..g.n {
            let f = lim.effort[j];
            if f.is_finite() && f > 0.0 {
                let tau = a[j] * u + b[j] * xp + c[j];
                consider((f - tau.abs()) / f, ActiveConstraint::Effort { joint: j, upper: tau > 0.0 });
            }
            let acc = lim.accel[j];
            if acc.is_finite() && acc > 0.0 {
                let qdd = dq[j] * u + ddq[j] * xp;
                consider((acc - qdd.abs()) / acc, ActiveConstraint::Acceleration { joint: j });
            }
        }
        if g.xvel[p].is_finite() && g.xvel[p] > 0.0 && xp > 0.0 {
            consider((g.xvel[p] - xp) / g.xvel[p], ActiveConstraint::Velocity { joint: g.vel_joint[p] });
        }
    }
    // Otherwise the stage's speed is capped by K_{k+1}: braking later decides.
    best.map_or(ActiveConstraint::Controllable, |(_, c)| c)
}

impl Retimed {
    /// An evaluator of the motion at any time (reused buffers).
    ///
    /// # Errors
    /// A path that does not fit `robot`.
    pub fn evaluator<'a>(&'a self, robot: &'a Robot) -> Result<RetimedEvaluator<'a>, RetimeError> {
        let n = robot.dof();
        Ok(RetimedEvaluator {
            retimed: self,
            robot,
            path: PathEvaluator::new(robot, &self.path)?,
            ws: DynData::new(robot),
            sample: RetimedSample {
                t: 0.0,
                s: 0.0,
                sd: 0.0,
                sdd: 0.0,
                pose: [0.0; 3],
                q: vec![0.0; n],
                qd: vec![0.0; n],
                qdd: vec![0.0; n],
                tau: vec![0.0; n],
            },
        })
    }
}

/// Evaluates a [`Retimed`] motion at any time t: within the stage holding t, u is
/// constant, so `sd = sd_k + u (t − t_k)`, `s = s_k + sd_k (t − t_k) + u (t − t_k)² / 2`;
/// then `qd = q' sd`, `qdd = q' u + q'' sd²` and `tau = RNEA(q, qd, qdd)`.
#[derive(Debug)]
pub struct RetimedEvaluator<'a> {
    retimed: &'a Retimed,
    robot: &'a Robot,
    path: PathEvaluator<'a>,
    ws: DynData,
    sample: RetimedSample,
}

impl RetimedEvaluator<'_> {
    /// The state at time `t` (s; clamped to `[0, duration]`).
    ///
    /// # Errors
    /// The path or the dynamics fail at the corresponding s (not expected after [`retime`]
    /// succeeded on the same robot).
    pub fn eval(&mut self, t: f64) -> Result<&RetimedSample, RetimeError> {
        let grid = &self.retimed.grid;
        let t = t.clamp(0.0, self.retimed.duration);
        let mut i = grid.partition_point(|g| g.t <= t).saturating_sub(1).min(grid.len() - 2);
        if grid[i].piece != grid[i + 1].piece && i > 0 {
            i -= 1;
        }
        let (a, b) = (&grid[i], &grid[i + 1]);
        let u = a.sdd;
        let tau = (t - a.t).clamp(0.0, b.t - a.t);
        let sd = (a.sd + u * tau).max(0.0);
        let s = (a.s + a.sd * tau + 0.5 * u * tau * tau).clamp(a.s, b.s);
        let side = if s >= b.s { Side::Left } else { Side::Right };
        let p = self.path.eval(s, side)?;
        let out = &mut self.sample;
        out.t = t;
        out.s = s;
        out.sd = sd;
        out.sdd = u;
        out.pose = p.pose;
        for j in 0..out.q.len() {
            out.q[j] = p.q[j];
            out.qd[j] = p.dq[j] * sd;
            out.qdd[j] = p.dq[j] * u + p.ddq[j] * sd * sd;
        }
        let tau = rpr_dyn::rnea(self.robot, &mut self.ws, &out.q, &out.qd, &out.qdd)
            .map_err(|source| RetimeError::Dynamics { s, source })?;
        out.tau.copy_from_slice(tau);
        Ok(&self.sample)
    }
}
