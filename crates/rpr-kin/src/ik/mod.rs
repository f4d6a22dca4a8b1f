//! Inverse kinematics: the closed form for RPR arms ([`rpr`]), a numeric solver for any
//! chain ([`numeric`]), and [`solve_ik`], which picks the closed form where the structure
//! allows and says which it used.

use std::fmt;

use rpr_dh::Robot;

use crate::data::KinData;
use crate::error::KinError;
use crate::planar::PlanarModel;

pub mod numeric;
pub mod rpr;

use numeric::{IkTarget, NumericIkOptions, ik_numeric};
use rpr::RprBranch;

/// Which solver produced a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IkMethod {
    /// The closed-form RPR solution ([`rpr::RprArm::solve`]): every branch.
    ClosedForm,
    /// Levenberg–Marquardt with restarts ([`numeric::ik_numeric`]): the distinct solutions found.
    Numeric,
}

impl IkMethod {
    /// `"closed-form"` or `"numeric"`.
    pub fn name(self) -> &'static str {
        match self {
            IkMethod::ClosedForm => "closed-form",
            IkMethod::Numeric => "numeric",
        }
    }
}

impl fmt::Display for IkMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Where a solution came from: a closed-form branch or a numeric start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// A branch of the closed form (`"d2+"`, `"d2-"`).
    Rpr(RprBranch),
    /// The numeric start that found it (0 = the initial guess).
    Start(usize),
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Branch::Rpr(b) => write!(f, "{b}"),
            Branch::Start(k) => write!(f, "start {k}"),
        }
    }
}

/// One inverse-kinematics solution.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint values (rad or m).
    pub q: Vec<f64>,
    /// Its branch or numeric start.
    pub branch: Branch,
    /// True when every joint is within its position limits.
    pub within_limits: bool,
    /// Residual norm |e| of the target at q (m and rad; see [`numeric`]).
    pub residual: f64,
    /// Solver iterations (0 for the closed form).
    pub iterations: usize,
}

/// The result of [`solve_ik`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkResult {
    /// The solver used.
    pub method: IkMethod,
    /// The solutions: every closed-form branch, or the distinct numeric ones.
    pub solutions: Vec<IkSolution>,
}

/// Inverse kinematics through one entry point: the closed form when the target is planar
/// and the robot is a recognised RPR arm ([`KinData::rpr_arm`]), the numeric solver
/// otherwise (`options` apply to it only). The result says which was used.
///
/// Errors: those of the solver used; for the numeric solver, [`KinError::NotConverged`]
/// (with the best residual) when no start reached the tolerance.
///
/// ```
/// use std::f64::consts::FRAC_PI_2;
/// use rpr_kin::{IkMethod, IkTarget, NumericIkOptions, PlanarPose, KinData, solve_ik};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let target = IkTarget::Planar(PlanarPose::new(1.5, 2.0, FRAC_PI_2));
/// let r = solve_ik(&robot, &mut ws, &target, &NumericIkOptions::default()).unwrap();
/// assert_eq!(r.method, IkMethod::ClosedForm);
/// assert_eq!(r.solutions.len(), 2);
/// assert_eq!(r.solutions[0].branch.to_string(), "d2+");
/// ```
pub fn solve_ik(
    robot: &Robot,
    ws: &mut KinData,
    target: &IkTarget,
    options: &NumericIkOptions,
) -> Result<IkResult, KinError> {
    ws.check(robot);
    if let (IkTarget::Planar(p), Ok(arm)) = (target, &ws.rpr) {
        let sols = arm.solve(*p)?;
        let model: &PlanarModel = ws.planar_model()?;
        let solutions = sols
            .iter()
            .map(|s| {
                let got = model.eval(&s.q, None);
                let e = [p.x - got.x, p.y - got.y, crate::wrap_angle(p.phi - got.phi)];
                IkSolution {
                    q: s.q.to_vec(),
                    branch: Branch::Rpr(s.branch),
                    within_limits: s.within_limits,
                    residual: (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt(),
                    iterations: 0,
                }
            })
            .collect();
        return Ok(IkResult { method: IkMethod::ClosedForm, solutions });
    }
    let report = ik_numeric(robot, ws, target, options)?;
    if report.solutions.is_empty() {
        return Err(KinError::NotConverged {
            attempts: report.attempts,
            iterations: options.max_iterations,
            residual: report.best.residual,
            tolerance: options.tolerance,
        });
    }
    let solutions = report
        .solutions
        .into_iter()
        .map(|s| IkSolution {
            q: s.q,
            branch: Branch::Start(s.start),
            within_limits: s.within_limits,
            residual: s.residual,
            iterations: s.iterations,
        })
        .collect();
    Ok(IkResult { method: IkMethod::Numeric, solutions })
}
