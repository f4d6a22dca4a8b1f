//! Interoperability: export a robot to URDF (ROS, Pinocchio, RViz) and MJCF (MuJoCo),
//! and import URDFs (a serial arm, or one chain of a tree) back as robots.
//!
//! ```
//! use rpr_dh::{Robot, from_urdf_str, to_mjcf, to_urdf};
//! let robot = Robot::report_arm();
//! let urdf = to_urdf(&robot);
//! assert!(urdf.contains(r#"<joint name="d2" type="prismatic">"#));
//! assert!(to_mjcf(&robot).contains(r#"<option gravity="0.0 -9.81 0.0"/>"#));
//!
//! // Importing the export gives the same robot back (the arm is in modified DH).
//! let again = from_urdf_str(&urdf, "rpr.urdf").unwrap();
//! assert_eq!(again.dof(), 3);
//! assert!((again.joint(1).dh().unwrap().a - 0.8).abs() < 1e-12);
//! ```
//!
//! [`import_urdf`] takes one chain of a URDF tree, locks the rest and says what it did;
//! see "Importing a URDF" below and `docs/interop.md`.
//!
//! ## How the chain maps to URDF links
//!
//! A joint given by an origin and an axis ([`crate::Geometry::Origin`]) is written as it
//! is: `<origin xyz rpy>` and `<axis>` with the robot file's numbers, and its URDF link
//! frame is the robot file's frame i (URDF's own convention).
//!
//! A DH joint's transform is `T(i-1, i)(q) = pre_i · Motion(q) · post_i`
//! ([`crate::Placement`]): `pre_i` brings frame i-1 to the joint's axis frame (whose z is
//! the joint axis), `Motion` turns about or slides along that z, and `post_i` reaches
//! DH frame i. A URDF joint moves its child link's frame about an axis fixed in that
//! frame, so the URDF link frame of a DH joint is the *moved axis frame*
//! `A_i = T(0, i-1) · pre_i · Motion(q_i)`:
//!
//! * joint i's `<origin>` is `post_{i-1} · pre_i` (`post_{i-1}` is the identity for the first
//!   joint and after an origin joint), its `<axis>` is z;
//! * link i's inertia, given in DH frame i = `A_i · post_i`, is written with its origin at
//!   `post_i · com` and its axes turned by `post_i`'s rotation.
//!
//! In modified DH `pre_i` is the whole row and `post_i` the identity, so the URDF link
//! frames are the DH frames. In standard DH `pre_i = RotZ(theta_i) TransZ(d_i)` and
//! `post_i = TransX(a_i) RotX(alpha_i)`: the URDF link frame is the row's middle frame,
//! after the motion along z and before the offset along x.
//!
//! The tool becomes a `fixed` joint `tool_joint` at `post_n · tool` (the robot file's
//! `xyz`/`rpy` when the last joint is an origin joint) to a massless link named `tool`
//! (in MJCF, a `<site name="tool">`). A base offset ([`crate::Robot::base`]) becomes a
//! root link `world` with a `fixed` joint `base_joint` to `base_link` (frame 0); none is
//! written when the base is the identity. In MJCF it is composed into the first body's
//! `pos` and `quat`.
//!
//! ## Importing a URDF
//!
//! ### Which chain
//!
//! A URDF is a tree of links joined by joints. rpr models serial chains, so the import
//! takes one path of the tree: from the root link to the *tip* link given to
//! [`import_urdf`] (`rpr import urdf --tip LINK`). Without a tip it takes the root-to-leaf
//! path with the most movable joints (revolute, continuous, prismatic, and for counting
//! also floating, planar and mimic joints). Leaves that tie on the same chain of movable
//! joints (a UR arm's `ee_link` and `tool0`, fixed to the last link) leave the chain
//! unique: its tip is then the deepest link common to those leaves (there, `wrist_3_link`).
//! Leaves that tie on different chains (a Panda's two fingers, a humanoid's hands) make the
//! choice ambiguous: [`ImportError::AmbiguousChain`] lists the candidate tips.
//!
//! ### What happens to the rest of the tree
//!
//! Following Pinocchio's `buildReducedModel`:
//!
//! * Every joint **off the chain** is locked at q = 0 (whatever its type, `mimic` or not),
//!   and the subtree behind it is a rigid body at that configuration: its links' masses,
//!   COMs and inertias are summed (parallel-axis theorem) into the chain link it hangs
//!   from. A Panda imported to `panda_hand` carries the hand and both fingers in link 7.
//! * **Fixed joints** on the chain merge their child link into the moving link before
//!   them (inertias combined the same way). Fixed joints between the root and the first
//!   movable joint form the **base** (`[base]`, or they fold into the first DH row); the
//!   links on them, the root link and everything hanging from those never move and are
//!   **dropped** (their names are in [`UrdfImport::dropped`]). The fixed joints after the
//!   last movable joint, up to the tip link, form the **tool**.
//! * The `<axis>` of a fixed, floating or planar joint is ignored, whatever it says
//!   (`0 0 0` is common). A movable joint on or off the chain needs a nonzero axis.
//! * `continuous` becomes `revolute` with no position limit. A `mimic`, `floating` or
//!   `planar` joint *on the chain* is an error naming it (rpr joints are independent, one
//!   degree of freedom each); choose another tip to lock it.
//!
//! ### Output form
//!
//! When the chain is a DH chain the robot is written in Craig's modified DH (below), so that
//! a DH robot file exported by [`crate::to_urdf`] imports to the same rows. Otherwise
//! (a first joint that no DH row reaches from the root link or from the base, or a
//! transform that the rows do not rebuild to 1e-12) every joint is an
//! `origin`/`axis` joint that keeps the URDF's own numbers: the joint's `<origin>` (composed
//! with the fixed joints merged before it, if any), its `<axis>` normalised, each link's
//! inertia in the URDF link frame (the `<inertial><origin rpy>` turns the tensor), the
//! fixed joints before the first movable joint as `[base]`, and the tool an `xyz`/`rpy`
//! offset to the tip link's frame.
//!
//! ### From URDF frames to DH rows
//!
//! URDF places each joint's frame `C_i` by an arbitrary `<origin>` in the parent link's
//! frame and moves it about (or along) an arbitrary `<axis>`. The import first turns each
//! moving link's frame by the constant rotation `R_a` that takes z onto the axis, so every
//! joint moves about z of its frame. That leaves, for joint i, the constant transform
//! `X_i` between consecutive z-axis frames (fixed joints folded in), which factors as
//!
//! ```text
//! X_i = Rz(theta'_i) Tz(d'_i) · Rx(alpha_i) Tx(a_i) · Rz(theta''_i) Tz(d''_i)
//! ```
//!
//! with `x` of the middle frame along the common normal of the two z axes (any normal
//! when they are parallel). The leading `Rz Tz` commutes with joint i-1's motion about z,
//! so it moves into the previous row: Craig's row i is
//! `(alpha_i, a_i, d''_i + d'_{i+1}, theta''_i + theta'_{i+1})` and DH frame i is
//! `C_i · R_a · Rz(theta'_{i+1}) Tz(d'_{i+1})`. The tool (the fixed joints after the last
//! moving one) factors the same way. The first row cannot borrow from a previous joint:
//! its transform from the root link, or else from the base (the fixed joints before it),
//! must already be a row `Rx(alpha) Tx(a) Rz(theta) Tz(d)`. When a transform already has
//! that pure form it is used as it is, so a modified-DH robot exported by
//! [`crate::to_urdf`] imports to the same rows.
//!
//! The rows must rebuild every URDF transform to 1e-12 (rounding), else the import uses
//! the `origin`/`axis` form; angles are returned in (-pi, pi].
//!
//! ### Cost
//!
//! Reading, choosing the chain and folding the tree are linear in the file's size (every
//! link and joint is visited a bounded number of times); the robot itself is limited to
//! [`crate::MAX_JOINTS`] joints.
//!
//! ## Gravity
//!
//! URDF has no gravity: ROS tools, Pinocchio and MuJoCo's URDF loader assume
//! (0, 0, -9.81) m/s^2 unless told otherwise. The report's arm moves in a vertical x-y
//! plane with gravity (0, -9.81, 0), so **consumers of the URDF must set gravity
//! themselves** (Pinocchio: `model.gravity.linear = g`). rpr writes the robot file's
//! gravity into a `<rpr gravity="..."/>` element, an extension that URDF readers ignore
//! and [`from_urdf_str`] reads back. The MJCF carries it in `<option gravity="..."/>`.
//!
//! ## Unbounded limits
//!
//! A revolute joint with both position limits infinite becomes a URDF `continuous`
//! joint. Any other infinite limit (a prismatic joint's travel, one side of a revolute
//! joint, an effort or velocity limit) is written as ±[`UNBOUNDED_LIMIT`] with an XML
//! comment saying so, because URDF requires finite numbers there; [`from_urdf_str`] reads
//! values of that size back as infinite. In MJCF a joint is `limited="true"` only when both
//! position limits are finite; MJCF has no joint velocity limit, and a finite effort limit
//! becomes `actuatorfrcrange`.

mod mjcf;
mod urdf;
mod urdf_import;
mod xml;

pub use mjcf::{MJCF_MIN_INERTIA, to_mjcf};
pub use urdf::to_urdf;
pub use urdf_import::{ImportError, UrdfImport, from_urdf_str, import_urdf};

use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::geometry::{Geometry, Offset, Tool, is_identity};
use crate::{JointKind, Robot};

/// How an infinite limit is written where URDF needs a finite number: `1e16`
/// (rad, m, rad/s, m/s, N m or N). On import, any magnitude at least this large is infinite.
pub const UNBOUNDED_LIMIT: f64 = 1e16;

/// One URDF link of the exported chain, derived from a joint's [`crate::Placement`] or origin.
#[derive(Debug, Clone)]
pub(crate) struct ChainLink {
    /// The joint's origin in the parent link's frame (see the module docs).
    pub origin: Isometry3<f64>,
    /// The same as `xyz`/`rpy`: the robot file's own numbers for an `origin` joint that
    /// follows an `origin` joint (or the base), else those of `origin`.
    pub offset: Offset,
    /// The joint's unit axis in the joint frame: z for DH joints.
    pub axis: Vector3<f64>,
    /// Frame i (where the link's inertia is given) in this link's frame: `post_i` for a DH
    /// joint, the identity for an `origin` joint.
    pub inertia_frame: Isometry3<f64>,
}

/// The exported chain: the URDF link frames, and the tool's pose in the last link frame.
#[derive(Debug, Clone)]
pub(crate) struct Chain {
    /// One per joint.
    pub links: Vec<ChainLink>,
    /// The tool in the last link's frame.
    pub tool: Isometry3<f64>,
    /// The same as `xyz`/`rpy` (the robot file's own numbers for an `xyz`/`rpy` tool after an
    /// `origin` joint).
    pub tool_offset: Offset,
}

/// A transform as `xyz`/`rpy`.
pub(crate) fn offset_of(t: &Isometry3<f64>) -> Offset {
    Offset::new(t.translation.vector, rpy(&t.rotation))
}

/// The URDF link frames of `robot` (see the module docs) and the tool's pose in the last link frame.
pub(crate) fn chain(robot: &Robot) -> Chain {
    // Frame i-1 in URDF link i-1's frame (the base frame is base_link's).
    let mut prev = Isometry3::identity();
    let mut links = Vec::with_capacity(robot.dof());
    for (j, p) in robot.joints().iter().zip(robot.placements()) {
        let link = match &j.geometry {
            Geometry::Dh(_) => {
                let origin = prev * p.pre;
                ChainLink { origin, offset: offset_of(&origin), axis: Vector3::z(), inertia_frame: p.post }
            }
            Geometry::Origin(o) => {
                let origin = prev * o.offset.transform();
                let offset = if is_identity(&prev) { o.offset } else { offset_of(&origin) };
                ChainLink { origin, offset, axis: o.axis.into_inner(), inertia_frame: Isometry3::identity() }
            }
        };
        prev = link.inertia_frame;
        links.push(link);
    }
    let tool = prev * robot.tool_transform();
    let tool_offset = match robot.tool() {
        Tool::Offset(o) if is_identity(&prev) => *o,
        _ => offset_of(&tool),
    };
    Chain { links, tool, tool_offset }
}

/// URDF roll, pitch, yaw of a rotation: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.
///
/// Pitch comes from `atan2`, not `asin`, and roll is taken from what is left once yaw and
/// pitch are undone, so that rebuilding the rotation is accurate to rounding even at
/// pitch = ±pi/2 (where roll and yaw are not unique).
pub(crate) fn rpy(rot: &UnitQuaternion<f64>) -> Vector3<f64> {
    let r = rot.to_rotation_matrix();
    let m = r.matrix();
    let h = m[(0, 0)].hypot(m[(1, 0)]);
    let pitch = (-m[(2, 0)]).atan2(h);
    let yaw = if h > 1e-12 { m[(1, 0)].atan2(m[(0, 0)]) } else { 0.0 };
    let undo = Rotation3::from_axis_angle(&Vector3::y_axis(), -pitch)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), -yaw)
        * r;
    let u = undo.matrix();
    let roll = u[(2, 1)].atan2(u[(2, 2)]);
    Vector3::new(roll, pitch, yaw)
}

/// The rotation of URDF roll, pitch, yaw: `Rz(yaw) · Ry(pitch) · Rx(roll)`.
#[cfg(test)]
pub(crate) fn from_rpy(rpy: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z)
}

/// A number as XML text: the shortest decimal that reads back to the same `f64`
/// (`-0.0` is written as `0.0`).
pub(crate) fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x:?}")
}

/// Three numbers separated by spaces.
pub(crate) fn vec3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// A limit for a field that URDF requires to be finite: ±[`UNBOUNDED_LIMIT`] for infinities.
pub(crate) fn finite_limit(x: f64) -> f64 {
    if x == f64::INFINITY {
        UNBOUNDED_LIMIT
    } else if x == f64::NEG_INFINITY {
        -UNBOUNDED_LIMIT
    } else {
        x
    }
}

/// The inverse of [`finite_limit`]: magnitudes of [`UNBOUNDED_LIMIT`] and more are infinite.
pub(crate) fn read_limit(x: f64) -> f64 {
    if x >= UNBOUNDED_LIMIT {
        f64::INFINITY
    } else if x <= -UNBOUNDED_LIMIT {
        f64::NEG_INFINITY
    } else {
        x
    }
}

/// The tensor `R I R^T`: an inertia given in axes turned by `R`, in the unturned axes.
/// Entries within rounding error of zero are made exactly zero ([`snap_rounding`], with the
/// largest entry of `I` as the scale).
pub(crate) fn rotate_inertia(rot: &UnitQuaternion<f64>, inertia: &Matrix3<f64>) -> Matrix3<f64> {
    let r = rot.to_rotation_matrix();
    let m = r.matrix() * inertia * r.matrix().transpose();
    snap_rounding((m + m.transpose()) * 0.5, inertia.amax())
}

/// The relative size of the rounding error a frame change leaves, `16 ε` (3.6e-15).
const ROUNDING: f64 = 16.0 * f64::EPSILON;

/// `v` with every entry of magnitude at most `16 ε · scale` set to exactly zero.
///
/// A frame change computed in floating point leaves residue of a few ε times the size of
/// what it moves where the exact result is zero: turning a 0.28 m centre of mass by a
/// quarter turn gives 5.6e-17 m across it (the UR5's URDF). Kept, such residue makes
/// structurally zero parameters nonzero, so `rpr derive` prints terms in them and its
/// generated code computes them. No physical quantity is known to 15 digits relative to the
/// rest of its vector or tensor, so nothing measurable is lost.
pub(crate) fn snap_rounding<const R: usize, const C: usize>(
    mut v: nalgebra::SMatrix<f64, R, C>,
    scale: f64,
) -> nalgebra::SMatrix<f64, R, C> {
    let tol = ROUNDING * scale;
    v.iter_mut().filter(|x| x.abs() <= tol).for_each(|x| *x = 0.0);
    v
}

/// A rotation taking z onto the unit vector `axis`.
pub(crate) fn z_onto(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    if (axis - Vector3::z()).norm() == 0.0 {
        return UnitQuaternion::identity();
    }
    UnitQuaternion::rotation_between(&Vector3::z(), axis)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
}

/// Radius of the viewer's capsules: 2 % of the chain's reach at q = 0, at least 1 cm.
pub(crate) fn capsule_radius(chain: &Chain) -> f64 {
    let reach: f64 = chain.links.iter().map(|l| l.origin.translation.vector.norm()).sum::<f64>()
        + chain.tool.translation.vector.norm();
    (0.02 * reach).max(0.01)
}

/// The names of the exported elements, each unique among its kind.
#[derive(Debug, Clone)]
pub(crate) struct Names {
    /// The URDF root link when the robot has a base offset (`world`).
    pub world: String,
    /// The fixed joint from `world` to the base link (`base_joint`).
    pub base_joint: String,
    /// The base link (`base_link`): frame 0.
    pub base: String,
    /// `<joint>_link` for each joint.
    pub links: Vec<String>,
    /// The tool link and MJCF site (`tool`).
    pub tool: String,
    /// The tool's fixed joint (`tool_joint`).
    pub tool_joint: String,
}

/// Unique names: links `world`, `base_link`, `<joint>_link` for each joint, `tool`; joints
/// `base_joint` and `tool_joint` besides the robot's. A name that clashes with an earlier
/// one gets `_` appended until it is unique. Hash sets keep this linear in the joint count.
pub(crate) fn names(robot: &Robot) -> Names {
    use std::collections::HashSet;
    let mut used: HashSet<String> = HashSet::with_capacity(robot.dof() + 3);
    let take = |want: String, used: &mut HashSet<String>| {
        let mut name = want;
        while used.contains(&name) {
            name.push('_');
        }
        used.insert(name.clone());
        name
    };
    let world = take("world".to_string(), &mut used);
    let base = take("base_link".to_string(), &mut used);
    let links = robot.joints().iter().map(|j| take(format!("{}_link", j.name), &mut used)).collect();
    let tool = take("tool".to_string(), &mut used);
    let mut joints: HashSet<String> = robot.joints().iter().map(|j| j.name.clone()).collect();
    let base_joint = take("base_joint".to_string(), &mut joints);
    let tool_joint = take("tool_joint".to_string(), &mut joints);
    Names { world, base_joint, base, links, tool, tool_joint }
}

/// Text that can sit inside an XML comment (`--` is not allowed there).
pub(crate) fn comment_safe(text: &str) -> String {
    let mut s = text.replace("--", "- -");
    if s.ends_with('-') {
        s.push(' ');
    }
    s
}

/// The joint-kind words of URDF and MJCF.
pub(crate) fn kind_words(kind: JointKind) -> (&'static str, &'static str) {
    match kind {
        JointKind::Revolute => ("revolute", "hinge"),
        JointKind::Prismatic => ("prismatic", "slide"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_rebuilds_the_rotation_even_at_gimbal_lock() {
        let cases = [
            (0.3, 0.2, -1.1),
            (0.3, std::f64::consts::FRAC_PI_2, -1.1),
            (0.3, -std::f64::consts::FRAC_PI_2, 2.0),
            (3.0, std::f64::consts::FRAC_PI_2 - 1e-7, 0.1),
            (-2.0, -0.4, 3.1),
        ];
        for (r, p, y) in cases {
            let q = UnitQuaternion::from_euler_angles(r, p, y);
            let back = from_rpy(&rpy(&q));
            let err = (q.to_rotation_matrix().matrix() - back.to_rotation_matrix().matrix()).abs().max();
            assert!(err < 1e-15, "{r} {p} {y}: {err}");
        }
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.1, -0.0, 1e-17, 1.0 / 3.0, 6.02e23, -2.5] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(num(-0.0), "0.0");
    }
}
