//! The sampled data of one motion, gathered once in one streaming pass and shared by every
//! figure and table, in bounded memory whatever the sample count.
//!
//! [`Collector`] takes the samples in time order and keeps:
//! - the exact peaks and ranges of every joint quantity, from every sample;
//! - each plotted series (q, qd, qdd, tau of each joint against t, and the tool path)
//!   through a [`Decimator`]: every point up to [`KEEP_ALL`], else the first, last, min and
//!   max of each of [`COLUMNS`](crate::svg::decimate::COLUMNS) time columns, which draws the same figure;
//! - whole samples: every one when the motion has at most [`KEEP_ALL`] samples, else the
//!   sample nearest each snapshot time ([`SNAPSHOT_TIMES`]), which is all the arm drawings,
//!   animations and tables look at.
//!
//! Memory is O(dof x `COLUMNS`), about 300 kB per plotted series, never O(samples).

use crate::svg::decimate::{Decimator, KEEP_ALL};

/// The snapshot times of a decimated motion, as fractions of its span: the arm drawings of
/// the path figures (3 and 5 instants), the animation's 120 frames and the summary's
/// "moving" state at a quarter of the motion. The errata's state at t = 0.5 s and the start
/// are kept too. (Read by no code: it states, in one place, the times `snapshot_indices` and
/// the decimation keep.)
#[allow(dead_code)]
pub const SNAPSHOT_TIMES: &str = "k/2, k/4, k/119 and 1/4 of the span; t = 0.5 s";

/// Frames of an animation (at most).
pub const ANIMATION_FRAMES: usize = 120;

/// A joint quantity of a motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Joint positions (rad or m).
    Q = 0,
    /// Joint velocities.
    Qd = 1,
    /// Joint accelerations.
    Qdd = 2,
    /// Joint torques (N m) or forces (N), RNEA.
    Tau = 3,
}

/// The largest |value| of one joint's column and when it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The value with the largest magnitude (signed).
    pub value: f64,
    /// When, s.
    pub t: f64,
}

/// The data of one motion (a scenario run through rpr-traj). At a time where the
/// acceleration jumps (a via point where the report stops) there are two samples, left
/// and right.
#[derive(Debug, Clone, Default)]
pub struct MotionData {
    /// Short name (file stem), e.g. `pick-place`.
    pub name: String,
    /// The scenario's title.
    pub title: String,
    /// Time, s, of the kept samples: every sample when the motion has at most
    /// [`KEEP_ALL`], else those nearest the snapshot times (see the module docs).
    pub t: Vec<f64>,
    /// Planar pose (x m, y m, phi rad) of each kept sample.
    pub pose: Vec<[f64; 3]>,
    /// Joint positions per kept sample.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities per kept sample.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations per kept sample.
    pub qdd: Vec<Vec<f64>>,
    /// Joint torques (N m) / forces (N) per kept sample.
    pub tau: Vec<Vec<f64>>,
    /// Times of the segment boundaries (via points).
    pub breakpoints: Vec<f64>,
    count: usize,
    span: (f64, f64),
    dof: usize,
    /// Per quantity and joint (`4 j + quantity`): the plotted series (t, value).
    series: Vec<Vec<(f64, f64)>>,
    path: Vec<(f64, f64)>,
    /// Per quantity and joint: the exact peak |value|.
    peaks: Vec<Peak>,
    /// Per quantity and joint: the exact smallest and largest value.
    ranges: Vec<(f64, f64)>,
}

impl MotionData {
    /// Number of samples of the motion (all of them, not only the kept ones).
    pub fn len(&self) -> usize {
        self.count
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Start and end time.
    pub fn span(&self) -> (f64, f64) {
        self.span
    }

    /// (t, value) points of one joint's quantity for a figure, restricted to
    /// `t0 <= t <= t1`: every sample, or the decimated series (see the module docs).
    pub fn series(&self, what: Quantity, joint: usize, t0: f64, t1: f64) -> Vec<(f64, f64)> {
        self.series[4 * joint + what as usize]
            .iter()
            .filter(|(t, _)| *t >= t0 - 1e-12 && *t <= t1 + 1e-12)
            .copied()
            .collect()
    }

    /// The peak |value| of one joint's quantity over every sample (the first one when it
    /// repeats; 0 at the start for an empty motion).
    pub fn peak(&self, what: Quantity, joint: usize) -> Peak {
        self.peaks[4 * joint + what as usize]
    }

    /// The smallest and largest value of one joint's quantity over every sample.
    pub fn range(&self, what: Quantity, joint: usize) -> (f64, f64) {
        self.ranges[4 * joint + what as usize]
    }

    /// The tool path (x, y) for a figure: every sample, or decimated by time.
    pub fn path(&self) -> Vec<(f64, f64)> {
        self.path.clone()
    }

    /// The index (among the kept samples) of the sample nearest to time `t` (the first of a
    /// left/right pair).
    pub fn index_at(&self, t: f64) -> usize {
        let mut best = 0;
        for (i, ti) in self.t.iter().enumerate() {
            if (ti - t).abs() < (self.t[best] - t).abs() - 1e-12 {
                best = i;
            }
        }
        best
    }

    /// Up to `n` evenly spaced sample indices (first and last included); with a decimated
    /// motion `n` is 2, 3, 5 or [`ANIMATION_FRAMES`] (the snapshot times kept).
    pub fn snapshot_indices(&self, n: usize) -> Vec<usize> {
        let len = self.t.len();
        if len == 0 || n == 0 {
            return Vec::new();
        }
        if n == 1 || len == 1 {
            return vec![0];
        }
        let (t0, t1) = self.span();
        let mut out: Vec<usize> =
            (0..n).map(|k| self.index_at(t0 + (t1 - t0) * k as f64 / (n - 1) as f64)).collect();
        out.dedup();
        out
    }
}

/// One whole sample (kept for drawings and tables).
#[derive(Debug, Clone, Default)]
struct Whole {
    seq: u64,
    t: f64,
    pose: [f64; 3],
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

impl Whole {
    fn set(&mut self, seq: u64, t: f64, pose: [f64; 3], cols: [&[f64]; 4]) {
        self.seq = seq;
        self.t = t;
        self.pose = pose;
        for (dst, src) in [&mut self.q, &mut self.qd, &mut self.qdd, &mut self.tau].into_iter().zip(cols) {
            dst.clear();
            dst.extend_from_slice(src);
        }
    }
}

/// Builds a [`MotionData`] from samples in time order, in one pass, in bounded memory.
#[derive(Debug)]
pub struct Collector {
    data: MotionData,
    dec: Vec<Decimator>,
    path: Decimator,
    /// Every sample, while there are at most KEEP_ALL.
    all: Vec<Whole>,
    /// Snapshot times (sorted) and the sample chosen for each.
    targets: Vec<f64>,
    chosen: Vec<Option<Whole>>,
    next: usize,
    /// The first sample at the latest time seen.
    prev: Option<Whole>,
}

impl Collector {
    /// A collector for a motion of `dof` joints over `[t0, t1]`.
    pub fn new(
        name: &str,
        title: &str,
        dof: usize,
        (t0, t1): (f64, f64),
        breakpoints: Vec<f64>,
    ) -> Collector {
        let span = t1 - t0;
        let mut targets = vec![t0 + 0.25 * span, 0.5];
        for n in [2usize, 3, 5, ANIMATION_FRAMES] {
            targets.extend((0..n).map(|k| t0 + span * k as f64 / (n - 1) as f64));
        }
        targets.sort_by(f64::total_cmp);
        targets.dedup();
        let data = MotionData {
            name: name.to_string(),
            title: title.to_string(),
            breakpoints,
            dof,
            span: (t0, t1),
            peaks: vec![Peak { value: 0.0, t: t0 }; 4 * dof],
            ranges: vec![(f64::INFINITY, f64::NEG_INFINITY); 4 * dof],
            ..MotionData::default()
        };
        Collector {
            data,
            dec: (0..4 * dof).map(|_| Decimator::new(t0, t1)).collect(),
            path: Decimator::new(t0, t1),
            all: Vec::new(),
            chosen: vec![None; targets.len()],
            targets,
            next: 0,
            prev: None,
        }
    }

    /// Adds the next sample: time, pose and q, qd, qdd, tau.
    pub fn push(&mut self, t: f64, pose: [f64; 3], q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) {
        let seq = self.data.count as u64;
        if self.data.count == 0 {
            self.data.span.0 = t;
            for p in &mut self.data.peaks {
                p.t = t;
            }
        }
        self.data.count += 1;
        self.data.span.1 = t;
        let cols = [q, qd, qdd, tau];
        for j in 0..self.data.dof {
            for (w, col) in cols.iter().enumerate() {
                let v = col[j];
                let k = 4 * j + w;
                self.dec[k].push(t, (t, v));
                let peak = &mut self.data.peaks[k];
                if v.abs() > peak.value.abs() {
                    *peak = Peak { value: v, t };
                }
                let r = &mut self.data.ranges[k];
                *r = (r.0.min(v), r.1.max(v));
            }
        }
        self.path.push(t, (pose[0], pose[1]));
        if self.data.count <= KEEP_ALL {
            let mut w = Whole::default();
            w.set(seq, t, pose, cols);
            self.all.push(w);
        } else if !self.all.is_empty() {
            self.all = Vec::new();
        }
        // Snapshots: a target before t is settled between the previous time and this sample.
        while self.next < self.targets.len() && self.targets[self.next] < t {
            let target = self.targets[self.next];
            let take_this = match &self.prev {
                None => true,
                Some(p) => (t - target).abs() < (p.t - target).abs() - 1e-12,
            };
            let pick = if take_this {
                let mut w = Whole::default();
                w.set(seq, t, pose, cols);
                w
            } else {
                self.prev.clone().unwrap_or_default()
            };
            self.chosen[self.next] = Some(pick);
            self.next += 1;
        }
        if self.prev.as_ref().is_none_or(|p| t > p.t) {
            let p = self.prev.get_or_insert_with(Whole::default);
            p.set(seq, t, pose, cols);
        }
    }

    /// The collected data.
    pub fn finish(mut self) -> MotionData {
        let mut d = self.data;
        for k in self.next..self.targets.len() {
            self.chosen[k] = self.prev.clone();
        }
        let kept: Vec<Whole> = if d.count <= KEEP_ALL {
            self.all
        } else {
            let mut v: Vec<Whole> = self.chosen.into_iter().flatten().collect();
            v.sort_by_key(|w| w.seq);
            v.dedup_by_key(|w| w.seq);
            v
        };
        for w in kept {
            d.t.push(w.t);
            d.pose.push(w.pose);
            d.q.push(w.q);
            d.qd.push(w.qd);
            d.qdd.push(w.qdd);
            d.tau.push(w.tau);
        }
        d.series = self.dec.iter().map(Decimator::points).collect();
        d.path = self.path.points();
        if d.count == 0 {
            d.ranges.iter_mut().for_each(|r| *r = (0.0, 0.0));
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::svg::decimate::COLUMNS;

    fn collect(t: &[f64], q: &[f64]) -> MotionData {
        let (t0, t1) = (t[0], *t.last().unwrap());
        let mut c = Collector::new("m", "m", 1, (t0, t1), vec![]);
        for (&t, &q) in t.iter().zip(q) {
            c.push(t, [0.0; 3], &[q], &[2.0 * q], &[0.0], &[-q]);
        }
        c.finish()
    }

    #[test]
    fn peaks_and_series() {
        let d = collect(&[0.0, 0.5, 1.0, 1.0, 2.0], &[0.0, 1.0, -3.0, 2.0, 0.5]);
        assert_eq!(d.peak(Quantity::Q, 0), Peak { value: -3.0, t: 1.0 });
        assert_eq!(d.peak(Quantity::Tau, 0), Peak { value: 3.0, t: 1.0 });
        assert_eq!(d.range(Quantity::Q, 0), (-3.0, 2.0));
        assert_eq!(d.series(Quantity::Q, 0, 0.0, 1.0).len(), 4);
        assert_eq!(d.index_at(1.0), 2);
        assert_eq!(d.snapshot_indices(3), vec![0, 2, 4]);
        assert_eq!(d.dof(), 1);
        assert_eq!(d.len(), 5);
    }

    /// A long motion keeps only the snapshot samples, at the same times as the whole one,
    /// exact peaks, and a decimated series that keeps a one-sample spike and both sides of
    /// a jump.
    #[test]
    fn a_long_motion_is_decimated_but_keeps_peaks_jumps_and_snapshots() {
        let n = 200_001;
        let mut t: Vec<f64> = (0..n).map(|k| k as f64 * 1e-5).collect();
        let mut q: Vec<f64> = t.iter().map(|t| (3.0 * t).sin()).collect();
        q[123_457] = 7.5; // a one-sample spike
        // A jump at t = 1: two samples at one time.
        let at = t.iter().position(|x| *x >= 1.0).unwrap();
        t.insert(at + 1, t[at]);
        q.insert(at + 1, q[at] + 2.0);
        let d = collect(&t, &q);
        assert_eq!(d.len(), n + 1);
        assert_eq!(d.peak(Quantity::Q, 0).value, 7.5);
        let s = d.series(Quantity::Q, 0, 0.0, 2.0);
        assert!(s.len() <= 6 * COLUMNS && s.len() > COLUMNS, "{}", s.len());
        assert!(s.iter().any(|p| p.1 == 7.5), "the spike is drawn");
        assert!(s.iter().any(|p| p.1 == q[at]) && s.iter().any(|p| p.1 == q[at] + 2.0));
        assert!(s.windows(2).all(|w| w[0].0 <= w[1].0), "time order");
        // Snapshots: the same samples as a full index_at over every time.
        let full = |target: f64| {
            let mut best = 0;
            for (i, ti) in t.iter().enumerate() {
                if (ti - target).abs() < (t[best] - target).abs() - 1e-12 {
                    best = i;
                }
            }
            t[best]
        };
        assert!(d.t.len() < 200, "{}", d.t.len());
        for k in [2usize, 3, 5, ANIMATION_FRAMES] {
            let idx = d.snapshot_indices(k);
            assert_eq!(idx.len(), k);
            for (m, i) in idx.iter().enumerate() {
                let target = 2.0 * m as f64 / (k - 1) as f64;
                assert_eq!(d.t[*i], full(target), "n {k} frame {m}");
            }
        }
        assert_eq!(d.t[d.index_at(0.5)], full(0.5));
    }
}
