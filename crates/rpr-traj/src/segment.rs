//! [`Segment`]: one of the four time laws, chosen at run time (by a scenario file).

use crate::cubic::Cubic;
use crate::error::TrajError;
use crate::law::{Derivatives, Side, TimeLaw};
use crate::linear::Linear;
use crate::quintic::Quintic;
use crate::trapezoid::Trapezoid;

/// Any of the time laws.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Segment {
    /// See [`Cubic`].
    Cubic(Cubic),
    /// See [`Quintic`].
    Quintic(Quintic),
    /// See [`Trapezoid`].
    Trapezoid(Trapezoid),
    /// See [`Linear`].
    Linear(Linear),
}

impl Segment {
    fn law(&self) -> &dyn TimeLaw {
        match self {
            Segment::Cubic(s) => s,
            Segment::Quintic(s) => s,
            Segment::Trapezoid(s) => s,
            Segment::Linear(s) => s,
        }
    }

    /// The polynomial coefficients, for the polynomial laws (cubic, quintic, linear).
    pub fn poly(&self) -> Option<&crate::Poly> {
        match self {
            Segment::Cubic(s) => Some(s.poly()),
            Segment::Quintic(s) => Some(s.poly()),
            Segment::Linear(s) => Some(s.poly()),
            Segment::Trapezoid(_) => None,
        }
    }
}

impl TimeLaw for Segment {
    fn dim(&self) -> usize {
        self.law().dim()
    }
    fn duration(&self) -> f64 {
        self.law().duration()
    }
    #[inline]
    fn eval_into(&self, tau: f64, side: Side, out: &mut Derivatives) -> Result<(), TrajError> {
        match self {
            Segment::Cubic(s) => s.eval_into(tau, side, out),
            Segment::Quintic(s) => s.eval_into(tau, side, out),
            Segment::Trapezoid(s) => s.eval_into(tau, side, out),
            Segment::Linear(s) => s.eval_into(tau, side, out),
        }
    }
    #[inline]
    fn eval_axis(&self, axis: usize, tau: f64, side: Side) -> [f64; 4] {
        match self {
            Segment::Cubic(s) => s.eval_axis(axis, tau, side),
            Segment::Quintic(s) => s.eval_axis(axis, tau, side),
            Segment::Trapezoid(s) => s.eval_axis(axis, tau, side),
            Segment::Linear(s) => s.eval_axis(axis, tau, side),
        }
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.law().breakpoints()
    }
}

impl From<Cubic> for Segment {
    fn from(s: Cubic) -> Self {
        Segment::Cubic(s)
    }
}
impl From<Quintic> for Segment {
    fn from(s: Quintic) -> Self {
        Segment::Quintic(s)
    }
}
impl From<Trapezoid> for Segment {
    fn from(s: Trapezoid) -> Self {
        Segment::Trapezoid(s)
    }
}
impl From<Linear> for Segment {
    fn from(s: Linear) -> Self {
        Segment::Linear(s)
    }
}
