//! `rpr excite`, `rpr simulate` and `rpr identify` end to end: simulate an arm on an
//! exciting trajectory, add noise to the torques, identify, and compare with the robot file
//! the data came from (its base parameters are the "prior" column of the output).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rpr(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rpr")).args(args).current_dir(dir).output().expect("run rpr")
}

fn ok(args: &[&str], dir: &Path) -> Output {
    let out = rpr(args, dir);
    assert!(out.status.success(), "rpr {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// `rpr [--robot ROBOT] excite ...` into DIR/ex.toml, then `rpr simulate` (computed torque)
/// into DIR/data.csv.
fn simulate(dir: &Path, robot: Option<&str>, excite: &[&str]) -> PathBuf {
    let mut a: Vec<String> =
        robot.map(|r| vec!["--robot".into(), root().join(r).display().to_string()]).unwrap_or_default();
    a.push("excite".into());
    a.extend(excite.iter().map(|s| s.to_string()));
    a.extend(["--out".into(), "ex.toml".into()]);
    ok(&a.iter().map(String::as_str).collect::<Vec<_>>(), dir);
    let out = ok(&["simulate", "ex.toml", "--controller", "ct", "--format", "csv"], dir);
    let data = dir.join("data.csv");
    std::fs::write(&data, &out.stdout).unwrap();
    data
}

/// Identifies DATA with the robot file ROBOT as the prior; the JSON output.
fn identify(dir: &Path, robot: Option<&str>, data: &str, extra: &[&str]) -> Value {
    let mut a: Vec<String> =
        robot.map(|r| vec!["--robot".into(), root().join(r).display().to_string()]).unwrap_or_default();
    a.extend(["identify".into(), data.into(), "--format".into(), "json".into()]);
    a.extend(extra.iter().map(|s| s.to_string()));
    let out = ok(&a.iter().map(String::as_str).collect::<Vec<_>>(), dir);
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Box-Muller normal deviates from a SplitMix64 stream (fixed seed: the same noise every run).
struct Normal(rpr_dh::rng::SplitMix64);

impl Normal {
    fn sample(&mut self) -> f64 {
        let (a, b) = (self.0.unit().max(1e-300), self.0.unit());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// DATA with Gaussian noise on every tau column, sigma = 1 % of that column's RMS.
fn add_noise(data: &Path, out: &Path, seed: u64) {
    let text = std::fs::read_to_string(data).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    let tau: Vec<usize> = (0..header.len()).filter(|&k| header[k].starts_with("tau")).collect();
    assert!(!tau.is_empty());
    let rms: Vec<f64> = tau
        .iter()
        .map(|&k| (rows.iter().map(|r| r[k] * r[k]).sum::<f64>() / rows.len() as f64).sqrt())
        .collect();
    let mut g = Normal(rpr_dh::rng::SplitMix64::new(seed));
    let mut s = format!("{}\n", header.join(","));
    for r in &rows {
        let mut r = r.clone();
        for (c, &k) in tau.iter().enumerate() {
            r[k] += 0.01 * rms[c] * g.sample();
        }
        s.push_str(&r.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(","));
        s.push('\n');
    }
    std::fs::write(out, s).unwrap();
}

fn base(v: &Value) -> Vec<(String, f64, f64, f64)> {
    v["base_parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            (
                b["name"].as_str().unwrap().to_string(),
                b["value"].as_f64().unwrap(),
                b["std"].as_f64().unwrap(),
                b["prior"].as_f64().unwrap(),
            )
        })
        .collect()
}

/// The round trip on one robot: noise-free to 1e-9, noisy within 3 standard deviations.
fn round_trip(robot: Option<&str>, excite: &[&str], expected_count: Option<usize>) {
    let dir = tempfile::tempdir().unwrap();
    let data = simulate(dir.path(), robot, excite);
    let exact = identify(dir.path(), robot, "data.csv", &[]);
    let b = base(&exact);
    if let Some(count) = expected_count {
        assert_eq!(b.len(), count, "{b:?}");
    }
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.3.abs()));
    for (name, value, _, truth) in &b {
        assert!((value - truth).abs() <= 1e-9 * scale, "noise-free {name}: {value} vs {truth}");
    }
    add_noise(&data, &dir.path().join("noisy.csv"), 0x00C0_FFEE);
    let noisy = identify(dir.path(), robot, "noisy.csv", &[]);
    for (name, value, std, truth) in base(&noisy) {
        assert!(std > 0.0 && std.is_finite(), "{name}: std {std}");
        assert!((value - truth).abs() <= 3.0 * std, "noisy {name}: {value} vs {truth}, std {std}");
    }
    // The per-joint residual is about the noise added, 1 % of the torque's RMS (a joint with
    // small torques can sit above it: parameters it shares with noisier joints move with their
    // noise, weighted by their larger sigma).
    let (res, rms) = (&noisy["residual_rms"], &noisy["tau_rms"]);
    for j in 0..res.as_array().unwrap().len() {
        let ratio = res[j].as_f64().unwrap() / rms[j].as_f64().unwrap();
        assert!((0.007..0.02).contains(&ratio), "joint {}: residual / rms = {ratio}", j + 1);
    }
}

#[test]
fn round_trip_on_the_report_arm() {
    // The report's arm: 3 joints, gravity in the plane.
    round_trip(
        None,
        &["--duration", "4", "--harmonics", "3", "--restarts", "1", "--evaluations", "40", "--grid", "60"],
        None,
    );
}

#[test]
fn round_trip_on_the_puma_560() {
    round_trip(
        Some("configs/puma560.toml"),
        &["--duration", "4", "--harmonics", "3", "--restarts", "1", "--evaluations", "30", "--grid", "60"],
        None,
    );
}

/// The report arm with armature and friction on every joint, as a robot file in `dir`.
fn arm_with_drives(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("configs/rpr.toml")).unwrap();
    let mut out = String::new();
    let terms = [
        "armature = 0.05\nfriction = { viscous = 0.3, coulomb = 0.8 }",
        "armature = 0.4\nfriction = { viscous = 1.5, coulomb = 2.0 }",
        "armature = 0.02\nfriction = { viscous = 0.1, coulomb = 0.25 }",
    ];
    let mut k = 0;
    for line in text.lines() {
        out.push_str(line);
        out.push('\n');
        if line.trim_start().starts_with("kind = ") {
            out.push_str(terms[k]);
            out.push('\n');
            k += 1;
        }
    }
    assert_eq!(k, 3);
    let path = dir.join("truth.toml");
    std::fs::write(&path, out).unwrap();
    path
}

/// The joint terms of an identification's JSON, by name.
fn joint_terms(v: &Value) -> Vec<(String, f64)> {
    v["joint_terms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| (t["name"].as_str().unwrap().to_string(), t["value"].as_f64().unwrap()))
        .collect()
}

/// A robot with armature and friction, simulated (rpr simulate includes them) and identified
/// with --friction --armature: noise-free to 1e-9 and noisy within 3 standard deviations of
/// the truth; from a prior without them, the written robot file has the truth's friction and
/// gives the truth's torques.
#[test]
fn friction_and_armature_round_trip_into_the_robot_file() {
    let dir = tempfile::tempdir().unwrap();
    let truth = arm_with_drives(dir.path());
    let truth_s = truth.to_str().unwrap();
    let excite =
        ["--duration", "4", "--harmonics", "3", "--restarts", "1", "--evaluations", "40", "--grid", "60"];
    let data = simulate(dir.path(), Some(truth_s), &excite);
    let terms = ["--friction", "--armature"];
    let exact = identify(dir.path(), Some(truth_s), "data.csv", &terms);
    let b = base(&exact);
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.3.abs()));
    for (name, value, _, truth) in &b {
        assert!((value - truth).abs() <= 1e-9 * scale, "noise-free {name}: {value} vs {truth}");
    }
    assert!(b.iter().any(|x| x.0.contains("fc2")) && b.iter().any(|x| x.0.contains("Ia2")), "{b:?}");
    add_noise(&data, &dir.path().join("noisy.csv"), 0x00C0_FFEE);
    let noisy = identify(dir.path(), Some(truth_s), "noisy.csv", &terms);
    for (name, value, std, truth) in base(&noisy) {
        assert!(std > 0.0 && std.is_finite(), "{name}: std {std}");
        assert!((value - truth).abs() <= 3.0 * std, "noisy {name}: {value} vs {truth}, std {std}");
    }

    // From the report arm's file (no armature, no friction) as the prior.
    let v = identify(dir.path(), None, "data.csv", &["--friction", "--armature", "--out", "id.toml"]);
    let want = [("fv1", 0.3), ("fv2", 1.5), ("fv3", 0.1), ("fc1", 0.8), ("fc2", 2.0), ("fc3", 0.25)];
    let got = joint_terms(&v);
    for (name, value) in want {
        let g = got.iter().find(|t| t.0 == name).unwrap().1;
        assert!((g - value).abs() <= 1e-9, "{name}: {g} vs {value}");
    }
    let id = rpr_dh::Robot::from_toml_file(dir.path().join("id.toml")).unwrap();
    for (j, (fv, fc)) in [(0.3, 0.8), (1.5, 2.0), (0.1, 0.25)].iter().enumerate() {
        let f = id.joint(j).friction;
        assert!((f.viscous - fv).abs() <= 1e-9 && (f.coulomb - fc).abs() <= 1e-9, "joint {}: {f:?}", j + 1);
    }
    // Ia1 is not identifiable apart from the link inertias about z0 (its base parameter sums
    // them); the torques are, at any state.
    let tau = |robot: &str, qd: &str| -> Vec<f64> {
        let args = [
            "--robot",
            robot,
            "dynamics",
            "--q",
            "0.3,1.7,-0.4",
            "--qd",
            qd,
            "--qdd",
            "1,2,3",
            "--format",
            "json",
        ];
        let v: Value = serde_json::from_slice(&ok(&args, dir.path()).stdout).unwrap();
        v["tau"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    // `rpr dynamics` shows the friction as F: tau = M qdd + V + G + F.
    let args =
        ["--robot", truth_s, "dynamics", "--q", "0.3,1.7,-0.4", "--qd", "0.2,-0.1,0", "--format", "json"];
    let d: Value = serde_json::from_slice(&ok(&args, dir.path()).stdout).unwrap();
    let f: Vec<f64> = d["F"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    for (got, want) in f.iter().zip([0.3 * 0.2 + 0.8, 1.5 * -0.1 - 2.0, 0.0]) {
        assert!((got - want).abs() < 1e-12, "{f:?}");
    }
    for qd in ["0.2,-0.1,0.5", "-1,0.5,0", "0,0,0"] {
        let (a, b) = (tau("id.toml", qd), tau(truth_s, qd));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "qd {qd}: {a:?} vs {b:?}");
        }
    }
    // Without --friction the truth's friction is held (subtracted before the fit): exact too.
    let held = identify(dir.path(), Some(truth_s), "data.csv", &[]);
    for (name, value, _, truth) in base(&held) {
        assert!((value - truth).abs() <= 1e-9 * scale, "held {name}: {value} vs {truth}");
    }
}

/// The robot file written from exact data is the prior's (the parameters it cannot see are
/// the prior's, the ones it can are exact), and it loads.
#[test]
fn out_writes_a_robot_file_with_the_identified_parameters() {
    let dir = tempfile::tempdir().unwrap();
    simulate(
        dir.path(),
        None,
        &["--duration", "3", "--harmonics", "2", "--restarts", "1", "--evaluations", "20", "--grid", "40"],
    );
    let v = identify(dir.path(), None, "data.csv", &["--out", "id.toml"]);
    assert_eq!(v["out"], "id.toml");
    let q = "0.3,1.7,-0.4";
    let tau = |robot: &str| -> Vec<f64> {
        let out = ok(
            &[
                "--robot",
                robot,
                "dynamics",
                "--q",
                q,
                "--qd",
                "0.2,-0.1,0.5",
                "--qdd",
                "1,2,3",
                "--format",
                "json",
            ],
            dir.path(),
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v["tau"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let a = tau("id.toml");
    let b = tau(root().join("configs/rpr.toml").to_str().unwrap());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "{a:?} vs {b:?}");
    }
    let text = std::fs::read_to_string(dir.path().join("id.toml")).unwrap();
    assert!(text.starts_with("# Identified by `rpr identify` from data.csv"));
}

/// With noise and a wrong prior, --physical returns consistent links and says how far it
/// moved them; the file it writes loads without a warning.
#[test]
fn physical_projection_makes_consistent_links() {
    let dir = tempfile::tempdir().unwrap();
    let data = simulate(
        dir.path(),
        Some("configs/puma560.toml"),
        &["--duration", "3", "--harmonics", "2", "--restarts", "1", "--evaluations", "20", "--grid", "40"],
    );
    add_noise(&data, &dir.path().join("noisy.csv"), 7);
    let v = identify(
        dir.path(),
        Some("configs/puma560.toml"),
        "noisy.csv",
        &["--physical", "--out", "phys.toml"],
    );
    let p = &v["physical"];
    assert!(p["iterations"].as_u64().unwrap() >= 1, "{p}");
    assert!(
        p["change_norm"].as_f64().unwrap() > 0.0,
        "the Puma's published inertias break the triangle inequality: {p}"
    );
    let out = ok(&["--robot", "phys.toml", "fk", "--q", "0,0,0,0,0,0"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("triangle"), "{err}");
}

/// --filter: only t, q and tau; qd and qdd from the smoothing spline. The estimate is close
/// (the filter's bias), not exact.
#[test]
fn filter_derives_velocities_and_accelerations() {
    let dir = tempfile::tempdir().unwrap();
    let robot = None;
    let data = simulate(
        dir.path(),
        robot,
        &[
            "--duration",
            "4",
            "--harmonics",
            "3",
            "--restarts",
            "1",
            "--evaluations",
            "40",
            "--grid",
            "60",
            "--dt",
            "0.002",
        ],
    );
    // Keep only t, q, tau.
    let text = std::fs::read_to_string(&data).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&k| {
            header[k] == "t"
                || (header[k].starts_with('q') && !header[k].starts_with("qd"))
                || header[k].starts_with("tau")
        })
        .collect();
    let mut s = keep.iter().map(|&k| header[k]).collect::<Vec<_>>().join(",") + "\n";
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        s += &(keep.iter().map(|&k| f[k]).collect::<Vec<_>>().join(",") + "\n");
    }
    std::fs::write(dir.path().join("q_only.csv"), s).unwrap();
    let bad = rpr(&["identify", "q_only.csv"], dir.path());
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--filter"));
    let v = identify(dir.path(), robot, "q_only.csv", &["--filter", "--cutoff", "8"]);
    let b = base(&v);
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.3.abs()));
    for (name, value, _, truth) in &b {
        assert!((value - truth).abs() <= 1e-3 * scale, "{name}: {value} vs {truth}");
    }
    assert!(v["skipped"].as_u64().unwrap() > 0);
}

#[test]
fn excite_is_deterministic_and_within_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "excite",
        "--duration",
        "3",
        "--harmonics",
        "2",
        "--restarts",
        "2",
        "--evaluations",
        "20",
        "--grid",
        "40",
        "--format",
        "json",
    ];
    let a: Value = serde_json::from_slice(&ok(&args, dir.path()).stdout).unwrap();
    let b: Value = serde_json::from_slice(&ok(&args, dir.path()).stdout).unwrap();
    assert_eq!(a, b);
    assert!(a["condition"].as_f64().unwrap() <= a["initial_condition"].as_f64().unwrap());
    // The report arm's limits: velocity 3, 4, 3; effort 150, 100, 30.
    for (j, (v, e)) in [(3.0, 150.0), (4.0, 100.0), (3.0, 30.0)].iter().enumerate() {
        let p = &a["peaks"][j];
        assert!(p["qd"].as_f64().unwrap() <= *v && p["tau"].as_f64().unwrap() <= *e, "{p}");
    }
    // Another seed, another design.
    let mut other = args.to_vec();
    other.extend(["--seed", "2"]);
    let c: Value = serde_json::from_slice(&ok(&other, dir.path()).stdout).unwrap();
    assert_ne!(a["q0"], c["q0"]);
    // The exact samples read back as data: identification from them is exact too.
    let csv = ok(
        &[
            "excite",
            "--duration",
            "3",
            "--harmonics",
            "2",
            "--restarts",
            "1",
            "--evaluations",
            "20",
            "--grid",
            "40",
            "--format",
            "csv",
        ],
        dir.path(),
    );
    std::fs::write(dir.path().join("ex.csv"), &csv.stdout).unwrap();
    let v = identify(dir.path(), None, "ex.csv", &[]);
    for (name, value, _, truth) in base(&v) {
        assert!((value - truth).abs() < 1e-9 * (1.0 + truth.abs()), "{name}");
    }
}

/// `rpr derive` includes the joints' drive terms: on a robot with armature and friction
/// its tau has them (no note on stderr), and the arm without has none.
#[test]
fn derive_includes_the_joint_terms() {
    let dir = tempfile::tempdir().unwrap();
    let truth = arm_with_drives(dir.path());
    let out =
        ok(&["--robot", truth.to_str().unwrap(), "derive", "--what", "tau", "--format", "json"], dir.path());
    assert!(String::from_utf8_lossy(&out.stderr).is_empty());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("*sign(qd1)") && text.contains("\"drive_terms\""), "{text}");
    let plain = ok(&["derive", "--what", "tau", "--format", "json"], dir.path());
    assert!(!String::from_utf8_lossy(&plain.stdout).contains("sign("));
}
