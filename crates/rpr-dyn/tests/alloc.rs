//! A counting global allocator proves that the hot paths allocate nothing once the
//! workspace exists.

use nalgebra::Vector3;
use rpr_dh::Robot;
use rpr_dh::alloc_count::count;
use rpr_dyn::*;

#[global_allocator]
static ALLOC: rpr_dh::alloc_count::CountingAlloc = rpr_dh::alloc_count::CountingAlloc;

#[test]
fn hot_paths_allocate_nothing() {
    // One test function, so no other test thread allocates while we count.
    for robot in [Robot::report_arm(), seven_dof()] {
        let n = robot.dof();
        let mut ws = DynData::new(&robot);
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
        let tau = rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
        let (_, k) = count(|| {
            let mut acc = 0.0;
            for _ in 0..10 {
                acc += rnea(&robot, &mut ws, &q, &qd, &qdd).unwrap()[0];
                acc += crba(&robot, &mut ws, &q).unwrap()[(0, 0)];
                acc += coriolis_matrix(&robot, &mut ws, &q, &qd).unwrap()[(0, 0)];
                acc += gravity(&robot, &mut ws, &q).unwrap()[0];
                acc += velocity_terms(&robot, &mut ws, &q, &qd).unwrap()[0];
                acc += nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap()[0];
                acc += forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap()[0];
                acc += energy(&robot, &mut ws, &q, &qd).unwrap().total;
                acc += kinetic_energy(&robot, &mut ws, &q, &qd).unwrap();
                acc += potential_energy(&robot, &mut ws, &q).unwrap();
                acc += power(&tau, &qd).unwrap();
            }
            acc
        });
        assert_eq!(k, 0, "{} allocations for a {n}-joint robot", k);
    }
    let robot = Robot::report_arm();
    let cf = RprClosedForm::from_robot(&robot).unwrap();
    let (q, qd, qdd) =
        (Vector3::new(0.3, 2.0, -0.4), Vector3::new(0.5, -0.2, 1.0), Vector3::new(1.0, 2.0, 3.0));
    let (_, k) = count(|| {
        let t = cf.tau(&q, &qd, &qdd);
        let m = cf.mass_matrix(&q);
        let c = cf.coriolis(&q, &qd);
        let v = cf.velocity_terms(&q, &qd);
        let g = cf.gravity(&q);
        t.x + m[(0, 0)] + c[(0, 1)] + v.y + g.z
    });
    assert_eq!(k, 0);
    // The counter works: an allocating twin is seen.
    let (_, k) = count(|| rnea_alloc(&robot, &[0.0; 3], &[0.0; 3], &[0.0; 3]).unwrap());
    assert!(k > 0);
}

fn seven_dof() -> Robot {
    use proptest::strategy::{Strategy, ValueTree};
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    rpr_dh::strategy::robots(7..=7).new_tree(&mut runner).unwrap().current()
}
