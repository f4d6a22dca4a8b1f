//! Numerical edge cases across the crates: the workspace boundary (d2 = 0), angles near
//! ±pi, lengths and masses from 1e-6 to 1e6, joint rates of 1e3 rad/s.
//!
//! Results must stay finite and correct, or be an error; never NaN. The accuracy stated
//! and tested here, relative to the scale of the values (`s` below):
//!
//! | quantity | check | tolerance |
//! |---|---|---|
//! | FK(IK(x)) | position error / (l1 + l3 + \|d2\|) | 1e-12 |
//! | FK(IK(x)) | tool angle error (rad) | 1e-12 |
//! | M: closed form vs CRBA | max entry difference / max \|M\| | 1e-12 |
//! | tau: closed form vs RNEA | difference / (\|M\|\|qdd\| + \|C qd\| + \|G\|) | 1e-11 |
//! | tau: RNEA vs M qdd + C qd + G | same | 1e-11 |

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{DVector, Vector3};
use rpr_dh::Robot;
use rpr_dh::strategy::RprParams;
use rpr_dyn::{DynData, RprClosedForm, coriolis_matrix, crba, gravity, rnea};
use rpr_kin::{KinData, KinError, PlanarPose, ik_closed_form, planar_joint_rates, planar_pose, wrap_angle};

const SCALES: [f64; 5] = [1e-6, 1e-3, 1.0, 1e3, 1e6];
const MASSES: [f64; 3] = [1e-6, 1.0, 1e6];

fn arm(l: f64, m: f64) -> Robot {
    RprParams { l1: l, l3: 0.75 * l, m: [m, 0.5 * m, 2.0 * m], g: 9.81 }.robot()
}

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |a, b| a.max(b.abs()))
}

/// A few joint states on an arm of length scale `l` (d2 in units of l).
fn states(l: f64) -> Vec<[f64; 3]> {
    vec![
        [0.3, 2.0 * l, -0.2],
        [PI, 0.5 * l, -PI],
        [-3.1, 3.0 * l, 3.1],
        [1.0, 1e-9 * l, 0.0],
        [0.0, 0.0, 0.0],
        [FRAC_PI_2, -l, FRAC_PI_2],
    ]
}

#[test]
fn fk_of_ik_is_accurate_relative_to_scale() {
    for l in SCALES {
        let robot = arm(l, 1.0);
        let ws = KinData::new(&robot);
        for q in states(l) {
            let target = planar_pose(&robot, &ws, &q).unwrap();
            let sols =
                ik_closed_form(&robot, &ws, target).unwrap_or_else(|e| panic!("l = {l}, q = {q:?}: {e}"));
            for s in sols {
                assert!(s.q.iter().all(|v| v.is_finite()), "l = {l}: {s:?}");
                assert!(s.q[0] > -PI && s.q[0] <= PI && s.q[2] > -PI && s.q[2] <= PI, "{s:?}");
                let back = planar_pose(&robot, &ws, &s.q).unwrap();
                let scale = l + 0.75 * l + q[1].abs();
                let dpos = (back.x - target.x).abs().max((back.y - target.y).abs());
                assert!(
                    dpos <= 1e-12 * scale,
                    "l = {l}, q = {q:?}: position off by {dpos:e} (scale {scale:e})"
                );
                let dphi = wrap_angle(back.phi - target.phi).abs();
                assert!(dphi <= 1e-12, "l = {l}, q = {q:?}: phi off by {dphi:e}");
            }
        }
    }
}

#[test]
fn workspace_boundary_exactly_is_d2_zero_on_both_branches() {
    // Wrist point at distance exactly l1 from the base axis: x'^2 + y'^2 = l1^2.
    for l in SCALES {
        let robot = arm(l, 1.0);
        let ws = KinData::new(&robot);
        let l3 = 0.75 * l;
        for phi in [0.0, FRAC_PI_2, PI, -PI, 2.5] {
            // (x', y') = (l1, 0), (0, l1), (-l1, 0)... all exactly representable distances.
            for (wx, wy) in [(l, 0.0), (0.0, l), (-l, 0.0), (0.0, -l)] {
                let target = PlanarPose::new(wx + l3 * phi.cos(), wy + l3 * phi.sin(), phi);
                let [plus, minus] = ik_closed_form(&robot, &ws, target)
                    .unwrap_or_else(|e| panic!("l = {l}: the boundary is reachable: {e}"));
                for s in [plus, minus] {
                    assert!(s.q[1].abs() <= 1e-6 * l, "l = {l}: d2 = {} on the boundary", s.q[1]);
                    let back = planar_pose(&robot, &ws, &s.q).unwrap();
                    assert!(back.max_error(&target) <= 1e-12 * l.max(1.0) * 4.0, "{back:?} vs {target:?}");
                }
            }
            // Just inside the hole: unreachable, with the shortfall named.
            let inside = PlanarPose::new(0.5 * l + l3 * phi.cos(), l3 * phi.sin(), phi);
            match ik_closed_form(&robot, &ws, inside) {
                Err(KinError::Unreachable { short, minimum, .. }) => {
                    assert!((short - 0.5 * l).abs() <= 1e-9 * l, "l = {l}: short = {short}");
                    assert!((minimum - l).abs() <= 1e-12 * l);
                }
                other => panic!("l = {l}: a wrist point at l1/2 must be unreachable, got {other:?}"),
            }
        }
    }
}

#[test]
fn d2_zero_is_singular_not_nan() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    for q in [[0.0, 0.0, 0.0], [1.0, 0.0, -2.0], [0.3, 1e-300, 0.1]] {
        match planar_joint_rates(&robot, &mut ws, &q, [0.1, 0.2, 0.3], [0.0; 3]) {
            Err(KinError::Singular { .. }) => {}
            other => panic!("q = {q:?}: expected a singular-Jacobian error, got {other:?}"),
        }
    }
    // The dynamics are regular there: M stays positive definite, torques finite.
    let mut dws = DynData::new(&robot);
    let m = crba(&robot, &mut dws, &[0.0, 0.0, 0.0]).unwrap().clone();
    assert!(m.clone().cholesky().is_some(), "M(d2 = 0) must be positive definite: {m}");
    let tau = rnea(&robot, &mut dws, &[0.0, 0.0, 0.0], &[1.0, 1.0, 1.0], &[1.0, 1.0, 1.0]).unwrap();
    assert!(tau.iter().all(|t| t.is_finite()));
}

#[test]
fn angles_near_plus_minus_pi_wrap_consistently() {
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    let eps = f64::EPSILON;
    for phi in [PI, -PI, PI - eps, -PI + eps, PI + 4.0 * eps, 3.0 * PI, -5.0 * PI, 1e6 * PI] {
        let target = PlanarPose::new(1.5, 2.0, phi);
        let sols = ik_closed_form(&robot, &ws, target).unwrap();
        for s in sols {
            for k in [0, 2] {
                assert!(s.q[k] > -PI && s.q[k] <= PI, "phi = {phi}: q{} = {}", k + 1, s.q[k]);
            }
            let back = planar_pose(&robot, &ws, &s.q).unwrap();
            assert!(back.max_error(&target) <= 1e-9, "phi = {phi}: {back:?}");
        }
    }
    // wrap_angle: into (-pi, pi], equal to the input modulo 2 pi, for small and huge angles.
    for a in [PI, -PI, 3.0 * PI, -3.0 * PI, 7.0, -7.0, 1e10 + 0.5, 1e15 + 0.25, -1e15 - 0.25, 1e300, -1e300] {
        let w = wrap_angle(a);
        assert!(w > -PI && w <= PI, "wrap({a}) = {w}");
        // sin and cos are 2pi-periodic: the wrapped angle must have the same ones
        // (to the precision the input itself carries, ulp(a)).
        let tol = 1e-9_f64.max(4.0 * a.abs() * f64::EPSILON);
        if tol < 1.0 {
            assert!((w.sin() - a.sin()).abs() <= tol && (w.cos() - a.cos()).abs() <= tol, "wrap({a}) = {w}");
        }
    }
    assert_eq!(wrap_angle(-PI), PI);
    assert!(wrap_angle(f64::NAN).is_nan());
}

#[test]
fn mass_matrix_and_torque_agree_over_scales() {
    for l in SCALES {
        for m in MASSES {
            let robot = arm(l, m);
            let cf = RprClosedForm::from_robot(&robot).unwrap();
            let mut ws = DynData::new(&robot);
            for q in states(l) {
                for rate in [0.0, 1.0, 1e3] {
                    // Revolute rates in rad/s, the prismatic one in units of l per second.
                    let qd = [rate, 0.7 * rate * l, -rate];
                    let qdd = [0.5 * rate, -0.3 * rate * l, 2.0];
                    let (qv, qdv, qddv) = (Vector3::from(q), Vector3::from(qd), Vector3::from(qdd));
                    let mc = crba(&robot, &mut ws, &q).unwrap().clone();
                    let mf = cf.mass_matrix(&qv);
                    let mscale = max_abs(mc.iter().copied());
                    let dm = max_abs(
                        (0..3)
                            .flat_map(|i| (0..3).map(move |j| (i, j)))
                            .map(|(i, j)| mc[(i, j)] - mf[(i, j)]),
                    );
                    assert!(
                        mscale.is_finite() && dm <= 1e-12 * mscale,
                        "l = {l}, m = {m}, q = {q:?}: |dM| = {dm:e} of {mscale:e}"
                    );

                    let c = coriolis_matrix(&robot, &mut ws, &q, &qd).unwrap().clone();
                    let g = DVector::from_column_slice(gravity(&robot, &mut ws, &q).unwrap());
                    let cqd = &c * DVector::from_column_slice(&qd);
                    let mqdd = &mc * DVector::from_column_slice(&qdd);
                    let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
                    let tcf = cf.tau(&qv, &qdv, &qddv);
                    let scale = max_abs(mqdd.iter().copied())
                        + max_abs(cqd.iter().copied())
                        + max_abs(g.iter().copied())
                        + f64::MIN_POSITIVE;
                    assert!(tau.iter().all(|t| t.is_finite()), "l = {l}, m = {m}: {tau:?}");
                    let d_cf = max_abs((0..3).map(|i| tau[i] - tcf[i]));
                    let d_parts = max_abs((0..3).map(|i| tau[i] - (mqdd[i] + cqd[i] + g[i])));
                    assert!(
                        d_cf <= 1e-11 * scale && d_parts <= 1e-11 * scale,
                        "l = {l}, m = {m}, q = {q:?}, rate {rate}: closed form off by {d_cf:e}, parts by {d_parts:e}, scale {scale:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn extreme_masses_and_lengths_load_from_toml() {
    for (m, l) in [(1e-6, 1e-6), (1e6, 1e6), (1e-6, 1e6), (1e6, 1e-6)] {
        let text = arm(l, m).to_toml_string();
        let robot = Robot::from_toml_str(&text).unwrap_or_else(|e| panic!("m = {m}, l = {l}: {e}"));
        let tau = rpr_dyn::rnea_alloc(&robot, &[0.1, l, 0.2], &[1e3, 1e3 * l, 1e3], &[0.0; 3]).unwrap();
        assert!(tau.iter().all(|t| t.is_finite()), "{tau:?}");
    }
}

#[test]
fn non_finite_states_are_errors_not_nan() {
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(ik_closed_form(&robot, &ws, PlanarPose::new(bad, 2.0, 0.0)).is_err());
        assert!(ik_closed_form(&robot, &ws, PlanarPose::new(1.5, 2.0, bad)).is_err());
        match planar_pose(&robot, &ws, &[bad, 2.0, 0.0]) {
            Err(_) => {}
            Ok(p) => panic!("planar_pose of a non-finite q must be an error, got {p:?}"),
        }
    }
}
