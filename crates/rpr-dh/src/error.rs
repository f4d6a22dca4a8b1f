//! The one error type of rpr-dh.

use std::fmt;

/// Where in a robot description a problem sits: the file, the joint, the field
/// and (when the robot came from a file) the line and column.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    /// The file the robot came from (`<string>` for text, `None` for a robot built in code).
    pub file: Option<String>,
    /// The joint, as (1-based index, name); `None` for robot-level fields.
    pub joint: Option<(usize, String)>,
    /// The field, as a dotted path inside the joint or robot: `link.mass`, `limits.lower`, `gravity`.
    pub field: String,
    /// 1-based line and column of the value in the file, when known.
    pub line_col: Option<(usize, usize)>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut wrote = false;
        if let Some(file) = &self.file {
            write!(f, "{file}")?;
            if let Some((l, c)) = self.line_col {
                write!(f, ":{l}:{c}")?;
            }
            wrote = true;
        } else if let Some((l, c)) = self.line_col {
            write!(f, "line {l}, column {c}")?;
            wrote = true;
        }
        if wrote {
            write!(f, ": ")?;
        }
        match &self.joint {
            Some((i, name)) => write!(f, "joint {i} ({}), field `{}`", crate::text::quote(name), self.field),
            None => write!(f, "field `{}`", self.field),
        }
    }
}

/// The rule a value broke.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Rule {
    /// NaN or infinite where a finite number is required.
    NotFinite,
    /// A mass below zero.
    NegativeMass,
    /// An inertia tensor that is not symmetric.
    InertiaNotSymmetric,
    /// An inertia tensor with a negative principal moment.
    InertiaNotPositiveSemidefinite,
    /// Principal moments that break `I1 + I2 >= I3` (and permutations).
    InertiaTriangle,
    /// `limits.lower > limits.upper`.
    LowerAboveUpper,
    /// A negative velocity or effort limit.
    NegativeLimit,
    /// A negative armature inertia or friction coefficient.
    NegativeDriveTerm,
    /// A joint axis that is zero (or not finite): a moving joint needs a direction.
    ZeroAxis,
    /// Two ways of placing the same frame given together (DH fields and `origin`, or DH
    /// fields and `xyz`/`rpy` in `[tool]`), or an `axis` without an `origin`.
    ConflictingFields(String),
    /// A robot with no joints.
    EmptyChain,
    /// More joints than [`crate::MAX_JOINTS`].
    TooManyJoints,
    /// Two joints with one name.
    DuplicateName,
    /// A convention other than `modified` or `standard`.
    UnknownConvention,
    /// A joint kind other than `revolute` or `prismatic`.
    UnknownJointKind,
    /// An angle or number string that does not parse.
    BadExpression(String),
    /// An empty name.
    EmptyName,
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rule::NotFinite => write!(f, "is not finite; every number must be finite"),
            Rule::NegativeMass => write!(f, "is negative; a mass must be >= 0 kg"),
            Rule::InertiaNotSymmetric => write!(f, "is not symmetric; an inertia tensor must be"),
            Rule::InertiaNotPositiveSemidefinite => {
                write!(f, "has a negative principal moment; an inertia tensor must be positive semi-definite")
            }
            Rule::InertiaTriangle => write!(
                f,
                "breaks the triangle inequality; principal moments must satisfy I1 + I2 >= I3 for every permutation"
            ),
            Rule::LowerAboveUpper => {
                write!(f, "has lower > upper; the lower limit must not exceed the upper")
            }
            Rule::NegativeLimit => write!(f, "is negative; velocity and effort limits must be >= 0"),
            Rule::NegativeDriveTerm => write!(
                f,
                "is negative; armature and friction coefficients must be >= 0 (a negative one would feed energy into the joint)"
            ),
            Rule::EmptyChain => write!(f, "is empty; a robot needs at least one [[joint]]"),
            Rule::TooManyJoints => write!(f, "is more than the {} joints rpr supports", crate::MAX_JOINTS),
            Rule::DuplicateName => write!(f, "is used by an earlier joint; joint names must be unique"),
            Rule::UnknownConvention => write!(f, "is not a DH convention; use \"modified\" or \"standard\""),
            Rule::UnknownJointKind => write!(f, "is not a joint kind; use \"revolute\" or \"prismatic\""),
            Rule::BadExpression(reason) => write!(
                f,
                "does not parse ({reason}); write a number or an expression such as \"pi/2\", \"-3*pi/4\" or \"90deg\""
            ),
            Rule::EmptyName => write!(f, "is empty; names must not be"),
            Rule::ZeroAxis => write!(f, "is not a direction; a joint axis must be a nonzero, finite vector"),
            Rule::ConflictingFields(why) => write!(f, "conflicts: {why}"),
        }
    }
}

/// Everything that can go wrong while reading, validating or using a robot description.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DhError {
    /// The robot file could not be read.
    #[error("cannot read robot file {path}: {source}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax or type error (a misspelt or unknown key, a string where a number belongs, ...).
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// The file (`<string>` for text).
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the TOML reader said.
        message: String,
    },
    /// A value that parsed but breaks a rule.
    #[error("{at}: value {} {rule}", crate::text::cut(value))]
    Invalid {
        /// Where the value is.
        at: Box<Location>,
        /// The offending value, as text.
        value: String,
        /// The rule it breaks.
        rule: Rule,
    },
    /// A joint-space vector or buffer of the wrong length.
    #[error("{what} has {got} entries but the robot has {expected}")]
    Dimension {
        /// Which vector or buffer (`"q"`, `"frames buffer"`, ...).
        what: &'static str,
        /// The length the robot needs.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The robot could not be written as TOML.
    #[error("cannot write robot as TOML: {0}")]
    Serialize(String),
}

impl DhError {
    /// The rule broken, for [`DhError::Invalid`].
    pub fn rule(&self) -> Option<&Rule> {
        match self {
            DhError::Invalid { rule, .. } => Some(rule),
            _ => None,
        }
    }

    /// The location, for [`DhError::Invalid`].
    pub fn location(&self) -> Option<&Location> {
        match self {
            DhError::Invalid { at, .. } => Some(at.as_ref()),
            _ => None,
        }
    }
}

/// Checks that a joint-space slice has the robot's length.
#[inline]
pub fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), DhError> {
    if expected == got { Ok(()) } else { Err(DhError::Dimension { what, expected, got }) }
}
