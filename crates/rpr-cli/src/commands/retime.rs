//! `rpr retime SCENARIO`: the time-optimal motion along the scenario's path (TOPP-RA,
//! rpr-traj's [`rpr_traj::retime`]), within every joint's effort and velocity limits.
//!
//! Prints the optimal duration beside the scenario's own duration and the fastest uniform
//! time scaling of its motion, which limit is active along the path (runs of s), and the
//! samples at the scenario's dt with the columns of `rpr traj`:
//! `t,x,y,phi,q1..qN,qd1..qdN,qdd1..qddN,tau1..tauN`.

use rpr_dh::Robot;
use std::io::Write;

use rpr_traj::retime::{
    ActiveConstraint, GeometricPath, RetimeError, RetimeOptions, Retimed, RetimedSample, Spacing,
    UniformScaling,
};

use super::traj::{header, push_json_num, push_row};
use crate::Ctx;
use crate::cli::RetimeArgs;
use crate::error::{CliError, Result};
use crate::output::Format;
use crate::report::motions::{self, traj_err};
use rpr_dh::text::{cut, quote};

/// Maps a retiming error: an infeasible path, a zero velocity limit, a path nothing limits,
/// bad options and unreachable paths are bad input (exit 2); a dynamics failure is not.
pub(crate) fn retime_err(e: RetimeError) -> CliError {
    match e {
        RetimeError::Traj(t) => traj_err(t),
        RetimeError::Dynamics { .. } => CliError::Library(e.to_string()),
        // The scenario's path cannot be retimed: bad input, named by its file (CliError::in_file).
        other => CliError::Scenario(other.to_string()),
    }
}

/// The time-optimal motion of `traj`'s path on `robot` with `stages` stages (at most
/// `max_stages`), grid points only (the path: rpr-traj's [`GeometricPath::from_trajectory`],
/// s spread by length); its samples come from [`for_each_sample`], one at a time.
pub fn optimal(
    robot: &Robot,
    traj: &rpr_traj::Trajectory,
    stages: usize,
    max_stages: usize,
) -> Result<Retimed> {
    check_stages(stages, max_stages)?;
    let path = GeometricPath::from_trajectory(traj, Spacing::Length).map_err(retime_err)?;
    let options = RetimeOptions { stages, dt: None, max_stages, ..RetimeOptions::default() };
    rpr_traj::retime::retime(robot, &path, &options).map_err(retime_err)
}

/// Refuses (exit 2) fewer than 2 stages, or more than the cap `max_stages` (`--max-stages`,
/// default [`rpr_traj::retime::MAX_STAGES`]).
pub fn check_stages(stages: usize, max_stages: usize) -> Result<()> {
    if stages < 2 {
        return Err(CliError::BadArgument(format!("--stages {stages}: at least 2 stages are needed")));
    }
    if stages > max_stages {
        return Err(CliError::BadArgument(format!(
            "--stages {stages} exceeds the cap of {max_stages} stages (memory grows by about 0.7 kB per stage for a 3-joint arm, and TOPP-RA has converged long before); use fewer stages, or raise the cap with --max-stages N"
        )));
    }
    Ok(())
}

/// Refuses (exit 2) a motion of `duration` s that needs more than `max` samples at `dt`
/// (`cap` names the limit in the message).
pub(crate) fn check_samples(duration: f64, dt: f64, max: u64, cap: &str) -> Result<u64> {
    let count = sample_count(duration, dt);
    if count > max {
        return Err(CliError::BadArgument(format!(
            "the time-optimal motion takes {duration:?} s: {count} samples at dt = {dt:?} s exceed {cap} = {max}; raise it or use a larger dt"
        )));
    }
    Ok(count)
}

/// The number of samples [`for_each_sample`] gives for a motion of `duration` s at step
/// `dt`: one at every `m dt < duration` and one at the end.
pub(crate) fn sample_count(duration: f64, dt: f64) -> u64 {
    let below = (duration / dt).ceil();
    if !below.is_finite() || below >= u64::MAX as f64 { u64::MAX } else { below.max(0.0) as u64 + 1 }
}

/// Calls `f` with the samples of the retimed motion `r`, every `dt` seconds and at its end,
/// in time order, each evaluated when it is needed (memory does not grow with the count).
/// More than `max` samples are refused before any is evaluated ([`CliError::BadArgument`],
/// exit 2, naming `cap` and how to change it). Returns the count.
pub fn for_each_sample(
    robot: &Robot,
    r: &Retimed,
    dt: f64,
    max: u64,
    cap: &str,
    mut f: impl FnMut(&RetimedSample) -> Result<()>,
) -> Result<u64> {
    check_samples(r.duration, dt, max, cap)?;
    let mut ev = r.evaluator(robot).map_err(retime_err)?;
    let mut m = 0u64;
    loop {
        let tm = m as f64 * dt;
        if tm >= r.duration - 1e-9 * dt {
            break;
        }
        f(ev.eval(tm).map_err(retime_err)?)?;
        m += 1;
    }
    f(ev.eval(r.duration).map_err(retime_err)?)?;
    Ok(m + 1)
}

/// The fastest uniform time scaling of the original motion, or why there is none.
pub fn uniform(robot: &Robot, traj: &rpr_traj::Trajectory) -> std::result::Result<UniformScaling, String> {
    rpr_traj::retime::uniform_time_scaling(robot, traj).map_err(|e| e.to_string())
}

/// A constraint for people: `effort of joint 2 d2 at +100 N`.
pub(crate) fn constraint_text(robot: &Robot, c: &ActiveConstraint) -> String {
    let joint = |j: usize| format!("joint {} {}", j + 1, cut(&robot.joint(j).name));
    match *c {
        ActiveConstraint::Effort { joint: j, upper } => {
            let u = super::unit_of(robot.joint(j).kind, "tau");
            let sign = if upper { "+" } else { "-" };
            format!("effort of {} at {sign}{} {u}", joint(j), robot.joint(j).limits.effort)
        }
        ActiveConstraint::Velocity { joint: j } => {
            let u = super::unit_of(robot.joint(j).kind, "qd");
            format!("velocity of {} at {} {u}", joint(j), robot.joint(j).limits.velocity)
        }
        ActiveConstraint::Acceleration { joint: j } => format!("acceleration of {}", joint(j)),
        ActiveConstraint::Controllable => "none (braking ahead)".into(),
        ActiveConstraint::Rest => "rest".into(),
        _ => c.name().into(),
    }
}

/// Runs of the same active constraint along the path: `(s_start, s_end, constraint)`.
/// Rest points (piece ends) are left out.
pub fn active_runs(r: &Retimed) -> Vec<(f64, f64, ActiveConstraint)> {
    let mut runs: Vec<(f64, f64, ActiveConstraint)> = Vec::new();
    let mut fresh = true;
    for (k, g) in r.grid.iter().enumerate() {
        if g.active == ActiveConstraint::Rest {
            // A stop (junction or end): the next stage starts a new run.
            fresh = true;
            continue;
        }
        // A stage runs from its grid point to the next one.
        let end = r.grid.get(k + 1).map_or(g.s, |n| n.s);
        match runs.last_mut() {
            Some(last) if !fresh && last.2 == g.active && (last.1 - g.s).abs() < 1e-12 => last.1 = end,
            _ => runs.push((g.s, end, g.active)),
        }
        fresh = false;
    }
    runs
}

/// The summary text: durations and the active limits (at most `max_runs` lines of them).
pub(crate) fn summary(
    robot: &Robot,
    title: &str,
    original: f64,
    r: &Retimed,
    uni: &std::result::Result<UniformScaling, String>,
    (stages, samples): (usize, u64),
    max_runs: usize,
) -> String {
    let fmt = crate::output::fmt_num;
    let mut s = format!("rpr retime: {}, {stages} stages, {samples} samples\n", quote(title));
    s.push_str(&format!("  optimal duration: {} s\n", fmt(r.duration)));
    s.push_str(&format!("  the scenario's motion: {} s\n", fmt(original)));
    match uni {
        Ok(u) => {
            let by = u
                .limited_by
                .map(|(t, j)| {
                    format!(", limited by joint {} {} at t = {} s", j + 1, cut(&robot.joint(j).name), fmt(t))
                })
                .unwrap_or_default();
            s.push_str(&format!(
                "  best uniform time scaling of it: {} s (k = {}{by})\n",
                fmt(u.duration),
                fmt(u.k)
            ));
        }
        Err(e) => s.push_str(&format!("  best uniform time scaling of it: none ({e})\n")),
    }
    let runs = active_runs(r);
    s.push_str("  active limit along the path (s from 0 to 1):\n");
    for (a, b, c) in runs.iter().take(max_runs) {
        s.push_str(&format!("    s {:.4} .. {:.4}: {}\n", a, b, constraint_text(robot, c)));
    }
    if runs.len() > max_runs {
        s.push_str(&format!("    ... {} more runs\n", runs.len() - max_runs));
    }
    s
}

/// The head of the samples in `format`: the CSV or table header, or the JSON object up to
/// its `rows` (`duration`, `original_duration`, `uniform_duration` (s; `null` when there is
/// none), `active` [{`s`: [from, to], `limit`: effort|velocity|acceleration|controllable,
/// `joint`: 1-based or `null`}], `columns`).
pub(crate) fn samples_head(r: &Retimed, n: usize, format: Format, durations: [f64; 3]) -> String {
    let head = header(n);
    let mut buf = String::new();
    match format {
        Format::Csv => {
            buf.push_str(&head.join(","));
            buf.push('\n');
        }
        Format::Json => {
            buf.push_str("{\"duration\": ");
            push_json_num(&mut buf, durations[0]);
            buf.push_str(", \"original_duration\": ");
            push_json_num(&mut buf, durations[1]);
            buf.push_str(", \"uniform_duration\": ");
            push_json_num(&mut buf, durations[2]);
            buf.push_str(",\n\"active\": [");
            for (k, (a, b, c)) in active_runs(r).iter().enumerate() {
                buf.push_str(if k == 0 { "\n  {\"s\": [" } else { ",\n  {\"s\": [" });
                push_json_num(&mut buf, *a);
                buf.push_str(", ");
                push_json_num(&mut buf, *b);
                let joint = c.joint().map_or("null".to_string(), |j| (j + 1).to_string());
                buf.push_str(&format!("], \"limit\": \"{}\", \"joint\": {joint}}}", c.name()));
            }
            buf.push(']');
            buf.push_str(&format!(
                ",\n\"columns\": [{}],\n\"rows\": [\n",
                head.iter().map(|h| format!("\"{h}\"")).collect::<Vec<_>>().join(", ")
            ));
        }
        Format::Table => {
            buf.push_str(&head.iter().map(|h| format!(" {h:>11}")).collect::<String>());
            buf.push('\n');
        }
    }
    buf
}

/// Streams the samples of `r` every `dt` s to `out` in the columns of `rpr traj` (CSV, JSON
/// or a table, see [`samples_head`]), in pieces of about 64 kB: memory does not grow with
/// the count. Returns the count.
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_samples(
    out: &mut dyn Write,
    robot: &Robot,
    r: &Retimed,
    dt: f64,
    (max, cap): (u64, &str),
    format: Format,
    durations: [f64; 3],
    io_err: &dyn Fn(std::io::Error) -> CliError,
) -> Result<u64> {
    let n = robot.dof();
    // A motion with too many samples is refused before anything is written.
    let mut buf = samples_head(r, n, format, durations);
    let mut first = true;
    let count = for_each_sample(robot, r, dt, max, cap, |s| {
        let values = std::iter::once(s.t)
            .chain(s.pose.iter().copied())
            .chain(s.q.iter().copied())
            .chain(s.qd.iter().copied())
            .chain(s.qdd.iter().copied())
            .chain(s.tau.iter().copied());
        push_row(&mut buf, format, first, values);
        first = false;
        if buf.len() >= 1 << 16 {
            out.write_all(buf.as_bytes()).map_err(io_err)?;
            buf.clear();
        }
        Ok(())
    })?;
    if format == Format::Json {
        buf.push_str("\n]}\n");
    }
    out.write_all(buf.as_bytes()).map_err(io_err)?;
    out.flush().map_err(io_err)?;
    Ok(count)
}

/// The output gate of `rpr retime`: every sample row (evaluated one at a time, nothing kept)
/// and the durations are finite, or the error names the first that is not (nothing is
/// written then).
fn gate_retimed(
    robot: &Robot,
    r: &Retimed,
    dt: f64,
    (max, cap): (u64, &str),
    durations: [f64; 2],
) -> Result<()> {
    let head = header(robot.dof());
    crate::output::gate_row("rpr retime", &["optimal duration", "original duration"], &durations)?;
    let mut row = Vec::with_capacity(head.len());
    for_each_sample(robot, r, dt, max, cap, |s| {
        row.clear();
        row.push(s.t);
        row.extend(s.pose.iter().chain(&s.q).chain(&s.qd).chain(&s.qdd).chain(&s.tau));
        crate::output::gate_row("rpr retime", &head, &row)
    })?;
    Ok(())
}

/// Runs `rpr retime`.
pub(crate) fn run(ctx: &mut Ctx<'_>, a: &RetimeArgs) -> Result<()> {
    check_stages(a.stages, a.max_stages)?;
    let loaded = motions::load_file(&a.scenario, &ctx.robot, ctx.robot_given, ctx.err)?;
    let robot = &loaded.robot;
    let dt = loaded.traj.dt;
    let r = optimal(robot, &loaded.traj, a.stages, a.max_stages)?;
    let original = loaded.traj.motion.end() - loaded.traj.motion.start();
    let uni = uniform(robot, &loaded.traj);
    let uni_duration = uni.as_ref().map_or(f64::NAN, |u| u.duration);
    let durations = [r.duration, original, uni_duration];
    let cap = (loaded.traj.max_samples, "the scenario's max_samples");
    check_samples(r.duration, dt, cap.0, cap.1)?;
    // The output gate first, in a pass that keeps nothing: nothing is written when a sample
    // is not finite.
    gate_retimed(robot, &r, dt, cap, [r.duration, original])?;
    let count = match &a.out {
        Some(path) => {
            check_samples(r.duration, dt, cap.0, cap.1)?;
            // Streamed into the temporary file; an evaluation error leaves no file behind.
            let mut failure = None;
            let written = crate::atomic::write_atomic_with(path, |w| {
                let io = |e: std::io::Error| CliError::WriteFile { path: path.clone(), source: e };
                match write_samples(w, robot, &r, dt, cap, ctx.format, durations, &io) {
                    Ok(c) => Ok(c),
                    Err(CliError::WriteFile { source, .. }) => Err(source),
                    Err(e) => {
                        failure = Some(e);
                        Err(std::io::Error::other("stopped"))
                    }
                }
                .map(|_| ())
            });
            if let Some(e) = failure {
                return Err(e);
            }
            written?;
            sample_count(r.duration, dt)
        }
        None => write_samples(&mut *ctx.out, robot, &r, dt, cap, ctx.format, durations, &CliError::output)?,
    };
    let text = summary(robot, &loaded.title, original, &r, &uni, (a.stages, count), 16);
    match &a.out {
        Some(path) => {
            let text = format!("{text}  samples written to {}\n", path.display());
            ctx.out.write_all(text.as_bytes()).map_err(CliError::output)?;
            ctx.out.flush().map_err(CliError::output)
        }
        None => ctx.err.write_all(text.as_bytes()).map_err(CliError::output),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::motions::{BUILTIN, load_str};

    #[test]
    fn active_runs_tile_the_path_and_restart_at_the_via_point() {
        let robot = Robot::report_arm();
        let (_, text) = BUILTIN[2];
        let l = load_str(text, "pick-place", std::path::Path::new(""), &robot, true).unwrap();
        let r = optimal(&robot, &l.traj, 100, rpr_traj::retime::MAX_STAGES).unwrap();
        let runs = active_runs(&r);
        assert_eq!(runs[0].0, 0.0);
        assert!((runs.last().unwrap().1 - 1.0).abs() < 1e-12);
        for w in runs.windows(2) {
            assert!((w[0].1 - w[1].0).abs() < 1e-12, "gap between {:?} and {:?}", w[0], w[1]);
        }
        // A run ends exactly at the via point (the motion stops there).
        let junction = r.path.junctions()[0];
        assert!(runs.iter().any(|run| (run.1 - junction).abs() < 1e-12), "{runs:?} vs {junction}");
        assert!(runs.iter().all(|run| run.2 != ActiveConstraint::Rest && run.1 > run.0));
        let text = summary(&robot, &l.title, 2.0, &r, &uniform(&robot, &l.traj), (100, 201), 16);
        assert!(text.contains("optimal duration: ") && text.contains("effort of joint"), "{text}");
    }
}
