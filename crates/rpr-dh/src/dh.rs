//! One Denavit–Hartenberg row to a rigid transform, in either convention.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Which Denavit–Hartenberg convention a table uses.
///
/// * [`Convention::Modified`] (Craig; also "proximal"): row i holds
///   (alpha_{i-1}, a_{i-1}, d_i, theta_i) and
///   `T(i-1, i) = RotX(alpha) · TransX(a) · RotZ(theta) · TransZ(d)`.
///   Joint i moves about (revolute) or along (prismatic) the z axis of frame i,
///   the frame *after* the row.
/// * [`Convention::Standard`] (Denavit–Hartenberg 1955, Paul, Spong; "distal"):
///   row i holds (theta_i, d_i, a_i, alpha_i) and
///   `T(i-1, i) = RotZ(theta) · TransZ(d) · TransX(a) · RotX(alpha)`.
///   Joint i moves about or along the z axis of frame i-1, the frame *before* the row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// Craig's modified (proximal) DH.
    Modified,
    /// Classic (distal) DH.
    Standard,
}

impl Convention {
    /// The name used in robot files: `"modified"` or `"standard"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Convention::Modified => "modified",
            Convention::Standard => "standard",
        }
    }
}

/// Whether a joint turns or slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// The joint variable (rad) is added to the row's `theta`.
    Revolute,
    /// The joint variable (m) is added to the row's `d`.
    Prismatic,
}

impl JointKind {
    /// The name used in robot files: `"revolute"` or `"prismatic"`.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// One row of a DH table: two angles (rad) and two lengths (m).
///
/// For a joint row, `theta` (revolute) or `d` (prismatic) is the constant
/// *offset* to which the joint variable is added.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DhRow {
    /// Twist about x, rad.
    pub alpha: f64,
    /// Length along x, m (may be negative).
    pub a: f64,
    /// Offset along z, m (may be negative).
    pub d: f64,
    /// Angle about z, rad.
    pub theta: f64,
}

impl DhRow {
    /// A row from its four parameters.
    pub const fn new(alpha: f64, a: f64, d: f64, theta: f64) -> Self {
        DhRow { alpha, a, d, theta }
    }

    /// The identity row (all zero).
    pub const IDENTITY: DhRow = DhRow::new(0.0, 0.0, 0.0, 0.0);

    /// The row's transform with no joint variable.
    ///
    /// ```
    /// use rpr_dh::{Convention, DhRow};
    /// let row = DhRow::new(0.0, 0.8, 0.0, 0.0);
    /// let t = row.transform(Convention::Modified);
    /// assert!((t.translation.vector.x - 0.8).abs() < 1e-15);
    /// ```
    pub fn transform(&self, convention: Convention) -> Isometry3<f64> {
        dh_transform(convention, self.alpha, self.a, self.d, self.theta)
    }

    /// The transform with the joint variable `q` added to `theta` (revolute)
    /// or to `d` (prismatic).
    pub fn joint_transform(&self, convention: Convention, kind: JointKind, q: f64) -> Isometry3<f64> {
        let (d, theta) = match kind {
            JointKind::Revolute => (self.d, self.theta + q),
            JointKind::Prismatic => (self.d + q, self.theta),
        };
        dh_transform(convention, self.alpha, self.a, d, theta)
    }

    /// True when every parameter is exactly zero.
    pub fn is_identity(&self) -> bool {
        *self == DhRow::IDENTITY
    }
}

/// The DH transform from its four parameters, in closed form (no matrix products).
///
/// Modified: `RotX(alpha) TransX(a) RotZ(theta) TransZ(d)`, whose homogeneous matrix is
///
/// ```text
/// [ ct     -st     0    a     ]
/// [ st ca   ct ca  -sa  -sa d ]
/// [ st sa   ct sa   ca   ca d ]
/// ```
///
/// Standard: `RotZ(theta) TransZ(d) TransX(a) RotX(alpha)`:
///
/// ```text
/// [ ct  -st ca   st sa   a ct ]
/// [ st   ct ca  -ct sa   a st ]
/// [ 0    sa      ca      d    ]
/// ```
#[inline]
pub fn dh_transform(convention: Convention, alpha: f64, a: f64, d: f64, theta: f64) -> Isometry3<f64> {
    match convention {
        Convention::Modified => {
            // RotX(alpha) * RotZ(theta) as a quaternion product; translation
            // RotX(alpha) (a, 0, d) = (a, -sa d, ca d).
            let (sa, ca) = alpha.sin_cos();
            let rot = rot_x_then_z(alpha, theta);
            Isometry3::from_parts(Translation3::new(a, -sa * d, ca * d), rot)
        }
        Convention::Standard => {
            // RotZ(theta) * RotX(alpha); translation (a ct, a st, d).
            let (st, ct) = theta.sin_cos();
            let rot = rot_z_then_x(theta, alpha);
            Isometry3::from_parts(Translation3::new(a * ct, a * st, d), rot)
        }
    }
}

/// `RotX(alpha) * RotZ(theta)` as a unit quaternion.
#[inline]
fn rot_x_then_z(alpha: f64, theta: f64) -> UnitQuaternion<f64> {
    let (sx, cx) = (0.5 * alpha).sin_cos();
    let (sz, cz) = (0.5 * theta).sin_cos();
    // (cx + sx i)(cz + sz k) = cx cz + sx cz i - sx sz j + cx sz k
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(cx * cz, sx * cz, -sx * sz, cx * sz))
}

/// `RotZ(theta) * RotX(alpha)` as a unit quaternion.
#[inline]
fn rot_z_then_x(theta: f64, alpha: f64) -> UnitQuaternion<f64> {
    let (sx, cx) = (0.5 * alpha).sin_cos();
    let (sz, cz) = (0.5 * theta).sin_cos();
    // (cz + sz k)(cx + sx i) = cz cx + cz sx i + sz sx j + sz cx k
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(cz * cx, cz * sx, sz * sx, sz * cx))
}

/// A pure rotation about z by `q` (revolute) or translation along z by `q`
/// (prismatic): the motion a joint adds to its axis frame.
#[inline]
pub fn joint_motion(kind: JointKind, q: f64) -> Isometry3<f64> {
    match kind {
        JointKind::Revolute => {
            let (s, c) = (0.5 * q).sin_cos();
            Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(c, 0.0, 0.0, s)),
            )
        }
        JointKind::Prismatic => {
            Isometry3::from_parts(Translation3::from(Vector3::new(0.0, 0.0, q)), UnitQuaternion::identity())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Rotation3};

    fn by_products(convention: Convention, alpha: f64, a: f64, d: f64, theta: f64) -> Matrix4<f64> {
        let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), alpha).to_homogeneous();
        let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), theta).to_homogeneous();
        let tx = Translation3::new(a, 0.0, 0.0).to_homogeneous();
        let tz = Translation3::new(0.0, 0.0, d).to_homogeneous();
        match convention {
            Convention::Modified => rx * tx * rz * tz,
            Convention::Standard => rz * tz * tx * rx,
        }
    }

    #[test]
    fn closed_form_equals_elementary_products() {
        let vals = [-2.9, -1.0, -0.3, 0.0, 0.4, 1.3, 3.1];
        for conv in [Convention::Modified, Convention::Standard] {
            for &alpha in &vals {
                for &theta in &vals {
                    let (a, d) = (alpha * 0.7 - 0.2, theta * -0.4 + 0.1);
                    let got = dh_transform(conv, alpha, a, d, theta).to_homogeneous();
                    let want = by_products(conv, alpha, a, d, theta);
                    assert!((got - want).abs().max() < 1e-14, "{conv:?} {alpha} {theta}");
                }
            }
        }
    }

    #[test]
    fn joint_variable_goes_to_theta_or_d() {
        let row = DhRow::new(0.3, 0.5, 0.2, 0.1);
        for conv in [Convention::Modified, Convention::Standard] {
            let r = row.joint_transform(conv, JointKind::Revolute, 0.7);
            let want = dh_transform(conv, 0.3, 0.5, 0.2, 0.8);
            assert!((r.to_homogeneous() - want.to_homogeneous()).abs().max() < 1e-15);
            let p = row.joint_transform(conv, JointKind::Prismatic, 0.7);
            let want = dh_transform(conv, 0.3, 0.5, 0.9, 0.1);
            assert!((p.to_homogeneous() - want.to_homogeneous()).abs().max() < 1e-15);
        }
    }
}
