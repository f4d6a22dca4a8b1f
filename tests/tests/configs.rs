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

/// Every robot-file example in README.md (a ```toml block with a `[[joint]]`) loads, so
/// the documentation cannot drift from the reader.
#[test]
fn readme_robot_examples_load() {
    let text = std::fs::read_to_string(rpr_tests::workspace_root().join("README.md")).unwrap();
    let mut blocks = 0;
    for (k, block) in text.split("```toml\n").skip(1).enumerate() {
        let body = block.split("```").next().unwrap();
        if !body.contains("[[joint]]") {
            continue;
        }
        let robot = rpr_dh::Robot::from_toml_str_named(body, &format!("README.md toml block {}", k + 1))
            .unwrap_or_else(|e| panic!("{e}\n{body}"));
        assert!(robot.dof() >= 1);
        blocks += 1;
    }
    assert!(blocks >= 2, "README has {blocks} robot examples");
}
