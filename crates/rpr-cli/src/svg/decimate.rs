//! Streaming decimation of a polyline for a figure: what a plot can show, in bounded
//! memory, whatever the number of samples.
//!
//! A [`Decimator`] takes the points of one series in time order. Up to [`KEEP_ALL`]
//! points it keeps every one (so a short motion is drawn from its own samples, unchanged).
//! Past that it keeps, for each of [`COLUMNS`] equal time columns of the known time range,
//! the first and the last point and the points where each coordinate is smallest and
//! largest (the "M4" rule: first, last, min, max per pixel column), in time order. A plot
//! at most `COLUMNS / 3` pixels wide (the report's plot areas are 618) then draws the same
//! picture as from every sample: within one column the polyline's vertical extent and its
//! entry and exit points are those of the full series, so peaks, torque spikes and the
//! jumps at via points (the two samples at one time) survive, which a plain stride would
//! hide. Memory: at most `6 COLUMNS` points per series (about 300 kB).

/// Series with at most this many points are kept whole.
pub const KEEP_ALL: usize = 8192;

/// Time columns of a decimated series (3.3 per pixel of a 618-pixel-wide plot).
pub const COLUMNS: usize = 2048;

/// One kept point: its sequence number (for time order) and its coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Kept {
    seq: u64,
    p: (f64, f64),
}

/// The extreme points of one column: first, last, and min/max of each coordinate.
#[derive(Debug, Clone, Copy)]
struct Column {
    first: Kept,
    last: Kept,
    min: [Kept; 2],
    max: [Kept; 2],
}

impl Column {
    fn new(k: Kept) -> Column {
        Column { first: k, last: k, min: [k; 2], max: [k; 2] }
    }

    fn add(&mut self, k: Kept) {
        self.last = k;
        for c in 0..2 {
            let v = if c == 0 { k.p.0 } else { k.p.1 };
            let (lo, hi) =
                if c == 0 { (self.min[c].p.0, self.max[c].p.0) } else { (self.min[c].p.1, self.max[c].p.1) };
            // Strict comparisons: the first of equal extremes is kept. NaN never wins.
            if v < lo {
                self.min[c] = k;
            }
            if v > hi {
                self.max[c] = k;
            }
        }
    }
}

/// A streaming min/max-per-column decimator of one series (see the module docs).
#[derive(Debug, Clone)]
pub struct Decimator {
    t0: f64,
    scale: f64,
    seen: u64,
    raw: Vec<(f64, f64)>,
    raw_times: Vec<f64>,
    columns: Vec<Option<Column>>,
}

impl Decimator {
    /// A decimator for points whose time runs over `[t0, t1]` (times outside go to the end
    /// columns).
    pub fn new(t0: f64, t1: f64) -> Decimator {
        let span = t1 - t0;
        let scale = if span.is_finite() && span > 0.0 { COLUMNS as f64 / span } else { 0.0 };
        Decimator { t0, scale, seen: 0, raw: Vec::new(), raw_times: Vec::new(), columns: Vec::new() }
    }

    /// Adds the point `p` of time `t` (times in non-decreasing order).
    pub fn push(&mut self, t: f64, p: (f64, f64)) {
        let seq = self.seen;
        self.seen += 1;
        if self.columns.is_empty() {
            self.raw.push(p);
            self.raw_times.push(t);
            if self.raw.len() <= KEEP_ALL {
                return;
            }
            // Too many: from now on by columns, starting with the points kept so far.
            self.columns = vec![None; COLUMNS];
            let raw = std::mem::take(&mut self.raw);
            let times = std::mem::take(&mut self.raw_times);
            for (k, (q, tq)) in raw.into_iter().zip(times).enumerate() {
                self.insert(tq, Kept { seq: k as u64, p: q });
            }
            return;
        }
        self.insert(t, Kept { seq, p });
    }

    fn insert(&mut self, t: f64, k: Kept) {
        let f = (t - self.t0) * self.scale;
        let c = if f.is_finite() && f > 0.0 { (f as usize).min(COLUMNS - 1) } else { 0 };
        match &mut self.columns[c] {
            Some(col) => col.add(k),
            slot @ None => *slot = Some(Column::new(k)),
        }
    }

    /// Points pushed so far.
    #[cfg(test)]
    pub fn seen(&self) -> u64 {
        self.seen
    }

    /// True when points were dropped (more than [`KEEP_ALL`] were pushed).
    #[cfg(test)]
    pub fn decimated(&self) -> bool {
        !self.columns.is_empty()
    }

    /// The kept points in time order.
    pub fn points(&self) -> Vec<(f64, f64)> {
        if self.columns.is_empty() {
            return self.raw.clone();
        }
        let mut out = Vec::with_capacity(4 * COLUMNS);
        let mut col: Vec<Kept> = Vec::with_capacity(6);
        for c in self.columns.iter().flatten() {
            col.clear();
            col.extend([c.first, c.last, c.min[0], c.max[0], c.min[1], c.max[1]]);
            col.sort_by_key(|k| k.seq);
            col.dedup_by_key(|k| k.seq);
            out.extend(col.iter().map(|k| k.p));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_series_are_kept_whole() {
        let mut d = Decimator::new(0.0, 1.0);
        let pts: Vec<(f64, f64)> = (0..=KEEP_ALL - 1).map(|k| (k as f64, (k as f64).sin())).collect();
        for (k, p) in pts.iter().enumerate() {
            d.push(k as f64 / KEEP_ALL as f64, *p);
        }
        assert!(!d.decimated());
        assert_eq!(d.points(), pts);
    }

    /// A fast circle traced by time: each column keeps the extremes of x and y, so the
    /// drawn path spans the circle's whole bounding box, in time order.
    #[test]
    fn a_path_keeps_each_columns_extremes_in_time_order() {
        let n = 1_000_000;
        let mut d = Decimator::new(0.0, 1.0);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let a = 2.0 * std::f64::consts::PI * 700.0 * t;
            d.push(t, (a.cos(), a.sin()));
        }
        assert!(d.decimated() && d.seen() == n as u64 + 1);
        let p = d.points();
        assert!(p.len() <= 6 * COLUMNS, "{}", p.len());
        let (lo, hi) =
            p.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| (a.min(q.0), b.max(q.0)));
        assert!(lo < -0.999 && hi > 0.999, "{lo} {hi}");
        assert_eq!(p[0], (1.0, 0.0));
    }
}
