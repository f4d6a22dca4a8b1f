//! `index.html`: the summary's blocks, then every figure, as a page that reads on a phone
//! (360 px) as on a wide screen.
//!
//! - A viewport tag; the page never scrolls sideways: tables and matrices scroll inside
//!   their own box ([`super::page::blocks_html`] wraps them), long words break.
//! - Figures are inline SVG, numbered in page order ("Figure N.", animations "Animation
//!   N." after the figure of their path), in a grid of one or more columns. Each figure is
//!   shown at least as wide as makes its smallest text [`MIN_TEXT_PX`] CSS pixels
//!   ([`min_width`]); a narrower screen scrolls the figure inside its box.
//! - Each animation has Pause/Play and Restart buttons; a reader whose system asks for
//!   reduced motion gets it paused at its start. The buttons are driven by a tiny inline
//!   script (SMIL can only be paused from script: `pauseAnimations`); without script the
//!   animations simply play, and the buttons stay hidden.
//!
//! The SVG files are written beside the page too; each figure links to its file.

use rpr_dh::Robot;

use super::figures::Figure;
use super::page::{Block, blocks_html, is_animation, labels};
use crate::svg::esc;

/// The smallest figure text on the page, CSS px.
pub const MIN_TEXT_PX: f64 = 10.0;

/// The page's style sheet. The figure grid has as many columns as fit at least `--col` px
/// wide (the widest figure's `--min`); figures fill their column (at most 960 px) but never
/// shrink below their own `--min` width (see [`min_width`]): below that their box scrolls.
const STYLE: &str = "*,*::before,*::after{box-sizing:border-box}\
html{-webkit-text-size-adjust:100%;text-size-adjust:100%}\
body{margin:0;font-family:Helvetica,Arial,sans-serif;color:#222;line-height:1.45;overflow-wrap:break-word}\
main{max-width:1520px;margin:0 auto;padding:1em 12px 3em}\
h1{font-size:1.6em;line-height:1.2}h2{margin-top:1.6em}p{max-width:75ch}\
.table-wrap{overflow-x:auto;margin:1em 0;max-width:100%}\
table{border-collapse:collapse;font-size:0.9em}td,th{border:1px solid #bbb;padding:4px 8px;vertical-align:top;text-align:left}\
th{background:#f0f0f0}math{font-size:1.1em}\
pre{background:#f7f7f7;padding:0.6em;overflow-x:auto;max-width:100%}\
.figures{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(100%,var(--col)),1fr));gap:28px 24px}\
.figures figure{margin:0 auto;width:100%;min-width:0;max-width:max(960px,var(--min))}\
.fig-box{overflow-x:auto;border:1px solid #ddd}\
.fig-box svg{display:block;width:100%;height:auto;min-width:var(--min)}\
figcaption{font-size:0.9em;margin-top:0.4em}\
.controls{display:flex;flex-wrap:wrap;gap:8px;align-items:center;margin-top:0.4em}\
.controls button{font:inherit;font-size:0.9em;padding:4px 14px;min-height:32px;border:1px solid #888;border-radius:4px;background:#f4f4f4;color:#222;cursor:pointer}\
.controls button:focus-visible{outline:2px solid #0072B2;outline-offset:2px}\
.controls .note{display:none;font-size:0.85em;color:#555}\
@media (prefers-reduced-motion: reduce){.controls .note:not([hidden]){display:inline}}\
@media (max-width:480px){main{padding:0.5em 8px 2em}h1{font-size:1.35em}}";

/// Pause/Play and Restart for each animation; reduced motion: paused at the start, with a
/// note saying why until a button is pressed. No `<` or `&` in it (the page is also
/// well-formed XML).
const SCRIPT: &str = "(function () {\n\
  var reduce = window.matchMedia('(prefers-reduced-motion: reduce)').matches;\n\
  document.querySelectorAll('figure.animation').forEach(function (fig) {\n\
    var svg = fig.querySelector('svg');\n\
    var controls = fig.querySelector('.controls');\n\
    var toggle = fig.querySelector('button.toggle');\n\
    var restart = fig.querySelector('button.restart');\n\
    var note = fig.querySelector('.note');\n\
    if (!svg || !svg.pauseAnimations) return;\n\
    function show() {\n\
      var paused = svg.animationsPaused();\n\
      toggle.textContent = paused ? 'Play' : 'Pause';\n\
      toggle.setAttribute('aria-label', (paused ? 'Play ' : 'Pause ') + fig.dataset.name);\n\
    }\n\
    if (reduce) { svg.pauseAnimations(); svg.setCurrentTime(0); }\n\
    toggle.addEventListener('click', function () {\n\
      if (svg.animationsPaused()) svg.unpauseAnimations(); else svg.pauseAnimations();\n\
      note.hidden = true;\n\
      show();\n\
    });\n\
    restart.addEventListener('click', function () {\n\
      svg.setCurrentTime(0); svg.unpauseAnimations(); note.hidden = true; show();\n\
    });\n\
    controls.hidden = false;\n\
    show();\n\
  });\n\
})();\n";

/// `index.html`: the summary's tables, then every figure and animation in page order.
pub fn index_html(robot: &Robot, figs: &[Figure], summary: &[Block]) -> String {
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n");
    s.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n");
    s.push_str(&format!("<title>rpr report: {}</title>\n", esc(robot.name())));
    s.push_str(&format!("<style>{STYLE}</style>\n</head>\n<body>\n<main>\n"));
    s.push_str(&blocks_html(summary));
    let col = figs.iter().filter_map(|f| min_width(&f.svg)).fold(0.0, f64::max).ceil();
    s.push_str(&format!(
        "<h2 id=\"figures\">Figures</h2>\n<p>Each figure links to its SVG file. On a narrow screen a figure \
         scrolls sideways inside its box, which keeps its text at least {MIN_TEXT_PX} px.</p>\n\
         <div class=\"figures\" style=\"--col:{col}px\">\n"
    ));
    for (f, label) in figs.iter().zip(labels(figs)) {
        figure_html(&mut s, f, &label);
    }
    s.push_str(
        "</div>\n<p><a href=\"summary.md\">summary.md</a> holds the same numbers as text.</p>\n</main>\n",
    );
    if figs.iter().any(is_animation) {
        s.push_str(&format!("<script>\n{SCRIPT}</script>\n"));
    }
    s.push_str("</body>\n</html>\n");
    s
}

/// One `<figure>`: the SVG inline (its ids prefixed with the file's stem), the animation
/// controls, and the caption with its label and a link to the SVG file.
fn figure_html(s: &mut String, f: &Figure, label: &str) {
    let stem = f.file.rsplit_once('.').map_or(f.file.as_str(), |(a, _)| a);
    let id = esc(stem);
    let anim = is_animation(f);
    let min = min_width(&f.svg).map(|w| format!(" style=\"--min:{}px\"", w.ceil())).unwrap_or_default();
    s.push_str(&format!(
        "<figure id=\"{id}\" class=\"{}\" data-name=\"{}\"{min}>\n<div class=\"fig-box\">\n",
        if anim { "animation" } else { "plot" },
        esc(&f.title)
    ));
    s.push_str(&inline_svg(&f.svg, stem));
    s.push_str("</div>\n");
    if anim {
        s.push_str(
            "<div class=\"controls\" hidden=\"hidden\"><button type=\"button\" class=\"toggle\">Pause</button>\
             <button type=\"button\" class=\"restart\">Restart</button>\
             <span class=\"note\">Paused at the start: your system asks for reduced motion.</span></div>\n",
        );
    }
    // An animation's title says "Animation: …"; its label says so already.
    let title = if anim { f.title.trim_start_matches("Animation: ") } else { &f.title };
    s.push_str(&format!(
        "<figcaption><b>{} {}.</b> {} <a href=\"{file}\">{file}</a></figcaption>\n</figure>\n",
        esc(label),
        esc(title.trim_end_matches('.')),
        esc(&f.caption),
        file = esc(&f.file)
    ));
}

/// An SVG document made fit to sit inside the page: no XML declaration, every `id` (and
/// each `url(#…)` and `href="#…"` that names one) prefixed with `prefix-`, so two figures'
/// clip paths cannot clash.
pub fn inline_svg(svg: &str, prefix: &str) -> String {
    let body = match svg.strip_prefix("<?xml") {
        Some(rest) => rest.split_once("?>").map_or(rest, |(_, b)| b).trim_start(),
        None => svg,
    };
    let p = esc(prefix);
    body.replace(" id=\"", &format!(" id=\"{p}-"))
        .replace("url(#", &format!("url(#{p}-"))
        .replace("href=\"#", &format!("href=\"#{p}-"))
}

/// The width, CSS px, at which an SVG's smallest text (its smallest `font-size`, in the
/// units of its `viewBox`) is [`MIN_TEXT_PX`]: its viewBox width times `MIN_TEXT_PX` over
/// that size. `None` for an SVG without a viewBox or text.
pub fn min_width(svg: &str) -> Option<f64> {
    let vb = svg.split_once("viewBox=\"")?.1.split('"').next()?;
    let width: f64 = vb.split_whitespace().nth(2)?.parse().ok()?;
    let smallest = svg
        .split("font-size=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next()?.trim_end_matches("px").parse::<f64>().ok())
        .filter(|x| *x > 0.0)
        .fold(f64::INFINITY, f64::min);
    smallest.is_finite().then(|| width * MIN_TEXT_PX / smallest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::page::{MathCell, number_figures};

    fn fig(file: &str, number: Option<u32>, svg: &str) -> Figure {
        Figure {
            file: file.into(),
            number,
            title: format!("title of {file}"),
            caption: format!("caption of {file}"),
            svg: svg.into(),
        }
    }

    const SVG: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"720\" height=\"450\" viewBox=\"0 0 720 450\"><defs><clipPath id=\"area\"><rect x=\"0\" y=\"0\" width=\"1\" height=\"1\"/></clipPath></defs><g clip-path=\"url(#area)\"><text font-size=\"12\">a</text></g></svg>\n";

    fn page(figs: &mut [Figure]) -> String {
        number_figures(figs);
        let blocks = vec![
            Block::Heading(1, "r".into()),
            Block::Table(vec!["a".into()], vec![vec!["1".into()]]),
            Block::MathTable(vec!["m".into()], vec![vec![MathCell::Text("x".into())]]),
        ];
        index_html(&Robot::report_arm(), figs, &blocks)
    }

    #[test]
    fn the_page_has_a_viewport_and_every_table_scrolls_in_its_own_box() {
        let html = page(&mut [fig("fig01-a.svg", Some(1), SVG)]);
        assert!(html.contains(r#"<meta name="viewport" content="width=device-width, initial-scale=1"/>"#));
        let tables = html.matches("<table").count();
        assert_eq!(tables, 2);
        assert_eq!(html.matches("<div class=\"table-wrap\">\n<table>").count(), tables, "{html}");
        assert!(
            STYLE.contains(".table-wrap{overflow-x:auto")
                && STYLE.contains("pre{")
                && STYLE.contains("overflow-x:auto")
        );
        // Well-formed (XHTML-compatible) markup, one id per element.
        let doc = roxmltree::Document::parse(html.trim_start_matches("<!DOCTYPE html>\n")).unwrap();
        let ids: Vec<&str> = doc.descendants().filter_map(|n| n.attribute("id")).collect();
        let unique: std::collections::BTreeSet<&&str> = ids.iter().collect();
        assert_eq!(unique.len(), ids.len(), "{ids:?}");
    }

    #[test]
    fn figures_are_numbered_in_page_order_with_animations_apart() {
        let mut figs = [
            fig("fig01-a.svg", Some(1), SVG),
            fig("fig03-path.svg", Some(3), SVG),
            fig("anim-m.svg", None, SVG),
            fig("fig04-b.svg", None, SVG),
            fig("anim-n.svg", None, SVG),
        ];
        let html = page(&mut figs);
        let numbers: Vec<Option<u32>> = figs.iter().map(|f| f.number).collect();
        assert_eq!(numbers, [Some(1), Some(2), None, Some(3), None]);
        assert_eq!(labels(&figs), ["Figure 1.", "Figure 2.", "Animation 1.", "Figure 3.", "Animation 2."]);
        // In the page, in that order, each with its caption and a link to its file.
        let at = |needle: &str| html.find(needle).unwrap_or_else(|| panic!("{needle} not in the page"));
        let order = [
            "<b>Figure 1. title of fig01-a.svg.</b>",
            "<b>Figure 2. title of fig03-path.svg.</b>",
            "<b>Animation 1. title of anim-m.svg.</b>",
            "<b>Figure 3. title of fig04-b.svg.</b>",
            "<b>Animation 2. title of anim-n.svg.</b>",
        ];
        assert!(order.windows(2).all(|w| at(w[0]) < at(w[1])), "{html}");
        assert!(html.contains("<a href=\"fig04-b.svg\">fig04-b.svg</a></figcaption>"));
        // Each inline SVG has its own clip path.
        assert!(html.contains("id=\"fig03-path-area\"") && html.contains("url(#anim-n-area)"));
        assert!(!html.contains("<?xml"));
    }

    #[test]
    fn animations_get_controls_and_reduced_motion_starts_them_paused() {
        let html = page(&mut [fig("fig01-a.svg", Some(1), SVG), fig("anim-m.svg", None, SVG)]);
        assert_eq!(html.matches("<button type=\"button\" class=\"toggle\">").count(), 1);
        assert_eq!(html.matches("<button type=\"button\" class=\"restart\">").count(), 1);
        assert!(STYLE.contains("@media (prefers-reduced-motion: reduce)"));
        assert!(SCRIPT.contains("matchMedia('(prefers-reduced-motion: reduce)')"));
        assert!(SCRIPT.contains("if (reduce) { svg.pauseAnimations(); svg.setCurrentTime(0); }"));
        // The script needs no escaping in XML and loads nothing.
        assert!(!SCRIPT.contains('<') && !SCRIPT.contains('&') && !html.contains("<script src"));
        // Without an animation there is no script.
        let still = page(&mut [fig("fig01-a.svg", Some(1), SVG)]);
        assert!(!still.contains("<script") && !still.contains("class=\"controls\""));
    }

    #[test]
    fn each_figure_is_shown_wide_enough_for_its_smallest_text() {
        let html = page(&mut [fig("fig01-a.svg", Some(1), SVG)]);
        // 720 px wide, smallest text 12 px: 600 px keeps it at 10 px.
        assert!(html.contains("<figure id=\"fig01-a\" class=\"plot\" data-name=\"title of fig01-a.svg\" style=\"--min:600px\">"), "{html}");
        assert_eq!(min_width("<svg viewBox=\"0 0 720 450\"></svg>"), None);
        assert_eq!(min_width("<svg><text font-size=\"12\">a</text></svg>"), None);
        assert_eq!(
            min_width("<svg viewBox=\"0 0 360 200\"><g font-size=\"9\"><text>a</text></g></svg>"),
            Some(400.0)
        );
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn inline_svg() {
        let svg =
            "<?xml version=\"1.0\"?>\n<svg><clipPath id=\"area\"/><g clip-path=\"url(#area)\"/></svg>\n";
        assert_eq!(
            crate::report::html::inline_svg(svg, "fig01"),
            "<svg><clipPath id=\"fig01-area\"/><g clip-path=\"url(#fig01-area)\"/></svg>\n"
        );
    }

    #[test]
    fn min_width() {
        let svg =
            r#"<svg viewBox="0 0 720 450"><text font-size="12">a</text><text font-size="10">b</text></svg>"#;
        assert_eq!(crate::report::html::min_width(svg), Some(720.0));
    }
}
