//! Line plots in data coordinates: axes with "nice" ticks, axis labels with units,
//! a title, a legend, horizontal limit lines, shapes (arm drawings) and SMIL animations.

use super::draw::{Canvas, Pending};
use super::layout::{DESCENT, Kind, Placer, Rect, text_width};
use super::{PALETTE, Svg, esc, px};

/// One data series: a polyline through `points` (x, y), named in the legend.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// The points, in data units.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour (`None`: the next palette colour).
    pub color: Option<String>,
    /// Dashed line (e.g. the report's wrong values beside the exact ones).
    pub dashed: bool,
    /// Stroke width in pixels.
    pub width: f64,
    /// Draw a dot on each point instead of (or in addition to) the line.
    pub markers: bool,
}

impl Series {
    /// A solid series with the next palette colour.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series { name: name.into(), points, color: None, dashed: false, width: 2.0, markers: false }
    }

    /// Sets the colour.
    pub fn color(mut self, c: &str) -> Series {
        self.color = Some(c.to_string());
        self
    }

    /// Makes the line dashed.
    pub fn dashed(mut self) -> Series {
        self.dashed = true;
        self
    }

    /// Draws a marker at every point.
    pub fn markers(mut self) -> Series {
        self.markers = true;
        self
    }
}

/// A horizontal line across the plot (an effort or velocity limit), labelled.
#[derive(Debug, Clone)]
pub struct HLine {
    /// Height, in data units.
    pub y: f64,
    /// Label, drawn at the right end.
    pub label: String,
    /// Colour.
    pub color: String,
}

/// A drawing element in data coordinates (arm links, joints, frames, COMs, notes).
///
/// Labels of shapes are placed after all geometry is drawn, each at the first free
/// spot near its point (see [`super::layout::Placer`]).
#[derive(Debug, Clone)]
pub enum Shape {
    /// A polyline; `width` in pixels.
    Path {
        /// Points in data units.
        points: Vec<(f64, f64)>,
        /// Stroke colour.
        color: String,
        /// Stroke width, px.
        width: f64,
        /// Opacity 0..1.
        opacity: f64,
        /// Dashed.
        dashed: bool,
    },
    /// A joint marker: a circle (revolute) or a square (prismatic) of radius `r` px.
    Joint {
        /// Centre.
        at: (f64, f64),
        /// True for a prismatic joint (square).
        prismatic: bool,
        /// Radius, px.
        r: f64,
        /// Opacity.
        opacity: f64,
    },
    /// A centre-of-mass symbol (quartered disc).
    Com {
        /// Position.
        at: (f64, f64),
        /// Label.
        label: String,
    },
    /// A coordinate axis drawn as an arrow from `from` along the in-plane direction `dir`
    /// (a projected unit axis, data orientation: y up), labelled at its tip.
    Arrow {
        /// Origin.
        from: (f64, f64),
        /// Direction, length <= 1 (the in-plane part of a unit axis).
        dir: (f64, f64),
        /// Length in pixels of a unit in-plane axis.
        len: f64,
        /// Colour.
        color: String,
        /// Label at the tip, e.g. "x₁".
        label: String,
    },
    /// An axis perpendicular to the drawing: ⊙ when it points at the reader, ⊗ away.
    OutOfPlane {
        /// Where.
        at: (f64, f64),
        /// True: toward the reader (⊙).
        toward: bool,
        /// Colour.
        color: String,
        /// Label, e.g. "z₀,₁".
        label: String,
    },
    /// An angle: an arc of radius `r` px about `center` from the direction `from` to `to`
    /// (radians, counter-clockwise from +x in data orientation), with an arrow head at
    /// `to`, a dashed reference ray along `from`, and a label (a joint angle θ₁).
    Arc {
        /// Vertex.
        center: (f64, f64),
        /// Radius, px.
        r: f64,
        /// Start direction, rad.
        from: f64,
        /// End direction, rad.
        to: f64,
        /// Colour.
        color: String,
        /// Label.
        label: String,
    },
    /// A dimension line between two points, offset sideways by `offset` px (positive: to
    /// the left of `from`→`to`), with extension lines, arrow heads and a label (d₂).
    Dimension {
        /// Start.
        from: (f64, f64),
        /// End.
        to: (f64, f64),
        /// Sideways offset, px.
        offset: f64,
        /// Colour.
        color: String,
        /// Label.
        label: String,
    },
    /// A filled region bounded by closed loops (holes by the even-odd rule).
    Area {
        /// The loops, in data units.
        loops: Vec<Vec<(f64, f64)>>,
        /// Fill colour.
        fill: String,
        /// Fill opacity 0..1.
        opacity: f64,
    },
    /// A marker dot (a ring of radius `r` px), e.g. a peak.
    Dot {
        /// Where.
        at: (f64, f64),
        /// Radius, px.
        r: f64,
        /// Colour.
        color: String,
    },
    /// A text note, placed near its point (right of it in the left part of the plot, left
    /// of it in the right part, else the nearest free spot, with a leader line when far).
    Label {
        /// Anchor point.
        at: (f64, f64),
        /// Text.
        text: String,
        /// Colour.
        color: String,
    },
    /// A small tag near a point, tried first in the pixel direction `prefer` (y down),
    /// e.g. a frame's name "{0,1}" below-left of its origin.
    Tag {
        /// Anchor point.
        at: (f64, f64),
        /// Text.
        text: String,
        /// Colour.
        color: String,
        /// Preferred direction, px (y down).
        prefer: (f64, f64),
    },
}

/// An animated arm: polylines and markers whose positions change over time (SMIL), the
/// ground under its base, and below the plot a time readout and a progress bar.
#[derive(Debug, Clone)]
pub struct Animation {
    /// How long one loop plays, seconds.
    pub duration: f64,
    /// Frames: each is the link polyline (data units) and the joint markers (position, prismatic).
    pub frames: Vec<AnimFrame>,
    /// The motion's time at each frame, s (non-decreasing; as many as `frames`): the frames
    /// are placed at these times (SMIL `keyTimes`), and the readout shows them.
    pub times: Vec<f64>,
    /// Colour of the links.
    pub color: String,
}

/// Height of the band below an animation's axes that holds its time readout and progress bar, px.
const ANIM_BAND: f64 = 28.0;

/// One frame of an [`Animation`].
#[derive(Debug, Clone)]
pub struct AnimFrame {
    /// The arm's link polyline.
    pub links: Vec<(f64, f64)>,
    /// Joint markers.
    pub joints: Vec<((f64, f64), bool)>,
    /// Tool point (leaves a trace).
    pub tool: (f64, f64),
}

/// A figure: title, axis labels, series, limit lines, shapes, optional animation.
#[derive(Debug, Clone)]
pub struct Plot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit, e.g. "t (s)".
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Data series.
    pub series: Vec<Series>,
    /// Horizontal limit lines.
    pub hlines: Vec<HLine>,
    /// Vertical marker lines (x, label).
    pub vlines: Vec<(f64, String)>,
    /// Shapes in data coordinates.
    pub shapes: Vec<Shape>,
    /// Legend entries beyond the named series (e.g. an arm drawn in a colour).
    pub legend_extra: Vec<LegendEntry>,
    /// An animated arm.
    pub animation: Option<Animation>,
    /// Same scale on both axes (drawings of the arm).
    pub equal_aspect: bool,
    /// Fixed x range (else from the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (else from the data).
    pub y_range: Option<(f64, f64)>,
    /// Size in pixels.
    pub size: (f64, f64),
}

/// A legend swatch: how an entry is drawn beside its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Swatch {
    /// A line.
    Line,
    /// A dashed line.
    Dashed,
    /// A dot (a one-point marker series).
    Dot,
    /// A line with a dot (a line with markers).
    LineDot,
}

/// One legend entry.
#[derive(Debug, Clone)]
pub struct LegendEntry {
    /// Text.
    pub name: String,
    /// Colour.
    pub color: String,
    /// Swatch.
    pub swatch: Swatch,
}

const MARGIN_L: f64 = 78.0;
const MARGIN_R: f64 = 24.0;
const MARGIN_B: f64 = 56.0;
/// Top of the legend rows (below the title).
const LEGEND_TOP: f64 = 35.0;
/// Height of one legend row.
const LEGEND_ROW: f64 = 18.0;
/// Room between the last legend row and the plot frame.
const LEGEND_GAP: f64 = 10.0;
/// Pixels kept free around everything drawn in an equal-aspect drawing.
const DRAWING_PAD: f64 = 10.0;

/// The pixel geometry of a plot: the plot area, the data ranges and the ticks.
#[derive(Debug, Clone)]
struct Axes {
    area: Rect,
    x: (f64, f64),
    y: (f64, f64),
    xt: Vec<f64>,
    yt: Vec<f64>,
}

impl Axes {
    fn map(&self, p: (f64, f64)) -> (f64, f64) {
        let a = &self.area;
        (
            a.x0 + (p.0 - self.x.0) / (self.x.1 - self.x.0) * a.w(),
            a.y0 + (self.y.1 - p.1) / (self.y.1 - self.y.0) * a.h(),
        )
    }
}

/// A pixel extent about a data point: (point, box of pixel offsets, y down).
type Extent = ((f64, f64), Rect);

impl Plot {
    /// An empty plot, 720 x 450 px.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Plot {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            hlines: Vec::new(),
            vlines: Vec::new(),
            shapes: Vec::new(),
            legend_extra: Vec::new(),
            animation: None,
            equal_aspect: false,
            x_range: None,
            y_range: None,
            size: (720.0, 450.0),
        }
    }

    /// Adds a series.
    pub fn series(mut self, s: Series) -> Plot {
        self.series.push(s);
        self
    }

    /// Adds a labelled horizontal line.
    pub fn hline(mut self, y: f64, label: impl Into<String>, color: &str) -> Plot {
        self.hlines.push(HLine { y, label: label.into(), color: color.to_string() });
        self
    }

    /// Same scale on both axes.
    pub fn equal(mut self) -> Plot {
        self.equal_aspect = true;
        self
    }

    /// Every data point drawn, with the pixel room it needs around it (arrows, markers).
    fn extents(&self) -> Vec<Extent> {
        let mut out: Vec<Extent> = Vec::new();
        let zero = Rect { x0: 0.0, y0: 0.0, x1: 0.0, y1: 0.0 };
        let mut add = |p: (f64, f64), r: Rect| {
            if p.0.is_finite() && p.1.is_finite() {
                out.push((p, r));
            }
        };
        for s in &self.series {
            let r = if s.markers { Rect::around((0.0, 0.0), 4.0) } else { zero };
            s.points.iter().for_each(|&p| add(p, r));
        }
        for sh in &self.shapes {
            match sh {
                Shape::Path { points, width, .. } => {
                    points.iter().for_each(|&p| add(p, Rect::around((0.0, 0.0), width / 2.0)))
                }
                Shape::Joint { at, r, .. } | Shape::Dot { at, r, .. } => {
                    add(*at, Rect::around((0.0, 0.0), r + 1.0))
                }
                Shape::Com { at, .. } | Shape::OutOfPlane { at, .. } => {
                    add(*at, Rect::around((0.0, 0.0), 7.0))
                }
                Shape::Label { at, .. } | Shape::Tag { at, .. } => add(*at, zero),
                Shape::Arrow { from, dir, len, .. } => {
                    // The arrow and room for its letter beyond the tip.
                    let tip = (dir.0 * (len + 14.0), -dir.1 * (len + 14.0));
                    add(*from, Rect::new((0.0, 0.0), tip).pad(5.0));
                }
                Shape::Arc { center, r, .. } => add(*center, Rect::around((0.0, 0.0), r + 14.0)),
                Shape::Dimension { from, to, offset, .. } => {
                    let pad = Rect::around((0.0, 0.0), offset.abs() + 6.0);
                    add(*from, pad);
                    add(*to, pad);
                }
                Shape::Area { loops, .. } => loops.iter().flatten().for_each(|&p| add(p, zero)),
            }
        }
        if let Some(a) = &self.animation {
            for f in &a.frames {
                f.links.iter().for_each(|&p| add(p, Rect::around((0.0, 0.0), 4.0)));
            }
        }
        out
    }

    /// The data ranges: from the data (time plots: y widened by 6 %), or, for an
    /// equal-aspect drawing, wide enough that every extent fits in the plot area of
    /// `pw` x `ph` px with [`DRAWING_PAD`] to spare.
    fn bounds(&self, pw: f64, ph: f64) -> ((f64, f64), (f64, f64)) {
        let ext = self.extents();
        let span = |v: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
            if !lo.is_finite() { (0.0, 1.0) } else { (lo, hi) }
        };
        let mut xr = span(&mut ext.iter().map(|e| e.0.0));
        let mut yr = span(&mut ext.iter().map(|e| e.0.1));
        for h in self.hlines.iter().filter(|h| h.y.is_finite()) {
            yr = (yr.0.min(h.y), yr.1.max(h.y));
        }
        let widen = |r: (f64, f64), frac: f64| {
            let d = r.1 - r.0;
            if d <= 1e-12 * (1.0 + r.0.abs()) {
                let pad = if r.0.abs() > 1e-12 { 0.1 * r.0.abs() } else { 1.0 };
                (r.0 - pad, r.1 + pad)
            } else {
                (r.0 - frac * d, r.1 + frac * d)
            }
        };
        if self.equal_aspect {
            xr = widen(xr, 0.0);
            yr = widen(yr, 0.0);
            // A fixed point: the scale gives the data room of each pixel extent, and that room the scale.
            let (pw, ph) = (pw - 2.0 * DRAWING_PAD, ph - 2.0 * DRAWING_PAD);
            for _ in 0..8 {
                let s = (pw / (xr.1 - xr.0)).min(ph / (yr.1 - yr.0));
                let (mut nx, mut ny) =
                    ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
                for (p, r) in &ext {
                    nx = (nx.0.min(p.0 + r.x0 / s), nx.1.max(p.0 + r.x1 / s));
                    ny = (ny.0.min(p.1 - r.y1 / s), ny.1.max(p.1 - r.y0 / s));
                }
                if nx.0.is_finite() {
                    (xr, yr) = (nx, ny);
                }
            }
            let s = (pw / (xr.1 - xr.0)).min(ph / (yr.1 - yr.0));
            let m = DRAWING_PAD / s;
            xr = (xr.0 - m, xr.1 + m);
            yr = (yr.0 - m, yr.1 + m);
        }
        xr = self.x_range.unwrap_or_else(|| widen(xr, 0.0));
        yr = self.y_range.unwrap_or_else(|| if self.equal_aspect { yr } else { widen(yr, 0.06) });
        (xr, yr)
    }

    /// The plot area (below `top` px), the ranges (equal scales when asked) and the ticks.
    fn axes(&self, top: f64) -> Axes {
        let (w, h) = self.size;
        let band = if self.animation.is_some() { ANIM_BAND } else { 0.0 };
        let area = Rect { x0: MARGIN_L, y0: top, x1: w - MARGIN_R, y1: h - MARGIN_B - band };
        let (pw, ph) = (area.w(), area.h());
        let ((mut x0, mut x1), (mut y0, mut y1)) = self.bounds(pw, ph);
        if self.equal_aspect {
            // Grow the narrower range so one data unit has the same pixel length on both axes.
            let sx = pw / (x1 - x0);
            let sy = ph / (y1 - y0);
            if sx > sy {
                let want = pw / sy;
                let c = 0.5 * (x0 + x1);
                (x0, x1) = (c - want / 2.0, c + want / 2.0);
            } else {
                let want = ph / sx;
                let c = 0.5 * (y0 + y1);
                (y0, y1) = (c - want / 2.0, c + want / 2.0);
            }
        }
        let xt = ticks(x0, x1, if self.equal_aspect { 8 } else { 7 });
        let yt = ticks(y0, y1, 6);
        if !self.equal_aspect && self.x_range.is_none() {
            // Snap the x range to the ticks when they bracket the data tightly (t from 0 to 2 s).
            if let (Some(&a), Some(&b)) = (xt.first(), xt.last())
                && (a - x0).abs() < 1e-9 * (1.0 + x0.abs())
                && (b - x1).abs() < 1e-9 * (1.0 + x1.abs())
            {
                (x0, x1) = (a, b);
            }
        }
        Axes { area, x: (x0, x1), y: (y0, y1), xt, yt }
    }

    /// The series' colours (their own, else the palette in order).
    fn colors(&self) -> Vec<String> {
        self.series
            .iter()
            .enumerate()
            .map(|(i, s)| s.color.clone().unwrap_or_else(|| PALETTE[i % PALETTE.len()].to_string()))
            .collect()
    }

    /// The legend: named series with a point inside the given ranges, then the extra entries.
    fn legend_entries(&self, view: Option<&Axes>) -> Vec<LegendEntry> {
        let colors = self.colors();
        let visible = |s: &Series| {
            view.is_none_or(|a| {
                s.points.iter().any(|p| {
                    p.0 >= a.x.0.min(a.x.1) && p.0 <= a.x.1.max(a.x.0) && p.1 >= a.y.0 && p.1 <= a.y.1
                })
            })
        };
        let mut out: Vec<LegendEntry> = self
            .series
            .iter()
            .zip(colors)
            .filter(|(s, _)| !s.name.is_empty() && visible(s))
            .map(|(s, color)| LegendEntry {
                name: s.name.clone(),
                color,
                swatch: match (s.markers, s.points.len() == 1, s.dashed) {
                    (true, true, _) => Swatch::Dot,
                    (true, false, _) => Swatch::LineDot,
                    (false, _, true) => Swatch::Dashed,
                    _ => Swatch::Line,
                },
            })
            .collect();
        out.extend(self.legend_extra.iter().cloned());
        out
    }

    /// The legend laid out in centred rows above the plot, each entry's left x and row.
    fn legend_rows(entries: &[LegendEntry], left: f64, width: f64) -> Vec<(f64, usize)> {
        let widths: Vec<f64> = entries.iter().map(|e| 40.0 + text_width(&e.name, 12.0, false)).collect();
        let mut rows: Vec<Vec<usize>> = Vec::new();
        let mut used = f64::INFINITY;
        for (i, &w) in widths.iter().enumerate() {
            if used + w > width {
                rows.push(Vec::new());
                used = 0.0;
            }
            if let Some(r) = rows.last_mut() {
                r.push(i);
            }
            used += w;
        }
        let mut out = vec![(0.0, 0); entries.len()];
        for (k, row) in rows.iter().enumerate() {
            let total: f64 = row.iter().map(|&i| widths[i]).sum::<f64>() - 16.0;
            let mut x = left + (width - total).max(0.0) / 2.0;
            for &i in row {
                out[i] = (x, k);
                x += widths[i];
            }
        }
        out
    }

    /// Renders the figure as an SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = self.size;
        let inner = w - MARGIN_L - MARGIN_R;
        // The legend sits in rows between the title and the plot: it never hides data.
        let rows = |e: &[LegendEntry]| {
            Plot::legend_rows(e, MARGIN_L, inner).iter().map(|r| r.1 + 1).max().unwrap_or(0)
        };
        let top_for = |n: usize| LEGEND_TOP + LEGEND_ROW * n.max(1) as f64 + LEGEND_GAP;
        let first = self.axes(top_for(rows(&self.legend_entries(None))));
        // Series that the ranges leave out of view get no legend entry.
        let entries = self.legend_entries(Some(&first));
        let axes = if rows(&entries) == rows(&self.legend_entries(None)) {
            first
        } else {
            self.axes(top_for(rows(&entries)))
        };
        let mut c =
            Canvas { svg: Svg::new(w, h), placer: Placer::new(axes.area.pad(-2.0)), pending: Vec::new() };
        self.draw_axes(&mut c.svg, &axes);
        self.draw_data(&mut c, &axes);
        c.place_labels();
        self.draw_legend(&mut c.svg, &entries);
        c.svg.finish(&self.title)
    }

    /// Title, grid, zero line, frame, ticks and axis labels.
    fn draw_axes(&self, svg: &mut Svg, axes: &Axes) {
        let (w, h) = self.size;
        let a = axes.area;
        svg.text((w / 2.0, 24.0), &self.title, 16.0, "middle", 0.0, r#"font-weight="bold""#);
        let (xt, yt) = (&axes.xt, &axes.yt);
        let step = |t: &[f64]| if t.len() > 1 { t[1] - t[0] } else { 1.0 };
        svg.raw(r##"<g class="grid" stroke="#e3e3e3" stroke-width="1">"##);
        for &t in xt {
            let (x, _) = axes.map((t, axes.y.0));
            svg.line((x, a.y0), (x, a.y1), "#e3e3e3", 1.0, "");
        }
        for &t in yt {
            let (_, y) = axes.map((axes.x.0, t));
            svg.line((a.x0, y), (a.x1, y), "#e3e3e3", 1.0, "");
        }
        svg.raw("</g>");
        if axes.y.0 < 0.0 && axes.y.1 > 0.0 && !self.equal_aspect {
            let (_, y) = axes.map((axes.x.0, 0.0));
            svg.line((a.x0, y), (a.x1, y), "#9a9a9a", 1.0, "");
        }
        svg.rect((a.x0, a.y0, a.w(), a.h()), "none", "#333", r#"stroke-width="1""#);
        svg.mark(Kind::Frame, a);
        svg.raw(r##"<g class="ticks" font-size="12" fill="#222">"##);
        for &t in xt {
            let (x, _) = axes.map((t, axes.y.0));
            svg.line((x, a.y1), (x, a.y1 + 5.0), "#333", 1.0, "");
            svg.text((x, a.y1 + 19.0), &tick_label(t, step(xt)), 12.0, "middle", 0.0, "");
        }
        for &t in yt {
            let (_, y) = axes.map((axes.x.0, t));
            svg.line((a.x0 - 5.0, y), (a.x0, y), "#333", 1.0, "");
            svg.text((a.x0 - 8.0, y + 4.0), &tick_label(t, step(yt)), 12.0, "end", 0.0, "");
        }
        svg.raw("</g>");
        let band = if self.animation.is_some() { ANIM_BAND } else { 0.0 };
        svg.text(
            ((a.x0 + a.x1) / 2.0, h - band - 14.0),
            &self.x_label,
            14.0,
            "middle",
            0.0,
            r#"class="xlabel""#,
        );
        svg.text((20.0, (a.y0 + a.y1) / 2.0), &self.y_label, 14.0, "middle", -90.0, r#"class="ylabel""#);
    }

    /// Everything in data coordinates, clipped to the plot area: limit lines, shapes,
    /// series and the animation. Their labels are queued on the canvas.
    fn draw_data(&self, c: &mut Canvas, axes: &Axes) {
        let a = axes.area;
        let map = |p: (f64, f64)| axes.map(p);
        c.svg.raw(&format!(
            r#"<defs><clipPath id="area"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath></defs>"#,
            px(a.x0),
            px(a.y0),
            px(a.w()),
            px(a.h())
        ));
        c.svg.raw(r#"<g clip-path="url(#area)">"#);
        self.draw_limits(c, axes);
        let split_x = a.x0 + 0.62 * a.w();
        for sh in &self.shapes {
            c.shape(sh, &map, split_x);
        }
        for (s, color) in self.series.iter().zip(self.colors()) {
            draw_series(c, s, &color, &map, &a);
        }
        if let Some(an) = &self.animation {
            draw_animation(&mut c.svg, an, &map);
        }
        c.svg.raw("</g>");
        if let Some(an) = &self.animation {
            let band = ANIM_BAND;
            draw_time_band(&mut c.svg, an, (a.x0, self.size.1 - band, a.w(), band));
        }
    }

    /// Horizontal limit lines and vertical marker lines; their labels are queued, tried
    /// along the line first.
    fn draw_limits(&self, c: &mut Canvas, axes: &Axes) {
        let a = axes.area;
        for hl in self.hlines.iter().filter(|h| h.y.is_finite()) {
            let (_, y) = axes.map((axes.x.0, hl.y));
            c.svg.line(
                (a.x0, y),
                (a.x1, y),
                &hl.color,
                1.5,
                &format!(r#"stroke-dasharray="8 4" class="limit" data-value="{}""#, hl.y),
            );
            c.placer.add_segment((a.x0, y), (a.x1, y), 1.5);
            let mut p = Pending::new((a.x1 - 6.0, y), &hl.label, 12.0, &hl.color, "limit-label");
            let (w, hgt) = p.size_px();
            // Right to left along the line, above it for an upper limit, below for a lower one.
            let dy = if hl.y >= 0.0 { [-hgt - 3.0, 3.0] } else { [3.0, -hgt - 3.0] };
            for side in dy {
                for k in 0..12 {
                    let x0 = a.x1 - 6.0 - w - k as f64 * (a.w() - w - 12.0) / 11.0;
                    p.fixed.push(Rect { x0, y0: y + side, x1: x0 + w, y1: y + side + hgt });
                }
            }
            c.pending.push(p);
        }
        for (vx, label) in &self.vlines {
            let (x, _) = axes.map((*vx, axes.y.0));
            c.svg.line((x, a.y0), (x, a.y1), "#777", 1.0, r#"class="vline" stroke-dasharray="3 3""#);
            c.placer.add_segment((x, a.y0), (x, a.y1), 1.0);
            let mut p = Pending::new((x, a.y0 + 4.0), label, 11.0, "#555", "vline-label");
            let (w, hgt) = p.size_px();
            // Beside the line, from the top down, right then left.
            for k in 0..16 {
                let y0 = a.y0 + 4.0 + k as f64 * (a.h() - hgt - 8.0) / 15.0;
                p.fixed.push(Rect { x0: x + 4.0, y0, x1: x + 4.0 + w, y1: y0 + hgt });
                p.fixed.push(Rect { x0: x - 4.0 - w, y0, x1: x - 4.0, y1: y0 + hgt });
            }
            c.pending.push(p);
        }
    }

    /// The legend rows (outside the plot area, under the title), recorded as one box.
    fn draw_legend(&self, svg: &mut Svg, entries: &[LegendEntry]) {
        if entries.is_empty() {
            return;
        }
        let (w, _) = self.size;
        let at = Plot::legend_rows(entries, MARGIN_L, w - MARGIN_L - MARGIN_R);
        svg.raw(r#"<g class="legend">"#);
        let mut bx = Rect { x0: f64::INFINITY, y0: LEGEND_TOP, x1: f64::NEG_INFINITY, y1: LEGEND_TOP };
        for (e, &(x, row)) in entries.iter().zip(&at) {
            let y = LEGEND_TOP + 13.0 + LEGEND_ROW * row as f64;
            let mid = y - 4.0;
            match e.swatch {
                Swatch::Dot => svg.circle((x + 10.0, mid), 3.5, &e.color, "none", ""),
                Swatch::Line | Swatch::Dashed | Swatch::LineDot => {
                    let dash = if e.swatch == Swatch::Dashed { r#"stroke-dasharray="7 4""# } else { "" };
                    svg.line((x, mid), (x + 20.0, mid), &e.color, 2.5, dash);
                    if e.swatch == Swatch::LineDot {
                        svg.circle((x + 10.0, mid), 3.5, &e.color, "none", "");
                    }
                }
            }
            svg.text((x + 24.0, y), &e.name, 12.0, "start", 0.0, "");
            let tw = text_width(&e.name, 12.0, false);
            bx = Rect {
                x0: bx.x0.min(x - 2.0),
                y0: bx.y0,
                x1: bx.x1.max(x + 26.0 + tw),
                y1: y + DESCENT * 12.0 + 2.0,
            };
        }
        svg.mark(Kind::Legend, bx);
        svg.raw("</g>");
    }
}

/// One series: its polyline (points inside the plot area become obstacles for labels) and markers.
fn draw_series(c: &mut Canvas, s: &Series, color: &str, map: &dyn Fn((f64, f64)) -> (f64, f64), area: &Rect) {
    let pts: Vec<(f64, f64)> =
        s.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|&p| map(p)).collect();
    let text: Vec<String> = pts.iter().map(|p| format!("{},{}", px(p.0), px(p.1))).collect();
    let dash = if s.dashed { r#" stroke-dasharray="7 4""# } else { "" };
    c.svg.raw(&format!(
        r#"<polyline class="series" data-name="{}" data-points="{}" points="{}" fill="none" stroke="{color}" stroke-width="{}" stroke-linejoin="round"{dash}/>"#,
        esc(&s.name),
        s.points.len(),
        text.join(" "),
        px(s.width)
    ));
    c.placer.add_polyline(&pts, s.width);
    if s.markers {
        for &p in pts.iter().filter(|p| area.contains(&Rect::around(**p, 0.0))) {
            c.svg.circle(p, 3.0, color, "none", r#"class="marker""#);
            c.svg.mark(Kind::Marker, Rect::around(p, 3.0));
            c.placer.add_rect(Rect::around(p, 3.0));
        }
    }
}

/// The SMIL timing shared by every animated attribute of `a`: its duration, loop, and the
/// frames' key times (fractions of the motion, from [`Animation::times`]).
fn anim_timing(a: &Animation) -> String {
    let dur = format!("{}s", px(a.duration.max(0.1)));
    match key_times(a) {
        Some(k) => format!(r#"dur="{dur}" repeatCount="indefinite" keyTimes="{}""#, k.join(";")),
        None => format!(r#"dur="{dur}" repeatCount="indefinite""#),
    }
}

/// Each frame's time as a fraction of the motion (0 first, 1 last), or `None` when the
/// times are missing, not one per frame or span no time (the frames are then evenly spaced).
fn key_fractions(a: &Animation) -> Option<Vec<f64>> {
    let (first, last) = (*a.times.first()?, *a.times.last()?);
    let span = last - first;
    if a.times.len() != a.frames.len() || a.times.len() < 2 || span.is_nan() || span <= 0.0 {
        return None;
    }
    let mut prev = 0.0_f64;
    Some(
        a.times
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let f = if k + 1 == a.times.len() { 1.0 } else { ((t - first) / span).clamp(prev, 1.0) };
                prev = f;
                f
            })
            .collect(),
    )
}

fn key_times(a: &Animation) -> Option<Vec<String>> {
    key_fractions(a).map(|k| k.iter().map(|f| format!("{f:.5}")).collect())
}

fn draw_animation(svg: &mut Svg, a: &Animation, map: &dyn Fn((f64, f64)) -> (f64, f64)) {
    if a.frames.is_empty() {
        return;
    }
    let timing = anim_timing(a);
    let pts = |pl: &[(f64, f64)]| {
        pl.iter()
            .map(|&p| {
                let (x, y) = map(p);
                format!("{},{}", px(x), px(y))
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    // The tool's trace, drawn whole.
    let trace: Vec<(f64, f64)> = a.frames.iter().map(|f| f.tool).collect();
    svg.raw(&format!(
        r##"<polyline class="trace" points="{}" fill="none" stroke="#888" stroke-width="1.2" stroke-dasharray="4 3"/>"##,
        pts(&trace)
    ));
    let first = &a.frames[0];
    if let Some(&base) = first.links.first() {
        draw_ground(svg, map(base));
    }
    let values: Vec<String> = a.frames.iter().map(|f| pts(&f.links)).collect();
    svg.raw(&format!(
        r#"<polyline class="anim-links" points="{}" fill="none" stroke="{}" stroke-width="6" stroke-linecap="round" stroke-linejoin="round"><animate attributeName="points" {timing} values="{}"/></polyline>"#,
        pts(&first.links),
        a.color,
        values.join(";")
    ));
    // Joint markers: circles (revolute) by their centre, squares (prismatic) by their corner.
    for (j, &(p0, prismatic)) in first.joints.iter().enumerate() {
        let off = if prismatic { -6.0 } else { 0.0 };
        let at = |f: &AnimFrame| map(f.joints.get(j).map(|x| x.0).unwrap_or(p0));
        let xs: Vec<String> = a.frames.iter().map(|f| px(at(f).0 + off)).collect();
        let ys: Vec<String> = a.frames.iter().map(|f| px(at(f).1 + off)).collect();
        let (x, y) = map(p0);
        let (tag, ax, ay, shape) = if prismatic {
            ("rect", "x", "y", r#"width="12" height="12""#)
        } else {
            ("circle", "cx", "cy", r#"r="6""#)
        };
        svg.raw(&format!(
            r##"<{tag} class="anim-joint" {ax}="{}" {ay}="{}" {shape} fill="white" stroke="#222" stroke-width="2"><animate attributeName="{ax}" {timing} values="{}"/><animate attributeName="{ay}" {timing} values="{}"/></{tag}>"##,
            px(x + off),
            px(y + off),
            xs.join(";"),
            ys.join(";")
        ));
    }
    let tx: Vec<String> = a.frames.iter().map(|f| px(map(f.tool).0)).collect();
    let ty: Vec<String> = a.frames.iter().map(|f| px(map(f.tool).1)).collect();
    let (x, y) = map(first.tool);
    svg.raw(&format!(
        r##"<circle class="anim-tool" cx="{}" cy="{}" r="4" fill="#D55E00"><animate attributeName="cx" {timing} values="{}"/><animate attributeName="cy" {timing} values="{}"/></circle>"##,
        px(x),
        px(y),
        tx.join(";"),
        ty.join(";")
    ));
}

/// The ground under a fixed base at `(x, y)` px: a bar below the base joint's marker with
/// hatching under it, as in a textbook drawing.
fn draw_ground(svg: &mut Svg, (x, y): (f64, f64)) {
    let top = y + 9.0;
    let mut d = format!("M{},{} H{}", px(x - 16.0), px(top), px(x + 16.0));
    for k in 0..5 {
        let hx = x - 10.0 + 7.0 * k as f64;
        d.push_str(&format!(" M{},{} l-6,6", px(hx), px(top)));
    }
    svg.raw(&format!(r##"<path class="ground" d="{d}" fill="none" stroke="#222" stroke-width="1.5"/>"##));
}

/// Below the axes, in `(x, y, w, h)`: "t = … s" showing the motion's time at each frame (one
/// text per distinct reading, shown while its frame is nearest), and a progress bar, both on
/// the animation's clock.
fn draw_time_band(svg: &mut Svg, a: &Animation, (x, y, w, h): (f64, f64, f64, f64)) {
    let dur = format!("{}s", px(a.duration.max(0.1)));
    let base = y + h - 10.0;
    svg.raw(r##"<g class="time-readout" font-size="13" fill="#222">"##);
    for (text, from, to) in readouts(a) {
        let show = match (from > 0.0, to < 1.0) {
            (false, true) => format!(r#"values="inline;none" keyTimes="0;{to:.5}""#),
            (true, true) => format!(r#"values="none;inline;none" keyTimes="0;{from:.5};{to:.5}""#),
            (true, false) => format!(r#"values="none;inline" keyTimes="0;{from:.5}""#),
            (false, false) => String::new(),
        };
        let (display, anim) = if show.is_empty() {
            ("inline", String::new())
        } else {
            (
                if from > 0.0 { "none" } else { "inline" },
                format!(
                    r#"<animate attributeName="display" calcMode="discrete" dur="{dur}" repeatCount="indefinite" {show}/>"#
                ),
            )
        };
        svg.raw(&format!(
            r#"<text x="{}" y="{}" display="{display}">{}{anim}</text>"#,
            px(x),
            px(base),
            super::esc(&text)
        ));
    }
    svg.raw("</g>");
    let (bx, bw) = (x + 96.0, (w - 96.0).max(10.0));
    let by = base - 9.0;
    svg.rect((bx, by, bw, 7.0), "#e6e6e6", "none", r#"class="time-track""#);
    svg.raw(&format!(
        r##"<rect class="time-bar" x="{}" y="{}" width="0" height="7" fill="#0072B2"><animate attributeName="width" dur="{dur}" repeatCount="indefinite" values="0;{}"/></rect>"##,
        px(bx),
        px(by),
        px(bw)
    ));
}

/// The time readouts of an animation: each distinct "t = … s" and the part of the loop
/// (fractions from, to) in which its frames are the nearest.
fn readouts(a: &Animation) -> Vec<(String, f64, f64)> {
    let n = a.frames.len();
    let keys = key_fractions(a)
        .unwrap_or_else(|| (0..n).map(|k| if n > 1 { k as f64 / (n - 1) as f64 } else { 0.0 }).collect());
    let text = |k: usize| match a.times.get(k) {
        Some(t) => format!("t = {t:.2} s"),
        None => format!("frame {}", k + 1),
    };
    let mut out: Vec<(String, f64, f64)> = Vec::new();
    for k in 0..n {
        let from = if k == 0 { 0.0 } else { 0.5 * (keys[k - 1] + keys[k]) };
        let to = if k + 1 == n { 1.0 } else { 0.5 * (keys[k] + keys[k + 1]) };
        match out.last_mut() {
            Some(last) if last.0 == text(k) => last.2 = to,
            _ => out.push((text(k), from, to)),
        }
    }
    out.retain(|r| r.2 > r.1 || n == 1);
    out
}

/// "Nice" tick positions (steps of 1, 2 or 5 times a power of ten) covering `[lo, hi]`,
/// about `target` of them, all inside the range.
pub fn ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let exp = raw.log10().floor();
    let mag = 10f64.powf(exp);
    // The step of 1, 2, 5 or 10 times 10^exp whose tick count is closest to the target.
    let count = |m: f64| ((hi - lo) / (m * mag)).floor() + 1.0;
    let m = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .min_by(|a, b| (count(*a) - target as f64).abs().total_cmp(&(count(*b) - target as f64).abs()))
        .unwrap_or(1.0);
    let step = m * mag;
    let start = (lo / step - 1e-9).ceil() as i64;
    let end = (hi / step + 1e-9).floor() as i64;
    // k * m / 10^-exp rounds better than k * (m * 10^exp) (0.6, not 0.6000000000000001).
    let at = |k: i64| if exp < 0.0 { k as f64 * m / 10f64.powf(-exp) } else { k as f64 * step };
    (start..=end).map(at).map(|t| if t.abs() < step * 1e-9 { 0.0 } else { t }).collect()
}

/// A tick label with as many decimals as the step needs.
pub fn tick_label(t: f64, step: f64) -> String {
    let decimals = if step >= 1.0 { 0 } else { (-step.log10().floor()) as usize + 1 };
    let s = format!("{t:.decimals$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" { "0".into() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_inside() {
        assert_eq!(ticks(0.0, 1.0, 5), vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        let t = ticks(-2.37, 13.1, 6);
        assert!(t.iter().all(|&x| (-2.37..=13.1).contains(&x)), "{t:?}");
        assert!(t.len() >= 4 && t.len() <= 10, "{t:?}");
        assert_eq!(ticks(1.0, 1.0, 5), vec![1.0]);
        assert_eq!(tick_label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(tick_label(-0.0, 0.5), "0");
        assert_eq!(tick_label(150.0, 50.0), "150");
    }

    #[test]
    fn plot_has_axes_title_legend_series_and_limits() {
        let p = Plot::new("Torque <joint 1>", "t (s)", "tau1 (N m)")
            .series(Series::new("exact", vec![(0.0, 1.0), (1.0, 3.0), (2.0, 2.0)]))
            .series(Series::new("report", vec![(0.0, 0.5), (2.0, 1.0)]).dashed())
            .hline(150.0, "effort limit 150 N m", "#c00");
        let s = p.to_svg();
        assert!(s.contains("Torque &lt;joint 1&gt;"));
        assert!(s.contains(r#"class="series" data-name="exact" data-points="3""#));
        assert!(s.contains(r#"class="limit" data-value="150""#));
        assert!(s.contains("t (s)") && s.contains("tau1 (N m)"));
        assert!(s.contains(r#"class="legend""#));
        assert!(s.ends_with("</svg>\n"));
    }

    #[test]
    fn an_animation_has_a_readout_a_ground_and_a_bar_below_its_axes() {
        let frame = |x: f64| AnimFrame {
            links: vec![(0.0, 0.0), (x, 1.0)],
            joints: vec![((0.0, 0.0), false)],
            tool: (x, 1.0),
        };
        let mut p = Plot::new("a", "x (m)", "y (m)").equal();
        p.size = (720.0, 560.0);
        p.animation = Some(Animation {
            duration: 2.0,
            frames: vec![frame(0.0), frame(0.5), frame(1.0)],
            times: vec![0.0, 0.5, 2.0],
            color: "#000".into(),
        });
        let s = p.to_svg();
        // The frames sit at their times, not evenly.
        assert!(s.contains(r#"keyTimes="0.00000;0.25000;1.00000""#), "{s}");
        // One readout per frame, each shown while its frame is the nearest.
        assert!(s.contains(">t = 0.00 s<") && s.contains(">t = 0.50 s<") && s.contains(">t = 2.00 s<"));
        assert_eq!(s.matches(r#"attributeName="display""#).count(), 3);
        assert!(s.contains(r#"values="none;inline;none" keyTimes="0;0.12500;0.62500""#), "{s}");
        assert!(s.contains(r#"class="ground""#));
        // The bar lies in the band below the plot frame, which ends 56 + 28 px above the bottom.
        let bar_y: f64 = s
            .split(r#"class="time-bar" x="174" y=""#)
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|y| y.parse().ok())
            .unwrap_or_else(|| panic!("no time bar: {s}"));
        assert!(bar_y > 560.0 - 56.0 - 28.0 + 40.0 && bar_y < 560.0, "{bar_y}");
        // Without times the frames are evenly spaced and the readout counts frames.
        if let Some(a) = p.animation.as_mut() {
            a.times.clear();
        }
        let s = p.to_svg();
        assert!(!s.contains("keyTimes=\"0.0") && s.contains(">frame 2<"), "{s}");
    }

    #[test]
    fn degenerate_data_does_not_break() {
        let p = Plot::new("flat", "x", "y")
            .series(Series::new("c", vec![(0.0, 2.0), (1.0, 2.0), (f64::NAN, 1.0)]))
            .series(Series::new("empty", vec![]));
        let s = p.to_svg();
        assert!(!s.contains("NaN") && !s.contains("inf"), "{s}");
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn ticks() {
        assert_eq!(crate::svg::plot::ticks(0.0, 2.0, 5), vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    }
}
