//! `Robot::from_toml_str` on arbitrary text: an error or a valid robot, never a panic;
//! a robot that loads round-trips through `to_toml_string`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(robot) = rpr_dh::Robot::from_toml_str(text) {
        assert!(robot.dof() >= 1 && robot.dof() <= rpr_dh::MAX_JOINTS);
        let again = rpr_dh::Robot::from_toml_str(&robot.to_toml_string()).expect("round trip loads");
        assert_eq!(robot, again);
    } else if let Err(e) = rpr_dh::Robot::from_toml_str(text) {
        let msg = e.to_string();
        assert!(!msg.is_empty());
    }
});
