//! The validated robot description: joints, links, limits, gravity, tool.

use nalgebra::{Isometry3, Matrix3, SymmetricEigen, Vector3};

use crate::dh::{Convention, DhRow, JointKind, joint_motion};
use crate::error::{DhError, Location, Rule, check_len};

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

/// One joint: its DH row (with the constant offsets), kind, limits, and the link it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Unique name, e.g. `"theta1"`.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The DH row; the joint variable is added to `theta` or `d`.
    pub dh: DhRow,
    /// Position, velocity and effort limits.
    pub limits: Limits,
    /// The link the joint moves, in the joint's frame.
    pub link: Link,
}

impl Joint {
    /// A joint with unbounded limits and a massless link.
    pub fn new(name: impl Into<String>, kind: JointKind, dh: DhRow) -> Joint {
        Joint { name: name.into(), kind, dh, limits: Limits::UNBOUNDED, link: Link::MASSLESS }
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
}

/// A joint's transform split around its motion:
/// `T(i-1, i)(q) = pre · Motion(q) · post`, where `Motion` turns about or slides along z.
///
/// Modified DH: `pre` is the whole row at q = 0 and `post` is the identity (the joint axis
/// is z of frame i). Standard DH: `pre` is the identity and `post` is the whole row at
/// q = 0 (the joint axis is z of frame i-1). Generic algorithms (RNEA, Jacobians) use this
/// to treat both conventions alike.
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
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    name: String,
    convention: Convention,
    gravity: Vector3<f64>,
    joints: Vec<Joint>,
    tool: DhRow,
    placements: Vec<Placement>,
    tool_transform: Isometry3<f64>,
}

/// Tolerance of the inertia checks, relative to the tensor's largest entry.
const INERTIA_RTOL: f64 = 1e-9;

impl Robot {
    /// Builds and validates a robot.
    ///
    /// `gravity` is the gravity *acceleration* in the base frame, m/s^2 (e.g. (0, -9.81, 0)
    /// for an arm moving in a vertical x-y plane). `tool` is a DH row in the same
    /// convention, from the last joint's frame to the end effector.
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
        let name = name.into();
        let robot = Robot::new_with_spans(name, convention, gravity, joints, tool, &Spans::none())?;
        Ok(robot)
    }

    pub(crate) fn new_with_spans(
        name: String,
        convention: Convention,
        gravity: Vector3<f64>,
        joints: Vec<Joint>,
        tool: DhRow,
        spans: &Spans<'_>,
    ) -> Result<Robot, DhError> {
        validate(&name, &gravity, &joints, &tool, spans)?;
        let placements = joints
            .iter()
            .map(|j| {
                let row = j.dh.transform(convention);
                match convention {
                    Convention::Modified => Placement { pre: row, post: Isometry3::identity() },
                    Convention::Standard => Placement { pre: Isometry3::identity(), post: row },
                }
            })
            .collect();
        let tool_transform = tool.transform(convention);
        Ok(Robot { name, convention, gravity, joints, tool, placements, tool_transform })
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The DH convention of the table.
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// Gravity acceleration in the base frame, m/s^2.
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

    /// The tool row (from the last joint frame to the end effector).
    pub fn tool(&self) -> &DhRow {
        &self.tool
    }

    /// The tool row as a transform.
    pub fn tool_transform(&self) -> &Isometry3<f64> {
        &self.tool_transform
    }

    /// Each joint's transform split around its motion (see [`Placement`]).
    pub fn placements(&self) -> &[Placement] {
        &self.placements
    }

    /// A copy with another gravity vector (m/s^2).
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Result<Robot, DhError> {
        Robot::new(self.name.clone(), self.convention, gravity, self.joints.clone(), self.tool)
    }

    /// True when the arm moves in planes parallel to the base x-y plane for every joint
    /// vector: every revolute axis is parallel to the base z axis and every prismatic axis
    /// is perpendicular to it. Such an arm has a planar pose (x, y, phi). The report's RPR
    /// arm is planar although two of its twists are ±pi/2 (its prismatic axis lies in the plane).
    ///
    /// Checked on the axis frames at q = 0 and at two fixed generic joint vectors, to 1e-9:
    /// revolute joints about z keep every later axis's angle to z, so three evaluations decide it.
    pub fn is_planar(&self) -> bool {
        let n = self.dof();
        let probes = [0.0, 0.731, -1.917];
        probes.iter().enumerate().all(|(k, &base)| {
            let mut t = Isometry3::identity();
            (0..n).all(|i| {
                let qi = if k == 0 { 0.0 } else { base + 0.37 * i as f64 };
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

    /// The pose of every joint frame and of the tool in the base frame, into a
    /// caller-owned buffer of length `dof() + 1`: `out[i]` is `T(0, i+1)`, the frame after
    /// joint i+1's row, and `out[dof()]` is the tool. Allocates nothing.
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// let robot = rpr_dh::Robot::report_arm();
    /// let mut frames = [Isometry3::identity(); 4];
    /// robot.frames_into(&[0.0, 2.0, 0.0], &mut frames).unwrap();
    /// let p = frames[3].translation.vector;
    /// assert!((p.x - 1.6).abs() < 1e-12 && (p.y + 2.0).abs() < 1e-12);
    /// ```
    pub fn frames_into(&self, q: &[f64], out: &mut [Isometry3<f64>]) -> Result<(), DhError> {
        let n = self.dof();
        check_len("q", n, q.len())?;
        check_len("frames buffer", n + 1, out.len())?;
        let mut t = Isometry3::identity();
        for i in 0..n {
            t *= self.joint_transform(i, q[i]);
            out[i] = t;
        }
        out[n] = t * self.tool_transform;
        Ok(())
    }

    /// The allocating twin of [`Robot::frames_into`].
    pub fn frames(&self, q: &[f64]) -> Result<Vec<Isometry3<f64>>, DhError> {
        let mut out = vec![Isometry3::identity(); self.dof() + 1];
        self.frames_into(q, &mut out)?;
        Ok(out)
    }

    /// The tool pose `T(0, tool)` in the base frame. Allocates nothing.
    pub fn tool_pose(&self, q: &[f64]) -> Result<Isometry3<f64>, DhError> {
        check_len("q", self.dof(), q.len())?;
        let mut t = Isometry3::identity();
        for (i, &qi) in q.iter().enumerate() {
            t *= self.joint_transform(i, qi);
        }
        Ok(t * self.tool_transform)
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

    /// Total mass of the links, kg.
    pub fn total_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.link.mass).sum()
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
    tool: &DhRow,
    spans: &Spans<'_>,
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
    for (field, v) in
        [("tool.alpha", tool.alpha), ("tool.a", tool.a), ("tool.d", tool.d), ("tool.theta", tool.theta)]
    {
        if !v.is_finite() {
            return Err(invalid(spans.at(None, field), v, Rule::NotFinite));
        }
    }
    for (i, j) in joints.iter().enumerate() {
        let who = Some((i, j.name.as_str()));
        if j.name.trim().is_empty() {
            return Err(invalid(spans.at(who, "name"), format!("{:?}", j.name), Rule::EmptyName));
        }
        if joints[..i].iter().any(|o| o.name == j.name) {
            return Err(invalid(spans.at(who, "name"), format!("{:?}", j.name), Rule::DuplicateName));
        }
        for (field, v) in [("alpha", j.dh.alpha), ("a", j.dh.a), ("d", j.dh.d), ("theta", j.dh.theta)] {
            if !v.is_finite() {
                return Err(invalid(spans.at(who, field), v, Rule::NotFinite));
            }
        }
        validate_limits(&j.limits, who, spans)?;
        validate_link(&j.link, who, spans)?;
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

fn validate_link(link: &Link, who: Option<(usize, &str)>, spans: &Spans<'_>) -> Result<(), DhError> {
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
        return Ok(());
    }
    let eig = SymmetricEigen::new(*inertia).eigenvalues;
    if eig.iter().any(|&e| e < -tol) {
        return Err(invalid(spans.at(who, "link.inertia"), shown(), Rule::InertiaNotPositiveSemidefinite));
    }
    let d = inertia.diagonal();
    for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        if d[a] + d[b] < d[c] - tol || eig[a] + eig[b] < eig[c] - tol {
            return Err(invalid(spans.at(who, "link.inertia"), shown(), Rule::InertiaTriangle));
        }
    }
    Ok(())
}
