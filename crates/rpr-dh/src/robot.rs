//! The validated robot description: joints, links, limits, gravity, tool.

use nalgebra::{Isometry3, Matrix3, SymmetricEigen, Translation3, UnitQuaternion, Vector3};

use crate::dh::{Convention, DhRow, JointKind, joint_motion};
use crate::error::{DhError, Location, Rule};
use crate::geometry::{Geometry, MotionChain, MotionRow, Offset, Origin, Tool, is_identity};

/// The most joints a robot may have. Larger chains are rejected when a robot
/// is built, so that a typo (or a fuzzer) cannot request gigabytes of workspace.
pub const MAX_JOINTS: usize = 64;

/// Joint limits. An unbounded limit is `f64::INFINITY` (`-INFINITY` for `lower`).
///
/// Units follow the joint: rad, rad/s, N m for revolute joints; m, m/s, N for prismatic ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lowest joint position (rad or m).
    pub lower: f64,
    /// Highest joint position (rad or m).
    pub upper: f64,
    /// Largest |joint velocity| (rad/s or m/s).
    pub velocity: f64,
    /// Largest |joint torque or force| (N m or N).
    pub effort: f64,
}

impl Limits {
    /// No limits at all.
    pub const UNBOUNDED: Limits = Limits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };

    /// True when `lower <= q <= upper`.
    #[inline]
    pub fn contains(&self, q: f64) -> bool {
        self.lower <= q && q <= self.upper
    }
}

impl Default for Limits {
    fn default() -> Self {
        Limits::UNBOUNDED
    }
}

/// The inertial data of the link a joint moves, expressed in that joint's frame
/// (frame i, reached after the joint's whole DH row).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in frame i, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in frame i's axes, kg m^2.
    /// Its entries are the tensor's own (URDF's): `I[(0,1)] = ixy = -∫ x y dm`.
    pub inertia: Matrix3<f64>,
}

impl Link {
    /// A massless link.
    pub const MASSLESS: Link = Link {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// A point mass `mass` at `com`.
    pub fn point_mass(mass: f64, com: Vector3<f64>) -> Link {
        Link { mass, com, inertia: Matrix3::zeros() }
    }

    /// A uniform thin rod of mass `m` and length `l` along the frame's x axis,
    /// starting at the origin: COM (l/2, 0, 0), inertia diag(0, m l^2/12, m l^2/12).
    pub fn rod_x(mass: f64, length: f64) -> Link {
        let i = mass * length * length / 12.0;
        Link {
            mass,
            com: Vector3::new(length / 2.0, 0.0, 0.0),
            inertia: Matrix3::from_diagonal(&Vector3::new(0.0, i, i)),
        }
    }

    /// The inertia tensor about the frame origin (parallel-axis theorem):
    /// `I_o = I_c + m (|c|^2 E - c c^T)`.
    pub fn inertia_about_origin(&self) -> Matrix3<f64> {
        let c = self.com;
        self.inertia + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * self.mass
    }
}

impl Default for Link {
    fn default() -> Self {
        Link::MASSLESS
    }
}

/// Friction at a joint, reflected to the joint (the drive's gearbox and bearings), as in the
/// Robotics Toolbox's `Link.B`/`Link.Tc` and Pinocchio's `model.damping`/`model.friction`:
///
/// ```text
/// tau_friction = viscous · qd + coulomb · sign(qd),      sign(0) = 0
/// ```
///
/// Units follow the joint: N m s/rad and N m for revolute joints, N s/m and N for prismatic
/// ones. Both are `>= 0` (validated). The Coulomb term is discontinuous at `qd = 0` and has
/// no stiction: at rest it is 0, so it never holds a joint still (the model of the
/// identification literature, not of a stick–slip simulator).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Friction {
    /// Viscous coefficient `b`: N m s/rad (revolute) or N s/m (prismatic).
    pub viscous: f64,
    /// Coulomb level `fc`: N m (revolute) or N (prismatic).
    pub coulomb: f64,
}

impl Friction {
    /// No friction.
    pub const NONE: Friction = Friction { viscous: 0.0, coulomb: 0.0 };

    /// Viscous `b` and Coulomb `fc` friction.
    pub fn new(viscous: f64, coulomb: f64) -> Friction {
        Friction { viscous, coulomb }
    }

    /// `viscous · qd + coulomb · sign(qd)`, with `sign(0) = 0` (N m or N).
    #[inline]
    pub fn torque(&self, qd: f64) -> f64 {
        self.viscous * qd + self.coulomb * Friction::sign(qd)
    }

    /// `sign(x)`: 1, -1, or 0 at 0 (and NaN for NaN), the convention of the Coulomb term.
    #[inline(always)]
    pub fn sign(x: f64) -> f64 {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            x * 0.0
        }
    }

    /// True when both coefficients are 0.
    pub fn is_zero(&self) -> bool {
        self.viscous == 0.0 && self.coulomb == 0.0
    }
}

/// One joint: where it sits (a DH row or a URDF-style origin and axis), its kind, limits,
/// the link it moves, and the drive's armature and friction.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Unique name, e.g. `"theta1"`.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Where the joint sits on the previous link: a DH row (the joint variable is added to
    /// `theta` or `d`) or an origin and axis.
    pub geometry: Geometry,
    /// Position, velocity and effort limits.
    pub limits: Limits,
    /// The link the joint moves, in the joint's frame.
    pub link: Link,
    /// Armature (motor rotor) inertia reflected to the joint, `Ia = Jm G²` for a rotor of
    /// inertia `Jm` behind a gear ratio `G` (the Robotics Toolbox's `Link.Jm · G²`,
    /// Pinocchio's `model.armature`): kg m² (revolute) or kg (prismatic), `>= 0`. It adds
    /// `Ia qdd` to the joint's torque, that is `Ia` to the diagonal of the mass matrix.
    pub armature: f64,
    /// Viscous and Coulomb friction at the joint.
    pub friction: Friction,
}

impl Joint {
    /// A DH joint with unbounded limits and a massless link.
    pub fn new(name: impl Into<String>, kind: JointKind, dh: DhRow) -> Joint {
        Joint {
            name: name.into(),
            kind,
            geometry: Geometry::Dh(dh),
            limits: Limits::UNBOUNDED,
            link: Link::MASSLESS,
            armature: 0.0,
            friction: Friction::NONE,
        }
    }

    /// A joint placed by a URDF-style origin and axis, with unbounded limits and a massless link.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use rpr_dh::{Joint, JointKind, Origin};
    /// let o = Origin::new(Vector3::new(0.0, 0.1, 0.3), Vector3::zeros()).with_axis(Vector3::y()).unwrap();
    /// let j = Joint::placed("shoulder", JointKind::Revolute, o);
    /// assert!(j.dh().is_none());
    /// ```
    pub fn placed(name: impl Into<String>, kind: JointKind, origin: Origin) -> Joint {
        Joint {
            name: name.into(),
            kind,
            geometry: Geometry::Origin(origin),
            limits: Limits::UNBOUNDED,
            link: Link::MASSLESS,
            armature: 0.0,
            friction: Friction::NONE,
        }
    }

    /// The DH row, for a DH joint.
    pub fn dh(&self) -> Option<&DhRow> {
        self.geometry.dh()
    }

    /// The DH row to change, for a DH joint.
    pub fn dh_mut(&mut self) -> Option<&mut DhRow> {
        match &mut self.geometry {
            Geometry::Dh(r) => Some(r),
            Geometry::Origin(_) => None,
        }
    }

    /// Sets the limits.
    pub fn with_limits(mut self, limits: Limits) -> Joint {
        self.limits = limits;
        self
    }

    /// Sets the link.
    pub fn with_link(mut self, link: Link) -> Joint {
        self.link = link;
        self
    }

    /// Sets the armature inertia (kg m² or kg).
    pub fn with_armature(mut self, armature: f64) -> Joint {
        self.armature = armature;
        self
    }

    /// Sets the friction.
    pub fn with_friction(mut self, friction: Friction) -> Joint {
        self.friction = friction;
        self
    }

    /// True when the joint has armature or friction (terms beyond the rigid links).
    pub fn has_drive_terms(&self) -> bool {
        self.armature != 0.0 || !self.friction.is_zero()
    }
}

/// A joint's transform split around its motion:
/// `T(i-1, i)(q) = pre · Motion(q) · post`, where `Motion` turns about or slides along z.
///
/// Modified DH: `pre` is the whole row at q = 0 and `post` is the identity (the joint axis
/// is z of frame i). Standard DH: `pre` is `RotZ(theta) TransZ(d)` and `post` is
/// `TransX(a) RotX(alpha)` (the joint axis is z of frame i-1). An origin and axis:
/// `pre = T_origin · A` and `post = Aᵀ`, with `A` a rotation taking z onto the axis
/// ([`crate::axis_rotation`]). Generic algorithms use this to treat every joint alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Constant transform from frame i-1 to the joint's axis frame.
    pub pre: Isometry3<f64>,
    /// Constant transform from the joint's moved axis frame to frame i.
    pub post: Isometry3<f64>,
}

/// A validated, immutable robot: a serial chain of revolute and prismatic joints
/// described by a DH table, with link inertia, limits, gravity and a tool.
///
/// Built by [`Robot::new`] (from code) or [`Robot::from_toml_str`] /
/// [`Robot::from_toml_file`] (from a robot file). Every algorithm of the other
/// crates takes `&Robot`; nothing in it changes after construction.
#[derive(Debug, Clone)]
pub struct Robot {
    name: String,
    convention: Convention,
    gravity: Vector3<f64>,
    joints: Vec<Joint>,
    base: Offset,
    tool: Tool,
    placements: Vec<Placement>,
    base_transform: Isometry3<f64>,
    tool_transform: Isometry3<f64>,
    motion: MotionChain,
    warnings: Vec<String>,
    /// The robot file's `[symbols]` table, as read (see [`Robot::symbols`]).
    symbols: Option<toml::Table>,
}

/// Two robots are equal when they describe the same thing (the warnings, which name the
/// lines they came from, are not compared).
impl PartialEq for Robot {
    fn eq(&self, o: &Robot) -> bool {
        self.name == o.name
            && self.convention == o.convention
            && self.gravity == o.gravity
            && self.joints == o.joints
            && self.base == o.base
            && self.tool == o.tool
    }
}

/// Tolerance of the inertia checks, relative to the tensor's largest entry.
const INERTIA_RTOL: f64 = 1e-9;

/// The joint values [`Robot::is_planar`] checks the axes at: probe 0 is q = 0, and joint i
/// (0-based) of probe k = 1, 2 is `PLANARITY_PROBES[k] + i · PLANARITY_PROBE_STEP` (rad or m). A non-planar arm can look planar at a special q (an axis tilted by one joint
/// and tilted back by a later one at q = 0, or at multiples of pi/2), so the two other
/// probes are generic: values with no simple relation to pi or to each other, away from 0
/// and ±pi/2, and different per joint (the step), so that no two joints sit at the same or
/// opposite angles. Any such values work; these are fixed so that the answer is
/// reproducible.
const PLANARITY_PROBES: [f64; 3] = [0.0, 0.731, -1.917];
/// The per-joint step of [`PLANARITY_PROBES`] (see there).
const PLANARITY_PROBE_STEP: f64 = 0.37;

impl Robot {
    /// Builds and validates a robot with its base frame at the world origin.
    ///
    /// `gravity` is the gravity *acceleration* in the world (= base) frame, m/s^2 (e.g.
    /// (0, -9.81, 0) for an arm moving in a vertical x-y plane). `tool` is a DH row in the
    /// same convention, from the last joint's frame to the end effector; see
    /// [`Robot::with_base`] and [`Robot::with_tool`] for the other forms.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use rpr_dh::{Convention, DhRow, Joint, JointKind, Robot};
    /// let robot = Robot::new(
    ///     "one revolute joint",
    ///     Convention::Modified,
    ///     Vector3::new(0.0, 0.0, -9.81),
    ///     vec![Joint::new("q1", JointKind::Revolute, DhRow::IDENTITY)],
    ///     DhRow::new(0.0, 0.5, 0.0, 0.0),
    /// )
    /// .unwrap();
    /// assert_eq!(robot.dof(), 1);
    /// ```
    pub fn new(
        name: impl Into<String>,
        convention: Convention,
        gravity: Vector3<f64>,
        joints: Vec<Joint>,
        tool: DhRow,
    ) -> Result<Robot, DhError> {
        let parts = Parts {
            name: name.into(),
            convention,
            gravity,
            joints,
            base: Offset::IDENTITY,
            tool: Tool::Dh(tool),
        };
        Robot::from_parts(parts, &Spans::none())
    }

    /// A copy with another base frame: `T(world, frame 0)` as an `xyz`/`rpy` offset.
    /// Gravity stays given in the world frame (as in Pinocchio).
    pub fn with_base(&self, base: Offset) -> Result<Robot, DhError> {
        let mut parts = self.parts();
        parts.base = base;
        Robot::from_parts(parts, &Spans::none())
    }

    /// A copy with another tool frame (a DH row or an `xyz`/`rpy` offset).
    pub fn with_tool(&self, tool: Tool) -> Result<Robot, DhError> {
        let mut parts = self.parts();
        parts.tool = tool;
        Robot::from_parts(parts, &Spans::none())
    }

    /// A copy with other joints (same name, convention, gravity, base and tool).
    pub fn with_joints(&self, joints: Vec<Joint>) -> Result<Robot, DhError> {
        let mut parts = self.parts();
        parts.joints = joints;
        Robot::from_parts(parts, &Spans::none())
    }

    fn parts(&self) -> Parts {
        Parts {
            name: self.name.clone(),
            convention: self.convention,
            gravity: self.gravity,
            joints: self.joints.clone(),
            base: self.base,
            tool: self.tool,
        }
    }

    pub(crate) fn from_parts(parts: Parts, spans: &Spans<'_>) -> Result<Robot, DhError> {
        let Parts { name, convention, gravity, joints, base, tool } = parts;
        let mut warnings = Vec::new();
        validate(&name, &gravity, &joints, &base, &tool, spans, &mut warnings)?;
        let placements: Vec<Placement> = joints.iter().map(|j| placement(convention, j)).collect();
        let base_transform = base.transform();
        let tool_transform = tool.transform(convention);
        let motion = compile(convention, &joints, &placements, &base_transform, &tool_transform, &gravity);
        Ok(Robot {
            name,
            convention,
            gravity,
            joints,
            base,
            tool,
            placements,
            base_transform,
            tool_transform,
            motion,
            warnings,
            symbols: None,
        })
    }

    /// The robot file's `[symbols]` table: the parameter names of `rpr derive` (read by
    /// rpr-sym; not part of the robot's description, so not compared by `==`). Kept as read
    /// so that [`Robot::to_toml_string`] writes it back. The copies `with_*` make do not
    /// carry it (their joints and tool may differ from the names it gives).
    pub fn symbols(&self) -> Option<&toml::Table> {
        self.symbols.as_ref()
    }

    /// This robot with `symbols` as its `[symbols]` table (written by
    /// [`Robot::to_toml_string`]; rpr-sym checks it when deriving).
    pub fn with_symbols(mut self, symbols: Option<toml::Table>) -> Robot {
        self.symbols = symbols;
        self
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The DH convention of the table's DH rows (joints given by an origin ignore it).
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// Gravity acceleration in the world frame, m/s^2.
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Number of joints (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints, base first.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Joint `i` (0-based).
    pub fn joint(&self, i: usize) -> &Joint {
        &self.joints[i]
    }

    /// The base frame: `T(world, frame 0)` as an offset (identity unless the file has `[base]`).
    pub fn base(&self) -> &Offset {
        &self.base
    }

    /// The base frame as a transform.
    pub fn base_transform(&self) -> &Isometry3<f64> {
        &self.base_transform
    }

    /// The tool frame (from the last joint frame to the end effector).
    pub fn tool(&self) -> &Tool {
        &self.tool
    }

    /// The tool frame as a transform.
    pub fn tool_transform(&self) -> &Isometry3<f64> {
        &self.tool_transform
    }

    /// Each joint's transform split around its motion (see [`Placement`]).
    pub fn placements(&self) -> &[Placement] {
        &self.placements
    }

    /// The robot compiled into motion frames for the algorithms (see [`crate::geometry`]).
    pub fn motion_chain(&self) -> &MotionChain {
        &self.motion
    }

    /// What validation let through but a user should know: one line each, naming the file,
    /// joint and field (for example an inertia that breaks the triangle inequality, as
    /// published parameter sets such as the Puma 560's do).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// True when every joint is a DH row and there is no base offset: the robot is a plain
    /// DH table (in [`Robot::convention`]).
    pub fn is_dh(&self) -> bool {
        self.base.is_identity()
            && self.joints.iter().all(|j| j.dh().is_some())
            && matches!(self.tool, Tool::Dh(_))
    }

    /// A copy with another gravity vector (m/s^2, world frame).
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Result<Robot, DhError> {
        let mut parts = self.parts();
        parts.gravity = gravity;
        Robot::from_parts(parts, &Spans::none())
    }

    /// True when the arm moves in planes parallel to the world x-y plane for every joint
    /// vector: every revolute axis is parallel to the world z axis and every prismatic axis
    /// is perpendicular to it. Such an arm has a planar pose (x, y, phi). The report's RPR
    /// arm is planar although two of its twists are ±pi/2 (its prismatic axis lies in the plane).
    ///
    /// Checked on the axis frames at q = 0 and at two fixed generic joint vectors, to 1e-9:
    /// revolute joints about z keep every later axis's angle to z, so three evaluations decide it.
    pub fn is_planar(&self) -> bool {
        let n = self.dof();
        PLANARITY_PROBES.iter().enumerate().all(|(k, &base)| {
            let mut t = self.base_transform;
            (0..n).all(|i| {
                let qi = if k == 0 { 0.0 } else { base + PLANARITY_PROBE_STEP * i as f64 };
                let p = &self.placements[i];
                let axis_frame = t * p.pre;
                let z = axis_frame.rotation * Vector3::z();
                let ok = match self.joints[i].kind {
                    JointKind::Revolute => (z.z.abs() - 1.0).abs() < 1e-9,
                    JointKind::Prismatic => z.z.abs() < 1e-9,
                };
                t = axis_frame * joint_motion(self.joints[i].kind, qi) * p.post;
                ok
            })
        })
    }

    /// `T(i-1, i)(q_i)`: the transform of joint `i` (0-based) at joint value `qi`.
    #[inline]
    pub fn joint_transform(&self, i: usize, qi: f64) -> Isometry3<f64> {
        let p = &self.placements[i];
        p.pre * joint_motion(self.joints[i].kind, qi) * p.post
    }

    /// Checks a joint vector against the position limits; the first joint out of range
    /// is returned as `(index, value, lower, upper)`.
    pub fn first_out_of_limits(&self, q: &[f64]) -> Option<(usize, f64, f64, f64)> {
        self.joints
            .iter()
            .zip(q.iter().copied())
            .enumerate()
            .find(|(_, (j, qi))| !j.limits.contains(*qi))
            .map(|(i, (j, qi))| (i, qi, j.limits.lower, j.limits.upper))
    }

    /// True when some joint has armature or friction ([`Joint::has_drive_terms`]): the
    /// dynamics then has terms beyond the rigid bodies'.
    pub fn has_drive_terms(&self) -> bool {
        self.joints.iter().any(Joint::has_drive_terms)
    }

    /// Total mass of the links, kg.
    pub fn total_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.link.mass).sum()
    }
}

/// What a robot is built from (before validation).
pub(crate) struct Parts {
    pub name: String,
    pub convention: Convention,
    pub gravity: Vector3<f64>,
    pub joints: Vec<Joint>,
    pub base: Offset,
    pub tool: Tool,
}

fn rot_z_trans_z(theta: f64, d: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, d),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta),
    )
}

fn trans_x_rot_x(a: f64, alpha: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(a, 0.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha),
    )
}

fn placement(convention: Convention, j: &Joint) -> Placement {
    match (&j.geometry, convention) {
        (Geometry::Dh(row), Convention::Modified) => {
            Placement { pre: row.transform(convention), post: Isometry3::identity() }
        }
        (Geometry::Dh(row), Convention::Standard) => {
            Placement { pre: rot_z_trans_z(row.theta, row.d), post: trans_x_rot_x(row.a, row.alpha) }
        }
        (Geometry::Origin(o), _) => origin_placement(o),
    }
}

fn origin_placement(o: &Origin) -> Placement {
    let a = o.axis_rotation();
    let a_iso = Isometry3::from_parts(Translation3::identity(), a);
    Placement { pre: o.offset.transform() * a_iso, post: a_iso.inverse() }
}

/// The motion chain (see [`crate::geometry`]): `P_i = post_{i-1} · pre_i`, kept as Craig's
/// four numbers where the DH rows give them directly (modified rows; standard rows, whose
/// `TransX(a) RotX(alpha)` moves into the next row) and recognised where they have that
/// form, else general.
fn compile(
    convention: Convention,
    joints: &[Joint],
    placements: &[Placement],
    base: &Isometry3<f64>,
    tool: &Isometry3<f64>,
    gravity: &Vector3<f64>,
) -> MotionChain {
    let mut rows = Vec::with_capacity(joints.len());
    for (i, j) in joints.iter().enumerate() {
        // (alpha, a) of post_{i-1} when it is TransX(a) RotX(alpha) (or the identity).
        let prev_tail = if i == 0 {
            Some((0.0, 0.0))
        } else {
            match (&joints[i - 1].geometry, convention) {
                (Geometry::Dh(r), Convention::Standard) => Some((r.alpha, r.a)),
                _ if is_identity(&placements[i - 1].post) => Some((0.0, 0.0)),
                _ => None,
            }
        };
        let row = match (&j.geometry, prev_tail) {
            (Geometry::Dh(r), Some(tail)) if convention == Convention::Modified && tail == (0.0, 0.0) => {
                MotionRow::Dh { alpha: r.alpha, a: r.a, theta: r.theta, d: r.d }
            }
            (Geometry::Dh(r), Some((alpha, a))) if convention == Convention::Standard => {
                MotionRow::Dh { alpha, a, theta: r.theta, d: r.d }
            }
            _ => {
                let p = if i == 0 { placements[0].pre } else { placements[i - 1].post * placements[i].pre };
                MotionRow::recognise(&p)
            }
        };
        rows.push(row);
    }
    let to_frame = placements.iter().map(|p| (!is_identity(&p.post)).then_some(p.post)).collect();
    let last_post = placements.last().map_or_else(Isometry3::identity, |p| p.post);
    MotionChain {
        base: *base,
        gravity: base.rotation.inverse() * gravity,
        rows,
        to_frame,
        tool: last_post * tool,
    }
}

/// Maps (0-based joint, field) to the (line, column) of its value in the file.
pub(crate) type SpanLookup<'a> = dyn Fn(Option<usize>, &str) -> Option<(usize, usize)> + 'a;

/// Where the values of a robot came from in its file, to put line and column into errors.
pub(crate) struct Spans<'a> {
    pub file: Option<String>,
    pub lookup: Option<&'a SpanLookup<'a>>,
}

impl Spans<'_> {
    pub fn none() -> Spans<'static> {
        Spans { file: None, lookup: None }
    }

    pub fn at(&self, joint: Option<(usize, &str)>, field: &str) -> Location {
        Location {
            file: self.file.clone(),
            joint: joint.map(|(i, n)| (i + 1, n.to_string())),
            field: field.to_string(),
            line_col: self.lookup.and_then(|f| f(joint.map(|(i, _)| i), field)),
        }
    }
}

fn invalid(at: Location, value: impl ToString, rule: Rule) -> DhError {
    DhError::Invalid { at: Box::new(at), value: value.to_string(), rule }
}

fn fmt_vec(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

fn validate(
    name: &str,
    gravity: &Vector3<f64>,
    joints: &[Joint],
    base: &Offset,
    tool: &Tool,
    spans: &Spans<'_>,
    warnings: &mut Vec<String>,
) -> Result<(), DhError> {
    if !gravity.iter().all(|g| g.is_finite()) {
        return Err(invalid(spans.at(None, "gravity"), fmt_vec(gravity.as_slice()), Rule::NotFinite));
    }
    if name.trim().is_empty() {
        return Err(invalid(spans.at(None, "name"), format!("{name:?}"), Rule::EmptyName));
    }
    if joints.is_empty() {
        return Err(invalid(spans.at(None, "joint"), "[]", Rule::EmptyChain));
    }
    if joints.len() > MAX_JOINTS {
        return Err(invalid(
            spans.at(None, "joint"),
            format!("{} joints", joints.len()),
            Rule::TooManyJoints,
        ));
    }
    validate_offset(base, "base.", None, spans)?;
    match tool {
        Tool::Dh(row) => validate_row(row, "tool.", None, spans)?,
        Tool::Offset(o) => validate_offset(o, "tool.", None, spans)?,
    }
    for (i, j) in joints.iter().enumerate() {
        let who = Some((i, j.name.as_str()));
        if j.name.trim().is_empty() {
            return Err(invalid(spans.at(who, "name"), format!("{:?}", j.name), Rule::EmptyName));
        }
        if joints[..i].iter().any(|o| o.name == j.name) {
            return Err(invalid(spans.at(who, "name"), format!("{:?}", j.name), Rule::DuplicateName));
        }
        match &j.geometry {
            Geometry::Dh(row) => validate_row(row, "", who, spans)?,
            Geometry::Origin(o) => {
                validate_offset(&o.offset, "origin.", who, spans)?;
                let axis = o.axis.into_inner();
                if !axis.iter().all(|c| c.is_finite()) || (axis.norm() - 1.0).abs() > 1e-9 {
                    return Err(invalid(spans.at(who, "axis"), fmt_vec(axis.as_slice()), Rule::ZeroAxis));
                }
            }
        }
        validate_limits(&j.limits, who, spans)?;
        validate_drive(j, who, spans)?;
        if let Some(w) = validate_link(&j.link, who, spans)? {
            warnings.push(w);
        }
    }
    Ok(())
}

fn validate_row(
    row: &DhRow,
    prefix: &str,
    who: Option<(usize, &str)>,
    spans: &Spans<'_>,
) -> Result<(), DhError> {
    for (field, v) in [("alpha", row.alpha), ("a", row.a), ("d", row.d), ("theta", row.theta)] {
        if !v.is_finite() {
            return Err(invalid(spans.at(who, &format!("{prefix}{field}")), v, Rule::NotFinite));
        }
    }
    Ok(())
}

fn validate_offset(
    o: &Offset,
    prefix: &str,
    who: Option<(usize, &str)>,
    spans: &Spans<'_>,
) -> Result<(), DhError> {
    for (field, v) in [("xyz", &o.xyz), ("rpy", &o.rpy)] {
        if !v.iter().all(|c| c.is_finite()) {
            return Err(invalid(
                spans.at(who, &format!("{prefix}{field}")),
                fmt_vec(v.as_slice()),
                Rule::NotFinite,
            ));
        }
    }
    Ok(())
}

fn validate_limits(l: &Limits, who: Option<(usize, &str)>, spans: &Spans<'_>) -> Result<(), DhError> {
    if l.lower.is_nan() || l.lower == f64::INFINITY {
        return Err(invalid(spans.at(who, "limits.lower"), l.lower, Rule::NotFinite));
    }
    if l.upper.is_nan() || l.upper == f64::NEG_INFINITY {
        return Err(invalid(spans.at(who, "limits.upper"), l.upper, Rule::NotFinite));
    }
    if l.lower > l.upper {
        return Err(invalid(
            spans.at(who, "limits.lower"),
            format!("{} (upper {})", l.lower, l.upper),
            Rule::LowerAboveUpper,
        ));
    }
    for (field, v) in [("limits.velocity", l.velocity), ("limits.effort", l.effort)] {
        if v.is_nan() {
            return Err(invalid(spans.at(who, field), v, Rule::NotFinite));
        }
        if v < 0.0 {
            return Err(invalid(spans.at(who, field), v, Rule::NegativeLimit));
        }
    }
    Ok(())
}

/// Armature and friction coefficients: finite and `>= 0`.
fn validate_drive(j: &Joint, who: Option<(usize, &str)>, spans: &Spans<'_>) -> Result<(), DhError> {
    for (field, v) in [
        ("armature", j.armature),
        ("friction.viscous", j.friction.viscous),
        ("friction.coulomb", j.friction.coulomb),
    ] {
        if !v.is_finite() {
            return Err(invalid(spans.at(who, field), v, Rule::NotFinite));
        }
        if v < 0.0 {
            return Err(invalid(spans.at(who, field), v, Rule::NegativeDriveTerm));
        }
    }
    Ok(())
}

/// Errors for a link that is not a rigid body at all; `Ok(Some(warning))` for one whose
/// principal moments break the triangle inequality (common in published parameter sets).
fn validate_link(
    link: &Link,
    who: Option<(usize, &str)>,
    spans: &Spans<'_>,
) -> Result<Option<String>, DhError> {
    if !link.mass.is_finite() {
        return Err(invalid(spans.at(who, "link.mass"), link.mass, Rule::NotFinite));
    }
    if link.mass < 0.0 {
        return Err(invalid(spans.at(who, "link.mass"), link.mass, Rule::NegativeMass));
    }
    if !link.com.iter().all(|c| c.is_finite()) {
        return Err(invalid(spans.at(who, "link.com"), fmt_vec(link.com.as_slice()), Rule::NotFinite));
    }
    let inertia = &link.inertia;
    let shown = || {
        format!(
            "{{ ixx = {}, iyy = {}, izz = {}, ixy = {}, ixz = {}, iyz = {} }}",
            inertia[(0, 0)],
            inertia[(1, 1)],
            inertia[(2, 2)],
            inertia[(0, 1)],
            inertia[(0, 2)],
            inertia[(1, 2)]
        )
    };
    if !inertia.iter().all(|c| c.is_finite()) {
        return Err(invalid(spans.at(who, "link.inertia"), shown(), Rule::NotFinite));
    }
    let scale = inertia.abs().max();
    let tol = INERTIA_RTOL * scale + f64::MIN_POSITIVE;
    if (inertia - inertia.transpose()).abs().max() > tol {
        return Err(invalid(spans.at(who, "link.inertia"), shown(), Rule::InertiaNotSymmetric));
    }
    if scale == 0.0 {
        return Ok(None);
    }
    let eig = SymmetricEigen::new(*inertia).eigenvalues;
    if eig.iter().any(|&e| e < -tol) {
        return Err(invalid(spans.at(who, "link.inertia"), shown(), Rule::InertiaNotPositiveSemidefinite));
    }
    let d = inertia.diagonal();
    for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        if d[a] + d[b] < d[c] - tol || eig[a] + eig[b] < eig[c] - tol {
            let at = spans.at(who, "link.inertia");
            return Ok(Some(format!(
                "warning: {at}: value {} {}; loaded as given (not a real rigid body, as in many published parameter sets)",
                shown(),
                Rule::InertiaTriangle
            )));
        }
    }
    Ok(None)
}
