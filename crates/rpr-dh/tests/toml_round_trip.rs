//! load / save / load gives an equal robot.

use proptest::prelude::*;
use rpr_dh::Robot;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn random_robots_round_trip(robot in rpr_dh::strategy::any_robots(1..=7)) {
        let text = robot.to_toml_string();
        let again = Robot::from_toml_str(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&robot, &again);
        prop_assert_eq!(text, again.to_toml_string());
    }

    #[test]
    fn random_robots_with_armature_and_friction_round_trip(
        robot in rpr_dh::strategy::any_robots_with_drives(1..=7)
    ) {
        let text = robot.to_toml_string();
        let again = Robot::from_toml_str(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&robot, &again);
        prop_assert_eq!(text, again.to_toml_string());
    }

    #[test]
    fn random_rpr_arms_round_trip(robot in rpr_dh::strategy::rpr_arms()) {
        let again = Robot::from_toml_str(&robot.to_toml_string()).unwrap();
        prop_assert_eq!(robot, again);
    }
}

#[test]
fn report_arm_round_trips_and_keeps_unbounded_limits_unbounded() {
    let robot = Robot::report_arm();
    let again = Robot::from_toml_str(&robot.to_toml_string()).unwrap();
    assert_eq!(robot, again);

    let free = Robot::from_toml_str("[[joint]]\nkind = \"revolute\"\n").unwrap();
    let text = free.to_toml_string();
    assert!(!text.contains("inf"), "{text}");
    let again = Robot::from_toml_str(&text).unwrap();
    assert_eq!(again.joint(0).limits, rpr_dh::Limits::UNBOUNDED);
    assert_eq!(free, again);
}

#[test]
fn file_round_trip_through_disk() {
    let dir = std::env::temp_dir().join(format!("rpr-dh-roundtrip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm.toml");
    std::fs::write(&path, Robot::report_arm().to_toml_string()).unwrap();
    let again = Robot::from_toml_file(&path).unwrap();
    assert_eq!(again, Robot::report_arm());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn defaults_are_documented_values() {
    let r = Robot::from_toml_str("[[joint]]\nkind = \"prismatic\"\n").unwrap();
    assert_eq!(r.name(), "robot");
    assert_eq!(r.convention(), rpr_dh::Convention::Modified);
    assert_eq!(r.gravity(), nalgebra::Vector3::new(0.0, 0.0, -9.81));
    assert_eq!(r.joint(0).name, "q1");
    assert_eq!(r.joint(0).link, rpr_dh::Link::MASSLESS);
    assert!(r.tool().is_identity());
    let r = Robot::from_toml_str(
        "[[joint]]\nkind = \"revolute\"\n[joint.link]\nmass = 2\ninertia = { izz = 0.5, ixx = 0.25, iyy = 0.25 }\n",
    )
    .unwrap();
    let i = r.joint(0).link.inertia;
    assert_eq!((i[(0, 1)], i[(0, 2)], i[(1, 2)]), (0.0, 0.0, 0.0));
    assert_eq!(r.joint(0).link.mass, 2.0);
}

#[test]
fn angle_strings_in_files() {
    let r = Robot::from_toml_str(
        "[[joint]]\nkind = \"revolute\"\nalpha = \"-pi/4\"\ntheta = \"90deg\"\nlimits = { lower = \"-3*pi/4\", upper = \"3*pi/4\" }\n",
    )
    .unwrap();
    let j = r.joint(0);
    assert!((j.dh().unwrap().alpha + std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    assert!((j.dh().unwrap().theta - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((j.limits.upper - 3.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-15);
}

#[test]
fn axes_that_normalise_to_a_norm_just_under_one_round_trip() {
    // [1, 0, 1] normalises to 0.7071067811865475 twice, of norm 1 - 1.1e-16; normalising that
    // again gave ...476, so the written file read back as a different robot (found by the
    // urdf_import fuzz target).
    let text = "[[joint]]\nkind = \"revolute\"\norigin = { xyz = [0.0, 0.0, 0.0] }\naxis = [1.0, 0.0, 1.0]\n";
    let robot = Robot::from_toml_str(text).unwrap();
    let again = Robot::from_toml_str(&robot.to_toml_string()).unwrap();
    assert_eq!(robot, again);
}

#[test]
fn armature_and_friction_are_read_with_zero_defaults() {
    let r = Robot::from_toml_str(
        "[[joint]]\nkind = \"revolute\"\narmature = 0.25\nfriction = { viscous = 0.5, coulomb = 1.5 }\n\
         [[joint]]\nkind = \"prismatic\"\nfriction = { coulomb = \"2/4\" }\n[[joint]]\nkind = \"revolute\"\n",
    )
    .unwrap();
    assert_eq!((r.joint(0).armature, r.joint(0).friction), (0.25, rpr_dh::Friction::new(0.5, 1.5)));
    assert_eq!((r.joint(1).armature, r.joint(1).friction), (0.0, rpr_dh::Friction::new(0.0, 0.5)));
    assert_eq!((r.joint(2).armature, r.joint(2).friction), (0.0, rpr_dh::Friction::NONE));
    assert!(r.has_drive_terms() && !Robot::report_arm().has_drive_terms());
    let text = r.to_toml_string();
    assert!(text.contains("armature = 0.25") && text.contains("coulomb = 0.5"), "{text}");
    assert_eq!(Robot::from_toml_str(&text).unwrap(), r);
    // A robot without them writes neither key.
    let plain = Robot::report_arm().to_toml_string();
    assert!(!plain.contains("armature") && !plain.contains("friction"), "{plain}");
    // sign(0) = 0: no Coulomb torque at rest.
    let f = rpr_dh::Friction::new(0.5, 1.5);
    assert_eq!((f.torque(0.0), f.torque(2.0), f.torque(-2.0)), (0.0, 2.5, -2.5));
}
