//! Where the ME-452 report's printed values differ from the correct ones
//! (PHYSICS.md, "Where the report errs"), each evaluated at a stated state.
//!
//! The report's expressions are reproduced here *as printed* (they are wrong by
//! design: that is the point); the true values come from the libraries —
//! rpr-kin for forward and inverse kinematics, rpr-dyn for M (CRBA), V = C qd and
//! G (RNEA) — never from a second copy of the physics.

use std::f64::consts::FRAC_PI_2;

use crate::commands::dynamics::dyn_err;
use crate::commands::ik::kin_err;
use crate::error::Result;
use crate::report::data::MotionData;

/// One difference between the report and the truth.
#[derive(Debug, Clone)]
pub(crate) struct Erratum {
    /// Number in PHYSICS.md's list ("1", "10–12", ...).
    pub number: String,
    /// What is wrong, in a sentence.
    pub what: String,
    /// The state at which both are evaluated.
    pub state: String,
    /// The report's value, as text.
    pub report: String,
    /// The correct value, as text.
    pub truth: String,
    /// The size of the difference, as text with unit.
    pub difference: String,
}

fn f(x: f64) -> String {
    if x.is_nan() { "NaN".into() } else { format!("{x:.6}") }
}

fn v3(v: &[f64]) -> String {
    format!("({})", v.iter().map(|x| f(*x)).collect::<Vec<_>>().join(", "))
}

/// The report arm's parameters, read from the robot (l1, l3 from the DH table, masses
/// from the links, g from the gravity vector).
#[derive(Debug, Clone, Copy)]
pub struct Params {
    /// l1, m.
    pub l1: f64,
    /// l3, m.
    pub l3: f64,
    /// Link masses, kg.
    pub m: [f64; 3],
    /// |gravity|, m/s^2.
    pub g: f64,
}

impl Params {
    /// Reads the parameters of an RPR arm; `None` for other robots.
    pub fn of(robot: &rpr_dh::Robot) -> Option<Params> {
        let arm = rpr_kin::RprArm::recognise(robot).ok()?;
        let m = [robot.joint(0).link.mass, robot.joint(1).link.mass, robot.joint(2).link.mass];
        Some(Params { l1: arm.l1(), l3: arm.l3(), m, g: robot.gravity().norm() })
    }
}

/// The report's mass matrix as printed (section 4.1).
pub fn report_mass_matrix(p: &Params, q: &[f64]) -> [[f64; 3]; 3] {
    let (l1, l3, [m1, m2, m3]) = (p.l1, p.l3, p.m);
    let (s1, c1, s3, d2) = (q[0].sin(), q[0].cos(), q[2].sin(), q[1]);
    let m11 = m1 * l1 * l1 / 3.0
        + m2 * l1 * l1
        + m2 * d2 * d2
        + 4.0 * m2 * l1 * s1 * c1 * d2
        + m3 * l1 * l1
        + m3 * d2 * d2
        + l3 * l3 * m3 / 3.0
        - m3 * l3 * s3 * d2;
    let m12 = m2 * l1 * s1 * s1 - m2 * l1 * c1 * c1 - m3 * l1;
    let m13 = l3 * l3 * m3 / 3.0 - 0.5 * m3 * l3 * s3 * d2;
    [[m11, m12, m13], [m12, m2 + m3, 0.0], [m13, 0.0, l3 * l3 * m3 / 3.0]]
}

/// The report's gravity vector as printed.
pub fn report_gravity(p: &Params, q: &[f64]) -> [f64; 3] {
    let (l1, l3, [m1, m2, m3], g) = (p.l1, p.l3, p.m, p.g);
    let (s1, c1, c13, d2) = (q[0].sin(), q[0].cos(), (q[0] + q[2]).cos(), q[1]);
    [
        m1 * g * l1 * c1 / 2.0
            + m2 * g * l1 * c1
            + m2 * g * d2 * s1
            + m3 * g * l1 * c1
            + m3 * g * d2 * s1
            + m3 * g * l3 / 2.0 * c13,
        m2 * g * c1 - m3 * g * c1,
        m3 * g * l3 / 2.0 * c13,
    ]
}

/// The report's velocity vector V as printed.
pub fn report_velocity(p: &Params, q: &[f64], qd: &[f64]) -> [f64; 3] {
    let (l1, l3, [_, m2, m3]) = (p.l1, p.l3, p.m);
    let (s1, c1, s3, c3, d2) = (q[0].sin(), q[0].cos(), q[2].sin(), q[2].cos(), q[1]);
    let (w1, v2, w3) = (qd[0], qd[1], qd[2]);
    let v1 = 2.0 * m2 * w1 * v2 + 4.0 * m2 * l1 * s1 * c1 * v2 * w1 + 4.0 * m2 * l1 * c1 * c1 * d2 * w1 * w1
        - 4.0 * m2 * l1 * s1 * s1 * d2 * w1 * w1
        + 4.0 * m2 * l1 * s1 * c1 * v2 * w1
        + 2.0 * m3 * d2 * v2 * w1
        - m3 * l3 * c3 * d2 * w1 * w3
        - m3 * l3 * s3 * v2 * (w1 + 0.5 * w3)
        - 0.5 * m3 * l3 * c3 * d2 * w3 * w3;
    let v2_ = 4.0 * m2 * l1 * s1 * c1 * w1 * w1;
    let v3 = -0.5 * m3 * l3 * c3 * d2 * w1 * w3 - 0.5 * m3 * l3 * s3 * v2 * w1;
    [v1, v2_, v3]
}

/// The joint values of the report's Table 3, its IK answer for the pose (1.5, 2.0, π/2)
/// (they reach (1.7975, 1.4776) instead: erratum 3).
pub(crate) const TABLE3: [f64; 3] = [1.5017, 1.7464, 0.0691];

/// The report's printed joint-1 IK (the half-angle formula with its discriminant
/// d2^2 - l1^2 - x'^2), for a pose: returns (d2, theta1, discriminant).
pub(crate) fn report_ik(p: &Params, x: f64, y: f64, phi: f64) -> (f64, f64, f64) {
    let xi = x - p.l3 * phi.cos();
    let yi = y - p.l3 * phi.sin();
    let d2 = (xi * xi + yi * yi - p.l1 * p.l1).sqrt();
    let disc = d2 * d2 - p.l1 * p.l1 - xi * xi;
    (d2, 2.0 * (d2 + disc.sqrt()).atan2(p.l1 + xi), disc)
}

/// The report's polynomial fits of the joint velocities and accelerations
/// (its MATLAB listing, section 5): `(qd, qdd)` at time t.
pub(crate) fn report_fitted_rates(t: f64) -> ([f64; 3], [f64; 3]) {
    if t <= 1.0 {
        (
            [
                0.0057 * t * t + 0.0354 * t - 0.028,
                -5.5023 * t * t + 5.5280 * t - 0.0539,
                -0.0057 * t * t + 0.0354 * t + 0.0678,
            ],
            [0.0114 * t + 0.0354, -11.0046 * t + 5.5280, -0.0114 * t + 0.0354],
        )
    } else {
        (
            [
                -1.5159 * t * t + 4.2712 * t - 2.5556,
                -1.5624 * t * t + 4.7596 * t - 3.2332,
                1.4586 * t * t - 4.0676 * t + 2.3841,
            ],
            [-3.0318 * t + 4.2712, -3.1248 * t + 4.7596, 2.9172 * t - 4.0676],
        )
    }
}

/// The report's polynomial fits of the joint positions, equations (38)–(43), at time t.
pub(crate) fn report_fitted_positions(t: f64) -> [f64; 3] {
    let c = |a: f64, b: f64, c: f64, d: f64| a * t * t * t + b * t * t + c * t + d;
    if t <= 1.0 {
        [
            c(0.0019, 0.0177, -0.028, 1.503),
            c(-1.8341, 2.764, -0.0539, 1.79),
            c(-0.0019, -0.0177, 0.028, 0.0678),
        ]
    } else {
        [
            c(-0.5053, 2.1356, -2.5556, 2.412),
            c(-0.5208, 2.3798, -3.2332, 4.0309),
            c(0.4862, -2.0338, 2.3841, -0.7531),
        ]
    }
}

/// The torques the report's printed model gives along its pick-and-place motion: its
/// M, V and G (section 4.1) at its fitted joint positions (eqs. 38–43), with its fitted
/// velocities and accelerations, `tau = M qdd + V + G`.
pub(crate) fn report_torque(p: &Params, t: f64) -> [f64; 3] {
    let q = report_fitted_positions(t);
    let (qd, qdd) = report_fitted_rates(t);
    let m = report_mass_matrix(p, &q);
    let v = report_velocity(p, &q, &qd);
    let g = report_gravity(p, &q);
    let mut tau = [0.0; 3];
    for i in 0..3 {
        tau[i] = (0..3).map(|j| m[i][j] * qdd[j]).sum::<f64>() + v[i] + g[i];
    }
    tau
}

/// Every erratum of PHYSICS.md's list, evaluated on `robot` (the report's arm) and the
/// pick-and-place motion `pick` (for the state of errors 4–13).
pub(crate) fn errata(robot: &rpr_dh::Robot, pick: Option<&MotionData>) -> Result<Vec<Erratum>> {
    let Some(p) = Params::of(robot) else { return Ok(Vec::new()) };
    let kin = rpr_kin::KinData::new(robot);
    let (sign, q) = ik_sign_erratum(robot, &kin, &p)?;
    let mut out = vec![sign, discriminant_erratum(robot, &kin, &p)?, table3_erratum(robot, &q)?];
    out.extend(dynamics_errata(robot, &p, pick, &q)?);
    if let Some(d) = pick
        && !d.is_empty()
    {
        out.extend(method_errata(d));
    }
    Ok(out)
}

/// Erratum 1, the sign in the IK's y equation, at the true solution of the pose
/// (1.5, 2.0, π/2); that solution is returned too (errata 3 and 4–12 use it).
fn ik_sign_erratum(robot: &rpr_dh::Robot, kin: &rpr_kin::KinData, p: &Params) -> Result<(Erratum, [f64; 3])> {
    let target = rpr_kin::PlanarPose::new(1.5, 2.0, FRAC_PI_2);
    let sols = rpr_kin::ik_closed_form(robot, kin, target).map_err(kin_err)?;
    let q = sols[0].q;
    let y_report = p.l3 * (q[0] + q[2]).sin() + p.l1 * q[0].sin() + q[1] * q[0].cos();
    let e = Erratum {
        number: "1".into(),
        what: "IK: the y equation is written with +d₂ cos θ₁; forward kinematics has −d₂ cos θ₁".into(),
        state: format!("q = {} (the true d₂+ solution of (1.5, 2.0, π/2))", v3(&q)),
        report: format!("y = {} m", f(y_report)),
        truth: "y = 2.000000 m".into(),
        difference: format!("{} m", f((y_report - 2.0).abs())),
    };
    Ok((e, q))
}

/// Erratum 2, the half-angle discriminant, at the reachable pose (1.5, 1.0, π/2).
fn discriminant_erratum(robot: &rpr_dh::Robot, kin: &rpr_kin::KinData, p: &Params) -> Result<Erratum> {
    let (d2, t1, disc) = report_ik(p, 1.5, 1.0, FRAC_PI_2);
    let xi = 1.5 - p.l3 * FRAC_PI_2.cos();
    let good = d2 * d2 + p.l1 * p.l1 - xi * xi;
    let true_sol = rpr_kin::ik_closed_form(robot, kin, rpr_kin::PlanarPose::new(1.5, 1.0, FRAC_PI_2))
        .map_err(kin_err)?[0];
    Ok(Erratum {
        number: "2".into(),
        what: "IK: the half-angle discriminant is d₂² − l₁² − x′²; it must be d₂² + l₁² − x′² (= y′²)".into(),
        state: "pose (1.5, 1.0, π/2), reachable".into(),
        report: format!("discriminant {} m², θ₁ = {}", f(disc), f(t1)),
        truth: format!("discriminant {} m², θ₁ = {} rad", f(good), f(true_sol.q[0])),
        difference: "the printed formula returns NaN for a reachable pose".into(),
    })
}

/// Erratum 3: Table 3's joint values against the target (1.5, 2.0), which `q` reaches.
fn table3_erratum(robot: &rpr_dh::Robot, q: &[f64; 3]) -> Result<Erratum> {
    let table3 = TABLE3;
    let reached = rpr_kin::tool_pose_alloc(robot, &table3).map_err(kin_err)?;
    let (rx, ry) = (reached.translation.vector.x, reached.translation.vector.y);
    Ok(Erratum {
        number: "3".into(),
        what: "IK result: Table 3's joint values do not reach the target (1.5, 2.0)".into(),
        state: format!("q = {} (Table 3)", v3(&table3)),
        report: format!("reaches ({}, {}) m", f(rx), f(ry)),
        truth: format!("target (1.5, 2.0) m, reached by q = {}", v3(q)),
        difference: format!(
            "{} m in x, {} m in y ({} m apart)",
            f((rx - 1.5).abs()),
            f((ry - 2.0).abs()),
            f(((rx - 1.5).powi(2) + (ry - 2.0).powi(2)).sqrt())
        ),
    })
}

/// The state of errata 4–12: the pick-and-place motion at t = 0.5 s (moving, so V is not
/// zero), or `fallback` with q̇ = (0.1, 0.2, 0.3) without a motion; with its description.
fn dynamics_state(pick: Option<&MotionData>, fallback: &[f64; 3]) -> (Vec<f64>, Vec<f64>, String) {
    match pick {
        Some(d) if !d.is_empty() => {
            let i = d.index_at(0.5);
            let state =
                format!("pick-and-place at t = {} s: q = {}, q̇ = {}", d.t[i], v3(&d.q[i]), v3(&d.qd[i]));
            (d.q[i].clone(), d.qd[i].clone(), state)
        }
        _ => {
            let (q, qd) = (fallback.to_vec(), vec![0.1, 0.2, 0.3]);
            let state = format!("q = {}, q̇ = {}", v3(&q), v3(&qd));
            (q, qd, state)
        }
    }
}

/// Errata 4–12: the printed M, G and V against CRBA and RNEA at the state of
/// [`dynamics_state`].
fn dynamics_errata(
    robot: &rpr_dh::Robot,
    p: &Params,
    pick: Option<&MotionData>,
    fallback: &[f64; 3],
) -> Result<Vec<Erratum>> {
    let (qs, qds, state) = dynamics_state(pick, fallback);
    // The report models the rigid bodies alone: its M is set against theirs, without the
    // armature a robot file may add on the diagonal (V and G are the rigid bodies' anyway).
    let mut m_true = rpr_dyn::crba_alloc(robot, &qs).map_err(dyn_err)?;
    for i in 0..robot.dof() {
        m_true[(i, i)] -= robot.joint(i).armature;
    }
    let g_true = rpr_dyn::gravity_alloc(robot, &qs).map_err(dyn_err)?;
    let v_true = rpr_dyn::velocity_terms_alloc(robot, &qs, &qds).map_err(dyn_err)?;
    let m_rep = report_mass_matrix(p, &qs);
    let g_rep = report_gravity(p, &qs);
    let v_rep = report_velocity(p, &qs, &qds);
    let (s1, c1, c3) = (qs[0].sin(), qs[0].cos(), qs[2].cos());
    let entry = |number: &str, what: &str, rep: f64, tru: f64, unit: &str| Erratum {
        number: number.into(),
        what: what.into(),
        state: state.clone(),
        report: format!("{} {unit}", f(rep)),
        truth: format!("{} {unit}", f(tru)),
        difference: format!("{} {unit}", f((rep - tru).abs())),
    };
    let spurious = 4.0 * p.m[1] * p.l1 * s1 * c1 * qs[1];
    let missing = p.m[2] * p.l1 * p.l3 * c3;
    let mut out = vec![
        Erratum {
            number: "4".into(),
            what:
                "M11 contains +4 m2 l1 s1 c1 d2: a base joint about a fixed axis cannot make M depend on θ₁"
                    .into(),
            state: state.clone(),
            report: format!("term = {} kg m²", f(spurious)),
            truth: "0 (M does not depend on θ₁)".into(),
            difference: format!("{} kg m²", f(spurious.abs())),
        },
        Erratum {
            number: "5".into(),
            what: "M11 lacks + m3 l1 l3 c3".into(),
            state: state.clone(),
            report: "term missing (0)".into(),
            truth: format!("term = {} kg m²", f(missing)),
            difference: format!("{} kg m²", f(missing.abs())),
        },
        entry(
            "4-5",
            "M11 as printed against the true M11 (both errors together)",
            m_rep[0][0],
            m_true[(0, 0)],
            "kg m²",
        ),
        entry(
            "6",
            "M12 is printed as −m2 l1 cos 2θ₁ − m3 l1 (depends on θ₁, lacks −m3 l3 c3 / 2)",
            m_rep[0][1],
            m_true[(0, 1)],
            "kg m",
        ),
        entry(
            "7",
            &format!("M13 lacks + m3 l1 l3 c3 / 2 (= {} kg m² here)", f(p.m[2] * p.l1 * p.l3 * c3 / 2.0)),
            m_rep[0][2],
            m_true[(0, 2)],
            "kg m²",
        ),
        entry("8", "M23 is given as 0; it is −m3 l3 c3 / 2", m_rep[1][2], m_true[(1, 2)], "kg m"),
        entry(
            "9",
            "G2 is (m2 − m3) g c1 (identically zero for equal masses); it is −(m2 + m3) g c1",
            g_rep[1],
            g_true[1],
            "N",
        ),
    ];
    for (k, unit) in [(0, "N m"), (1, "N"), (2, "N m")] {
        out.push(entry(
            &format!("{}", 10 + k),
            &format!(
                "V{}: the velocity terms are wrong (θ₁-dependent terms, a term missing a factor d₂, missing θ̇₁² terms)",
                k + 1
            ),
            v_rep[k],
            v_true[k],
            unit,
        ));
    }
    Ok(out)
}

/// Erratum 13, the method: fitted polynomials instead of q̇ = J⁻¹ẋ, q̈ = J⁻¹(ẍ − J̇q̇), one
/// entry per joint at the pick-and-place state at t = 0.5 s (`d` not empty).
fn method_errata(d: &MotionData) -> Vec<Erratum> {
    let i = d.index_at(0.5);
    let t = d.t[i];
    let (fqd, fqdd) = report_fitted_rates(t);
    let fq = report_fitted_positions(t);
    let names = ["θ₁", "d₂", "θ₃"];
    let units = [("rad", "rad/s", "rad/s²"), ("m", "m/s", "m/s²"), ("rad", "rad/s", "rad/s²")];
    (0..3)
        .map(|j| {
            let (uq, uqd, uqdd) = units[j];
            Erratum {
                number: "13".into(),
                what: format!(
                    "Method: {} and its rates from cubic fits of sampled angles (of the report's own wrong IK), not from q̇\u{a0}=\u{a0}J⁻¹ẋ, q̈\u{a0}=\u{a0}J⁻¹(ẍ\u{a0}−\u{a0}J̇q̇)",
                    names[j]
                ),
                state: format!("pick-and-place at t = {t} s"),
                report: format!("q = {} {uq}, q̇ = {} {uqd}, q̈ = {} {uqdd}", f(fq[j]), f(fqd[j]), f(fqdd[j])),
                truth: format!(
                    "q = {} {uq}, q̇ = {} {uqd}, q̈ = {} {uqdd}",
                    f(d.q[i][j]),
                    f(d.qd[i][j]),
                    f(d.qdd[i][j])
                ),
                difference: format!(
                    "{} {uq}, {} {uqd}, {} {uqdd}",
                    f((fq[j] - d.q[i][j]).abs()),
                    f((fqd[j] - d.qd[i][j]).abs()),
                    f((fqdd[j] - d.qdd[i][j]).abs())
                ),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_errors_show_up() {
        let robot = rpr_dh::Robot::report_arm();
        let p = Params::of(&robot).unwrap();
        // Error 2: NaN for the reachable pose (1.5, 1.0, pi/2).
        let (_, t1, disc) = report_ik(&p, 1.5, 1.0, FRAC_PI_2);
        assert!(disc < 0.0 && t1.is_nan());
        // The report's G2 vanishes for equal masses.
        assert_eq!(report_gravity(&p, &[0.3, 2.0, 0.1])[1], 0.0);
        let e = errata(&robot, None).unwrap();
        assert_eq!(e.len(), 13);
        // Error 3: Table 3 reaches (1.7975, 1.4776), as the report's own T04 says.
        assert!(e[2].report.contains("1.797") && e[2].report.contains("1.477"), "{:?}", e[2]);
        // Error 8: M23 true value is -m3 l3 c3 / 2, not 0.
        let m23 = e.iter().find(|x| x.number == "8").unwrap();
        assert!(m23.truth.starts_with('-') && m23.report.starts_with("0.000000"), "{m23:?}");
        // Error 9: G2 = -(m2 + m3) g c1, the report's is 0.
        let g2 = e.iter().find(|x| x.number == "9").unwrap();
        assert!(g2.report.starts_with("0.000000"), "{g2:?}");
        // The report's model at t = 0: its G2 = 0 and its fitted angles make tau far from
        // PHYSICS.md's (11.499579, 16.403652, -2.4).
        let tau = report_torque(&p, 0.0);
        assert!((tau[0] - 11.499579).abs() > 5.0 && (tau[1] - 16.403652).abs() > 1.0, "{tau:?}");
    }

    /// A robot file that adds armature and friction to the report's arm leaves every
    /// erratum as it is: the report's M is set against the rigid bodies' M.
    #[test]
    fn the_armature_is_not_counted_as_the_reports_error() {
        let arm = rpr_dh::Robot::report_arm();
        let mut joints = arm.joints().to_vec();
        for (i, j) in joints.iter_mut().enumerate() {
            *j =
                j.clone().with_armature(0.1 * (i + 1) as f64).with_friction(rpr_dh::Friction::new(0.5, 0.25));
        }
        let with = arm.with_joints(joints).unwrap();
        let (a, b) = (errata(&arm, None).unwrap(), errata(&with, None).unwrap());
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert_eq!((&x.number, &x.report, &x.truth), (&y.number, &y.report, &y.truth));
        }
    }
}
