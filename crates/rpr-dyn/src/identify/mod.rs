//! Inertial parameter identification: from measured motion and torques back to the robot.
//!
//! The dynamics are linear in the standard parameters `π` ([`crate::regressor()`]):
//! `tau = Y(q, qd, qdd) π`. Only the base parameters `β = K π` (the identifiable linear
//! combinations, [`crate::BaseParameters`]) can be estimated from torques, with
//! the base regressor `Y_b`: `tau = Y_b β`. Given samples `(q, qd, qdd, tau)` this module
//!
//! 1. stacks `Y_b` over the samples and solves the weighted least squares by streaming QR
//!    and an SVD with faer ([`LeastSquares`]: per-joint weights from a first-pass residual
//!    variance, the standard deviation of every base parameter, the condition number, the
//!    residual torque RMS per joint);
//! 2. turns `β` back into standard parameters, keeping the prior's values where the data
//!    say nothing ([`Identifier::standard`]): with the base map's independent columns `I`
//!    (those the base regressor keeps) and the prior `π0`,
//!    `π_I = π0_I + K_I⁻¹ (β − K π0)`, every other entry `= π0`. So with `π0` the true
//!    parameters and exact data, `π = π0`;
//! 3. optionally makes them physically consistent ([`physical`]);
//! 4. and derives qd, qdd from measured q when needed ([`smoothing`]).
//!
//! The joints' armature and friction ([`crate::drive`]) are identified when `opts` has
//! their columns; those it does not have are held at the robot's values: their torque
//! `Ia qdd + b qd + fc sign(qd)` is subtracted from each sample's measured torque before the
//! fit (zero for a robot file without them).
//!
//! [`excite`] designs the motion to measure: a Fourier series per joint that keeps the
//! base regressor well conditioned.
//!
//! ```
//! use rpr_dyn::identify::Identifier;
//! use rpr_dyn::regressor::RegressorOptions;
//! // Noise-free samples of the report's arm: the base parameters come back exactly.
//! let robot = rpr_dh::Robot::report_arm();
//! let mut id = Identifier::new(&robot, RegressorOptions::RIGID)?;
//! for k in 0..400 {
//!     let t = k as f64 * 0.01;
//!     let q = [(1.3 * t).sin(), 2.0 + (0.7 * t).cos(), (2.1 * t).sin()];
//!     let qd = [1.3 * (1.3 * t).cos(), -0.7 * (0.7 * t).sin(), 2.1 * (2.1 * t).cos()];
//!     let qdd = [-1.69 * (1.3 * t).sin(), -0.49 * (0.7 * t).cos(), -4.41 * (2.1 * t).sin()];
//!     let tau = rpr_dyn::rnea_alloc(&robot, &q, &qd, &qdd)?;
//!     id.push(&q, &qd, &qdd, &tau)?;
//! }
//! let result = id.finish()?;
//! let truth = id.base().base_from_standard(&rpr_dyn::regressor::standard_parameters(&robot))?;
//! for (b, t) in result.fit.beta.iter().zip(&truth) {
//!     assert!((b - t).abs() < 1e-9 * (1.0 + t.abs()));
//! }
//! # Ok::<(), rpr_dyn::DynError>(())
//! ```

pub mod excite;
mod least_squares;
pub mod physical;
pub mod smoothing;

pub use least_squares::{Fit, LeastSquares, RANK_TOLERANCE};

use nalgebra::DMatrix;
use rpr_dh::Robot;

use crate::DynError;
use crate::base::BaseParameters;
use crate::regressor::{RegressorData, RegressorOptions, regressor};

/// Identification in progress: the base-parameter map of a robot and the streaming least
/// squares of its base regressor.
#[derive(Debug)]
pub struct Identifier {
    robot: Robot,
    opts: RegressorOptions,
    base: BaseParameters,
    ws: RegressorData,
    y: Vec<f64>,
    yb: Vec<f64>,
    ls: Option<LeastSquares>,
    /// The robot's joint terms that `opts` does not identify (per joint: armature, viscous,
    /// Coulomb; 0 for the identified ones), and the measured torque less their part.
    held: Vec<[f64; 3]>,
    tau_fit: Vec<f64>,
}

/// The outcome of [`Identifier::finish`].
#[derive(Debug, Clone)]
pub struct Identified {
    /// The estimate of the base parameters, their standard deviations, the condition number
    /// and the residuals.
    pub fit: Fit,
    /// The base parameters' names: their combinations of standard parameters ("m2 + m3").
    pub names: Vec<String>,
}

impl Identifier {
    /// An identifier for `robot` with the joint terms of `opts` (friction, armature); the
    /// base parameters are found from the robot's geometry
    /// ([`BaseParameters::of`]).
    pub fn new(robot: &Robot, opts: RegressorOptions) -> Result<Identifier, DynError> {
        let base = BaseParameters::of(robot, opts)?;
        let n = robot.dof();
        let b = base.count();
        let held = robot
            .joints()
            .iter()
            .map(|j| {
                let keep = |on: bool, v: f64| if on { 0.0 } else { v };
                [
                    keep(opts.armature, j.armature),
                    keep(opts.viscous, j.friction.viscous),
                    keep(opts.coulomb, j.friction.coulomb),
                ]
            })
            .collect();
        Ok(Identifier {
            held,
            tau_fit: vec![0.0; n],
            robot: robot.clone(),
            opts,
            ws: RegressorData::new(robot),
            y: vec![0.0; n * opts.columns(n)],
            yb: vec![0.0; n * b],
            ls: Some(LeastSquares::new(n, b)),
            base,
        })
    }

    /// The base-parameter map.
    pub fn base(&self) -> &BaseParameters {
        &self.base
    }

    /// The regressor options.
    pub fn options(&self) -> RegressorOptions {
        self.opts
    }

    /// Adds one sample. The regressor is evaluated and its base columns kept; allocates
    /// nothing (besides the least squares' block factorisations).
    pub fn push(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Result<(), DynError> {
        let n = self.robot.dof();
        if tau.len() != n {
            return Err(DynError::Robot(rpr_dh::DhError::Dimension {
                what: "tau",
                expected: n,
                got: tau.len(),
            }));
        }
        regressor(&self.robot, &mut self.ws, self.opts, q, qd, qdd, &mut self.y)?;
        self.base.base_regressor(&self.y, &mut self.yb)?;
        for (j, [ia, b, fc]) in self.held.iter().enumerate() {
            self.tau_fit[j] = tau[j] - (ia * qdd[j] + b * qd[j] + fc * rpr_dh::Friction::sign(qd[j]));
        }
        if let Some(ls) = self.ls.as_mut() {
            ls.push(&self.yb, &self.tau_fit);
        }
        Ok(())
    }

    /// Samples pushed.
    pub fn samples(&self) -> usize {
        self.ls.as_ref().map_or(0, |l| l.samples())
    }

    /// Solves the weighted least squares. Call once.
    pub fn finish(&mut self) -> Result<Identified, DynError> {
        let ls = self.ls.take().ok_or(DynError::InvalidOption {
            name: "finish",
            value: 2.0,
            rule: "an identification is finished once",
        })?;
        let names = self.base.descriptions();
        let fit = ls.finish(&names)?;
        Ok(Identified { fit, names })
    }

    /// Standard parameters with base parameters `beta`, keeping the prior `prior` (a full
    /// parameter vector, `opts.columns(n)` long) where the data say nothing (see the
    /// [module docs](self)). A correction smaller than `1e-12` of the largest base
    /// parameter (rounding) is not applied.
    pub fn standard(&self, beta: &[f64], prior: &[f64]) -> Result<Vec<f64>, DynError> {
        let k = self.base.combination();
        let cols = self.base.independent();
        let b = cols.len();
        let now = self.base.base_from_standard(prior)?;
        let r = nalgebra::DVector::from_iterator(b, (0..b).map(|i| beta[i] - now[i]));
        let ki = DMatrix::from_fn(b, b, |i, c| k[(i, cols[c])]);
        let d = ki.lu().solve(&r).ok_or(DynError::NotExcited {
            parameter: "(the base map's independent block is singular)".into(),
            ratio: 0.0,
        })?;
        // Corrections at the rounding level of the estimate (exact data and the true prior)
        // are dropped, so such data give back the prior bit for bit.
        let scale = beta.iter().chain(&now).fold(0.0f64, |m, x| m.max(x.abs()));
        let mut pi = prior.to_vec();
        for (c, &col) in cols.iter().enumerate() {
            if d[c].abs() > 1e-12 * scale {
                pi[col] += d[c];
            }
        }
        Ok(pi)
    }
}
