//! [`Motion`]: a via-point [`Plan`] or a [`PathMotion`], and the [`Space`] it lives in.

use crate::error::TrajError;
use crate::law::{Derivatives, Side};
use crate::path::PathMotion;
use crate::plan::Plan;

/// Where a motion's coordinates live.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Space {
    /// Joint values q (rad or m per joint).
    Joint,
    /// The planar end-effector pose (x m, y m, phi rad).
    Task,
}

impl Space {
    /// The space's name in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            Space::Joint => "joint",
            Space::Task => "task",
        }
    }
}

/// A reference motion: what the sampler evaluates.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Motion {
    /// Through waypoints.
    Plan(Plan),
    /// Along a task-space path (3 axes).
    Path(PathMotion),
}

impl Motion {
    /// Number of axes.
    pub fn dim(&self) -> usize {
        match self {
            Motion::Plan(p) => p.dim(),
            Motion::Path(_) => 3,
        }
    }

    /// Start time, s.
    pub fn start(&self) -> f64 {
        match self {
            Motion::Plan(p) => p.start(),
            Motion::Path(p) => p.start(),
        }
    }

    /// End time, s.
    pub fn end(&self) -> f64 {
        match self {
            Motion::Plan(p) => p.end(),
            Motion::Path(p) => p.end(),
        }
    }

    /// Interior times (s) where a derivative may jump, increasing.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Motion::Plan(p) => p.breakpoints(),
            Motion::Path(p) => p.breakpoints(),
        }
    }

    /// Evaluates at `t` (s) into `out`; allocation-free.
    ///
    /// # Errors
    /// `t` outside the motion, `out` of the wrong size.
    #[inline]
    pub fn eval_into(&self, t: f64, side: Side, out: &mut Derivatives) -> Result<(), TrajError> {
        match self {
            Motion::Plan(p) => p.eval_into(t, side, out),
            Motion::Path(p) => p.eval_into(t, side, out),
        }
    }

    /// The allocating twin of [`Motion::eval_into`].
    pub fn eval(&self, t: f64, side: Side) -> Result<Derivatives, TrajError> {
        let mut d = Derivatives::zeros(self.dim());
        self.eval_into(t, side, &mut d)?;
        Ok(d)
    }
}

impl From<Plan> for Motion {
    fn from(p: Plan) -> Self {
        Motion::Plan(p)
    }
}

impl From<PathMotion> for Motion {
    fn from(p: PathMotion) -> Self {
        Motion::Path(p)
    }
}
