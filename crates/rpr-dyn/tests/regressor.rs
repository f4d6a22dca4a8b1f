//! The torque regressor: `Y pi` equals the RNEA (plus the joint terms) on random robots
//! of both DH conventions and placed the URDF way, its faer and allocating forms agree,
//! the parameter vector round-trips through a robot, and the hot path allocates nothing.

use faer::Mat;
use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_dh::alloc_count::count;
use rpr_dyn::regressor::*;
use rpr_dyn::{DynError, rnea_alloc};

#[global_allocator]
static ALLOC: rpr_dh::alloc_count::CountingAlloc = rpr_dh::alloc_count::CountingAlloc;

fn state(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut next = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let q: Vec<f64> = (0..n).map(|_| 2.0 * next()).collect();
    let qd: Vec<f64> = (0..n).map(|_| 2.0 * next()).collect();
    let qdd: Vec<f64> = (0..n).map(|_| 3.0 * next()).collect();
    (q, qd, qdd)
}

/// `Y pi` row by row, and the rounding scale of each row: `Σ_k |Y_jk pi_k|`.
fn apply(y: &[f64], p: usize, pi: &[f64]) -> Vec<(f64, f64)> {
    y.chunks(p)
        .map(|row| {
            let terms = row.iter().zip(pi).map(|(a, b)| a * b);
            (terms.clone().sum(), terms.map(f64::abs).sum())
        })
        .collect()
}

fn assert_matches(got: &[(f64, f64)], want: &[f64], tol: f64) -> Result<(), TestCaseError> {
    for (j, (&(g, scale), &w)) in got.iter().zip(want).enumerate() {
        // Relative to the size of the terms that were summed (and of tau itself).
        let scale = scale.max(w.abs()).max(1e-300);
        prop_assert!((g - w).abs() <= tol * scale, "joint {j}: Y pi = {g}, RNEA = {w} (scale {scale})");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn y_pi_equals_rnea(robot in rpr_dh::strategy::any_robots(1..=9), seed in any::<u64>()) {
        let n = robot.dof();
        let (q, qd, qdd) = state(n, seed);
        let mut ws = RegressorData::new(&robot);
        let opts = RegressorOptions::RIGID;
        let p = opts.columns(n);
        let mut y = vec![f64::NAN; n * p];
        regressor(&robot, &mut ws, opts, &q, &qd, &qdd, &mut y).unwrap();
        let tau = rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
        assert_matches(&apply(&y, p, &standard_parameters(&robot)), &tau, 1e-12)?;
        // Y[j, link i] = 0 for i < j: a joint carries only the links after it.
        for j in 0..n {
            prop_assert!(y[j * p..j * p + 10 * j].iter().all(|&v| v == 0.0));
        }
    }

    #[test]
    fn joint_terms_add_friction_and_armature(robot in rpr_dh::strategy::any_robots(1..=6), seed in any::<u64>()) {
        let n = robot.dof();
        let (q, mut qd, qdd) = state(n, seed);
        qd[0] = 0.0; // sign(0) = 0
        let (fv, fc, ia) = state(n, seed ^ 0xfeed);
        for opts in [RegressorOptions::ALL, RegressorOptions::FRICTION,
                     RegressorOptions { armature: true, ..RegressorOptions::RIGID },
                     RegressorOptions { coulomb: true, ..RegressorOptions::RIGID }] {
            let p = opts.columns(n);
            let mut pi = standard_parameters(&robot);
            let mut tau = rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
            for j in 0..n {
                let sign = if qd[j] > 0.0 { 1.0 } else if qd[j] < 0.0 { -1.0 } else { 0.0 };
                tau[j] += opts.viscous as u8 as f64 * fv[j] * qd[j]
                    + opts.coulomb as u8 as f64 * fc[j] * sign
                    + opts.armature as u8 as f64 * ia[j].abs() * qdd[j];
            }
            for t in opts.terms() {
                let v = match t { JointTerm::Viscous => &fv, JointTerm::Coulomb => &fc, JointTerm::Armature => &ia };
                pi.extend(v.iter().map(|x| if t == JointTerm::Armature { x.abs() } else { *x }));
            }
            prop_assert_eq!(pi.len(), p);
            let y = regressor_alloc(&robot, opts, &q, &qd, &qdd).unwrap();
            let rows: Vec<f64> = (0..n).flat_map(|j| y.row(j).iter().copied().collect::<Vec<_>>()).collect();
            assert_matches(&apply(&rows, p, &pi), &tau, 1e-12)?;
            prop_assert_eq!(parameter_names(n, opts).len(), p);
            for t in opts.terms() {
                let c = opts.column(n, t, n - 1).unwrap();
                prop_assert_eq!(&parameter_names(n, opts)[c], &format!("{}{n}", t.prefix()));
            }
        }
    }

    #[test]
    fn faer_view_and_buffer_agree(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        // Two states stacked into one faer matrix, as an identification would.
        let n = robot.dof();
        let opts = RegressorOptions::ALL;
        let p = opts.columns(n);
        let mut ws = RegressorData::new(&robot);
        let mut stacked = Mat::<f64>::from_fn(2 * n, p, |_, _| f64::NAN);
        for s in 0..2 {
            let (q, qd, qdd) = state(n, seed.wrapping_add(s as u64));
            regressor_into(&robot, &mut ws, opts, &q, &qd, &qdd, stacked.as_mut().subrows_mut(s * n, n)).unwrap();
            let mut y = vec![0.0; n * p];
            regressor(&robot, &mut ws, opts, &q, &qd, &qdd, &mut y).unwrap();
            for j in 0..n {
                for k in 0..p {
                    prop_assert_eq!(stacked[(s * n + j, k)].to_bits(), y[j * p + k].to_bits());
                }
            }
        }
    }

    #[test]
    fn parameters_round_trip_through_the_robot(robot in rpr_dh::strategy::any_robots(1..=7)) {
        let pi = standard_parameters(&robot);
        prop_assert_eq!(pi.len(), 10 * robot.dof());
        let back = set_standard_parameters(&robot, &pi).unwrap();
        for (a, b) in robot.joints().iter().zip(back.joints()) {
            let scale = 1.0 + a.link.mass;
            prop_assert!((a.link.mass - b.link.mass).abs() <= 1e-15 * scale);
            if a.link.mass > 1e-9 {
                prop_assert!((a.link.com - b.link.com).abs().max() <= 1e-12 * (1.0 + a.link.com.norm()));
            }
            let reach = 1.0 + a.link.com.norm_squared();
            prop_assert!((a.link.inertia - b.link.inertia).abs().max() <= 1e-12 * scale * reach);
        }
        let again = standard_parameters(&back);
        for (x, y) in pi.iter().zip(&again) {
            prop_assert!((x - y).abs() <= 1e-12 * (1.0 + x.abs()));
        }
    }
}

#[test]
fn parameter_order_is_pinocchios() {
    // Link 1 of the report arm: 1 kg, COM (0.4, 0, 0), I_c = diag(0, 0.0533, 0.0533):
    // I_o = I_c + m (|c|² E - c cᵀ) = diag(0, 0.2133, 0.2133).
    let robot = Robot::report_arm();
    let pi = standard_parameters(&robot);
    let want = [1.0, 0.4, 0.0, 0.0, 0.0, 0.0, 0.16 + 0.16 / 3.0, 0.0, 0.0, 0.16 + 0.16 / 3.0];
    for (k, (a, b)) in pi[..10].iter().zip(want).enumerate() {
        assert!((a - b).abs() < 1e-15, "{k}: {a} vs {b}");
    }
    let names = parameter_names(2, RegressorOptions::FRICTION);
    assert_eq!(
        &names[..10],
        ["m1", "m1*cx1", "m1*cy1", "m1*cz1", "Ixx1", "Ixy1", "Iyy1", "Ixz1", "Iyz1", "Izz1"]
    );
    assert_eq!(&names[20..], ["fv1", "fv2", "fc1", "fc2"]);
    // A product of inertia goes in as the tensor's entry.
    let mut joints = robot.joints().to_vec();
    joints[2].link.inertia[(0, 0)] = 0.05;
    joints[2].link.inertia[(0, 1)] = -0.01;
    joints[2].link.inertia[(1, 0)] = -0.01;
    let pi = standard_parameters(&robot.with_joints(joints).unwrap());
    assert_eq!(pi[25], -0.01);
}

#[test]
fn bad_parameters_and_buffers_are_errors() {
    let robot = Robot::report_arm();
    let mut pi = standard_parameters(&robot);
    pi[10] = -1.0;
    let e = set_standard_parameters(&robot, &pi).unwrap_err();
    assert!(matches!(&e, DynError::InvalidParameter { name, .. } if name.starts_with("m2")), "{e}");
    // Link 3 has a first moment (COM at 0.4 m): it cannot lose its mass alone. Link 2 (a
    // point mass at its origin) can.
    let mut pi = standard_parameters(&robot);
    pi[20] = 0.0;
    let e = set_standard_parameters(&robot, &pi).unwrap_err().to_string();
    assert!(e.contains("m3*cx3") && e.contains("theta3"), "{e}");
    pi[10] = 0.0;
    pi[20] = 1.0;
    assert_eq!(set_standard_parameters(&robot, &pi).unwrap().joint(1).link.mass, 0.0);
    // Not positive semi-definite: the robot's validation names the joint.
    let mut pi = standard_parameters(&robot);
    pi[29] = -5.0;
    assert!(set_standard_parameters(&robot, &pi).is_err());
    let mut pi = standard_parameters(&robot);
    pi[4] = f64::NAN;
    assert!(set_standard_parameters(&robot, &pi).unwrap_err().to_string().contains("Ixx1"));
    assert!(set_standard_parameters(&robot, &pi[..29]).is_err());
    let mut ws = RegressorData::new(&robot);
    let mut y = vec![0.0; 3 * 30 - 1];
    let e = regressor(&robot, &mut ws, RegressorOptions::RIGID, &[0.0; 3], &[0.0; 3], &[0.0; 3], &mut y);
    assert!(e.unwrap_err().to_string().contains("regressor buffer"));
    let e = regressor(&robot, &mut ws, RegressorOptions::RIGID, &[0.0; 2], &[0.0; 3], &[0.0; 3], &mut y);
    assert!(e.is_err());
    let seven = Robot::from_toml_str(&"[[joint]]\nkind = \"revolute\"\n".repeat(7)).unwrap();
    let mut y = vec![0.0; 7 * 70];
    let e = regressor(&seven, &mut ws, RegressorOptions::RIGID, &[0.0; 7], &[0.0; 7], &[0.0; 7], &mut y);
    assert!(matches!(e, Err(DynError::DataMismatch { .. })));
}

#[test]
fn regressor_allocates_nothing() {
    let (_, k) = count(|| vec![0u8; 1]);
    assert_eq!(k, 1, "the counting allocator is installed");
    let placed = rpr_dh::strategy::as_placed(&Robot::report_arm());
    let standard = Robot::from_toml_str(include_str!("../../../configs/puma560.toml")).unwrap();
    for robot in [Robot::report_arm(), placed, standard] {
        let n = robot.dof();
        let opts = RegressorOptions::ALL;
        let p = opts.columns(n);
        let mut ws = RegressorData::new(&robot);
        let mut y = vec![0.0; n * p];
        let mut stacked = Mat::<f64>::zeros(3 * n, p);
        let (q, qd, qdd) = state(n, 7);
        let (_, k) = count(|| {
            for s in 0..3 {
                regressor(&robot, &mut ws, opts, &q, &qd, &qdd, &mut y).unwrap();
                regressor_into(&robot, &mut ws, opts, &q, &qd, &qdd, stacked.as_mut().subrows_mut(s * n, n))
                    .unwrap();
            }
        });
        assert_eq!(k, 0, "{k} allocations for {}", robot.name());
    }
}
