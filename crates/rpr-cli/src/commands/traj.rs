//! `rpr traj SCENARIO`: trajectory samples with torques, streamed.
//!
//! Samples are computed and formatted on all cores in chunks of
//! [`rpr_traj::SAMPLE_CHUNK`] ([`rpr_traj::Sampler::fold_chunks_par`]: the serial
//! sampler's values bit for bit, so the output is the same on any number of threads;
//! `RAYON_NUM_THREADS=1` runs on one) and written in time order as each block of chunks
//! is done, so memory stays flat for any number of samples. Columns:
//! `t,x,y,phi,q1..qN,qd1..qdN,qdd1..qddN,tau1..tauN`. At a via point where the
//! acceleration jumps, the time appears twice (the values just before and just after).
//! A limits summary goes to stderr: peak |tau| and |qd| per joint against the effort and
//! velocity limits.

use std::io::Write;

use crate::Ctx;
use crate::cli::TrajArgs;
use crate::error::{CliError, Result};
use crate::output::Format;
use crate::report::motions::{self, traj_err};
use rpr_dh::text::{cut, num};

/// The CSV header for `n` joints.
///
/// ```
/// assert_eq!(
///     rpr_cli::commands::traj::header(3).join(","),
///     "t,x,y,phi,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau1,tau2,tau3"
/// );
/// ```
pub fn header(n: usize) -> Vec<String> {
    let mut h: Vec<String> = ["t", "x", "y", "phi"].iter().map(|s| s.to_string()).collect();
    for p in ["q", "qd", "qdd", "tau"] {
        h.extend((1..=n).map(|i| format!("{p}{i}")));
    }
    h
}

/// Running peaks of |qd| and |tau| per joint (constant memory).
#[derive(Debug, Clone)]
pub(crate) struct Peaks {
    /// (peak |qd| signed, time) per joint.
    pub qd: Vec<(f64, f64)>,
    /// (peak |tau| signed, time) per joint.
    pub tau: Vec<(f64, f64)>,
    /// Samples seen.
    pub samples: u64,
}

impl Peaks {
    /// No samples yet.
    pub(crate) fn new(n: usize) -> Peaks {
        Peaks { qd: vec![(0.0, 0.0); n], tau: vec![(0.0, 0.0); n], samples: 0 }
    }

    /// Adds one sample.
    pub(crate) fn add(&mut self, t: f64, qd: &[f64], tau: &[f64]) {
        for (p, &v) in self.qd.iter_mut().zip(qd) {
            if v.abs() > p.0.abs() {
                *p = (v, t);
            }
        }
        for (p, &v) in self.tau.iter_mut().zip(tau) {
            if v.abs() > p.0.abs() {
                *p = (v, t);
            }
        }
        self.samples += 1;
    }

    /// Adds the peaks of `later`, samples that come after this one's: the result equals
    /// adding those samples one by one (the earliest of equal peaks is kept).
    pub(crate) fn merge(&mut self, later: &Peaks) {
        for (mine, theirs) in [(&mut self.qd, &later.qd), (&mut self.tau, &later.tau)] {
            for (p, &(v, t)) in mine.iter_mut().zip(theirs) {
                if v.abs() > p.0.abs() {
                    *p = (v, t);
                }
            }
        }
        self.samples += later.samples;
    }

    /// Back to no samples (keeps the buffers).
    pub(crate) fn clear(&mut self) {
        self.qd.fill((0.0, 0.0));
        self.tau.fill((0.0, 0.0));
        self.samples = 0;
    }

    /// The summary: one line per joint and quantity, with the verdict.
    pub(crate) fn summary(&self, robot: &rpr_dh::Robot) -> String {
        let mut s = format!("rpr traj: {} samples; limits:\n", self.samples);
        let mut ok = true;
        for (j, joint) in robot.joints().iter().enumerate() {
            let (tu, vu) = (super::unit_of(joint.kind, "tau"), super::unit_of(joint.kind, "qd"));
            let (tau, tt) = self.tau[j];
            let (qd, tq) = self.qd[j];
            let t_ok = tau.abs() <= joint.limits.effort;
            let v_ok = qd.abs() <= joint.limits.velocity;
            ok &= t_ok && v_ok;
            // Names are the user's text: escaped, so a newline or ESC in one cannot forge a line.
            s.push_str(&format!(
                "  joint {} ({}): peak |tau| {} {tu} at t = {} s (effort limit {} {tu}: {}); peak |qd| {} {vu} at t = {} s (velocity limit {} {vu}: {})\n",
                j + 1,
                cut(&joint.name),
                num(tau.abs()),
                num(tt),
                limit_text(joint.limits.effort),
                if t_ok { "ok" } else { "EXCEEDED" },
                num(qd.abs()),
                num(tq),
                limit_text(joint.limits.velocity),
                if v_ok { "ok" } else { "EXCEEDED" },
            ));
        }
        s.push_str(if ok {
            "  verdict: within the velocity and effort limits\n"
        } else {
            "  verdict: LIMITS EXCEEDED\n"
        });
        s
    }
}

/// A velocity or effort limit in a message: `none` for an unlimited joint (infinity).
fn limit_text(x: f64) -> String {
    if x.is_finite() { num(x) } else { "none".into() }
}

/// One sample's row values in the column order of [`header`]: t, pose, q, qd, qdd, tau.
pub fn row_values(s: &rpr_traj::Sample) -> impl Iterator<Item = f64> + '_ {
    std::iter::once(s.t)
        .chain(s.pose)
        .chain(s.q.iter().copied())
        .chain(s.qd.iter().copied())
        .chain(s.qdd.iter().copied())
        .chain(s.tau.iter().copied())
}

/// Appends one sample row (t, pose, q, qd, qdd, tau values) in `format`: a CSV line, a JSON
/// array (preceded by `,\n` unless it is the `first` row) or a table line.
pub fn push_row(buf: &mut String, format: Format, first: bool, values: impl Iterator<Item = f64>) {
    match format {
        Format::Csv => {
            for (k, v) in values.enumerate() {
                if k > 0 {
                    buf.push(',');
                }
                push_num(buf, v);
            }
            buf.push('\n');
        }
        Format::Json => {
            buf.push_str(if first { "[" } else { ",\n[" });
            for (k, v) in values.enumerate() {
                if k > 0 {
                    buf.push_str(", ");
                }
                push_json_num(buf, v);
            }
            buf.push(']');
        }
        Format::Table => {
            for v in values {
                buf.push_str(&format!(" {:>11}", crate::output::fmt_num((v * 1e6).round() / 1e6)));
            }
            buf.push('\n');
        }
    }
}

/// Shortest round-trip text of a double (Rust's `Debug`: `0.5`, `2.0`, `2.6645e-16`).
pub(crate) fn push_num(buf: &mut String, x: f64) {
    use std::fmt::Write as _;
    if x.is_finite() {
        let x = if x == 0.0 { 0.0 } else { x }; // no "-0.0"
        let _ = write!(buf, "{x:?}");
    } else if x.is_nan() {
        buf.push_str("NaN");
    } else {
        buf.push_str(if x > 0.0 { "inf" } else { "-inf" });
    }
}

/// [`push_num`] for JSON: non-finite values become `null`.
pub(crate) fn push_json_num(buf: &mut String, x: f64) {
    if x.is_finite() {
        push_num(buf, x);
    } else {
        buf.push_str("null");
    }
}

/// Runs `rpr traj`.
pub(crate) fn run(ctx: &mut Ctx<'_>, a: &TrajArgs) -> Result<()> {
    let mut loaded = motions::load_file(&a.scenario, &ctx.robot, ctx.robot_given, ctx.err)?;
    if let Some(dt) = a.dt {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CliError::BadArgument(format!(
                "--dt {dt}: the sampling step must be positive and finite (s)"
            )));
        }
        loaded.traj.dt = dt;
    }
    let robot = &loaded.robot;
    let n = robot.dof();
    let sampler = rpr_traj::Sampler::new(robot, &loaded.traj).map_err(traj_err)?;
    let head = header(n);
    let mut peaks = Peaks::new(n);
    let out = &mut *ctx.out;
    let w = |out: &mut dyn Write, s: &str| out.write_all(s.as_bytes()).map_err(CliError::output);
    match ctx.format {
        Format::Csv => w(out, &format!("{}\n", head.join(",")))?,
        Format::Json => w(
            out,
            &format!(
                "{{\"columns\": [{}],\n\"rows\": [\n",
                head.iter().map(|h| format!("\"{h}\"")).collect::<Vec<_>>().join(", ")
            ),
        )?,
        Format::Table => {
            w(out, &format!("{}\n", head.iter().map(|h| format!(" {h:>11}")).collect::<String>()))?
        }
    }
    // Each chunk's rows are formatted on a worker into its own buffer, with the chunk's
    // peaks; the buffers are written and the peaks merged in time order.
    let format = ctx.format;
    let mut write_error = None;
    // Every row passes the output gate (crate::output::gate_row) before it is formatted: a
    // chunk stops at its first non-finite value, its earlier rows are written, then the error.
    let sampled = sampler.fold_chunks_par(
        || {
            let buf = String::with_capacity(24 * head.len() * rpr_traj::SAMPLE_CHUNK);
            (buf, Peaks::new(n), Vec::with_capacity(head.len()), None::<CliError>)
        },
        |(buf, chunk_peaks, row, refused), k, s| {
            if refused.is_some() {
                return;
            }
            row.clear();
            row.extend(row_values(s));
            if let Err(e) = crate::output::gate_row("rpr traj", &head, row) {
                *refused = Some(e);
                return;
            }
            chunk_peaks.add(s.t, &s.qd, &s.tau);
            push_row(buf, format, k == 0, row.iter().copied());
        },
        |(buf, chunk_peaks, _, refused)| {
            peaks.merge(chunk_peaks);
            chunk_peaks.clear();
            let written = w(out, buf);
            buf.clear();
            match written.and_then(|()| refused.take().map_or(Ok(()), Err)) {
                Ok(()) => std::ops::ControlFlow::Continue(()),
                Err(e) => {
                    write_error = Some(e);
                    std::ops::ControlFlow::Break(())
                }
            }
        },
    );
    if let Some(e) = write_error {
        return Err(e);
    }
    let report = sampled.map_err(traj_err)?;
    if ctx.format == Format::Json {
        w(out, "\n]}\n")?;
    }
    out.flush().map_err(CliError::output)?;
    let mut summary = peaks.summary(robot);
    for e in report.excesses() {
        summary.push_str(&format!("  warning: {e}\n"));
    }
    ctx.err.write_all(summary.as_bytes()).map_err(CliError::output)
}
