//! `rpr identify DATA.csv`: the robot's base inertial parameters from measured motion and
//! torques, by weighted least squares with faer ([`rpr_dyn::identify`]).
//!
//! - **Input.** `DATA.csv` in the columns of `rpr traj` / `rpr simulate` (read by name,
//!   [`super::samples`]): `q1..qN`, `qd1..qdN`, `qdd1..qddN`, `tau1..tauN`. With `--filter`
//!   only `t`, `q1..qN` and `tau1..tauN` are needed: q and tau are smoothed by a cubic
//!   smoothing spline, a zero-phase low pass with response `1 / (1 + (f/f_c)⁴)` at the
//!   cutoff `--cutoff` (Hz), and qd, qdd are its exact derivatives
//!   ([`rpr_dyn::identify::smoothing`]); the samples within `1/f_c` of either end are
//!   dropped. Rows repeating the previous time (a via point of `rpr traj`) are skipped.
//! - **Output.** The base parameters (each printed as its combination of standard
//!   parameters, e.g. `m2 + m3`), their estimates and standard deviations, the prior's value
//!   (the `--robot` file's), the condition number of the weighted base regressor and the
//!   residual torque RMS per joint: a table, or `--format json` / `csv`.
//! - **`--out FILE.toml`** writes the robot file with the identified parameters (atomically);
//!   standard parameters the data cannot see keep the prior's values. `--physical` first
//!   projects them onto physically consistent ones (positive semi-definite pseudo-inertia:
//!   mass >= 0, inertia PSD and within the triangle inequality) keeping the base
//!   parameters where possible, and reports how far that moved them. `--friction` (viscous
//!   and Coulomb) and `--armature` identify the joints' terms too and write them as the
//!   robot file's `friction` and `armature`; without them those terms are held at the
//!   `--robot` file's values (subtracted from the measured torque before the fit).
//! - **`--stats`** prints the time of each stage to stderr (reading and regressor, QR and
//!   SVD, writing).

use std::time::Instant;

use serde_json::{Value, json};

use super::dynamics::dyn_err;
use super::samples::{Row, SampleReader};
use crate::Ctx;
use crate::cli::IdentifyArgs;
use crate::error::{CliError, Result};
use crate::output::{Format, gate, num};
use rpr_dh::text::{cut, escape, num as num_text};
use rpr_dyn::identify::{Identifier, physical, smoothing};
use rpr_dyn::regressor::{RegressorOptions, parameters, set_parameters};

/// Samples `--filter` keeps in memory at most (t, q and tau of each).
pub const MAX_FILTER_SAMPLES: usize = 10_000_000;

/// Maps an identification error to the command line's.
fn id_err(e: rpr_dyn::DynError, file: &str) -> CliError {
    match e {
        rpr_dyn::DynError::NotExcited { .. } | rpr_dyn::DynError::TooFewSamples { .. } => {
            CliError::BadArgument(format!("{file}: {e}"))
        }
        other => dyn_err(other),
    }
}

/// Reads the samples and feeds the identifier; returns the samples used and those skipped.
#[allow(clippy::needless_range_loop)]
fn feed(id: &mut Identifier, a: &IdentifyArgs, n: usize) -> Result<(usize, usize)> {
    let mut reader = SampleReader::open(&a.data, n, !a.filter)?;
    let file = reader.file().to_string();
    let mut row = Row::default();
    if !a.filter {
        while reader.next_row(&mut row)? {
            id.push(&row.q, &row.qd, &row.qdd, &row.tau).map_err(|e| at_line(e, &file, reader.line()))?;
        }
        return Ok((id.samples(), 0));
    }
    if reader.columns.t.is_none() {
        return Err(CliError::BadArgument(format!(
            "{file}: --filter needs the sample times: the header has no `t` column"
        )));
    }
    let cutoff = a.cutoff;
    if !(cutoff.is_finite() && cutoff > 0.0) {
        return Err(CliError::BadArgument(format!(
            "--cutoff {}: the filter's cutoff must be a positive number of Hz",
            num_text(cutoff)
        )));
    }
    let (mut t, mut q, mut tau) = (Vec::new(), vec![Vec::new(); n], vec![Vec::new(); n]);
    let mut skipped = 0;
    while reader.next_row(&mut row)? {
        if let Some(&last) = t.last() {
            if row.t == last {
                skipped += 1;
                continue;
            }
            if row.t < last {
                return Err(CliError::BadArgument(format!(
                    "{file}:{}: column `t`: value {} is before the previous sample's t = {} s; --filter needs increasing times",
                    reader.line(),
                    num_text(row.t),
                    num_text(last)
                )));
            }
        }
        if t.len() == MAX_FILTER_SAMPLES {
            return Err(CliError::BadArgument(format!(
                "{file}:{}: more than {MAX_FILTER_SAMPLES} samples; --filter holds them in memory and stops there (identify without --filter streams any number)",
                reader.line()
            )));
        }
        t.push(row.t);
        for j in 0..n {
            q[j].push(row.q[j]);
            tau[j].push(row.tau[j]);
        }
    }
    let m = t.len();
    let h = if m > 1 { (t[m - 1] - t[0]) / (m - 1) as f64 } else { 0.0 };
    let edge = if h > 0.0 { smoothing::edge_samples(cutoff, h) } else { m };
    if m < 2 * edge + 4 {
        return Err(CliError::BadArgument(format!(
            "{file}: {m} samples are too few for --filter at --cutoff {} Hz: it drops the {edge} samples within 1/cutoff of each end and needs at least 4 more",
            num_text(cutoff)
        )));
    }
    if cutoff >= 0.5 / h {
        return Err(CliError::BadArgument(format!(
            "--cutoff {} Hz: at or above the Nyquist frequency {} Hz of the samples (mean step {} s); the cutoff must be below it",
            num_text(cutoff),
            num_text(0.5 / h),
            num_text(h)
        )));
    }
    let lambda = smoothing::lambda_for_cutoff(cutoff, h);
    let smooth = |y: &[f64]| {
        smoothing::smooth(&t, y, lambda).map_err(|e| CliError::BadArgument(format!("{file}: {e}")))
    };
    let qs: Vec<smoothing::Smoothed> = q.iter().map(|y| smooth(y)).collect::<Result<_>>()?;
    let taus: Vec<Vec<f64>> = tau.iter().map(|y| smooth(y).map(|s| s.value)).collect::<Result<_>>()?;
    let (mut qk, mut qdk, mut qddk, mut tk) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in edge..m - edge {
        for j in 0..n {
            qk[j] = qs[j].value[k];
            qdk[j] = qs[j].first[k];
            qddk[j] = qs[j].second[k];
            tk[j] = taus[j][k];
        }
        id.push(&qk, &qdk, &qddk, &tk).map_err(|e| id_err(e, &file))?;
    }
    Ok((id.samples(), skipped + 2 * edge))
}

fn at_line(e: rpr_dyn::DynError, file: &str, line: usize) -> CliError {
    CliError::BadArgument(format!("{file}:{line}: {e}"))
}

/// What the fit gives: the identifier (its base map), the result, and the sample counts.
struct Fitted {
    id: Identifier,
    result: rpr_dyn::identify::Identified,
    samples: usize,
    skipped: usize,
    /// Reading, regressor and streaming QR; the final solves.
    read_time: std::time::Duration,
    solve_time: std::time::Duration,
}

/// Phase 1: read the samples into the streaming least squares and solve it.
fn fit(robot: &rpr_dh::Robot, a: &IdentifyArgs, opts: RegressorOptions, file: &str) -> Result<Fitted> {
    let start = Instant::now();
    let mut id = Identifier::new(robot, opts).map_err(dyn_err)?;
    let (samples, skipped) = feed(&mut id, a, robot.dof())?;
    let read_time = start.elapsed();
    let result = id.finish().map_err(|e| id_err(e, file))?;
    let solve_time = start.elapsed() - read_time;
    Ok(Fitted { id, result, samples, skipped, read_time, solve_time })
}

/// The standard parameters (links and the identified joint terms) with the identified base
/// parameters, and the prior's.
struct Estimate {
    /// The `--robot` file's parameters and their base parameters.
    prior: Vec<f64>,
    prior_base: Vec<f64>,
    /// The estimate (after `--physical`, when given).
    pi: Vec<f64>,
    /// What `--physical` did (null without it).
    physical: Value,
}

/// Phase 2: back from base to standard parameters, keeping the prior where the data say
/// nothing, and the optional projection onto physically consistent ones.
fn estimate(robot: &rpr_dh::Robot, f: &Fitted, opts: RegressorOptions, physical: bool) -> Result<Estimate> {
    let n = robot.dof();
    let fit = &f.result.fit;
    let prior = parameters(robot, opts);
    let prior_base = f.id.base().base_from_standard(&prior).map_err(dyn_err)?;
    let mut pi = f.id.standard(&fit.beta, &prior).map_err(dyn_err)?;
    let mut physical_json = Value::Null;
    if physical {
        let p = physical::project(&pi, n, f.id.base().combination(), &fit.beta);
        let worst = p
            .base_change
            .iter()
            .zip(&fit.std)
            .map(|(d, s)| {
                if *s > 0.0 {
                    d.abs() / s
                } else if *d == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                }
            })
            .fold(0.0, f64::max);
        let names = rpr_dyn::regressor::parameter_names(n, opts);
        let moved: Vec<Value> = p
            .change
            .iter()
            .enumerate()
            .filter(|(_, d)| d.abs() > 1e-12 * (1.0 + pi_abs_max(&pi)))
            .map(|(i, d)| json!({ "name": names[i], "from": num(pi[i]), "to": num(p.pi[i]), "change": num(*d) }))
            .collect();
        let norm = p.change.iter().map(|d| d * d).sum::<f64>().sqrt();
        physical_json = json!({
            "keeps_base_parameters": p.keeps_base,
            "iterations": p.iterations,
            "change_norm": num(norm),
            "largest_base_change_in_std": num(worst),
            "moved": moved,
            "min_pseudo_inertia_eigenvalue_before": physical::min_eigenvalues(&pi, n).iter().map(|x| num(*x)).collect::<Vec<_>>(),
        });
        pi = p.pi;
    }
    Ok(Estimate { prior, prior_base, pi, physical: physical_json })
}

/// Phase 3: the JSON document of the result (the table and CSV are rendered from it).
fn report(a: &IdentifyArgs, f: &Fitted, e: &Estimate, opts: RegressorOptions, n: usize) -> Value {
    let (fit, names) = (&f.result.fit, &f.result.names);
    let base: Vec<Value> = (0..names.len())
        .map(|i| {
            json!({
                "name": names[i],
                "value": num(fit.beta[i]),
                "std": num(fit.std[i]),
                "prior": num(e.prior_base[i]),
            })
        })
        .collect();
    let joint_terms: Vec<Value> = opts
        .terms()
        .flat_map(|term| (0..n).filter_map(move |j| opts.column(n, term, j).map(|c| (term, j, c))))
        .map(|(term, j, c)| {
            json!({ "name": format!("{}{}", term.prefix(), j + 1), "value": num(e.pi[c]), "prior": num(e.prior[c]) })
        })
        .collect();
    let mut v = json!({
        "data": a.data.display().to_string(),
        "samples": f.samples,
        "skipped": f.skipped,
        "base_parameters": base,
        "condition": num(fit.condition),
        "condition_unweighted": num(fit.condition_unweighted),
        "residual_rms": fit.residual_rms.iter().map(|x| num(*x)).collect::<Vec<_>>(),
        "tau_rms": fit.tau_rms.iter().map(|x| num(*x)).collect::<Vec<_>>(),
        "sigma": fit.sigma.iter().map(|x| num(*x)).collect::<Vec<_>>(),
        "weighted_sigma": num(fit.weighted_sigma),
    });
    if !joint_terms.is_empty() {
        v["joint_terms"] = Value::Array(joint_terms);
    }
    if a.physical {
        v["physical"] = e.physical.clone();
    }
    v
}

/// Phase 4: the robot file with the estimate, written atomically to `--out` (or, without
/// `--out`, a warning when the estimate is not a physical robot).
fn write_robot(
    ctx: &mut Ctx<'_>,
    a: &IdentifyArgs,
    f: &Fitted,
    e: &Estimate,
    opts: RegressorOptions,
) -> Result<Option<String>> {
    let file = escape(&a.data.display().to_string());
    let identified = set_parameters(&ctx.robot, opts, &e.pi).map_err(|err| {
        CliError::BadArgument(format!(
            "{file}: the identified parameters are not a physical robot ({err}); add --physical to project them onto consistent ones"
        ))
    });
    let Some(out) = &a.out else {
        if let Err(err) = identified {
            // Nothing to write; say so without failing.
            let _ = writeln!(ctx.err, "rpr identify: warning: {err}");
        }
        return Ok(None);
    };
    let robot_out = identified?;
    let text = format!(
        "# Identified by `rpr identify` from {file} ({} samples, condition number {:.4e}{}).\n# Standard parameters the data cannot see keep the prior's values.\n{}",
        f.samples,
        f.result.fit.condition,
        if a.physical { ", projected onto physically consistent parameters" } else { "" },
        robot_out.to_toml_string()
    );
    crate::atomic::write_atomic(out, text.as_bytes())?;
    Ok(Some(out.display().to_string()))
}

/// Runs `rpr identify`: fit, estimate, report, write (the phases above), then print.
pub fn run(ctx: &mut Ctx<'_>, a: &IdentifyArgs) -> Result<()> {
    let start = Instant::now();
    let n = ctx.robot.dof();
    let file = escape(&a.data.display().to_string());
    let opts = RegressorOptions { viscous: a.friction, coulomb: a.friction, armature: a.armature };
    let f = fit(&ctx.robot, a, opts, &file)?;
    let e = estimate(&ctx.robot, &f, opts, a.physical)?;
    let mut v = report(a, &f, &e, opts, n);
    gate(&v, "rpr identify")?;
    let write_start = Instant::now();
    if let Some(out) = write_robot(ctx, a, &f, &e, opts)? {
        v["out"] = Value::String(out);
    }
    let write_time = write_start.elapsed();
    let (fit, names) = (&f.result.fit, &f.result.names);
    let text = match ctx.format {
        Format::Json => format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default()),
        Format::Csv => crate::output::render(&v, Format::Csv, &[]),
        Format::Table => table(&v, &ctx.robot, fit, names, &e.prior_base),
    };
    ctx.out.write_all(text.as_bytes()).map_err(CliError::output)?;
    ctx.out.flush().map_err(CliError::output)?;
    if a.stats {
        let _ = writeln!(
            ctx.err,
            "rpr identify: {} samples of {n} joints, {} base parameters; reading, regressor and streaming QR {:.3} s, final reweighted SVD solves {:.3} s, QR and SVD in all {:.3} s, writing {:.3} s, total {:.3} s",
            f.samples,
            names.len(),
            f.read_time.as_secs_f64(),
            f.solve_time.as_secs_f64(),
            fit.qr_time.as_secs_f64(),
            write_time.as_secs_f64(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn pi_abs_max(pi: &[f64]) -> f64 {
    pi.iter().fold(0.0, |a, b| a.max(b.abs()))
}

/// The table for people.
fn table(
    v: &Value,
    robot: &rpr_dh::Robot,
    fit: &rpr_dyn::identify::Fit,
    names: &[String],
    prior: &[f64],
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "samples           {}", fit.samples);
    let _ = writeln!(s, "base parameters   {}", names.len());
    let _ = writeln!(
        s,
        "condition number  {:.4e} (weighted base regressor; unweighted {:.4e})",
        fit.condition, fit.condition_unweighted
    );
    let _ = writeln!(s, "residual RMS      per joint, and the torque's own RMS:");
    for (j, joint) in robot.joints().iter().enumerate() {
        let u = super::unit_of(joint.kind, "tau");
        let _ = writeln!(
            s,
            "  joint {} ({}): {:.4e} {u} of {:.4e} {u} ({:.3} %)",
            j + 1,
            cut(&joint.name),
            fit.residual_rms[j],
            fit.tau_rms[j],
            if fit.tau_rms[j] > 0.0 { 100.0 * fit.residual_rms[j] / fit.tau_rms[j] } else { 0.0 }
        );
    }
    let w = names.iter().map(|n| n.chars().count()).max().unwrap_or(4).clamp(9, 60);
    let _ = writeln!(
        s,
        "\n  # {:<w$}  {:>14}  {:>11}  {:>8}  {:>14}",
        "parameter", "estimate", "std", "std %", "prior"
    );
    for i in 0..names.len() {
        let rel = if fit.beta[i] != 0.0 { 100.0 * fit.std[i] / fit.beta[i].abs() } else { f64::INFINITY };
        let _ = writeln!(
            s,
            "{:>3} {:<w$}  {:>14.7e}  {:>11.3e}  {:>8}  {:>14.7e}",
            i + 1,
            cut(&names[i]),
            fit.beta[i],
            fit.std[i],
            if rel.is_finite() && rel < 1e6 { format!("{rel:.2}") } else { "-".into() },
            prior[i]
        );
    }
    if let Some(terms) = v.get("joint_terms").and_then(Value::as_array) {
        let _ = writeln!(s, "\njoint terms (armature, friction):");
        for t in terms {
            let _ = writeln!(
                s,
                "  {:<6} {}  (prior {})",
                t["name"].as_str().unwrap_or(""),
                t["value"],
                t["prior"]
            );
        }
    }
    if let Some(p) = v.get("physical") {
        let _ = writeln!(
            s,
            "\n--physical: moved the standard parameters by {} (Euclidean norm) in {} iterations; base parameters {} (largest change {} standard deviations)",
            p["change_norm"],
            p["iterations"],
            if p["keeps_base_parameters"] == true { "kept" } else { "NOT all kept" },
            p["largest_base_change_in_std"]
        );
        for m in p["moved"].as_array().into_iter().flatten() {
            let _ = writeln!(s, "  {:<12} {} -> {}", m["name"].as_str().unwrap_or(""), m["from"], m["to"]);
        }
    }
    if let Some(out) = v.get("out").and_then(Value::as_str) {
        let _ = writeln!(s, "\nwrote {}", escape(out));
    }
    s
}
