//! The one error type of rpr-dyn.

use rpr_dh::DhError;

/// Everything that can go wrong in the dynamics algorithms, the RPR closed form and the
/// simulators.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DynError {
    /// A robot-description error, most often a joint-space slice of the wrong length
    /// ([`DhError::Dimension`] names the vector, the expected and the given length).
    #[error(transparent)]
    Robot(#[from] DhError),
    /// Dynamics data used with a robot of another size than the one it was built for.
    #[error(
        "the dynamics data (DynData) was built for a robot with {built_for} joints but is used with one of {robot}"
    )]
    DataMismatch {
        /// Joints of the robot this data was built for.
        built_for: usize,
        /// Joints of the robot it is used with.
        robot: usize,
    },
    /// The mass matrix failed its Cholesky factorisation (a massless sub-chain, or a
    /// non-finite state): pivot `index` (0-based joint) was `pivot`.
    #[error("the mass matrix is not positive definite: Cholesky pivot {index} (joint {joint:?}) is {pivot}")]
    NotPositiveDefinite {
        /// 0-based index of the failing pivot.
        index: usize,
        /// Name of that joint.
        joint: String,
        /// The pivot's value (<= 0 or NaN).
        pivot: f64,
    },
    /// The robot does not have the RPR structure the closed form needs.
    #[error("robot {robot:?} does not have the RPR structure of the closed form: {reason}")]
    NotRpr {
        /// The robot's name.
        robot: String,
        /// What differs (joint, field, value, what was expected).
        reason: String,
    },
    /// A joint left its position limits during a simulation run with
    /// [`crate::LimitPolicy::Stop`].
    #[error(
        "joint {index} ({joint:?}) reached q = {value} at t = {time} s, outside its limits [{lower}, {upper}]"
    )]
    JointLimit {
        /// 1-based joint index.
        index: usize,
        /// Joint name.
        joint: String,
        /// Time of the crossing, s (interpolated within the step).
        time: f64,
        /// Joint value at the end of the step that crossed (rad or m).
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// The adaptive integrator needed a step below its minimum.
    #[error(
        "the adaptive step fell to {step} s at t = {time} s, below the minimum {min} s (stiff or singular dynamics?)"
    )]
    StepTooSmall {
        /// Time reached, s.
        time: f64,
        /// The step that was rejected, s.
        step: f64,
        /// The minimum step allowed, s.
        min: f64,
    },
    /// A simulation state or a torque input became NaN or infinite.
    #[error("{what} became non-finite at t = {time} s (entry {index}: {value})")]
    NonFinite {
        /// `"q"`, `"qd"` or `"tau"`.
        what: &'static str,
        /// Time, s.
        time: f64,
        /// 0-based entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// An inertial parameter that no link can have (a negative mass, a first moment
    /// without mass, a non-finite value), from the regressor's parameter vector.
    #[error("inertial parameter {name} = {value} is invalid: {rule}")]
    InvalidParameter {
        /// The parameter's name (`"m2"`, `"m2*cx2 (joint \"d2\")"`, ...).
        name: String,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// A simulation option out of its range.
    #[error("simulation option `{name}` = {value} is invalid: {rule}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// Too few samples for the parameters of a least-squares identification.
    #[error(
        "{samples} samples give {rows} torque equations, not more than the {parameters} parameters to identify; record more samples"
    )]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Equations (samples x joints).
        rows: usize,
        /// Parameters to identify.
        parameters: usize,
    },
    /// The data do not excite a parameter: the stacked regressor is rank deficient.
    #[error(
        "the motion does not excite the base parameter {parameter} (the regressor's smallest singular value is {ratio:e} of its largest, below 1e-12); record a richer motion, e.g. from `rpr excite`"
    )]
    NotExcited {
        /// The parameter the null direction weights most.
        parameter: String,
        /// Smallest over largest singular value.
        ratio: f64,
    },
}
