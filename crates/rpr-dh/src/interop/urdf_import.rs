//! Import of serial-chain URDFs as modified-DH robots.
//!
//! ## From URDF frames to DH rows
//!
//! URDF places each joint's frame `C_i` by an arbitrary `<origin>` in the parent link's
//! frame and moves it about (or along) an arbitrary `<axis>`. The import first turns each
//! moving link's frame by the constant rotation `R_a` that takes z onto the axis, so every
//! joint moves about z of its frame; fixed joints are folded into the next origin (and
//! their links' inertia into the moving link they hang on). That leaves, for joint i, the
//! constant transform `X_i` between consecutive z-axis frames, which always factors as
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
//! moving one) factors the same way. The one row that cannot borrow from a previous joint
//! is the first: its origin in the base link must already be a row
//! `Rx(alpha) Tx(a) Rz(theta) Tz(d)`, i.e. the first axis must be perpendicular to the
//! base x axis and meet the plane they span at the base origin. When a transform already
//! has that pure form it is used as it is, so a modified-DH robot exported by
//! [`crate::to_urdf`] imports to the same rows.
//!
//! Everything is checked to 1e-9 (rad, m); angles are returned in (-pi, pi].

// The error carries the file, line, element, attribute, value and reason as values; an
// import fails at most once, so the size of the `Err` does not matter.
#![allow(clippy::result_large_err)]

use std::f64::consts::PI;

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

use super::xml::{self, Element};
use super::{from_rpy, read_limit, z_onto};
use crate::{Convention, DhError, DhRow, Joint, JointKind, Limits, Link, Robot, dh_transform};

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
    /// A link with more than one child joint: rpr models serial chains only.
    #[error(
        "{file}:{line}: link {link:?} has {} child joints ({}); rpr imports serial chains only, so a link may have one child joint",
        joints.len(),
        joints.iter().map(|j| format!("{j:?}")).collect::<Vec<_>>().join(", ")
    )]
    Branching {
        /// The file name.
        file: String,
        /// 1-based line of the link.
        line: usize,
        /// The link where the chain branches.
        link: String,
        /// Its child joints.
        joints: Vec<String>,
    },
    /// A joint type rpr has no DH row for (`floating`, `planar`, or unknown).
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
    /// A joint that mimics another: rpr joints are independent.
    #[error("{file}:{line}: joint {joint:?} mimics joint {leader:?}; rpr has no coupled joints")]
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
    /// A joint whose placement has no DH row.
    #[error("{file}:{line}: joint {joint:?}: {reason}")]
    NotDh {
        /// The file name.
        file: String,
        /// 1-based line of the joint.
        line: usize,
        /// The joint.
        joint: String,
        /// What does not fit.
        reason: String,
    },
    /// A chain with no revolute, continuous or prismatic joint.
    #[error("{file}: the URDF has no revolute, continuous or prismatic joint; rpr needs at least one")]
    NoMovingJoint {
        /// The file name.
        file: String,
    },
    /// The imported values break a rule of rpr's robot description (a negative mass, a
    /// lower limit above the upper, an invalid inertia, ...).
    #[error("{file}: the imported robot is invalid: {source}")]
    Robot {
        /// The file name.
        file: String,
        /// The rule broken.
        #[source]
        source: DhError,
    },
}

/// Tolerance of the DH-form checks, rad and m.
const TOL: f64 = 1e-9;

/// The gravity URDF consumers assume when a file carries none, m/s^2.
const URDF_GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// A serial-chain URDF as a robot in Craig's modified DH.
///
/// The chain runs from the root link through `revolute`, `continuous` and `prismatic`
/// joints (each becomes an rpr joint of the same name); `fixed` joints are folded in, and
/// the fixed joints after the last moving joint become the tool row. Each link's mass,
/// COM and inertia are re-expressed in its DH frame (links on fixed joints are merged into
/// the link they hang on; links fixed to the root are dropped, as they never move). Joint
/// limits carry over (`continuous` and magnitudes >= [`super::UNBOUNDED_LIMIT`] are
/// unbounded). Gravity is read from rpr's `<rpr gravity="..."/>` extension, else it is
/// URDF's implied (0, 0, -9.81) m/s^2. `file_name` is used in error messages, and as the
/// robot's name when `<robot name>` is empty.
///
/// See the module documentation for how the rows are found. A branching tree, a
/// `floating` or `planar` joint, a `mimic` joint, or a first joint whose origin is not a
/// DH row from the base is an error naming the joint.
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
    let file = file_name.to_string();
    let root = xml::parse(text).map_err(|e| ImportError::Xml {
        file: file.clone(),
        line: e.line,
        column: e.column,
        message: e.message,
    })?;
    if root.name != "robot" {
        return Err(ImportError::NotUrdf { file, found: root.name });
    }
    let cx = Ctx { file: &file };
    let chain = cx.chain(&root)?;
    cx.robot(&root, chain)
}

/// One link of the URDF, by name.
struct UrdfLink<'a> {
    name: &'a str,
    el: &'a Element,
}

/// One joint of the URDF, read.
#[derive(Clone)]
struct UrdfJoint<'a> {
    name: &'a str,
    kind: &'a str,
    parent: &'a str,
    child: &'a str,
    origin: Isometry3<f64>,
    axis: Vector3<f64>,
    el: &'a Element,
}

/// A moving joint of the chain, after fixed joints were folded in.
struct Moving<'a> {
    joint: UrdfJoint<'a>,
    /// From the previous moving link's frame (or the root's) to this joint's frame at q = 0.
    x: Isometry3<f64>,
    /// The link's inertia, in this joint's (URDF child link) frame.
    link: Link,
}

/// The chain, read.
struct Chain<'a> {
    moving: Vec<Moving<'a>>,
    /// From the last moving link's frame to the chain's end.
    tool: Isometry3<f64>,
}

struct Ctx<'f> {
    file: &'f str,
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
    (mismatch(x, &row.transform(Convention::Modified)) <= TOL).then_some(row)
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
    (mismatch(x, &rebuilt) <= TOL).then_some(Split {
        lead_theta,
        lead_d,
        row: DhRow::new(alpha, a, d, theta),
    })
}

/// An angle in (-pi, pi] (and -0.0 as 0.0).
fn wrap(a: f64) -> f64 {
    let a = a + 0.0;
    if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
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

/// A link given in frame B, expressed in frame A, where `frame` is B's pose in A.
fn moved(link: &Link, frame: &Isometry3<f64>) -> Link {
    Link {
        mass: link.mass,
        com: (frame * Point3::from(link.com)).coords,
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
        let parts: Vec<&str> = text.split_whitespace().collect();
        if parts.len() != N {
            return Err(self.bad(el, who, what, text, &format!("has {} numbers; it needs {N}", parts.len())));
        }
        let mut out = [0.0; N];
        for (o, p) in out.iter_mut().zip(parts) {
            *o = match p.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                Ok(_) => return Err(self.bad(el, who, what, text, "is not finite; every number must be")),
                Err(_) => return Err(self.bad(el, who, what, text, "is not a number")),
            };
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

    /// `<origin xyz rpy>` of `el` (identity when absent).
    fn origin(&self, el: &Element, who: &str) -> Result<Isometry3<f64>, ImportError> {
        let Some(o) = el.child("origin") else { return Ok(Isometry3::identity()) };
        let xyz = self.numbers::<3>(o, "xyz", who)?.unwrap_or([0.0; 3]);
        let rpy = self.numbers::<3>(o, "rpy", who)?.unwrap_or([0.0; 3]);
        Ok(Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), from_rpy(&Vector3::from(rpy))))
    }

    /// A link's `<inertial>` in the link's frame (massless when absent).
    fn inertial(&self, link: &UrdfLink<'_>) -> Result<Link, ImportError> {
        let who = format!("link {:?}", link.name);
        let Some(el) = link.el.child("inertial") else { return Ok(Link::MASSLESS) };
        let frame = self.origin(el, &who)?;
        let mass = match el.child("mass") {
            Some(m) => {
                self.number(m, "value", &who)?.ok_or_else(|| self.missing(m, who.clone(), "<mass value>"))?
            }
            None => 0.0,
        };
        let inertia = match el.child("inertia") {
            Some(i) => {
                let mut v = [0.0; 6];
                for (o, k) in v.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
                    *o = self.number(i, k, &who)?.unwrap_or(0.0);
                }
                Matrix3::new(v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5])
            }
            None => Matrix3::zeros(),
        };
        Ok(moved(&Link { mass, com: Vector3::zeros(), inertia }, &frame))
    }

    fn chain<'a>(&self, root: &'a Element) -> Result<Chain<'a>, ImportError> {
        let file = self.file.to_string();
        let mut links: Vec<UrdfLink<'a>> = Vec::new();
        for el in root.children_named("link") {
            let name = el.attr("name").ok_or_else(|| self.missing(el, "a <link>".into(), "its name"))?;
            if links.iter().any(|l| l.name == name) {
                return Err(ImportError::Duplicate { file, line: el.line, what: "link", name: name.into() });
            }
            links.push(UrdfLink { name, el });
        }
        let mut joints: Vec<UrdfJoint<'a>> = Vec::new();
        for el in root.children_named("joint") {
            let name = el.attr("name").ok_or_else(|| self.missing(el, "a <joint>".into(), "its name"))?;
            let who = format!("joint {name:?}");
            if joints.iter().any(|j| j.name == name) {
                return Err(ImportError::Duplicate { file, line: el.line, what: "joint", name: name.into() });
            }
            let kind = el.attr("type").ok_or_else(|| self.missing(el, who.clone(), "its type"))?;
            let link_of = |role: &'static str| -> Result<&'a str, ImportError> {
                let l = el
                    .child(role)
                    .and_then(|c| c.attr("link"))
                    .ok_or_else(|| self.missing(el, who.clone(), &format!("<{role} link=...>")))?;
                if !links.iter().any(|k| k.name == l) {
                    return Err(ImportError::UnknownLink {
                        file: self.file.to_string(),
                        line: el.line,
                        joint: name.into(),
                        role,
                        link: l.into(),
                    });
                }
                Ok(l)
            };
            let (parent, child) = (link_of("parent")?, link_of("child")?);
            let origin = self.origin(el, &who)?;
            let axis = match el.child("axis") {
                Some(a) => {
                    let v = Vector3::from(self.numbers::<3>(a, "xyz", &who)?.unwrap_or([1.0, 0.0, 0.0]));
                    if v.norm() < 1e-12 {
                        return Err(self.bad(
                            a,
                            &who,
                            "<axis xyz>".into(),
                            a.attr("xyz").unwrap_or(""),
                            "is zero; an axis needs a direction",
                        ));
                    }
                    v.normalize()
                }
                None => Vector3::x(),
            };
            joints.push(UrdfJoint { name, kind, parent, child, origin, axis, el });
        }
        // One parent per link, one root.
        for l in &links {
            let parents: Vec<&str> = joints.iter().filter(|j| j.child == l.name).map(|j| j.name).collect();
            if parents.len() > 1 {
                return Err(ImportError::NotATree {
                    file,
                    reason: format!(
                        "link {:?} is the child of joints {parents:?}; a link may have one parent joint",
                        l.name
                    ),
                });
            }
        }
        let roots: Vec<&UrdfLink<'a>> =
            links.iter().filter(|l| !joints.iter().any(|j| j.child == l.name)).collect();
        let root_link = match roots.as_slice() {
            [one] => *one,
            [] => {
                return Err(ImportError::NotATree {
                    file,
                    reason: "every link is some joint's child, so the joints form a cycle and there is no root link".into(),
                });
            }
            many => {
                return Err(ImportError::NotATree {
                    file,
                    reason: format!(
                        "links {:?} have no parent joint; a URDF has one root link",
                        many.iter().map(|l| l.name).collect::<Vec<_>>()
                    ),
                });
            }
        };
        // Walk the chain from the root.
        let mut moving: Vec<Moving<'a>> = Vec::new();
        let mut acc = Isometry3::identity();
        let mut current = root_link;
        let mut visited = 1;
        loop {
            let kids: Vec<&UrdfJoint<'a>> = joints.iter().filter(|j| j.parent == current.name).collect();
            let j = match kids.as_slice() {
                [] => break,
                [one] => *one,
                many => {
                    return Err(ImportError::Branching {
                        file,
                        line: current.el.line,
                        link: current.name.into(),
                        joints: many.iter().map(|j| j.name.to_string()).collect(),
                    });
                }
            };
            visited += 1;
            if visited > links.len() {
                return Err(ImportError::NotATree {
                    file,
                    reason: format!("the joints form a cycle through joint {:?}", j.name),
                });
            }
            let child = links.iter().find(|l| l.name == j.child).unwrap_or(current);
            if let Some(m) = j.el.child("mimic") {
                return Err(ImportError::Mimic {
                    file,
                    line: j.el.line,
                    joint: j.name.into(),
                    leader: m.attr("joint").unwrap_or("").into(),
                });
            }
            match j.kind {
                "fixed" => {
                    acc *= j.origin;
                    let l = moved(&self.inertial(child)?, &acc);
                    if let Some(last) = moving.last_mut() {
                        last.link = merge(&last.link, &l);
                    }
                }
                "revolute" | "continuous" | "prismatic" => {
                    moving.push(Moving { joint: j.clone(), x: acc * j.origin, link: self.inertial(child)? });
                    acc = Isometry3::identity();
                }
                other => {
                    return Err(ImportError::UnsupportedJoint {
                        file,
                        line: j.el.line,
                        joint: j.name.into(),
                        kind: other.into(),
                    });
                }
            }
            current = child;
        }
        if visited < links.len() {
            let reached = visited;
            return Err(ImportError::NotATree {
                file,
                reason: format!(
                    "only {reached} of the {} links hang on the chain from the root link {:?}; the others form a cycle",
                    links.len(),
                    root_link.name
                ),
            });
        }
        if moving.is_empty() {
            return Err(ImportError::NoMovingJoint { file });
        }
        Ok(Chain { moving, tool: acc })
    }

    fn limits(&self, j: &UrdfJoint<'_>) -> Result<Limits, ImportError> {
        let who = format!("joint {:?}", j.name);
        let mut lim = Limits::UNBOUNDED;
        if let Some(el) = j.el.child("limit") {
            if j.kind != "continuous" {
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

    fn robot(&self, root: &Element, chain: Chain<'_>) -> Result<Robot, ImportError> {
        let n = chain.moving.len();
        // Turn each moving frame so that its joint moves about z: C'_i = C_i R_a.
        let turns: Vec<UnitQuaternion<f64>> = chain.moving.iter().map(|m| z_onto(&m.joint.axis)).collect();
        let mut xs = Vec::with_capacity(n);
        for (i, m) in chain.moving.iter().enumerate() {
            let before = if i == 0 { UnitQuaternion::identity() } else { turns[i - 1] };
            xs.push(Isometry3::from_parts(Translation3::identity(), before.inverse()) * m.x * turns[i]);
        }
        let tool = Isometry3::from_parts(Translation3::identity(), turns[n - 1].inverse()) * chain.tool;
        let not_dh = |i: usize, reason: String| ImportError::NotDh {
            file: self.file.to_string(),
            line: chain.moving[i].joint.el.line,
            joint: chain.moving[i].joint.name.to_string(),
            reason,
        };
        let first = pure_row(&xs[0]).ok_or_else(|| {
            let x = &xs[0];
            let axis = x.rotation * Vector3::z();
            let reason = if axis.x.abs() > TOL {
                format!(
                    "its axis in the base link's frame, ({:.6}, {:.6}, {:.6}), is not perpendicular to the base x axis, so no DH row \
                     Rx(alpha) Tx(a) Rz(theta) Tz(d) reaches it from the base frame (rpr has no base transform)",
                    axis.x, axis.y, axis.z
                )
            } else {
                let p = x.translation.vector;
                format!(
                    "its frame's origin ({:.6}, {:.6}, {:.6}) m in the base link's frame is off the plane of the base x axis and the \
                     joint axis, so no DH row Rx(alpha) Tx(a) Rz(theta) Tz(d) reaches it from the base frame, and its \
                     x axis does not follow the DH rule (rpr has no base transform)",
                    p.x, p.y, p.z
                )
            };
            not_dh(0, reason)
        })?;
        let mut splits = vec![Split { lead_theta: 0.0, lead_d: 0.0, row: first }];
        for (i, x) in xs.iter().enumerate().skip(1) {
            splits.push(
                split(x)
                    .ok_or_else(|| not_dh(i, "its origin does not factor into DH rows to 1e-9".into()))?,
            );
        }
        let tool_split = split(&tool).ok_or_else(|| {
            not_dh(n - 1, "the tool's fixed transform does not factor into a DH row".into())
        })?;
        let mut joints = Vec::with_capacity(n);
        for (i, m) in chain.moving.iter().enumerate() {
            let next = if i + 1 < n { splits[i + 1] } else { tool_split };
            let row = splits[i].row;
            let dh = DhRow::new(
                wrap(row.alpha),
                row.a + 0.0,
                row.d + next.lead_d + 0.0,
                wrap(row.theta + next.lead_theta),
            );
            let kind = if m.joint.kind == "prismatic" { JointKind::Prismatic } else { JointKind::Revolute };
            // DH frame i in the URDF child frame: K = R_a · Rz(theta') Tz(d') of the next split.
            let k = Isometry3::from_parts(Translation3::identity(), turns[i])
                * dh_transform(Convention::Modified, 0.0, 0.0, next.lead_d, next.lead_theta);
            let link = if k == Isometry3::identity() { m.link } else { moved(&m.link, &k.inverse()) };
            joints.push(Joint {
                name: m.joint.name.to_string(),
                kind,
                geometry: crate::Geometry::Dh(dh),
                limits: self.limits(&m.joint)?,
                link,
            });
        }
        let t = tool_split.row;
        let tool_row = DhRow::new(wrap(t.alpha), t.a + 0.0, t.d + 0.0, wrap(t.theta));
        let gravity = match root.child("rpr") {
            Some(el) => self.numbers::<3>(el, "gravity", "<rpr>")?.map(Vector3::from).unwrap_or(URDF_GRAVITY),
            None => URDF_GRAVITY,
        };
        let name = root.attr("name").filter(|s| !s.trim().is_empty()).unwrap_or(self.file);
        Robot::new(name, Convention::Modified, gravity, joints, tool_row)
            .map_err(|source| ImportError::Robot { file: self.file.to_string(), source })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_factors_random_transforms() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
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
