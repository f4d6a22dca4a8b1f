//! Text metrics, boxes and label placement for the SVG figures.
//!
//! The figures name `Helvetica, Arial, sans-serif`; browsers without Helvetica or
//! Arial use a metric-compatible face (Liberation Sans on Linux). `char_width`
//! holds those advance widths (em, from Liberation Sans Regular and Bold), and for
//! the characters that face lacks (subscript digits, combining dots) the widths of
//! the usual fallback, DejaVu Sans. A text box spans the font's ascent and descent
//! (`ASCENT`, `DESCENT`), as a browser's `getBBox` does.
//!
//! `Placer` places labels: it keeps the obstacles already drawn (boxes and
//! line segments, in pixels) and tries candidate positions around a label's point,
//! nearest first, keeping the first free one. The writer records every box it
//! placed ([`Placed`]), and the finished SVG carries them in its `<metadata>`, so a
//! test can check the drawn geometry itself.

/// Ascent above the baseline, em (the larger of Liberation Sans and DejaVu Sans).
pub(crate) const ASCENT: f64 = 0.93;
/// Descent below the baseline, em.
pub(crate) const DESCENT: f64 = 0.24;

const ASCII_REGULAR: [f64; 95] = [
    0.278, 0.278, 0.355, 0.556, 0.556, 0.889, 0.667, 0.191, 0.333, 0.333, 0.389, 0.584, 0.278, 0.333, 0.278,
    0.278, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.278, 0.278, 0.584, 0.584,
    0.584, 0.556, 1.015, 0.667, 0.667, 0.722, 0.722, 0.667, 0.611, 0.778, 0.722, 0.278, 0.500, 0.667, 0.556,
    0.833, 0.722, 0.778, 0.667, 0.778, 0.722, 0.667, 0.611, 0.722, 0.667, 0.944, 0.667, 0.667, 0.611, 0.278,
    0.278, 0.278, 0.469, 0.556, 0.333, 0.556, 0.556, 0.500, 0.556, 0.556, 0.278, 0.556, 0.556, 0.222, 0.222,
    0.500, 0.222, 0.833, 0.556, 0.556, 0.556, 0.556, 0.333, 0.500, 0.278, 0.556, 0.500, 0.722, 0.500, 0.500,
    0.500, 0.334, 0.260, 0.334, 0.584,
];
const ASCII_BOLD: [f64; 95] = [
    0.278, 0.333, 0.474, 0.556, 0.556, 0.889, 0.722, 0.238, 0.333, 0.333, 0.389, 0.584, 0.278, 0.333, 0.278,
    0.278, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.556, 0.333, 0.333, 0.584, 0.584,
    0.584, 0.611, 0.975, 0.722, 0.722, 0.722, 0.722, 0.667, 0.611, 0.778, 0.722, 0.278, 0.556, 0.722, 0.611,
    0.833, 0.722, 0.778, 0.667, 0.778, 0.722, 0.667, 0.611, 0.722, 0.667, 0.944, 0.667, 0.667, 0.611, 0.333,
    0.278, 0.333, 0.584, 0.556, 0.333, 0.556, 0.611, 0.556, 0.611, 0.556, 0.333, 0.611, 0.611, 0.278, 0.278,
    0.556, 0.278, 0.889, 0.611, 0.611, 0.611, 0.611, 0.389, 0.556, 0.333, 0.611, 0.556, 0.778, 0.556, 0.556,
    0.500, 0.389, 0.280, 0.389, 0.584,
];

/// True for a combining mark (drawn over the previous character, no advance).
fn combining(c: char) -> bool {
    ('\u{0300}'..='\u{036f}').contains(&c)
}

/// The advance width of `c` in em (regular or bold). Characters outside the
/// table count as 1 em, wider than any the figures use.
pub(crate) fn char_width(c: char, bold: bool) -> f64 {
    let code = c as u32;
    if (32..127).contains(&code) {
        let i = (code - 32) as usize;
        return if bold { ASCII_BOLD[i] } else { ASCII_REGULAR[i] };
    }
    if combining(c) {
        return 0.0;
    }
    let (regular, heavy) = match c {
        '\u{00b0}' => (0.400, 0.400),
        '\u{00b2}' | '\u{00b3}' => (0.333, 0.333),
        '\u{00b7}' | '\u{2219}' => (0.278, 0.278),
        '\u{00d7}' | '\u{2212}' => (0.584, 0.584),
        '\u{00b1}' | '\u{2264}' | '\u{2265}' | '\u{2248}' => (0.549, 0.549),
        '\u{2192}' | '\u{2014}' | '\u{2026}' => (1.000, 1.000),
        '\u{2013}' => (0.556, 0.556),
        '\u{221e}' => (0.713, 0.713),
        '\u{2080}'..='\u{2089}' => (0.401, 0.438),
        '\u{209c}' => (0.450, 0.480),
        '\u{1d62}' => (0.300, 0.330),
        '\u{22c5}' => (0.320, 0.380),
        // Greek: Liberation Sans, or DejaVu Sans (a little wider) when a combining dot
        // sends the cluster to the fallback face.
        '\u{03b8}' => (0.602, 0.602),
        '\u{03c4}' => (0.550, 0.560),
        '\u{03c6}' => (0.702, 0.720),
        '\u{03c0}' => (0.690, 0.766),
        '\u{03b1}' | '\u{03b2}' | '\u{03bc}' => (0.620, 0.640),
        '\u{03b3}' | '\u{03bb}' | '\u{03b4}' => (0.600, 0.620),
        '\u{03c9}' => (0.781, 0.845),
        '\u{03c3}' => (0.617, 0.684),
        '\u{0394}' => (0.700, 0.730),
        '\u{03a6}' => (0.798, 0.821),
        '\u{0398}' => (0.787, 0.787),
        '\u{2299}' | '\u{2297}' => (0.838, 0.838),
        _ => (1.0, 1.0),
    };
    if bold { heavy } else { regular }
}

/// The advance width of `s` at `size` px.
pub(crate) fn text_width(s: &str, size: f64, bold: bool) -> f64 {
    let chars: Vec<char> = s.chars().collect();
    let mut w = 0.0;
    for (k, &c) in chars.iter().enumerate() {
        let mut cw = char_width(c, bold);
        // A base character carrying a combining mark is drawn by the fallback face: wider.
        if chars.get(k + 1).is_some_and(|n| combining(*n)) && cw > 0.0 {
            cw *= 1.1;
        }
        w += cw;
    }
    w * size
}

/// An axis-aligned box in pixels (`y` down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left.
    pub x0: f64,
    /// Top.
    pub y0: f64,
    /// Right.
    pub x1: f64,
    /// Bottom.
    pub y1: f64,
}

impl Rect {
    /// The box from its corners (in any order).
    pub(crate) fn new(a: (f64, f64), b: (f64, f64)) -> Rect {
        Rect { x0: a.0.min(b.0), y0: a.1.min(b.1), x1: a.0.max(b.0), y1: a.1.max(b.1) }
    }

    /// A square of half-side `r` about `c`.
    pub(crate) fn around(c: (f64, f64), r: f64) -> Rect {
        Rect { x0: c.0 - r, y0: c.1 - r, x1: c.0 + r, y1: c.1 + r }
    }

    /// Grown by `d` px on every side (shrunk for negative `d`).
    pub fn pad(&self, d: f64) -> Rect {
        Rect { x0: self.x0 - d, y0: self.y0 - d, x1: self.x1 + d, y1: self.y1 + d }
    }

    /// Width.
    pub(crate) fn w(&self) -> f64 {
        self.x1 - self.x0
    }

    /// Height.
    pub(crate) fn h(&self) -> f64 {
        self.y1 - self.y0
    }

    /// True when the interiors overlap.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// True when `o` lies inside `self` (edges may touch).
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }

    /// True when the segment `a`–`b` passes through the interior.
    pub fn hits_segment(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        clip_segment(self, a, b).is_some_and(|(p, q)| (p.0 - q.0).hypot(p.1 - q.1) > 1e-6)
    }

    /// The point of the box's outline nearest to `p`.
    pub(crate) fn nearest(&self, p: (f64, f64)) -> (f64, f64) {
        (p.0.clamp(self.x0, self.x1), p.1.clamp(self.y0, self.y1))
    }
}

/// The part of the segment `a`–`b` inside `r` (Liang–Barsky), if any.
pub fn clip_segment(r: &Rect, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [(-dx, a.0 - r.x0), (dx, r.x1 - a.0), (-dy, a.1 - r.y0), (dy, r.y1 - a.1)] {
        if p.abs() < 1e-12 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 < t1).then_some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
}

/// The box of a text drawn at `at` (its baseline point) with `anchor` `start`,
/// `middle` or `end`, rotated by `rotate` degrees about `at` (the box of the
/// rotated box).
pub fn text_rect(at: (f64, f64), s: &str, size: f64, anchor: &str, rotate: f64, bold: bool) -> Rect {
    let w = text_width(s, size, bold);
    let x0 = match anchor {
        "middle" => -w / 2.0,
        "end" => -w,
        _ => 0.0,
    };
    let local =
        [(x0, -ASCENT * size), (x0 + w, -ASCENT * size), (x0 + w, DESCENT * size), (x0, DESCENT * size)];
    let (sn, cs) = rotate.to_radians().sin_cos();
    let pts = local.map(|(x, y)| (at.0 + x * cs - y * sn, at.1 + x * sn + y * cs));
    let xs = pts.map(|p| p.0);
    let ys = pts.map(|p| p.1);
    let min = |v: [f64; 4]| v.into_iter().fold(f64::INFINITY, f64::min);
    let max = |v: [f64; 4]| v.into_iter().fold(f64::NEG_INFINITY, f64::max);
    Rect { x0: min(xs), y0: min(ys), x1: max(xs), y1: max(ys) }
}

/// What a recorded box is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A text's box.
    Text,
    /// A marker (joint, point, centre of mass, out-of-plane axis symbol).
    Marker,
    /// A legend's box (its own texts lie inside).
    Legend,
    /// The plot frame (texts lie wholly inside or wholly outside).
    Frame,
}

impl Kind {
    /// The one-letter code of the `<metadata>` record.
    pub(crate) fn code(self) -> char {
        match self {
            Kind::Text => 'T',
            Kind::Marker => 'M',
            Kind::Legend => 'L',
            Kind::Frame => 'F',
        }
    }

    /// The kind of a code.
    pub(crate) fn from_code(c: char) -> Option<Kind> {
        Some(match c {
            'T' => Kind::Text,
            'M' => Kind::Marker,
            'L' => Kind::Legend,
            'F' => Kind::Frame,
            _ => return None,
        })
    }
}

/// A box the writer placed.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    /// What it is.
    pub kind: Kind,
    /// Where, px.
    pub rect: Rect,
}

/// Parses the `<metadata>` layout record of an rpr SVG (one `K x0 y0 x1 y1` a line).
pub fn parse_record(text: &str) -> Vec<Placed> {
    let body = text
        .split_once(r#"<metadata id="rpr-layout">"#)
        .and_then(|(_, rest)| rest.split_once("</metadata>"))
        .map(|(b, _)| b)
        .unwrap_or("");
    body.lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            let kind = Kind::from_code(it.next()?.chars().next()?)?;
            let v: Vec<f64> = it.filter_map(|x| x.parse().ok()).collect();
            (v.len() == 4).then(|| Placed { kind, rect: Rect { x0: v[0], y0: v[1], x1: v[2], y1: v[3] } })
        })
        .collect()
}

/// A segment obstacle with its bounding box.
#[derive(Debug, Clone, Copy)]
struct Seg {
    a: (f64, f64),
    b: (f64, f64),
    bbox: Rect,
}

/// Label placement: obstacles drawn so far, and the region labels must stay in.
#[derive(Debug, Clone)]
pub(crate) struct Placer {
    /// Labels lie inside this box.
    pub area: Rect,
    rects: Vec<Rect>,
    segs: Vec<Seg>,
}

/// Distances (px) from a label's point at which candidates are tried, nearest first.
const RINGS: [f64; 11] = [4.0, 9.0, 15.0, 22.0, 30.0, 40.0, 52.0, 66.0, 82.0, 100.0, 125.0];
/// Beyond this distance a placed label gets a leader line to its point.
pub(crate) const LEADER_FROM: f64 = 20.0;

impl Placer {
    /// No obstacles; labels inside `area`.
    pub(crate) fn new(area: Rect) -> Placer {
        Placer { area, rects: Vec::new(), segs: Vec::new() }
    }

    /// Adds a box obstacle.
    pub(crate) fn add_rect(&mut self, r: Rect) {
        self.rects.push(r);
    }

    /// Adds a stroke of width `width` px from `a` to `b` (only the part inside the area counts).
    pub(crate) fn add_segment(&mut self, a: (f64, f64), b: (f64, f64), width: f64) {
        let grow = self.area.pad(width);
        if let Some((a, b)) = clip_segment(&grow, a, b) {
            self.segs.push(Seg { a, b, bbox: Rect::new(a, b).pad(width / 2.0 + 0.5) });
        }
    }

    /// Adds a polyline stroke.
    pub(crate) fn add_polyline(&mut self, pts: &[(f64, f64)], width: f64) {
        for w in pts.windows(2) {
            self.add_segment(w[0], w[1], width);
        }
    }

    /// True when `r` is inside the area and clear of every obstacle.
    pub(crate) fn is_free(&self, r: &Rect) -> bool {
        self.area.contains(r)
            && !self.rects.iter().any(|o| o.overlaps(r))
            && !self.segs.iter().any(|s| s.bbox.overlaps(r) && seg_hits_padded(r, s))
    }

    /// Places a `w` x `h` box near `p`: the first free candidate, trying the directions
    /// `prefer` (unit vectors, pixel axes, y down) first at each distance, then 16
    /// directions around. Returns the box and whether it is far enough to need a leader
    /// line; `None` when no candidate within the largest ring is free.
    pub(crate) fn place(&self, p: (f64, f64), w: f64, h: f64, prefer: &[(f64, f64)]) -> Option<(Rect, bool)> {
        let mut dirs: Vec<(f64, f64)> = prefer.to_vec();
        for k in 0..16 {
            let a = std::f64::consts::TAU * k as f64 / 16.0;
            dirs.push((a.cos(), a.sin()));
        }
        for &d in &RINGS {
            for &(ux, uy) in &dirs {
                let n = ux.hypot(uy).max(1e-12);
                let (ux, uy) = (ux / n, uy / n);
                // The box's near side touches the point at distance d from p.
                let c = (p.0 + ux * (d + w / 2.0 * ux.abs()), p.1 + uy * (d + h / 2.0 * uy.abs()));
                let r = Rect { x0: c.0 - w / 2.0, y0: c.1 - h / 2.0, x1: c.0 + w / 2.0, y1: c.1 + h / 2.0 };
                if self.is_free(&r) {
                    return Some((r, d > LEADER_FROM));
                }
            }
        }
        None
    }

    /// The box placed with [`Placer::place`], or (when nothing is free) the first
    /// candidate moved inside the area.
    pub(crate) fn place_or_nearest(
        &self,
        p: (f64, f64),
        w: f64,
        h: f64,
        prefer: &[(f64, f64)],
    ) -> (Rect, bool) {
        self.place(p, w, h, prefer).unwrap_or_else(|| {
            let (ux, uy) = prefer.first().copied().unwrap_or((1.0, 0.0));
            let x0 = (p.0 + if ux < 0.0 { -w - 4.0 } else { 4.0 }).clamp(self.area.x0, self.area.x1 - w);
            let y0 = (p.1 + if uy < 0.0 { -h - 4.0 } else { 4.0 }).clamp(self.area.y0, self.area.y1 - h);
            (Rect { x0, y0, x1: x0 + w, y1: y0 + h }, false)
        })
    }
}

/// True when the stroke `s` (its width is in the bounding-box padding) passes through `r`.
fn seg_hits_padded(r: &Rect, s: &Seg) -> bool {
    // The stroke's half width: the bbox was padded by width/2 + 0.5.
    let len = (s.b.0 - s.a.0).hypot(s.b.1 - s.a.1);
    let raw = Rect::new(s.a, s.b);
    let half = ((s.bbox.w() - raw.w()) / 2.0).max(0.0);
    if len < 1e-9 {
        return r.pad(half).overlaps(&Rect::around(s.a, 0.01));
    }
    r.pad(half).hits_segment(s.a, s.b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_and_segments() {
        let r = Rect { x0: 0.0, y0: 0.0, x1: 10.0, y1: 10.0 };
        assert!(r.hits_segment((-5.0, 5.0), (15.0, 5.0)));
        assert!(!r.hits_segment((-5.0, 11.0), (15.0, 11.0)));
        assert!(r.overlaps(&Rect { x0: 9.0, y0: 9.0, x1: 12.0, y1: 12.0 }));
        assert!(!r.overlaps(&Rect { x0: 10.0, y0: 0.0, x1: 12.0, y1: 10.0 }));
        // A rotated text's box is tall and narrow.
        let t = text_rect((20.0, 100.0), "y (m)", 14.0, "middle", -90.0, false);
        assert!(t.h() > t.w() && (t.y0 + t.y1) / 2.0 - 100.0 < 1e-9);
    }

    #[test]
    fn placer_avoids_obstacles() {
        let mut p = Placer::new(Rect { x0: 0.0, y0: 0.0, x1: 200.0, y1: 200.0 });
        p.add_segment((0.0, 100.0), (200.0, 100.0), 2.0);
        p.add_rect(Rect::around((100.0, 100.0), 6.0));
        let (r, _) = p.place((100.0, 100.0), 40.0, 12.0, &[(0.0, 1.0)]).unwrap();
        assert!(p.is_free(&r) && r.y0 > 100.0, "{r:?}");
        // Nothing fits in a box smaller than the label.
        let small = Placer::new(Rect { x0: 0.0, y0: 0.0, x1: 10.0, y1: 10.0 });
        assert!(small.place((5.0, 5.0), 40.0, 12.0, &[]).is_none());
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn char_width() {
        use crate::svg::layout::char_width;
        assert_eq!(char_width('m', false), 0.833);
        assert_eq!(char_width('\u{0307}', false), 0.0); // a combining dot
    }

    #[test]
    fn text_width() {
        use crate::svg::layout::text_width;
        assert!((text_width("t (s)", 10.0, false) - 17.22).abs() < 1e-9);
    }
}
