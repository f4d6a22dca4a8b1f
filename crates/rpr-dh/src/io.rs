//! Robot files: TOML in, TOML out.
//!
//! The format (v1) is documented in the workspace README. Raw structs mirror the
//! file with `deny_unknown_fields` and every value wrapped in `toml::Spanned`, so that
//! a value that parses but breaks a rule is reported with its line and column.
//!
//! Defaults of optional fields:
//!
//! | field | default |
//! |---|---|
//! | `name` (robot) | `"robot"` |
//! | `convention` | `"modified"` |
//! | `gravity` | `[0, 0, -9.81]` (m/s^2, the URDF convention; the report's arm sets `[0, -9.81, 0]`) |
//! | `joint.name` | `"q1"`, `"q2"`, ... |
//! | `joint.alpha`, `a`, `d`, `theta` | 0 |
//! | `joint.limits` and each of `lower`, `upper`, `velocity`, `effort` | unbounded |
//! | `joint.link` | massless |
//! | `joint.link.com` | `[0, 0, 0]` |
//! | `joint.link.inertia` and each of its six entries | 0 |
//! | `joint.armature` | 0 (kg m² or kg) |
//! | `joint.friction` and each of `viscous`, `coulomb` | 0 (N m s/rad and N m, or N s/m and N) |
//! | `tool` and each of its entries | 0 (identity) |

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::Range;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::dh::{Convention, DhRow, JointKind};
use crate::error::{DhError, Location, Rule};
use crate::geometry::{Geometry, Offset, Origin, Tool};
use crate::robot::{Friction, Joint, Limits, Link, Parts, Robot, Spans};
use crate::toml_reader::{Fields, Format, Length, NumError, NumKind, ReadError, SNum, line_col, parse};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: Option<Spanned<String>>,
    convention: Option<Spanned<String>>,
    gravity: Option<Spanned<Vec<SNum>>>,
    #[serde(default, rename = "joint")]
    joints: Vec<Spanned<RawJoint>>,
    base: Option<Spanned<RawOffset>>,
    tool: Option<Spanned<RawTool>>,
    /// The parameter names for `rpr derive` (read by rpr-sym's `SymbolSpec`; not part of
    /// the robot's description, kept by the robot for [`Robot::to_toml_string`]).
    symbols: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOffset {
    xyz: Option<Spanned<Vec<SNum>>>,
    rpy: Option<Spanned<Vec<SNum>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTool {
    alpha: Option<SNum>,
    a: Option<SNum>,
    d: Option<SNum>,
    theta: Option<SNum>,
    xyz: Option<Spanned<Vec<SNum>>>,
    rpy: Option<Spanned<Vec<SNum>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: Option<Spanned<String>>,
    kind: Spanned<String>,
    alpha: Option<SNum>,
    a: Option<SNum>,
    d: Option<SNum>,
    theta: Option<SNum>,
    origin: Option<Spanned<RawOffset>>,
    axis: Option<Spanned<Vec<SNum>>>,
    limits: Option<Spanned<RawLimits>>,
    link: Option<Spanned<RawLink>>,
    armature: Option<SNum>,
    friction: Option<Spanned<RawFriction>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFriction {
    viscous: Option<SNum>,
    coulomb: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    lower: Option<SNum>,
    upper: Option<SNum>,
    velocity: Option<SNum>,
    effort: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    mass: SNum,
    com: Option<Spanned<Vec<SNum>>>,
    inertia: Option<Spanned<RawInertia>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInertia {
    ixx: Option<SNum>,
    iyy: Option<SNum>,
    izz: Option<SNum>,
    ixy: Option<SNum>,
    ixz: Option<SNum>,
    iyz: Option<SNum>,
}

/// The `[[joint]]` table (1-based index, and its `name` if written) that contains a byte
/// offset, found by scanning the text: used to name the joint in TOML syntax and type errors,
/// which the TOML reader reports by position only.
fn joint_context(text: &str, offset: usize) -> Option<(usize, Option<String>)> {
    let mut index = 0;
    let mut in_joint = false;
    let mut name = None;
    let mut pos = 0;
    let mut found: Option<usize> = None;
    for line in text.split_inclusive('\n') {
        let start = pos;
        pos += line.len();
        let t = line.trim();
        if t.starts_with('[') {
            if found.is_some() {
                break;
            }
            let header: String = t.chars().filter(|c| !c.is_whitespace()).collect();
            if header.starts_with("[[joint]]") {
                index += 1;
                in_joint = true;
                name = None;
            } else if !header.starts_with("[joint.") {
                in_joint = false;
            }
        } else if in_joint && name.is_none() {
            if let Some(rest) = t.strip_prefix("name") {
                if let Some(v) = rest.trim_start().strip_prefix('=') {
                    let v = v.trim();
                    if let Some(q) = v.strip_prefix('"') {
                        name = q.split('"').next().map(str::to_string);
                    }
                }
            }
        }
        if found.is_none() && offset < pos && offset >= start {
            if !in_joint {
                return None;
            }
            found = Some(index);
        }
    }
    found.map(|i| (i, name))
}

/// Where each value came from: (joint, field) to its byte span.
type SpanMap = HashMap<(Option<usize>, String), Range<usize>>;

/// Converts raw values to numbers, remembering where each came from.
struct Reader<'t> {
    text: &'t str,
    file: String,
    spans: RefCell<SpanMap>,
    joint_names: Vec<String>,
    /// The joint being read (0-based), `None` for robot-level fields.
    joint: Option<usize>,
}

impl Fields for Reader<'_> {
    type Error = DhError;

    fn number_error(&self, field: &str, span: Range<usize>, error: NumError) -> DhError {
        let (value, rule) = match error {
            NumError::Expression { text, reason, .. } => (format!("{text:?}"), Rule::BadExpression(reason)),
            // nan and inf are legal TOML floats; no field of a robot file accepts them
            // (an unbounded limit is written by leaving the limit out).
            NumError::NotFinite(v) => (v.to_string(), Rule::NotFinite),
        };
        DhError::Invalid { at: Box::new(self.loc(field, &span)), value, rule }
    }

    fn length_error(&self, field: &str, span: Range<usize>, length: Length<'_>) -> DhError {
        let Length { len, want, what } = length;
        let (line, column) = line_col(self.text, span.start);
        let joint =
            self.joint.map(|i| format!("joint {} ({:?}): ", i + 1, self.joint_names[i])).unwrap_or_default();
        DhError::Syntax {
            file: self.file.clone(),
            line,
            column,
            message: format!("{joint}`{field}` has {len} entries; it needs {want} ({what})"),
        }
    }

    fn seen(&self, field: &str, span: &Range<usize>) {
        self.spans.borrow_mut().insert((self.joint, field.to_string()), span.clone());
    }
}

impl Reader<'_> {
    fn loc(&self, field: &str, span: &Range<usize>) -> Location {
        Location {
            file: Some(self.file.clone()),
            joint: self.joint.map(|i| (i + 1, self.joint_names.get(i).cloned().unwrap_or_default())),
            field: field.to_string(),
            line_col: Some(line_col(self.text, span.start)),
        }
    }

    fn vec3_of(&self, field: &str, raw: &Spanned<Vec<SNum>>, kind: NumKind) -> Result<Vector3<f64>, DhError> {
        let v = self.vec(field, raw, &[kind; 3], "[x, y, z]")?;
        Ok(Vector3::new(v[0], v[1], v[2]))
    }

    fn vec3(&self, field: &str, raw: &Spanned<Vec<SNum>>) -> Result<Vector3<f64>, DhError> {
        self.vec3_of(field, raw, NumKind::Plain)
    }

    fn offset(&self, prefix: &str, raw: &RawOffset) -> Result<Offset, DhError> {
        let xyz = match &raw.xyz {
            Some(v) => self.vec3(&format!("{prefix}xyz"), v)?,
            None => Vector3::zeros(),
        };
        let rpy = match &raw.rpy {
            Some(v) => self.vec3_of(&format!("{prefix}rpy"), v, NumKind::Angle)?,
            None => Vector3::zeros(),
        };
        Ok(Offset::new(xyz, rpy))
    }

    fn conflict(&self, field: &str, span: &Range<usize>, why: &str) -> DhError {
        DhError::Invalid {
            at: Box::new(self.loc(field, span)),
            value: "given".to_string(),
            rule: Rule::ConflictingFields(why.to_string()),
        }
    }

    fn row(
        &self,
        prefix: &str,
        alpha: &Option<SNum>,
        a: &Option<SNum>,
        d: &Option<SNum>,
        theta: &Option<SNum>,
    ) -> Result<DhRow, DhError> {
        Ok(DhRow {
            alpha: self.opt(&format!("{prefix}alpha"), alpha, NumKind::Angle, 0.0)?,
            a: self.opt(&format!("{prefix}a"), a, NumKind::Plain, 0.0)?,
            d: self.opt(&format!("{prefix}d"), d, NumKind::Plain, 0.0)?,
            theta: self.opt(&format!("{prefix}theta"), theta, NumKind::Angle, 0.0)?,
        })
    }

    fn convention(&self, raw: &Option<Spanned<String>>) -> Result<Convention, DhError> {
        let Some(c) = raw else { return Ok(Convention::Modified) };
        match c.get_ref().as_str() {
            "modified" | "craig" | "mdh" => Ok(Convention::Modified),
            "standard" | "classic" | "sdh" => Ok(Convention::Standard),
            other => Err(DhError::Invalid {
                at: Box::new(self.loc("convention", &c.span())),
                value: format!("{other:?}"),
                rule: Rule::UnknownConvention,
            }),
        }
    }

    /// Joint `i` (0-based) of the file.
    fn joint(&mut self, i: usize, j: &RawJoint) -> Result<Joint, DhError> {
        self.joint = Some(i);
        if let Some(n) = &j.name {
            self.seen("name", &n.span());
        }
        let kind = match j.kind.get_ref().as_str() {
            "revolute" | "r" | "R" => JointKind::Revolute,
            "prismatic" | "p" | "P" => JointKind::Prismatic,
            other => {
                return Err(DhError::Invalid {
                    at: Box::new(self.loc("kind", &j.kind.span())),
                    value: format!("{other:?}"),
                    rule: Rule::UnknownJointKind,
                });
            }
        };
        let geometry = self.geometry(j)?;
        let limits = match &j.limits {
            None => Limits::UNBOUNDED,
            Some(l) => self.limits(l.get_ref())?,
        };
        let link = match &j.link {
            None => Link::MASSLESS,
            Some(l) => self.link(l.get_ref())?,
        };
        let armature = self.opt("armature", &j.armature, NumKind::Plain, 0.0)?;
        let friction = match &j.friction {
            None => Friction::NONE,
            Some(f) => {
                self.seen("friction", &f.span());
                let f = f.get_ref();
                Friction {
                    viscous: self.opt("friction.viscous", &f.viscous, NumKind::Plain, 0.0)?,
                    coulomb: self.opt("friction.coulomb", &f.coulomb, NumKind::Plain, 0.0)?,
                }
            }
        };
        let joint =
            Joint { name: self.joint_names[i].clone(), kind, geometry, limits, link, armature, friction };
        self.joint = None;
        Ok(joint)
    }

    /// A joint's placement: its DH row, or its `origin` and `axis`.
    fn geometry(&self, j: &RawJoint) -> Result<Geometry, DhError> {
        let Some(o) = &j.origin else {
            if let Some(ax) = &j.axis {
                return Err(self.conflict(
                    "axis",
                    &ax.span(),
                    "`axis` needs `origin` (a DH joint's axis is z by definition)",
                ));
            }
            return Ok(Geometry::Dh(self.row("", &j.alpha, &j.a, &j.d, &j.theta)?));
        };
        let dh_fields = [("alpha", &j.alpha), ("a", &j.a), ("d", &j.d), ("theta", &j.theta)];
        if let Some((f, Some(v))) = dh_fields.iter().find(|(_, v)| v.is_some()) {
            return Err(self.conflict(
                f,
                &v.span(),
                "a joint is placed either by its DH row (alpha, a, d, theta) or by `origin` and `axis`, not both",
            ));
        }
        self.seen("origin", &o.span());
        let offset = self.offset("origin.", o.get_ref())?;
        let axis = match &j.axis {
            None => Vector3::z(),
            Some(ax) => self.vec3("axis", ax)?,
        };
        let origin = Origin { offset, axis: Vector3::z_axis() };
        match origin.with_axis(axis) {
            Some(o) => Ok(Geometry::Origin(o)),
            None => {
                let span = j.axis.as_ref().map(|a| a.span()).unwrap_or_else(|| o.span());
                Err(DhError::Invalid {
                    at: Box::new(self.loc("axis", &span)),
                    value: format!("[{}, {}, {}]", axis.x, axis.y, axis.z),
                    rule: Rule::ZeroAxis,
                })
            }
        }
    }

    fn limits(&self, l: &RawLimits) -> Result<Limits, DhError> {
        Ok(Limits {
            lower: self.opt("limits.lower", &l.lower, NumKind::Angle, f64::NEG_INFINITY)?,
            upper: self.opt("limits.upper", &l.upper, NumKind::Angle, f64::INFINITY)?,
            velocity: self.opt("limits.velocity", &l.velocity, NumKind::Plain, f64::INFINITY)?,
            effort: self.opt("limits.effort", &l.effort, NumKind::Plain, f64::INFINITY)?,
        })
    }

    fn link(&self, l: &RawLink) -> Result<Link, DhError> {
        let mass = self.num("link.mass", &l.mass, NumKind::Plain)?;
        let com = match &l.com {
            None => Vector3::zeros(),
            Some(c) => self.vec3("link.com", c)?,
        };
        let inertia = match &l.inertia {
            None => Matrix3::zeros(),
            Some(si) => {
                self.seen("link.inertia", &si.span());
                let r = si.get_ref();
                let entry = |name: &str, v: &Option<SNum>| {
                    self.opt(&format!("link.inertia.{name}"), v, NumKind::Plain, 0.0)
                };
                let ixx = entry("ixx", &r.ixx)?;
                let iyy = entry("iyy", &r.iyy)?;
                let izz = entry("izz", &r.izz)?;
                let ixy = entry("ixy", &r.ixy)?;
                let ixz = entry("ixz", &r.ixz)?;
                let iyz = entry("iyz", &r.iyz)?;
                Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
            }
        };
        Ok(Link { mass, com, inertia })
    }

    fn tool(&self, st: &Spanned<RawTool>) -> Result<Tool, DhError> {
        let t = st.get_ref();
        let has_dh = t.alpha.is_some() || t.a.is_some() || t.d.is_some() || t.theta.is_some();
        let has_offset = t.xyz.is_some() || t.rpy.is_some();
        if has_dh && has_offset {
            return Err(self.conflict(
                "tool",
                &st.span(),
                "the tool is either a DH row (alpha, a, d, theta) or an offset (xyz, rpy), not both",
            ));
        }
        if has_offset {
            let raw = RawOffset { xyz: t.xyz.clone(), rpy: t.rpy.clone() };
            Ok(Tool::Offset(self.offset("tool.", &raw)?))
        } else {
            Ok(Tool::Dh(self.row("tool.", &t.alpha, &t.a, &t.d, &t.theta)?))
        }
    }
}

/// The raw structs' serde names in the file's words (see [`crate::toml_reader::parse`]).
const WORDS: [(&str, &str); 8] = [
    ("struct RawRobot", "a robot table"),
    ("struct RawJoint", "a [[joint]] table"),
    ("struct RawTool", "a tool table { alpha, a, d, theta } or { xyz, rpy }"),
    ("struct RawOffset", "a table { xyz = [x, y, z], rpy = [roll, pitch, yaw] }"),
    ("struct RawLimits", "a table { lower, upper, velocity, effort }"),
    ("struct RawLink", "a table { mass, com, inertia }"),
    ("struct RawInertia", "a table { ixx, iyy, izz, ixy, ixz, iyz }"),
    ("struct RawFriction", "a table { viscous, coulomb }"),
];

/// The raw robot of a text (the size checks, then the TOML reader), errors naming `file`
/// and, inside a `[[joint]]` table, the joint.
fn parse_raw(text: &str, file: &str) -> Result<RawRobot, DhError> {
    let format = Format { entries: Some(("joint", crate::MAX_JOINTS)), words: &WORDS };
    let context = |offset| match joint_context(text, offset) {
        Some((i, Some(name))) => format!("joint {i} ({name:?}): "),
        Some((i, None)) => format!("joint {i}: "),
        None => String::new(),
    };
    parse(text, format, context).map_err(|e| match e {
        ReadError::TooManyEntries { line_col, entries, .. } => DhError::Invalid {
            at: Box::new(Location {
                file: Some(file.to_string()),
                joint: None,
                field: "joint".into(),
                line_col: Some(line_col),
            }),
            value: format!("{entries} joints"),
            rule: Rule::TooManyJoints,
        },
        ReadError::Syntax { line, column, message } => {
            DhError::Syntax { file: file.to_string(), line, column, message }
        }
    })
}

impl Robot {
    /// Reads a robot from TOML text; errors name the file as `<string>`.
    ///
    /// ```
    /// let robot = rpr_dh::Robot::from_toml_str(r#"
    ///     name = "slider"
    ///     [[joint]]
    ///     kind = "prismatic"
    ///     alpha = "pi/2"
    ///     limits = { lower = 0.0, upper = 1.0 }
    /// "#).unwrap();
    /// assert_eq!(robot.dof(), 1);
    /// assert!(rpr_dh::Robot::from_toml_str("[[joint]]\nkind = \"revolute\"\nmas = 1").is_err());
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Robot, DhError> {
        Robot::from_toml_str_named(text, "<string>")
    }

    /// Reads a robot from TOML text, naming it `file` in errors.
    pub fn from_toml_str_named(text: &str, file: &str) -> Result<Robot, DhError> {
        let raw = parse_raw(text, file)?;
        let joint_names: Vec<String> = raw
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                j.get_ref().name.as_ref().map_or_else(|| format!("q{}", i + 1), |n| n.get_ref().clone())
            })
            .collect();
        let mut rd =
            Reader { text, file: file.to_string(), spans: RefCell::default(), joint_names, joint: None };

        let name = raw.name.as_ref().map_or_else(|| "robot".to_string(), |n| n.get_ref().clone());
        if let Some(n) = &raw.name {
            rd.seen("name", &n.span());
        }
        let convention = rd.convention(&raw.convention)?;
        let gravity = match &raw.gravity {
            None => Vector3::new(0.0, 0.0, -9.81),
            Some(g) => rd.vec3("gravity", g)?,
        };
        if raw.joints.is_empty() {
            return Err(DhError::Invalid {
                at: Box::new(Location {
                    file: Some(file.to_string()),
                    joint: None,
                    field: "joint".into(),
                    line_col: None,
                }),
                value: "no [[joint]] tables".into(),
                rule: Rule::EmptyChain,
            });
        }
        let mut joints = Vec::with_capacity(raw.joints.len().min(crate::MAX_JOINTS + 1));
        for (i, sj) in raw.joints.iter().enumerate() {
            joints.push(rd.joint(i, sj.get_ref())?);
        }
        let base = match &raw.base {
            None => Offset::IDENTITY,
            Some(b) => {
                rd.seen("base", &b.span());
                rd.offset("base.", b.get_ref())?
            }
        };
        let tool = match &raw.tool {
            None => Tool::IDENTITY,
            Some(st) => rd.tool(st)?,
        };
        let seen = rd.spans.into_inner();
        let lookup = |joint: Option<usize>, field: &str| -> Option<(usize, usize)> {
            let key = (joint, field.to_string());
            seen.get(&key)
                .or_else(|| seen.get(&(joint, field.split('.').next().unwrap_or(field).to_string())))
                .map(|s| line_col(text, s.start))
        };
        let spans = Spans { file: Some(file.to_string()), lookup: Some(&lookup) };
        let symbols = match &raw.symbols {
            Some(toml::Value::Table(t)) => Some(t.clone()),
            _ => None,
        };
        Robot::from_parts(Parts { name, convention, gravity, joints, base, tool }, &spans)
            .map(|r| r.with_symbols(symbols))
    }

    /// Reads a robot file (at most [`crate::input::max_input_bytes`] bytes; see [`crate::input`]).
    pub fn from_toml_file(path: impl AsRef<Path>) -> Result<Robot, DhError> {
        let path = path.as_ref();
        let text = crate::input::read_text(path)
            .map_err(|source| DhError::Io { path: path.display().to_string(), source })?;
        Robot::from_toml_str_named(&text, &path.display().to_string())
    }

    /// Writes the robot as TOML in the format [`Robot::from_toml_str`] reads; reading the
    /// text back gives an equal robot, with the same [`Robot::symbols`] table. Unbounded
    /// limits and zero defaults (among them a zero `armature` and `friction`) are omitted.
    ///
    /// ```
    /// let robot = rpr_dh::Robot::report_arm();
    /// let again = rpr_dh::Robot::from_toml_str(&robot.to_toml_string()).unwrap();
    /// assert_eq!(robot, again);
    /// ```
    pub fn to_toml_string(&self) -> String {
        let out = OutRobot {
            name: self.name(),
            convention: self.convention().as_str(),
            gravity: self.gravity().into(),
            base: (!self.base().is_identity()).then(|| OutOffset::of(self.base())),
            joint: self
                .joints()
                .iter()
                .map(|j| {
                    let (row, origin, axis) = match &j.geometry {
                        Geometry::Dh(r) => (Some(OutRow::of(r)), None, None),
                        Geometry::Origin(o) => {
                            (None, Some(OutOffset::of(&o.offset)), Some(o.axis.into_inner().into()))
                        }
                    };
                    OutJoint {
                        name: &j.name,
                        kind: j.kind.as_str(),
                        row,
                        origin,
                        axis,
                        armature: (j.armature != 0.0).then_some(j.armature),
                        friction: (!j.friction.is_zero()).then_some(OutFriction {
                            viscous: j.friction.viscous,
                            coulomb: j.friction.coulomb,
                        }),
                        limits: OutLimits {
                            lower: finite(j.limits.lower),
                            upper: finite(j.limits.upper),
                            velocity: finite(j.limits.velocity),
                            effort: finite(j.limits.effort),
                        },
                        link: OutLink {
                            mass: j.link.mass,
                            com: j.link.com.into(),
                            inertia: OutInertia {
                                ixx: j.link.inertia[(0, 0)],
                                iyy: j.link.inertia[(1, 1)],
                                izz: j.link.inertia[(2, 2)],
                                ixy: j.link.inertia[(0, 1)],
                                ixz: j.link.inertia[(0, 2)],
                                iyz: j.link.inertia[(1, 2)],
                            },
                        },
                    }
                })
                .collect(),
            tool: match self.tool() {
                Tool::Dh(r) => OutTool::Dh(OutRow::of(r)),
                Tool::Offset(o) => OutTool::Offset(OutOffset::of(o)),
            },
            symbols: self.symbols(),
        };
        // Serialising plain numbers and strings cannot fail.
        toml::to_string(&out).unwrap_or_else(|e| format!("# cannot write robot: {e}\n"))
    }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

#[derive(Serialize)]
struct OutRobot<'a> {
    name: &'a str,
    convention: &'a str,
    gravity: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    base: Option<OutOffset>,
    joint: Vec<OutJoint<'a>>,
    tool: OutTool,
    #[serde(skip_serializing_if = "Option::is_none")]
    symbols: Option<&'a toml::Table>,
}

#[derive(Serialize)]
#[serde(untagged)]
enum OutTool {
    Dh(OutRow),
    Offset(OutOffset),
}

#[derive(Serialize)]
struct OutOffset {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

impl OutOffset {
    fn of(o: &Offset) -> OutOffset {
        OutOffset { xyz: o.xyz.into(), rpy: o.rpy.into() }
    }
}

impl OutRow {
    fn of(r: &DhRow) -> OutRow {
        OutRow { alpha: r.alpha, a: r.a, d: r.d, theta: r.theta }
    }
}

#[derive(Serialize)]
struct OutJoint<'a> {
    name: &'a str,
    kind: &'a str,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    row: Option<OutRow>,
    #[serde(skip_serializing_if = "Option::is_none")]
    origin: Option<OutOffset>,
    #[serde(skip_serializing_if = "Option::is_none")]
    axis: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    armature: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    friction: Option<OutFriction>,
    limits: OutLimits,
    link: OutLink,
}

#[derive(Serialize)]
struct OutFriction {
    viscous: f64,
    coulomb: f64,
}

#[derive(Serialize)]
struct OutLimits {
    #[serde(skip_serializing_if = "Option::is_none")]
    lower: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    upper: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    velocity: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    effort: Option<f64>,
}

#[derive(Serialize)]
struct OutLink {
    mass: f64,
    com: [f64; 3],
    inertia: OutInertia,
}

#[derive(Serialize)]
struct OutInertia {
    ixx: f64,
    iyy: f64,
    izz: f64,
    ixy: f64,
    ixz: f64,
    iyz: f64,
}

#[derive(Serialize)]
struct OutRow {
    alpha: f64,
    a: f64,
    d: f64,
    theta: f64,
}
