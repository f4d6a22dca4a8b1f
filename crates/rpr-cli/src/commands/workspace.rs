//! `rpr workspace`: the reachable and dexterous workspace of a planar arm's tool point
//! (rpr-kin's `workspace_analysis`), as numbers and an SVG figure.
//!
//! The reachable workspace is every tool point over the joint-limit box; the dexterous
//! one the points reachable at every tool angle of `--phi` (default the eight angles
//! k pi/4). Both are occupancy grids of `--resolution` cells along the longer side:
//! areas over-estimate by at most perimeter x cell size.

use serde_json::{Value, json};

use super::ik::kin_err;
use crate::Ctx;
use crate::atomic::write_atomic;
use crate::cli::WorkspaceArgs;
use crate::error::{CliError, Result};
use crate::output::{emit, num, vec_json};
use crate::svg::plot::{Plot, Series, Shape};

/// The default tool angles of the dexterous workspace: k pi/4, k = 0..8.
pub fn default_phis() -> Vec<f64> {
    (0..8)
        .map(|k| k as f64 * std::f64::consts::FRAC_PI_4 - std::f64::consts::PI + std::f64::consts::FRAC_PI_4)
        .collect()
}

/// How much the grid's area can exceed the true area, m²: the boundary's length times the
/// cell size (only cells the boundary crosses can be partly outside the region).
pub fn area_bound(r: &rpr_kin::Region) -> f64 {
    let perimeter: f64 = r
        .boundary
        .iter()
        .map(|l| {
            l.iter().zip(l.iter().cycle().skip(1)).map(|(a, b)| (b[0] - a[0]).hypot(b[1] - a[1])).sum::<f64>()
        })
        .sum();
    perimeter * r.cell
}

/// An area with the digits its bound supports, and the bound: the area rounded to the
/// bound's leading decade, the bound to two significant digits (a zero or non-finite bound:
/// the area as it is).
pub fn area_text(area: f64, bound: f64) -> (String, Option<String>) {
    if !(bound.is_finite() && bound > 0.0) {
        return (format!("{} m²", crate::output::fmt_num(area)), None);
    }
    let decade = bound.log10().floor();
    let decimals = (-decade).max(0.0) as usize;
    let step = 10f64.powf(decade);
    let bound_decimals = (1.0 - decade).max(0.0) as usize;
    (format!("{:.decimals$} m²", (area / step).round() * step), Some(format!("{bound:.bound_decimals$} m²")))
}

/// A region's area for a legend: "151 m², over by ≤ 6.5 m²".
fn legend_area(r: &rpr_kin::Region) -> String {
    match area_text(r.area, area_bound(r)) {
        (a, Some(b)) => format!("{a}, over by ≤ {b}"),
        (a, None) => a,
    }
}

fn region_json(r: &rpr_kin::Region) -> Value {
    json!({
        "area": num(r.area),
        "area_bound": num(area_bound(r)),
        "bounds": vec_json(&r.bounds),
        "cell": num(r.cell),
        "cells": r.occupied.iter().filter(|o| **o).count(),
        "samples": r.samples,
        "boundary_loops": r.boundary.len(),
    })
}

/// Maps a workspace error: too costly an arm is bad input (exit 2) with the way out.
pub fn workspace_err(e: rpr_kin::KinError) -> CliError {
    match e {
        rpr_kin::KinError::TooCostly { .. } => CliError::BadArgument(format!(
            "{e}; the grid sweep grows as 2^joints: raise the cap with --max-samples N to run it anyway (about 10^6 to 10^7 joint evaluations a second)"
        )),
        other => kin_err(other),
    }
}

/// Computes the workspace: the JSON numbers and the figure.
pub fn workspace(robot: &rpr_dh::Robot, phis: &[f64], resolution: usize) -> Result<(Value, Plot)> {
    let opts = rpr_kin::WorkspaceOptions { resolution, ..rpr_kin::WorkspaceOptions::default() };
    workspace_with(robot, phis, &opts, false)
}

/// [`workspace`] with all options; with `bar`, a progress bar on stderr while a long sweep
/// runs (shown after a second).
pub fn workspace_with(
    robot: &rpr_dh::Robot,
    phis: &[f64],
    opts: &rpr_kin::WorkspaceOptions,
    bar: bool,
) -> Result<(Value, Plot)> {
    let progress = rpr_kin::SweepProgress::default();
    let done = std::sync::atomic::AtomicBool::new(false);
    let w = std::thread::scope(|scope| {
        if bar {
            scope.spawn(|| show_progress(&progress, &done));
        }
        let w = rpr_kin::workspace_analysis_with_progress(robot, phis, opts, &progress);
        done.store(true, std::sync::atomic::Ordering::Relaxed);
        w
    })
    .map_err(workspace_err)?;
    let v = json!({
        "reachable": region_json(&w.reachable),
        "dexterous": w.dexterous.as_ref().map(region_json).unwrap_or(Value::Null),
        "phis": vec_json(&w.phis),
        "dexterity_method": w.dexterity_method.map(|m| format!("{m:?}")).unwrap_or_default(),
    });
    let loops = |r: &rpr_kin::Region| -> Vec<Vec<(f64, f64)>> {
        r.boundary.iter().map(|l| l.iter().map(|p| (p[0], p[1])).collect()).collect()
    };
    let mut p = Plot::new(
        format!(
            "Workspace of {} (reachable ≈ {})",
            robot.name(),
            area_text(w.reachable.area, area_bound(&w.reachable)).0
        ),
        "x (m)",
        "y (m)",
    )
    .equal();
    p.size = (720.0, 620.0);
    p.shapes.push(Shape::Area { loops: loops(&w.reachable), fill: "#56B4E9".into(), opacity: 0.35 });
    for (k, l) in loops(&w.reachable).into_iter().enumerate() {
        let mut l = l;
        if let Some(&first) = l.first() {
            l.push(first);
        }
        let name = if k == 0 { format!("reachable ({})", legend_area(&w.reachable)) } else { String::new() };
        p.series.push(Series::new(name, l).color("#0072B2"));
    }
    if let Some(d) = &w.dexterous {
        p.shapes.push(Shape::Area { loops: loops(d), fill: "#E69F00".into(), opacity: 0.5 });
        for (k, l) in loops(d).into_iter().enumerate() {
            let mut l = l;
            if let Some(&first) = l.first() {
                l.push(first);
            }
            let name = if k == 0 {
                format!("dexterous at {} tool angles ({})", w.phis.len(), legend_area(d))
            } else {
                String::new()
            };
            p.series.push(Series::new(name, l).color("#D55E00"));
        }
    }
    p.series.push(Series::new("base", vec![(0.0, 0.0)]).color("#000000").markers());
    Ok((v, p))
}

/// A progress bar of joint samples on stderr, from one second into the sweep until `done`.
fn show_progress(progress: &rpr_kin::SweepProgress, done: &std::sync::atomic::AtomicBool) {
    use std::sync::atomic::Ordering::Relaxed;
    let start = std::time::Instant::now();
    let mut pb: Option<indicatif::ProgressBar> = None;
    while !done.load(Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(100));
        if start.elapsed().as_secs_f64() < 1.0 {
            continue;
        }
        let bar = pb.get_or_insert_with(|| {
            let b = indicatif::ProgressBar::new(1);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{spinner} rpr workspace [{bar:30}] {human_pos}/{human_len} joint samples, {eta} left",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            b
        });
        bar.set_length(progress.total.load(Relaxed).max(1));
        bar.set_position(progress.done.load(Relaxed));
    }
    if let Some(b) = pb {
        b.finish_and_clear();
    }
}

/// Runs `rpr workspace`.
pub fn run(ctx: &mut Ctx<'_>, a: &WorkspaceArgs) -> Result<()> {
    let phis = match &a.phi {
        Some(t) => crate::vector::parse_vector("phi", t, None, "")?,
        None => default_phis(),
    };
    let opts = rpr_kin::WorkspaceOptions {
        resolution: a.resolution,
        max_samples: a.max_samples,
        ..rpr_kin::WorkspaceOptions::default()
    };
    let (mut v, plot) = workspace_with(&ctx.robot, &phis, &opts, ctx.err_is_terminal)?;
    // The gate before the figure is written, not only before stdout.
    crate::output::gate(&v, "rpr workspace")?;
    if let Some(out) = &a.out {
        write_atomic(out, plot.to_svg().as_bytes())?;
        v["svg"] = Value::String(out.display().to_string());
    } else if ctx.format == crate::output::Format::Table {
        ctx.err.write_all(b"rpr workspace: add --out FILE.svg for the figure\n").map_err(CliError::output)?;
    }
    emit(
        &v,
        "rpr workspace",
        ctx.format,
        &[
            ("area", "m^2"),
            ("area_bound", "m^2"),
            ("bounds", "x min, y min, x max, y max (m)"),
            ("cell", "m"),
            ("phis", "rad"),
        ],
        ctx.out,
    )
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn area_text() {
        use crate::commands::workspace::area_text;
        assert_eq!(area_text(151.378, 6.53), ("151 m²".to_string(), Some("6.5 m²".to_string())));
        assert_eq!(area_text(151.378, 0.42), ("151.4 m²".to_string(), Some("0.42 m²".to_string())));
    }
}
