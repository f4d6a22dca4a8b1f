//! Regressions found by the robustness work (tests/tests/edge_cases.rs has the full sweep).

use std::f64::consts::PI;

use rpr_dh::strategy::RprParams;
use rpr_kin::{KinData, KinError, PlanarPose, ik_closed_form, wrap_angle};

/// Huge angles (|a| >= 1e15) were wrapped to `a mod 2pi - pi`, off by pi.
#[test]
fn wrap_angle_of_huge_angles_keeps_sin_and_cos() {
    for a in [1e15 + 0.25, -1e15 - 0.25, 3e15, 1e16, -7.5e17] {
        let w = wrap_angle(a);
        assert!(w > -PI && w <= PI, "wrap({a}) = {w}");
        // TAU carries a relative error of ~1e-16, so k * TAU is off by up to |a| * 1e-16.
        let tol = 4.0 * a.abs() * f64::EPSILON;
        assert!((w.sin() - a.sin()).abs() <= tol && (w.cos() - a.cos()).abs() <= tol, "wrap({a}) = {w}");
    }
}

/// The boundary tolerance of the closed-form IK was absolute (1e-12 m^2), so on an arm with
/// l1 = 1e-6 m (l1^2 = 1e-12 m^2) every wrist point in the hole counted as on the boundary.
#[test]
fn micro_scale_hole_is_unreachable() {
    let l = 1e-6;
    let robot = RprParams { l1: l, l3: l, m: [1.0; 3], g: 9.81 }.robot();
    let ws = KinData::new(&robot);
    // Wrist point at l1/2 from the base axis (phi = 0: the tool is l3 further along x).
    match ik_closed_form(&robot, &ws, PlanarPose::new(0.5 * l + l, 0.0, 0.0)) {
        Err(KinError::Unreachable { short, .. }) => assert!((short - 0.5 * l).abs() < 1e-15, "{short}"),
        other => panic!("expected unreachable, got {other:?}"),
    }
    // Exactly on the boundary it is still reachable, with d2 = 0.
    let [plus, _] = ik_closed_form(&robot, &ws, PlanarPose::new(2.0 * l, 0.0, 0.0)).unwrap();
    assert!(plus.q[1].abs() <= 1e-12, "{plus:?}");
}
