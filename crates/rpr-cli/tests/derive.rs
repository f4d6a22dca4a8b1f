//! `rpr derive`: every format, the report arm's notation, and bad symbol tables.

use std::io::Write as _;

fn run(args: &[&str]) -> (u8, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let mut full = vec!["rpr"];
    full.extend_from_slice(args);
    let code = rpr_cli::run(full, &mut out, &mut err);
    (code, String::from_utf8(out).unwrap(), String::from_utf8(err).unwrap())
}

/// The values of a derive JSON's parameters (none with `--numeric`) and of the joint
/// variables: `(prefix, values)` gives `prefix1 = values[0]`, ...
fn json_vars(v: &serde_json::Value, joint: &[(&str, &[f64])]) -> std::collections::HashMap<String, f64> {
    let mut vars = std::collections::HashMap::new();
    if let Some(params) = v["parameters"].as_object() {
        for (name, p) in params {
            vars.insert(name.clone(), p["value"].as_f64().unwrap());
        }
    }
    for (prefix, values) in joint {
        for (i, x) in values.iter().enumerate() {
            vars.insert(format!("{prefix}{}", i + 1), *x);
        }
    }
    vars
}

#[test]
fn markdown_is_the_default_and_uses_the_reports_notation() {
    let (code, out, err) = run(&["derive"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains(r"G_{2} &= -\left(m_{2} + m_{3}\right) g c_{1}"), "{out}");
    assert!(out.contains(r"M_{22} &= m_{2} + m_{3}"), "{out}");
    assert!(!out.contains("M_{21}"), "a symmetric matrix prints each entry once");
    assert!(out.contains("$$\n\\begin{aligned}"));
    assert!(out.contains(r"c_{13} = \cos(\theta_{1} + \theta_{3})"), "the short names are defined");
}

#[test]
fn latex_json_and_rust_formats() {
    let (code, out, _) = run(&["derive", "--what", "M,G", "--format", "latex"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("\\begin{align*}") && out.contains(r"M_{33} &= \tfrac{1}{3} m_{3} l_{3}^{2}"),
        "{out}"
    );
    assert!(!out.contains("C_{"));

    let (code, out, _) = run(&["derive", "--format=json", "--what", "fk,J,M,C,V,G,tau"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["G"][1], "-(m2 + m3)*g*cos(q1)");
    assert_eq!(v["M"][1][0], v["M"][0][1]);
    assert_eq!(v["parameters"]["l1"]["value"], 0.8);
    assert_eq!(v["T"][3][3], "1");
    // every entry reads back in the grammar
    for key in ["M", "C"] {
        for row in v[key].as_array().unwrap() {
            for e in row.as_array().unwrap() {
                rpr_sym::parse(e.as_str().unwrap()).unwrap();
            }
        }
    }
    for e in v["tau"]
        .as_array()
        .unwrap()
        .iter()
        .chain(v["J"].as_array().unwrap().iter().flat_map(|r| r.as_array().unwrap()))
    {
        rpr_sym::parse(e.as_str().unwrap()).unwrap();
    }
    // the global --format json works too
    let (code, out2, _) = run(&["--format", "json", "derive"]);
    assert_eq!(code, 0);
    assert!(out2.starts_with('{'));

    let (code, out, _) = run(&["derive", "--format", "rust"]);
    assert_eq!(code, 0);
    assert!(out.contains("pub fn tau(q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]) -> [f64; DOF]"));
    assert!(out.contains("pub const L1: f64 = 0.8;"));
}

#[test]
fn numeric_substitutes_the_files_values() {
    let (code, out, _) = run(&["derive", "--format", "json", "--numeric", "--what", "G"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // G2 = -(m2 + m3) g c1 = -19.62 cos(q1)
    assert_eq!(v["G"][1], "-19.62*cos(q1)");
    assert!(v["parameters"].as_object().unwrap().is_empty());
}

#[test]
fn bad_input_is_a_clear_error_with_exit_2() {
    let (code, _, err) = run(&["derive", "--what", "M,X"]);
    assert_eq!(code, 2);
    assert!(err.contains("\"X\" is not one of fk, J, M, C, V, G, tau"), "{err}");
    let (code, _, _) = run(&["derive", "--format", "csv"]);
    assert_eq!(code, 2);
    for args in [&["derive", "--portable"][..], &["derive", "--format", "rust", "--portable", "--stats"]] {
        let (code, out, err) = run(args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty() && err.contains("--portable: only for the generated Rust"), "{err}");
    }

    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("[symbols.joint.theta1]\nmass = \"m_1\"\n", "symbols.joint.theta1.mass", "no underscore"),
        ("[symbols.joint.theta1]\nmass = \"q1\"\n", "symbols.joint.theta1.mass", "reserved"),
        (
            "[symbols.joint.theta1]\nmass = \"m2\"\n[symbols.joint.d2]\na = \"m2\"\n",
            "m2",
            "one symbol, one value",
        ),
        (
            "[symbols.joint.d2]\na = \"l1\"\n[symbols.joint.theta1]\ncom = [\"l1/3\", \"0\", \"0\"]\n",
            "com[0]",
            "must agree",
        ),
        ("[symbols.joint.elbow]\nmass = \"m9\"\n", "symbols.joint.elbow", "is not a joint"),
        ("[symbols.joint.theta1]\nmas = \"m1\"\n", "symbols", "unknown field"),
        ("[symbols.joint.theta1]\ncom = [\"sin(l1)\", \"0\", \"0\"]\n", "com[0]", "not a polynomial"),
    ];
    let base: String = rpr_dh::REPORT_ARM_TOML.split("[symbols]").next().unwrap().to_string();
    for (k, (table, field, why)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("arm{k}.toml"));
        let mut f = std::fs::File::create(&path).unwrap();
        write!(f, "{base}\n{table}").unwrap();
        let (code, out, err) = run(&["--robot", path.to_str().unwrap(), "derive"]);
        assert_eq!(code, 2, "{table}: {err}");
        assert!(out.is_empty());
        assert!(
            err.contains(field) && err.contains(why) && err.contains(path.to_str().unwrap()),
            "{table}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}

/// `--format rust` carries an AVX2 + FMA build behind a CPU check (its one `unsafe` block
/// per function, in `mod avx`); `--portable` has neither, in both forms.
#[test]
fn portable_rust_has_no_unsafe() {
    let ur5 = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/ur5.toml");
    for robot in [&[][..], &["--robot", ur5][..]] {
        let with = |extra: &[&str]| {
            let mut args = robot.to_vec();
            args.extend_from_slice(&["derive", "--format", "rust"]);
            args.extend_from_slice(extra);
            let (code, out, err) = run(&args);
            assert_eq!(code, 0, "{err}");
            out
        };
        let (default, portable) = (with(&[]), with(&["--portable"]));
        assert!(
            default.contains("mod avx {")
                && default.contains("unsafe {")
                && default.contains("pub mod portable")
        );
        assert!(
            !portable.contains("unsafe {")
                && !portable.contains("mod avx")
                && !portable.contains("mod fused")
        );
        assert!(portable.contains("--format rust --portable`"), "the header names the command");
    }
}

#[test]
fn a_file_without_symbols_gets_the_default_names() {
    let (code, out, err) = run(&[
        "--robot",
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/planar-3r-standard.toml"),
        "derive",
        "--what",
        "G",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("m_{1}") && out.contains("a_{1}"), "{out}");
}

#[test]
fn six_and_seven_joint_arms_get_the_newton_euler_form() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/");
    for (file, n) in [("puma560.toml", 6), ("panda.toml", 7)] {
        let path = format!("{root}{file}");
        let (code, out, err) = run(&["--robot", &path, "derive", "--what", "tau", "--format", "json"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["form"], "newton-euler");
        assert_eq!(v["tau"].as_array().unwrap().len(), n);
        let seq = v["intermediates"].as_array().unwrap();
        assert!(seq.len() > 50 && seq.iter().all(|e| e["name"].is_string() && e["expr"].is_string()));
        let (code, out, _) = run(&["--robot", &path, "derive", "--format", "markdown"]);
        assert_eq!(code, 0);
        assert!(out.contains("Newton–Euler") && out.contains(r"\tau_{1} &="), "{out}");
        assert!(out.contains("not given by the Newton–Euler form: fk (use"), "{out}");
        assert!(out.contains("C_{12} &="), "the Coriolis matrix is given");
        let (code, out, _) = run(&["--robot", &path, "derive", "--format", "rust"]);
        assert_eq!(code, 0);
        assert!(out.contains("pub fn mass_matrix(q: &[f64; DOF]) -> [[f64; DOF]; DOF]"));
    }
    // forcing the expanded form of a 7-joint arm is a clear error
    let (code, _, err) = run(&["--robot", &format!("{root}panda.toml"), "derive", "--form", "expanded"]);
    assert_eq!(code, 2);
    assert!(err.contains("7 joints") && err.contains("--form newton-euler"), "{err}");
    // the report arm stays expanded unless asked
    let (code, out, _) = run(&["derive", "--what", "G", "--format", "json"]);
    assert_eq!(code, 0);
    assert!(out.contains("\"G\"") && !out.contains("newton-euler"));
    let (code, out, _) = run(&["derive", "--form", "newton-euler", "--what", "G", "--format", "json"]);
    assert_eq!(code, 0);
    assert!(out.contains("newton-euler"));
}

/// The Newton–Euler form's C in JSON (the velocity terms' sequence and its derivatives),
/// evaluated by the grammar's own reader, equals rpr-dyn's Christoffel Coriolis matrix.
#[test]
fn newton_euler_json_gives_the_coriolis_matrix() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/puma560.toml");
    let robot = rpr_dh::Robot::from_toml_file(path).unwrap();
    for numeric in [false, true] {
        let mut args =
            vec!["--robot", path, "derive", "--form", "newton-euler", "--what", "C", "--format", "json"];
        if numeric {
            args.push("--numeric");
        }
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!(v.get("note").is_none(), "C is given: {}", v["note"]);
        let q = [0.3, -0.7, 1.1, 0.4, -1.3, 0.9];
        let qd = [0.5, 1.2, -0.8, 2.0, -0.4, 1.5];
        let mut vars = json_vars(&v, &[("q", &q), ("qd", &qd)]);
        let eval = |text: &str, vars: &std::collections::HashMap<String, f64>| {
            let ast = rpr_sym::parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
            rpr_sym::parse::eval(&ast, &|n| vars.get(n).copied()).unwrap()
        };
        for item in v["C"]["intermediates"].as_array().unwrap() {
            let x = eval(item["expr"].as_str().unwrap(), &vars);
            vars.insert(item["name"].as_str().unwrap().to_string(), x);
        }
        let c = rpr_dyn::coriolis_matrix_alloc(&robot, &q, &qd).unwrap();
        let rows = v["C"]["values"].as_array().unwrap();
        assert_eq!(rows.len(), 6);
        for (i, row) in rows.iter().enumerate() {
            for (j, e) in row.as_array().unwrap().iter().enumerate() {
                let x = eval(e.as_str().unwrap(), &vars);
                assert!(
                    (x - c[(i, j)]).abs() <= 1e-10 * c.abs().max().max(1.0),
                    "C{i}{j}: {x} vs {}",
                    c[(i, j)]
                );
            }
        }
    }
}

/// A robot with one kind of drive term gets notes and headings that name that kind only:
/// viscous friction alone (as the Panda's URDF gives) says nothing of an armature or of a
/// sign, an armature alone adds no friction F to tau; for both forms and every format.
#[test]
fn drive_notes_name_only_the_terms_the_robot_has() {
    let dir = tempfile::tempdir().unwrap();
    let limits1 = r#"limits = { lower = "-pi", upper = "pi", velocity = 3.0, effort = 150.0 }"#;
    let cases = [
        ("viscous", "friction = { viscous = 0.5 }", ["viscous friction", "fv"], ["armature", "sign", "Ia"]),
        ("armature", "armature = 0.2", ["armature", "Ia"], ["friction", "sign", "fv"]),
    ];
    for (tag, line, want, never) in cases {
        let text = rpr_dh::REPORT_ARM_TOML.replacen(limits1, &format!("{limits1}\n{line}"), 1);
        assert!(text.contains(line));
        let path = dir.path().join(format!("{tag}.toml"));
        std::fs::write(&path, text).unwrap();
        let p = path.to_str().unwrap();
        for form in ["expanded", "newton-euler"] {
            for format in ["markdown", "latex", "json", "rust"] {
                let (code, out, err) = run(&["--robot", p, "derive", "--form", form, "--format", format]);
                assert_eq!(code, 0, "{err}");
                // the prose: notes, headings, doc comments (the parameters' table lists every
                // symbol, and the expressions hold them, so look at the words around them)
                let prose: String = out
                    .lines()
                    .filter(|l| {
                        l.starts_with('#')
                            || l.starts_with('%')
                            || l.starts_with("//")
                            || l.starts_with("**")
                            || l.trim_start().starts_with("\"drive_terms\"")
                            || l.trim_start().starts_with("///")
                    })
                    .collect::<Vec<_>>()
                    .join("\n");
                assert!(prose.contains(want[0]) || format == "rust", "{tag} {form} {format}: {prose}");
                assert!(prose.contains(want[1]), "{tag} {form} {format}: {prose}");
                for w in never {
                    // "Ia" and "fv" as words, not inside other names
                    let hit = prose
                        .split(|c: char| !c.is_alphanumeric() && c != '_')
                        .any(|t| t == w || (w.len() > 2 && t.contains(w)));
                    assert!(!hit, "{tag} {form} {format} mentions {w}: {prose}");
                }
            }
        }
    }
}

/// The report arm's file with drive terms: joint 1 armature, viscous and Coulomb friction
/// (named `Jm1`, `b1` in its `[symbols]` table), joint 2 Coulomb only (default name `fc2`),
/// joint 3 none.
fn arm_with_friction(dir: &std::path::Path) -> std::path::PathBuf {
    let limits1 = r#"limits = { lower = "-pi", upper = "pi", velocity = 3.0, effort = 150.0 }"#;
    let limits2 = "limits = { lower = 0.0, upper = 6.0, velocity = 4.0, effort = 100.0 }";
    let text = rpr_dh::REPORT_ARM_TOML
        .replacen(
            limits1,
            &format!("{limits1}\narmature = 0.2\nfriction = {{ viscous = 0.5, coulomb = 1.5 }}"),
            1,
        )
        .replacen(limits2, &format!("{limits2}\nfriction = {{ coulomb = 2.0 }}"), 1)
        .replacen(
            "[symbols.joint.theta1]\n",
            "[symbols.joint.theta1]\narmature = \"Jm1\"\nfriction = { viscous = \"b1\" }\n",
            1,
        );
    assert!(text.contains("armature = 0.2") && text.contains("coulomb = 2.0") && text.contains("Jm1"));
    let path = dir.join("friction.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `rpr derive` on a robot with armature and friction: the JSON tau has the drive terms
/// (`sign( )` among them) and, read back by the grammar's reader, equals rpr-dyn's RNEA,
/// also at rates exactly zero (sign(0) = 0), for both forms and with `--numeric`; M holds
/// the armature (CRBA), G stays the rigid bodies'; no note says anything is left out.
#[test]
fn friction_and_armature_are_in_the_derived_torque() {
    let dir = tempfile::tempdir().unwrap();
    let path = arm_with_friction(dir.path());
    let p = path.to_str().unwrap();
    let robot = rpr_dh::Robot::from_toml_file(&path).unwrap();
    let q = [0.3, 1.7, -0.4];
    let qdd = [0.1, 0.3, -0.7];
    for form in ["expanded", "newton-euler"] {
        for numeric in [false, true] {
            let mut args =
                vec!["--robot", p, "derive", "--form", form, "--what", "M,G,tau", "--format", "json"];
            if numeric {
                args.push("--numeric");
            }
            let (code, out, err) = run(&args);
            assert_eq!(code, 0, "{err}");
            assert!(err.is_empty(), "no note: {err}");
            let v: serde_json::Value = serde_json::from_str(&out).unwrap();
            assert!(v["grammar"].as_str().unwrap().contains("sign( )"));
            assert!(v["drive_terms"].as_str().unwrap().contains("rigid bodies' only"));
            let tau: Vec<&str> = v["tau"].as_array().unwrap().iter().map(|e| e.as_str().unwrap()).collect();
            assert!(tau[0].contains("sign(qd1)") && tau[1].contains("sign(qd2)"), "{tau:?}");
            assert!(!tau[2].contains("sign"), "joint 3 has no friction: {}", tau[2]);
            if !numeric {
                let params = v["parameters"].as_object().unwrap();
                for name in ["Jm1", "b1", "fc1", "fc2"] {
                    assert!(params.contains_key(name), "{name}: {params:?}");
                }
                assert!(!params.contains_key("Ia1") && !params.contains_key("fv2"));
                assert!(tau[0].contains("Jm1") && tau[0].contains("b1*qd1"), "{}", tau[0]);
            }
            for qd in [[0.5, -0.2, 1.1], [0.0, 0.0, 0.4], [-0.3, 0.0, 0.0]] {
                let mut vars = json_vars(&v, &[("q", &q), ("qd", &qd), ("qdd", &qdd)]);
                let eval = |text: &str, vars: &std::collections::HashMap<String, f64>| {
                    let ast = rpr_sym::parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
                    rpr_sym::parse::eval(&ast, &|n| vars.get(n).copied()).unwrap()
                };
                if let Some(seq) = v["intermediates"].as_array() {
                    for item in seq {
                        let x = eval(item["expr"].as_str().unwrap(), &vars);
                        vars.insert(item["name"].as_str().unwrap().to_string(), x);
                    }
                }
                let want = rpr_dyn::rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
                for i in 0..3 {
                    let x = eval(tau[i], &vars);
                    assert!(
                        (x - want[i]).abs() <= 1e-10 * want[i].abs().max(1.0),
                        "{form} tau{i} at {qd:?}: {x} vs {}",
                        want[i]
                    );
                }
                if form == "expanded" {
                    let m = rpr_dyn::crba_alloc(&robot, &q).unwrap();
                    let g = rpr_dyn::gravity_alloc(&robot, &q).unwrap();
                    for i in 0..3 {
                        let gi = eval(v["G"][i].as_str().unwrap(), &vars);
                        assert!((gi - g[i]).abs() <= 1e-10 * g[i].abs().max(1.0), "G{i}");
                        for j in 0..3 {
                            let mij = eval(v["M"][i][j].as_str().unwrap(), &vars);
                            assert!((mij - m[(i, j)]).abs() <= 1e-10 * m[(i, j)].abs().max(1.0), "M{i}{j}");
                        }
                    }
                }
            }
        }
    }
    // LaTeX prints the sign as an operator; the headings say what holds which term
    let (code, out, err) = run(&["--robot", p, "derive", "--format", "latex", "--what", "M,V,tau"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err}");
    assert!(out.contains(r"f_{c1} \operatorname{sign}(\dot{\theta}_{1})"), "{out}");
    assert!(out.contains("rigid bodies' only") && out.contains("armature Ia on the diagonal"), "{out}");
    // --stats counts the sign calls
    let (code, out, _) = run(&["--robot", p, "derive", "--stats"]);
    assert_eq!(code, 0);
    let tau_line = out.lines().find(|l| l.trim_start().starts_with("tau")).unwrap();
    assert!(tau_line.ends_with("2 sign"), "{out}");
    let (code, out, _) = run(&["--robot", p, "derive", "--stats", "--form", "newton-euler"]);
    assert_eq!(code, 0);
    assert!(out.lines().any(|l| l.trim_start().starts_with("tau") && l.contains("  2 sign")), "{out}");
    // the arm without drive terms prints no sign column and no drive note
    let (_, out, _) = run(&["derive", "--stats"]);
    assert!(!out.contains("sign"), "{out}");
    let (_, out, _) = run(&["derive", "--format", "json"]);
    assert!(!out.contains("sign") && !out.contains("drive_terms"), "{out}");
}
