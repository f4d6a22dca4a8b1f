//! The caller-owned dynamics data (Pinocchio's `Data`): per-body constants precomputed once, and every buffer the
//! algorithms write into, so that repeated calls allocate nothing.

use nalgebra::{DMatrix, Matrix3, Vector3};
use rpr_dh::{JointKind, MotionRow, Robot};

use crate::DynError;

/// Constant data of body i, expressed in its *motion frame* `J_i` (rpr-dh's
/// [`MotionChain`](rpr_dh::MotionChain) frame `M_i`), in which the joint axis is z and
/// the transform from `J_{i-1}` is a constant placement followed by the joint's motion.
/// Two forms:
///
/// ```text
/// DH:       T(J_{i-1}, J_i) = RotX(alpha) · TransX(a) · RotZ(theta) · TransZ(d)
/// general:  T(J_{i-1}, J_i) = (R0, p0) · RotZ(q) or TransZ(q)
/// ```
///
/// with the joint variable added to `theta` (revolute) or `d` (prismatic) in the first.
/// Modified DH rows are of the DH form (`J_i` = frame i); a standard row's
/// `TransX(a_i) RotX(alpha_i)` moves into the next row, so standard tables are too; so is
/// any URDF origin that happens to have Craig's form. Rotations by the DH form cost 12
/// flops, by the general form 21. The link data are moved into `J_i` once.
/// How a body's placement rotation is applied: `R = RotX(alpha) RotZ(theta)` (DH) with
/// the twist's quarter turns recognised, so that `RotX` costs sign flips and swaps instead
/// of multiplications (a twist within 1e-15 of 0, ±pi/2 or pi is taken as exact, as
/// rpr-kin's FK does; rpr-dh snaps recognised rows onto those angles), or `R0 RotZ(q)`
/// (general).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Form {
    /// DH, alpha = 0: `R = RotZ(theta)`.
    Zero,
    /// DH, alpha = +pi/2 (sin 1, cos 0).
    Up,
    /// DH, alpha = -pi/2 (sin -1, cos 0).
    Down,
    /// DH, alpha = pi (sin 0, cos -1).
    Half,
    /// DH, any other twist (`sa`, `ca`).
    Twist,
    /// A general placement rotation `r0`.
    General,
}

impl Form {
    /// The form of a DH twist, and its (sin, cos) (exact for the recognised angles).
    fn of_twist(alpha: f64) -> (Form, f64, f64) {
        let (sa, ca) = alpha.sin_cos();
        if alpha == 0.0 {
            (Form::Zero, 0.0, 1.0)
        } else if ca.abs() < 1e-15 {
            if sa > 0.0 { (Form::Up, 1.0, 0.0) } else { (Form::Down, -1.0, 0.0) }
        } else if sa.abs() < 1e-15 && ca < 0.0 {
            (Form::Half, 0.0, -1.0)
        } else {
            (Form::Twist, sa, ca)
        }
    }
}

/// Constant data of body i, expressed in its *motion frame* `J_i` (rpr-dh's
/// [`MotionChain`](rpr_dh::MotionChain) frame `M_i`), in which the joint axis is z and
/// the transform from `J_{i-1}` is a constant placement followed by the joint's motion.
/// Two forms:
///
/// ```text
/// DH:       T(J_{i-1}, J_i) = RotX(alpha) · TransX(a) · RotZ(theta) · TransZ(d)
/// general:  T(J_{i-1}, J_i) = (R0, p0) · RotZ(q) or TransZ(q)
/// ```
///
/// with the joint variable added to `theta` (revolute) or `d` (prismatic) in the first.
/// Modified DH rows are of the DH form (`J_i` = frame i); a standard row's
/// `TransX(a_i) RotX(alpha_i)` moves into the next row, so standard tables are too; so is
/// any URDF origin that happens to have Craig's form. Rotations by the DH form cost 12
/// flops (6 for a twist of 0, ±pi/2 or pi: see [`Form`]), by the general form 21. The
/// link data are moved into `J_i` once.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Body {
    /// Revolute (true) or prismatic (false).
    pub revolute: bool,
    /// How the rotation is applied (the placement is general iff `Form::General`).
    pub form: Form,
    /// The placement's rotation (general form; `RotX(alpha)` for the DH form).
    pub r0: Matrix3<f64>,
    /// Change of the origin of `J_i` per unit of a prismatic joint's variable, in
    /// `J_{i-1}`: the joint axis, `R0 z`.
    pub pz: Vector3<f64>,
    /// sin, cos of the canonical twist alpha (exact for the forms of [`Form`]), and their
    /// squares and product.
    pub sa: f64,
    pub ca: f64,
    pub sa2: f64,
    pub ca2: f64,
    pub sca: f64,
    /// The revolute offset theta, rad (0 in the general form).
    pub theta: f64,
    /// sin, cos of theta (used as is by prismatic joints).
    pub st: f64,
    pub ct: f64,
    /// Origin of `J_i` in `J_{i-1}` at q = 0: `(a, -sa d, ca d)` (DH) or the placement's.
    pub p0: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// First moment of mass `m c` in `J_i`, kg m.
    pub h: Vector3<f64>,
    /// Inertia tensor about the origin of `J_i`, in `J_i` axes, kg m^2.
    pub io: Matrix3<f64>,
}

impl Body {
    /// True when the placement is a general rotation (not a DH row).
    #[inline(always)]
    pub fn general(&self) -> bool {
        self.form == Form::General
    }

    /// `R v` with `R` the rotation of `J_i` in `J_{i-1}`: `RotX(alpha) RotZ(theta)` (DH)
    /// or `R0 RotZ(q)` (general).
    #[inline(always)]
    pub fn rot(&self, node: &Node, v: &Vector3<f64>) -> Vector3<f64> {
        let [r] = self.rot_n(node, [v]);
        r
    }

    /// `R v` for each of `N` vectors, with one dispatch on the form for all of them.
    #[inline(always)]
    pub fn rot_n<const N: usize>(&self, node: &Node, vs: [&Vector3<f64>; N]) -> [Vector3<f64>; N] {
        let (s, c) = (node.s, node.c);
        // RotZ(theta) v, as (x, y) and the unchanged z.
        let z = move |v: &Vector3<f64>| (c * v.x - s * v.y, s * v.x + c * v.y, v.z);
        match self.form {
            Form::Zero => vs.map(|v| {
                let (x, y, z) = z(v);
                Vector3::new(x, y, z)
            }),
            Form::Up => vs.map(|v| {
                let (x, y, z) = z(v);
                Vector3::new(x, -z, y)
            }),
            Form::Down => vs.map(|v| {
                let (x, y, z) = z(v);
                Vector3::new(x, z, -y)
            }),
            Form::Half => vs.map(|v| {
                let (x, y, z) = z(v);
                Vector3::new(x, -y, -z)
            }),
            Form::Twist => {
                let (sa, ca) = (self.sa, self.ca);
                vs.map(|v| {
                    let (x, y, z) = z(v);
                    Vector3::new(x, ca * y - sa * z, sa * y + ca * z)
                })
            }
            Form::General => vs.map(|v| {
                let (x, y, z) = z(v);
                self.r0 * Vector3::new(x, y, z)
            }),
        }
    }

    /// `Rᵀ v`.
    #[inline(always)]
    pub fn rot_t(&self, node: &Node, v: &Vector3<f64>) -> Vector3<f64> {
        let [r] = self.rot_t_n(node, [v]);
        r
    }

    /// `Rᵀ v` for each of `N` vectors, with one dispatch on the form for all of them.
    #[inline(always)]
    pub fn rot_t_n<const N: usize>(&self, node: &Node, vs: [&Vector3<f64>; N]) -> [Vector3<f64>; N] {
        let (s, c) = (node.s, node.c);
        // RotZ(theta)ᵀ (x, y, z).
        let z = move |x: f64, y: f64, z: f64| Vector3::new(c * x + s * y, c * y - s * x, z);
        match self.form {
            Form::Zero => vs.map(|v| z(v.x, v.y, v.z)),
            // RotX(alpha)ᵀ v = (x, ca y + sa z, ca z - sa y).
            Form::Up => vs.map(|v| z(v.x, v.z, -v.y)),
            Form::Down => vs.map(|v| z(v.x, -v.z, v.y)),
            Form::Half => vs.map(|v| z(v.x, -v.y, -v.z)),
            Form::Twist => {
                let (sa, ca) = (self.sa, self.ca);
                vs.map(|v| z(v.x, ca * v.y + sa * v.z, ca * v.z - sa * v.y))
            }
            Form::General => vs.map(|v| {
                let u = self.r0.tr_mul(v);
                z(u.x, u.y, u.z)
            }),
        }
    }

    /// The last row of `R` (so `(R v).z = row · v`).
    #[inline(always)]
    pub fn rot_row_z(&self, node: &Node) -> Vector3<f64> {
        let (s, c) = (node.s, node.c);
        if self.general() {
            let r = &self.r0;
            Vector3::new(r[(2, 0)] * c + r[(2, 1)] * s, r[(2, 1)] * c - r[(2, 0)] * s, r[(2, 2)])
        } else {
            Vector3::new(self.sa * s, self.sa * c, self.ca)
        }
    }

    /// `R` as a matrix.
    #[inline(always)]
    pub fn rot_matrix(&self, node: &Node) -> Matrix3<f64> {
        let (s, c, sa, ca) = (node.s, node.c, self.sa, self.ca);
        let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        if self.general() {
            self.r0 * rz
        } else {
            Matrix3::new(c, -s, 0.0, ca * s, ca * c, -sa, sa * s, sa * c, ca)
        }
    }

    /// `R S Rᵀ` for a symmetric `S`: a rotation about z by theta, then about x by alpha,
    /// each acting on a 2×2 block and a 2-vector of the tensor (DH; the quarter and half
    /// twists of [`Form`] only move and negate entries); `M S Mᵀ` with `M = R` (general).
    #[inline(always)]
    pub fn rot_sym(&self, node: &Node, m: &Matrix3<f64>) -> Matrix3<f64> {
        if self.general() {
            let r = self.rot_matrix(node);
            let out = r * m * r.transpose();
            return (out + out.transpose()) * 0.5;
        }
        let (s, c) = (node.s, node.c);
        let (c2, s2, cs) = (c * c, s * s, c * s);
        let (xx, yy, zz, xy, xz, yz) = (m[(0, 0)], m[(1, 1)], m[(2, 2)], m[(0, 1)], m[(0, 2)], m[(1, 2)]);
        // RotZ(theta): the x-y block and the (xz, yz) vector turn.
        let cross_term = 2.0 * cs * xy;
        let xx1 = c2 * xx - cross_term + s2 * yy;
        let yy1 = s2 * xx + cross_term + c2 * yy;
        let xy1 = cs * (xx - yy) + (c2 - s2) * xy;
        let xz1 = c * xz - s * yz;
        let yz1 = s * xz + c * yz;
        // RotX(alpha): the y-z block and the (xy, xz) vector turn.
        let (yy2, zz2, yz2, xy2, xz2) = match self.form {
            Form::Zero => (yy1, zz, yz1, xy1, xz1),
            Form::Up => (zz, yy1, -yz1, -xz1, xy1),
            Form::Down => (zz, yy1, -yz1, xz1, -xy1),
            Form::Half => (yy1, zz, yz1, -xy1, -xz1),
            _ => {
                let (ca2, sa2, sca) = (self.ca2, self.sa2, self.sca);
                let cross_term = 2.0 * sca * yz1;
                (
                    ca2 * yy1 - cross_term + sa2 * zz,
                    sa2 * yy1 + cross_term + ca2 * zz,
                    sca * (yy1 - zz) + (ca2 - sa2) * yz1,
                    self.ca * xy1 - self.sa * xz1,
                    self.sa * xy1 + self.ca * xz1,
                )
            }
        };
        Matrix3::new(xx1, xy2, xz2, xy2, yy2, yz2, xz2, yz2, zz2)
    }
}

/// Per-call state of body i (overwritten by each algorithm).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Node {
    /// sin and cos of the total theta of joint i at the current q.
    pub s: f64,
    pub c: f64,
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
    /// Pose of `J_i` in the base frame.
    pub rw: Matrix3<f64>,
    pub pw: Vector3<f64>,
}

impl Node {
    const ZERO: Node = Node {
        s: 0.0,
        c: 1.0,
        p: Vector3::new(0.0, 0.0, 0.0),
        w: Vector3::new(0.0, 0.0, 0.0),
        wd: Vector3::new(0.0, 0.0, 0.0),
        a: Vector3::new(0.0, 0.0, 0.0),
        f: Vector3::new(0.0, 0.0, 0.0),
        n: Vector3::new(0.0, 0.0, 0.0),
        rw: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        pw: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// Reusable buffers and precomputed constants for the dynamics of one robot (Pinocchio's
/// `Data`): build it once with [`DynData::new`], then call [`crate::rnea`],
/// [`crate::crba`], [`crate::coriolis_matrix`], [`crate::gravity`],
/// [`crate::forward_dynamics`], ... as often as needed: they allocate nothing.
///
/// At construction each link's mass, COM and inertia (given in frame i by the robot file)
/// are moved into the joint's motion frame `J_i` (joint axis = z; frame i itself for a
/// modified-DH table), and each joint transform is stored in the canonical form
/// `RotX(alpha) TransX(a) RotZ(theta) TransZ(d)` with the sines and cosines of the
/// constant angles, so the hot loops are 3-vector algebra only (a rotation by it costs 12
/// flops), with one `sin_cos` per revolute joint.
///
/// A `DynData` belongs to the robot it was built from (or to an identical copy, such as
/// one from [`Robot::with_gravity`]: gravity is always read from the robot passed to each
/// call). Using it with a robot of another size is an error
/// ([`DynError::DataMismatch`]); with a different robot of the same size it computes
/// the dynamics of the robot it was built from (DH rows and inertia are read once, at
/// construction), under the other robot's gravity, so don't: debug builds assert it.
#[derive(Debug, Clone)]
pub struct DynData {
    pub(crate) bodies: Vec<Body>,
    pub(crate) nodes: Vec<Node>,
    pub(crate) tau: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    pub(crate) mass: DMatrix<f64>,
    pub(crate) chol: DMatrix<f64>,
    pub(crate) coriolis: DMatrix<f64>,
    /// Per-body world-frame spatial quantities for the Coriolis matrix.
    pub(crate) spatial: Vec<crate::coriolis::WorldBody>,
    /// The joints' armature and friction, with the flags that let the hot paths skip them
    /// (see [`crate::drive`]).
    pub(crate) drives: crate::drive::Drives,
    /// The model it was built from, for the debug-build check that each call's robot is it.
    #[cfg(debug_assertions)]
    model: (Vec<rpr_dh::Placement>, Vec<rpr_dh::Link>, Vec<(f64, rpr_dh::Friction)>),
}

impl DynData {
    /// Precomputes the per-body constants of `robot` and allocates every buffer.
    pub fn new(robot: &Robot) -> DynData {
        let n = robot.dof();
        let chain = robot.motion_chain();
        let mut bodies = Vec::with_capacity(n);
        for (i, joint) in robot.joints().iter().enumerate() {
            let link = &joint.link;
            let (c, ic) = chain.link_in_motion_frame(i, &link.com, &link.inertia);
            let io = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * link.mass;
            let revolute = joint.kind == JointKind::Revolute;
            let (form, sa, ca, r0, p0, theta) = match chain.rows[i] {
                MotionRow::Dh { alpha, a, theta, d } => {
                    let (form, sa, ca) = Form::of_twist(alpha);
                    let r0 = Matrix3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca);
                    (form, sa, ca, r0, Vector3::new(a, -sa * d, ca * d), theta)
                }
                MotionRow::General(p) => {
                    let r0 = *p.rotation.to_rotation_matrix().matrix();
                    (Form::General, 0.0, 1.0, r0, p.translation.vector, 0.0)
                }
            };
            let (st, ct) = theta.sin_cos();
            bodies.push(Body {
                revolute,
                form,
                r0,
                pz: r0.column(2).into_owned(),
                sa,
                ca,
                sa2: sa * sa,
                ca2: ca * ca,
                sca: sa * ca,
                theta,
                st,
                ct,
                p0,
                mass: link.mass,
                h: c * link.mass,
                io: (io + io.transpose()) * 0.5,
            });
        }
        DynData {
            bodies,
            nodes: vec![Node::ZERO; n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
            chol: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            spatial: vec![crate::coriolis::WorldBody::ZERO; n],
            drives: crate::drive::Drives::of(robot),
            #[cfg(debug_assertions)]
            model: (
                robot.placements().to_vec(),
                robot.joints().iter().map(|j| j.link).collect(),
                robot.joints().iter().map(|j| (j.armature, j.friction)).collect(),
            ),
        }
    }

    /// Number of joints of the robot this data was built for.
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

    /// True when some joint has armature or friction (the terms of [`crate::drive`]).
    pub fn has_drive_terms(&self) -> bool {
        self.drives.any
    }

    /// A robot of another size is an error; in debug builds, a robot of the same size with
    /// other placements, links, armature or friction (gravity may differ) is a logic error
    /// and panics.
    pub(crate) fn check(&self, robot: &Robot) -> Result<(), DynError> {
        if robot.dof() != self.bodies.len() {
            return Err(DynError::DataMismatch { built_for: self.bodies.len(), robot: robot.dof() });
        }
        #[cfg(debug_assertions)]
        debug_assert!(
            robot.placements() == self.model.0.as_slice()
                && robot.joints().iter().map(|j| &j.link).eq(self.model.1.iter())
                && robot.joints().iter().map(|j| (j.armature, j.friction)).eq(self.model.2.iter().copied()),
            "rpr-dyn: a DynData was used with a robot ({:?}) other than the one it was built from",
            robot.name()
        );
        Ok(())
    }
}

/// Runs `f` compiled for AVX2 and FMA (x86-64-v3) when the CPU has them (run-time dispatch
/// by `pulp`, which keeps the `unsafe` of `#[target_feature]` inside it; the batch kernels
/// do the same), else as built. `f` must be an `#[inline(always)]` closure whose callees
/// are `#[inline(always)]` too, so that they are compiled inside the dispatched function.
/// The arithmetic is the same on both paths (no fused multiply-adds: Rust does not contract
/// `a * b + c`), so results are bit for bit the same; what changes is the encoding (VEX's
/// three-operand forms need no register copies: about a fifth of the SSE2 build's
/// instructions in CRBA) and the width of the vectorised pairs.
#[inline(always)]
pub(crate) fn with_v3<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return simd.vectorize(f);
    }
    f()
}

/// `by_dof!(n, |k| expr)`: evaluates `expr` with `k` a constant equal to `n` for chains of
/// 1 to 8 joints (so an `#[inline(always)]` loop over slices of length `k`
/// is compiled for that length: no bounds checks, short loops unrolled), else with `k = n`.
macro_rules! by_dof {
    ($n:expr, |$k:ident| $body:expr) => {
        match $n {
            1 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 1;
                $body
            }
            2 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 2;
                $body
            }
            3 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 3;
                $body
            }
            4 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 4;
                $body
            }
            5 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 5;
                $body
            }
            6 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 6;
                $body
            }
            7 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 7;
                $body
            }
            8 => {
                #[allow(non_upper_case_globals)]
                const $k: usize = 8;
                $body
            }
            $k => $body,
        }
    };
}
pub(crate) use by_dof;

/// Fills `s`, `c`, `p` of every node for joint vector `q` (lengths already checked):
/// one [`rpr_dh::trig::sin_cos`] per revolute joint.
#[inline(always)]
pub(crate) fn place(ws: &mut DynData, q: &[f64]) {
    place_in(&ws.bodies, &mut ws.nodes, q);
}

/// [`place`] on slices of bodies and nodes.
#[inline(always)]
pub(crate) fn place_in(bodies: &[Body], nodes: &mut [Node], q: &[f64]) {
    for ((node, b), &qi) in nodes.iter_mut().zip(bodies).zip(q) {
        if b.revolute {
            let (s, c) = rpr_dh::trig::sin_cos(b.theta + qi);
            node.s = s;
            node.c = c;
            node.p = b.p0;
        } else {
            node.s = b.st;
            node.c = b.ct;
            node.p = b.p0 + b.pz * qi;
        }
    }
}

/// Fills the world poses `rw`, `pw` (call [`place`] first).
#[inline]
pub(crate) fn place_world(ws: &mut DynData) {
    let mut rw = Matrix3::identity();
    let mut pw = Vector3::zeros();
    for (node, b) in ws.nodes.iter_mut().zip(&ws.bodies) {
        pw += rw * node.p;
        rw *= b.rot_matrix(node);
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
