//! The hot paths allocate nothing once the workspace exists: a counting global allocator
//! counts the allocations made by this thread while they run.

use std::f64::consts::FRAC_PI_2;

use rpr_dh::Robot;
use rpr_kin::*;

#[global_allocator]
static ALLOC: rpr_dh::alloc_count::CountingAlloc = rpr_dh::alloc_count::CountingAlloc;

fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let (r, n) = rpr_dh::alloc_count::count(f);
    (n, r)
}

#[test]
fn hot_paths_allocate_nothing() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let q = [0.4, 2.1, -0.3];
    let qd = [0.5, -0.2, 1.0];
    let target = PlanarPose::new(1.5, 2.0, FRAC_PI_2);
    // the counter works
    let (n, v) = allocations(|| vec![1.0; 3]);
    assert_eq!((n, v.len()), (1, 3));

    let (n, _) = allocations(|| {
        for _ in 0..10 {
            forward_kinematics(&robot, &mut ws, &q).unwrap();
            tool_pose(&robot, &mut ws, &q).unwrap();
            planar_pose(&robot, &ws, &q).unwrap();
            jacobian(&robot, &mut ws, &q).unwrap();
            jacobian_dot(&robot, &mut ws, &q, &qd).unwrap();
            jacobian_and_dot(&robot, &mut ws, &q, &qd).unwrap();
            planar_jacobian(&robot, &mut ws, &q).unwrap();
            planar_jacobian_dot(&robot, &mut ws, &q, &qd).unwrap();
            planar_jacobian_and_dot(&robot, &mut ws, &q, &qd).unwrap();
            ik_closed_form(&robot, &ws, target).unwrap();
            planar_joint_rates(&robot, &mut ws, &q, [0.1, 0.2, 0.3], [0.0, 0.1, 0.0]).unwrap();
        }
    });
    assert_eq!(n, 0, "the hot paths allocated {n} times");
}
