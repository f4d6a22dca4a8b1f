//! The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm (CRBA;
//! Featherstone, *Rigid Body Dynamics Algorithms*, §6.2).
//!
//! Inward, each body's composite inertia (mass `m`, first moment `h`, inertia about the
//! origin `I`, in its motion frame `J_i`) is moved into the parent's frame with
//! `R`, `p` (rotation and origin of `J_i` in `J_{i-1}`):
//!
//! ```text
//! h' = R h + m p
//! I' = R I Rᵀ + 2 (h_r·p) E − (p h_rᵀ + h_r pᵀ) + m (|p|² E − p pᵀ),   h_r = R h
//! ```
//!
//! Then for each joint i the spatial force `F = I^c_i S_i` (revolute `S = (z, 0)`:
//! `n = I z`, `f = z × h`; prismatic `S = (0, z)`: `n = h × z`, `f = m z`) gives
//! `M_ii = S_i·F`, and is carried inward (`f' = R f`, `n' = R n + p × f'`) to give
//! `M_ji = S_j·F` for j < i. Both triangles are filled.

use nalgebra::{DMatrix, Matrix3, Vector3};
use rpr_dh::{Robot, check_len};

use crate::DynError;
use crate::data::{Body, DynData, Node, cross, place, with_v3};

/// The mass matrix `M(q)` (n×n, symmetric positive definite for a chain whose every
/// sub-chain has mass; entries in kg, kg m, kg m^2) into the `DynData`, with the joints'
/// armature `Ia` on its diagonal (as Pinocchio's `crba`; [`crate::drive`]). Allocates nothing.
///
/// ```
/// use rpr_dyn::{DynData, crba};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = DynData::new(&robot);
/// let m = crba(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
/// // M22 = m2 + m3 = 2 kg; M33 = m3 l3^2 / 3.
/// assert!((m[(1, 1)] - 2.0).abs() < 1e-12);
/// assert!((m[(2, 2)] - 0.64 / 3.0).abs() < 1e-12);
/// ```
pub fn crba<'w>(robot: &Robot, ws: &'w mut DynData, q: &[f64]) -> Result<&'w DMatrix<f64>, DynError> {
    ws.check(robot)?;
    check_len("q", robot.dof(), q.len())?;
    with_v3(
        #[inline(always)]
        || {
            place(ws, q);
            composite(ws);
        },
    );
    if ws.drives.armature {
        ws.drives.add_armature_diagonal(ws.mass.as_mut_slice());
    }
    Ok(&ws.mass)
}

/// The allocating twin of [`crba`].
pub fn crba_alloc(robot: &Robot, q: &[f64]) -> Result<DMatrix<f64>, DynError> {
    let mut ws = DynData::new(robot);
    Ok(crba(robot, &mut ws, q)?.clone())
}

/// CRBA on placed nodes; writes `ws.mass`.
///
/// Tip first: column i is written as soon as the composite inertia of bodies i..n is
/// known, then the composite is moved into the parent's frame. Two shortcuts that change
/// no value: the composite of the whole chain is only needed for `M_11` (one quadratic
/// form), and a force carried down to joint 1 is only needed for one component.
///
/// Chains of up to 8 joints run a copy of the loops compiled for their length (see
/// `data::by_dof`).
#[inline(always)]
pub(crate) fn composite(ws: &mut DynData) {
    let n = ws.bodies.len();
    let (bodies, nodes, mass) = (&ws.bodies[..], &ws.nodes[..], ws.mass.as_mut_slice());
    crate::data::by_dof!(n, |k| composite_in(&bodies[..k], &nodes[..k], &mut mass[..k * k]));
}

/// [`composite`] on `n` bodies and nodes; `mass` is M, column-major (`M_rc` at `r + c n`).
#[inline(always)]
pub(crate) fn composite_in(bodies: &[Body], nodes: &[Node], mass: &mut [f64]) {
    let n = bodies.len();
    let last = n - 1;
    let lb = &bodies[last];
    let (mut cm, mut ch, mut ci) = (lb.mass, lb.h, lb.io);
    if n == 1 {
        mass[0] = if lb.revolute { ci[(2, 2)] } else { cm };
        return;
    }
    for i in (1..=last).rev() {
        column(bodies, nodes, mass, i, cm, &ch, &ci);
        // Move the composite (cm, ch, ci) of bodies i..n from J_i to J_{i-1}.
        let (child, cb) = (&nodes[i], &bodies[i]);
        let p = child.p;
        let hr = cb.rot(child, &ch);
        // With u = h_r + m p / 2: p h_rᵀ + h_r pᵀ + m p pᵀ = p uᵀ + u pᵀ and
        // 2 (h_r·p) + m |p|² = 2 p·u, so I' = R I Rᵀ + 2 (p·u) E − (p uᵀ + u pᵀ).
        let u = hr + p * (0.5 * cm);
        let (px, py, pz) = (p.x * u.x, p.y * u.y, p.z * u.z);
        let b = &bodies[i - 1];
        if i == 1 {
            // Only M_11 is left: (R ci Rᵀ)_zz is the quadratic form of R's last row.
            mass[0] = if b.revolute {
                let rz = cb.rot_row_z(child);
                rz.dot(&(ci * rz)) + 2.0 * (px + py) + b.io[(2, 2)]
            } else {
                cm + b.mass
            };
            return;
        }
        let ir = cb.rot_sym(child, &ci);
        let io = &b.io;
        let xx = ir[(0, 0)] + 2.0 * (py + pz) + io[(0, 0)];
        let yy = ir[(1, 1)] + 2.0 * (px + pz) + io[(1, 1)];
        let zz = ir[(2, 2)] + 2.0 * (px + py) + io[(2, 2)];
        let xy = ir[(0, 1)] - (p.x * u.y + u.x * p.y) + io[(0, 1)];
        let xz = ir[(0, 2)] - (p.x * u.z + u.x * p.z) + io[(0, 2)];
        let yz = ir[(1, 2)] - (p.y * u.z + u.y * p.z) + io[(1, 2)];
        ci = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        ch = hr + p * cm + b.h;
        cm += b.mass;
    }
}

/// Column (and row) i >= 1 of M from the composite inertia of bodies i..n in `J_i`.
#[inline(always)]
fn column(
    bodies: &[Body],
    nodes: &[Node],
    m: &mut [f64],
    i: usize,
    cm: f64,
    ch: &Vector3<f64>,
    ci: &Matrix3<f64>,
) {
    let n = bodies.len();
    let mut set = |r: usize, c: usize, v: f64| {
        m[r + c * n] = v;
        m[c + r * n] = v;
    };
    // F = I^c S_i as (f, t): force and moment about the origin of J_i.
    let (mut f, mut t) = if bodies[i].revolute {
        (Vector3::new(-ch.y, ch.x, 0.0), ci.column(2).into_owned())
    } else {
        (Vector3::new(0.0, 0.0, cm), Vector3::new(ch.y, -ch.x, 0.0))
    };
    set(i, i, if bodies[i].revolute { t.z } else { f.z });
    for j in (1..i).rev() {
        let (below, bb) = (&nodes[j + 1], &bodies[j + 1]);
        let [rf, rt] = bb.rot_n(below, [&f, &t]);
        t = rt + cross(&below.p, &rf);
        f = rf;
        set(i, j, if bodies[j].revolute { t.z } else { f.z });
    }
    // Joint 1: one component of the force carried into J_1.
    let (below, bb) = (&nodes[1], &bodies[1]);
    if bb.general() {
        let rf = bb.rot(below, &f);
        let mi0 = if bodies[0].revolute {
            bb.rot_row_z(below).dot(&t) + below.p.x * rf.y - below.p.y * rf.x
        } else {
            rf.z
        };
        set(i, 0, mi0);
        return;
    }
    let (s, c) = (below.s, below.c);
    let fx = c * f.x - s * f.y;
    let fy_ = s * f.x + c * f.y;
    let rfz = bb.sa * fy_ + bb.ca * f.z;
    let mi0 = if bodies[0].revolute {
        let rfy = bb.ca * fy_ - bb.sa * f.z;
        let ty_ = s * t.x + c * t.y;
        let rtz = bb.sa * ty_ + bb.ca * t.z;
        rtz + below.p.x * rfy - below.p.y * fx
    } else {
        rfz
    };
    set(i, 0, mi0);
}
