//! Regressions found by the robustness work: TOML type errors used to show serde's internal
//! names (`untagged enum RawNum`, `struct RawLimits`) and not the key.

use rpr_dh::Robot;

fn err(text: &str) -> String {
    Robot::from_toml_str(text).unwrap_err().to_string()
}

#[test]
fn a_number_of_the_wrong_type_names_the_key_in_plain_words() {
    let e = err("[[joint]]\nname = \"j\"\nkind = \"revolute\"\n[joint.link]\nmass = [1.0]\n");
    assert!(
        e.starts_with("<string>:5:8: joint 1 (\"j\"): field `mass`: expected a number or a string"),
        "{e}"
    );
    assert!(!e.contains("RawNum") && !e.contains("untagged"), "{e}");
}

#[test]
fn a_table_of_the_wrong_shape_names_its_fields() {
    let e = err("[[joint]]\nkind = \"revolute\"\nlimits = [1.0, 2.0]\n");
    assert!(e.contains("field `limits`") && e.contains("{ lower, upper, velocity, effort }"), "{e}");
    assert!(!e.contains("Raw"), "{e}");
    let e = err("[[joint]]\nkind = 3\n");
    assert!(e.contains("field `kind`: invalid type: integer `3`, expected a string"), "{e}");
    // A message that names its key already is left alone.
    let e = err("[[joint]]\nkind = \"revolute\"\nmas = 1\n");
    assert!(e.contains("unknown field `mas`") && !e.contains("field `mas`:"), "{e}");
}

/// Found by cargo-fuzz (robot_toml): a multi-byte character (a BOM) before `=` on the line
/// of a syntax error panicked the key lookup of the message (slicing inside a char).
#[test]
fn fuzz_crash_multibyte_key_before_equals() {
    let crash: &[u8] = &[
        110, 84, 118, 239, 187, 191, 32, 61, 32, 61, 43, 0, 0, 0, 0, 0, 0, 0, 97, 32, 13, 0, 35, 0, 59, 13,
        0, 35, 0, 33, 33, 34, 116, 104, 101, 116, 97, 48, 34, 10, 107, 105, 110, 100, 32, 33, 33, 33, 33, 33,
        33, 33, 33, 33, 33, 33, 116, 32, 61, 32, 10,
    ];
    let text = std::str::from_utf8(crash).unwrap();
    assert!(Robot::from_toml_str(text).is_err());
    for t in [
        "é = 1",
        "[[joint]]\nkind = \"revolute\"\nnamé = 3",
        "x\u{feff} = =",
        "ü=\u{feff}=",
        "\u{feff}a = [1",
    ] {
        let _ = Robot::from_toml_str(t);
    }
}
