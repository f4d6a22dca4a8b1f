//! The Coriolis matrix `C(q, qd)`, exact, with the Christoffel property: `Mdot - 2C` is
//! skew-symmetric and `C(q, qd) qd = V(q, qd)`.
//!
//! # Method
//!
//! The factorisation of Echeandia & Wensing ("Numerical methods to compute the Coriolis
//! matrix and Christoffel symbols for rigid-body systems", J. Comput. Nonlinear Dyn. 2021),
//! the same one Pinocchio's `computeCoriolisMatrix` evaluates. Everything is expressed in
//! the base frame as 6-D spatial vectors about the base origin: motion `(w, v)`, force
//! `(n, f)`. With `S_j` the axis of joint j, `V_l` the velocity of body l, `Sd_j = V_j × S_j`
//! and `I_l` the spatial inertia of body l,
//!
//! ```text
//! C = Σ_l J_lᵀ (B_l J_l + I_l Jd_l),   J_l = [S_1 … S_l 0 …],   Jd_l = [Sd_1 … Sd_l 0 …]
//! B_l U = ½ [ V_l ×* (I_l U) − I_l (V_l × U) + U ×* (I_l V_l) ]
//! ```
//!
//! so `C_jk = S_jᵀ Σ_{l ≥ max(j,k)} (B_l S_k + I_l Sd_k)`, accumulated from the tip for
//! each column k: O(n²) operations on 3-vectors, no finite differences and no duals.
//! `B_l + B_lᵀ = V_l ×* I_l − I_l V_l× = d/dt I_l`, hence
//! `Mdot − 2C = Σ_l (Jd_lᵀ I_l J_l − J_lᵀ I_l Jd_l) − J_lᵀ (I_l V_l)×̄* J_l`, which is
//! skew-symmetric; and `B_l V_l = V_l ×* I_l V_l`, hence `C qd = V`.
//!
//! This was chosen over pushing dual numbers through the CRBA (dM/dq_k, then the
//! Christoffel symbols) because it costs O(n²) instead of O(n⁴), needs no second,
//! generic copy of the CRBA, and gives the same matrix: both are the Christoffel
//! factorisation `C_ij = Σ_k Γ_ijk qd_k`, which is the unique C linear in qd built from
//! the symbols, and the tests check the skew property and `C qd = V` on random robots.

use nalgebra::{DMatrix, Matrix3, Vector3};
use rpr_dh::{Robot, check_len};

use crate::DynError;
use crate::data::{DynData, cross, place, place_world};

/// World-frame spatial data of one body, for the Coriolis matrix.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WorldBody {
    /// Joint axis as a unit twist: angular and linear parts.
    sw: Vector3<f64>,
    sv: Vector3<f64>,
    /// Body velocity.
    vw: Vector3<f64>,
    vv: Vector3<f64>,
    /// Time derivative of the joint axis, `V × S`.
    dw: Vector3<f64>,
    dv: Vector3<f64>,
    /// Spatial inertia about the base origin: mass, first moment, inertia tensor.
    m: f64,
    h: Vector3<f64>,
    i: Matrix3<f64>,
    /// Momentum `I V`: angular (about the base origin) and linear.
    pn: Vector3<f64>,
    pf: Vector3<f64>,
}

impl WorldBody {
    pub(crate) const ZERO: WorldBody = WorldBody {
        sw: Vector3::new(0.0, 0.0, 0.0),
        sv: Vector3::new(0.0, 0.0, 0.0),
        vw: Vector3::new(0.0, 0.0, 0.0),
        vv: Vector3::new(0.0, 0.0, 0.0),
        dw: Vector3::new(0.0, 0.0, 0.0),
        dv: Vector3::new(0.0, 0.0, 0.0),
        m: 0.0,
        h: Vector3::new(0.0, 0.0, 0.0),
        i: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        pn: Vector3::new(0.0, 0.0, 0.0),
        pf: Vector3::new(0.0, 0.0, 0.0),
    };

    /// `I (w, v)` = `(I w + h × v, m v − h × w)`.
    #[inline(always)]
    fn apply(&self, w: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (self.i * w + cross(&self.h, v), v * self.m - cross(&self.h, w))
    }
}

/// `(w, v) ×* (n, f) = (w × n + v × f, w × f)`.
#[inline(always)]
fn cross_force(
    w: &Vector3<f64>,
    v: &Vector3<f64>,
    n: &Vector3<f64>,
    f: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    (cross(w, n) + cross(v, f), cross(w, f))
}

/// The Coriolis matrix `C(q, qd)` (n×n; entry units: N m s/rad, N s/m, ...) into the
/// `DynData`. Satisfies `C qd = V = RNEA(q, qd, 0) - G` and `Mdot - 2C` skew-symmetric.
/// Allocates nothing.
///
/// ```
/// use rpr_dyn::{DynData, coriolis_matrix, velocity_terms};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = DynData::new(&robot);
/// let (q, qd) = ([0.3, 2.0, -0.4], [0.5, -0.2, 1.0]);
/// let c = coriolis_matrix(&robot, &mut ws, &q, &qd).unwrap().clone();
/// let v = velocity_terms(&robot, &mut ws, &q, &qd).unwrap();
/// let cqd = &c * nalgebra::DVector::from_column_slice(&qd);
/// assert!((0..3).all(|i| (cqd[i] - v[i]).abs() < 1e-12));
/// ```
pub fn coriolis_matrix<'w>(
    robot: &Robot,
    ws: &'w mut DynData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'w DMatrix<f64>, DynError> {
    ws.check(robot)?;
    let n = robot.dof();
    check_len("q", n, q.len())?;
    check_len("qd", n, qd.len())?;
    place(ws, q);
    place_world(ws);
    let mut vw = Vector3::zeros();
    let mut vv = Vector3::zeros();
    for i in 0..n {
        let node = &ws.nodes[i];
        let b = &ws.bodies[i];
        let wb = &mut ws.spatial[i];
        let z = node.rw.column(2).into_owned();
        let p = node.pw;
        if b.revolute {
            wb.sw = z;
            wb.sv = cross(&p, &z);
        } else {
            wb.sw = Vector3::zeros();
            wb.sv = z;
        }
        vw += wb.sw * qd[i];
        vv += wb.sv * qd[i];
        wb.vw = vw;
        wb.vv = vv;
        // V × S = (w × s_w, w × s_v + v × s_w)
        wb.dw = cross(&vw, &wb.sw);
        wb.dv = cross(&vw, &wb.sv) + cross(&vv, &wb.sw);
        // Inertia about the base origin, in base axes.
        let r = node.rw;
        let hr = r * b.h;
        let io = r * b.io * r.transpose();
        let hp = hr.dot(&p);
        let shift = Matrix3::identity() * (2.0 * hp + b.mass * p.norm_squared())
            - (p * hr.transpose() + hr * p.transpose())
            - p * p.transpose() * b.mass;
        wb.m = b.mass;
        wb.h = hr + p * b.mass;
        wb.i = io + shift;
        let (pn, pf) = wb.apply(&vw, &vv);
        wb.pn = pn;
        wb.pf = pf;
    }
    let c = &mut ws.coriolis;
    let sp = &ws.spatial;
    for k in 0..n {
        let (sw, sv) = (sp[k].sw, sp[k].sv);
        let (dw, dv) = (sp[k].dw, sp[k].dv);
        let mut an = Vector3::zeros();
        let mut af = Vector3::zeros();
        for j in (k..n).rev() {
            let l = &sp[j];
            // B_l S_k + I_l Sd_k = ½ V ×* (I S) + I (Sd − ½ V × S) + ½ S ×* (I V)
            let (isn, isf) = l.apply(&sw, &sv);
            let (x1n, x1f) = cross_force(&l.vw, &l.vv, &isn, &isf);
            let uw = dw - cross(&l.vw, &sw) * 0.5;
            let uv = dv - (cross(&l.vw, &sv) + cross(&l.vv, &sw)) * 0.5;
            let (x2n, x2f) = l.apply(&uw, &uv);
            let (x3n, x3f) = cross_force(&sw, &sv, &l.pn, &l.pf);
            an += (x1n + x3n) * 0.5 + x2n;
            af += (x1f + x3f) * 0.5 + x2f;
            c[(j, k)] = l.sw.dot(&an) + l.sv.dot(&af);
        }
        for j in 0..k {
            c[(j, k)] = sp[j].sw.dot(&an) + sp[j].sv.dot(&af);
        }
    }
    Ok(&ws.coriolis)
}

/// The allocating twin of [`coriolis_matrix`].
pub fn coriolis_matrix_alloc(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<DMatrix<f64>, DynError> {
    let mut ws = DynData::new(robot);
    Ok(coriolis_matrix(robot, &mut ws, q, qd)?.clone())
}
