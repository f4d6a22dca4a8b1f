//! Every robot file shipped in configs/ loads and survives a TOML round trip.

use rpr_dh::Robot;

#[test]
fn every_config_robot_loads_and_round_trips() {
    let dir = rpr_tests::workspace_root().join("configs");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let robot = Robot::from_toml_file(&path).unwrap_or_else(|e| panic!("{e}"));
            let again = Robot::from_toml_str(&robot.to_toml_string()).unwrap();
            assert_eq!(robot, again, "{}", path.display());
            n += 1;
        }
    }
    assert!(n >= 2, "expected at least two robot files in configs/");
}

#[test]
fn built_in_arm_is_configs_rpr_toml() {
    let file = Robot::from_toml_file(rpr_tests::workspace_root().join("configs/rpr.toml")).unwrap();
    assert_eq!(file, Robot::report_arm());
}
