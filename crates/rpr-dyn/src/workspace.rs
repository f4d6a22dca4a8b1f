//! The caller-owned workspace: per-body constants precomputed once, and every buffer the
//! algorithms write into, so that repeated calls allocate nothing.

use nalgebra::{DMatrix, Matrix3, Vector3};
use rpr_dh::{JointKind, Robot};

use crate::DynError;

/// Constant data of body i, expressed in its *motion frame* `J_i`: the frame reached after
/// `pre_i · Motion(q_i)`, in which the joint axis is z. Frame i of the robot file is
/// `J_i · post_i`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Body {
    /// Revolute (true) or prismatic (false).
    pub revolute: bool,
    /// Rotation of the axis frame (before the motion) in `J_{i-1}`: that of `post_{i-1} · pre_i`.
    pub rc: Matrix3<f64>,
    /// Origin of the axis frame in `J_{i-1}`, m.
    pub pc: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// First moment of mass `m c` in `J_i`, kg m.
    pub h: Vector3<f64>,
    /// Inertia tensor about the origin of `J_i`, in `J_i` axes, kg m^2.
    pub io: Matrix3<f64>,
}

/// Per-call state of body i (overwritten by each algorithm).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Node {
    /// Rotation of `J_i` in `J_{i-1}` at the current q.
    pub r: Matrix3<f64>,
    /// Origin of `J_i` in `J_{i-1}` at the current q, m.
    pub p: Vector3<f64>,
    /// Angular velocity (rad/s), angular acceleration (rad/s^2) and origin acceleration
    /// (m/s^2) of body i, in `J_i`.
    pub w: Vector3<f64>,
    pub wd: Vector3<f64>,
    pub a: Vector3<f64>,
    /// Force (N) and moment about the origin (N m) on body i, in `J_i`.
    pub f: Vector3<f64>,
    pub n: Vector3<f64>,
    /// Composite inertia of bodies i..n in `J_i`: mass, first moment, inertia about the origin.
    pub cm: f64,
    pub ch: Vector3<f64>,
    pub ci: Matrix3<f64>,
    /// Pose of `J_i` in the base frame.
    pub rw: Matrix3<f64>,
    pub pw: Vector3<f64>,
}

impl Node {
    const ZERO: Node = Node {
        r: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        p: Vector3::new(0.0, 0.0, 0.0),
        w: Vector3::new(0.0, 0.0, 0.0),
        wd: Vector3::new(0.0, 0.0, 0.0),
        a: Vector3::new(0.0, 0.0, 0.0),
        f: Vector3::new(0.0, 0.0, 0.0),
        n: Vector3::new(0.0, 0.0, 0.0),
        cm: 0.0,
        ch: Vector3::new(0.0, 0.0, 0.0),
        ci: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        rw: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        pw: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// Reusable buffers and precomputed constants for the dynamics of one robot (Pinocchio's
/// `Data`): build it once with [`DynWorkspace::new`], then call [`crate::rnea`],
/// [`crate::crba`], [`crate::coriolis_matrix`], [`crate::gravity`],
/// [`crate::forward_dynamics`], ... as often as needed: they allocate nothing.
///
/// At construction each link's mass, COM and inertia (given in frame i by the robot file)
/// are moved into the joint's motion frame `J_i` (the frame after `pre_i · Motion(q_i)`,
/// where the joint axis is z), and the constant part of each joint transform
/// `post_{i-1} · pre_i` is stored as a rotation and a translation, so the hot loops are
/// 3-vector algebra only, with one `sin_cos` per revolute joint.
///
/// A workspace belongs to the robot it was built from (or to an identical copy, such as
/// one from [`Robot::with_gravity`]: gravity is always read from the robot passed to each
/// call). Using it with a robot of another size is an error
/// ([`DynError::WorkspaceMismatch`]); using it with a different robot of the same size
/// gives that other robot's kinematics but the first one's inertia, so don't.
#[derive(Debug, Clone)]
pub struct DynWorkspace {
    pub(crate) bodies: Vec<Body>,
    pub(crate) nodes: Vec<Node>,
    pub(crate) tau: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    pub(crate) mass: DMatrix<f64>,
    pub(crate) chol: DMatrix<f64>,
    pub(crate) coriolis: DMatrix<f64>,
    /// Per-body world-frame spatial quantities for the Coriolis matrix.
    pub(crate) spatial: Vec<crate::coriolis::WorldBody>,
}

impl DynWorkspace {
    /// Precomputes the per-body constants of `robot` and allocates every buffer.
    pub fn new(robot: &Robot) -> DynWorkspace {
        let n = robot.dof();
        let placements = robot.placements();
        let mut bodies = Vec::with_capacity(n);
        for (i, joint) in robot.joints().iter().enumerate() {
            let pl = &placements[i];
            let before = if i == 0 { pl.pre } else { placements[i - 1].post * pl.pre };
            let rc = *before.rotation.to_rotation_matrix().matrix();
            let pc = before.translation.vector;
            // Link data from frame i to J_i: x_J = post * x_i.
            let post_r = *pl.post.rotation.to_rotation_matrix().matrix();
            let link = &joint.link;
            let c = post_r * link.com + pl.post.translation.vector;
            let ic = post_r * link.inertia * post_r.transpose();
            let io = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * link.mass;
            bodies.push(Body {
                revolute: joint.kind == JointKind::Revolute,
                rc,
                pc,
                mass: link.mass,
                h: c * link.mass,
                io: (io + io.transpose()) * 0.5,
            });
        }
        DynWorkspace {
            bodies,
            nodes: vec![Node::ZERO; n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
            chol: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            spatial: vec![crate::coriolis::WorldBody::ZERO; n],
        }
    }

    /// Number of joints of the robot the workspace was built for.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// The last joint torques computed by [`crate::rnea`] (or [`crate::gravity`], ...).
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// The last mass matrix computed by [`crate::crba`] (or [`crate::forward_dynamics`]).
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// The last Coriolis matrix computed by [`crate::coriolis_matrix`].
    pub fn coriolis(&self) -> &DMatrix<f64> {
        &self.coriolis
    }

    /// The last accelerations computed by [`crate::forward_dynamics`].
    pub fn qdd(&self) -> &[f64] {
        &self.qdd
    }

    pub(crate) fn check(&self, robot: &Robot) -> Result<(), DynError> {
        if robot.dof() == self.bodies.len() {
            Ok(())
        } else {
            Err(DynError::WorkspaceMismatch { workspace: self.bodies.len(), robot: robot.dof() })
        }
    }
}

/// The transform of joint i from `J_{i-1}` to `J_i` at joint value `q`: rotation and origin.
///
/// Revolute: `R = Rc · Rz(q)`, `p = pc`. Prismatic: `R = Rc`, `p = pc + Rc e_z q`.
#[inline(always)]
pub(crate) fn joint_frame(b: &Body, q: f64) -> (Matrix3<f64>, Vector3<f64>) {
    if b.revolute {
        let (s, c) = q.sin_cos();
        let c0 = b.rc.column(0);
        let c1 = b.rc.column(1);
        let r = Matrix3::from_columns(&[c0 * c + c1 * s, c1 * c - c0 * s, b.rc.column(2).into_owned()]);
        (r, b.pc)
    } else {
        (b.rc, b.pc + b.rc.column(2) * q)
    }
}

/// Fills `r`, `p` of every node for joint vector `q` (lengths already checked).
#[inline]
pub(crate) fn place(ws: &mut DynWorkspace, q: &[f64]) {
    for ((node, b), &qi) in ws.nodes.iter_mut().zip(ws.bodies.iter()).zip(q) {
        let (r, p) = joint_frame(b, qi);
        node.r = r;
        node.p = p;
    }
}

/// Fills the world poses `rw`, `pw` from `r`, `p` (call [`place`] first).
#[inline]
pub(crate) fn place_world(ws: &mut DynWorkspace) {
    let mut rw = Matrix3::identity();
    let mut pw = Vector3::zeros();
    for node in ws.nodes.iter_mut() {
        pw += rw * node.p;
        rw *= node.r;
        node.rw = rw;
        node.pw = pw;
    }
}

/// `a × b` for nalgebra vectors, written out (nalgebra's `cross` is generic and slower in
/// debug builds; this one inlines everywhere).
#[inline(always)]
pub(crate) fn cross(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x)
}
