//! A small SVG writer for rpr's figures: line plots with axes, ticks, units,
//! titles, legends and limit lines (`plot`), drawings of an arm with its links,
//! joints, frames and centres of mass (`arm`), and self-contained SMIL
//! animations (`plot::Animation`). No fonts, no system libraries: the output
//! is plain SVG 1.1 text that every browser shows.

pub(crate) mod arm;
pub(crate) mod decimate;
mod draw;
pub mod layout;
pub(crate) mod plot;

use std::fmt::Write as _;

use layout::{Kind, Placed, Rect};

/// Escapes text for XML content and attribute values.
pub(crate) fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '&' => o.push_str("&amp;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// The series colours, in order (colour-blind-safe Okabe–Ito palette, then greys).
pub(crate) const PALETTE: [&str; 8] =
    ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#999999"];

/// An SVG document being written: a fixed pixel size, a body of elements, and the
/// boxes of the texts, markers, legends and plot frame placed so far.
#[derive(Debug, Clone)]
pub(crate) struct Svg {
    width: f64,
    height: f64,
    body: String,
    placed: Vec<Placed>,
}

/// Formats a pixel coordinate with two decimals.
pub(crate) fn px(x: f64) -> String {
    let s = format!("{x:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() { "0".into() } else { s.to_string() }
}

impl Svg {
    /// An empty document of `width` x `height` pixels.
    pub(crate) fn new(width: f64, height: f64) -> Svg {
        Svg { width, height, body: String::new(), placed: Vec::new() }
    }

    /// Records a box (a marker, a legend, the plot frame) in the layout record.
    pub(crate) fn mark(&mut self, kind: Kind, rect: Rect) {
        self.placed.push(Placed { kind, rect });
    }

    /// Appends raw SVG markup (the caller escapes text).
    pub(crate) fn raw(&mut self, markup: &str) {
        self.body.push_str(markup);
        self.body.push('\n');
    }

    /// A straight line.
    pub(crate) fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: &str, width: f64, extra: &str) {
        let _ = writeln!(
            self.body,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{stroke}" stroke-width="{}" {extra}/>"#,
            px(a.0),
            px(a.1),
            px(b.0),
            px(b.1),
            px(width)
        );
    }

    /// A circle.
    pub(crate) fn circle(&mut self, c: (f64, f64), r: f64, fill: &str, stroke: &str, extra: &str) {
        let _ = writeln!(
            self.body,
            r#"<circle cx="{}" cy="{}" r="{}" fill="{fill}" stroke="{stroke}" {extra}/>"#,
            px(c.0),
            px(c.1),
            px(r)
        );
    }

    /// A rectangle from its top-left corner.
    pub(crate) fn rect(&mut self, (x, y, w, h): (f64, f64, f64, f64), fill: &str, stroke: &str, extra: &str) {
        let _ = writeln!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{fill}" stroke="{stroke}" {extra}/>"#,
            px(x),
            px(y),
            px(w),
            px(h)
        );
    }

    /// Text at a point; `anchor` is `start`, `middle` or `end`; `rotate` in degrees. Its
    /// box ([`layout::text_rect`]; bold when `extra` says so) goes in the layout record.
    pub(crate) fn text(
        &mut self,
        at: (f64, f64),
        s: &str,
        size: f64,
        anchor: &str,
        rotate: f64,
        extra: &str,
    ) {
        let bold = extra.contains(r#"font-weight="bold""#);
        self.mark(Kind::Text, layout::text_rect(at, s, size, anchor, rotate, bold));
        let transform = if rotate != 0.0 {
            format!(r#" transform="rotate({} {} {})""#, px(rotate), px(at.0), px(at.1))
        } else {
            String::new()
        };
        let _ = writeln!(
            self.body,
            r#"<text x="{}" y="{}" font-size="{}" text-anchor="{anchor}"{transform} {extra}>{}</text>"#,
            px(at.0),
            px(at.1),
            px(size),
            esc(s)
        );
    }

    /// The finished document (with an XML declaration and a white background). Its
    /// `<metadata id="rpr-layout">` lists the placed boxes, one `K x0 y0 x1 y1` a line
    /// (K: [`layout::Kind::code`]; read back by [`layout::parse_record`]).
    pub(crate) fn finish(self, title: &str) -> String {
        let mut s = String::with_capacity(self.body.len() + 400);
        let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif">"#,
            w = px(self.width),
            h = px(self.height)
        );
        let _ = writeln!(s, "<title>{}</title>", esc(title));
        s.push_str(r#"<metadata id="rpr-layout">"#);
        for p in &self.placed {
            let r = p.rect;
            let _ = write!(s, "\n{} {} {} {} {}", p.kind.code(), px(r.x0), px(r.y0), px(r.x1), px(r.y1));
        }
        s.push_str("\n</metadata>\n");
        let _ = writeln!(
            s,
            r#"<rect x="0" y="0" width="{}" height="{}" fill="white"/>"#,
            px(self.width),
            px(self.height)
        );
        s.push_str(&self.body);
        s.push_str("</svg>\n");
        s
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn esc() {
        assert_eq!(crate::svg::esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
