//! Drawing [`Shape`]s in pixels: each shape's geometry is written at once and kept
//! as an obstacle, its label is queued; [`Canvas::place_labels`] then places the
//! queued labels, each at the first free spot near its point.

use super::layout::{ASCENT, DESCENT, Kind, Placer, Rect, text_width};
use super::plot::Shape;
use super::{Svg, px};

/// A label waiting to be placed.
#[derive(Debug, Clone)]
pub(crate) struct Pending {
    /// The point it names, px.
    pub at: (f64, f64),
    /// Text.
    pub text: String,
    /// Font size, px.
    pub size: f64,
    /// Colour.
    pub color: String,
    /// Class attribute.
    pub class: &'static str,
    /// Directions tried first (px, y down).
    pub prefer: Vec<(f64, f64)>,
    /// Boxes tried before any search around the point (e.g. along a limit line).
    pub fixed: Vec<Rect>,
}

impl Pending {
    /// A label of `size` px near `at`.
    pub fn new(at: (f64, f64), text: &str, size: f64, color: &str, class: &'static str) -> Pending {
        Pending {
            at,
            text: text.to_string(),
            size,
            color: color.to_string(),
            class,
            prefer: Vec::new(),
            fixed: Vec::new(),
        }
    }

    /// The label's box size.
    pub fn size_px(&self) -> (f64, f64) {
        (text_width(&self.text, self.size, false), (ASCENT + DESCENT) * self.size)
    }
}

/// The document, the obstacles drawn so far, and the labels still to place.
pub(crate) struct Canvas {
    /// The document.
    pub svg: Svg,
    /// Obstacles and the region labels stay in.
    pub placer: Placer,
    /// Labels to place.
    pub pending: Vec<Pending>,
}

const AXIS_COLORS: [&str; 3] = ["#d62728", "#2ca02c", "#1f4fd6"];

/// The colour of frame axis `k` (x red, y green, z blue).
pub(crate) fn axis_color(k: usize) -> &'static str {
    AXIS_COLORS[k % 3]
}

fn unit(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let n = dx.hypot(dy).max(1e-12);
    (dx / n, dy / n)
}

impl Canvas {
    /// A polyline stroke that labels keep off.
    fn stroke(&mut self, pts: &[(f64, f64)], color: &str, width: f64, class: &str, extra: &str) {
        let p: Vec<String> = pts.iter().map(|q| format!("{},{}", px(q.0), px(q.1))).collect();
        self.svg.raw(&format!(
            r#"<polyline class="{class}" points="{}" fill="none" stroke="{color}" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"{extra}/>"#,
            p.join(" "),
            px(width)
        ));
        self.placer.add_polyline(pts, width);
    }

    /// An arrow head at `tip` pointing along `u` (px).
    fn head(&mut self, tip: (f64, f64), u: (f64, f64), color: &str) {
        let (hx, hy) = (tip.0 - 7.0 * u.0, tip.1 - 7.0 * u.1);
        self.svg.raw(&format!(
            r#"<polygon points="{},{} {},{} {},{}" fill="{color}"/>"#,
            px(tip.0),
            px(tip.1),
            px(hx - 3.0 * u.1),
            px(hy + 3.0 * u.0),
            px(hx + 3.0 * u.1),
            px(hy - 3.0 * u.0)
        ));
        self.placer.add_rect(Rect::new(tip, (hx, hy)).pad(3.0));
    }

    /// A marker box: recorded and kept clear of labels.
    fn marker(&mut self, r: Rect) {
        self.svg.mark(Kind::Marker, r);
        self.placer.add_rect(r);
    }

    /// Draws one shape; `map` takes data to pixels, `split_x` divides the plot's left and right parts.
    pub fn shape(&mut self, sh: &Shape, map: &dyn Fn((f64, f64)) -> (f64, f64), split_x: f64) {
        match sh {
            Shape::Path { points, color, width, opacity, dashed } => {
                let pts: Vec<(f64, f64)> =
                    points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|&p| map(p)).collect();
                self.path(&pts, color, *width, *opacity, *dashed)
            }
            Shape::Joint { at, prismatic, r, opacity } => self.joint(map(*at), *prismatic, *r, *opacity),
            Shape::Com { at, label } => self.com(map(*at), label),
            Shape::Arrow { from, dir, len, color, label } => self.arrow(map(*from), *dir, *len, color, label),
            Shape::OutOfPlane { at, toward, color, label } => {
                self.out_of_plane(map(*at), *toward, color, label)
            }
            Shape::Arc { center, r, from, to, color, label } => {
                self.arc(map(*center), *r, *from, *to, color, label)
            }
            Shape::Dimension { from, to, offset, color, label } => {
                self.dimension(map(*from), map(*to), *offset, color, label)
            }
            Shape::Area { loops, fill, opacity } => {
                let loops: Vec<Vec<(f64, f64)>> = loops
                    .iter()
                    .filter(|l| l.len() > 2)
                    .map(|l| l.iter().map(|&p| map(p)).collect())
                    .collect();
                self.area(&loops, fill, *opacity)
            }
            Shape::Dot { at, r, color } => {
                let c = map(*at);
                self.svg.circle(c, *r, "white", color, r#"class="dot" stroke-width="2""#);
                self.marker(Rect::around(c, r + 1.0));
            }
            Shape::Label { at, text, color } => self.note(map(*at), text, color, split_x),
            Shape::Tag { at, text, color, prefer } => {
                let mut p = Pending::new(map(*at), text, 11.0, color, "frame-label");
                p.prefer = vec![*prefer];
                self.pending.push(p);
            }
        }
    }

    /// A link: a polyline (px) with its opacity, dashed or not.
    fn path(&mut self, pts: &[(f64, f64)], color: &str, width: f64, opacity: f64, dashed: bool) {
        let mut extra = format!(r#" stroke-opacity="{}""#, px(opacity));
        if dashed {
            extra.push_str(r#" stroke-dasharray="6 4""#);
        }
        self.stroke(pts, color, width, "link", &extra);
    }

    /// A joint at `(x, y)` px: a square (prismatic) or a circle (revolute) of radius `r`.
    fn joint(&mut self, (x, y): (f64, f64), prismatic: bool, r: f64, opacity: f64) {
        let op =
            format!(r#"class="joint" fill-opacity="{0}" stroke-opacity="{0}" stroke-width="2""#, px(opacity));
        self.marker(Rect::around((x, y), r + 1.0));
        if prismatic {
            self.svg.rect((x - r, y - r, 2.0 * r, 2.0 * r), "white", "#222", &op);
        } else {
            self.svg.circle((x, y), r, "white", "#222", &op);
        }
    }

    /// A frame axis from `o` px along the data direction `dir` (y up), `len` px long per
    /// unit, with its head and label; an axis seen nearly end on (|dir| < 0.3) is left out.
    fn arrow(&mut self, o: (f64, f64), dir: (f64, f64), len: f64, color: &str, label: &str) {
        let n = dir.0.hypot(dir.1);
        if n < 0.3 {
            return;
        }
        let e = (o.0 + dir.0 * len, o.1 - dir.1 * len);
        let u = unit(o, e);
        self.svg.line(o, e, color, 1.6, r#"class="axis""#);
        self.placer.add_segment(o, e, 1.6);
        self.head(e, u, color);
        let mut p = Pending::new(e, label, 11.0, color, "axis-label");
        p.prefer = vec![u, (u.0 - u.1, u.1 + u.0), (u.0 + u.1, u.1 - u.0)];
        self.pending.push(p);
    }

    /// An axis normal to the drawing at `(x, y)` px: a dot in a circle (toward the viewer)
    /// or a cross in a circle (away), with its label.
    fn out_of_plane(&mut self, (x, y): (f64, f64), toward: bool, color: &str, label: &str) {
        let r = 5.0;
        let sym = if toward {
            format!(r#"<circle cx="{}" cy="{}" r="1.6" fill="{color}"/>"#, px(x), px(y))
        } else {
            let d = r * 0.62;
            format!(
                r#"<path d="M{},{} L{},{} M{},{} L{},{}" stroke="{color}" stroke-width="1.3"/>"#,
                px(x - d),
                px(y - d),
                px(x + d),
                px(y + d),
                px(x - d),
                px(y + d),
                px(x + d),
                px(y - d)
            )
        };
        self.svg.raw(&format!(
            r#"<g class="out-of-plane" data-toward="{toward}"><circle cx="{}" cy="{}" r="{r}" fill="white" stroke="{color}" stroke-width="1.3"/>{sym}</g>"#,
            px(x),
            px(y)
        ));
        self.marker(Rect::around((x, y), r + 1.0));
        let mut p = Pending::new((x, y), label, 11.0, color, "axis-label");
        p.prefer = vec![(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)];
        self.pending.push(p);
    }

    /// A filled area of closed loops (px, each of three points or more), even-odd filled.
    fn area(&mut self, loops: &[Vec<(f64, f64)>], fill: &str, opacity: f64) {
        let mut d = String::new();
        for l in loops {
            for (k, &(x, y)) in l.iter().enumerate() {
                d.push_str(&format!("{}{},{} ", if k == 0 { "M" } else { "L" }, px(x), px(y)));
            }
            d.push_str("Z ");
        }
        self.svg.raw(&format!(
            r#"<path class="area" d="{}" fill="{fill}" fill-opacity="{}" fill-rule="evenodd" stroke="none"/>"#,
            d.trim(),
            px(opacity)
        ));
    }

    /// A note at `at` px, placed toward the middle of the plot (left of points right of
    /// `split_x`, right of the others).
    fn note(&mut self, at: (f64, f64), text: &str, color: &str, split_x: f64) {
        let mut p = Pending::new(at, text, 12.0, color, "note");
        p.prefer = if at.0 > split_x {
            vec![(-1.0, -0.5), (-1.0, 0.5), (-1.0, 0.0)]
        } else {
            vec![(1.0, -0.5), (1.0, 0.5), (1.0, 0.0)]
        };
        self.pending.push(p);
    }

    fn com(&mut self, (x, y): (f64, f64), label: &str) {
        let r = 6.0;
        self.marker(Rect::around((x, y), r + 0.6));
        self.svg.raw(&format!(
            r##"<g class="com"><circle cx="{x}" cy="{y}" r="{r}" fill="white" stroke="#000" stroke-width="1.2"/><path d="M{x},{y} L{x},{t} A{r},{r} 0 0,1 {rr},{y} Z M{x},{y} L{x},{b} A{r},{r} 0 0,1 {l},{y} Z" fill="#000"/></g>"##,
            x = px(x),
            y = px(y),
            r = px(r),
            t = px(y - r),
            b = px(y + r),
            rr = px(x + r),
            l = px(x - r)
        ));
        if !label.is_empty() {
            let mut p = Pending::new((x, y), label, 11.0, "#000", "com-label");
            p.prefer = vec![(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0)];
            self.pending.push(p);
        }
    }

    fn arc(&mut self, c: (f64, f64), r: f64, from: f64, to: f64, color: &str, label: &str) {
        if (to - from).abs() < 0.03 {
            return;
        }
        let at = |a: f64, rad: f64| (c.0 + rad * a.cos(), c.1 - rad * a.sin());
        // The reference direction, dashed, a little beyond the arc.
        self.stroke(&[c, at(from, r + 12.0)], color, 1.0, "joint-var", r#" stroke-dasharray="3 2""#);
        let n = 24;
        let pts: Vec<(f64, f64)> = (0..=n).map(|k| at(from + (to - from) * k as f64 / n as f64, r)).collect();
        self.stroke(&pts, color, 1.2, "joint-var", "");
        // Tangent at the end, in pixels.
        let s = (to - from).signum();
        let tangent = (-(to.sin()) * s, -(to.cos()) * s);
        self.head(at(to, r), tangent, color);
        let mid = 0.5 * (from + to);
        let mut p = Pending::new(at(mid, r), label, 12.0, color, "joint-var-label");
        p.prefer = vec![(mid.cos(), -mid.sin())];
        self.pending.push(p);
    }

    fn dimension(&mut self, p: (f64, f64), q: (f64, f64), offset: f64, color: &str, label: &str) {
        let u = unit(p, q);
        if (q.0 - p.0).hypot(q.1 - p.1) < 10.0 {
            return;
        }
        let nrm = (u.1, -u.0);
        let off = |a: (f64, f64), d: f64| (a.0 + nrm.0 * d, a.1 + nrm.1 * d);
        let s = offset.signum();
        for a in [p, q] {
            self.stroke(&[off(a, 3.0 * s), off(a, offset + 4.0 * s)], color, 1.0, "joint-var", "");
        }
        let (a, b) = (off(p, offset), off(q, offset));
        self.stroke(&[a, b], color, 1.2, "joint-var", "");
        self.head(b, u, color);
        self.head(a, (-u.0, -u.1), color);
        let mid = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
        let mut l = Pending::new(mid, label, 12.0, color, "joint-var-label");
        l.prefer = vec![(nrm.0 * s, nrm.1 * s)];
        self.pending.push(l);
    }

    /// Places every queued label (in queue order), with a leader line to its point when far.
    pub fn place_labels(&mut self) {
        for p in std::mem::take(&mut self.pending) {
            let (w, h) = p.size_px();
            let fixed = p.fixed.iter().map(|r| Rect { x0: r.x0, y0: r.y0, x1: r.x0 + w, y1: r.y0 + h });
            let placed = fixed
                .clone()
                .find(|r| self.placer.is_free(r))
                .map(|r| (r, false))
                .or_else(|| self.placer.place(p.at, w, h, &p.prefer))
                .unwrap_or_else(|| {
                    fixed
                        .clone()
                        .next()
                        .map(|r| (r, false))
                        .unwrap_or_else(|| self.placer.place_or_nearest(p.at, w, h, &p.prefer))
                });
            let (r, far) = placed;
            if far {
                let end = r.nearest(p.at);
                let u = unit(p.at, end);
                let start = (p.at.0 + 3.0 * u.0, p.at.1 + 3.0 * u.1);
                self.svg.line(start, end, &p.color, 0.8, r#"class="leader" stroke-opacity="0.7""#);
                self.placer.add_segment(start, end, 0.8);
            }
            self.svg.text(
                (r.x0, r.y0 + ASCENT * p.size),
                &p.text,
                p.size,
                "start",
                0.0,
                &format!(r#"fill="{}" class="{}""#, p.color, p.class),
            );
            self.placer.add_rect(r);
        }
    }
}
