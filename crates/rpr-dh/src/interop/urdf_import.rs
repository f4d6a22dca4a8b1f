//! Import of URDF trees: the chain from the root link to a tip link, as an rpr robot.
//! What it does is documented in the [module docs](crate::interop) ("Importing a URDF").

// The error carries the file, line, element, attribute, value and reason as values; an
// import fails at most once, so the size of the `Err` does not matter.
#![allow(clippy::result_large_err)]

use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Translation3, Unit, UnitQuaternion, Vector3};

use super::xml::{self, Element};
use super::{read_limit, rpy, z_onto};
use crate::geometry::{Geometry, Offset, Origin, Tool, is_identity};
use crate::robot::{Parts, Spans};
use crate::{Convention, DhError, DhRow, Friction, Joint, JointKind, Limits, Link, Robot, dh_transform};

/// At most this many candidate tips are named in [`ImportError::AmbiguousChain`]'s message.
const SHOWN_CANDIDATES: usize = 20;

/// Everything that can stop a URDF import. Each message names the file, the line and the
/// joint or link at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ImportError {
    /// The text is not well-formed XML.
    #[error("{file}:{line}:{column}: not well-formed XML: {message}")]
    Xml {
        /// The file name given to the import.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the XML reader said.
        message: String,
    },
    /// The root element is not `<robot>`.
    #[error("{file}: the root element is <{found}>; a URDF's is <robot>")]
    NotUrdf {
        /// The file name.
        file: String,
        /// The root element's name.
        found: String,
    },
    /// A required element or attribute is missing.
    #[error("{file}:{line}: {element}: {what} is missing")]
    Missing {
        /// The file name.
        file: String,
        /// 1-based line of the element.
        line: usize,
        /// The element, e.g. `joint "d2"`.
        element: String,
        /// What is missing, e.g. `<parent link=...>`.
        what: String,
    },
    /// An attribute whose value is not what URDF allows there.
    #[error("{file}:{line}: {element}: {attribute}=\"{value}\" {reason}")]
    BadValue {
        /// The file name.
        file: String,
        /// 1-based line of the element.
        line: usize,
        /// The element, e.g. `joint "d2"`.
        element: String,
        /// The attribute, e.g. `<origin xyz>`.
        attribute: String,
        /// The value as written.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// Two links or two joints with one name.
    #[error("{file}:{line}: {what} {name:?} is defined twice")]
    Duplicate {
        /// The file name.
        file: String,
        /// 1-based line of the second definition.
        line: usize,
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A joint names a link that does not exist.
    #[error("{file}:{line}: joint {joint:?}: its {role} link {link:?} is not defined")]
    UnknownLink {
        /// The file name.
        file: String,
        /// 1-based line of the joint.
        line: usize,
        /// The joint.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// The links do not form one tree with a single root.
    #[error("{file}: {reason}")]
    NotATree {
        /// The file name.
        file: String,
        /// What is wrong (several roots, a link with two parents, a cycle).
        reason: String,
    },
    /// No tip was given and several root-to-leaf chains tie for the most movable joints.
    #[error(
        "{file}: the URDF has several chains with {movable} movable joints; choose one with --tip: {}",
        shown(candidates)
    )]
    AmbiguousChain {
        /// The file name.
        file: String,
        /// The movable joints of each candidate chain.
        movable: usize,
        /// The leaf links that end a candidate chain, in document order.
        candidates: Vec<String>,
    },
    /// The tip asked for is not a link of the URDF.
    #[error("{file}: the tip link {tip:?} is not defined (--tip names a <link>)")]
    UnknownTip {
        /// The file name.
        file: String,
        /// The tip asked for.
        tip: String,
    },
    /// A joint type rpr has no model for on the chain (`floating`, `planar`), or a type
    /// URDF does not define (anywhere in the file).
    #[error(
        "{file}:{line}: joint {joint:?} is of type {kind:?}; rpr supports revolute, continuous, prismatic and fixed joints"
    )]
    UnsupportedJoint {
        /// The file name.
        file: String,
        /// 1-based line of the joint.
        line: usize,
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A joint on the chain that mimics another: rpr joints are independent.
    #[error(
        "{file}:{line}: joint {joint:?} mimics joint {leader:?}; rpr has no coupled joints (choose a tip whose chain does not pass through it, and it is locked)"
    )]
    Mimic {
        /// The file name.
        file: String,
        /// 1-based line of the joint.
        line: usize,
        /// The joint.
        joint: String,
        /// The joint it follows.
        leader: String,
    },
    /// A URDF with no revolute, continuous or prismatic joint.
    #[error("{file}: the URDF has no revolute, continuous or prismatic joint; rpr needs at least one")]
    NoMovingJoint {
        /// The file name.
        file: String,
    },
    /// The chain to the tip asked for has no movable joint.
    #[error(
        "{file}: the chain from the root link {root:?} to the tip link {tip:?} has no revolute, continuous or prismatic joint; rpr needs at least one"
    )]
    NoMovingJointToTip {
        /// The file name.
        file: String,
        /// The root link.
        root: String,
        /// The tip asked for.
        tip: String,
    },
    /// The imported values break a rule of rpr's robot description (a negative mass, a
    /// lower limit above the upper, an invalid inertia, more than [`crate::MAX_JOINTS`]
    /// joints, ...). The rule's location names the file, the URDF line of the joint or link
    /// and the rpr joint.
    #[error("{source}")]
    Robot {
        /// The file name.
        file: String,
        /// The rule broken.
        #[source]
        source: DhError,
    },
}

/// `a, b, c` (at most [`SHOWN_CANDIDATES`], then how many more).
fn shown(names: &[String]) -> String {
    let mut s = names.iter().take(SHOWN_CANDIDATES).map(String::as_str).collect::<Vec<_>>().join(", ");
    if names.len() > SHOWN_CANDIDATES {
        s += &format!(" and {} more", names.len() - SHOWN_CANDIDATES);
    }
    s
}

/// Below this a sine or length counts as zero when looking for DH parameters (rad, m).
const TOL: f64 = 1e-9;

/// How closely the DH rows must rebuild the URDF's transforms (rotation entries; translation
/// relative to 1 m + its length) for the DH form to be used: rounding only. A looser fit
/// (nearly parallel axes, angles such as 3.14159 next to exact ones) would change the
/// kinematics, and the `origin`/`axis` form is exact.
const FIT: f64 = 1e-12;

/// The elements and attributes the import reads; the rest of a URDF (visuals, collisions,
/// materials, transmissions, Gazebo tags, ...) is checked as XML and dropped. Like urdfdom,
/// the import reads the first `<origin>`, `<axis>`, ... of an element.
const URDF_KEEP: xml::Keep<'static> = xml::Keep {
    many_at_root: &["link", "joint"],
    first: &[
        "rpr", "inertial", "origin", "mass", "inertia", "parent", "child", "axis", "limit", "dynamics",
        "mimic",
    ],
    attrs: &[
        "name", "type", "link", "joint", "xyz", "rpy", "value", "ixx", "ixy", "ixz", "iyy", "iyz", "izz",
        "lower", "upper", "effort", "velocity", "gravity", "damping", "friction",
    ],
};

/// The gravity URDF consumers assume when a file carries none, m/s^2.
const URDF_GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// A robot imported from a URDF, with what the import did to the tree.
#[derive(Debug, Clone)]
pub struct UrdfImport {
    /// The robot: the chain from [`UrdfImport::root`] to [`UrdfImport::tip`].
    pub robot: Robot,
    /// The root link (the world end of the chain).
    pub root: String,
    /// The tip link: the tool frame is this link's frame.
    pub tip: String,
    /// The movable joints off the chain, in document order: locked at q = 0, their subtrees
    /// folded into the chain link they hang from (or dropped with the root).
    pub locked: Vec<String>,
    /// The links with mass that never move (the root, links fixed to it and what hangs from
    /// those), in document order: their mass is not in the robot.
    pub dropped: Vec<String>,
    /// True when the joints are modified-DH rows; false when they are `origin`/`axis`
    /// joints with the URDF's own numbers (see the module docs).
    pub dh: bool,
}

/// A URDF as a robot: the chain with the most movable joints (see [`import_urdf`], which
/// also takes a tip link and reports what was locked and dropped).
///
/// The chain runs from the root link through `revolute`, `continuous` and `prismatic`
/// joints (each becomes an rpr joint of the same name); `fixed` joints are folded in, the
/// fixed joints before the first moving joint become the base and those after the last one
/// the tool. Joints off the chain are locked at 0 and their subtrees' mass and inertia
/// added to the chain link they hang from. Joint limits carry over (`continuous` and
/// magnitudes >= [`super::UNBOUNDED_LIMIT`] are unbounded). Gravity is read from rpr's
/// `<rpr gravity="..."/>` extension, else it is URDF's implied (0, 0, -9.81) m/s^2.
/// `file_name` is used in error messages, and as the robot's name when `<robot name>` is
/// empty. The joints are modified-DH rows when the chain is a DH chain, else `origin`/`axis`
/// joints with the URDF's numbers (see the module documentation).
///
/// ```
/// let urdf = r#"<robot name="two links">
///   <link name="base"/> <link name="l1"/> <link name="l2"/>
///   <joint name="shoulder" type="revolute">
///     <parent link="base"/> <child link="l1"/> <axis xyz="0 0 1"/>
///     <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
///   </joint>
///   <joint name="elbow" type="continuous">
///     <parent link="l1"/> <child link="l2"/> <origin xyz="0.5 0 0"/> <axis xyz="0 0 1"/>
///   </joint>
/// </robot>"#;
/// let robot = rpr_dh::from_urdf_str(urdf, "two.urdf").unwrap();
/// assert_eq!(robot.dof(), 2);
/// assert_eq!(robot.joint(1).dh().unwrap().a, 0.5);
/// assert!(robot.joint(1).limits.upper.is_infinite());
///
/// let err = rpr_dh::from_urdf_str(&urdf.replace("continuous", "planar"), "two.urdf").unwrap_err();
/// assert!(err.to_string().contains("joint \"elbow\" is of type \"planar\""), "{err}");
/// ```
pub fn from_urdf_str(text: &str, file_name: &str) -> Result<Robot, ImportError> {
    import_urdf(text, file_name, None).map(|i| i.robot)
}

/// A URDF tree's chain from the root link to `tip` (a link name) as a robot, with the
/// joints that were locked and the links that were dropped. With `tip = None` the chain
/// is the one with the most movable joints, and a tie between different chains is
/// [`ImportError::AmbiguousChain`] (see the module docs).
///
/// ```
/// // A trunk with two arms: the chains tie, so a tip must be chosen.
/// let urdf = r#"<robot name="two arms">
///   <link name="trunk"/> <link name="left"/> <link name="right"/>
///   <link name="right_hand"><inertial><mass value="2"/><origin xyz="0.1 0 0"/></inertial></link>
///   <joint name="l" type="revolute"><parent link="trunk"/><child link="left"/>
///     <origin xyz="0 0.2 0"/><axis xyz="0 0 1"/></joint>
///   <joint name="r" type="revolute"><parent link="trunk"/><child link="right"/>
///     <origin xyz="0 -0.2 0"/><axis xyz="0 0 1"/></joint>
///   <joint name="grip" type="fixed"><parent link="right"/><child link="right_hand"/>
///     <axis xyz="0 0 0"/></joint>
/// </robot>"#;
/// let err = rpr_dh::import_urdf(urdf, "arms.urdf", None).unwrap_err();
/// assert!(err.to_string().ends_with("choose one with --tip: left, right_hand"), "{err}");
///
/// let right = rpr_dh::import_urdf(urdf, "arms.urdf", Some("right_hand")).unwrap();
/// assert_eq!(right.robot.dof(), 1);
/// assert_eq!(right.locked, ["l"]);
/// assert_eq!(right.robot.joint(0).link.mass, 2.0); // the hand, merged through the fixed joint
/// ```
pub fn import_urdf(text: &str, file_name: &str, tip: Option<&str>) -> Result<UrdfImport, ImportError> {
    let file = file_name.to_string();
    let root = xml::parse(text, Some(&URDF_KEEP)).map_err(|e| ImportError::Xml {
        file: file.clone(),
        line: e.line,
        column: e.column,
        message: e.message,
    })?;
    if root.name != "robot" {
        return Err(ImportError::NotUrdf { file, found: root.name });
    }
    let cx = Ctx { file: &file };
    let tree = cx.tree(&root)?;
    let tip = cx.tip(&tree, tip)?;
    let chain = cx.walk(&tree, tip)?;
    cx.robot(&root, &tree, chain)
}

/// A URDF joint type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
    Floating,
    Planar,
}

impl Kind {
    fn parse(s: &str) -> Option<Kind> {
        Some(match s {
            "fixed" => Kind::Fixed,
            "revolute" => Kind::Revolute,
            "continuous" => Kind::Continuous,
            "prismatic" => Kind::Prismatic,
            "floating" => Kind::Floating,
            "planar" => Kind::Planar,
            _ => return None,
        })
    }

    /// Anything but `fixed` (for choosing the longest chain).
    fn movable(self) -> bool {
        self != Kind::Fixed
    }

    /// Revolute, continuous or prismatic: one degree of freedom along an axis.
    fn has_axis(self) -> bool {
        matches!(self, Kind::Revolute | Kind::Continuous | Kind::Prismatic)
    }
}

/// One link of the URDF.
struct UrdfLink<'a> {
    name: &'a str,
    el: &'a Element,
}

/// One joint of the URDF, read.
struct UrdfJoint<'a> {
    name: &'a str,
    kind: Kind,
    kind_text: &'a str,
    parent: usize,
    child: usize,
    /// `<origin>` as written.
    offset: Offset,
    /// `<origin>` as a transform.
    origin: Isometry3<f64>,
    /// The unit axis (x, URDF's default, for joints without one; unused for fixed joints).
    axis: Vector3<f64>,
    el: &'a Element,
}

/// The URDF's links and joints as a tree.
struct Tree<'a> {
    links: Vec<UrdfLink<'a>>,
    by_name: HashMap<&'a str, usize>,
    joints: Vec<UrdfJoint<'a>>,
    /// Per link: the joint whose child it is (`None` for the root).
    parent_joint: Vec<Option<usize>>,
    /// Per link: its child joints, in document order.
    children: Vec<Vec<usize>>,
    root: usize,
    /// Every link, parents before children (breadth first from the root).
    order: Vec<usize>,
}

/// A moving joint of the chain, after fixed joints were folded in.
struct Moving {
    /// Index into [`Tree::joints`].
    joint: usize,
    /// From the previous moving link's frame (or the root's) to this joint's frame at q = 0.
    x: Isometry3<f64>,
    /// The joint's origin for an `origin`/`axis` joint: its own `<origin>` when no fixed
    /// joint comes between it and the previous moving joint (the first joint: relative to
    /// the base), else the composition.
    offset: Offset,
    /// The link's inertia with everything fixed or locked to it, in the URDF child link's frame.
    link: Link,
}

/// The chain, read.
struct Chain {
    /// From the root link to the first moving joint's parent link (the fixed joints there).
    base: Isometry3<f64>,
    /// The same, as written when it is one fixed joint.
    base_offset: Offset,
    moving: Vec<Moving>,
    /// From the last moving link's frame to the tip link.
    tool: Isometry3<f64>,
    /// The same, as written when it is one fixed joint.
    tool_offset: Offset,
    root: String,
    tip: String,
    locked: Vec<String>,
    dropped: Vec<String>,
}

/// The walk down the chain so far (see `Ctx::walk`).
struct Walk {
    moving: Vec<Moving>,
    /// Movable joints off the chain (locked at 0).
    locked: Vec<usize>,
    /// Links with mass before the first moving joint (dropped).
    dropped: Vec<usize>,
    /// From the current body's frame (the root's, before the first moving joint) to the
    /// current chain link, and how it was composed.
    acc: Isometry3<f64>,
    composed: Composed,
    /// The base: from the root link to the first moving joint's parent, and as written.
    base: (Isometry3<f64>, Offset),
}

/// Fixed transforms composed along the chain, tracked so that a single fixed joint keeps
/// the numbers it was written with.
#[derive(Clone, Copy)]
enum Composed {
    None,
    One(Offset),
    Many,
}

impl Composed {
    fn then(self, o: Offset) -> Composed {
        match self {
            Composed::None => Composed::One(o),
            _ => Composed::Many,
        }
    }

    /// The offset of `t`, the transform this composition stands for.
    fn offset(self, t: &Isometry3<f64>) -> Offset {
        match self {
            Composed::None => Offset::IDENTITY,
            Composed::One(o) => o,
            Composed::Many => offset_of(t),
        }
    }
}

/// A transform as URDF writes one: xyz and roll, pitch, yaw.
fn offset_of(t: &Isometry3<f64>) -> Offset {
    Offset::new(t.translation.vector, rpy(&t.rotation))
}

struct Ctx<'f> {
    file: &'f str,
}

/// The chain as modified-DH rows: the base, each joint's row with its link in the DH frame,
/// and the tool row.
struct DhForm {
    base: Offset,
    rows: Vec<(DhRow, Link)>,
    tool: DhRow,
}

/// Adds link `l`'s inertia `body`, at `frame` in the current moving body's frame, to that
/// body; before the first moving joint it never moves, and a link with mass is dropped.
fn add_body(moving: &mut [Moving], dropped: &mut Vec<usize>, l: usize, body: Link, frame: &Isometry3<f64>) {
    match moving.last_mut() {
        Some(m) => m.link = merge(&m.link, &if is_identity(frame) { body } else { moved(&body, frame) }),
        None if body.mass > 0.0 || body.inertia != Matrix3::zeros() => dropped.push(l),
        None => {}
    }
}

/// `T = Rz(lead_theta) Tz(lead_d) · Rx(alpha) Tx(a) · Rz(theta) Tz(d)`.
#[derive(Debug, Clone, Copy)]
struct Split {
    lead_theta: f64,
    lead_d: f64,
    row: DhRow,
}

/// The largest difference between two transforms' matrices, translation relative to `scale`.
fn mismatch(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let scale = 1.0 + a.translation.vector.norm();
    let dr =
        (a.rotation.to_rotation_matrix().matrix() - b.rotation.to_rotation_matrix().matrix()).abs().max();
    let dp = (a.translation.vector - b.translation.vector).norm() / scale;
    dr.max(dp)
}

/// `x` as one modified-DH row `Rx(alpha) Tx(a) Rz(theta) Tz(d)`, if it has that form.
fn pure_row(x: &Isometry3<f64>) -> Option<DhRow> {
    let r = x.rotation.to_rotation_matrix();
    let m = r.matrix();
    if m[(0, 2)].abs() > TOL {
        return None;
    }
    let alpha = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let theta = (-m[(0, 1)]).atan2(m[(0, 0)]);
    let p = x.translation.vector;
    let (sa, ca) = alpha.sin_cos();
    let row = DhRow::new(alpha, p.x, -sa * p.y + ca * p.z, theta);
    (mismatch(x, &row.transform(Convention::Modified)) <= FIT).then_some(row)
}

/// Factors any transform between two z-axis frames as
/// `Rz(lead_theta) Tz(lead_d) · Rx(alpha) Tx(a) · Rz(theta) Tz(d)` (see the module docs);
/// the pure row form is preferred when it fits.
fn split(x: &Isometry3<f64>) -> Option<Split> {
    if let Some(row) = pure_row(x) {
        return Some(Split { lead_theta: 0.0, lead_d: 0.0, row });
    }
    let w = x.rotation * Vector3::z();
    let p = x.translation.vector;
    // z × w = (-w.y, w.x, 0): the common normal's direction.
    let c = Vector3::new(-w.y, w.x, 0.0);
    let s = c.norm();
    let (lead_theta, lead_d, alpha, a) = if s > TOL {
        let n = c / s;
        // Closest points of the lines t1 z and p + t2 w: t1 = (p.z - b (w.p)) / (1 - b^2), b = w.z.
        let b = w.z;
        let t1 = (p.z - b * w.dot(&p)) / (s * s);
        (n.y.atan2(n.x), t1, s.atan2(w.z), p.dot(&n))
    } else {
        let alpha = if w.z > 0.0 { 0.0 } else { PI };
        let perp = Vector3::new(p.x, p.y, 0.0);
        let len = perp.norm();
        if len > TOL { (p.y.atan2(p.x), 0.0, alpha, len) } else { (0.0, 0.0, alpha, 0.0) }
    };
    let prefix = dh_transform(Convention::Standard, alpha, a, lead_d, lead_theta);
    let rest = prefix.inverse() * x;
    let m = rest.rotation.to_rotation_matrix();
    let theta = m.matrix()[(1, 0)].atan2(m.matrix()[(0, 0)]);
    let d = rest.translation.vector.z;
    let rebuilt = prefix * dh_transform(Convention::Modified, 0.0, 0.0, d, theta);
    (mismatch(x, &rebuilt) <= FIT).then_some(Split {
        lead_theta,
        lead_d,
        row: DhRow::new(alpha, a, d, theta),
    })
}

/// An angle in (-pi, pi] (and -0.0 as 0.0), snapped onto a multiple of pi/2 when within
/// 1e-15 rad of it (the rounding of rpy -> rotation -> atan2), so that quarter twists are exact.
fn wrap(a: f64) -> f64 {
    let a = a + 0.0;
    let a = if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    };
    let k = (a / FRAC_PI_2).round();
    if (a - k * FRAC_PI_2).abs() <= 1e-15 { if k == -2.0 { PI } else { k * FRAC_PI_2 + 0.0 } } else { a }
}

/// Two links' inertia in one frame, as one body's (parallel-axis theorem).
fn merge(a: &Link, b: &Link) -> Link {
    let empty = |l: &Link| l.mass == 0.0 && l.inertia == Matrix3::zeros();
    if empty(b) {
        return *a;
    }
    if empty(a) {
        return *b;
    }
    let m = a.mass + b.mass;
    let com = if m > 0.0 { (a.com * a.mass + b.com * b.mass) / m } else { a.com };
    let shift = |l: &Link| {
        let r = l.com - com;
        l.inertia + (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * l.mass
    };
    Link { mass: m, com, inertia: shift(a) + shift(b) }
}

/// A link given in frame B, expressed in frame A, where `frame` is B's pose in A. The
/// rounding residue of the change is cleared ([`super::snap_rounding`]: for the centre of
/// mass `R c + t`, the scale is `|c| + |t|`).
fn moved(link: &Link, frame: &Isometry3<f64>) -> Link {
    let com = (frame * Point3::from(link.com)).coords;
    let scale = link.com.norm() + frame.translation.vector.norm();
    Link {
        mass: link.mass,
        com: super::snap_rounding(com, scale),
        inertia: super::rotate_inertia(&frame.rotation, &link.inertia),
    }
}

impl Ctx<'_> {
    fn missing(&self, el: &Element, element: String, what: &str) -> ImportError {
        ImportError::Missing { file: self.file.to_string(), line: el.line, element, what: what.to_string() }
    }

    fn bad(&self, el: &Element, element: &str, attribute: String, value: &str, reason: &str) -> ImportError {
        ImportError::BadValue {
            file: self.file.to_string(),
            line: el.line,
            element: element.to_string(),
            attribute,
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    fn not_a_tree(&self, reason: String) -> ImportError {
        ImportError::NotATree { file: self.file.to_string(), reason }
    }

    /// `N` finite numbers from attribute `attr` of `el`, `None` when it is absent (`who`
    /// names the owner in errors).
    fn numbers<const N: usize>(
        &self,
        el: &Element,
        attr: &str,
        who: &str,
    ) -> Result<Option<[f64; N]>, ImportError> {
        let Some(text) = el.attr(attr) else { return Ok(None) };
        let what = format!("<{} {attr}>", el.name);
        let mut out = [0.0; N];
        let mut count = 0;
        for p in text.split_whitespace() {
            if count < N {
                out[count] = match p.parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    Ok(_) => {
                        return Err(self.bad(el, who, what, text, "is not finite; every number must be"));
                    }
                    Err(_) => return Err(self.bad(el, who, what, text, "is not a number")),
                };
            }
            count += 1;
        }
        if count != N {
            return Err(self.bad(el, who, what, text, &format!("has {count} numbers; it needs {N}")));
        }
        Ok(Some(out))
    }

    fn number(&self, el: &Element, attr: &str, who: &str) -> Result<Option<f64>, ImportError> {
        Ok(self.numbers::<1>(el, attr, who)?.map(|[v]| v))
    }

    /// A `<limit>` value that may be written as ±UNBOUNDED_LIMIT (read back as infinite).
    fn limit_value(&self, el: &Element, attr: &str, who: &str) -> Result<Option<f64>, ImportError> {
        Ok(self.number(el, attr, who)?.map(read_limit))
    }

    /// `<origin xyz rpy>` of `el` as written (zero when absent).
    fn origin(&self, el: &Element, who: &str) -> Result<Offset, ImportError> {
        let Some(o) = el.child("origin") else { return Ok(Offset::IDENTITY) };
        let xyz = self.numbers::<3>(o, "xyz", who)?.unwrap_or([0.0; 3]);
        let rpy = self.numbers::<3>(o, "rpy", who)?.unwrap_or([0.0; 3]);
        Ok(Offset::new(Vector3::from(xyz), Vector3::from(rpy)))
    }

    /// A link's `<inertial>` in the link's frame (massless when absent). A negative mass is
    /// an error; so is a tensor that is not positive semi-definite when `kept` (the link
    /// goes into the robot, where a sum with other links could hide it; links that are
    /// dropped with the root are not checked: TIAGo's antennas have such tensors).
    fn inertial(&self, link: &UrdfLink<'_>, kept: bool) -> Result<Link, ImportError> {
        let who = format!("link {:?}", link.name);
        let Some(el) = link.el.child("inertial") else { return Ok(Link::MASSLESS) };
        let frame = self.origin(el, &who)?;
        let mass = match el.child("mass") {
            Some(m) => {
                let v = self
                    .number(m, "value", &who)?
                    .ok_or_else(|| self.missing(m, who.clone(), "<mass value>"))?;
                if v < 0.0 {
                    // Checked here: merged into another link, it could hide behind its mass.
                    let text = m.attr("value").unwrap_or("");
                    return Err(self.bad(
                        m,
                        &who,
                        "<mass value>".into(),
                        text,
                        "is negative; a mass must be >= 0 kg",
                    ));
                }
                v
            }
            None => 0.0,
        };
        let inertia = match el.child("inertia") {
            Some(i) => {
                let mut v = [0.0; 6];
                for (o, k) in v.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
                    *o = self.number(i, k, &who)?.unwrap_or(0.0);
                }
                let t = Matrix3::new(v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]);
                let tol = 1e-9 * t.abs().max();
                if kept && SymmetricEigen::new(t).eigenvalues.iter().any(|&e| e < -tol) {
                    let text = format!(
                        "ixx={} ixy={} ixz={} iyy={} iyz={} izz={}",
                        v[0], v[1], v[2], v[3], v[4], v[5]
                    );
                    return Err(self.bad(
                        i,
                        &who,
                        "<inertia>".into(),
                        &text,
                        "has a negative principal moment; an inertia tensor must be positive semi-definite",
                    ));
                }
                t
            }
            None => Matrix3::zeros(),
        };
        let body = Link { mass, com: Vector3::zeros(), inertia };
        Ok(if frame.is_identity() { body } else { moved(&body, &frame.transform()) })
    }

    /// Reads the links and joints and checks that they form one tree.
    fn tree<'a>(&self, root: &'a Element) -> Result<Tree<'a>, ImportError> {
        let (links, by_name) = self.links(root)?;
        let mut joints: Vec<UrdfJoint<'a>> = Vec::new();
        let mut joint_names: HashMap<&'a str, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for el in root.children_named("joint") {
            let name = el.attr("name").ok_or_else(|| self.missing(el, "a <joint>".into(), "its name"))?;
            if joint_names.insert(name, joints.len()).is_some() {
                let (file, line) = (self.file.to_string(), el.line);
                return Err(ImportError::Duplicate { file, line, what: "joint", name: name.into() });
            }
            let joint = self.joint(el, name, &by_name)?;
            let index = joints.len();
            if let Some(first) = parent_joint[joint.child] {
                return Err(self.not_a_tree(format!(
                    "link {:?} is the child of joints {:?}; a link may have one parent joint",
                    links[joint.child].name,
                    [joints[first].name, joint.name]
                )));
            }
            parent_joint[joint.child] = Some(index);
            children[joint.parent].push(index);
            joints.push(joint);
        }
        let root_link = self.root_link(&links, &parent_joint)?;
        // Breadth first from the root: every link once, parents first.
        let mut order = Vec::with_capacity(links.len());
        order.push(root_link);
        let mut next = 0;
        while next < order.len() {
            let l = order[next];
            next += 1;
            order.extend(children[l].iter().map(|&j| joints[j].child));
        }
        if order.len() < links.len() {
            return Err(self.not_a_tree(format!(
                "only {} of the {} links hang on the tree from the root link {:?}; the others form a cycle",
                order.len(),
                links.len(),
                links[root_link].name
            )));
        }
        Ok(Tree { links, by_name, joints, parent_joint, children, root: root_link, order })
    }

    /// The `<link>` elements, named uniquely, and their indices by name.
    #[allow(clippy::type_complexity)]
    fn links<'a>(
        &self,
        root: &'a Element,
    ) -> Result<(Vec<UrdfLink<'a>>, HashMap<&'a str, usize>), ImportError> {
        let mut links: Vec<UrdfLink<'a>> = Vec::new();
        let mut by_name: HashMap<&'a str, usize> = HashMap::new();
        for el in root.children_named("link") {
            let name = el.attr("name").ok_or_else(|| self.missing(el, "a <link>".into(), "its name"))?;
            if by_name.insert(name, links.len()).is_some() {
                let file = self.file.to_string();
                return Err(ImportError::Duplicate { file, line: el.line, what: "link", name: name.into() });
            }
            links.push(UrdfLink { name, el });
        }
        if links.is_empty() {
            let joints = root.children_named("joint").count();
            let also = if joints > 0 { format!(" (it has {joints} <joint>)") } else { String::new() };
            return Err(self.not_a_tree(format!("the URDF has no <link>{also}; a robot needs links")));
        }
        Ok((links, by_name))
    }

    /// The `<joint>` element `el` named `name`: its type, parent and child links, origin and axis.
    fn joint<'a>(
        &self,
        el: &'a Element,
        name: &'a str,
        by_name: &HashMap<&'a str, usize>,
    ) -> Result<UrdfJoint<'a>, ImportError> {
        let file = self.file.to_string();
        let who = format!("joint {name:?}");
        let kind_text = el.attr("type").ok_or_else(|| self.missing(el, who.clone(), "its type"))?;
        let kind = Kind::parse(kind_text).ok_or_else(|| ImportError::UnsupportedJoint {
            file: file.clone(),
            line: el.line,
            joint: name.into(),
            kind: kind_text.into(),
        })?;
        let link_of = |role: &'static str| -> Result<usize, ImportError> {
            let l = el
                .child(role)
                .and_then(|c| c.attr("link"))
                .ok_or_else(|| self.missing(el, who.clone(), &format!("<{role} link=...>")))?;
            by_name.get(l).copied().ok_or_else(|| ImportError::UnknownLink {
                file: file.clone(),
                line: el.line,
                joint: name.into(),
                role,
                link: l.into(),
            })
        };
        let (parent, child) = (link_of("parent")?, link_of("child")?);
        let offset = self.origin(el, &who)?;
        // The axis of a fixed (or floating, planar) joint means nothing: it is not read.
        let axis = match el.child("axis") {
            Some(a) if kind.has_axis() => {
                let v = Vector3::from(self.numbers::<3>(a, "xyz", &who)?.unwrap_or([1.0, 0.0, 0.0]));
                let n = v.norm();
                if !(n >= 1e-12 && n.is_finite()) {
                    return Err(self.bad(
                        a,
                        &who,
                        "<axis xyz>".into(),
                        a.attr("xyz").unwrap_or(""),
                        "is zero (shorter than 1e-12); a revolute, continuous or prismatic joint's axis needs a direction",
                    ));
                }
                // Normalised as the robot file's reader does, so the written file reads back equal.
                crate::geometry::unit_axis(v).map_or(v / n, Unit::into_inner)
            }
            _ => Vector3::x(),
        };
        Ok(UrdfJoint { name, kind, kind_text, parent, child, origin: offset.transform(), offset, axis, el })
    }

    /// The one link that is no joint's child.
    fn root_link(
        &self,
        links: &[UrdfLink<'_>],
        parent_joint: &[Option<usize>],
    ) -> Result<usize, ImportError> {
        let roots: Vec<usize> = (0..links.len()).filter(|&l| parent_joint[l].is_none()).collect();
        match roots.as_slice() {
            [one] => Ok(*one),
            [] => Err(self.not_a_tree(
                "every link is some joint's child, so the joints form a cycle and there is no root link"
                    .into(),
            )),
            many => {
                // At most SHOWN_CANDIDATES names: a flood of links must not make a megabyte line.
                let names: Vec<String> = many.iter().map(|&l| format!("{:?}", links[l].name)).collect();
                Err(self.not_a_tree(format!(
                    "{} links have no parent joint ({}); a URDF has one root link",
                    many.len(),
                    shown(&names)
                )))
            }
        }
    }

    /// The tip link: the one asked for, or the end of the chain with the most movable joints.
    fn tip(&self, tree: &Tree<'_>, tip: Option<&str>) -> Result<usize, ImportError> {
        if let Some(name) = tip {
            return tree
                .by_name
                .get(name)
                .copied()
                .ok_or_else(|| ImportError::UnknownTip { file: self.file.to_string(), tip: name.into() });
        }
        let n = tree.links.len();
        // Movable joints from the root to each link, and the last of them.
        let mut count = vec![0usize; n];
        let mut last: Vec<Option<usize>> = vec![None; n];
        for &l in &tree.order[1..] {
            let Some(j) = tree.parent_joint[l] else { continue };
            let p = tree.joints[j].parent;
            let movable = tree.joints[j].kind.movable();
            count[l] = count[p] + usize::from(movable);
            last[l] = if movable { Some(j) } else { last[p] };
        }
        let leaves = || (0..n).filter(|&l| tree.children[l].is_empty());
        let best = leaves().map(|l| count[l]).max().unwrap_or(0);
        if best == 0 {
            return Err(ImportError::NoMovingJoint { file: self.file.to_string() });
        }
        let candidates: Vec<usize> = leaves().filter(|&l| count[l] == best).collect();
        let chain = last[candidates[0]];
        if candidates.iter().any(|&c| last[c] != chain) {
            return Err(ImportError::AmbiguousChain {
                file: self.file.to_string(),
                movable: best,
                candidates: candidates.iter().map(|&c| tree.links[c].name.to_string()).collect(),
            });
        }
        // One chain of movable joints, maybe several leaves fixed to it: the tip is the
        // deepest link above all of them.
        let mut below = vec![0usize; n];
        for &c in &candidates {
            below[c] = 1;
        }
        for &l in tree.order.iter().rev() {
            if let Some(j) = tree.parent_joint[l] {
                below[tree.joints[j].parent] += below[l];
            }
        }
        let mut at = tree.root;
        while let Some(&j) =
            tree.children[at].iter().find(|&&j| below[tree.joints[j].child] == candidates.len())
        {
            at = tree.joints[j].child;
        }
        Ok(at)
    }

    /// Walks the chain from the root to `tip`: fixed joints merged, everything off the chain
    /// locked and folded into the link it hangs from (or dropped, before the first moving joint).
    fn walk(&self, tree: &Tree<'_>, tip: usize) -> Result<Chain, ImportError> {
        let mut path = Vec::new();
        let mut at = tip;
        while let Some(j) = tree.parent_joint[at] {
            path.push(j);
            at = tree.joints[j].parent;
        }
        path.reverse();
        let root_name = tree.links[tree.root].name.to_string();
        let tip_name = tree.links[tip].name.to_string();
        if !path.iter().any(|&j| tree.joints[j].kind.movable()) {
            return Err(ImportError::NoMovingJointToTip {
                file: self.file.to_string(),
                root: root_name,
                tip: tip_name,
            });
        }
        let mut w = Walk {
            moving: Vec::new(),
            locked: Vec::new(),
            dropped: Vec::new(),
            acc: Isometry3::identity(),
            composed: Composed::None,
            base: (Isometry3::identity(), Offset::IDENTITY),
        };
        let mut link = tree.root;
        for k in 0..=path.len() {
            if k > 0 {
                self.chain_joint(tree, path[k - 1], &mut w)?;
                link = tree.joints[path[k - 1]].child;
            }
            self.fold_off_chain(tree, link, path.get(k).copied(), &mut w)?;
        }
        w.locked.sort_unstable();
        w.dropped.sort_unstable();
        Ok(Chain {
            base: w.base.0,
            base_offset: w.base.1,
            moving: w.moving,
            tool: w.acc,
            tool_offset: w.composed.offset(&w.acc),
            root: root_name,
            tip: tip_name,
            locked: w.locked.iter().map(|&j| tree.joints[j].name.to_string()).collect(),
            dropped: w.dropped.iter().map(|&l| tree.links[l].name.to_string()).collect(),
        })
    }

    /// One joint `j` of the chain: a fixed one is composed into the pose since the last
    /// moving joint, a moving one starts a new body.
    fn chain_joint(&self, tree: &Tree<'_>, j: usize, w: &mut Walk) -> Result<(), ImportError> {
        let joint = &tree.joints[j];
        match joint.kind {
            Kind::Fixed => {
                w.acc *= joint.origin;
                self.finite_pose(joint, &w.acc)?;
                w.composed = w.composed.then(joint.offset);
            }
            Kind::Revolute | Kind::Continuous | Kind::Prismatic => {
                if let Some(m) = joint.el.child("mimic") {
                    return Err(ImportError::Mimic {
                        file: self.file.to_string(),
                        line: joint.el.line,
                        joint: joint.name.into(),
                        leader: m.attr("joint").unwrap_or("").into(),
                    });
                }
                let x = w.acc * joint.origin;
                self.finite_pose(joint, &x)?;
                let offset = if w.moving.is_empty() {
                    w.base = (w.acc, w.composed.offset(&w.acc));
                    joint.offset
                } else {
                    w.composed.then(joint.offset).offset(&x)
                };
                w.moving.push(Moving { joint: j, x, offset, link: Link::MASSLESS });
                w.acc = Isometry3::identity();
                w.composed = Composed::None;
            }
            Kind::Floating | Kind::Planar => {
                return Err(ImportError::UnsupportedJoint {
                    file: self.file.to_string(),
                    line: joint.el.line,
                    joint: joint.name.into(),
                    kind: joint.kind_text.into(),
                });
            }
        }
        Ok(())
    }

    /// Chain link `link` and the subtrees hanging from it off the chain (every child joint
    /// but `next`), as one rigid body at q = 0, in the frame of the body they move with.
    fn fold_off_chain(
        &self,
        tree: &Tree<'_>,
        link: usize,
        next: Option<usize>,
        w: &mut Walk,
    ) -> Result<(), ImportError> {
        let own = self.inertial(&tree.links[link], !w.moving.is_empty())?;
        add_body(&mut w.moving, &mut w.dropped, link, own, &w.acc);
        let mut stack: Vec<(usize, Isometry3<f64>)> = Vec::new();
        let locked = &mut w.locked;
        let mut hang = |stack: &mut Vec<_>, j: usize, at: &Isometry3<f64>| -> Result<(), ImportError> {
            let joint = &tree.joints[j];
            if joint.kind.movable() {
                locked.push(j);
            }
            let t = at * joint.origin;
            self.finite_pose(joint, &t)?;
            stack.push((joint.child, t));
            Ok(())
        };
        for &j in tree.children[link].iter().filter(|&&j| Some(j) != next) {
            hang(&mut stack, j, &w.acc)?;
        }
        while let Some((l, t)) = stack.pop() {
            for &j in &tree.children[l] {
                hang(&mut stack, j, &t)?;
            }
            let body = self.inertial(&tree.links[l], !w.moving.is_empty())?;
            add_body(&mut w.moving, &mut w.dropped, l, body, &t);
        }
        Ok(())
    }

    /// An error unless `t`, the pose joint `j`'s child link reaches by composing origins,
    /// is finite (origins near f64's largest values can add up past it).
    fn finite_pose(&self, j: &UrdfJoint<'_>, t: &Isometry3<f64>) -> Result<(), ImportError> {
        let p = t.translation.vector;
        if p.iter().chain(t.rotation.coords.iter()).all(|v| v.is_finite()) {
            return Ok(());
        }
        let text = j.el.child("origin").and_then(|o| o.attr("xyz")).unwrap_or("");
        Err(self.bad(
            j.el,
            &format!("joint {:?}", j.name),
            "<origin xyz>".into(),
            text,
            "puts its child link at a position that is not finite (the origins before it add up past 1.8e308 m)",
        ))
    }

    fn limits(&self, j: &UrdfJoint<'_>) -> Result<Limits, ImportError> {
        let who = format!("joint {:?}", j.name);
        let mut lim = Limits::UNBOUNDED;
        if let Some(el) = j.el.child("limit") {
            if j.kind != Kind::Continuous {
                lim.lower = self.limit_value(el, "lower", &who)?.unwrap_or(0.0);
                lim.upper = self.limit_value(el, "upper", &who)?.unwrap_or(0.0);
            }
            if let Some(e) = self.limit_value(el, "effort", &who)? {
                lim.effort = e;
            }
            if let Some(v) = self.limit_value(el, "velocity", &who)? {
                lim.velocity = v;
            }
        }
        Ok(lim)
    }

    /// `<dynamics damping friction>` of a joint: viscous and Coulomb friction (0 when
    /// absent; a negative value is refused by the robot's validation, naming the joint's line).
    fn dynamics(&self, j: &UrdfJoint<'_>) -> Result<Friction, ImportError> {
        let who = format!("joint {:?}", j.name);
        let Some(el) = j.el.child("dynamics") else { return Ok(Friction::NONE) };
        Ok(Friction {
            viscous: self.number(el, "damping", &who)?.unwrap_or(0.0),
            coulomb: self.number(el, "friction", &who)?.unwrap_or(0.0),
        })
    }

    /// The chain as modified-DH rows, when it is a DH chain: the base, each joint's row
    /// and its link moved into the DH frame, and the tool row.
    fn dh_rows(&self, tree: &Tree<'_>, chain: &Chain) -> Option<DhForm> {
        let n = chain.moving.len();
        let turn = |q: UnitQuaternion<f64>| Isometry3::from_parts(Translation3::identity(), q);
        // Turn each moving frame so that its joint moves about z: C'_i = C_i R_a.
        let turns: Vec<UnitQuaternion<f64>> =
            chain.moving.iter().map(|m| z_onto(&tree.joints[m.joint].axis)).collect();
        let xs: Vec<Isometry3<f64>> = chain
            .moving
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let before = if i == 0 { UnitQuaternion::identity() } else { turns[i - 1] };
                turn(before.inverse()) * m.x * turn(turns[i])
            })
            .collect();
        let tool = turn(turns[n - 1].inverse()) * chain.tool;
        // The first row from the root link; else from the base (the fixed joints before it).
        let (base, first) = match pure_row(&xs[0]) {
            Some(row) => (Offset::IDENTITY, row),
            None if !is_identity(&chain.base) => {
                // The joint's own origin: in the base frame.
                (chain.base_offset, pure_row(&(chain.moving[0].offset.transform() * turn(turns[0])))?)
            }
            None => return None,
        };
        let mut splits = vec![Split { lead_theta: 0.0, lead_d: 0.0, row: first }];
        for x in &xs[1..] {
            splits.push(split(x)?);
        }
        let tool_split = split(&tool)?;
        let mut rows = Vec::with_capacity(n);
        for (i, m) in chain.moving.iter().enumerate() {
            let next = if i + 1 < n { splits[i + 1] } else { tool_split };
            let row = splits[i].row;
            let dh = DhRow::new(
                wrap(row.alpha),
                row.a + 0.0,
                row.d + next.lead_d + 0.0,
                wrap(row.theta + next.lead_theta),
            );
            // DH frame i in the URDF child frame: K = R_a · Rz(theta') Tz(d') of the next split.
            let k =
                turn(turns[i]) * dh_transform(Convention::Modified, 0.0, 0.0, next.lead_d, next.lead_theta);
            let link = if is_identity(&k) { m.link } else { moved(&m.link, &k.inverse()) };
            rows.push((dh, link));
        }
        let t = tool_split.row;
        Some(DhForm { base, rows, tool: DhRow::new(wrap(t.alpha), t.a + 0.0, t.d + 0.0, wrap(t.theta)) })
    }

    fn robot(&self, root: &Element, tree: &Tree<'_>, chain: Chain) -> Result<UrdfImport, ImportError> {
        let gravity = match root.child("rpr") {
            Some(el) => self.numbers::<3>(el, "gravity", "<rpr>")?.map(Vector3::from).unwrap_or(URDF_GRAVITY),
            None => URDF_GRAVITY,
        };
        let name = root.attr("name").filter(|s| !s.trim().is_empty()).unwrap_or(self.file).to_string();
        let dh = self.dh_rows(tree, &chain);
        let mut joints = Vec::with_capacity(chain.moving.len());
        for (i, m) in chain.moving.iter().enumerate() {
            let j = &tree.joints[m.joint];
            let kind = if j.kind == Kind::Prismatic { JointKind::Prismatic } else { JointKind::Revolute };
            let (geometry, link) = match &dh {
                Some(f) => (Geometry::Dh(f.rows[i].0), f.rows[i].1),
                None => {
                    // The axis was normalised when read.
                    let origin = Origin { offset: m.offset, axis: Unit::new_unchecked(j.axis) };
                    (Geometry::Origin(origin), m.link)
                }
            };
            joints.push(Joint {
                name: j.name.to_string(),
                kind,
                geometry,
                limits: self.limits(j)?,
                link,
                armature: 0.0,
                friction: self.dynamics(j)?,
            });
        }
        let (base, tool) = match &dh {
            Some(f) => (f.base, Tool::Dh(f.tool)),
            None => (chain.base_offset, Tool::Offset(chain.tool_offset)),
        };
        // Errors and warnings name the URDF line of the joint (limits) or of its link (mass data).
        let lookup = |joint: Option<usize>, field: &str| -> Option<(usize, usize)> {
            let j = &tree.joints[chain.moving.get(joint?)?.joint];
            let el = if field.starts_with("link.") { tree.links[j.child].el } else { j.el };
            Some((el.line, el.column))
        };
        let spans = Spans { file: Some(self.file.to_string()), lookup: Some(&lookup) };
        let parts = Parts { name, convention: Convention::Modified, gravity, joints, base, tool };
        let robot = Robot::from_parts(parts, &spans)
            .map_err(|source| ImportError::Robot { file: self.file.to_string(), source })?;
        Ok(UrdfImport {
            robot,
            root: chain.root,
            tip: chain.tip,
            locked: chain.locked,
            dropped: chain.dropped,
            dh: dh.is_some(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_factors_random_transforms() {
        let mut g = crate::test_rng::Lcg(7);
        let mut rnd = || g.symmetric();
        for _ in 0..200 {
            let x = Isometry3::from_parts(
                Translation3::new(rnd(), rnd(), rnd()),
                UnitQuaternion::from_euler_angles(3.0 * rnd(), 1.5 * rnd(), 3.0 * rnd()),
            );
            let s = split(&x).unwrap();
            let rebuilt = dh_transform(Convention::Standard, 0.0, 0.0, s.lead_d, s.lead_theta)
                * s.row.transform(Convention::Modified);
            assert!(mismatch(&x, &rebuilt) < 1e-12);
        }
        // Parallel and coincident axes.
        for x in [
            Isometry3::translation(0.3, -0.4, 0.2),
            Isometry3::translation(0.0, 0.0, 0.2),
            Isometry3::from_parts(
                Translation3::new(0.1, 0.2, 0.3),
                UnitQuaternion::from_euler_angles(PI, 0.0, 0.4),
            ),
        ] {
            let s = split(&x).unwrap();
            let rebuilt = dh_transform(Convention::Standard, 0.0, 0.0, s.lead_d, s.lead_theta)
                * s.row.transform(Convention::Modified);
            assert!(mismatch(&x, &rebuilt) < 1e-12);
        }
    }

    #[test]
    fn quarter_turns_leave_exact_zeros() {
        // The UR5's link 2 in its URDF frame, turned as the importer turns it: in floating
        // point the quarter turn leaves 5.6e-17 m across the COM and 4.7e-17 kg m^2 off the
        // diagonal, which must come out as exact zeros; entries above rounding stay.
        let link = Link {
            mass: 8.393,
            com: Vector3::new(0.0, 0.0, 0.28),
            inertia: Matrix3::from_diagonal(&Vector3::new(0.22689067591, 0.22689067591, 0.0151074)),
        };
        let turn = UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0);
        let raw = turn * link.com;
        assert!(raw.iter().any(|&x| x != 0.0 && x.abs() < 1e-15), "{raw:?}: no residue to clear");
        let m = moved(&link, &Isometry3::from_parts(Translation3::identity(), turn));
        assert_eq!(m.com, Vector3::new(raw.x, 0.0, 0.0));
        assert!((m.com.x - 0.28).abs() < 1e-15);
        for (r, c) in [(0, 1), (0, 2), (1, 2), (1, 0), (2, 0), (2, 1)] {
            assert_eq!(m.inertia[(r, c)], 0.0, "I[{r}{c}]");
        }
        // A small but real offset (1 um on a 0.28 m COM) is kept.
        let offset = Link { com: Vector3::new(1e-6, 0.0, 0.28), ..link };
        let m = moved(&offset, &Isometry3::from_parts(Translation3::identity(), turn));
        assert!((m.com.y.abs() + m.com.z.abs() - 1e-6).abs() < 1e-15, "{:?}", m.com);
    }

    #[test]
    fn merge_keeps_the_total_about_any_point() {
        let a = Link {
            mass: 2.0,
            com: Vector3::new(0.1, 0.0, 0.0),
            inertia: Matrix3::from_diagonal_element(0.1),
        };
        let b = Link::point_mass(1.0, Vector3::new(0.0, 0.5, 0.0));
        let m = merge(&a, &b);
        assert_eq!(m.mass, 3.0);
        let want = a.inertia_about_origin() + b.inertia_about_origin();
        assert!((m.inertia_about_origin() - want).abs().max() < 1e-14);
        assert_eq!(merge(&a, &Link::MASSLESS), a);
    }
}
