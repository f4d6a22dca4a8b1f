//! Forward kinematics: every joint frame and the tool pose of any serial chain.
//!
//! Frame i is reached after joint i's whole DH row (rpr-dh's convention):
//! `T(0, i) = T(0, i-1) · pre_i · Motion(q_i) · post_i`, with `Motion` a rotation about z by
//! `q_i` rad (revolute) or a translation along z by `q_i` m (prismatic), and the tool pose
//! `T(0, tool) = T(0, n) · T_tool`. The joint axis of joint i is the z axis of the *axis
//! frame* `T(0, i-1) · pre_i` (frame i in modified DH, frame i-1 in standard DH).
//!
//! The product is evaluated on rotation matrices with the joint motion applied in closed
//! form (a rotation about z touches two columns: 12 multiplications; a slide along z one
//! column), and identity `pre`/`post` factors are skipped. One `sin_cos` per revolute joint
//! is the only transcendental work.

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use rpr_dh::{JointKind, Robot};

use crate::error::{KinError, check_vec};
use crate::pose::{Pose, from_isometry};
use crate::trig;
use crate::workspace::Workspace;

/// A rigid transform as a plain rotation matrix and translation (the hot-path form).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rt {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Rt {
    pub(crate) const IDENTITY: Rt =
        Rt { r: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0), p: Vector3::new(0.0, 0.0, 0.0) };

    #[inline(always)]
    pub(crate) fn from_pose(p: &Pose) -> Rt {
        Rt { r: *p.rotation.matrix(), p: p.translation.vector }
    }

    #[inline(always)]
    pub(crate) fn to_pose(self) -> Pose {
        Pose::from_parts(Translation3::from(self.p), Rotation3::from_matrix_unchecked(self.r))
    }

    #[inline(always)]
    pub(crate) fn mul(&self, o: &Rt) -> Rt {
        Rt { r: self.r * o.r, p: self.r * o.p + self.p }
    }

    /// `self · Motion(q)`.
    #[inline(always)]
    pub(crate) fn apply_motion(&mut self, kind: JointKind, q: f64) {
        match kind {
            JointKind::Revolute => {
                let (s, c) = trig::sin_cos(q);
                let x = self.r.column(0).into_owned();
                let y = self.r.column(1).into_owned();
                self.r.set_column(0, &(x * c + y * s));
                self.r.set_column(1, &(y * c - x * s));
            }
            JointKind::Prismatic => {
                let z = self.r.column(2).into_owned();
                self.p += z * q;
            }
        }
    }
}

/// The constant factors of one joint, as matrices; `None` is the identity.
#[derive(Debug, Clone, Copy)]
pub(crate) struct JointConst {
    pub kind: JointKind,
    pub pre: Option<Rt>,
    pub post: Option<Rt>,
}

/// A joint axis in the base frame: unit direction `z` and a point `p` on it (the axis
/// frame's origin), m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Axis {
    pub z: Vector3<f64>,
    pub p: Vector3<f64>,
}

fn rt_or_none(p: &nalgebra::Isometry3<f64>) -> Option<Rt> {
    let is_id = p.translation.vector == Vector3::zeros()
        && p.rotation.coords == nalgebra::Vector4::new(0.0, 0.0, 0.0, 1.0);
    if is_id { None } else { Some(Rt::from_pose(&from_isometry(p))) }
}

/// The robot's constant factors in hot-path form (done once, in [`Workspace::new`]).
pub(crate) fn compile(robot: &Robot) -> (Vec<JointConst>, Rt) {
    let joints = robot
        .joints()
        .iter()
        .zip(robot.placements())
        .map(|(j, p)| JointConst { kind: j.kind, pre: rt_or_none(&p.pre), post: rt_or_none(&p.post) })
        .collect();
    (joints, Rt::from_pose(&from_isometry(robot.tool_transform())))
}

/// The forward recursion on compiled constants. `frames` has n + 1 entries; `axes`, when
/// given, n entries.
#[inline(always)]
pub(crate) fn fk_core(
    joints: &[JointConst],
    tool: &Rt,
    q: &[f64],
    frames: &mut [Rt],
    mut axes: Option<&mut [Axis]>,
) {
    let n = joints.len();
    let mut t = Rt::IDENTITY;
    for i in 0..n {
        let jc = &joints[i];
        let mut a = match &jc.pre {
            Some(pre) => t.mul(pre),
            None => t,
        };
        if let Some(ax) = axes.as_deref_mut() {
            ax[i] = Axis { z: a.r.column(2).into_owned(), p: a.p };
        }
        a.apply_motion(jc.kind, q[i]);
        t = match &jc.post {
            Some(post) => a.mul(post),
            None => a,
        };
        frames[i] = t;
    }
    frames[n] = t.mul(tool);
}

/// Every joint frame and the tool pose, into the workspace: entry i of the returned slice
/// is `T(0, i+1)` (the frame after joint i+1's row) and the last entry (index `dof()`) is
/// the tool pose. Allocates nothing.
///
/// ```
/// use rpr_kin::{Workspace, forward_kinematics};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = Workspace::new(&robot);
/// let frames = forward_kinematics(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
/// let tool = frames[3].translation.vector;
/// assert!((tool.x - 1.6).abs() < 1e-12 && (tool.y + 2.0).abs() < 1e-12);
/// ```
pub fn forward_kinematics<'w>(
    robot: &Robot,
    ws: &'w mut Workspace,
    q: &[f64],
) -> Result<&'w [Pose], KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    ws.run_fk(q, false);
    for (out, rt) in ws.frames.iter_mut().zip(ws.rts.iter()) {
        *out = rt.to_pose();
    }
    Ok(&ws.frames)
}

/// Every joint frame and the tool pose into a caller-owned buffer of `dof() + 1` poses
/// (layout as [`forward_kinematics`]). Allocates nothing.
pub fn forward_kinematics_into(
    robot: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    out: &mut [Pose],
) -> Result<(), KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    crate::error::check_len("frames buffer", ws.dof + 1, out.len())?;
    ws.run_fk(q, false);
    for (o, rt) in out.iter_mut().zip(ws.rts.iter()) {
        *o = rt.to_pose();
    }
    Ok(())
}

/// The tool pose `T(0, tool)`. Allocates nothing.
pub fn tool_pose_ws(robot: &Robot, ws: &mut Workspace, q: &[f64]) -> Result<Pose, KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    ws.run_fk(q, false);
    Ok(ws.rts[ws.dof].to_pose())
}

/// Every joint frame and the tool pose into a caller-owned buffer of `dof() + 1` poses,
/// without a workspace (the constant factors are converted on the fly, so this is a little
/// slower than [`forward_kinematics_into`]). Allocates nothing.
///
/// ```
/// let robot = rpr_dh::Robot::report_arm();
/// let mut frames = [rpr_kin::Pose::identity(); 4];
/// rpr_kin::frames_into(&robot, &[0.0, 2.0, 0.0], &mut frames).unwrap();
/// assert!((frames[3].translation.vector.x - 1.6).abs() < 1e-12);
/// ```
pub fn frames_into(robot: &Robot, q: &[f64], out: &mut [Pose]) -> Result<(), KinError> {
    let n = robot.dof();
    check_vec("q", n, q)?;
    crate::error::check_len("frames buffer", n + 1, out.len())?;
    let mut t = Rt::IDENTITY;
    for (i, (j, p)) in robot.joints().iter().zip(robot.placements()).enumerate() {
        let mut a = match rt_or_none(&p.pre) {
            Some(pre) => t.mul(&pre),
            None => t,
        };
        a.apply_motion(j.kind, q[i]);
        t = match rt_or_none(&p.post) {
            Some(post) => a.mul(&post),
            None => a,
        };
        out[i] = t.to_pose();
    }
    out[n] = t.mul(&Rt::from_pose(&from_isometry(robot.tool_transform()))).to_pose();
    Ok(())
}

/// The allocating twin of [`frames_into`].
pub fn frames(robot: &Robot, q: &[f64]) -> Result<Vec<Pose>, KinError> {
    let mut out = vec![Pose::identity(); robot.dof() + 1];
    frames_into(robot, q, &mut out)?;
    Ok(out)
}

/// The tool pose `T(0, tool)` without a workspace. Allocates nothing.
///
/// ```
/// let robot = rpr_dh::Robot::report_arm();
/// let t = rpr_kin::tool_pose(&robot, &[0.0, 2.0, 0.0]).unwrap();
/// assert!((t.translation.vector.y + 2.0).abs() < 1e-12);
/// ```
pub fn tool_pose(robot: &Robot, q: &[f64]) -> Result<Pose, KinError> {
    let n = robot.dof();
    check_vec("q", n, q)?;
    let mut t = Rt::IDENTITY;
    for (i, (j, p)) in robot.joints().iter().zip(robot.placements()).enumerate() {
        let mut a = match rt_or_none(&p.pre) {
            Some(pre) => t.mul(&pre),
            None => t,
        };
        a.apply_motion(j.kind, q[i]);
        t = match rt_or_none(&p.post) {
            Some(post) => a.mul(&post),
            None => a,
        };
    }
    Ok(t.mul(&Rt::from_pose(&from_isometry(robot.tool_transform()))).to_pose())
}
