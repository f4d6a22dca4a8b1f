//! The joints' armature and friction through the dynamics (rpr_dyn::drive): the regressor
//! with its joint-term columns times the robot's parameters is RNEA, RNEA is the sum of its
//! parts (`M qdd + V + G + F`, M with the armature), M stays symmetric positive definite,
//! forward dynamics inverts RNEA, the batch kernels and the RPR closed form agree with RNEA,
//! friction only dissipates energy, and a robot with them still allocates nothing.

use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;
use rpr_dh::strategy::{any_robots_with_drives, rpr_arms, with_drives};
use rpr_dh::test_rng::Lcg;
use rpr_dh::{Friction, Robot};
use rpr_dyn::batch::{BatchData, RprBatch, rnea_batch};
use rpr_dyn::regressor::{RegressorData, RegressorOptions, parameters, regressor, set_parameters};
use rpr_dyn::*;

#[global_allocator]
static ALLOC: rpr_dh::alloc_count::CountingAlloc = rpr_dh::alloc_count::CountingAlloc;

/// A random state; `qd[0] = 0` when `rest` (sign(0) = 0 must hold there).
fn state(n: usize, seed: u64, rest: bool) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut r = Lcg(seed);
    let q: Vec<f64> = (0..n).map(|_| r.range(-2.0, 2.0)).collect();
    let mut qd: Vec<f64> = (0..n).map(|_| r.range(-2.0, 2.0)).collect();
    let qdd: Vec<f64> = (0..n).map(|_| r.range(-3.0, 3.0)).collect();
    if rest {
        qd[0] = 0.0;
    }
    (q, qd, qdd)
}

fn close(a: &[f64], b: &[f64], tol: f64) -> Result<(), TestCaseError> {
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (j, (x, y)) in a.iter().zip(b).enumerate() {
        prop_assert!((x - y).abs() <= tol * scale, "joint {}: {} vs {} ({:?} vs {:?})", j + 1, x, y, a, b);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn y_pi_with_joint_terms_equals_rnea(robot in any_robots_with_drives(1..=7), seed in any::<u64>(), rest in any::<bool>()) {
        let n = robot.dof();
        let (q, qd, qdd) = state(n, seed, rest);
        let opts = RegressorOptions::ALL;
        let p = opts.columns(n);
        let mut y = vec![f64::NAN; n * p];
        regressor(&robot, &mut RegressorData::new(&robot), opts, &q, &qd, &qdd, &mut y).unwrap();
        let pi = parameters(&robot, opts);
        prop_assert_eq!(pi.len(), p);
        let tau = rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
        let y_pi: Vec<f64> = y.chunks(p).map(|row| row.iter().zip(&pi).map(|(a, b)| a * b).sum()).collect();
        close(&y_pi, &tau, 1e-12)?;
        // The parameters write back into an equal robot.
        prop_assert_eq!(set_parameters(&robot, opts, &pi).unwrap().joints().iter().map(|j| (j.armature, j.friction)).collect::<Vec<_>>(),
                        robot.joints().iter().map(|j| (j.armature, j.friction)).collect::<Vec<_>>());
    }

    #[test]
    fn rnea_is_the_sum_of_its_parts(robot in any_robots_with_drives(1..=7), seed in any::<u64>(), rest in any::<bool>()) {
        let n = robot.dof();
        let (q, qd, qdd) = state(n, seed, rest);
        let mut ws = DynData::new(&robot);
        let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
        let m = crba(&robot, &mut ws, &q).unwrap().clone();
        let v = velocity_terms(&robot, &mut ws, &q, &qd).unwrap().to_vec();
        let g = gravity(&robot, &mut ws, &q).unwrap().to_vec();
        let f = joint_friction(&robot, &mut ws, &qd).unwrap().to_vec();
        let nle = nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap().to_vec();
        let mqdd = &m * DVector::from_column_slice(&qdd);
        let parts: Vec<f64> = (0..n).map(|j| mqdd[j] + v[j] + g[j] + f[j]).collect();
        close(&parts, &tau, 1e-12)?;
        let vgf: Vec<f64> = (0..n).map(|j| v[j] + g[j] + f[j]).collect();
        close(&nle, &vgf, 1e-12)?;
        for (j, joint) in robot.joints().iter().enumerate() {
            prop_assert_eq!(f[j], joint.friction.torque(qd[j]));
        }
        // M = M_rigid + diag(Ia), symmetric positive definite.
        let rigid = robot.with_joints(robot.joints().iter().map(|j| j.clone().with_armature(0.0).with_friction(Friction::NONE)).collect()).unwrap();
        let m0 = crba_alloc(&rigid, &q).unwrap();
        let ia = DMatrix::from_diagonal(&DVector::from_iterator(n, robot.joints().iter().map(|j| j.armature)));
        prop_assert!((&m - &m0 - ia).abs().max() <= 1e-12 * (1.0 + m.abs().max()));
        prop_assert!((&m - m.transpose()).abs().max() == 0.0);
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite: {}", m);
        // The Coriolis matrix is the rigid bodies' (armature is constant): C qd = V.
        let c = coriolis_matrix(&robot, &mut ws, &q, &qd).unwrap().clone();
        let cqd = &c * DVector::from_column_slice(&qd);
        close(cqd.as_slice(), &v, 1e-10)?;
    }

    #[test]
    fn forward_dynamics_inverts_rnea(robot in any_robots_with_drives(1..=7), seed in any::<u64>(), rest in any::<bool>()) {
        let n = robot.dof();
        let (q, qd, qdd) = state(n, seed, rest);
        let mut ws = DynData::new(&robot);
        let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
        let m = crba_alloc(&robot, &q).unwrap();
        let back = forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap().to_vec();
        // Relative to the conditioning of M.
        let eig = m.symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        close(&back, &qdd, 1e-13 * cond.max(1.0))?;
        // The mass matrix left in the data is the one with the armature.
        prop_assert!((ws.mass_matrix() - &m).abs().max() <= 1e-13 * (1.0 + m.abs().max()));
    }

    #[test]
    fn batch_lanes_agree_with_rnea(robot in any_robots_with_drives(1..=7), seed in any::<u64>()) {
        let dof = robot.dof();
        let states = 7; // a full lane group and a padded one
        let mut r = Lcg(seed);
        let mut draw = |k: f64| (0..dof * states).map(|_| r.range(-k, k)).collect::<Vec<f64>>();
        let (q, mut qd, qdd) = (draw(2.0), draw(2.0), draw(3.0));
        qd[0] = 0.0;
        let mut tau = vec![0.0; dof * states];
        rnea_batch(&robot, &mut BatchData::new(&robot), &q, &qd, &qdd, &mut tau).unwrap();
        for i in 0..states {
            let pick = |v: &[f64]| (0..dof).map(|j| v[j * states + i]).collect::<Vec<f64>>();
            let want = rnea_alloc(&robot, &pick(&q), &pick(&qd), &pick(&qdd)).unwrap();
            close(&pick(&tau), &want, 1e-12)?;
        }
    }

    #[test]
    fn rpr_closed_form_agrees_with_rnea(robot in rpr_arms().prop_flat_map(with_drives), seed in any::<u64>(), rest in any::<bool>()) {
        let (q, qd, qdd) = state(3, seed, rest);
        let v3 = |v: &[f64]| Vector3::new(v[0], v[1], v[2]);
        let cf = RprClosedForm::from_robot(&robot).unwrap();
        let want = rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
        close(cf.tau(&v3(&q), &v3(&qd), &v3(&qdd)).as_slice(), &want, 1e-12)?;
        let m = crba_alloc(&robot, &q).unwrap();
        prop_assert!((cf.mass_matrix(&v3(&q)) - m.fixed_view::<3, 3>(0, 0)).abs().max() <= 1e-12 * (1.0 + m.abs().max()));
        close(cf.velocity_terms(&v3(&q), &v3(&qd)).as_slice(), &velocity_terms_alloc(&robot, &q, &qd).unwrap(), 1e-12)?;
        // The vectorised batch too (one state, repeated over a lane group and a tail).
        let batch = RprBatch::from_robot(&robot).unwrap();
        let k = 5;
        let col = |v: &[f64], j: usize| vec![v[j]; k];
        let (qs, qds, qdds) = ([col(&q, 0), col(&q, 1), col(&q, 2)], [col(&qd, 0), col(&qd, 1), col(&qd, 2)], [col(&qdd, 0), col(&qdd, 1), col(&qdd, 2)]);
        let (mut o1, mut o2, mut o3) = (vec![0.0; k], vec![0.0; k], vec![0.0; k]);
        batch.tau([&qs[0], &qs[1], &qs[2]], [&qds[0], &qds[1], &qds[2]], [&qdds[0], &qdds[1], &qdds[2]], [&mut o1, &mut o2, &mut o3]).unwrap();
        for i in 0..k {
            close(&[o1[i], o2[i], o3[i]], &want, 1e-12)?;
        }
    }
}

/// One joint with a point mass at 1 m: the hand-computed torque with armature and friction.
#[test]
fn one_joint_by_hand() {
    let robot = Robot::from_toml_str(
        "gravity = [0, 0, 0]\n[[joint]]\nkind = \"revolute\"\narmature = 0.5\nfriction = { viscous = 0.25, coulomb = 2.0 }\n[joint.link]\nmass = 1\ncom = [1, 0, 0]\n",
    )
    .unwrap();
    // tau = (m l^2 + Ia) qdd + b qd + fc sign(qd)
    assert_eq!(rnea_alloc(&robot, &[0.3], &[2.0], &[4.0]).unwrap(), vec![1.5 * 4.0 + 0.25 * 2.0 + 2.0]);
    assert_eq!(rnea_alloc(&robot, &[0.3], &[-2.0], &[0.0]).unwrap(), vec![-0.5 - 2.0]);
    assert_eq!(rnea_alloc(&robot, &[0.3], &[0.0], &[0.0]).unwrap(), vec![0.0]);
    assert_eq!(crba_alloc(&robot, &[0.3]).unwrap()[(0, 0)], 1.5);
    let e = energy(&robot, &mut DynData::new(&robot), &[0.0], &[2.0]).unwrap();
    assert_eq!(e.kinetic, 0.5 * 1.5 * 4.0);
    assert!(DynData::new(&robot).has_drive_terms() && !DynData::new(&Robot::report_arm()).has_drive_terms());
}

/// Unforced motion: with armature only, energy (rotor energy included) is conserved; with
/// friction it only decreases.
#[test]
fn friction_dissipates_and_armature_conserves() {
    let base = Robot::report_arm().with_gravity(Vector3::zeros()).unwrap();
    let with = |ia: f64, f: Friction| {
        base.with_joints(base.joints().iter().map(|j| j.clone().with_armature(ia).with_friction(f)).collect())
            .unwrap()
    };
    let opts = SimOptions { t_end: 1.0, limits: LimitPolicy::Clamp, record_every: 10 };
    let run = |robot: &Robot| {
        simulate(
            robot,
            &[0.0, 2.0, 0.0],
            &[1.0, 0.3, -1.0],
            |_, _, _, t| t.fill(0.0),
            &Integrator::Rk4 { dt: 1e-4 },
            &opts,
        )
        .unwrap()
    };
    let sim = run(&with(0.2, Friction::NONE));
    let e0 = sim.samples[0].energy.total;
    assert!(sim.samples.iter().all(|s| (s.energy.total - e0).abs() < 1e-9 * e0), "armature: energy drifts");
    let sim = run(&with(0.2, Friction::new(0.5, 0.2)));
    let totals: Vec<f64> = sim.samples.iter().map(|s| s.energy.total).collect();
    assert!(totals.windows(2).all(|w| w[1] <= w[0] + 1e-12), "{totals:?}");
    assert!(*totals.last().unwrap() < 0.9 * totals[0], "{totals:?}");
}

#[test]
fn set_parameters_refuses_negative_friction_naming_it() {
    let robot = Robot::report_arm();
    let opts = RegressorOptions::ALL;
    let mut pi = parameters(&robot, opts);
    pi[opts.column(3, rpr_dyn::regressor::JointTerm::Coulomb, 1).unwrap()] = -0.5;
    let err = set_parameters(&robot, opts, &pi).unwrap_err().to_string();
    assert!(err.contains("fc2") && err.contains("d2") && err.contains("-0.5"), "{err}");
}

#[test]
fn drive_terms_allocate_nothing() {
    let robot = Robot::report_arm();
    let robot = robot
        .with_joints(
            robot
                .joints()
                .iter()
                .map(|j| j.clone().with_armature(0.1).with_friction(Friction::new(0.2, 0.3)))
                .collect(),
        )
        .unwrap();
    let mut ws = DynData::new(&robot);
    let (q, qd, qdd) = ([0.3, 2.0, -0.2], [0.1, -0.2, 0.0], [1.0, 0.0, -1.0]);
    rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap();
    let (_, n) = rpr_dh::alloc_count::count(|| {
        rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap();
        crba(&robot, &mut ws, &q).unwrap();
        nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap();
        joint_friction(&robot, &mut ws, &qd).unwrap();
        forward_dynamics(&robot, &mut ws, &q, &qd, &[1.0, 2.0, 3.0]).unwrap();
        energy(&robot, &mut ws, &q, &qd).unwrap();
    });
    assert_eq!(n, 0);
}
