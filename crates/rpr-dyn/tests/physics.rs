//! The report's arm against PHYSICS.md: its closed forms of M and G (evaluated here,
//! independently of the crate), the pick-and-place reference states and torques.

use nalgebra::{Matrix3, Vector3};
use rpr_dh::Robot;
use rpr_dyn::*;

const L1: f64 = 0.8;
const L3: f64 = 0.8;
const M1: f64 = 1.0;
const M2: f64 = 1.0;
const M3: f64 = 1.0;
const G: f64 = 9.81;

/// PHYSICS.md's M(q).
fn physics_m(q: &[f64; 3]) -> Matrix3<f64> {
    let (d2, (s3, c3)) = (q[1], q[2].sin_cos());
    let m11 = M1 * L1 * L1 / 3.0
        + (M2 + M3) * (L1 * L1 + d2 * d2)
        + M3 * (L3 * L3 / 3.0 + L1 * L3 * c3 - L3 * d2 * s3);
    let m12 = -(M2 + M3) * L1 - M3 * L3 * c3 / 2.0;
    let m13 = M3 * L3 * L3 / 3.0 + M3 * L3 * (L1 * c3 - d2 * s3) / 2.0;
    let m22 = M2 + M3;
    let m23 = -M3 * L3 * c3 / 2.0;
    let m33 = M3 * L3 * L3 / 3.0;
    Matrix3::new(m11, m12, m13, m12, m22, m23, m13, m23, m33)
}

/// PHYSICS.md's G(q).
fn physics_g(q: &[f64; 3]) -> Vector3<f64> {
    let (s1, c1) = q[0].sin_cos();
    let c13 = (q[0] + q[2]).cos();
    let d2 = q[1];
    Vector3::new(
        G * (M1 * L1 * c1 / 2.0 + (M2 + M3) * (L1 * c1 + d2 * s1) + M3 * L3 * c13 / 2.0),
        -(M2 + M3) * G * c1,
        M3 * G * L3 * c13 / 2.0,
    )
}

/// The pick-and-place states of PHYSICS.md's table (t = 0, 0.5, 1, 1.5, 2).
const TABLE: [[f64; 3]; 5] = [
    [1.815985, 1.746425, -0.245189],
    [1.761110, 2.190890, -0.190314],
    [1.725670, 2.655184, -0.154873],
    [1.815907, 2.777139, -0.245111],
    [1.900167, 2.915476, -0.329370],
];

#[test]
fn mass_matrix_and_gravity_match_physics_md_on_the_pick_and_place_states() {
    let robot = Robot::report_arm();
    let mut ws = DynData::new(&robot);
    for q in TABLE.iter().chain([[0.0, 2.0, 0.0], [-2.1, 0.3, 2.9]].iter()) {
        let m = crba(&robot, &mut ws, q).unwrap();
        let want = physics_m(q);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (m[(i, j)] - want[(i, j)]).abs() < 1e-12,
                    "M{}{} at {q:?}: {} vs {}",
                    i + 1,
                    j + 1,
                    m[(i, j)],
                    want[(i, j)]
                );
            }
        }
        let g = gravity(&robot, &mut ws, q).unwrap();
        let want = physics_g(q);
        for i in 0..3 {
            assert!((g[i] - want[i]).abs() < 1e-12, "G{} at {q:?}: {} vs {}", i + 1, g[i], want[i]);
        }
        // At rest the torque is G.
        let tau = rnea(&robot, &mut ws, q, &[0.0; 3], &[0.0; 3]).unwrap();
        assert!((0..3).all(|i| (tau[i] - want[i]).abs() < 1e-12));
    }
}

#[test]
fn torque_at_the_start_of_pick_and_place_matches_physics_md() {
    // t = 0: qd = 0, task acceleration (xdd, ydd, phidd) = (6, 0, 0) (x = 1.5 + 3t^2 - 2t^3).
    // With qd = 0, Jdot qd = 0 and qdd = J^-1 xdd, J the planar Jacobian written out here.
    let q = TABLE[0];
    let (t1, d2, t3) = (q[0], q[1], q[2]);
    let (s1, c1) = t1.sin_cos();
    let (s13, c13) = (t1 + t3).sin_cos();
    let j = Matrix3::new(
        -L3 * s13 - L1 * s1 + d2 * c1,
        s1,
        -L3 * s13,
        L3 * c13 + L1 * c1 + d2 * s1,
        -c1,
        L3 * c13,
        1.0,
        0.0,
        1.0,
    );
    let qdd = j.lu().solve(&Vector3::new(6.0, 0.0, 0.0)).unwrap();
    let robot = Robot::report_arm();
    let tau = rnea_alloc(&robot, &q, &[0.0; 3], qdd.as_slice()).unwrap();
    let want = [11.499579, 16.403652, -2.4];
    for i in 0..3 {
        // The table's q has 6 decimals, so the torque agrees to about 1e-5.
        assert!((tau[i] - want[i]).abs() < 2e-4, "tau{} = {} vs {}", i + 1, tau[i], want[i]);
    }
}

/// The report's pick-and-place motion (PHYSICS.md): task position, velocity and
/// acceleration at time t, phi held at pi/2. `right` picks segment B at t = 1.
fn task(t: f64, right: bool) -> ([f64; 2], [f64; 2], [f64; 2]) {
    if t < 1.0 || (t == 1.0 && !right) {
        ([1.5 + 3.0 * t * t - 2.0 * t * t * t, 2.0], [6.0 * t - 6.0 * t * t, 0.0], [6.0 - 12.0 * t, 0.0])
    } else {
        (
            [2.5, 4.5 - 6.0 * t + 4.5 * t * t - t * t * t],
            [0.0, -6.0 + 9.0 * t - 3.0 * t * t],
            [0.0, 9.0 - 6.0 * t],
        )
    }
}

#[test]
fn torques_along_pick_and_place_match_the_physics_md_table() {
    // q by PHYSICS.md's IK (branch d2 > 0), qd = J^-1 xdot, qdd = J^-1 (xddot - Jdot qd),
    // with J and Jdot of the planar (x, y, phi) map written out here.
    let phi = std::f64::consts::FRAC_PI_2;
    let rows: [(f64, bool, [f64; 3]); 6] = [
        (0.0, false, [11.499579, 16.403652, -2.4]),
        (0.5, false, [38.533552, 3.711456, 0.0]),
        (1.0, false, [65.319066, -8.829891, 2.4]),
        (1.0, true, [63.682857, 3.952011, 0.0]),
        (1.5, true, [48.086243, 4.761068, 0.0]),
        (2.0, true, [32.573074, 4.405353, 0.0]),
    ];
    let robot = Robot::report_arm();
    let mut ws = DynData::new(&robot);
    for (t, right, want) in rows {
        let (x, xd, xdd) = task(t, right);
        let (xp, yp) = (x[0] - L3 * phi.cos(), x[1] - L3 * phi.sin());
        let d2 = (xp * xp + yp * yp - L1 * L1).sqrt();
        let t1 = yp.atan2(xp) + d2.atan2(L1);
        let q = [t1, d2, phi - t1];
        let (s1, c1) = t1.sin_cos();
        let (s13, c13) = phi.sin_cos();
        let j = Matrix3::new(
            -L3 * s13 - L1 * s1 + d2 * c1,
            s1,
            -L3 * s13,
            L3 * c13 + L1 * c1 + d2 * s1,
            -c1,
            L3 * c13,
            1.0,
            0.0,
            1.0,
        );
        let lu = j.lu();
        let qd = lu.solve(&Vector3::new(xd[0], xd[1], 0.0)).unwrap();
        let (w1, v2, w13) = (qd.x, qd.y, qd.x + qd.z);
        let jd = Matrix3::new(
            -L3 * c13 * w13 - L1 * c1 * w1 + v2 * c1 - d2 * s1 * w1,
            c1 * w1,
            -L3 * c13 * w13,
            -L3 * s13 * w13 - L1 * s1 * w1 + v2 * s1 + d2 * c1 * w1,
            s1 * w1,
            -L3 * s13 * w13,
            0.0,
            0.0,
            0.0,
        );
        let qdd = lu.solve(&(Vector3::new(xdd[0], xdd[1], 0.0) - jd * qd)).unwrap();
        let tau = rnea(&robot, &mut ws, &q, qd.as_slice(), qdd.as_slice()).unwrap();
        for i in 0..3 {
            assert!(
                (tau[i] - want[i]).abs() < 2e-6,
                "t = {t} ({}): tau{} = {} vs {}",
                if right { "+" } else { "-" },
                i + 1,
                tau[i],
                want[i]
            );
        }
        // The table's q (6 decimals) is the IK solution.
        let row_q = match (t, right) {
            (0.0, _) => TABLE[0],
            (0.5, _) => TABLE[1],
            (1.0, _) => TABLE[2],
            (1.5, _) => TABLE[3],
            _ => TABLE[4],
        };
        assert!((0..3).all(|i| (q[i] - row_q[i]).abs() < 1e-6), "{q:?} vs {row_q:?}");
    }
}
