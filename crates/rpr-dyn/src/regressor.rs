//! The joint torque regressor: the dynamics written linear in the inertial parameters,
//!
//! ```text
//! tau = Y(q, qd, qdd) · pi,     Y: n × p,  pi: p = 10 n (+ n per enabled joint term)
//! ```
//!
//! # The parameter vector `pi`
//!
//! Ten *standard* parameters per link, link 1 first, in Pinocchio's ordering
//! (`Inertia::toDynamicParameters`), all in link frame i of the robot file (the frame in
//! which `[joint.link]` gives the COM and inertia):
//!
//! | offset | name (link i) | quantity | unit |
//! |---|---|---|---|
//! | 0 | `mi` | mass `m` | kg |
//! | 1, 2, 3 | `mi*cxi`, `mi*cyi`, `mi*czi` | first moment `h = m c` | kg m |
//! | 4..10 | `Ixxi`, `Ixyi`, `Iyyi`, `Ixzi`, `Iyzi`, `Izzi` | inertia about the *origin* of frame i, `I_o = I_c + m (|c|² E − c cᵀ)` | kg m² |
//!
//! The products of inertia are the tensor's own entries (`Ixy = −∫ x y dm`, as in URDF,
//! Pinocchio and the robot file). After the `10 n` link parameters come the optional
//! per-joint terms chosen by [`RegressorOptions`], each a block of `n` (joint 1 first), in
//! this order: viscous friction `fvj` (`tau_j += fv_j qd_j`, N m s/rad or N s/m), Coulomb
//! friction `fcj` (`tau_j += fc_j sign(qd_j)`, with `sign(0) = 0`; N m or N), motor or
//! armature inertia `Iaj` (`tau_j += Ia_j qdd_j`, kg m² or kg): the robot file's
//! `friction.viscous`, `friction.coulomb` and `armature` ([`parameters`] reads the whole
//! vector, [`set_parameters`] writes it back; `rnea` includes the three terms, so
//! `Y(ALL) · parameters(robot, ALL) = rnea`).
//!
//! # Algorithm
//!
//! The body forces are linear in the parameters: for body i, with `w`, `wd` its angular
//! velocity and acceleration and `a` its origin's acceleration (gravity included as the
//! base acceleration `−g`), all in frame i,
//!
//! ```text
//! f_i = m a + wd × h + w × (w × h)
//! n_i = I_o wd + w × (I_o w) + h × a          (moment about the origin of frame i)
//! ```
//!
//! and `tau_j = Σ_{i ≥ j} s_j^(i) · (n_i, f_i)`, where `s_j^(i) = (sw, sv)` is joint j's
//! unit motion (revolute: `(z_j, 0)`; prismatic: `(0, z_j)`) carried out to frame i as a
//! spatial motion vector (`sw' = Rᵀ sw`, `sv' = Rᵀ (sv + sw × p)` per joint). So the
//! entries of `Y` in row j, link i's block, are
//!
//! ```text
//! m:    sv · a
//! h:    sv × wd + (sv · w) w − |w|² sv + a × sw
//! I_o:  the coefficients of sw ᵀ I_o wd + (sw × w)ᵀ I_o w
//! ```
//!
//! One outward pass gives `w`, `wd`, `a` (the RNEA's kinematics, without its body
//! forces), from which each link's coefficients above are made once (`M`, `a`, and the six
//! vectors of the `I_o` entries: 30 numbers); then for each joint j its motion is carried
//! outward through the links after it: `n (n − 1) / 2` transforms of one spatial vector
//! (about 25 flops each) and as many 10-entry blocks (about 60 flops each, as short
//! vector multiply-adds); the block of a joint's own link is read off the coefficients.
//! Chains of up to 8 joints run a copy compiled for their length, under the AVX2 + FMA
//! dispatch of the RNEA (no fused multiply-adds: the arithmetic is the same either way).
//! Pinocchio's
//! `computeJointTorqueRegressor` instead carries each body's 6 × 10 force regressor
//! inward (ten spatial force transforms per pair); the result is the same matrix
//! (`scripts/check-peers.sh` compares them on imported URDFs).
//!
//! [`regressor`] fills a caller-owned row-major buffer and allocates nothing;
//! [`regressor_into`] fills any faer matrix view (a block of rows of a stacked
//! identification matrix, for example); [`regressor_alloc`] returns a new matrix.
//! [`standard_parameters`] reads `pi` from a robot, [`set_standard_parameters`] writes it
//! back, [`parameter_names`] names each column.

use faer::MatMut;
use nalgebra::{DMatrix, Matrix3, Vector3};
use rpr_dh::{Link, Robot, check_len};

use crate::DynError;
use crate::data::{DynData, by_dof, cross, place_in, with_v3};
pub use crate::drive::{parameters, set_parameters};
use crate::rnea::{check, outward_with};

/// Standard inertial parameters per link.
pub const LINK_PARAMETERS: usize = 10;

/// The short names of a link's ten parameters, in order (`m`, first moments, inertia).
pub const LINK_PARAMETER_NAMES: [&str; LINK_PARAMETERS] =
    ["m", "m*cx", "m*cy", "m*cz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz"];

/// Which optional per-joint terms the regressor has columns for (after the `10 n` link
/// parameters, in the order viscous, Coulomb, armature; see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RegressorOptions {
    /// Viscous friction `fv_j qd_j`.
    pub viscous: bool,
    /// Coulomb friction `fc_j sign(qd_j)`.
    pub coulomb: bool,
    /// Motor (armature) inertia `Ia_j qdd_j`.
    pub armature: bool,
}

/// One of the optional per-joint terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointTerm {
    /// Viscous friction, `fv qd`.
    Viscous,
    /// Coulomb friction, `fc sign(qd)`.
    Coulomb,
    /// Armature inertia, `Ia qdd`.
    Armature,
}

impl JointTerm {
    /// The parameter's name prefix: `"fv"`, `"fc"`, `"Ia"`.
    pub fn prefix(self) -> &'static str {
        match self {
            JointTerm::Viscous => "fv",
            JointTerm::Coulomb => "fc",
            JointTerm::Armature => "Ia",
        }
    }
}

impl RegressorOptions {
    /// The rigid-body regressor only (`p = 10 n`).
    pub const RIGID: RegressorOptions = RegressorOptions { viscous: false, coulomb: false, armature: false };
    /// Friction (viscous and Coulomb) but no armature.
    pub const FRICTION: RegressorOptions = RegressorOptions { viscous: true, coulomb: true, armature: false };
    /// Every optional term.
    pub const ALL: RegressorOptions = RegressorOptions { viscous: true, coulomb: true, armature: true };

    /// The enabled joint terms, in column order.
    pub fn terms(self) -> impl Iterator<Item = JointTerm> {
        [
            (self.viscous, JointTerm::Viscous),
            (self.coulomb, JointTerm::Coulomb),
            (self.armature, JointTerm::Armature),
        ]
        .into_iter()
        .filter_map(|(on, t)| on.then_some(t))
    }

    /// Number of enabled per-joint terms (0 to 3).
    pub fn joint_terms(self) -> usize {
        self.viscous as usize + self.coulomb as usize + self.armature as usize
    }

    /// Number of columns `p` for a chain of `dof` joints: `dof (10 + joint_terms)`.
    pub fn columns(self, dof: usize) -> usize {
        dof * (LINK_PARAMETERS + self.joint_terms())
    }

    /// The column of `term` for joint `j` (0-based), if that term is enabled.
    pub fn column(self, dof: usize, term: JointTerm, j: usize) -> Option<usize> {
        let block = self.terms().position(|t| t == term)?;
        Some(dof * (LINK_PARAMETERS + block) + j)
    }
}

/// Link frame i in the motion frame `J_i`: rotation and origin.
#[derive(Debug, Clone, Copy)]
struct Post {
    r: Matrix3<f64>,
    p: Vector3<f64>,
}

/// Link i's body regressor at the current state: its ten entries of `Y` for a joint
/// motion `(sw, sv)` seen in link frame i (module docs) are
///
/// ```text
/// m:    a · sv
/// h:    M sv + a × sw,     M = −[wd×] + w wᵀ − |w|² E   (M sv = sv × wd + w × (w × sv))
/// I_o:  k_c · sw,          c = xx, xy, yy, xz, yz, zz
/// ```
///
/// with `k_c = E_c wd + w × (E_c w)` (`E_c` the symmetric unit tensor of entry c), since
/// `sw ᵀ I_o wd + (sw × w)ᵀ I_o w = sw · (I_o wd + w × (I_o w))`. Made once per link, used
/// by every joint at or before it. Stored by columns (the coefficients of each component
/// of `sv` and `sw`), so that a block is a few short vector multiply-adds.
#[derive(Debug, Clone, Copy)]
struct Coef {
    /// Entries `m, h` (0..4): the coefficients of `sv.x`, `sv.y`, `sv.z`.
    v: [[f64; 4]; 3],
    /// Entries `m, h` (0..4): the coefficients of `sw.x`, `sw.y`, `sw.z` (`[a×]`; none in `m`).
    w: [[f64; 4]; 3],
    /// Entries `I_o` (4..10): the coefficients of `sw.x`, `sw.y`, `sw.z`.
    i: [[f64; 6]; 3],
}

impl Coef {
    const ZERO: Coef = Coef { v: [[0.0; 4]; 3], w: [[0.0; 4]; 3], i: [[0.0; 6]; 3] };

    /// From the link's angular velocity `w`, angular acceleration `wd` and origin
    /// acceleration `a` (gravity included), all in link frame i.
    #[inline(always)]
    fn new(w: &Vector3<f64>, wd: &Vector3<f64>, a: &Vector3<f64>) -> Coef {
        let (xx, yy, zz) = (w.x * w.x, w.y * w.y, w.z * w.z);
        let (xy, xz, yz) = (w.x * w.y, w.x * w.z, w.y * w.z);
        // Columns of M (row r of column c: M_rc), behind a's component for m.
        let v = [
            [a.x, -(yy + zz), xy - wd.z, xz + wd.y],
            [a.y, xy + wd.z, -(xx + zz), yz - wd.x],
            [a.z, xz - wd.y, yz + wd.x, -(xx + yy)],
        ];
        // Columns of [a×].
        let cw = [[0.0, 0.0, a.z, -a.y], [0.0, -a.z, 0.0, a.x], [0.0, a.y, -a.x, 0.0]];
        // Component c of k_xx, k_xy, k_yy, k_xz, k_yz, k_zz.
        let i = [
            [wd.x, wd.y - xz, -yz, wd.z + xy, yy - zz, yz],
            [xz, wd.x + yz, wd.y, zz - xx, wd.z - xy, -xz],
            [-xy, xx - yy, xy, wd.x - yz, wd.y + xz, wd.z],
        ];
        Coef { v, w: cw, i }
    }

    /// [`Coef::block`] of the link's own joint when link frame i is `J_i`: `(sw, sv) = (z, 0)`
    /// (revolute) or `(0, z)` (prismatic), the products with 0 and 1 left out.
    #[inline(always)]
    fn own(&self, revolute: bool) -> [f64; LINK_PARAMETERS] {
        let mut out = [0.0; LINK_PARAMETERS];
        if revolute {
            out[..4].copy_from_slice(&self.w[2]);
            out[4..].copy_from_slice(&self.i[2]);
        } else {
            out[..4].copy_from_slice(&self.v[2]);
        }
        out
    }

    /// The ten entries for the joint motion `(sw, sv)` in link frame i.
    #[inline(always)]
    fn block(&self, sw: &Vector3<f64>, sv: &Vector3<f64>) -> [f64; LINK_PARAMETERS] {
        let (v, w, i) = (&self.v, &self.w, &self.i);
        let mut out = [0.0; LINK_PARAMETERS];
        for l in 0..4 {
            out[l] = (v[0][l] * sv.x + v[1][l] * sv.y + v[2][l] * sv.z)
                + (w[0][l] * sw.x + w[1][l] * sw.y + w[2][l] * sw.z);
        }
        for l in 0..6 {
            out[4 + l] = i[0][l] * sw.x + i[1][l] * sw.y + i[2][l] * sw.z;
        }
        out
    }
}

/// The caller-owned scratch data of [`regressor`]: a [`DynData`] (geometry and the
/// outward pass's buffers), the constant placement of each link frame in its joint's
/// motion frame, and the per-link body regressors. Build it once per robot; the regressor
/// then allocates nothing.
#[derive(Debug, Clone)]
pub struct RegressorData {
    dynamics: DynData,
    post: Vec<Option<Post>>,
    coef: Vec<Coef>,
    /// One row of `Y` (the longest, every joint term on), for [`regressor_into`].
    row: Vec<f64>,
}

impl RegressorData {
    /// Precomputes the constants of `robot`.
    pub fn new(robot: &Robot) -> RegressorData {
        let post: Vec<_> = robot
            .motion_chain()
            .to_frame
            .iter()
            .map(|t| {
                t.map(|t| Post { r: *t.rotation.to_rotation_matrix().matrix(), p: t.translation.vector })
            })
            .collect();
        let n = post.len();
        RegressorData {
            dynamics: DynData::new(robot),
            post,
            coef: vec![Coef::ZERO; n],
            row: vec![0.0; RegressorOptions::ALL.columns(n)],
        }
    }

    /// Number of joints of the robot this data was built for.
    pub fn dof(&self) -> usize {
        self.post.len()
    }
}

/// Where the regressor's rows go: [`fill`] writes row j into `row(j)` (`p` entries),
/// then calls `done(j)`.
trait Sink {
    fn row(&mut self, j: usize) -> &mut [f64];
    fn done(&mut self, j: usize);
}

/// A row-major `n × p` buffer, written in place.
struct RowMajor<'a> {
    y: &'a mut [f64],
    p: usize,
}

impl Sink for RowMajor<'_> {
    #[inline(always)]
    fn row(&mut self, j: usize) -> &mut [f64] {
        &mut self.y[j * self.p..(j + 1) * self.p]
    }

    #[inline(always)]
    fn done(&mut self, _: usize) {}
}

/// A faer view of any strides, each row made in a scratch row and then copied.
struct Strided<'a, 'r> {
    y: MatMut<'a, f64>,
    row: &'r mut [f64],
}

impl Sink for Strided<'_, '_> {
    #[inline(always)]
    fn row(&mut self, _: usize) -> &mut [f64] {
        let p = self.y.ncols();
        &mut self.row[..p]
    }

    #[inline(always)]
    fn done(&mut self, j: usize) {
        for (c, v) in self.row[..self.y.ncols()].iter().enumerate() {
            self.y[(j, c)] = *v;
        }
    }
}

/// The joint torque regressor `Y(q, qd, qdd)` (`tau = Y pi`, see the [module docs](self)
/// for the order of `pi`) into `y`, **row-major**: `y[j * p + k] = Y[j, k]`, with
/// `p = opts.columns(n)` and `y.len() = n p`. Gravity is the robot file's. Allocates
/// nothing.
///
/// ```
/// use rpr_dyn::regressor::*;
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = RegressorData::new(&robot);
/// let (q, qd, qdd) = ([0.3, 2.0, -0.2], [0.1, 0.2, 0.3], [1.0, 0.0, -1.0]);
/// let p = RegressorOptions::RIGID.columns(3);
/// let mut y = vec![0.0; 3 * p];
/// regressor(&robot, &mut ws, RegressorOptions::RIGID, &q, &qd, &qdd, &mut y)?;
/// let pi = standard_parameters(&robot);
/// let tau = rpr_dyn::rnea_alloc(&robot, &q, &qd, &qdd)?;
/// for j in 0..3 {
///     let yp: f64 = (0..p).map(|k| y[j * p + k] * pi[k]).sum();
///     assert!((yp - tau[j]).abs() < 1e-12);
/// }
/// # Ok::<(), rpr_dyn::DynError>(())
/// ```
pub fn regressor(
    robot: &Robot,
    ws: &mut RegressorData,
    opts: RegressorOptions,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    y: &mut [f64],
) -> Result<(), DynError> {
    let p = opts.columns(robot.dof());
    check_len("regressor buffer (n × p)", robot.dof() * p, y.len())?;
    run(robot, ws, opts, q, qd, qdd, &mut RowMajor { y, p })
}

/// [`regressor`] into any `n × p` faer matrix view (any strides; for example rows
/// `s n .. (s + 1) n` of a stacked identification matrix). Allocates nothing.
pub fn regressor_into(
    robot: &Robot,
    ws: &mut RegressorData,
    opts: RegressorOptions,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    y: MatMut<'_, f64>,
) -> Result<(), DynError> {
    let n = robot.dof();
    check_len("regressor rows", n, y.nrows())?;
    check_len("regressor columns", opts.columns(n), y.ncols())?;
    // Taken out for the call (no allocation) so that the sink and the rest of `ws` can be
    // borrowed apart.
    let mut row = std::mem::take(&mut ws.row);
    let done = run(robot, ws, opts, q, qd, qdd, &mut Strided { y, row: &mut row });
    ws.row = row;
    done
}

/// The allocating twin of [`regressor`]: `Y` as a new `n × p` matrix.
pub fn regressor_alloc(
    robot: &Robot,
    opts: RegressorOptions,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<DMatrix<f64>, DynError> {
    let mut ws = RegressorData::new(robot);
    let n = robot.dof();
    let p = opts.columns(n);
    let mut y = vec![0.0; n * p];
    regressor(robot, &mut ws, opts, q, qd, qdd, &mut y)?;
    Ok(DMatrix::from_row_slice(n, p, &y))
}

/// Checks the joint vectors and the `RegressorData`, then fills `out` (its shape checked by the
/// caller), under the robot's gravity.
fn run<S: Sink>(
    robot: &Robot,
    ws: &mut RegressorData,
    opts: RegressorOptions,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    out: &mut S,
) -> Result<(), DynError> {
    check(robot, &ws.dynamics, q, qd, qdd)?;
    let a0 = -robot.motion_chain().gravity;
    with_v3(
        #[inline(always)]
        || fill(ws, opts, q, qd, qdd, a0, out),
    );
    Ok(())
}

/// The whole regressor into `out` (lengths checked). Chains of up to 8 joints run a copy
/// compiled for their length.
#[inline(always)]
fn fill<S: Sink>(
    ws: &mut RegressorData,
    opts: RegressorOptions,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    a0: Vector3<f64>,
    out: &mut S,
) {
    let n = ws.post.len();
    let RegressorData { dynamics, post, coef, .. } = ws;
    let DynData { bodies, nodes, .. } = dynamics;
    by_dof!(n, |k| {
        let (bodies, nodes, post, coef) = (&bodies[..k], &mut nodes[..k], &post[..k], &mut coef[..k]);
        place_in(bodies, nodes, &q[..k]);
        // The kinematics only (w, wd, a in J_i): the regressor needs no body forces.
        outward_with::<true, true>(
            bodies,
            nodes,
            &qd[..k],
            &qdd[..k],
            a0,
            #[inline(always)]
            |_, node, w, wd, a| {
                node.w = *w;
                node.wd = *wd;
                node.a = *a;
            },
        );
        // Each link's body regressor, in its own frame.
        for ((c, node), post) in coef.iter_mut().zip(nodes.iter()).zip(post) {
            *c = match post {
                None => Coef::new(&node.w, &node.wd, &node.a),
                Some(t) => {
                    let a = node.a + cross(&node.wd, &t.p) + cross(&node.w, &cross(&node.w, &t.p));
                    Coef::new(&t.r.tr_mul(&node.w), &t.r.tr_mul(&node.wd), &t.r.tr_mul(&a))
                }
            };
        }
        for j in 0..k {
            let row = out.row(j);
            let (links, terms) = row.split_at_mut(LINK_PARAMETERS * k);
            // Y[j, link i] = 0 for i < j: a joint carries only the links after it.
            let (before, blocks) = links.split_at_mut(LINK_PARAMETERS * j);
            before.fill(0.0);
            // Joint j's unit motion, carried out link by link (in J_i, then link frame i).
            let z = Vector3::new(0.0, 0.0, 1.0);
            let (mut sw, mut sv) =
                if bodies[j].revolute { (z, Vector3::zeros()) } else { (Vector3::zeros(), z) };
            let mut links = blocks
                .chunks_exact_mut(LINK_PARAMETERS)
                .zip(&coef[j..])
                .zip(&nodes[j..])
                .zip(&bodies[j..])
                .zip(&post[j..]);
            if let Some(((((block, c), _), body), post)) = links.next() {
                block.copy_from_slice(&match post {
                    None => c.own(body.revolute),
                    Some(t) => c.block(&t.r.tr_mul(&sw), &t.r.tr_mul(&(sv + cross(&sw, &t.p)))),
                });
            }
            for ((((block, c), node), body), post) in links {
                let v = sv + cross(&sw, &node.p);
                [sw, sv] = body.rot_t_n(node, [&sw, &v]);
                block.copy_from_slice(&match post {
                    None => c.block(&sw, &sv),
                    Some(t) => c.block(&t.r.tr_mul(&sw), &t.r.tr_mul(&(sv + cross(&sw, &t.p)))),
                });
            }
            let mut col = 0;
            for (on, v) in [
                (opts.viscous, qd[j]),
                (opts.coulomb, rpr_dh::Friction::sign(qd[j])),
                (opts.armature, qdd[j]),
            ] {
                if on {
                    let block = &mut terms[col..col + k];
                    block.fill(0.0);
                    block[j] = v;
                    col += k;
                }
            }
            out.done(j);
        }
    });
}

/// A link's ten standard parameters (module docs): `[m, m c, I_o (xx, xy, yy, xz, yz, zz)]`
/// in frame i.
pub fn link_parameters(link: &Link) -> [f64; LINK_PARAMETERS] {
    let h = link.com * link.mass;
    let io = link.inertia_about_origin();
    [link.mass, h.x, h.y, h.z, io[(0, 0)], io[(0, 1)], io[(1, 1)], io[(0, 2)], io[(1, 2)], io[(2, 2)]]
}

/// The link of ten standard parameters: `c = h / m`, `I_c = I_o − m (|c|² E − c cᵀ)`.
/// A zero mass needs a zero first moment (then `I_c = I_o`). Does not check that the
/// inertia is positive semi-definite ([`set_standard_parameters`] does, through the robot's
/// validation).
pub fn link_from_parameters(p: &[f64; LINK_PARAMETERS]) -> Result<Link, DynError> {
    let m = p[0];
    let h = Vector3::new(p[1], p[2], p[3]);
    let io = Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
    if let Some(k) = p.iter().position(|v| !v.is_finite()) {
        return Err(DynError::InvalidParameter {
            name: LINK_PARAMETER_NAMES[k].to_string(),
            value: p[k],
            rule: "must be finite",
        });
    }
    if m < 0.0 {
        return Err(DynError::InvalidParameter { name: "m".into(), value: m, rule: "a mass must be >= 0" });
    }
    if m == 0.0 {
        if let Some(k) = (1..4).find(|&k| p[k] != 0.0) {
            return Err(DynError::InvalidParameter {
                name: LINK_PARAMETER_NAMES[k].to_string(),
                value: p[k],
                rule: "a massless link has no first moment (must be 0 when m = 0)",
            });
        }
        return Ok(Link { mass: 0.0, com: Vector3::zeros(), inertia: io });
    }
    let c = h / m;
    let ic = io - (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
    Ok(Link { mass: m, com: c, inertia: (ic + ic.transpose()) * 0.5 })
}

/// The standard parameters of the robot file, `10 n` entries (module docs); [`parameters`]
/// appends the joint terms' values for a regressor with [`RegressorOptions`].
pub fn standard_parameters(robot: &Robot) -> Vec<f64> {
    robot.joints().iter().flat_map(|j| link_parameters(&j.link)).collect()
}

/// A copy of `robot` whose links have the standard parameters `pi` (exactly `10 n`
/// entries: pass `&pi[..10 * n]` for a vector with joint terms). The copy is validated as
/// a robot file is (a negative mass or an inertia that is not positive semi-definite is an
/// error naming the joint).
pub fn set_standard_parameters(robot: &Robot, pi: &[f64]) -> Result<Robot, DynError> {
    let n = robot.dof();
    check_len("standard parameters (10 n)", LINK_PARAMETERS * n, pi.len())?;
    let mut joints = robot.joints().to_vec();
    for (i, joint) in joints.iter_mut().enumerate() {
        let mut p = [0.0; LINK_PARAMETERS];
        p.copy_from_slice(&pi[LINK_PARAMETERS * i..LINK_PARAMETERS * (i + 1)]);
        joint.link = link_from_parameters(&p).map_err(|e| match e {
            DynError::InvalidParameter { name, value, rule } => {
                let k = LINK_PARAMETER_NAMES.iter().position(|s| *s == name).unwrap_or(0);
                let name = format!("{} (joint {:?})", standard_name(i + 1, k), joint.name);
                DynError::InvalidParameter { name, value, rule }
            }
            e => e,
        })?;
    }
    Ok(robot.with_joints(joints)?)
}

/// The name of each of the `opts.columns(n)` parameters: `m1`, `m1*cx1`, …, `Izz1`, `m2`,
/// …, then `fv1`…, `fc1`…, `Ia1`… for the enabled joint terms (1-based link and joint
/// numbers).
pub fn parameter_names(dof: usize, opts: RegressorOptions) -> Vec<String> {
    let mut names = Vec::with_capacity(opts.columns(dof));
    for i in 1..=dof {
        names.extend((0..LINK_PARAMETERS).map(|k| standard_name(i, k)));
    }
    for t in opts.terms() {
        names.extend((1..=dof).map(|j| format!("{}{j}", t.prefix())));
    }
    names
}

/// The name of parameter `k` (0..10) of link `i` (1-based): `m2`, `m2*cx2`, `Ixx2`, ...
fn standard_name(i: usize, k: usize) -> String {
    match k {
        0 => format!("m{i}"),
        1..=3 => format!("m{i}*c{}{i}", ["x", "y", "z"][k - 1]),
        _ => format!("{}{i}", LINK_PARAMETER_NAMES[k]),
    }
}
