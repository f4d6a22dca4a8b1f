//! The one error type of rpr-traj.

use std::fmt;

/// Where in a scenario file a problem sits: the file, the field and (when known) the
/// line and column of the value.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ScenarioLocation {
    /// The scenario file (`<string>` for text).
    pub file: String,
    /// The field, as a dotted path: `dt`, `motion.waypoint[2].t`, `motion.path.radius`.
    pub field: String,
    /// 1-based line and column of the value, when known.
    pub line_col: Option<(usize, usize)>,
}

impl fmt::Display for ScenarioLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((l, c)) = self.line_col {
            write!(f, ":{l}:{c}")?;
        }
        write!(f, ": field `{}`", self.field)
    }
}

/// Which kind of limit a joint exceeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LimitKind {
    /// |qd| above `limits.velocity` (rad/s or m/s).
    Velocity,
    /// |tau| above `limits.effort` (N m or N).
    Effort,
}

impl fmt::Display for LimitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LimitKind::Velocity => write!(f, "velocity"),
            LimitKind::Effort => write!(f, "effort"),
        }
    }
}

/// Everything that can go wrong while building, sampling or converting a trajectory,
/// or reading a scenario file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrajError {
    /// A vector of the wrong length.
    #[error("{what} has {got} entries but {expected} are needed")]
    Dimension {
        /// Which vector (`"p1"`, `"waypoint 2"`, `"output buffer"`, ...).
        what: String,
        /// The length needed.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// NaN or infinity where a finite number is required.
    #[error("{what} is {value}; it must be finite")]
    NotFinite {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
    },
    /// A segment duration that is zero, negative or not finite.
    #[error("{what} has duration {duration} s; a segment must last a positive, finite time")]
    BadDuration {
        /// Which segment.
        what: String,
        /// The duration, s.
        duration: f64,
    },
    /// Waypoint times that do not increase strictly.
    #[error(
        "waypoint {index} is at t = {t} s but waypoint {} is at t = {previous} s; times must increase strictly (equal times make a zero-length segment)",
        index - 1
    )]
    TimesNotIncreasing {
        /// 0-based index of the offending waypoint.
        index: usize,
        /// Its time, s.
        t: f64,
        /// The previous waypoint's time, s.
        previous: f64,
    },
    /// Fewer than two waypoints.
    #[error("a plan needs at least 2 waypoints; {got} given")]
    TooFewWaypoints {
        /// How many were given.
        got: usize,
    },
    /// A trapezoid blend fraction outside (0, 1/2].
    #[error(
        "trapezoid blend fraction {blend} is outside (0, 0.5]; it is the share of the duration spent accelerating"
    )]
    BadBlend {
        /// The fraction given.
        blend: f64,
    },
    /// A velocity or acceleration limit that is not positive.
    #[error(
        "{what} limit of axis {axis} is {value}; limits must be positive (infinity is allowed for velocity)"
    )]
    BadLimit {
        /// `"velocity"` or `"acceleration"`.
        what: &'static str,
        /// 0-based axis.
        axis: usize,
        /// The value.
        value: f64,
    },
    /// A trapezoid from limits with nothing to move.
    #[error("a trapezoid from limits needs a displacement; p0 equals p1 on every axis")]
    NoDisplacement,
    /// A profile and via policy that do not go together.
    #[error("profile {profile:?} cannot be combined with via policy {via:?}: {why}")]
    Unsupported {
        /// The profile.
        profile: &'static str,
        /// The via policy.
        via: &'static str,
        /// Why not, and what to use instead.
        why: &'static str,
    },
    /// A path with a non-positive radius or similar geometric nonsense.
    #[error("path {what} is {value}; {rule}")]
    BadPath {
        /// Which parameter.
        what: &'static str,
        /// The value.
        value: f64,
        /// The rule.
        rule: &'static str,
    },
    /// A sampling step that is zero, negative or not finite.
    #[error("dt = {dt} s; the sampling step must be positive and finite")]
    BadDt {
        /// The step, s.
        dt: f64,
    },
    /// More samples than the cap allows.
    #[error(
        "sampling [{start}, {end}] s at dt = {dt} s gives {count} samples, more than the cap of {cap}; use a larger dt or raise the cap"
    )]
    TooManySamples {
        /// First time, s.
        start: f64,
        /// Last time, s.
        end: f64,
        /// The step, s.
        dt: f64,
        /// Samples it would take (at least).
        count: f64,
        /// The cap.
        cap: u64,
    },
    /// A time outside the trajectory.
    #[error("t = {t} s is outside the trajectory's [{start}, {end}] s")]
    TimeOutOfRange {
        /// The time asked for, s.
        t: f64,
        /// Start, s.
        start: f64,
        /// End, s.
        end: f64,
    },
    /// A task-space motion on an arm that has no planar (x, y, phi) pose with 3 joints.
    #[error(
        "task-space motions need a planar arm with 3 joints (x, y, phi); robot {robot:?} has {dof} joints and is {}planar",
        if *planar { "" } else { "not " }
    )]
    NotPlanar3 {
        /// The robot's name.
        robot: String,
        /// Its joint count.
        dof: usize,
        /// Whether it is planar.
        planar: bool,
    },
    /// A closed-form IK branch named for a robot that has no closed form.
    #[error(
        "branch {branch:?} names a closed-form RPR branch, but robot {robot:?} has no closed-form IK ({reason}); use branch = \"nearest\""
    )]
    BranchNotApplicable {
        /// The branch.
        branch: &'static str,
        /// The robot's name.
        robot: String,
        /// Why the robot has no closed form.
        reason: String,
    },
    /// The path leaves the workspace (no IK solution) at a sample.
    #[error("at t = {t} s the pose (x, y, phi) = ({:.6}, {:.6}, {:.6}) is unreachable: {reason}", pose[0], pose[1], pose[2])]
    Unreachable {
        /// The time, s.
        t: f64,
        /// The pose (m, m, rad).
        pose: [f64; 3],
        /// Why (from the IK solver).
        reason: String,
    },
    /// The path comes within tolerance of a singularity.
    #[error(
        "at t = {t} s the arm is within tolerance of a singularity: |det J| = {det:.3e} < {tol:.3e} at q = {q:?}"
    )]
    Singular {
        /// The time, s.
        t: f64,
        /// det J there.
        det: f64,
        /// The tolerance.
        tol: f64,
        /// The joint vector.
        q: Vec<f64>,
    },
    /// A joint leaves its position limits.
    #[error("at t = {t} s joint {joint} ({name:?}) is at {value:.6}, outside its limits [{lower}, {upper}]")]
    JointLimit {
        /// The time, s.
        t: f64,
        /// 1-based joint index.
        joint: usize,
        /// The joint's name.
        name: String,
        /// Its value (rad or m).
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// An error of the kinematics crate at a sample.
    #[error("at t = {t} s: {source}")]
    Kinematics {
        /// The time, s.
        t: f64,
        /// What rpr-kin said.
        #[source]
        source: rpr_kin::KinError,
    },
    /// An error of the dynamics crate at a sample.
    #[error("at t = {t} s: {source}")]
    Dynamics {
        /// The time, s.
        t: f64,
        /// What rpr-dyn said.
        #[source]
        source: rpr_dyn::DynError,
    },
    /// A scenario file could not be read.
    #[error("cannot read scenario file {path}: {source}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax or type error in a scenario (unknown key, wrong type, ...).
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the TOML reader said.
        message: String,
    },
    /// A scenario value that parsed but breaks a rule.
    #[error("{at}: value {value} {rule}")]
    Scenario {
        /// Where.
        at: Box<ScenarioLocation>,
        /// The offending value, as text.
        value: String,
        /// The rule it breaks, as a sentence fragment.
        rule: String,
    },
    /// The scenario's robot file is invalid or unreadable.
    #[error("robot of scenario {scenario}: {source}")]
    Robot {
        /// The scenario file.
        scenario: String,
        /// What rpr-dh said.
        #[source]
        source: rpr_dh::DhError,
    },
}
