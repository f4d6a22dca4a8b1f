//! Batch evaluation: the vectorised sine–cosine against std, the batched closed form
//! against the scalar one, the batched RNEA against RNEA, parallel against serial (bit for
//! bit), length errors, and the shared counting allocator (rpr_dh::alloc_count) proving the serial batch paths allocate
//! nothing (the output buffers being the caller's).

use std::f64::consts::PI;

use nalgebra::Vector3;
use proptest::prelude::*;
use rpr_dh::trig::kernel::sin_cos_fused;
use rpr_dh::trig::{SINCOS_LIMIT, sin_cos};
use rpr_dh::{DhError, Robot};
use rpr_dyn::batch::{
    BatchData, PAR_CHUNK, RNEA_PAR_CHUNK, RprBatch, rnea_batch, rnea_batch_loop, rnea_batch_par,
};
use rpr_dyn::{DynData, DynError, RprClosedForm, rnea};

#[global_allocator]
static ALLOC: rpr_dh::alloc_count::CountingAlloc = rpr_dh::alloc_count::CountingAlloc;

fn allocations_in(f: impl FnOnce()) -> usize {
    rpr_dh::alloc_count::count(f).1
}

// ---- helpers

use rpr_dh::test_rng::Lcg;

/// `n` RPR states, joint-major: angles within +-`angle`, d2 in [0.2, 3), rates in [-2, 2).
fn rpr_states(n: usize, angle: f64, seed: u64) -> [Vec<f64>; 3] {
    let mut r = Lcg(seed);
    let mut q = vec![0.0; 3 * n];
    let mut qd = vec![0.0; 3 * n];
    let mut qdd = vec![0.0; 3 * n];
    for i in 0..n {
        q[i] = r.range(-angle, angle);
        q[n + i] = r.range(0.2, 3.0);
        q[2 * n + i] = r.range(-angle, angle);
        for j in 0..3 {
            qd[j * n + i] = r.range(-2.0, 2.0);
            qdd[j * n + i] = r.range(-2.0, 2.0);
        }
    }
    [q, qd, qdd]
}

fn split(v: &[f64]) -> [&[f64]; 3] {
    let n = v.len() / 3;
    [&v[..n], &v[n..2 * n], &v[2 * n..]]
}

fn split_mut(v: &mut [f64]) -> [&mut [f64]; 3] {
    let n = v.len() / 3;
    let (a, rest) = v.split_at_mut(n);
    let (b, c) = rest.split_at_mut(n);
    [a, b, c]
}

fn at(v: &[f64], i: usize) -> Vector3<f64> {
    let n = v.len() / 3;
    Vector3::new(v[i], v[n + i], v[2 * n + i])
}

/// An RPR arm with every parameter the closed form reads made general: joint offsets,
/// link COMs off the middle, extra inertia, gravity in any direction.
fn general_rpr() -> impl Strategy<Value = Robot> {
    (
        rpr_dh::strategy::rpr_arms(),
        (-PI..PI, -0.5f64..0.5, -PI..PI),
        (-0.5f64..1.0, -0.5f64..1.0, 0.0f64..0.3),
        (-PI..PI, 0.0f64..PI, 1.0f64..20.0),
    )
        .prop_map(|(arm, (o1, o2, o3), (r1, r3, iyy2), (az, el, g))| {
            let mut joints = arm.joints().to_vec();
            joints[0].dh_mut().unwrap().theta = o1;
            joints[1].dh_mut().unwrap().d = o2;
            joints[2].dh_mut().unwrap().theta = o3;
            joints[0].link.com.x = r1;
            joints[2].link.com.x = r3;
            joints[1].link.inertia[(1, 1)] += iyy2;
            joints[1].link.inertia[(0, 0)] += iyy2;
            let gravity = Vector3::new(el.sin() * az.cos(), el.sin() * az.sin(), el.cos()) * g;
            Robot::new("general RPR", arm.convention(), gravity, joints, *arm.tool().dh().unwrap()).unwrap()
        })
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

// ---- the vectorisable sine and cosine

fn check_sin_cos(x: f64) {
    let (s, c) = x.sin_cos();
    for (name, (ss, cc)) in [("unfused", sin_cos(x)), ("fused", sin_cos_fused(x))] {
        // Relative 1e-15 with an absolute floor of 4e-16 (one ulp of 1 is 2.2e-16).
        assert!(
            (ss - s).abs() <= 1e-15 * s.abs() + 4e-16 * (x.abs() / 1e4).max(1e-3),
            "{name} sin({x:e}) = {ss:e}, std {s:e}"
        );
        assert!(
            (cc - c).abs() <= 1e-15 * c.abs() + 4e-16 * (x.abs() / 1e4).max(1e-3),
            "{name} cos({x:e}) = {cc:e}, std {c:e}"
        );
    }
}

#[test]
fn sin_cos_agrees_with_std_over_its_range() {
    let mut r = Lcg(7);
    for _ in 0..100_000 {
        check_sin_cos(r.range(-2.0 * PI, 2.0 * PI));
    }
    for _ in 0..100_000 {
        check_sin_cos(r.range(-SINCOS_LIMIT, SINCOS_LIMIT));
    }
    // Near the quadrant boundaries, where the reduction and the selection change.
    for k in -2000..=2000 {
        let x = k as f64 * PI / 4.0;
        for d in [-1e-9, -f64::EPSILON, 0.0, f64::EPSILON, 1e-9] {
            check_sin_cos(x + d * x.abs().max(1.0));
        }
    }
    // Tiny arguments keep full relative accuracy: sin x = x.
    for x in [1e-300, 1e-100, 1e-20, 1e-8, -1e-8, 0.0] {
        let (s, c) = sin_cos(x);
        assert!((s - x).abs() <= 1e-16 * x.abs() && c == 1.0, "sin_cos({x:e}) = ({s:e}, {c})");
    }
}

#[test]
fn sin_cos_falls_back_to_std_beyond_its_range() {
    for x in [SINCOS_LIMIT * 1.5, -3e7, 1e300] {
        assert_eq!(sin_cos(x), x.sin_cos());
    }
    let (s, c) = sin_cos(f64::NAN);
    assert!(s.is_nan() && c.is_nan());
    let (s, c) = sin_cos(f64::INFINITY);
    assert!(s.is_nan() && c.is_nan());
}

// ---- closed form

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn batch_closed_form_equals_scalar_closed_form(robot in general_rpr(), seed in any::<u64>(), n in 0usize..300) {
        let batch = RprBatch::from_robot(&robot).unwrap();
        let cf = RprClosedForm::from_robot(&robot).unwrap();
        prop_assert_eq!(batch.scalar(), &cf);
        let [q, qd, qdd] = rpr_states(n, 4.0 * PI, seed);
        let mut tau = vec![f64::NAN; 3 * n];
        batch.tau(split(&q), split(&qd), split(&qdd), split_mut(&mut tau)).unwrap();
        for i in 0..n {
            let want = cf.tau(&at(&q, i), &at(&qd, i), &at(&qdd, i));
            let got = at(&tau, i);
            for j in 0..3 {
                prop_assert!(close(got[j], want[j], 1e-12), "state {i} joint {j}: batch {} scalar {}", got[j], want[j]);
            }
        }
    }

    #[test]
    fn batch_closed_form_equals_rnea(robot in general_rpr(), seed in any::<u64>()) {
        let batch = RprBatch::from_robot(&robot).unwrap();
        let n = 64;
        let [q, qd, qdd] = rpr_states(n, PI, seed);
        let mut tau = vec![0.0; 3 * n];
        batch.tau(split(&q), split(&qd), split(&qdd), split_mut(&mut tau)).unwrap();
        let mut ws = DynData::new(&robot);
        for i in 0..n {
            let want = rnea(&robot, &mut ws, at(&q, i).as_slice(), at(&qd, i).as_slice(), at(&qdd, i).as_slice()).unwrap();
            let got = at(&tau, i);
            for j in 0..3 {
                prop_assert!(close(got[j], want[j], 1e-10), "state {i} joint {j}: batch {} rnea {}", got[j], want[j]);
            }
        }
    }
}

#[test]
fn batch_closed_form_handles_angles_beyond_the_vector_range() {
    let robot = Robot::report_arm();
    let batch = RprBatch::from_robot(&robot).unwrap();
    let cf = batch.scalar();
    let n = 40;
    let [mut q, qd, qdd] = rpr_states(n, PI, 3);
    q[5] = 2.0 * SINCOS_LIMIT;
    q[2 * n + 6] = -1e9;
    q[17] = f64::NAN;
    let mut tau = vec![0.0; 3 * n];
    batch.tau(split(&q), split(&qd), split(&qdd), split_mut(&mut tau)).unwrap();
    for i in 0..n {
        let want = cf.tau(&at(&q, i), &at(&qd, i), &at(&qdd, i));
        let got = at(&tau, i);
        if i == 17 {
            assert!(
                got.iter().all(|t| t.is_nan()) || got[1].is_nan(),
                "a NaN angle gives NaN torques: {got}"
            );
            continue;
        }
        for j in 0..3 {
            assert!(
                close(got[j], want[j], 1e-12),
                "state {i} joint {j}: batch {} scalar {}",
                got[j],
                want[j]
            );
        }
    }
}

#[test]
fn parallel_closed_form_equals_serial_bit_for_bit() {
    let robot = Robot::report_arm();
    let batch = RprBatch::from_robot(&robot).unwrap();
    let n = 5 * PAR_CHUNK + 37;
    let [mut q, qd, qdd] = rpr_states(n, 3.0 * PI, 11);
    q[PAR_CHUNK + 3] = 3.0 * SINCOS_LIMIT; // a fixed-up state in a later chunk
    let mut serial = vec![0.0; 3 * n];
    let mut parallel = vec![1.0; 3 * n];
    batch.tau(split(&q), split(&qd), split(&qdd), split_mut(&mut serial)).unwrap();
    batch.tau_par(split(&q), split(&qd), split(&qdd), split_mut(&mut parallel)).unwrap();
    for (i, (s, p)) in serial.iter().zip(&parallel).enumerate() {
        assert_eq!(s.to_bits(), p.to_bits(), "entry {i}: serial {s} parallel {p}");
    }
}

#[test]
fn closed_form_batch_rejects_mismatched_lengths_and_other_arms() {
    let robot = Robot::report_arm();
    let batch = RprBatch::from_robot(&robot).unwrap();
    let (a, b) = (vec![0.0; 10], vec![0.0; 9]);
    let (mut o1, mut o2, mut o3) = (vec![0.0; 10], vec![0.0; 10], vec![0.0; 10]);
    let err = batch.tau([&a, &a, &a], [&a, &b, &a], [&a, &a, &a], [&mut o1, &mut o2, &mut o3]).unwrap_err();
    assert!(
        matches!(err, DynError::Robot(DhError::Dimension { what: "qd[1]", expected: 10, got: 9 })),
        "{err}"
    );
    let err = batch
        .tau_par([&a, &a, &a], [&a, &a, &a], [&a, &a, &a], [&mut o1, &mut o2, &mut o3[..3]])
        .unwrap_err();
    assert!(
        matches!(err, DynError::Robot(DhError::Dimension { what: "tau[2]", expected: 10, got: 3 })),
        "{err}"
    );
    let arm = rpr_dh::strategy::RprParams::REPORT.robot();
    let mut joints = arm.joints().to_vec();
    joints.push(joints[2].clone());
    joints[3].name = "theta4".into();
    let four =
        Robot::new("four", arm.convention(), arm.gravity(), joints, *arm.tool().dh().unwrap()).unwrap();
    assert!(matches!(RprBatch::from_robot(&four), Err(DynError::NotRpr { .. })));
}

// ---- generic RNEA

fn random_states(dof: usize, n: usize, seed: u64) -> [Vec<f64>; 3] {
    let mut r = Lcg(seed);
    let mut v = || (0..dof * n).map(|_| r.range(-2.0, 2.0)).collect::<Vec<f64>>();
    [v(), v(), v()]
}

fn column(v: &[f64], dof: usize, i: usize) -> Vec<f64> {
    let n = v.len() / dof;
    (0..dof).map(|j| v[j * n + i]).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn rnea_batch_equals_rnea(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>(), n in 0usize..40) {
        let dof = robot.dof();
        let [mut q, qd, qdd] = random_states(dof, n, seed);
        // Beyond the vectorised sine's range: that lane group uses std's. (At 1e6 rad the
        // rounding of `offset + q`, 1e-10 rad, which RNEA may or may not do, shows.)
        let big = robot.joints().iter().position(|j| j.kind == rpr_dh::JointKind::Revolute).filter(|_| n > 9);
        if let Some(j) = big {
            q[j * n + 3] = 1e6;
        }
        let mut tau = vec![f64::NAN; dof * n];
        let mut looped = vec![f64::NAN; dof * n];
        let mut ws = BatchData::new(&robot);
        rnea_batch(&robot, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
        rnea_batch_loop(&robot, &mut ws, &q, &qd, &qdd, &mut looped).unwrap();
        let mut dws = DynData::new(&robot);
        for i in 0..n {
            let want = rnea(&robot, &mut dws, &column(&q, dof, i), &column(&qd, dof, i), &column(&qdd, dof, i)).unwrap();
            let got = column(&tau, dof, i);
            let got_loop = column(&looped, dof, i);
            for j in 0..dof {
                let tol = if big.is_some() && i == 3 { 1e-8 } else { 1e-12 };
                prop_assert!(close(got[j], want[j], tol), "state {i} joint {j}: lanes {} rnea {}", got[j], want[j]);
                prop_assert_eq!(got_loop[j].to_bits(), want[j].to_bits(), "state {} joint {}: the loop is rnea", i, j);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    #[test]
    fn parallel_rnea_equals_serial_bit_for_bit(robot in rpr_dh::strategy::any_robots(1..=7), seed in any::<u64>()) {
        let dof = robot.dof();
        let n = 2 * RNEA_PAR_CHUNK + 7;
        let [q, qd, qdd] = random_states(dof, n, seed);
        let mut serial = vec![0.0; dof * n];
        let mut parallel = vec![1.0; dof * n];
        rnea_batch(&robot, &mut BatchData::new(&robot), &q, &qd, &qdd, &mut serial).unwrap();
        rnea_batch_par(&robot, &q, &qd, &qdd, &mut parallel).unwrap();
        for (i, (s, p)) in serial.iter().zip(&parallel).enumerate() {
            prop_assert_eq!(s.to_bits(), p.to_bits(), "entry {}: serial {} parallel {}", i, s, p);
        }
    }
}

#[test]
fn rnea_batch_rejects_mismatched_lengths_and_workspaces() {
    let robot = Robot::report_arm();
    let mut ws = BatchData::new(&robot);
    let (a, mut tau) = (vec![0.0; 12], vec![0.0; 12]);
    let err = rnea_batch(&robot, &mut ws, &a, &a[..9], &a, &mut tau).unwrap_err();
    assert!(
        matches!(err, DynError::Robot(DhError::Dimension { what: "qd batch", expected: 12, got: 9 })),
        "{err}"
    );
    let err = rnea_batch(&robot, &mut ws, &a[..11], &a[..11], &a[..11], &mut tau[..11]).unwrap_err();
    assert!(matches!(err, DynError::Robot(DhError::Dimension { expected: 9, got: 11, .. })), "{err}");
    let err = rnea_batch_par(&robot, &a, &a, &a[..3], &mut tau).unwrap_err();
    assert!(matches!(err, DynError::Robot(DhError::Dimension { what: "qdd batch", .. })), "{err}");
    let two = Robot::new(
        "two",
        robot.convention(),
        robot.gravity(),
        robot.joints()[..2].to_vec(),
        *robot.tool().dh().unwrap(),
    )
    .unwrap();
    let err = rnea_batch(&two, &mut ws, &a, &a, &a, &mut tau).unwrap_err();
    assert!(matches!(err, DynError::DataMismatch { built_for: 3, robot: 2 }), "{err}");
    let err = rnea_batch_loop(&two, &mut ws, &a, &a, &a, &mut tau).unwrap_err();
    assert!(matches!(err, DynError::DataMismatch { built_for: 3, robot: 2 }), "{err}");
}

// ---- allocation

#[test]
fn serial_batch_paths_allocate_nothing() {
    let robot = Robot::report_arm();
    let batch = RprBatch::from_robot(&robot).unwrap();
    let n = 3000;
    let [mut q, qd, qdd] = rpr_states(n, PI, 5);
    q[10] = 1e7; // the scalar fix-up path too
    let mut tau = vec![0.0; 3 * n];
    let mut ws = BatchData::new(&robot);
    // Warm up (run-time CPU feature detection caches its answer on first use).
    batch.tau(split(&q), split(&qd), split(&qdd), split_mut(&mut tau)).unwrap();
    let count = allocations_in(|| {
        for _ in 0..3 {
            batch.tau(split(&q), split(&qd), split(&qdd), split_mut(&mut tau)).unwrap();
            rnea_batch(&robot, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
            rnea_batch_loop(&robot, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
        }
    });
    assert_eq!(count, 0, "the serial batch paths allocated {count} times");
    assert!(tau.iter().all(|t| t.is_finite()));
}

#[test]
fn counting_allocator_counts() {
    let count = allocations_in(|| {
        let v: Vec<f64> = std::hint::black_box(vec![1.0; 8]);
        assert_eq!(v.len(), 8);
    });
    assert!(count >= 1, "the allocator must see this allocation");
}
