//! One test per validation rule: each error names the file, joint, field, value and rule,
//! and (for robots read from text) the line and column.

use nalgebra::{Matrix3, Vector3};
use rpr_dh::strategy::{reference_frames, reference_tool_pose};
use rpr_dh::{Convention, DhError, DhRow, Joint, JointKind, Link, Robot, Rule};

/// A valid two-joint robot file; `patch` replaces one line (matched by its start) or appends.
fn file(patch: &[(&str, &str)]) -> String {
    let mut text = String::from(
        r#"name = "test arm"
convention = "modified"
gravity = [0.0, -9.81, 0.0]

[[joint]]
name = "shoulder"
kind = "revolute"
alpha = 0.0
a = 0.0
limits = { lower = -3.0, upper = 3.0, velocity = 2.0, effort = 50.0 }
[joint.link]
mass = 1.0
com = [0.25, 0.0, 0.0]
inertia = { ixx = 0.01, iyy = 0.02, izz = 0.02 }

[[joint]]
name = "slider"
kind = "prismatic"
alpha = "pi/2"
a = 0.5
limits = { lower = 0.0, upper = 1.0, velocity = 1.0, effort = 20.0 }
[joint.link]
mass = 0.5
com = [0.0, 0.0, 0.0]
inertia = { ixx = 0.001, iyy = 0.001, izz = 0.001 }

[tool]
a = 0.3
"#,
    );
    for (start, replacement) in patch {
        // replace the *last* line that starts with `start` (joint 2's), or the first if `start` begins with '1:'
        let (which_first, start) = match start.strip_prefix("1:") {
            Some(s) => (true, s),
            None => (false, *start),
        };
        let lines: Vec<&str> = text.lines().collect();
        let idx = if which_first {
            lines.iter().position(|l| l.starts_with(start))
        } else {
            lines.iter().rposition(|l| l.starts_with(start))
        };
        let mut out: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        match idx {
            Some(i) => out[i] = replacement.to_string(),
            None => out.push(replacement.to_string()),
        }
        text = out.join("\n") + "\n";
    }
    text
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle in text") + 1
}

fn load(text: &str) -> DhError {
    Robot::from_toml_str_named(text, "arm.toml").expect_err("the file should be rejected")
}

/// Asserts an `Invalid` error with the rule, joint, field and line.
fn assert_invalid(
    err: &DhError,
    rule: fn(&Rule) -> bool,
    joint: Option<(usize, &str)>,
    field: &str,
    line: Option<usize>,
) {
    let msg = err.to_string();
    let r = err.rule().unwrap_or_else(|| panic!("not a validation error: {msg}"));
    assert!(rule(r), "wrong rule {r:?}: {msg}");
    let at = err.location().unwrap();
    assert_eq!(at.joint.as_ref().map(|(i, n)| (*i, n.as_str())), joint, "{msg}");
    assert_eq!(at.field, field, "{msg}");
    assert_eq!(at.file.as_deref(), Some("arm.toml"), "{msg}");
    if let Some(l) = line {
        assert_eq!(at.line_col.map(|(l, _)| l), Some(l), "{msg}");
        assert!(msg.contains(&format!("arm.toml:{l}:")), "{msg}");
    }
    assert!(msg.contains(field), "{msg}");
    if let Some((i, n)) = joint {
        assert!(msg.contains(&format!("joint {i}")) && msg.contains(n), "{msg}");
    }
}

#[test]
fn the_template_is_valid() {
    let r = Robot::from_toml_str(&file(&[])).unwrap();
    assert_eq!(r.dof(), 2);
    assert!((r.joint(1).dh().unwrap().alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn misspelt_key_names_joint_and_line() {
    let text = file(&[("mass = 0.5", "mas = 0.5")]);
    let err = load(&text);
    let msg = err.to_string();
    let DhError::Syntax { line, .. } = &err else { panic!("{msg}") };
    assert_eq!(*line, line_of(&text, "mas = 0.5"), "{msg}");
    assert!(msg.contains("mas") && msg.contains("joint 2") && msg.contains("slider"), "{msg}");
    assert!(msg.starts_with("arm.toml:"), "{msg}");
}

#[test]
fn unknown_top_level_key() {
    let text = file(&[("gravity", "gravity = [0.0, -9.81, 0.0]\ngravty = 1")]);
    let msg = load(&text).to_string();
    assert!(msg.contains("gravty") && msg.contains(&format!(":{}:", line_of(&text, "gravty"))), "{msg}");
}

#[test]
fn wrong_type_has_line_and_column() {
    let text = file(&[("mass = 0.5", "mass = [1, 2]")]);
    let err = load(&text);
    let msg = err.to_string();
    let DhError::Syntax { line, column, .. } = err else { panic!("{msg}") };
    assert_eq!(line, line_of(&text, "mass = [1, 2]"));
    assert!(column > 1, "{msg}");
}

#[test]
fn syntax_error_has_line() {
    let text = file(&[("a = 0.5", "a = = 0.5")]);
    let err = load(&text);
    let DhError::Syntax { line, .. } = err else { panic!("{err}") };
    assert_eq!(line, line_of(&text, "a = = 0.5"));
}

#[test]
fn missing_kind() {
    let text = file(&[("kind = \"prismatic\"", "")]);
    let msg = load(&text).to_string();
    assert!(msg.contains("kind") && msg.contains("joint 2"), "{msg}");
}

#[test]
fn bad_angle_string() {
    let text = file(&[("alpha = \"pi/2\"", "alpha = \"pi/2x\"")]);
    let err = load(&text);
    assert_invalid(
        &err,
        |r| matches!(r, Rule::BadExpression(_)),
        Some((2, "slider")),
        "alpha",
        Some(line_of(&text, "pi/2x")),
    );
    assert!(err.to_string().contains("pi/2x"));
}

#[test]
fn negative_mass() {
    let text = file(&[("mass = 0.5", "mass = -0.5")]);
    let err = load(&text);
    assert_invalid(
        &err,
        |r| *r == Rule::NegativeMass,
        Some((2, "slider")),
        "link.mass",
        Some(line_of(&text, "mass = -0.5")),
    );
    assert!(err.to_string().contains("-0.5"));
}

#[test]
fn nan_and_inf_anywhere() {
    for (start, bad, field) in [
        ("mass = 0.5", "mass = nan", "link.mass"),
        ("a = 0.5", "a = inf", "a"),
        ("alpha = \"pi/2\"", "alpha = -inf", "alpha"),
        ("com = [0.0, 0.0, 0.0]", "com = [0.0, nan, 0.0]", "link.com[1]"),
        (
            "limits = { lower = 0.0",
            "limits = { lower = 0.0, upper = inf, velocity = 1.0, effort = 20.0 }",
            "limits.upper",
        ),
        ("inertia = { ixx = 0.001", "inertia = { ixx = nan, iyy = 0.001, izz = 0.001 }", "link.inertia.ixx"),
    ] {
        let text = file(&[(start, bad)]);
        let err = load(&text);
        assert_invalid(
            &err,
            |r| *r == Rule::NotFinite,
            Some((2, "slider")),
            field,
            Some(line_of(&text, bad)),
        );
    }
    let text = file(&[("gravity", "gravity = [0.0, nan, 0.0]")]);
    assert_invalid(&load(&text), |r| *r == Rule::NotFinite, None, "gravity[1]", Some(3));
    let text = file(&[("a = 0.3", "a = nan")]);
    assert_invalid(&load(&text), |r| *r == Rule::NotFinite, None, "tool.a", Some(line_of(&text, "a = nan")));
}

#[test]
fn inertia_not_positive_semidefinite() {
    let bad = "inertia = { ixx = 0.001, iyy = 0.001, izz = 0.001, ixy = 0.01 }";
    let text = file(&[("inertia = { ixx = 0.001", bad)]);
    assert_invalid(
        &load(&text),
        |r| *r == Rule::InertiaNotPositiveSemidefinite,
        Some((2, "slider")),
        "link.inertia",
        Some(line_of(&text, bad)),
    );
}

#[test]
fn inertia_triangle_inequality_loads_with_a_warning() {
    let bad = "inertia = { ixx = 0.001, iyy = 0.001, izz = 0.01 }";
    let text = file(&[("inertia = { ixx = 0.001", bad)]);
    let robot = Robot::from_toml_str_named(&text, "arm.toml").expect("published-style inertia loads");
    assert_eq!(robot.warnings().len(), 1, "{:?}", robot.warnings());
    let w = &robot.warnings()[0];
    let line = line_of(&text, bad);
    for want in
        [&format!("arm.toml:{line}:") as &str, "joint 2 (\"slider\")", "link.inertia", "triangle inequality"]
    {
        assert!(w.contains(want), "{want:?} missing from {w}");
    }
    assert_eq!(robot.joint(1).link.inertia[(2, 2)], 0.01);
}

#[test]
fn inertia_not_psd_stays_an_error_with_a_triangle_break() {
    // Negative principal moment: an error, even though it also breaks the triangle.
    let bad = "inertia = { ixx = 0.001, iyy = 0.001, izz = -0.01 }";
    let text = file(&[("inertia = { ixx = 0.001", bad)]);
    assert_invalid(
        &load(&text),
        |r| *r == Rule::InertiaNotPositiveSemidefinite,
        Some((2, "slider")),
        "link.inertia",
        Some(line_of(&text, bad)),
    );
}

#[test]
fn inertia_not_symmetric_from_code() {
    let mut link = Link::rod_x(1.0, 1.0);
    link.inertia = Matrix3::new(0.1, 0.01, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1);
    let j = Joint::new("j", JointKind::Revolute, DhRow::IDENTITY).with_link(link);
    let err = Robot::new("r", Convention::Modified, Vector3::zeros(), vec![j], DhRow::IDENTITY).unwrap_err();
    assert_eq!(err.rule(), Some(&Rule::InertiaNotSymmetric), "{err}");
    assert_eq!(err.location().unwrap().joint, Some((1, "j".to_string())));
}

#[test]
fn lower_above_upper() {
    let bad = "limits = { lower = 1.5, upper = 1.0, velocity = 1.0, effort = 20.0 }";
    let text = file(&[("limits = { lower = 0.0", bad)]);
    let err = load(&text);
    assert_invalid(
        &err,
        |r| *r == Rule::LowerAboveUpper,
        Some((2, "slider")),
        "limits.lower",
        Some(line_of(&text, bad)),
    );
    assert!(err.to_string().contains("1.5"));
}

#[test]
fn negative_velocity_and_effort() {
    for (bad, field) in [
        ("limits = { lower = 0.0, upper = 1.0, velocity = -1.0, effort = 20.0 }", "limits.velocity"),
        ("limits = { lower = 0.0, upper = 1.0, velocity = 1.0, effort = -20.0 }", "limits.effort"),
    ] {
        let text = file(&[("limits = { lower = 0.0", bad)]);
        assert_invalid(
            &load(&text),
            |r| *r == Rule::NegativeLimit,
            Some((2, "slider")),
            field,
            Some(line_of(&text, bad)),
        );
    }
}

#[test]
fn empty_chain() {
    let err = Robot::from_toml_str_named("name = \"nothing\"\n", "arm.toml").unwrap_err();
    assert_eq!(err.rule(), Some(&Rule::EmptyChain), "{err}");
    assert!(err.to_string().contains("arm.toml") && err.to_string().contains("joint"));
    let err = Robot::new("r", Convention::Modified, Vector3::zeros(), vec![], DhRow::IDENTITY).unwrap_err();
    assert_eq!(err.rule(), Some(&Rule::EmptyChain));
}

#[test]
fn too_many_joints() {
    let mut text = String::new();
    for _ in 0..200 {
        text.push_str("[[joint]]\nkind = \"revolute\"\n");
    }
    // duplicate default names cannot happen: defaults are q1, q2, ...
    let err = Robot::from_toml_str_named(&text, "arm.toml").unwrap_err();
    assert_eq!(err.rule(), Some(&Rule::TooManyJoints), "{err}");
    assert!(err.to_string().contains("200"), "{err}");
    let ok: String = (0..rpr_dh::MAX_JOINTS).map(|_| "[[joint]]\nkind = \"prismatic\"\n").collect();
    assert_eq!(Robot::from_toml_str(&ok).unwrap().dof(), rpr_dh::MAX_JOINTS);
}

#[test]
fn duplicate_joint_names() {
    let text = file(&[("name = \"slider\"", "name = \"shoulder\"")]);
    let err = load(&text);
    assert_invalid(
        &err,
        |r| *r == Rule::DuplicateName,
        Some((2, "shoulder")),
        "name",
        Some(
            text.lines().collect::<Vec<_>>().iter().rposition(|l| l.contains("name = \"shoulder\"")).unwrap()
                + 1,
        ),
    );
}

#[test]
fn unknown_convention_and_kind() {
    let text = file(&[("convention", "convention = \"modifed\"")]);
    assert_invalid(&load(&text), |r| *r == Rule::UnknownConvention, None, "convention", Some(2));
    let text = file(&[("kind = \"prismatic\"", "kind = \"helical\"")]);
    assert_invalid(
        &load(&text),
        |r| *r == Rule::UnknownJointKind,
        Some((2, "slider")),
        "kind",
        Some(line_of(&text, "helical")),
    );
}

#[test]
fn empty_name() {
    let text = file(&[("name = \"slider\"", "name = \"\"")]);
    let err = load(&text);
    assert_eq!(err.rule(), Some(&Rule::EmptyName), "{err}");
}

#[test]
fn wrong_length_vectors() {
    let text = file(&[("gravity", "gravity = [0.0, -9.81]")]);
    let msg = load(&text).to_string();
    assert!(msg.contains("gravity") && msg.contains("3"), "{msg}");
    let robot = Robot::report_arm();
    let err = reference_tool_pose(&robot, &[0.0, 1.0]).unwrap_err();
    assert!(matches!(err, DhError::Dimension { expected: 3, got: 2, .. }), "{err}");
    assert!(reference_frames(&robot, &[0.0; 4]).is_err());
}

#[test]
fn missing_file_names_the_path() {
    let err = Robot::from_toml_file("/nonexistent/arm.toml").unwrap_err();
    assert!(matches!(err, DhError::Io { .. }));
    assert!(err.to_string().contains("/nonexistent/arm.toml"), "{err}");
}

#[test]
fn done_when_examples() {
    // The issue's three examples: a misspelt key, a negative mass, alpha = "pi/2x".
    for (patch, words) in [
        (("mass = 0.5", "mas = 0.5"), ["joint 2", "mas", "arm.toml:"]),
        (("mass = 0.5", "mass = -1.0"), ["joint 2", "link.mass", "arm.toml:"]),
        (("alpha = \"pi/2\"", "alpha = \"pi/2x\""), ["joint 2", "alpha", "arm.toml:"]),
    ] {
        let text = file(&[patch]);
        let msg = load(&text).to_string();
        let line = line_of(&text, patch.1);
        for w in words {
            assert!(msg.contains(w), "{msg} lacks {w}");
        }
        assert!(msg.contains(&format!("arm.toml:{line}:")), "{msg}");
    }
}

#[test]
fn negative_or_unknown_drive_terms_name_joint_field_value_and_line() {
    let cases = [
        ("armature = -0.5", "armature", "-0.5"),
        ("friction = { viscous = -1.0 }", "friction.viscous", "-1"),
        ("friction = { viscous = 0.1, coulomb = -2.0 }", "friction.coulomb", "-2"),
    ];
    for (line, field, value) in cases {
        let text = file(&[("kind = \"prismatic\"", &format!("kind = \"prismatic\"\n{line}"))]);
        let err = load(&text);
        assert_invalid(
            &err,
            |r| matches!(r, Rule::NegativeDriveTerm),
            Some((2, "slider")),
            field,
            Some(line_of(&text, line)),
        );
        let msg = err.to_string();
        assert!(msg.contains(&format!("value {value}")) && msg.contains(">= 0"), "{msg}");
    }
    let text = file(&[("kind = \"prismatic\"", "kind = \"prismatic\"\narmature = nan")]);
    assert_invalid(&load(&text), |r| matches!(r, Rule::NotFinite), Some((2, "slider")), "armature", None);
    let text = file(&[("kind = \"prismatic\"", "kind = \"prismatic\"\nfriction = { dry = 1.0 }")]);
    let msg = load(&text).to_string();
    assert!(msg.contains("unknown field `dry`") && msg.contains("viscous"), "{msg}");
    // From code: the same rule, no file.
    let j = Joint::new("q1", JointKind::Revolute, DhRow::IDENTITY).with_armature(-1.0);
    let err = Robot::new("r", Convention::Modified, Vector3::zeros(), vec![j], DhRow::IDENTITY).unwrap_err();
    assert!(matches!(err.rule(), Some(Rule::NegativeDriveTerm)), "{err}");
}
