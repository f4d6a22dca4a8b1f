//! The sampled data of one motion, gathered once and shared by every figure and table.

/// Every sample of one motion (a scenario run through rpr-traj): time, planar pose,
/// q, qd, qdd and the inverse-dynamics torques. At a time where the acceleration
/// jumps (a via point where the report stops) there are two samples, left and right.
#[derive(Debug, Clone, Default)]
pub struct MotionData {
    /// Short name (file stem), e.g. `pick-place`.
    pub name: String,
    /// The scenario's title.
    pub title: String,
    /// Time, s.
    pub t: Vec<f64>,
    /// Planar pose (x m, y m, phi rad).
    pub pose: Vec<[f64; 3]>,
    /// Joint positions per sample.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities per sample.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations per sample.
    pub qdd: Vec<Vec<f64>>,
    /// Joint torques (N m) / forces (N) per sample.
    pub tau: Vec<Vec<f64>>,
    /// Times of the segment boundaries (via points).
    pub breakpoints: Vec<f64>,
}

/// The largest |value| of one joint's column and when it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The value with the largest magnitude (signed).
    pub value: f64,
    /// When, s.
    pub t: f64,
}

impl MotionData {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.q.first().map(Vec::len).unwrap_or(0)
    }

    /// Start and end time.
    pub fn span(&self) -> (f64, f64) {
        (self.t.first().copied().unwrap_or(0.0), self.t.last().copied().unwrap_or(0.0))
    }

    /// (t, `column[joint]`) points of a per-joint quantity, restricted to `t0 <= t <= t1`.
    pub fn series(&self, col: &[Vec<f64>], joint: usize, t0: f64, t1: f64) -> Vec<(f64, f64)> {
        self.t
            .iter()
            .zip(col)
            .filter(|(t, _)| **t >= t0 - 1e-12 && **t <= t1 + 1e-12)
            .map(|(t, v)| (*t, v[joint]))
            .collect()
    }

    /// The peak |value| of a per-joint quantity.
    pub fn peak(&self, col: &[Vec<f64>], joint: usize) -> Peak {
        let mut best = Peak { value: 0.0, t: self.span().0 };
        for (t, v) in self.t.iter().zip(col) {
            if v[joint].abs() > best.value.abs() {
                best = Peak { value: v[joint], t: *t };
            }
        }
        best
    }

    /// The tool path (x, y).
    pub fn path(&self) -> Vec<(f64, f64)> {
        self.pose.iter().map(|p| (p[0], p[1])).collect()
    }

    /// The index of the sample nearest to time `t` (the first of a left/right pair).
    pub fn index_at(&self, t: f64) -> usize {
        let mut best = 0;
        for (i, ti) in self.t.iter().enumerate() {
            if (ti - t).abs() < (self.t[best] - t).abs() - 1e-12 {
                best = i;
            }
        }
        best
    }

    /// Up to `n` evenly spaced sample indices (first and last included).
    pub fn snapshot_indices(&self, n: usize) -> Vec<usize> {
        let len = self.len();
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

#[cfg(test)]
mod tests {
    use super::*;

    fn data() -> MotionData {
        MotionData {
            t: vec![0.0, 0.5, 1.0, 1.0, 2.0],
            q: vec![vec![0.0], vec![1.0], vec![-3.0], vec![2.0], vec![0.5]],
            pose: vec![[0.0; 3]; 5],
            ..MotionData::default()
        }
    }

    #[test]
    fn peaks_and_series() {
        let d = data();
        assert_eq!(d.peak(&d.q, 0), Peak { value: -3.0, t: 1.0 });
        assert_eq!(d.series(&d.q, 0, 0.0, 1.0).len(), 4);
        assert_eq!(d.index_at(1.0), 2);
        assert_eq!(d.snapshot_indices(3), vec![0, 2, 4]);
        assert_eq!(d.dof(), 1);
    }
}
