//! Simulation: integrate the forward dynamics `qdd = M⁻¹ (tau − V − G)` from an initial
//! state under a torque input, with the fixed-step classical Runge–Kutta method
//! ([`Integrator::Rk4`], `rk4.rs`) or the adaptive embedded Dormand–Prince 5(4) pair
//! ([`Integrator::DormandPrince`], `dopri5.rs`), handling joint position limits
//! explicitly ([`LimitPolicy`]).
//!
//! The state is `y = (q, qd)`, `dy/dt = (qd, FD(q, qd, tau(t, q, qd)))`. The torque input
//! is a closure `FnMut(t, q, qd, tau_out)` that writes `tau` (N m or N): a feed-forward
//! plan, a controller, or nothing (`|_, _, _, tau| tau.fill(0.0)`).
//!
//! ```
//! use rpr_dyn::{Integrator, LimitPolicy, SimOptions, simulate};
//! let robot = rpr_dh::Robot::report_arm();
//! // Hold the arm against gravity with G(q0): it stays where it is.
//! let q0 = [0.3, 2.0, -0.2];
//! let g0 = rpr_dyn::gravity_alloc(&robot, &q0).unwrap();
//! let opts = SimOptions { t_end: 0.5, limits: LimitPolicy::Stop, record_every: 10 };
//! let sim = simulate(&robot, &q0, &[0.0; 3], |_, _, _, tau| tau.copy_from_slice(&g0), &Integrator::Rk4 { dt: 1e-3 }, &opts).unwrap();
//! let last = sim.samples.last().unwrap();
//! assert!((last.t - 0.5).abs() < 1e-12);
//! assert!((0..3).all(|i| (last.q[i] - q0[i]).abs() < 1e-9));
//! ```

use rpr_dh::{Robot, check_len};

use crate::DynError;
use crate::data::DynData;
use crate::energy::{Energy, energy};
use crate::forward::forward_dynamics;

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical 4th-order Runge–Kutta with a fixed step `dt` (s). The last step is
    /// shortened to land on `t_end`.
    Rk4 {
        /// Step, s (> 0).
        dt: f64,
    },
    /// Dormand–Prince 5(4) with local extrapolation and error control: a step is accepted
    /// when `sqrt(mean((err_i / (atol + rtol max(|y_i|, |y_new_i|)))²)) <= 1`.
    DormandPrince {
        /// Relative tolerance (> 0).
        rtol: f64,
        /// Absolute tolerance (> 0), in the units of q and qd.
        atol: f64,
        /// First step to try, s (> 0).
        h_init: f64,
        /// Smallest step allowed, s; below it the run fails with [`DynError::StepTooSmall`].
        h_min: f64,
        /// Largest step allowed, s.
        h_max: f64,
    },
}

impl Integrator {
    /// Dormand–Prince with tolerances `rtol`, `atol` and default step bounds
    /// (first step 1e-3 s, minimum 1e-12 s, maximum 0.1 s).
    pub fn dormand_prince(rtol: f64, atol: f64) -> Integrator {
        Integrator::DormandPrince { rtol, atol, h_init: 1e-3, h_min: 1e-12, h_max: 0.1 }
    }
}

/// What to do when a joint leaves its position limits. Never silently passes through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitPolicy {
    /// Stop with [`DynError::JointLimit`], naming the joint, the (interpolated) time of the
    /// crossing and the value. An initial state outside the limits fails at t = 0.
    Stop,
    /// Clamp the position to the limit and zero that joint's velocity (a perfectly
    /// inelastic end stop; energy is then not conserved). Each clamp is recorded in
    /// [`Simulation::clamps`].
    Clamp,
}

/// Options of a simulation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// End time, s (the run starts at t = 0).
    pub t_end: f64,
    /// Joint-limit handling.
    pub limits: LimitPolicy,
    /// Record every k-th accepted step (>= 1); the initial and the final state are always
    /// recorded.
    pub record_every: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions { t_end: 1.0, limits: LimitPolicy::Stop, record_every: 1 }
    }
}

/// One recorded state.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSample {
    /// Time, s.
    pub t: f64,
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities (rad/s or m/s).
    pub qd: Vec<f64>,
    /// Mechanical energy at this state.
    pub energy: Energy,
}

/// A joint clamped at a limit ([`LimitPolicy::Clamp`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ClampEvent {
    /// Time, s (end of the step that crossed).
    pub t: f64,
    /// 0-based joint index.
    pub joint: usize,
    /// The value the step reached before clamping.
    pub value: f64,
    /// The limit it was clamped to.
    pub limit: f64,
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Simulation {
    /// Recorded states, in time order, from t = 0 to `t_end`.
    pub samples: Vec<SimSample>,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (adaptive method only).
    pub rejected: usize,
    /// Joint-limit clamps, in time order.
    pub clamps: Vec<ClampEvent>,
}

/// The right-hand side `dy/dt` of the state `y = (q, qd)`, with its own buffers.
pub(crate) struct Rhs<'r, F> {
    pub robot: &'r Robot,
    pub ws: DynData,
    pub torque: F,
    pub tau: Vec<f64>,
}

impl<F: FnMut(f64, &[f64], &[f64], &mut [f64])> Rhs<'_, F> {
    /// `dy = f(t, y)`; `y` and `dy` have 2n entries (q then qd).
    pub fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynError> {
        let n = self.robot.dof();
        let (q, qd) = y.split_at(n);
        (self.torque)(t, q, qd, &mut self.tau);
        if let Some((index, &value)) = self.tau.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(DynError::NonFinite { what: "tau", time: t, index, value });
        }
        let qdd = forward_dynamics(self.robot, &mut self.ws, q, qd, &self.tau)?;
        dy[..n].copy_from_slice(qd);
        dy[n..].copy_from_slice(qdd);
        Ok(())
    }
}

/// Integrates the robot's motion from `(q0, qd0)` at t = 0 to `options.t_end` under the
/// torque input `torque(t, q, qd, tau_out)`.
///
/// Errors: wrong lengths, invalid options, a joint limit reached under
/// [`LimitPolicy::Stop`], a non-finite torque or state, a singular mass matrix, or (adaptive)
/// a step below `h_min`.
pub fn simulate<F>(
    robot: &Robot,
    q0: &[f64],
    qd0: &[f64],
    torque: F,
    integrator: &Integrator,
    options: &SimOptions,
) -> Result<Simulation, DynError>
where
    F: FnMut(f64, &[f64], &[f64], &mut [f64]),
{
    let n = robot.dof();
    check_len("q0", n, q0.len())?;
    check_len("qd0", n, qd0.len())?;
    positive("t_end", options.t_end)?;
    if options.record_every == 0 {
        return Err(DynError::InvalidOption { name: "record_every", value: 0.0, rule: "must be at least 1" });
    }
    match *integrator {
        Integrator::Rk4 { dt } => positive("dt", dt)?,
        Integrator::DormandPrince { rtol, atol, h_init, h_min, h_max } => {
            positive("rtol", rtol)?;
            positive("atol", atol)?;
            positive("h_init", h_init)?;
            positive("h_max", h_max)?;
            if !(h_min.is_finite() && h_min >= 0.0 && h_min <= h_max) {
                return Err(DynError::InvalidOption {
                    name: "h_min",
                    value: h_min,
                    rule: "must be in [0, h_max]",
                });
            }
        }
    }
    let mut y = Vec::with_capacity(2 * n);
    y.extend_from_slice(q0);
    y.extend_from_slice(qd0);
    check_finite(&y, n, 0.0)?;
    let mut sim = Simulation::default();
    let mut rec = Recorder { robot, ws: DynData::new(robot), every: options.record_every, count: 0 };
    // The initial state must be inside the limits too.
    let prev = y.clone();
    apply_limits(robot, options.limits, 0.0, 0.0, &prev, &mut y, &mut sim.clamps)?;
    rec.push(&mut sim, 0.0, &y, true)?;
    let rhs = Rhs { robot, ws: DynData::new(robot), torque, tau: vec![0.0; n] };
    let run = Run { rhs, options, sim: &mut sim, rec: &mut rec };
    match *integrator {
        Integrator::Rk4 { dt } => crate::rk4::run(run, y, dt)?,
        Integrator::DormandPrince { rtol, atol, h_init, h_min, h_max } => {
            crate::dopri5::run(run, y, crate::dopri5::Tolerances { rtol, atol, h_init, h_min, h_max })?
        }
    }
    Ok(sim)
}

/// What an integrator works with: the right-hand side, the options, and the simulation and
/// recorder it fills. Both integrators (`rk4`, `dopri5`) take one and accept their steps
/// through [`Run::accept`].
pub(crate) struct Run<'a, 'r, F> {
    pub rhs: Rhs<'r, F>,
    pub options: &'a SimOptions,
    pub sim: &'a mut Simulation,
    pub rec: &'a mut Recorder<'r>,
}

impl<F> Run<'_, '_, F> {
    /// Accepts a step from `t` (state `old`) to `t1` (state `new`): `new` must be finite,
    /// the limit policy is applied to it, and the step is counted and recorded (always the
    /// last one, at `options.t_end`). Returns whether a limit clamped the state.
    pub fn accept(&mut self, t: f64, t1: f64, old: &[f64], new: &mut [f64]) -> Result<bool, DynError> {
        check_finite(new, new.len() / 2, t1)?;
        let clamped =
            apply_limits(self.rhs.robot, self.options.limits, t, t1, old, new, &mut self.sim.clamps)?;
        self.sim.steps += 1;
        self.rec.push(self.sim, t1, new, t1 >= self.options.t_end)?;
        Ok(clamped)
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), DynError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(DynError::InvalidOption { name, value: v, rule: "must be finite and > 0" })
    }
}

pub(crate) fn check_finite(y: &[f64], n: usize, t: f64) -> Result<(), DynError> {
    if let Some((i, &v)) = y.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let (what, index) = if i < n { ("q", i) } else { ("qd", i - n) };
        return Err(DynError::NonFinite { what, time: t, index, value: v });
    }
    Ok(())
}

/// Records samples with their energy.
pub(crate) struct Recorder<'r> {
    robot: &'r Robot,
    ws: DynData,
    every: usize,
    count: usize,
}

impl Recorder<'_> {
    /// Records `y` at `t` if it is the k-th call or `force`.
    pub fn push(&mut self, sim: &mut Simulation, t: f64, y: &[f64], force: bool) -> Result<(), DynError> {
        let n = self.robot.dof();
        let due = self.count % self.every == 0;
        self.count += 1;
        if due || force {
            // (Not a let-chain: the crate's rust-version is 1.85.)
            if sim.samples.last().is_some_and(|last| last.t == t) {
                return Ok(());
            }
            let (q, qd) = y.split_at(n);
            let energy = energy(self.robot, &mut self.ws, q, qd)?;
            sim.samples.push(SimSample { t, q: q.to_vec(), qd: qd.to_vec(), energy });
        }
        Ok(())
    }
}

/// Applies the limit policy after a step from `prev` (at `t0`) to `y` (at `t1`).
/// Returns true when a joint was clamped (the caller must then re-evaluate derivatives).
pub(crate) fn apply_limits(
    robot: &Robot,
    policy: LimitPolicy,
    t0: f64,
    t1: f64,
    prev: &[f64],
    y: &mut [f64],
    clamps: &mut Vec<ClampEvent>,
) -> Result<bool, DynError> {
    let n = robot.dof();
    let mut clamped = false;
    for (i, joint) in robot.joints().iter().enumerate() {
        let l = joint.limits;
        let v = y[i];
        if l.contains(v) {
            continue;
        }
        let limit = if v < l.lower { l.lower } else { l.upper };
        match policy {
            LimitPolicy::Stop => {
                let (a, b) = (prev[i], v);
                let frac = if (b - a).abs() > 0.0 { ((limit - a) / (b - a)).clamp(0.0, 1.0) } else { 1.0 };
                return Err(DynError::JointLimit {
                    index: i + 1,
                    joint: joint.name.clone(),
                    time: t0 + frac * (t1 - t0),
                    value: v,
                    lower: l.lower,
                    upper: l.upper,
                });
            }
            LimitPolicy::Clamp => {
                y[i] = limit;
                y[n + i] = 0.0;
                clamps.push(ClampEvent { t: t1, joint: i, value: v, limit });
                clamped = true;
            }
        }
    }
    Ok(clamped)
}
