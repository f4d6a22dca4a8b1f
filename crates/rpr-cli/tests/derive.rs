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
        let mut vars = std::collections::HashMap::new();
        if let Some(params) = v["parameters"].as_object() {
            for (name, p) in params {
                vars.insert(name.clone(), p["value"].as_f64().unwrap());
            }
        }
        for i in 0..6 {
            vars.insert(format!("q{}", i + 1), q[i]);
            vars.insert(format!("qd{}", i + 1), qd[i]);
        }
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
