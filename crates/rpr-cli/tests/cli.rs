//! The `rpr` binary end to end: each command's JSON on the report's arm against
//! PHYSICS.md, the streamed trajectory, the report directory, and bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn rpr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rpr")).args(args).current_dir(root()).output().expect("run rpr")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    let out = rpr(&a);
    assert!(out.status.success(), "rpr {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn fk_at_home_matches_physics() {
    let v = json(&["fk", "--q", "0,2,0"]);
    assert!(close(&nums(&v["position"]), &[1.6, -2.0, 0.0], 1e-12), "{v}");
    assert!(v["phi"].as_f64().unwrap().abs() < 1e-12);
    assert_eq!(v["T"].as_array().unwrap().len(), 4);
    assert_eq!(v["frames"].as_array().unwrap().len(), 3);
    assert!(close(&nums(&v["rpy"]), &[0.0, 0.0, 0.0], 1e-12));
    for key in ["q", "position", "phi", "rpy", "T", "frames"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
}

#[test]
fn negative_values_work_with_and_without_equals() {
    let a = json(&["fk", "--q", "-0.5,1,2"]);
    let b = json(&["fk", "--q=-0.5,1,2"]);
    assert_eq!(a, b);
    assert_eq!(nums(&a["q"]), vec![-0.5, 1.0, 2.0]);
    assert!((a["phi"].as_f64().unwrap() - 1.5).abs() < 1e-12);
}

#[test]
fn ik_both_branches_match_physics() {
    let v = json(&["ik", "--pose", "1.5,2.0,pi/2", "--all"]);
    let s = v["solutions"].as_array().unwrap();
    assert_eq!(s.len(), 2);
    let plus = s.iter().find(|x| x["branch"] == "d2+").unwrap();
    let minus = s.iter().find(|x| x["branch"] == "d2-").unwrap();
    assert!(close(&nums(&plus["q"]), &[1.8159855, 1.7464249, -0.2451891], 1e-7), "{plus}");
    assert!(close(&nums(&minus["q"]), &[-0.4665036, -1.7464249, 2.0372999], 1e-7), "{minus}");
    assert_eq!(plus["within_limits"], true);
    assert_eq!(minus["within_limits"], false); // d2 < 0 is below the slide's lower limit
    assert!(plus["residual"].as_f64().unwrap() < 1e-12);
    // Without --all: the first solution within the limits.
    let one = json(&["ik", "--pose", "1.5,2.0,90deg"]);
    assert_eq!(one["solutions"].as_array().unwrap().len(), 1);
    assert_eq!(one["solutions"][0]["branch"], "d2+");
}

#[test]
fn jacobian_det_is_minus_d2() {
    let v = json(&["jacobian", "--q", "0.3,1.7,-0.4"]);
    assert!((v["det"].as_f64().unwrap() + 1.7).abs() < 1e-12);
    assert_eq!(v["J"].as_array().unwrap().len(), 3);
    assert_eq!(v["J6"].as_array().unwrap().len(), 6);
    assert_eq!(v["singular"], false);
    assert!(v["manipulability"].as_f64().unwrap() > 0.0);
    assert_eq!(json(&["jacobian", "--q", "0.3,0,-0.4"])["singular"], true);
}

#[test]
fn dynamics_equals_the_library_and_physics() {
    let (q, qd, qdd) = ([0.3, 2.0, -0.2], [0.1, 0.2, 0.3], [1.0, 0.5, -1.0]);
    let v = json(&["dynamics", "--q", "0.3,2,-0.2", "--qd", "0.1,0.2,0.3", "--qdd", "1,0.5,-1"]);
    let robot = rpr_dh::Robot::report_arm();
    let tau = rpr_dyn::rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
    assert!(close(&nums(&v["tau"]), &tau, 1e-12), "{v}");
    let m = rpr_dyn::crba_alloc(&robot, &q).unwrap();
    for i in 0..3 {
        assert!(close(&nums(&v["M"][i]), &[m[(i, 0)], m[(i, 1)], m[(i, 2)]], 1e-12));
    }
    // PHYSICS.md closed forms: M22 = m2 + m3, M23 = -m3 l3 c3 / 2, G2 = -(m2 + m3) g c1.
    assert!((v["M"][1][1].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert!((v["M"][1][2].as_f64().unwrap() + 0.4 * (-0.2f64).cos()).abs() < 1e-12);
    assert!((v["G"][1].as_f64().unwrap() + 2.0 * 9.81 * 0.3f64.cos()).abs() < 1e-10);
    // V = C qd.
    let c: Vec<Vec<f64>> = v["C"].as_array().unwrap().iter().map(nums).collect();
    let vv = nums(&v["V"]);
    for i in 0..3 {
        let cq: f64 = (0..3).map(|j| c[i][j] * qd[j]).sum();
        assert!((cq - vv[i]).abs() < 1e-12);
    }
    // tau = M qdd + V + G.
    let g = nums(&v["G"]);
    for i in 0..3 {
        let mq: f64 = (0..3).map(|j| m[(i, j)] * qdd[j]).sum();
        assert!((mq + vv[i] + g[i] - tau[i]).abs() < 1e-9);
    }
}

#[test]
fn forward_inverts_dynamics() {
    let d = json(&["dynamics", "--q", "0.3,2,-0.2", "--qd", "0.1,0.2,0.3", "--qdd", "1,0.5,-1"]);
    let tau: Vec<String> = nums(&d["tau"]).iter().map(|x| format!("{x:?}")).collect();
    let f = json(&["forward", "--q", "0.3,2,-0.2", "--qd", "0.1,0.2,0.3", "--tau", &tau.join(",")]);
    assert!(close(&nums(&f["qdd"]), &[1.0, 0.5, -1.0], 1e-9), "{f}");
}

#[test]
fn traj_pick_place_csv_has_physics_torques() {
    let out = rpr(&["traj", "configs/scenarios/pick-place.toml", "--format", "csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,x,y,phi,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau1,tau2,tau3");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert!(rows.iter().all(|r| r.len() == 16));
    let at =
        |t: f64| rows.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap_or_else(|| panic!("no row at {t}"));
    for (t, tau) in [
        (0.0, [11.499579, 16.403652, -2.4]),
        (0.5, [38.533552, 3.711456, 0.0]),
        (1.5, [48.086243, 4.761068, 0.0]),
        (2.0, [32.573074, 4.405353, 0.0]),
    ] {
        assert!(close(&at(t)[13..16], &tau, 1e-6), "t = {t}: {:?}", &at(t)[13..16]);
    }
    // The via point at t = 1 appears twice: tau jumps from 1.0- to 1.0+.
    let ones: Vec<&Vec<f64>> = rows.iter().filter(|r| (r[0] - 1.0).abs() < 1e-12).collect();
    assert_eq!(ones.len(), 2);
    assert!(close(&ones[0][13..16], &[65.319066, -8.829891, 2.4], 1e-6));
    assert!(close(&ones[1][13..16], &[63.682857, 3.952011, 0.0], 1e-6));
    let err = stderr(&out);
    assert!(err.contains("peak |tau|") && err.contains("effort limit"), "{err}");
}

/// `rpr traj` samples and formats on all cores; its output equals the rows of the serial
/// library sampler (`Sampler::for_each`, one thread), byte for byte, and the same with
/// `RAYON_NUM_THREADS=1`: CSV and JSON, 10^4 to 2 10^4 samples (many chunks).
#[test]
fn traj_on_all_cores_equals_the_serial_library_sampler() {
    use rpr_cli::commands::traj::{header, push_row, row_values};
    use rpr_cli::output::Format;
    for file in ["configs/scenarios/pick-place.toml", "configs/scenarios/ik-circle.toml"] {
        let scenario = rpr_traj::Scenario::from_file(root().join(file)).unwrap();
        let mut traj = scenario.trajectory.clone();
        traj.dt = 1e-4;
        for (format, name) in [(Format::Csv, "csv"), (Format::Json, "json")] {
            let mut rows = String::new();
            let mut first = true;
            rpr_traj::Sampler::new(&scenario.robot, &traj)
                .unwrap()
                .for_each(|s| {
                    push_row(&mut rows, format, first, row_values(s));
                    first = false;
                })
                .unwrap();
            let out = rpr(&["traj", file, "--dt", "1e-4", "--format", name]);
            assert!(out.status.success(), "{}", stderr(&out));
            let text = String::from_utf8(out.stdout).unwrap();
            let head = header(3);
            let body = match format {
                Format::Csv => text.strip_prefix(&format!("{}\n", head.join(","))).unwrap(),
                _ => text.split_once("\"rows\": [\n").unwrap().1.strip_suffix("\n]}\n").unwrap(),
            };
            assert!(body == rows, "{file} {name}: rpr traj differs from the serial sampler");
            let one = Command::new(env!("CARGO_BIN_EXE_rpr"))
                .args(["traj", file, "--dt", "1e-4", "--format", name])
                .env("RAYON_NUM_THREADS", "1")
                .current_dir(root())
                .output()
                .unwrap();
            assert!(
                one.stdout == text.as_bytes() && one.stderr == out.stderr,
                "{file} {name}: one thread differs"
            );
        }
    }
}

/// `rpr workspace` splits its sweep and cell tests across cores: the numbers and the figure
/// are the same on one thread (`RAYON_NUM_THREADS=1`, the serial path) and on all cores.
#[test]
fn workspace_on_all_cores_equals_one_thread() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let svg = dir.path().join(format!("ws{threads}.svg"));
        let o = Command::new(env!("CARGO_BIN_EXE_rpr"))
            .args([
                "--robot",
                "configs/planar-3r-standard.toml",
                "workspace",
                "--phi",
                "0,0.5",
                "--format",
                "json",
            ])
            .args(["--resolution", "96", "--out", svg.to_str().unwrap()])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let mut v: Value = serde_json::from_slice(&o.stdout).unwrap();
        v.as_object_mut().unwrap().remove("svg");
        outputs.push((v, std::fs::read(&svg).unwrap()));
    }
    assert!(outputs[0] == outputs[1], "one thread and two threads differ");
    assert!(outputs[0].0["reachable"]["cells"].as_u64().unwrap() > 100);
}

#[test]
fn traj_json_is_arrays() {
    let v = json(&["traj", "configs/scenarios/ik-circle.toml"]);
    assert_eq!(v["columns"].as_array().unwrap().len(), 16);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 101);
    assert!(rows.iter().all(|r| r.as_array().unwrap().len() == 16));
}

/// The default run's page: every figure once, inline, labelled "Figure N." in page order
/// with N its file's number (fig01 to fig33), and each animation right after the figure of
/// its motion's path.
fn assert_page_order(html: &str) {
    let ids: Vec<&str> = html.split("<figure id=\"").skip(1).filter_map(|r| r.split('"').next()).collect();
    let figs: Vec<&&str> = ids.iter().filter(|i| !i.starts_with("anim-")).collect();
    assert_eq!(figs.len(), 33, "{ids:?}");
    for (k, id) in figs.iter().enumerate() {
        assert!(id.starts_with(&format!("fig{:02}-", k + 1)), "figure {} is {id}: {ids:?}", k + 1);
        let at = html.find(&format!("<figure id=\"{id}\"")).unwrap();
        let label = format!("<b>Figure {}. ", k + 1);
        assert!(
            html[at..].find(&label).is_some_and(|l| !html[at..at + l].contains("</figure>")),
            "{id}: no {label}"
        );
    }
    for (anim, after) in [
        ("anim-fk-sweep", "fig03-fk-sweep"),
        ("anim-ik-circle", "fig05-ik-circle"),
        ("anim-pick-place", "fig08-trajectory"),
    ] {
        let i = ids.iter().position(|x| *x == anim).unwrap_or_else(|| panic!("no {anim}: {ids:?}"));
        assert_eq!(ids[i - 1], after, "{ids:?}");
    }
    assert!(
        html.contains("<b>Animation 1. FK sweep.</b>")
            && html.contains("<b>Animation 3. pick and place.</b>")
    );
    assert_eq!(html.matches("<svg ").count(), ids.len(), "every figure inline");
}

#[test]
fn report_writes_every_figure_and_a_consistent_page() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    // A foreign file in the directory must survive re-runs (writing beside it needs --force).
    std::fs::create_dir_all(&out_dir).unwrap();
    std::fs::write(out_dir.join("notes.txt"), "mine").unwrap();
    let out = rpr(&["report", "--out", out_dir.to_str().unwrap(), "--force"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let files: Vec<String> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    for f in ["index.html", "summary.md", ".rpr-manifest", "notes.txt"] {
        assert!(files.iter().any(|x| x == f), "missing {f} in {files:?}");
    }
    // Every figure of the seed report, 1 to 26.
    for n in 1..=26 {
        let prefix = format!("fig{n:02}-");
        assert!(
            files.iter().any(|f| f.starts_with(&prefix) && f.ends_with(".svg")),
            "no figure {n}: {files:?}"
        );
    }
    for anim in ["anim-fk-sweep.svg", "anim-ik-circle.svg", "anim-pick-place.svg"] {
        assert!(files.iter().any(|f| f == anim), "missing {anim}");
    }
    assert_svgs_parse_with_their_data(&out_dir, &files);
    // Torque figures draw the effort limits.
    let t1 = files.iter().find(|f| f.starts_with("fig24-")).unwrap();
    let text = std::fs::read_to_string(out_dir.join(t1)).unwrap();
    assert!(text.contains(r#"class="limit" data-value="150""#), "{t1}");
    let html = std::fs::read_to_string(out_dir.join("index.html")).unwrap();
    assert_page_links_exist(&out_dir, &html);
    assert_page_order(&html);
    // The summary has the key numbers and the report's errors.
    let md = std::fs::read_to_string(out_dir.join("summary.md")).unwrap();
    for needle in
        ["1.8159855", "-0.4665036", "11.499579", "16.403652", "Where the ME-452 report errs", "M23", "G2"]
    {
        assert!(md.contains(needle), "summary.md lacks {needle}");
    }
    assert_retimed_figures(&out_dir, &html, &md);
    assert_rerun_keeps_foreign_files(&out_dir);
}

/// Every SVG of the report directory parses as XML, has a title and holds its data series
/// (each with as many points as it says); the animations animate.
fn assert_svgs_parse_with_their_data(out_dir: &Path, files: &[String]) {
    for f in files.iter().filter(|f| f.ends_with(".svg")) {
        let text = std::fs::read_to_string(out_dir.join(f)).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{f}");
        let series: Vec<_> = doc.descendants().filter(|n| n.attribute("class") == Some("series")).collect();
        assert!(!series.is_empty(), "{f} has no data series");
        for s in &series {
            let n: usize = s.attribute("data-points").unwrap().parse().unwrap();
            let pts = s.attribute("points").unwrap().split_whitespace().count();
            assert!(n >= 1 && pts == n, "{f}: series {:?} has {pts} of {n} points", s.attribute("data-name"));
        }
        assert!(doc.descendants().any(|n| n.has_tag_name("title")), "{f} has no title");
        if f.starts_with("anim-") {
            assert!(doc.descendants().any(|n| n.has_tag_name("animate")), "{f} is not animated");
        }
    }
}

/// index.html references only files that exist in `out_dir`, and at least the 29 figures.
fn assert_page_links_exist(out_dir: &Path, html: &str) {
    let doc = roxmltree::Document::parse(html.trim_start_matches("<!DOCTYPE html>\n")).unwrap();
    let mut refs = 0;
    for n in doc.descendants() {
        for attr in ["src", "href"] {
            if let Some(r) = n.attribute(attr) {
                assert!(out_dir.join(r).is_file(), "index.html references missing {r}");
                refs += 1;
            }
        }
    }
    assert!(refs >= 29, "{refs}");
}

/// The time-optimal pick-and-place (TOPP-RA): phase plane and retimed torques, linked from
/// the page, and its duration against the report's 2 s on both pages.
fn assert_retimed_figures(out_dir: &Path, html: &str, md: &str) {
    let retimed = [
        "fig29-phase-plane.svg",
        "fig30-phase-plane-full.svg",
        "fig31-retimed-theta1-torque.svg",
        "fig32-retimed-d2-torque.svg",
        "fig33-retimed-theta3-torque.svg",
    ];
    for f in retimed {
        let text = std::fs::read_to_string(out_dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
        let names: Vec<&str> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("series"))
            .filter_map(|n| n.attribute("data-name"))
            .collect();
        if f.contains("phase-plane") {
            for want in ["optimal profile", "velocity-limit curve", "torque-limit curve", "MVC"] {
                assert!(names.iter().any(|n| n.starts_with(want)), "{f} lacks {want}: {names:?}");
            }
            assert!(text.contains("= ds/dt (1/s)") && text.contains("s (path position"), "{f} axes");
            assert!(text.contains(r#"class="legend""#), "{f} legend");
        } else {
            assert!(text.contains(r#"class="limit""#) && text.contains("effort limit"), "{f}");
        }
        assert!(html.contains(&format!("href=\"{f}\"")), "index.html does not show {f}");
    }
    let line = md
        .lines()
        .find(|l| l.contains("against the report's 2 s"))
        .expect("the optimal duration in summary.md");
    let t: f64 = line.split("takes ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!(t > 0.0 && t < 2.0, "{line}");
    assert!(html.contains("against the report&apos;s 2 s"), "index.html lacks the optimal duration");
}

/// A re-run replaces rpr's files and leaves others alone; a stale rpr file is removed.
fn assert_rerun_keeps_foreign_files(out_dir: &Path) {
    std::fs::write(out_dir.join("fig99-old.svg"), "<svg/>").unwrap();
    let manifest = out_dir.join(".rpr-manifest");
    let mut m = std::fs::read_to_string(&manifest).unwrap();
    m.push_str(&format!("{:016x} fig99-old.svg\n", rpr_cli::report::dir::content_hash(b"<svg/>")));
    std::fs::write(&manifest, m).unwrap();
    let again = rpr(&["report", "--out", out_dir.to_str().unwrap(), "--force"]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(!out_dir.join("fig99-old.svg").exists());
    assert_eq!(std::fs::read_to_string(out_dir.join("notes.txt")).unwrap(), "mine");
}

#[test]
fn bad_input_exits_2_naming_the_problem() {
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--robot", "no/such/robot.toml", "fk", "--q", "0,2,0"], "no/such/robot.toml"),
        (vec!["traj", "no/such/scenario.toml"], "no/such/scenario.toml"),
        (vec!["fk", "--q", "1,2"], "--q has 2 values but 3"),
        (vec!["fk", "--q", "1,x,3"], "\"x\""),
        (vec!["ik", "--pose", "0.1,0.1,0"], "unreachable"),
        (vec!["dynamics", "--q", "0,2,0", "--qd", "1,2,3,4"], "--qd has 4 values"),
    ];
    for (args, needle) in cases {
        let out = rpr(&args);
        assert_eq!(out.status.code(), Some(2), "rpr {args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.contains(needle), "rpr {args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "one sentence: {err}");
    }
}

#[test]
fn decreasing_waypoint_times_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.toml");
    std::fs::write(
        &p,
        "name = \"bad\"\ndt = 0.01\n[motion]\nspace = \"joint\"\nprofile = \"cubic\"\n\
         [[motion.waypoint]]\nt = 1.0\nat = [0.0, 2.0, 0.0]\n[[motion.waypoint]]\nt = 0.5\nat = [0.1, 2.0, 0.0]\n",
    )
    .unwrap();
    let o = dir.path().join("o");
    for args in
        [vec!["traj", p.to_str().unwrap()], vec!["report", p.to_str().unwrap(), "--out", o.to_str().unwrap()]]
    {
        let out = rpr(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.contains("bad.toml") && err.contains("waypoint"), "{args:?}: {err}");
    }
}

#[test]
fn help_and_garbage_never_panic() {
    let out = rpr(&["--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("rpr report"));
    for args in [
        vec!["fk"],
        vec!["fk", "--q", ""],
        vec!["fk", "--q", ",,,"],
        vec!["fk", "--q", "1e999,0,0"],
        vec!["ik", "--pose", "nan,1,1"],
        vec!["jacobian", "--q", "((((,1,1"],
        vec!["nonsense"],
        vec!["ik"],
        vec!["traj", "configs/scenarios/fk-sweep.toml", "--dt", "-1"],
        vec!["simulate", "configs/scenarios/fk-sweep.toml", "--step=0"],
        vec!["workspace", "--resolution", "0"],
    ] {
        let out = rpr(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(!err.contains("panicked"), "{args:?}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: one sentence: {err}");
    }
}

#[test]
fn simulate_tracks_the_plan() {
    for (ctl, tol) in [("ff", 5e-3), ("ct", 1e-4)] {
        let v = json(&["simulate", "configs/scenarios/pick-place.toml", "--controller", ctl]);
        let max = nums(&v["tracking_error"]["max"]);
        assert_eq!(max.len(), 3);
        assert!(max.iter().all(|e| *e < tol), "{ctl}: {max:?}");
        let cols: Vec<&str> = v["columns"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
        assert_eq!(&cols[..4], &["t", "q1", "q2", "q3"]);
        let rows = v["rows"].as_array().unwrap();
        assert!(rows.len() >= 200, "{}", rows.len());
    }
    let out = rpr(&["simulate", "configs/scenarios/ik-circle.toml", "--format", "csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("tracking error"));
    let bad = rpr(&["simulate", "configs/scenarios/ik-circle.toml", "--kp=-1"]);
    assert_eq!(bad.status.code(), Some(2), "{}", stderr(&bad));
}

#[test]
fn workspace_numbers_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("ws.svg");
    let v = json(&["workspace", "--resolution", "48", "--phi", "0,pi/2", "--out", svg.to_str().unwrap()]);
    // The arm reaches a disc of radius l3 + sqrt(l1^2 + 6^2) = 6.853 m (d2 up to 6 m).
    let r = 0.8 + (0.64f64 + 36.0).sqrt();
    let area = v["reachable"]["area"].as_f64().unwrap();
    assert!((area / (std::f64::consts::PI * r * r) - 1.0).abs() < 0.1, "{area}");
    assert!(v["dexterous"]["area"].as_f64().unwrap() < area);
    assert_eq!(v["reachable"]["bounds"].as_array().unwrap().len(), 4);
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    assert!(text.contains(r#"class="area""#) && text.contains(r#"class="series""#));
}

#[test]
fn report_works_from_any_directory_and_on_a_user_scenario() {
    let dir = tempfile::tempdir().unwrap();
    // Default run from a directory without configs/: the motions are built in.
    let out =
        Command::new(env!("CARGO_BIN_EXE_rpr")).args(["report"]).current_dir(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.path().join("rpr-report/index.html").is_file());
    assert!(dir.path().join("rpr-report/fig26-theta3-torque.svg").is_file());
    // A user scenario: its own figures, named after it.
    let o = dir.path().join("mine");
    let scenario = root().join("configs/scenarios/ik-circle.toml");
    let out = rpr(&["report", scenario.to_str().unwrap(), "--out", o.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    for f in
        ["ik-circle-path.svg", "ik-circle-d2-torque.svg", "anim-ik-circle.svg", "index.html", "summary.md"]
    {
        assert!(o.join(f).is_file(), "missing {f}");
    }
}

/// A scenario naming a robot file whose inertia breaks the triangle inequality (as
/// published parameter sets do) runs, with the robot file's warning on stderr once.
#[test]
fn scenario_robot_warnings_are_printed() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("arm.toml"),
        "[[joint]]\nname = \"q1\"\nkind = \"revolute\"\n[joint.link]\nmass = 1.0\ncom = [0.5, 0.0, 0.0]\n\
         inertia = { ixx = 0.01, iyy = 0.01, izz = 1.0 }\n",
    )
    .unwrap();
    let scenario = dir.path().join("swing.toml");
    std::fs::write(
        &scenario,
        "robot = \"arm.toml\"\ndt = 0.1\n[motion]\nspace = \"joint\"\nprofile = \"cubic\"\n\
         [[motion.waypoint]]\nt = 0.0\nat = [0.0]\n[[motion.waypoint]]\nt = 1.0\nat = [1.0]\n",
    )
    .unwrap();
    let out = rpr(&["traj", scenario.to_str().unwrap(), "--format", "csv"]);
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("rpr: warning:")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].contains("arm.toml:7:") && warnings[0].contains("triangle inequality"), "{err}");
}
