//! The reachable and dexterous workspace of a planar arm's tool point, as plain data
//! (occupancy grid, area, bounding box, boundary polylines) for plots.
//!
//! **Reachable workspace**: the set of tool points (x, y) over the joint-limit box. The box
//! is sampled on a grid whose joint steps are chosen so that neighbouring samples move
//! the tool point by at most 0.7 cell (from each joint's largest lever arm, measured on a
//! coarse pre-pass), so the swept region has no sampling holes; every cell hit by a
//! sample is occupied. Positions come from the planar product of exponentials with the
//! joint factors tabulated once (no trigonometry in the loop), prefixes reused across the
//! odometer, so a sample costs about ten flops. Unbounded revolute joints sweep
//! [−pi, pi]; an unbounded prismatic joint is an error (the workspace is unbounded).
//!
//! **Symmetry shortcut**: when the first joint is revolute with a full turn of range (the
//! report's arm), the region is a union of circles about its axis c1. The other joints
//! are swept once (steps four times finer) and the distances |p − c1| they reach are
//! recorded in radial bins a quarter cell wide; a cell is occupied when its range of
//! distances from c1 meets a reached bin. This costs resolution^(dof−1) samples instead of resolution^dof.
//!
//! **Resolution**: `resolution` cells along the longer side of the bounding box (default
//! 256, h = 0.054 m for the report's arm; the cell size h is reported). The general sweep
//! costs about resolution^dof samples (report's arm, without the shortcut: ~0.5 s at 256,
//! ~0.1 s at 128); with the shortcut the default takes a few milliseconds. The area is the occupied cell count times h²; it
//! over-estimates the true area by at most the perimeter times h (boundary cells), and the
//! boundary (the outline of the occupied cells, see `boundary.rs`) is within one cell of
//! the true one.
//!
//! **Dexterous workspace** for a set of tool angles phi_k: the points reachable at every
//! phi_k within the joint limits. For a recognised RPR arm each cell centre is tested
//! exactly with the closed-form inverse (some branch within limits at every phi_k). For
//! other planar arms, the joint sampling of the reachable pass also records each sample's
//! tool angle, and a cell counts as reachable at phi_k when a sample in it has an angle
//! within `angle_tolerance` of phi_k (default 0.05 rad); this is an approximation, and the
//! result says which method was used.
//!
//! **Parallel** (`WorkspaceOptions::parallel`, the default): the joint sweep is split into
//! tasks by ranges of the grid index of its outermost joint with more than one value (a
//! fixed split into 64 ranges, whatever the thread count), each task with its
//! own occupancy grid, radial bins or angle masks, merged by OR (sample counts by sum);
//! the symmetric rasterisation and the closed-form dexterity tests run by rows of cells.
//! Each task computes its samples exactly as the serial odometer does (the same products
//! of the same tabulated factors), and OR and integer sums do not depend on the order,
//! so the result equals the serial one bit for bit. On a one-thread pool it is the serial
//! computation.
//!

use std::f64::consts::PI;

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;
use rpr_dh::{JointKind, Robot};

use crate::boundary::{signed_area, trace};
use crate::data::KinData;
use crate::error::KinError;
use crate::planar::PlanarModel;
use crate::pose::{PlanarPose, wrap_angle};

/// Options of the workspace computations.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceOptions {
    /// Cells along the longer side of the bounding box (default 256). The sweep's cost grows
    /// as resolution^dof (resolution^(dof-1) with the symmetry shortcut).
    pub resolution: usize,
    /// Most joint samples of the sweep (default 20 million); past it the joint steps grow
    /// (and the region may get sampling holes).
    pub max_samples: usize,
    /// Dexterous workspace without a closed form: angle tolerance, rad (default 0.05).
    pub angle_tolerance: f64,
    /// Use the rotational symmetry when the first joint is revolute with a full turn of
    /// range (default true): sweep the other joints once and rotate (see the module docs).
    pub exploit_symmetry: bool,
    /// Split the work across rayon's current thread pool (default true): the joint sweep by
    /// ranges of one joint's grid index, the cell tests by rows. The result equals the
    /// serial one (`false`) exactly; see "Parallel" in the module docs.
    pub parallel: bool,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            resolution: 256,
            max_samples: 20_000_000,
            angle_tolerance: 0.05,
            exploit_symmetry: true,
            parallel: true,
        }
    }
}

/// Progress of a running [`workspace_analysis_with_progress`], readable from another thread
/// (a progress bar): joint samples evaluated so far and the total expected (both grow as
/// the passes are planned; `done <= total` once a pass has started).
#[derive(Debug, Default)]
pub struct SweepProgress {
    /// Joint samples evaluated.
    pub done: AtomicU64,
    /// Joint samples planned.
    pub total: AtomicU64,
}

/// The least work [`workspace_analysis`] does for `robot`, in joint evaluations: its coarse
/// pre-pass takes two values of each of the `m` joints with a range of motion, `2^m`
/// samples of `m` joints each, `m 2^m`. More than `WorkspaceOptions::max_samples` is
/// refused with [`KinError::TooCostly`] before any work (from about 20 moving joints with
/// the default cap), so the time stays bounded; below it the whole analysis takes at most
/// a few times `max_samples` joint evaluations.
///
/// ```
/// let robot = rpr_dh::Robot::report_arm();
/// assert_eq!(rpr_kin::workspace_min_samples(&robot).unwrap(), 24.0); // 3 joints x 2^3
/// ```
pub fn workspace_min_samples(robot: &Robot) -> Result<f64, KinError> {
    let mut moving = 0;
    for i in 0..robot.dof() {
        let (lo, hi) = joint_range(robot, i)?;
        if hi > lo {
            moving += 1;
        }
    }
    Ok(moving as f64 * 2f64.powi(moving))
}

/// How a dexterous region was decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DexterityMethod {
    /// Exact test of each cell centre with the closed-form inverse.
    ClosedForm,
    /// Sampled joint grid with an angle tolerance.
    Sampled,
}

/// A region of the base x-y plane on a square grid (cell size `cell`, m).
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// Lower-left corner of the grid (x, y), m.
    pub origin: [f64; 2],
    /// Cell size, m.
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Occupancy, row-major: cell (ix, iy) is `occupied[iy * nx + ix]`.
    pub occupied: Vec<bool>,
    /// Occupied area, m².
    pub area: f64,
    /// Bounding box of the occupied cells: [x_min, y_min, x_max, y_max], m (zeros when empty).
    pub bounds: [f64; 4],
    /// Closed boundary polylines (last vertex joins the first), m: outer outlines
    /// counter-clockwise, holes clockwise, largest first.
    pub boundary: Vec<Vec<[f64; 2]>>,
    /// Joint samples evaluated (reachable sweep) or cell tests made (dexterous, closed form).
    pub samples: usize,
}

impl Region {
    /// Centre of cell (ix, iy), m.
    pub fn cell_centre(&self, ix: usize, iy: usize) -> [f64; 2] {
        [self.origin[0] + (ix as f64 + 0.5) * self.cell, self.origin[1] + (iy as f64 + 0.5) * self.cell]
    }

    /// Centres of the occupied cells, m (for scatter plots).
    pub fn points(&self) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        for iy in 0..self.ny {
            for ix in 0..self.nx {
                if self.occupied[iy * self.nx + ix] {
                    v.push(self.cell_centre(ix, iy));
                }
            }
        }
        v
    }

    /// True when the point (x, y) lies in an occupied cell.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let fx = (x - self.origin[0]) / self.cell;
        let fy = (y - self.origin[1]) / self.cell;
        if !(fx >= 0.0 && fy >= 0.0) {
            return false;
        }
        let (ix, iy) = (fx as usize, fy as usize);
        ix < self.nx && iy < self.ny && self.occupied[iy * self.nx + ix]
    }

    fn finish(
        origin: [f64; 2],
        cell: f64,
        nx: usize,
        ny: usize,
        occupied: Vec<bool>,
        samples: usize,
    ) -> Region {
        let count = occupied.iter().filter(|&&b| b).count();
        let (mut lo, mut hi) = ([usize::MAX; 2], [0usize; 2]);
        for iy in 0..ny {
            for ix in 0..nx {
                if occupied[iy * nx + ix] {
                    lo = [lo[0].min(ix), lo[1].min(iy)];
                    hi = [hi[0].max(ix + 1), hi[1].max(iy + 1)];
                }
            }
        }
        let bounds = if count == 0 {
            [0.0; 4]
        } else {
            [
                origin[0] + lo[0] as f64 * cell,
                origin[1] + lo[1] as f64 * cell,
                origin[0] + hi[0] as f64 * cell,
                origin[1] + hi[1] as f64 * cell,
            ]
        };
        let mut boundary: Vec<Vec<[f64; 2]>> = trace(&occupied, nx, ny)
            .into_iter()
            .map(|l| {
                l.into_iter()
                    .map(|(i, j)| [origin[0] + i as f64 * cell, origin[1] + j as f64 * cell])
                    .collect()
            })
            .collect();
        boundary.sort_by(|a, b| signed_area(b).abs().total_cmp(&signed_area(a).abs()));
        Region { origin, cell, nx, ny, occupied, area: count as f64 * cell * cell, bounds, boundary, samples }
    }
}

/// The reachable and (optionally) dexterous workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceAnalysis {
    /// Every tool point reachable within the joint limits.
    pub reachable: Region,
    /// Points reachable at every requested tool angle (`None` when none were asked).
    pub dexterous: Option<Region>,
    /// The tool angles of the dexterous workspace, rad.
    pub phis: Vec<f64>,
    /// How the dexterous workspace was decided.
    pub dexterity_method: Option<DexterityMethod>,
}

/// 2-D rigid transform (rotation c, s; translation t).
#[derive(Debug, Clone, Copy)]
struct G2 {
    c: f64,
    s: f64,
    t: [f64; 2],
}

impl G2 {
    const ID: G2 = G2 { c: 1.0, s: 0.0, t: [0.0, 0.0] };
    #[inline(always)]
    fn then(&self, o: &G2) -> G2 {
        G2 {
            c: self.c * o.c - self.s * o.s,
            s: self.s * o.c + self.c * o.s,
            t: [self.c * o.t[0] - self.s * o.t[1] + self.t[0], self.s * o.t[0] + self.c * o.t[1] + self.t[1]],
        }
    }
    #[inline(always)]
    fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        [self.c * p[0] - self.s * p[1] + self.t[0], self.s * p[0] + self.c * p[1] + self.t[1]]
    }
}

/// The factor of joint j at value q: rotation by s q about v, or translation q u.
fn factor(j: &crate::planar::PlanarJoint, q: f64) -> G2 {
    match j.kind {
        JointKind::Revolute => {
            let (s, c) = (j.s * q).sin_cos();
            let v = j.v;
            G2 { c, s, t: [v[0] - (c * v[0] - s * v[1]), v[1] - (s * v[0] + c * v[1])] }
        }
        JointKind::Prismatic => G2 { c: 1.0, s: 0.0, t: [q * j.v[0], q * j.v[1]] },
    }
}

/// Ranges of the sweep's split joint per parallel task (see "Parallel" in the module docs).
const SWEEP_TASKS: usize = 64;

/// The joint grid of a sweep with its factors tabulated once: one list per joint.
struct Grid<'m> {
    model: &'m PlanarModel,
    tables: Vec<Vec<G2>>,
    phis: Vec<Vec<f64>>,
}

impl<'m> Grid<'m> {
    fn new(model: &'m PlanarModel, values: &[Vec<f64>]) -> Grid<'m> {
        let tables = values
            .iter()
            .zip(&model.joints)
            .map(|(vs, j)| vs.iter().map(|&q| factor(j, q)).collect())
            .collect();
        let phis =
            values.iter().zip(&model.joints).map(|(vs, j)| vs.iter().map(|&q| j.s * q).collect()).collect();
        Grid { model, tables, phis }
    }

    /// The outermost joint with more than one grid value (the last joint if none): the
    /// sweep is split along its index.
    fn split_joint(&self) -> usize {
        let last = self.tables.len() - 1;
        self.tables.iter().position(|t| t.len() > 1).unwrap_or(last)
    }

    /// Calls `f(point, phi)` for each sample whose split-joint index lies in `range` (all
    /// joints before the split joint have one value), in odometer order; returns the count.
    fn sweep_part(&self, range: std::ops::Range<usize>, mut f: impl FnMut([f64; 2], f64)) -> usize {
        let (tables, phis, model) = (&self.tables, &self.phis, self.model);
        let n = tables.len();
        let split = self.split_joint();
        let last = n - 1;
        if range.is_empty() {
            return 0;
        }
        let mut idx = vec![0usize; n];
        idx[split] = range.start;
        let mut prefix = vec![G2::ID; n + 1];
        let mut phi_prefix = vec![model.phi0; n + 1];
        for k in 0..n {
            prefix[k + 1] = prefix[k].then(&tables[k][idx[k]]);
            phi_prefix[k + 1] = phi_prefix[k] + phis[k][idx[k]];
        }
        let inner = if split == last { range.clone() } else { 0..tables[last].len() };
        let mut count = 0;
        loop {
            // innermost joint: run through its table
            let base = prefix[last];
            let pbase = phi_prefix[last];
            for (g, dphi) in tables[last][inner.clone()].iter().zip(&phis[last][inner.clone()]) {
                f(base.then(g).apply(model.p0), pbase + dphi);
            }
            count += inner.len();
            // odometer over the outer joints, down to the split joint
            let mut k = last;
            loop {
                if k == split {
                    return count;
                }
                k -= 1;
                idx[k] += 1;
                let end = if k == split { range.end } else { tables[k].len() };
                if idx[k] < end {
                    break;
                }
                idx[k] = 0;
            }
            for m in k..last {
                prefix[m + 1] = prefix[m].then(&tables[m][idx[m]]);
                phi_prefix[m + 1] = phi_prefix[m] + phis[m][idx[m]];
            }
        }
    }

    /// Sweeps the whole grid into a state `S`: serially into one `init()`, or (`parallel`)
    /// in `SWEEP_TASKS` ranges of the split joint, each into its own state, merged by
    /// `merge`, which must not depend on the order (OR, sums). Returns the state and the
    /// sample count.
    fn sweep<S: Send>(
        &self,
        parallel: bool,
        progress: &SweepProgress,
        init: impl Fn() -> S + Sync,
        visit: impl Fn(&mut S, [f64; 2], f64) + Sync,
        merge: impl Fn(&mut S, S) + Sync,
    ) -> (S, usize) {
        let len = self.tables[self.split_joint()].len();
        let per = len.div_ceil(SWEEP_TASKS).max(1);
        if !parallel || len < 2 || rayon::current_num_threads() < 2 {
            // The same odometer order as one pass, in pieces to report progress.
            let mut s = init();
            let mut count = 0;
            for task in 0..len.div_ceil(per) {
                let c =
                    self.sweep_part(task * per..((task + 1) * per).min(len), |p, phi| visit(&mut s, p, phi));
                progress.done.fetch_add(c as u64, Ordering::Relaxed);
                count += c;
            }
            return (s, count);
        }
        (0..len.div_ceil(per))
            .into_par_iter()
            .fold(
                || (init(), 0usize),
                |(mut s, count), task| {
                    let range = task * per..((task + 1) * per).min(len);
                    let c = self.sweep_part(range, |p, phi| visit(&mut s, p, phi));
                    progress.done.fetch_add(c as u64, Ordering::Relaxed);
                    (s, count + c)
                },
            )
            .reduce_with(|(mut a, ca), (b, cb)| {
                merge(&mut a, b);
                (a, ca + cb)
            })
            .unwrap_or_else(|| (init(), 0))
    }
}

/// `a |= b` element by element (the merge of occupancy grids and bins).
fn or_into(a: &mut [bool], b: Vec<bool>) {
    for (x, y) in a.iter_mut().zip(b) {
        *x |= y;
    }
}

fn joint_range(robot: &Robot, i: usize) -> Result<(f64, f64), KinError> {
    let j = robot.joint(i);
    match j.kind {
        JointKind::Revolute => {
            let lo = if j.limits.lower.is_finite() { j.limits.lower } else { -PI };
            let hi = if j.limits.upper.is_finite() { j.limits.upper } else { PI };
            Ok((lo.max(hi - 2.0 * PI), hi))
        }
        JointKind::Prismatic => {
            if j.limits.lower.is_finite() && j.limits.upper.is_finite() {
                Ok((j.limits.lower, j.limits.upper))
            } else {
                Err(KinError::BadOption {
                    name: "joint limits",
                    value: if j.limits.lower.is_finite() { j.limits.upper } else { j.limits.lower },
                    rule: "a prismatic joint needs finite limits for a bounded workspace",
                })
            }
        }
    }
}

fn linspace(lo: f64, hi: f64, m: usize) -> Vec<f64> {
    if m <= 1 || hi <= lo {
        return vec![0.5 * (lo + hi)];
    }
    (0..m).map(|k| lo + (hi - lo) * k as f64 / (m - 1) as f64).collect()
}

/// The reachable workspace of a planar arm's tool point, and the dexterous workspace for
/// the tool angles `phis` (empty: none). See the module docs for the method and resolution.
///
/// Errors: [`KinError::NotPlanar`]; [`KinError::BadOption`] for a zero resolution, a bad
/// angle tolerance, non-finite phis or an unbounded prismatic joint.
///
/// ```
/// use rpr_kin::{WorkspaceOptions, workspace_analysis};
/// let robot = rpr_dh::Robot::report_arm();
/// let opts = WorkspaceOptions { resolution: 64, ..Default::default() };
/// let ws = workspace_analysis(&robot, &[0.0, std::f64::consts::FRAC_PI_2], &opts).unwrap();
/// // The arm reaches a disc of radius l3 + sqrt(l1^2 + 6^2) = 6.853 m.
/// let r = 0.8 + (0.64f64 + 36.0).sqrt();
/// assert!((ws.reachable.area / (std::f64::consts::PI * r * r) - 1.0).abs() < 0.06);
/// assert!(ws.dexterous.unwrap().area < ws.reachable.area);
/// ```
pub fn workspace_analysis(
    robot: &Robot,
    phis: &[f64],
    opts: &WorkspaceOptions,
) -> Result<WorkspaceAnalysis, KinError> {
    workspace_analysis_with_progress(robot, phis, opts, &SweepProgress::default())
}

/// [`workspace_analysis`], counting the joint samples evaluated into `progress` as it goes
/// (for a progress bar on another thread). The result is the same.
///
/// Errors: those of [`workspace_analysis`], and [`KinError::TooCostly`] (before any work)
/// when even two values per moving joint exceed `opts.max_samples`
/// ([`workspace_min_samples`]): a long arm's joint grid grows as 2^dof at least.
pub fn workspace_analysis_with_progress(
    robot: &Robot,
    phis: &[f64],
    opts: &WorkspaceOptions,
    progress: &SweepProgress,
) -> Result<WorkspaceAnalysis, KinError> {
    check_options(phis, opts)?;
    let ws = KinData::new(robot);
    let model = ws.planar_model()?.clone();
    let n = robot.dof();
    let ranges: Vec<(f64, f64)> = (0..n).map(|i| joint_range(robot, i)).collect::<Result<_, _>>()?;
    let needed = workspace_min_samples(robot)?;
    if needed > opts.max_samples as f64 {
        let moving = ranges.iter().filter(|(lo, hi)| hi > lo).count();
        return Err(KinError::TooCostly { joints: n, moving, needed, max: opts.max_samples });
    }
    let coarse = coarse_pass(&model, &ranges, progress);
    // Margins: half a coarse step of every joint, levers padded by 10% plus that margin.
    let margin = coarse.margin(&model, &ranges);
    let lever: Vec<f64> = coarse.lever.iter().map(|l| l * 1.1 + margin).collect();
    let raster = Raster::around(coarse.bb, margin, opts.resolution);
    let counts = fine_counts(&model, &ranges, &lever, raster.cell, opts.max_samples);
    let values: Vec<Vec<f64>> =
        ranges.iter().zip(&counts).map(|(&(lo, hi), &m)| linspace(lo, hi, m)).collect();

    // Sampled dexterity: per cell, a bit per tool angle met by some sample in it.
    let with_dex = ws.rpr_arm().is_none() && !phis.is_empty();
    let full_turn =
        model.joints[0].kind == JointKind::Revolute && ranges[0].1 - ranges[0].0 >= 2.0 * PI - 1e-12;
    if opts.exploit_symmetry && full_turn && !with_dex {
        let reachable = symmetric_sweep(&model, &ranges, &counts, &values, &raster, opts, progress);
        let (dexterous, method) = dexterous_closed_form(&ws, &reachable, phis, opts.parallel);
        return Ok(WorkspaceAnalysis { reachable, dexterous, phis: phis.to_vec(), dexterity_method: method });
    }
    let (reachable, dex) = full_sweep(&model, &values, &raster, phis, with_dex, opts, progress);
    let (dexterous, method) = match dex {
        Some(dex) => (Some(dex), Some(DexterityMethod::Sampled)),
        None => dexterous_closed_form(&ws, &reachable, phis, opts.parallel),
    };
    Ok(WorkspaceAnalysis { reachable, dexterous, phis: phis.to_vec(), dexterity_method: method })
}

/// The option checks of [`workspace_analysis`].
fn check_options(phis: &[f64], opts: &WorkspaceOptions) -> Result<(), KinError> {
    if opts.resolution == 0 || opts.resolution > 8192 {
        return Err(KinError::BadOption {
            name: "resolution",
            value: opts.resolution as f64,
            rule: "must be 1..=8192",
        });
    }
    if opts.angle_tolerance.is_nan() || opts.angle_tolerance <= 0.0 {
        return Err(KinError::BadOption {
            name: "angle_tolerance",
            value: opts.angle_tolerance,
            rule: "must be > 0",
        });
    }
    if phis.len() > 64 {
        return Err(KinError::BadOption {
            name: "phis",
            value: phis.len() as f64,
            rule: "at most 64 tool angles",
        });
    }
    if let Some(&bad) = phis.iter().find(|p| !p.is_finite()) {
        return Err(KinError::BadOption { name: "phis", value: bad, rule: "tool angles must be finite" });
    }
    Ok(())
}

/// What the coarse pass found: the tool's bounding box and each revolute joint's largest
/// lever arm.
struct Coarse {
    /// Values per joint of the coarse grid.
    per_joint: usize,
    /// [x min, y min, x max, y max] of the tool positions met.
    bb: [f64; 4],
    /// Per joint, the largest distance from its centre to the tool (0 for prismatic ones).
    lever: Vec<f64>,
}

/// Coarse pass (about 20 000 samples): bounding box and each revolute joint's largest lever arm.
fn coarse_pass(model: &PlanarModel, ranges: &[(f64, f64)], progress: &SweepProgress) -> Coarse {
    let n = ranges.len();
    let coarse = ((20_000f64).powf(1.0 / n as f64).floor() as usize).max(2);
    let cvals: Vec<Vec<f64>> = ranges.iter().map(|&(lo, hi)| linspace(lo, hi, coarse)).collect();
    let coarse_count: u64 = cvals.iter().map(|v| v.len() as u64).product();
    progress.total.fetch_add(coarse_count, Ordering::Relaxed);
    let mut bb = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    let mut lever = vec![0.0f64; n];
    let mut pc = vec![[0.0; 2]; n];
    let mut q = vec![0.0; n];
    let mut idx = vec![0usize; n];
    loop {
        for i in 0..n {
            q[i] = cvals[i][idx[i]];
        }
        let p = model.eval(&q, Some(&mut pc));
        bb = [bb[0].min(p.x), bb[1].min(p.y), bb[2].max(p.x), bb[3].max(p.y)];
        for i in 0..n {
            if model.joints[i].kind == JointKind::Revolute {
                lever[i] = lever[i].max((p.x - pc[i][0]).hypot(p.y - pc[i][1]));
            }
        }
        let mut k = n;
        loop {
            if k == 0 {
                break;
            }
            k -= 1;
            idx[k] += 1;
            if idx[k] < cvals[k].len() {
                break;
            }
            idx[k] = 0;
        }
        if idx.iter().all(|&v| v == 0) {
            break;
        }
    }
    progress.done.fetch_add(coarse_count, Ordering::Relaxed);
    Coarse { per_joint: coarse, bb, lever }
}

impl Coarse {
    /// Half a coarse step of every joint, as tool motion.
    fn margin(&self, model: &PlanarModel, ranges: &[(f64, f64)]) -> f64 {
        (0..ranges.len())
            .map(|i| {
                let step = (ranges[i].1 - ranges[i].0) / (self.per_joint - 1) as f64;
                match model.joints[i].kind {
                    JointKind::Revolute => 0.5 * step * self.lever[i] * 1.1,
                    JointKind::Prismatic => 0.5 * step,
                }
            })
            .sum()
    }
}

/// The occupancy raster: square cells of side `cell` from the corner (x0, y0), `nx` by `ny`.
struct Raster {
    x0: f64,
    y0: f64,
    cell: f64,
    /// 1 / cell.
    inv: f64,
    nx: usize,
    ny: usize,
}

impl Raster {
    /// The raster over the bounding box `bb` grown by `margin` on every side, `resolution`
    /// cells across its larger side.
    fn around(bb: [f64; 4], margin: f64, resolution: usize) -> Raster {
        let (x0, y0) = (bb[0] - margin, bb[1] - margin);
        let span = (bb[2] - bb[0]).max(bb[3] - bb[1]) + 2.0 * margin;
        let span = if span > 0.0 { span } else { 1e-3 };
        let cell = span / resolution as f64;
        let nx = (((bb[2] + margin - x0) / cell).ceil() as usize).clamp(1, resolution + 1);
        let ny = (((bb[3] + margin - y0) / cell).ceil() as usize).clamp(1, resolution + 1);
        Raster { x0, y0, cell, inv: 1.0 / cell, nx, ny }
    }

    /// The cell (row-major index) holding `p`, if any.
    fn cell_of(&self, p: [f64; 2]) -> Option<usize> {
        let fx = (p[0] - self.x0) * self.inv;
        let fy = (p[1] - self.y0) * self.inv;
        if fx >= 0.0 && fy >= 0.0 && (fx as usize) < self.nx && (fy as usize) < self.ny {
            Some(fy as usize * self.nx + fx as usize)
        } else {
            None
        }
    }

    fn region(&self, occ: Vec<bool>, samples: usize) -> Region {
        Region::finish([self.x0, self.y0], self.cell, self.nx, self.ny, occ, samples)
    }
}

/// Fine joint steps: at most 0.7 cell of tool motion per step (`lever`: each revolute
/// joint's padded lever arm), coarser until the sample cap holds (two values per moving joint
/// always fit: checked before).
fn fine_counts(
    model: &PlanarModel,
    ranges: &[(f64, f64)],
    lever: &[f64],
    cell: f64,
    max_samples: usize,
) -> Vec<usize> {
    let mut counts: Vec<usize> = (0..ranges.len())
        .map(|i| {
            let len = ranges[i].1 - ranges[i].0;
            let per = match model.joints[i].kind {
                JointKind::Revolute => lever[i],
                JointKind::Prismatic => 1.0,
            };
            if len > 0.0 { ((len * per / (0.7 * cell)).ceil() as usize + 1).max(2) } else { 1 }
        })
        .collect();
    while counts.iter().map(|&c| c as f64).product::<f64>() > max_samples as f64
        && counts.iter().any(|&c| c > 2)
    {
        for c in counts.iter_mut().filter(|c| **c > 2) {
            *c = (*c * 9 / 10).max(2);
        }
    }
    counts
}

/// The reachable region of an arm whose first joint turns fully: joints 2..n are swept at
/// q1 = its lower limit, the distances from joint 1's centre they reach are binned, and a
/// cell is reachable when some reached distance falls within its nearest and farthest
/// point from that centre.
fn symmetric_sweep(
    model: &PlanarModel,
    ranges: &[(f64, f64)],
    counts: &[usize],
    values: &[Vec<f64>],
    r: &Raster,
    opts: &WorkspaceOptions,
    progress: &SweepProgress,
) -> Region {
    let c1 = model.joints[0].v;
    // Radial bins a quarter cell wide, swept with steps four times finer so that no
    // bin between reached ones is skipped.
    const FINE: f64 = 4.0;
    let mut sub: Vec<Vec<f64>> = (0..ranges.len())
        .map(|i| {
            if i == 0 {
                vec![ranges[0].0]
            } else {
                linspace(ranges[i].0, ranges[i].1, (counts[i] - 1) * FINE as usize + 1)
            }
        })
        .collect();
    if sub.iter().map(|v| v.len() as f64).product::<f64>() > opts.max_samples as f64 {
        sub = values.to_vec();
        sub[0] = vec![ranges[0].0];
    }
    let binv = r.inv * FINE;
    let rmax = (0..4)
        .map(|k| {
            let (cx, cy) = (
                r.x0 + if k & 1 == 0 { 0.0 } else { r.nx as f64 * r.cell },
                r.y0 + if k < 2 { 0.0 } else { r.ny as f64 * r.cell },
            );
            (cx - c1[0]).hypot(cy - c1[1])
        })
        .fold(0.0, f64::max);
    let nb = (rmax * binv).ceil() as usize + 2;
    let grid = Grid::new(model, &sub);
    progress.total.fetch_add(sub.iter().map(|v| v.len() as u64).product(), Ordering::Relaxed);
    let (bins, samples) = grid.sweep(
        opts.parallel,
        progress,
        || vec![false; nb],
        |bins, p, _| {
            let b = ((p[0] - c1[0]).hypot(p[1] - c1[1]) * binv) as usize;
            if b < nb {
                bins[b] = true;
            }
        },
        |a, b| or_into(a, b),
    );
    // prefix counts of reached bins
    let mut pre = vec![0u32; nb + 1];
    for b in 0..nb {
        pre[b + 1] = pre[b] + bins[b] as u32;
    }
    // The distance from c1 of the point of [a, b] nearest to 0 (0 when it holds 0).
    let near = |a: f64, b: f64| {
        if a > 0.0 {
            a
        } else if b < 0.0 {
            b
        } else {
            0.0
        }
    };
    let raster_row = |iy: usize, row: &mut [bool]| {
        for (ix, cell_occupied) in row.iter_mut().enumerate() {
            let (xa, ya) = (r.x0 + ix as f64 * r.cell - c1[0], r.y0 + iy as f64 * r.cell - c1[1]);
            let (xb, yb) = (xa + r.cell, ya + r.cell);
            let farx = xa.abs().max(xb.abs());
            let fary = ya.abs().max(yb.abs());
            let lo = ((near(xa, xb).hypot(near(ya, yb)) * binv) as usize).min(nb);
            let hi = ((farx.hypot(fary) * binv) as usize + 1).min(nb);
            *cell_occupied = pre[hi] > pre[lo];
        }
    };
    let mut occ = vec![false; r.nx * r.ny];
    by_rows(opts.parallel, &mut occ, r.nx, |iy, row| {
        raster_row(iy, row);
        0
    });
    r.region(occ, samples)
}

/// The reachable region from every sample of the joint grid `values`, and with `with_dex`
/// the sampled dexterous region: the cells where every tool angle of `phis` is met to within
/// `opts.angle_tolerance` by some sample.
fn full_sweep(
    model: &PlanarModel,
    values: &[Vec<f64>],
    r: &Raster,
    phis: &[f64],
    with_dex: bool,
    opts: &WorkspaceOptions,
    progress: &SweepProgress,
) -> (Region, Option<Region>) {
    let wrapped: Vec<f64> = phis.iter().map(|&p| wrap_angle(p)).collect();
    let cells = r.nx * r.ny;
    let grid = Grid::new(model, values);
    progress.total.fetch_add(values.iter().map(|v| v.len() as u64).product(), Ordering::Relaxed);
    let ((occ, dex_hits), samples) = grid.sweep(
        opts.parallel,
        progress,
        || (vec![false; cells], if with_dex { vec![0u64; cells] } else { Vec::new() }),
        |(occ, dex_hits), p, phi| {
            if let Some(c) = r.cell_of(p) {
                occ[c] = true;
                if with_dex {
                    let ph = wrap_angle(phi);
                    for (k, &t) in wrapped.iter().enumerate() {
                        if wrap_angle(ph - t).abs() <= opts.angle_tolerance {
                            dex_hits[c] |= 1 << k;
                        }
                    }
                }
            }
        },
        |(occ, hits), (o, h)| {
            or_into(occ, o);
            for (x, y) in hits.iter_mut().zip(h) {
                *x |= y;
            }
        },
    );
    let reachable = r.region(occ, samples);
    let dexterous = with_dex.then(|| {
        let nphi = phis.len();
        let full: u64 = if nphi >= 64 { u64::MAX } else { (1u64 << nphi) - 1 };
        r.region(dex_hits.iter().map(|&h| h & full == full).collect(), samples)
    });
    (reachable, dexterous)
}

/// Calls `row(iy, cells)` for each row of the row-major grid `grid` (`nx` cells wide),
/// across rayon's current pool when `parallel`, and returns the sum of what the rows
/// return. Each row is its own, so the result does not depend on the split.
fn by_rows(
    parallel: bool,
    grid: &mut [bool],
    nx: usize,
    row: impl Fn(usize, &mut [bool]) -> usize + Sync,
) -> usize {
    if parallel && rayon::current_num_threads() > 1 {
        grid.par_chunks_mut(nx).enumerate().map(|(iy, r)| row(iy, r)).sum()
    } else {
        grid.chunks_mut(nx).enumerate().map(|(iy, r)| row(iy, r)).sum()
    }
}

/// The dexterous region by exact closed-form tests of each reachable cell's centre
/// (`None` when no angles were asked or the arm has no closed form); by rows across
/// rayon's pool when `parallel`.
fn dexterous_closed_form(
    ws: &KinData,
    reachable: &Region,
    phis: &[f64],
    parallel: bool,
) -> (Option<Region>, Option<DexterityMethod>) {
    let Some(arm) = ws.rpr_arm() else { return (None, None) };
    if phis.is_empty() {
        return (None, None);
    }
    let (nx, ny) = (reachable.nx, reachable.ny);
    let mut dex = vec![false; nx * ny];
    let tests = by_rows(parallel, &mut dex, nx, |iy, row| {
        let mut tests = 0;
        for (ix, dexterous) in row.iter_mut().enumerate() {
            if !reachable.occupied[iy * nx + ix] {
                continue;
            }
            let c = reachable.cell_centre(ix, iy);
            *dexterous = phis.iter().all(|&phi| {
                tests += 1;
                arm.solve(PlanarPose::new(c[0], c[1], phi)).is_ok_and(|s| s.iter().any(|b| b.within_limits))
            });
        }
        tests
    });
    (
        Some(Region::finish(reachable.origin, reachable.cell, nx, ny, dex, tests)),
        Some(DexterityMethod::ClosedForm),
    )
}
