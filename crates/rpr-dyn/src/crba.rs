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
use crate::workspace::{DynWorkspace, cross, place};

/// The mass matrix `M(q)` (n×n, symmetric positive definite for a chain whose every
/// sub-chain has mass; entries in kg, kg m, kg m^2) into the workspace. Allocates nothing.
///
/// ```
/// use rpr_dyn::{DynWorkspace, crba};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = DynWorkspace::new(&robot);
/// let m = crba(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
/// // M22 = m2 + m3 = 2 kg; M33 = m3 l3^2 / 3.
/// assert!((m[(1, 1)] - 2.0).abs() < 1e-12);
/// assert!((m[(2, 2)] - 0.64 / 3.0).abs() < 1e-12);
/// ```
pub fn crba<'w>(robot: &Robot, ws: &'w mut DynWorkspace, q: &[f64]) -> Result<&'w DMatrix<f64>, DynError> {
    ws.check(robot)?;
    check_len("q", robot.dof(), q.len())?;
    place(ws, q);
    composite(ws);
    Ok(&ws.mass)
}

/// The allocating twin of [`crba`].
pub fn crba_alloc(robot: &Robot, q: &[f64]) -> Result<DMatrix<f64>, DynError> {
    let mut ws = DynWorkspace::new(robot);
    Ok(crba(robot, &mut ws, q)?.clone())
}

/// CRBA on placed nodes; writes `ws.mass`.
#[inline(always)]
pub(crate) fn composite(ws: &mut DynWorkspace) {
    let n = ws.bodies.len();
    // Composite inertias, tip first.
    let mut cm = 0.0;
    let mut ch = Vector3::zeros();
    let mut ci = Matrix3::zeros();
    for i in (0..n).rev() {
        let b = &ws.bodies[i];
        if i + 1 < n {
            // Child's composite (cm, ch, ci) moved from J_{i+1} to J_i.
            let child = &ws.nodes[i + 1];
            let (r, p) = (&child.r, &child.p);
            let hr = r * ch;
            let irt = r * ci * r.transpose();
            let hp = hr.dot(p);
            let pp = p.norm_squared();
            let sym = p * hr.transpose();
            let shifted = irt + Matrix3::identity() * (2.0 * hp + cm * pp)
                - (sym + sym.transpose())
                - p * p.transpose() * cm;
            ch = hr + p * cm + b.h;
            ci = shifted + b.io;
            cm += b.mass;
        } else {
            cm = b.mass;
            ch = b.h;
            ci = b.io;
        }
        let node = &mut ws.nodes[i];
        node.cm = cm;
        node.ch = ch;
        node.ci = ci;
    }
    let m = &mut ws.mass;
    for i in 0..n {
        let node = &ws.nodes[i];
        let (mut f, mut t) = if ws.bodies[i].revolute {
            (Vector3::new(-node.ch.y, node.ch.x, 0.0), node.ci.column(2).into_owned())
        } else {
            (Vector3::new(0.0, 0.0, node.cm), Vector3::new(node.ch.y, -node.ch.x, 0.0))
        };
        m[(i, i)] = if ws.bodies[i].revolute { t.z } else { f.z };
        for j in (0..i).rev() {
            let below = &ws.nodes[j + 1];
            let rf = below.r * f;
            t = below.r * t + cross(&below.p, &rf);
            f = rf;
            let mij = if ws.bodies[j].revolute { t.z } else { f.z };
            m[(i, j)] = mij;
            m[(j, i)] = mij;
        }
    }
}
