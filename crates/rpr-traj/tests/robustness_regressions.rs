//! Regressions found by the robustness work: a type error showed serde's internal enum name
//! and not the key; an unreachable sample stated the pose twice.

use rpr_traj::{JointEvaluator, Scenario, TrajError};

#[test]
fn a_number_of_the_wrong_type_names_the_key() {
    let e = Scenario::from_toml_str("dt = [0.01]\n[motion]\nspace = \"joint\"\nprofile = \"cubic\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("<string>:1:6: field `dt`: expected a number or a string expression"), "{e}");
    assert!(!e.contains("RawNum"), "{e}");
}

#[test]
fn an_unreachable_sample_states_the_pose_once() {
    let s = Scenario::from_toml_str(
        "dt = 0.01\nbranch = \"d2+\"\n[motion]\nspace = \"task\"\nprofile = \"cubic\"\n\
         [[motion.waypoint]]\nt = 0.0\nat = [1.5, 2.0, \"pi/2\"]\n\
         [[motion.waypoint]]\nt = 1.0\nat = [0.2, 0.9, \"pi/2\"]\n",
    )
    .unwrap();
    let mut ev = JointEvaluator::new(&s.robot, &s.trajectory).unwrap();
    let e = ev.eval(1.0, None).unwrap_err();
    assert!(matches!(e, TrajError::Unreachable { .. }), "{e:?}");
    let msg = e.to_string();
    assert_eq!(msg.matches("unreachable").count(), 1, "{msg}");
    assert!(msg.contains("m short") && msg.contains("at t = 1 s"), "{msg}");
}

/// The key lookup of a syntax-error message must not slice inside a multi-byte character
/// (the same bug cargo-fuzz found in rpr-dh's loader).
#[test]
fn multibyte_key_before_equals_does_not_panic() {
    for t in ["nTv\u{feff} = =+", "é = 1", "dt = 0.01\n[motion]\nspacé = 3", "ü=\u{feff}=", "\u{feff}dt = [1"]
    {
        assert!(Scenario::from_toml_str(t).is_err());
    }
}
