//! Forward kinematics: every link frame and the tool pose of any serial chain.
//!
//! Link frame i is reached after joint i (rpr-dh's convention):
//! `T(world, i) = base · Π_{k <= i} pre_k · Motion(q_k) · post_k`, with `Motion` a
//! rotation about z by `q_k` rad (revolute) or a translation along z by `q_k` m
//! (prismatic), and the tool pose `T(world, tool) = T(world, n) · T_tool`. The joint axis of
//! joint i is the z axis of its *axis frame* `T(world, i-1) · pre_i` (frame i in modified
//! DH, frame i-1 in standard DH, the URDF joint frame turned so that z is the axis for
//! an origin/axis joint).
//!
//! The recursion runs on rpr-dh's [`MotionChain`](rpr_dh::MotionChain), compiled once in
//! [`KinData::new`]: each Craig row is applied as its elementary factors in place on the
//! rotation's columns (RotX: two columns, free for alpha = ±pi/2 or pi; TransX/TransZ: one
//! column, skipped when zero; RotZ(theta + q): two columns), the joint variable merged
//! into theta or d; a general placement is one product. One `sin_cos` per revolute joint
//! is the only transcendental work. Link frames that differ from the motion frames
//! (standard DH, origin/axis joints with an axis other than z) cost one product more.
//!
//! Entry points, by the rule of every rpr crate: [`forward_kinematics`] and [`tool_pose`]
//! compute into a caller-owned [`KinData`] and allocate nothing;
//! [`forward_kinematics_alloc`] and [`tool_pose_alloc`] are their one-off twins. The
//! test witness is `rpr_dh::strategy::reference_frames` (full products of placements).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Vector3};
use rpr_dh::{JointKind, MotionRow, Robot};

use crate::data::KinData;
use crate::error::{KinError, check_vec};
use crate::pose::{Pose, from_isometry};
use rpr_dh::trig;

/// A rigid transform as plain arrays (the hot-path form): the rotation's columns x, y, z
/// (the frame's axes in the base frame) and the origin p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rt {
    pub x: [f64; 3],
    pub y: [f64; 3],
    pub z: [f64; 3],
    pub p: [f64; 3],
}

#[inline(always)]
fn lin2(a: [f64; 3], sa: f64, b: [f64; 3], sb: f64) -> [f64; 3] {
    [a[0] * sa + b[0] * sb, a[1] * sa + b[1] * sb, a[2] * sa + b[2] * sb]
}

#[inline(always)]
fn neg(a: [f64; 3]) -> [f64; 3] {
    [-a[0], -a[1], -a[2]]
}

impl Rt {
    pub(crate) const IDENTITY: Rt =
        Rt { x: [1.0, 0.0, 0.0], y: [0.0, 1.0, 0.0], z: [0.0, 0.0, 1.0], p: [0.0; 3] };

    #[inline(always)]
    pub(crate) fn from_pose(p: &Pose) -> Rt {
        let m = p.rotation.matrix();
        let c = |j: usize| [m[(0, j)], m[(1, j)], m[(2, j)]];
        let t = p.translation.vector;
        Rt { x: c(0), y: c(1), z: c(2), p: [t.x, t.y, t.z] }
    }

    #[inline(always)]
    pub(crate) fn to_pose(self) -> Pose {
        let (x, y, z) = (self.x, self.y, self.z);
        let m = Matrix3::new(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
        Pose::from_parts(
            Translation3::new(self.p[0], self.p[1], self.p[2]),
            Rotation3::from_matrix_unchecked(m),
        )
    }

    /// `R v`.
    #[inline(always)]
    fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        let (x, y, z) = (self.x, self.y, self.z);
        [
            x[0] * v[0] + y[0] * v[1] + z[0] * v[2],
            x[1] * v[0] + y[1] * v[1] + z[1] * v[2],
            x[2] * v[0] + y[2] * v[1] + z[2] * v[2],
        ]
    }

    #[inline(always)]
    pub(crate) fn mul(&self, o: &Rt) -> Rt {
        let q = self.rotate(o.p);
        Rt {
            x: self.rotate(o.x),
            y: self.rotate(o.y),
            z: self.rotate(o.z),
            p: [q[0] + self.p[0], q[1] + self.p[1], q[2] + self.p[2]],
        }
    }
}

/// A twist about x, with the quarter turns (and no turn) recognised so that they cost
/// column moves instead of multiplications.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Twist {
    /// alpha = 0.
    Zero,
    /// alpha = +pi/2 (`sa` = 1, `ca` = 0 exactly: the fl(pi/2) residue of 6e-17 is dropped).
    QuarterUp,
    /// alpha = −pi/2 (`sa` = −1, `ca` = 0 exactly).
    QuarterDown,
    /// alpha = pi.
    Half,
    /// Any other angle, as (sin, cos).
    General(f64, f64),
}

impl Twist {
    fn new(alpha: f64) -> Twist {
        let (sa, ca) = alpha.sin_cos();
        if alpha == 0.0 {
            Twist::Zero
        } else if ca.abs() < 1e-15 {
            if sa > 0.0 { Twist::QuarterUp } else { Twist::QuarterDown }
        } else if sa.abs() < 1e-15 && ca < 0.0 {
            Twist::Half
        } else {
            Twist::General(sa, ca)
        }
    }
}

/// One row of the robot's motion chain (rpr-dh's geometry module) compiled for the
/// forward recursion: a Craig row's elementary factors applied in place, zero parameters
/// skipped, the joint variable merged into theta or d; or a general placement applied as
/// one product, then the motion about or along z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointConst {
    pub kind: JointKind,
    pub twist: Twist,
    pub a: f64,
    pub d: f64,
    pub theta: f64,
    /// (sin, cos) of the theta offset (used by prismatic joints and the tool).
    pub st: f64,
    pub ct: f64,
    /// The row turns about z: a revolute joint, or a nonzero theta offset.
    pub turns: bool,
    /// The row shifts along x (a != 0).
    pub shifts_x: bool,
    /// The row shifts along z: a prismatic joint, or a nonzero d offset.
    pub shifts_z: bool,
    /// The placement is general: `Extra::placement` is applied instead of the Craig factors.
    pub general: bool,
    /// The link frame differs from the motion frame: `frame_i = M_i · Extra::post`.
    pub has_post: bool,
}

/// The rarely used parts of a compiled row, kept beside the rows (not in them) so that
/// the rows of a plain DH table stay small.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extra {
    /// The general placement `P` (identity for a Craig row).
    pub placement: Rt,
    /// `post`: the link frame in the motion frame (identity when they coincide).
    pub post: Rt,
}

impl JointConst {
    /// `is_joint` is false for the tool's row (no joint variable).
    fn new(
        kind: JointKind,
        row: &MotionRow,
        is_joint: bool,
        post: Option<&Isometry3<f64>>,
    ) -> (JointConst, Extra) {
        let has_post = post.is_some();
        let post = post.map_or(Rt::IDENTITY, |p| Rt::from_pose(&from_isometry(p)));
        let (jc, placement) = match *row {
            MotionRow::Dh { alpha, a, theta, d } => {
                let (st, ct) = theta.sin_cos();
                let jc = JointConst {
                    turns: (is_joint && kind == JointKind::Revolute) || theta != 0.0,
                    shifts_x: a != 0.0,
                    shifts_z: (is_joint && kind == JointKind::Prismatic) || d != 0.0,
                    kind,
                    twist: Twist::new(alpha),
                    a,
                    d,
                    theta,
                    st,
                    ct,
                    general: false,
                    has_post,
                };
                (jc, Rt::IDENTITY)
            }
            MotionRow::General(p) => (
                JointConst {
                    turns: is_joint && kind == JointKind::Revolute,
                    shifts_x: false,
                    shifts_z: is_joint && kind == JointKind::Prismatic,
                    kind,
                    twist: Twist::Zero,
                    a: 0.0,
                    d: 0.0,
                    theta: 0.0,
                    st: 0.0,
                    ct: 1.0,
                    general: true,
                    has_post,
                },
                Rt::from_pose(&from_isometry(&p)),
            ),
        };
        (jc, Extra { placement, post })
    }
}

impl Rt {
    /// `self · RotX(alpha)`: columns y and z turn.
    #[inline(always)]
    fn rot_x(&mut self, tw: Twist) {
        let (y, z) = (self.y, self.z);
        match tw {
            Twist::Zero => {}
            Twist::QuarterUp => (self.y, self.z) = (z, neg(y)),
            Twist::QuarterDown => (self.y, self.z) = (neg(z), y),
            Twist::Half => (self.y, self.z) = (neg(y), neg(z)),
            Twist::General(sa, ca) => {
                self.y = lin2(y, ca, z, sa);
                self.z = lin2(z, ca, y, -sa);
            }
        }
    }

    /// `self · RotZ(theta)` given (sin, cos): columns x and y turn.
    #[inline(always)]
    fn rot_z(&mut self, s: f64, c: f64) {
        let (x, y) = (self.x, self.y);
        self.x = lin2(x, c, y, s);
        self.y = lin2(y, c, x, -s);
    }

    /// `self · Trans(axis k, l)` (k = 0: x, 2: z).
    #[inline(always)]
    fn trans(&mut self, k: usize, l: f64) {
        let col = if k == 0 { self.x } else { self.z };
        self.p = [self.p[0] + col[0] * l, self.p[1] + col[1] * l, self.p[2] + col[2] * l];
    }

    /// `self · T(row)` for a compiled row with joint value `q` (0 for the tool).
    /// Returns the joint's axis frame (z, origin) before the motion. `PLAIN`: the row is
    /// known to be a Craig row (no general placement is checked for).
    #[inline(always)]
    pub(crate) fn apply_row<const PLAIN: bool>(
        &mut self,
        jc: &JointConst,
        ex: &Extra,
        q: f64,
        is_joint: bool,
    ) -> Axis {
        let (theta_s, theta_c, d) = match (is_joint, jc.kind) {
            (true, JointKind::Revolute) => {
                let (s, c) = trig::sin_cos(jc.theta + q);
                (s, c, jc.d)
            }
            (true, JointKind::Prismatic) => (jc.st, jc.ct, jc.d + q),
            (false, _) => (jc.st, jc.ct, jc.d),
        };
        // RotX(alpha) TransX(a) | RotZ(theta) TransZ(d), or P | RotZ(q) TransZ(q)
        if !PLAIN && jc.general {
            *self = self.mul(&ex.placement);
        } else {
            self.rot_x(jc.twist);
            if jc.shifts_x {
                self.trans(0, jc.a);
            }
        }
        let axis = Axis { z: Vector3::from(self.z), p: Vector3::from(self.p) };
        if jc.turns {
            self.rot_z(theta_s, theta_c);
        }
        if jc.shifts_z {
            self.trans(2, d);
        }
        axis
    }

    /// The link frame of a compiled row whose motion frame is `self` (`PLAIN`: known to
    /// be the same frame).
    #[inline(always)]
    pub(crate) fn link_frame<const PLAIN: bool>(&self, jc: &JointConst, ex: &Extra) -> Pose {
        if !PLAIN && jc.has_post { self.mul(&ex.post).to_pose() } else { self.to_pose() }
    }
}

/// A joint axis in the base frame: unit direction `z` and a point `p` on it (the axis
/// frame's origin), m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Axis {
    pub z: Vector3<f64>,
    pub p: Vector3<f64>,
}

/// The robot's motion chain in hot-path form (done once, in [`KinData::new`]): the
/// joints, then the tool. The base transform is folded into the first joint's placement.
pub(crate) fn compile(robot: &Robot) -> Compiled {
    let chain = robot.motion_chain();
    let n = robot.dof();
    let (mut joints, mut extras) = (Vec::with_capacity(n), Vec::with_capacity(n + 1));
    for (i, j) in robot.joints().iter().enumerate() {
        let row = if i == 0 && !is_identity(&chain.base) {
            MotionRow::General(chain.base * chain.rows[0].placement())
        } else {
            chain.rows[i]
        };
        let (jc, ex) = JointConst::new(j.kind, &row, true, chain.to_frame[i].as_ref());
        joints.push(jc);
        extras.push(ex);
    }
    let (tool, tool_extra) =
        JointConst::new(JointKind::Revolute, &MotionRow::recognise(&chain.tool), false, None);
    extras.push(tool_extra);
    let plain = joints.iter().all(|j| !j.general && !j.has_post) && !tool.general;
    Compiled { joints, tool, extras, plain }
}

const NO_EXTRA: Extra = Extra { placement: Rt::IDENTITY, post: Rt::IDENTITY };

/// A robot's rows in hot-path form; `extras` has one entry per joint, then the tool's.
#[derive(Debug, Clone)]
pub(crate) struct Compiled {
    pub joints: Vec<JointConst>,
    pub tool: JointConst,
    pub extras: Vec<Extra>,
    /// Every row a Craig row whose link frame is its motion frame: [`fk_core`] runs its
    /// `PLAIN` form, with no per-row checks.
    pub plain: bool,
}

fn is_identity(p: &Isometry3<f64>) -> bool {
    p.translation.vector == Vector3::zeros()
        && p.rotation.coords == nalgebra::Vector4::new(0.0, 0.0, 0.0, 1.0)
}

/// The forward recursion on compiled rows. `frames` has n + 1 entries; `axes`, when
/// given, n entries. `PLAIN` must be [`Compiled::plain`] of the rows.
#[inline(always)]
pub(crate) fn fk_core<const PLAIN: bool>(
    c: &Compiled,
    q: &[f64],
    frames: &mut [Pose],
    mut axes: Option<&mut [Axis]>,
) {
    let n = c.joints.len();
    let (frames, tool_frame) = frames.split_at_mut(n);
    let mut t = Rt::IDENTITY;
    for (i, ((jc, &qi), frame)) in c.joints.iter().zip(q).zip(frames).enumerate() {
        // A plain chain never reads its extras.
        let ex = if PLAIN { &NO_EXTRA } else { &c.extras[i] };
        let ax = t.apply_row::<PLAIN>(jc, ex, qi, true);
        if let Some(a) = axes.as_deref_mut() {
            a[i] = ax;
        }
        *frame = t.link_frame::<PLAIN>(jc, ex);
    }
    let ex = if PLAIN { &NO_EXTRA } else { &c.extras[n] };
    t.apply_row::<PLAIN>(&c.tool, ex, 0.0, false);
    tool_frame[0] = t.to_pose();
}

/// Every joint frame and the tool pose, into the `KinData`: entry i of the returned slice
/// is `T(0, i+1)` (the frame after joint i+1's row) and the last entry (index `dof()`) is
/// the tool pose. Allocates nothing.
///
/// ```
/// use rpr_kin::{KinData, forward_kinematics};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let frames = forward_kinematics(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
/// let tool = frames[3].translation.vector;
/// assert!((tool.x - 1.6).abs() < 1e-12 && (tool.y + 2.0).abs() < 1e-12);
/// ```
pub fn forward_kinematics<'w>(robot: &Robot, ws: &'w mut KinData, q: &[f64]) -> Result<&'w [Pose], KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    ws.run_fk(q, false);
    Ok(&ws.frames)
}

/// The allocating twin of [`forward_kinematics`], for one-off calls: builds a `KinData`
/// and returns the frames (every joint frame, then the tool).
///
/// ```
/// let robot = rpr_dh::Robot::report_arm();
/// let frames = rpr_kin::forward_kinematics_alloc(&robot, &[0.0, 2.0, 0.0]).unwrap();
/// assert!((frames[3].translation.vector.x - 1.6).abs() < 1e-12);
/// ```
pub fn forward_kinematics_alloc(robot: &Robot, q: &[f64]) -> Result<Vec<Pose>, KinError> {
    Ok(forward_kinematics(robot, &mut KinData::new(robot), q)?.to_vec())
}

/// The tool pose `T(world, tool)`, with the `KinData`'s buffers. Allocates nothing.
///
/// ```
/// use rpr_kin::{KinData, tool_pose};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let t = tool_pose(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
/// assert!((t.translation.vector.y + 2.0).abs() < 1e-12);
/// ```
pub fn tool_pose(robot: &Robot, ws: &mut KinData, q: &[f64]) -> Result<Pose, KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    ws.run_fk(q, false);
    Ok(ws.frames[ws.dof])
}

/// The allocating twin of [`tool_pose`], for one-off calls.
pub fn tool_pose_alloc(robot: &Robot, q: &[f64]) -> Result<Pose, KinError> {
    tool_pose(robot, &mut KinData::new(robot), q)
}
