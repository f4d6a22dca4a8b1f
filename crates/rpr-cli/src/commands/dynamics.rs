//! `rpr dynamics` (inverse dynamics) and `rpr forward` (forward dynamics), from rpr-dyn.
//!
//! `tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)`: `tau` by RNEA, `M` by CRBA (with the
//! joints' armature on its diagonal), `C` the Coriolis matrix (Christoffel-consistent, so
//! Mdot - 2C is skew), `V = C qd`, `G = RNEA(q, 0, 0)`, `F = b qd + fc sign(qd)` the joints'
//! friction (see `rpr_dyn::drive`). Units: N m for revolute joints, N for prismatic ones.

use serde_json::{Value, json};

use crate::Ctx;
use crate::cli::{DynamicsArgs, ForwardArgs};
use crate::error::{CliError, Result};
use crate::output::{emit, mat_json, vec_json};

/// Maps a dynamics error to the command line's error. A singular mass matrix is the
/// input's fault (links without mass or inertia that a joint could move, as in published
/// models that leave the wrist's inertia out), so it exits 2 and names the joint.
pub fn dyn_err(e: rpr_dyn::DynError) -> CliError {
    match e {
        rpr_dyn::DynError::Robot(d) => CliError::Robot(d),
        rpr_dyn::DynError::NotPositiveDefinite { index, joint, pivot } => CliError::BadArgument(format!(
            "the mass matrix is singular at joint {} ({joint:?}) (Cholesky pivot {pivot}): the links that joint moves \
             have no mass or inertia along its motion, so forward dynamics is undefined; give those links inertia",
            index + 1
        )),
        other => CliError::Library(other.to_string()),
    }
}

/// The JSON of `rpr dynamics`: `tau`, `M`, `C`, `V`, `G`, and for a robot with armature or
/// friction `F`, the joint friction (`tau = M qdd + V + G + F`, M with the armature).
pub(crate) fn dynamics_json(robot: &rpr_dh::Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Value> {
    let n = robot.dof();
    let mut ws = rpr_dyn::DynData::new(robot);
    let tau = rpr_dyn::rnea(robot, &mut ws, q, qd, qdd).map_err(dyn_err)?.to_vec();
    let m = rpr_dyn::crba(robot, &mut ws, q).map_err(dyn_err)?.clone();
    let c = rpr_dyn::coriolis_matrix(robot, &mut ws, q, qd).map_err(dyn_err)?.clone();
    let v = rpr_dyn::velocity_terms(robot, &mut ws, q, qd).map_err(dyn_err)?.to_vec();
    let g = rpr_dyn::gravity(robot, &mut ws, q).map_err(dyn_err)?.to_vec();
    let f = rpr_dyn::joint_friction(robot, &mut ws, qd).map_err(dyn_err)?.to_vec();
    let mut v = json!({
        "q": vec_json(q), "qd": vec_json(qd), "qdd": vec_json(qdd),
        "tau": vec_json(&tau),
        "M": mat_json(n, n, |i, j| m[(i, j)]),
        "C": mat_json(n, n, |i, j| c[(i, j)]),
        "V": vec_json(&v),
        "G": vec_json(&g),
    });
    if robot.has_drive_terms() {
        v["F"] = vec_json(&f);
    }
    Ok(v)
}

/// Runs `rpr dynamics`.
pub(crate) fn run_inverse(ctx: &mut Ctx<'_>, a: &DynamicsArgs) -> Result<()> {
    let r = &ctx.robot;
    let q = super::joint_vector(r, "q", &a.q)?;
    let qd = super::joint_vector_or_zeros(r, "qd", a.qd.as_deref())?;
    let qdd = super::joint_vector_or_zeros(r, "qdd", a.qdd.as_deref())?;
    let v = dynamics_json(r, &q, &qd, &qdd)?;
    let tu = super::units_list(r, "tau");
    let units = [
        ("q", super::units_list(r, "q")),
        ("qd", super::units_list(r, "qd")),
        ("qdd", super::units_list(r, "qdd")),
        ("tau", tu.clone()),
        ("V", tu.clone()),
        ("G", tu.clone()),
        ("F", tu),
        ("M", "kg, kg m, kg m^2".to_string()),
    ];
    let units: Vec<(&str, &str)> = units.iter().map(|(k, u)| (*k, u.as_str())).collect();
    emit(&v, "rpr dynamics", ctx.format, &units, ctx.out)
}

/// The JSON of `rpr forward`: `qdd`.
pub(crate) fn forward_json(robot: &rpr_dh::Robot, q: &[f64], qd: &[f64], tau: &[f64]) -> Result<Value> {
    let mut ws = rpr_dyn::DynData::new(robot);
    let qdd = rpr_dyn::forward_dynamics(robot, &mut ws, q, qd, tau).map_err(dyn_err)?.to_vec();
    Ok(json!({ "q": vec_json(q), "qd": vec_json(qd), "tau": vec_json(tau), "qdd": vec_json(&qdd) }))
}

/// Runs `rpr forward`.
pub(crate) fn run_forward(ctx: &mut Ctx<'_>, a: &ForwardArgs) -> Result<()> {
    let r = &ctx.robot;
    let q = super::joint_vector(r, "q", &a.q)?;
    let qd = super::joint_vector_or_zeros(r, "qd", a.qd.as_deref())?;
    let tau = super::joint_vector_or_zeros(r, "tau", a.tau.as_deref())?;
    // M(q) overflows only for absurd q (|d2| ~ 1e154 and beyond): bad input, not a failed factorisation.
    let m = rpr_dyn::crba_alloc(r, &q).map_err(dyn_err)?;
    if let Some(k) = m.iter().position(|x| !x.is_finite()) {
        return Err(CliError::BadArgument(format!(
            "rpr forward: M[{}][{}] overflows to a non-finite number at this --q; the inputs are too large for f64 arithmetic",
            k % m.nrows(),
            k / m.nrows()
        )));
    }
    let v = forward_json(r, &q, &qd, &tau)?;
    let units = [
        ("q", super::units_list(r, "q")),
        ("qd", super::units_list(r, "qd")),
        ("tau", super::units_list(r, "tau")),
        ("qdd", super::units_list(r, "qdd")),
    ];
    let units: Vec<(&str, &str)> = units.iter().map(|(k, u)| (*k, u.as_str())).collect();
    emit(&v, "rpr forward", ctx.format, &units, ctx.out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_then_forward_round_trips() {
        let r = rpr_dh::Robot::report_arm();
        let (q, qd, qdd) = ([0.3, 2.0, -0.2], [0.1, 0.2, 0.3], [1.0, 0.5, -1.0]);
        let v = dynamics_json(&r, &q, &qd, &qdd).unwrap();
        let tau: Vec<f64> = v["tau"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let f = forward_json(&r, &q, &qd, &tau).unwrap();
        for i in 0..3 {
            assert!((f["qdd"][i].as_f64().unwrap() - qdd[i]).abs() < 1e-9);
        }
        // G2 = -(m2 + m3) g cos(theta1) (PHYSICS.md).
        assert!((v["G"][1].as_f64().unwrap() + 2.0 * 9.81 * 0.3f64.cos()).abs() < 1e-10);
    }
}
