//! # rpr-sym — the equations of motion in closed form
//!
//! A small exact algebra of trigonometric polynomials ([`Poly`]: rational coefficients,
//! `s_i² → 1 − c_i²` at every product, so equality is a symbolic identity), the robot with
//! named parameters ([`SymRobot`], names from the robot file's `[symbols]` table or the
//! defaults of [`symbols`]), Lagrange's equations expanded ([`lagrange`]), and the printers
//! ([`print`](mod@print)): textbook LaTeX with angle sums collapsed (`c13 = cos(θ1 + θ3)`), like terms
//! collected and common factors pulled out; a plain infix grammar ([`parse`](mod@parse)) that SymPy
//! reads (and Mathematica should); MathML; and a dependency-free Rust module ([`codegen`]).
//! The joints' armature and friction (`armature`, `friction` in the robot file) are in the
//! equations as rpr-dyn includes them: M with the armature, tau with both (the Coulomb
//! term through [`Var::Sign`], `sign(qd_i)`, 0 at 0), C, V and G the rigid bodies'.
//!
//! ```
//! use rpr_sym::{Derivation, print::Style};
//! let robot = rpr_dh::Robot::report_arm();
//! let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
//! let d = Derivation::new(&robot, spec.as_ref(), "rpr.toml").unwrap();
//! // The report arm, in the report's notation (PHYSICS.md): G2 = −(m2 + m3) g c1, M22 = m2 + m3.
//! assert_eq!(d.infix(&d.dynamics.g[1]), "-(m2 + m3)*g*cos(q1)");
//! assert_eq!(d.infix(&d.dynamics.m[1][1]), "m2 + m3");
//! assert_eq!(d.latex(&d.dynamics.g[1]), r"-\left(m_{2} + m_{3}\right) g c_{1}");
//! ```
#![deny(missing_docs)]
// Index loops mirror the matrix equations (M_ab, Γ_kji) they compute; the arithmetic
// methods of `Coef` and `Poly` take their operands by reference and value as the algebra
// needs, which the operator traits would hide.
#![allow(clippy::needless_range_loop, clippy::should_implement_trait)]

pub mod codegen;
pub mod coef;
pub mod lagrange;
pub mod model;
pub mod ne;
pub mod parse;
pub mod poly;
pub mod print;
pub mod symbols;

pub use coef::Coef;
pub use lagrange::{Dynamics, Kinematics};
pub use model::{SymRobot, SymTransform};
pub use parse::{Ast, ParseError, parse};
pub use poly::{Poly, Var};
pub use symbols::{Param, ParamKind, Params, SymbolError, SymbolSpec};

/// `(sin x, cos x)` exactly (0, ±1) when `x` is within 1e-12 of a multiple of pi/2, else
/// as floats.
pub fn exact_sin_cos(x: f64) -> (Coef, Coef) {
    let k = (x / std::f64::consts::FRAC_PI_2).round();
    if (x - k * std::f64::consts::FRAC_PI_2).abs() <= 1e-12 && k.abs() < 1e9 {
        return match (k as i64).rem_euclid(4) {
            0 => (Coef::ZERO, Coef::ONE),
            1 => (Coef::ONE, Coef::ZERO),
            2 => (Coef::ZERO, Coef::MINUS_ONE),
            _ => (Coef::MINUS_ONE, Coef::ZERO),
        };
    }
    let (s, c) = x.sin_cos();
    (Coef::Float(s), Coef::Float(c))
}

/// A robot's symbolic model, kinematics and dynamics, derived once.
#[derive(Debug, Clone)]
pub struct Derivation {
    /// The model.
    pub robot: SymRobot,
    /// Forward kinematics.
    pub kinematics: Kinematics,
    /// The geometric Jacobian of the tool point: one column (vx vy vz wx wy wz) per joint.
    pub jacobian: Vec<[Poly; 6]>,
    /// M, C, V, G, tau.
    pub dynamics: Dynamics,
}

impl Derivation {
    /// Derives everything for `robot` named by `spec` (see [`SymRobot::new`]).
    pub fn new(
        robot: &rpr_dh::Robot,
        spec: Option<&SymbolSpec>,
        file: &str,
    ) -> Result<Derivation, SymbolError> {
        let model = SymRobot::new(robot, spec, file)?;
        let kinematics = lagrange::kinematics(&model);
        let dynamics = lagrange::dynamics(&model, &kinematics);
        let jacobian = lagrange::tool_jacobian(&model, &kinematics);
        Ok(Derivation { robot: model, kinematics, jacobian, dynamics })
    }

    /// `p` in the plain infix grammar, symbolic.
    pub fn infix(&self, p: &Poly) -> String {
        print::Printer::new(&self.robot, false).infix(p)
    }

    /// `p` as LaTeX, symbolic.
    pub fn latex(&self, p: &Poly) -> String {
        print::Printer::new(&self.robot, false).latex(p)
    }
}
