//! Singularity measures of a Jacobian: Yoshikawa's manipulability, the condition number,
//! and a singularity test with a documented tolerance.
//!
//! With `σ_1 ≥ … ≥ σ_k` the singular values of the m x n Jacobian J (k = min(m, n)):
//!
//! ```text
//! manipulability  w = sqrt(det(J Jᵀ)) = σ_1 σ_2 ··· σ_k        (Yoshikawa 1985; for n < m, sqrt(det(Jᵀ J)))
//! condition number κ = σ_1 / σ_k                              (∞ when σ_k = 0)
//! singular  ⇔  σ_k ≤ SINGULAR_TOLERANCE · σ_1                 (or J = 0)
//! ```
//!
//! The test is relative, so it does not depend on the length unit; with mixed rows (m and
//! rad) the singular values have mixed units and κ depends on them — compare κ only
//! between configurations of one arm. For the report's arm the planar Jacobian has
//! `det J = −d2`: it is singular exactly at d2 = 0.

use nalgebra::{DMatrix, Dim, Matrix, RawStorage};
use rpr_dh::Robot;

use crate::data::KinData;
use crate::error::KinError;

/// Relative tolerance of the singularity test: J is singular when its smallest singular
/// value is at most `SINGULAR_TOLERANCE` times its largest.
pub const SINGULAR_TOLERANCE: f64 = 1e-9;

/// The singularity measures of one Jacobian (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Singularity {
    /// Singular values, largest first (min(m, n) of them).
    pub singular_values: Vec<f64>,
    /// `sqrt(det(J Jᵀ))`, the product of the singular values.
    pub manipulability: f64,
    /// `σ_max / σ_min` (∞ when σ_min = 0).
    pub condition_number: f64,
    /// `det J` for a square J, else `None`.
    pub det: Option<f64>,
    /// True when `σ_min ≤ SINGULAR_TOLERANCE · σ_max`.
    pub singular: bool,
}

/// The singularity measures of any Jacobian (allocates: an SVD of a copy).
///
/// ```
/// use nalgebra::Matrix3;
/// let j = Matrix3::new(2.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.5);
/// let s = rpr_kin::singularity(&j);
/// assert!((s.manipulability - 3.0).abs() < 1e-12 && (s.condition_number - 6.0).abs() < 1e-12);
/// assert!(!s.singular);
/// ```
pub fn singularity<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(j: &Matrix<f64, R, C, S>) -> Singularity {
    let (m, n) = j.shape();
    let d = DMatrix::from_fn(m, n, |r, c| j[(r, c)]);
    let det = (m == n).then(|| d.clone().determinant());
    let mut sv: Vec<f64> =
        if m == 0 || n == 0 { Vec::new() } else { d.singular_values().iter().copied().collect() };
    sv.sort_by(|a, b| b.total_cmp(a));
    let (smax, smin) = (sv.first().copied().unwrap_or(0.0), sv.last().copied().unwrap_or(0.0));
    let manipulability = sv.iter().product();
    let condition_number = if smin > 0.0 { smax / smin } else { f64::INFINITY };
    let singular = smax == 0.0 || smin <= SINGULAR_TOLERANCE * smax;
    Singularity { singular_values: sv, manipulability, condition_number, det, singular }
}

/// Yoshikawa's manipulability `sqrt(det(J Jᵀ))` of any Jacobian.
pub fn manipulability<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(j: &Matrix<f64, R, C, S>) -> f64 {
    singularity(j).manipulability
}

/// The condition number `σ_max / σ_min` of any Jacobian (∞ when singular).
pub fn condition_number<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(j: &Matrix<f64, R, C, S>) -> f64 {
    singularity(j).condition_number
}

/// The singularity measures of the planar task Jacobian at `q` (planar arms).
///
/// ```
/// use rpr_kin::{KinData, planar_singularity};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let s = planar_singularity(&robot, &mut ws, &[0.4, 0.0, 1.0]).unwrap();
/// assert!(s.singular && s.det.unwrap().abs() < 1e-15); // det J = -d2 = 0
/// ```
pub fn planar_singularity(robot: &Robot, ws: &mut KinData, q: &[f64]) -> Result<Singularity, KinError> {
    Ok(singularity(crate::planar_jacobian(robot, ws, q)?))
}

/// The singularity measures of the geometric 6 x n Jacobian at `q` (any arm).
pub fn spatial_singularity(robot: &Robot, ws: &mut KinData, q: &[f64]) -> Result<Singularity, KinError> {
    Ok(singularity(crate::jacobian(robot, ws, q)?))
}
