//! `rpr excite`: an exciting trajectory for identification ([`rpr_dyn::identify::excite`]):
//! a finite Fourier series per joint, period `--duration`, `--harmonics` K, within the
//! joint position, velocity and effort limits, with coefficients chosen to make the base
//! regressor's condition number small (random restarts and a coordinate search, seeded by
//! `--seed`).
//!
//! Output (stdout, or `--out FILE` atomically):
//!
//! - default (`--format table`): a **scenario** that `rpr traj` and `rpr simulate` run: a
//!   joint-space motion through the series sampled at 50 K waypoints per period with
//!   `via = "continuous"` (the C2 cubic spline through them, started and ended at the series'
//!   velocity). Between waypoints the spline follows the series to about 1e-6 of its
//!   amplitude (1e-3 in acceleration); the coefficients are in the file's comments.
//! - `--format csv`: the exact samples of the series every `--dt` s, `t,q1..qN,qd1..qdN,
//!   qdd1..qddN,tau1..tauN` (tau by RNEA): `rpr identify` reads them as they are.
//! - `--format json`: the coefficients, condition numbers, peaks and the scenario text.
//!
//! A summary (condition number, peak |q − q0|, |qd|, |tau| per joint against the limits) goes
//! to stderr.

use std::fmt::Write as _;

use serde_json::json;

use super::dynamics::dyn_err;
use crate::Ctx;
use crate::cli::ExciteArgs;
use crate::error::{CliError, Result};
use crate::output::{Format, gate, gate_row, vec_json};
use rpr_dh::text::{cut, num as num_text};
use rpr_dyn::BaseParameters;
use rpr_dyn::identify::excite::{Design, ExciteOptions, design};
use rpr_dyn::regressor::RegressorOptions;

/// Waypoints of the scenario per harmonic and period.
const WAYPOINTS_PER_HARMONIC: usize = 50;

/// The scenario text of a design.
fn scenario(d: &Design, robot_file: Option<&str>, robot: &rpr_dh::Robot, dt: f64, seed: u64) -> String {
    let f = &d.fourier;
    let n = f.dof();
    let k = f.harmonics;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Written by `rpr excite`: a Fourier series per joint, period T = {} s, K = {k} harmonics, seed {seed}.",
        num_text(f.period)
    );
    let _ =
        writeln!(s, "# q_j(t) = q0_j + sum_k [a_jk/(k w) sin(k w t) - b_jk/(k w) cos(k w t)], w = 2 pi / T");
    let _ = writeln!(
        s,
        "# Condition number of the base regressor on the design grid: {:.6e} (best random start {:.6e}).",
        d.condition, d.initial_condition
    );
    for j in 0..n {
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");
        let _ = writeln!(
            s,
            "# joint {} ({}): q0 = {:?}, a = [{}], b = [{}]",
            j + 1,
            cut(&robot.joint(j).name),
            f.q0[j],
            list(&f.a[j * k..(j + 1) * k]),
            list(&f.b[j * k..(j + 1) * k])
        );
    }
    let _ = writeln!(
        s,
        "# The motion below is the C2 spline through the series at {} waypoints.",
        WAYPOINTS_PER_HARMONIC * k + 1
    );
    let _ = writeln!(s, "name = \"excitation\"");
    if let Some(r) = robot_file {
        let _ = writeln!(s, "robot = {}", toml_string(r));
    }
    let _ =
        writeln!(s, "dt = {dt:?}\n\n[motion]\nspace = \"joint\"\nprofile = \"cubic\"\nvia = \"continuous\"");
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let arr = |v: &[f64]| format!("[{}]", v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", "));
    f.eval(0.0, &mut q, &mut qd, &mut qdd);
    let _ = writeln!(s, "start_velocity = {}", arr(&qd));
    f.eval(f.period, &mut q, &mut qd, &mut qdd);
    let _ = writeln!(s, "end_velocity = {}", arr(&qd));
    let m = WAYPOINTS_PER_HARMONIC * k;
    for i in 0..=m {
        let t = f.period * i as f64 / m as f64;
        f.eval(t, &mut q, &mut qd, &mut qdd);
        let _ = writeln!(s, "\n[[motion.waypoint]]\nt = {t:?}\nat = {}", arr(&q));
    }
    s
}

/// A TOML basic string.
fn toml_string(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                let _ = write!(o, "\\u{:04X}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// Runs `rpr excite`.
pub fn run(ctx: &mut Ctx<'_>, a: &ExciteArgs) -> Result<()> {
    let robot = &ctx.robot;
    let (base, opts, samples) = options(robot, a)?;
    let d = design(robot, base.independent(), &opts)
        .map_err(|e| CliError::BadArgument(format!("rpr excite: {e}")))?;
    let robot_file = match (&ctx.robot_file, ctx.robot_given) {
        (Some(p), true) => Some(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()).display().to_string()),
        _ => None,
    };
    let text = scenario(&d, robot_file.as_deref(), robot, a.dt, a.seed);
    let body = match ctx.format {
        Format::Table => text,
        Format::Json => json_body(&d, a.seed, text)?,
        Format::Csv => csv_body(robot, &d, a, samples as usize)?,
    };
    match &a.out {
        Some(p) => crate::atomic::write_atomic(p, body.as_bytes())?,
        None => {
            ctx.out.write_all(body.as_bytes()).map_err(CliError::output)?;
            ctx.out.flush().map_err(CliError::output)?;
        }
    }
    let s = summary(robot, &d, a, base.count());
    ctx.err.write_all(s.as_bytes()).map_err(CliError::output)
}

/// Checks the arguments (exit 2 with the flag and its rule) and builds the design options:
/// the base parameters of the regressor's terms, the options, and the number of CSV samples.
fn options(robot: &rpr_dh::Robot, a: &ExciteArgs) -> Result<(BaseParameters, ExciteOptions, f64)> {
    if !(a.duration.is_finite() && a.duration > 0.0) {
        return Err(CliError::BadArgument(format!(
            "--duration {}: the period must be a positive number of seconds",
            num_text(a.duration)
        )));
    }
    if !(1..=50).contains(&a.harmonics) {
        return Err(CliError::BadArgument(format!("--harmonics {}: must be between 1 and 50", a.harmonics)));
    }
    if !(a.dt.is_finite() && a.dt > 0.0 && a.dt <= a.duration) {
        return Err(CliError::BadArgument(format!(
            "--dt {}: the sampling step must be positive and at most the duration {} s",
            num_text(a.dt),
            num_text(a.duration)
        )));
    }
    if a.restarts == 0 {
        return Err(CliError::BadArgument("--restarts 0: at least one restart is needed".into()));
    }
    let terms = if a.friction { RegressorOptions::FRICTION } else { RegressorOptions::RIGID };
    let base = BaseParameters::of(robot, terms).map_err(dyn_err)?;
    let min_grid = (base.count() / robot.dof() + 1).max(4 * a.harmonics);
    if a.grid < min_grid || a.grid > 100_000 {
        return Err(CliError::BadArgument(format!(
            "--grid {}: must be at least {min_grid} (4 per harmonic, and more rows than the {} base parameters) and at most 100000",
            a.grid,
            base.count()
        )));
    }
    let samples = (a.duration / a.dt).round() + 1.0;
    if samples > 1e8 {
        return Err(CliError::BadArgument(format!(
            "--dt {}: {samples:e} samples over {} s, more than the cap of 10^8",
            num_text(a.dt),
            num_text(a.duration)
        )));
    }
    let opts = ExciteOptions {
        period: a.duration,
        harmonics: a.harmonics,
        restarts: a.restarts,
        evaluations: a.evaluations,
        grid: a.grid,
        seed: a.seed,
        terms,
    };
    Ok((base, opts, samples))
}

/// `--format json`: the coefficients, condition numbers, peaks and the scenario `text`.
fn json_body(d: &Design, seed: u64, text: String) -> Result<String> {
    let f = &d.fourier;
    let k = f.harmonics;
    let v = json!({
        "period": f.period,
        "harmonics": k,
        "seed": seed,
        "condition": d.condition,
        "initial_condition": d.initial_condition,
        "evaluations": d.evaluations,
        "q0": vec_json(&f.q0),
        "a": (0..f.dof()).map(|j| vec_json(&f.a[j * k..(j + 1) * k])).collect::<Vec<_>>(),
        "b": (0..f.dof()).map(|j| vec_json(&f.b[j * k..(j + 1) * k])).collect::<Vec<_>>(),
        "peaks": d.peaks.iter().map(|p| json!({"q": p[0], "qd": p[1], "tau": p[2]})).collect::<Vec<_>>(),
        "scenario": text,
    });
    gate(&v, "rpr excite")?;
    Ok(format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default()))
}

/// `--format csv`: `count` exact samples of the series every `--dt` s with the RNEA torques.
fn csv_body(robot: &rpr_dh::Robot, d: &Design, a: &ExciteArgs, count: usize) -> Result<String> {
    let (f, n) = (&d.fourier, robot.dof());
    let mut head = vec!["t".to_string()];
    for p in ["q", "qd", "qdd", "tau"] {
        head.extend((1..=n).map(|i| format!("{p}{i}")));
    }
    let mut s = format!("{}\n", head.join(","));
    let mut ws = rpr_dyn::DynData::new(robot);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut row = Vec::with_capacity(head.len());
    for i in 0..count {
        let t = (i as f64 * a.dt).min(a.duration);
        f.eval(t, &mut q, &mut qd, &mut qdd);
        let tau = rpr_dyn::rnea(robot, &mut ws, &q, &qd, &qdd).map_err(dyn_err)?;
        row.clear();
        row.push(t);
        row.extend(&q);
        row.extend(&qd);
        row.extend(&qdd);
        row.extend(tau.iter());
        gate_row("rpr excite", &head, &row)?;
        super::traj::push_row(&mut s, Format::Csv, i == 0, row.iter().copied());
    }
    Ok(s)
}

/// The stderr summary: the condition number, and per joint the peaks against the limits.
fn summary(robot: &rpr_dh::Robot, d: &Design, a: &ExciteArgs, base_count: usize) -> String {
    let mut s = format!(
        "rpr excite: {} joints, T = {} s, K = {}: condition number {:.4e} of the {} base parameters' regressor (best random start {:.4e}; {} evaluations)\n",
        robot.dof(),
        num_text(a.duration),
        a.harmonics,
        d.condition,
        base_count,
        d.initial_condition,
        d.evaluations
    );
    for (j, joint) in robot.joints().iter().enumerate() {
        let (qu, vu, tu) = (
            super::unit_of(joint.kind, "q"),
            super::unit_of(joint.kind, "qd"),
            super::unit_of(joint.kind, "tau"),
        );
        let l = &joint.limits;
        let _ = writeln!(
            s,
            "  joint {} ({}): q within {} ± {} {qu} (limits [{}, {}]); peak |qd| {} {vu} (limit {}); peak |tau| {} {tu} (limit {})",
            j + 1,
            cut(&joint.name),
            num_text(d.fourier.q0[j]),
            num_text(d.peaks[j][0]),
            num_text(l.lower),
            num_text(l.upper),
            num_text(d.peaks[j][1]),
            num_text(l.velocity),
            num_text(d.peaks[j][2]),
            num_text(l.effort)
        );
    }
    s
}
