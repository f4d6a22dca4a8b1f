//! `rpr simulate SCENARIO`: forward-dynamics simulation of a scenario (rpr-dyn's
//! integrators) under the planned torques or a computed-torque controller.
//!
//! - `--controller ff` (default): `tau(t) = tau_ref(t)`, the inverse-dynamics torques
//!   of the planned motion, applied open loop. Integration error and any mismatch show
//!   up as tracking error.
//! - `--controller ct`: computed torque,
//!   `tau = M(q) (qdd_ref + Kd (qd_ref - qd) + Kp (q_ref - q)) + C(q, qd) qd + G(q)`,
//!   evaluated as one RNEA call `RNEA(q, qd, qdd_ref + Kd e_dot + Kp e)`.
//!
//! The run starts on the reference (q, qd at the motion's start) and integrates with
//! RK4 at `--step` seconds. Output: the simulated states, one row per scenario sample
//! step: `t, q1..qN, qd1..qdN, qdd1..qddN, tau1..tauN, e1..eN, kinetic, potential, total`,
//! where `tau` is the torque the controller applies at that state and time and `qdd` the
//! forward dynamics' acceleration under it (so each row satisfies the equation of motion
//! exactly: `rpr identify` reads these columns), `e = q_ref - q` the tracking error and the
//! last three the energies. The tracking error summary (max and RMS |e| per joint, and at
//! the end) goes to stderr and into the JSON.

use std::cell::RefCell;
use std::io::Write;

use serde_json::json;

use super::dynamics::dyn_err;
use crate::Ctx;
use crate::cli::{Controller, SimulateArgs};
use crate::error::{CliError, Result};
use crate::output::{Format, gate_row, vec_json};
use crate::report::motions::{self, traj_err};
use rpr_dh::text::{cut, num as num_text};

/// The largest |lambda h| at which RK4 is stable on the real axis (2.785...), rounded down.
const RK4_STABLE: f64 = 2.78;

/// The result of a tracking simulation.
#[derive(Debug, Clone)]
pub struct Tracking {
    /// The recorded simulated states (with energies).
    pub samples: Vec<rpr_dyn::SimSample>,
    /// The torque the controller applies at each recorded state.
    pub tau: Vec<Vec<f64>>,
    /// The acceleration at each recorded state under that torque (forward dynamics).
    pub qdd: Vec<Vec<f64>>,
    /// The reference q at each recorded time.
    pub q_ref: Vec<Vec<f64>>,
    /// Max |e| per joint.
    pub max_error: Vec<f64>,
    /// RMS of e per joint.
    pub rms_error: Vec<f64>,
    /// e at the end.
    pub final_error: Vec<f64>,
    /// Integration steps taken.
    pub steps: usize,
}

/// Refuses (exit 2), before anything runs, a simulation of `duration` s at `step` s that
/// takes more than `max` integration steps (the scenario's `max_samples`, default 10^8).
pub fn check_steps(duration: f64, step: f64, max: u64) -> Result<u64> {
    let steps = (duration / step).ceil();
    if steps.is_nan() || steps > max as f64 {
        return Err(CliError::BadArgument(format!(
            "--step {step:?}: the {duration:?} s motion would take {steps:.3e} RK4 steps, more than the cap of {max} steps (the scenario's max_samples, default 10^8); use a larger --step, or raise max_samples in the scenario"
        )));
    }
    Ok(steps as u64)
}

/// Simulates `traj` on `robot` with the chosen controller (RK4 at `step` s).
pub fn track(
    robot: &rpr_dh::Robot,
    traj: &rpr_traj::Trajectory,
    controller: Controller,
    kp: f64,
    kd: f64,
    step: f64,
) -> Result<Tracking> {
    check_gains(controller, kp, kd, step)?;
    let (t0, t1) = (traj.motion.start(), traj.motion.end());
    check_steps(t1 - t0, step, traj.max_samples)?;
    let eval = RefCell::new(rpr_traj::JointEvaluator::new(robot, traj).map_err(traj_err)?);
    let failure: RefCell<Option<CliError>> = RefCell::new(None);
    let (q0, qd0) = {
        let mut e = eval.borrow_mut();
        let s = e.eval(t0, None).map_err(traj_err)?;
        (s.q.clone(), s.qd.clone())
    };
    let ws = RefCell::new(rpr_dyn::DynData::new(robot));
    let law = Law { robot, eval: &eval, ws: &ws, failure: &failure, controller, kp, kd, span: (t0, t1) };
    let torque = law.torque();
    let record_every = ((traj.dt / step).round() as usize).max(1);
    let options = rpr_dyn::SimOptions { t_end: t1 - t0, limits: rpr_dyn::LimitPolicy::Stop, record_every };
    let sim = rpr_dyn::simulate(robot, &q0, &qd0, &torque, &rpr_dyn::Integrator::Rk4 { dt: step }, &options);
    if let Some(e) = failure.borrow_mut().take() {
        return Err(e);
    }
    let sim = sim.map_err(|e| CliError::Library(format!("the simulation failed: {e}")))?;
    let (tau, qdd) = law.applied(&torque, &sim.samples)?;
    drop(torque);
    let errors = tracking_errors(eval.into_inner(), &sim.samples, robot.dof(), (t0, t1))?;
    Ok(Tracking {
        samples: sim.samples,
        tau,
        qdd,
        q_ref: errors.q_ref,
        max_error: errors.max,
        rms_error: errors.rms,
        final_error: errors.last,
        steps: sim.steps,
    })
}

/// Refuses (exit 2) negative or non-finite gains, a step that is not positive, and
/// computed-torque gains too stiff for RK4 at that step.
fn check_gains(controller: Controller, kp: f64, kd: f64, step: f64) -> Result<()> {
    for (name, v) in [("--kp", kp), ("--kd", kd)] {
        if !v.is_finite() || v < 0.0 {
            return Err(CliError::BadArgument(format!(
                "{name} {}: a gain must be finite and >= 0",
                num_text(v)
            )));
        }
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(CliError::BadArgument(format!(
            "--step {}: the integration step must be positive (s)",
            num_text(step)
        )));
    }
    if controller == Controller::Ct {
        // The tracking error obeys e'' + kd e' + kp e = 0 (per unit of M): its eigenvalues
        // have |lambda| up to max(sqrt(kp), kd). RK4 is stable for |lambda h| below about
        // 2.78; beyond it the simulation blows up (NaN), which is the gains' fault.
        let lambda = kp.sqrt().max(kd);
        if lambda * step > RK4_STABLE {
            return Err(CliError::BadArgument(format!(
                "--kp {} --kd {} with --step {} s: the computed-torque loop is too stiff for RK4 (max(sqrt(kp), kd) x step = {} > {RK4_STABLE}), so the simulation diverges; lower the gains or the step (a step below {} s)",
                num_text(kp),
                num_text(kd),
                num_text(step),
                num_text(lambda * step),
                // Rounded down to two significant digits.
                {
                    let h = RK4_STABLE / lambda;
                    let scale = 10f64.powf(h.log10().floor() - 1.0);
                    format!("{:.1e}", (h / scale).floor() * scale)
                }
            )));
        }
    }
    Ok(())
}

/// The control law of a run: the reference, the scratch of its RNEA calls, and the first
/// failure of either (the integrator's torque callback cannot return an error, so it
/// writes NaN and keeps the error here).
struct Law<'a, 'r> {
    robot: &'a rpr_dh::Robot,
    eval: &'a RefCell<rpr_traj::JointEvaluator<'r>>,
    ws: &'a RefCell<rpr_dyn::DynData>,
    failure: &'a RefCell<Option<CliError>>,
    controller: Controller,
    kp: f64,
    kd: f64,
    /// The motion's time span; simulation time 0 is its start.
    span: (f64, f64),
}

impl Law<'_, '_> {
    /// The torque callback `(t, q, qd, out)`: the reference torque (feed-forward) or the
    /// computed torque `RNEA(q, qd, qdd_ref + kd (qd_ref − qd) + kp (q_ref − q))`.
    fn torque(&self) -> impl Fn(f64, &[f64], &[f64], &mut [f64]) + '_ {
        let n = self.robot.dof();
        let acc = RefCell::new(vec![0.0; n]);
        let (t0, t1) = self.span;
        move |t: f64, q: &[f64], qd: &[f64], out: &mut [f64]| {
            let (mut ws, mut acc) = (self.ws.borrow_mut(), acc.borrow_mut());
            let tr = (t0 + t).clamp(t0, t1);
            let mut e = self.eval.borrow_mut();
            let s = match e.eval(tr, None) {
                Ok(s) => s,
                Err(err) => {
                    self.failure.borrow_mut().get_or_insert(traj_err(err));
                    out.iter_mut().for_each(|x| *x = f64::NAN);
                    return;
                }
            };
            match self.controller {
                Controller::Ff => out.copy_from_slice(&s.tau),
                Controller::Ct => {
                    for i in 0..n {
                        acc[i] = s.qdd[i] + self.kd * (s.qd[i] - qd[i]) + self.kp * (s.q[i] - q[i]);
                    }
                    match rpr_dyn::rnea(self.robot, &mut ws, q, qd, &acc[..]) {
                        Ok(tau) => out.copy_from_slice(tau),
                        Err(err) => {
                            self.failure.borrow_mut().get_or_insert(dyn_err(err));
                            out.iter_mut().for_each(|x| *x = f64::NAN);
                        }
                    }
                }
            }
        }
    }

    /// The applied torque and the resulting acceleration (forward dynamics) at each
    /// recorded state.
    #[allow(clippy::type_complexity)]
    fn applied(
        &self,
        torque: &impl Fn(f64, &[f64], &[f64], &mut [f64]),
        samples: &[rpr_dyn::SimSample],
    ) -> Result<(Vec<Vec<f64>>, Vec<Vec<f64>>)> {
        let n = self.robot.dof();
        let (mut taus, mut qdds) = (Vec::with_capacity(samples.len()), Vec::with_capacity(samples.len()));
        for s in samples {
            let mut tau = vec![0.0; n];
            torque(s.t, &s.q, &s.qd, &mut tau);
            if let Some(e) = self.failure.borrow_mut().take() {
                return Err(e);
            }
            let qdd = rpr_dyn::forward_dynamics(self.robot, &mut self.ws.borrow_mut(), &s.q, &s.qd, &tau)
                .map_err(dyn_err)?
                .to_vec();
            taus.push(tau);
            qdds.push(qdd);
        }
        Ok((taus, qdds))
    }
}

/// The tracking error `e = q_ref − q` of a run, per joint.
struct TrackingErrors {
    q_ref: Vec<Vec<f64>>,
    max: Vec<f64>,
    rms: Vec<f64>,
    last: Vec<f64>,
}

/// The reference at each recorded state (simulation time 0 is `span.0`) and the max, RMS
/// and final tracking error of each of the `n` joints against it.
fn tracking_errors(
    mut ev: rpr_traj::JointEvaluator<'_>,
    samples: &[rpr_dyn::SimSample],
    n: usize,
    (t0, t1): (f64, f64),
) -> Result<TrackingErrors> {
    ev.reset();
    let mut q_ref = Vec::with_capacity(samples.len());
    let (mut max, mut sq, mut last) = (vec![0.0f64; n], vec![0.0f64; n], vec![0.0; n]);
    for s in samples {
        let r = ev.eval((t0 + s.t).clamp(t0, t1), None).map_err(traj_err)?;
        for i in 0..n {
            let e = r.q[i] - s.q[i];
            max[i] = max[i].max(e.abs());
            sq[i] += e * e;
            last[i] = e;
        }
        q_ref.push(r.q.clone());
    }
    let m = samples.len().max(1) as f64;
    let rms = sq.iter().map(|s| (s / m).sqrt()).collect();
    Ok(TrackingErrors { q_ref, max, rms, last })
}

/// Runs `rpr simulate`.
pub fn run(ctx: &mut Ctx<'_>, a: &SimulateArgs) -> Result<()> {
    let loaded = motions::load_file(&a.scenario, &ctx.robot, ctx.robot_given, ctx.err)?;
    let robot = &loaded.robot;
    let n = robot.dof();
    let tr = track(robot, &loaded.traj, a.controller, a.kp, a.kd, a.step)?;
    let t0 = loaded.traj.motion.start();
    let mut head = vec!["t".to_string()];
    for p in ["q", "qd", "qdd", "tau", "e"] {
        head.extend((1..=n).map(|i| format!("{p}{i}")));
    }
    head.extend(["kinetic", "potential", "total"].map(String::from));
    let row = |k: usize| -> Vec<f64> {
        let s = &tr.samples[k];
        let mut r = vec![t0 + s.t];
        r.extend(&s.q);
        r.extend(&s.qd);
        r.extend(&tr.qdd[k]);
        r.extend(&tr.tau[k]);
        r.extend((0..n).map(|i| tr.q_ref[k][i] - s.q[i]));
        r.extend([s.energy.kinetic, s.energy.potential, s.energy.total]);
        r
    };
    // The output gate, before anything is written: every row and every summary number.
    for k in 0..tr.samples.len() {
        gate_row("rpr simulate", &head, &row(k))?;
    }
    for (what, v) in [("max", &tr.max_error), ("rms", &tr.rms_error), ("final", &tr.final_error)] {
        let cols: Vec<String> = (1..=n).map(|i| format!("{what} |e{i}|")).collect();
        gate_row("rpr simulate: the tracking error", &cols, v)?;
    }
    let out = &mut *ctx.out;
    let w = |out: &mut dyn Write, s: String| out.write_all(s.as_bytes()).map_err(CliError::output);
    match ctx.format {
        Format::Json => {
            let rows: Vec<serde_json::Value> = (0..tr.samples.len()).map(|k| vec_json(&row(k))).collect();
            let v = json!({
                "controller": match a.controller { Controller::Ff => "ff", Controller::Ct => "ct" },
                "tracking_error": { "max": vec_json(&tr.max_error), "rms": vec_json(&tr.rms_error), "final": vec_json(&tr.final_error) },
                "steps": tr.steps,
                "columns": head,
                "rows": rows,
            });
            w(out, format!("{}\n", serde_json::to_string(&v).unwrap_or_default()))?;
        }
        Format::Csv => {
            w(out, format!("{}\n", head.join(",")))?;
            for k in 0..tr.samples.len() {
                let r: Vec<String> = row(k).iter().map(|x| format!("{x:?}")).collect();
                w(out, format!("{}\n", r.join(",")))?;
            }
        }
        Format::Table => {
            w(out, format!("{}\n", head.iter().map(|h| format!(" {h:>11}")).collect::<String>()))?;
            for k in 0..tr.samples.len() {
                let r: String =
                    row(k).iter().map(|x| format!(" {:>11}", crate::output::fmt_num(*x))).collect();
                w(out, format!("{r}\n"))?;
            }
        }
    }
    out.flush().map_err(CliError::output)?;
    let mut s = format!(
        "rpr simulate: {} RK4 steps of {} s; tracking error e = q_ref - q:\n",
        tr.steps,
        num_text(a.step)
    );
    for (j, joint) in robot.joints().iter().enumerate() {
        let u = super::unit_of(joint.kind, "q");
        s.push_str(&format!(
            "  joint {} ({}): max |e| {} {u}, rms {} {u}, final {} {u}\n",
            j + 1,
            cut(&joint.name),
            num_text(tr.max_error[j]),
            num_text(tr.rms_error[j]),
            num_text(tr.final_error[j])
        ));
    }
    ctx.err.write_all(s.as_bytes()).map_err(CliError::output)
}
