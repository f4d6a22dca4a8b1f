//! Cross-checks of the generic algorithms against each other on random robots.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_dh::strategy::reference_frames;
use rpr_dyn::*;

fn state(robot: &Robot, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    // A small deterministic generator: proptest draws the robot, this the state.
    let mut g = rpr_dh::test_rng::Lcg::stepped(seed);
    let mut next = || g.symmetric();
    let n = robot.dof();
    let q: Vec<f64> = (0..n).map(|_| 2.0 * next()).collect();
    let qd: Vec<f64> = (0..n).map(|_| 2.0 * next()).collect();
    let qdd: Vec<f64> = (0..n).map(|_| 3.0 * next()).collect();
    (q, qd, qdd)
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    let scale = 1.0 + a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol * scale)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rnea_equals_m_qdd_plus_c_qd_plus_g(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let (q, qd, qdd) = state(&robot, seed);
        let mut ws = DynData::new(&robot);
        let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
        let m = crba(&robot, &mut ws, &q).unwrap().clone();
        let c = coriolis_matrix(&robot, &mut ws, &q, &qd).unwrap().clone();
        let g = gravity(&robot, &mut ws, &q).unwrap().to_vec();
        let want = &m * DVector::from_column_slice(&qdd) + &c * DVector::from_column_slice(&qd)
            + DVector::from_column_slice(&g);
        prop_assert!(close(&tau, want.as_slice(), 1e-10), "tau {tau:?} vs {want}");
        let v = velocity_terms(&robot, &mut ws, &q, &qd).unwrap().to_vec();
        let cqd = &c * DVector::from_column_slice(&qd);
        prop_assert!(close(&v, cqd.as_slice(), 1e-10));
        let nle = nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap().to_vec();
        let vg: Vec<f64> = v.iter().zip(&g).map(|(a, b)| a + b).collect();
        prop_assert!(close(&nle, &vg, 1e-10));
    }

    #[test]
    fn crba_columns_are_rnea_of_unit_accelerations(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let (q, _, _) = state(&robot, seed);
        let n = robot.dof();
        let mut ws = DynData::new(&robot);
        let m = crba(&robot, &mut ws, &q).unwrap().clone();
        let g = gravity(&robot, &mut ws, &q).unwrap().to_vec();
        for i in 0..n {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            let t = rnea(&robot, &mut ws, &q, &vec![0.0; n], &e).unwrap();
            let col: Vec<f64> = t.iter().zip(&g).map(|(a, b)| a - b).collect();
            let want: Vec<f64> = (0..n).map(|j| m[(j, i)]).collect();
            prop_assert!(close(&col, &want, 1e-10), "column {i}: {col:?} vs {want:?}");
        }
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let (q, _, _) = state(&robot, seed);
        let m = crba_alloc(&robot, &q).unwrap();
        prop_assert!((&m - m.transpose()).abs().max() == 0.0);
        let eig = m.clone().symmetric_eigen().eigenvalues;
        prop_assert!(eig.iter().all(|&e| e > 0.0), "eigenvalues {eig}");
    }

    #[test]
    fn mdot_minus_2c_is_skew(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let (q, qd, _) = state(&robot, seed);
        let n = robot.dof();
        // Mdot along q(t) = q + t qd, by central differences (test only).
        let h = 1e-6;
        let qp: Vec<f64> = (0..n).map(|i| q[i] + h * qd[i]).collect();
        let qm: Vec<f64> = (0..n).map(|i| q[i] - h * qd[i]).collect();
        let mdot: DMatrix<f64> = (crba_alloc(&robot, &qp).unwrap() - crba_alloc(&robot, &qm).unwrap()) / (2.0 * h);
        let c = coriolis_matrix_alloc(&robot, &q, &qd).unwrap();
        let s = &mdot - &c * 2.0;
        let skew = (&s + s.transpose()).abs().max();
        let scale = 1.0 + mdot.abs().max() + c.abs().max();
        prop_assert!(skew < 1e-6 * scale, "Mdot - 2C + (Mdot - 2C)^T has {skew}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn forward_inverts_inverse(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let (q, qd, qdd) = state(&robot, seed);
        let mut ws = DynData::new(&robot);
        let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
        let back = forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap().to_vec();
        let m = ws.mass_matrix().clone();
        let cond = {
            let e = m.symmetric_eigen().eigenvalues;
            e.max() / e.min()
        };
        prop_assert!(close(&back, &qdd, 1e-12 * cond.max(1.0)), "{back:?} vs {qdd:?} (cond {cond})");
    }
}

#[test]
fn wrong_lengths_are_errors_naming_the_vector() {
    let robot = Robot::report_arm();
    let mut ws = DynData::new(&robot);
    let err = rnea(&robot, &mut ws, &[0.0; 3], &[0.0; 2], &[0.0; 3]).unwrap_err();
    assert_eq!(err.to_string(), "qd has 2 entries but the robot has 3");
    let err = forward_dynamics(&robot, &mut ws, &[0.0; 3], &[0.0; 3], &[0.0; 4]).unwrap_err();
    assert!(err.to_string().starts_with("tau has 4 entries"), "{err}");
    let other = rpr_dh::strategy::RprParams::REPORT.robot();
    let two = Robot::new(
        "two",
        rpr_dh::Convention::Modified,
        nalgebra::Vector3::zeros(),
        other.joints()[..2].to_vec(),
        rpr_dh::DhRow::IDENTITY,
    )
    .unwrap();
    let err = crba(&two, &mut ws, &[0.0; 2]).unwrap_err();
    assert!(matches!(err, DynError::DataMismatch { built_for: 3, robot: 2 }), "{err}");
}

#[test]
fn massless_chain_is_a_named_error_in_forward_dynamics() {
    let robot = Robot::new(
        "massless",
        rpr_dh::Convention::Standard,
        nalgebra::Vector3::new(0.0, 0.0, -9.81),
        vec![rpr_dh::Joint::new("only", rpr_dh::JointKind::Revolute, rpr_dh::DhRow::IDENTITY)],
        rpr_dh::DhRow::IDENTITY,
    )
    .unwrap();
    let err = forward_dynamics_alloc(&robot, &[0.0], &[0.0], &[1.0]).unwrap_err();
    assert!(matches!(err, DynError::NotPositiveDefinite { index: 0, .. }), "{err}");
    assert!(err.to_string().contains("\"only\""), "{err}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The potential energy from the crate's internal frames equals the one from rpr-dh's
    /// own frames (`Robot::frames_into`), in both conventions: the internal canonical motion
    /// frames place every link where the robot description does.
    #[test]
    fn energies_agree_with_rpr_dh_frames_and_the_mass_matrix(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let (q, qd, _) = state(&robot, seed);
        let n = robot.dof();
        let frames = reference_frames(&robot, &q).unwrap();
        let g = robot.gravity();
        let u: f64 = (0..n).map(|i| -robot.joints()[i].link.mass * g.dot(&(frames[i] * nalgebra::Point3::from(robot.joints()[i].link.com)).coords)).sum();
        let mut ws = DynData::new(&robot);
        let e = energy(&robot, &mut ws, &q, &qd).unwrap();
        prop_assert!((e.potential - u).abs() < 1e-10 * (1.0 + u.abs()), "{} vs {u}", e.potential);
        let m = crba_alloc(&robot, &q).unwrap();
        let v = DVector::from_column_slice(&qd);
        let t = 0.5 * v.dot(&(&m * &v));
        prop_assert!((e.kinetic - t).abs() < 1e-10 * (1.0 + t.abs()), "{} vs {t}", e.kinetic);
        prop_assert!((e.total - (e.kinetic + e.potential)).abs() == 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The Coriolis matrix is the Christoffel one, `C_ij = Σ_k ½ (∂k M_ij + ∂j M_ik − ∂i M_jk) qd_k`
    /// (dM/dq_k by central differences of the CRBA here, in the test only).
    #[test]
    fn coriolis_is_the_christoffel_matrix(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let (q, qd, _) = state(&robot, seed);
        let n = robot.dof();
        let h = 1e-6;
        let dm: Vec<DMatrix<f64>> = (0..n)
            .map(|k| {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[k] += h;
                qm[k] -= h;
                (crba_alloc(&robot, &qp).unwrap() - crba_alloc(&robot, &qm).unwrap()) / (2.0 * h)
            })
            .collect();
        let c = coriolis_matrix_alloc(&robot, &q, &qd).unwrap();
        let scale = 1.0 + c.abs().max();
        for i in 0..n {
            for j in 0..n {
                let want: f64 = (0..n).map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k]).sum();
                prop_assert!((c[(i, j)] - want).abs() < 1e-6 * scale, "C[{i},{j}] = {} vs {want}", c[(i, j)]);
            }
        }
    }
}
