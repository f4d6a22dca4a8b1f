//! Writes robots for the peer comparison (`scripts/check-peers.sh`): for each robot a URDF,
//! an MJCF and a JSON with random states and rpr's values at them (FK of every URDF link
//! frame and the tool, M by CRBA, G, and RNEA torques). Also general URDFs that rpr did not
//! write, imported, to check the import against Pinocchio on the original file.
//!
//! Shared by the `peers_dump` example and the `peers` integration test.

use std::path::Path;

use nalgebra::Isometry3;
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use rpr_dh::Robot;
use rpr_tests::SplitMix64 as Rng;
use serde_json::{Value, json};

/// What to write.
#[derive(Debug, Clone, Copy)]
pub struct DumpOptions {
    /// Random robots from `rpr_dh::strategy::robots(1..=7)`, besides the report's arm.
    pub random: usize,
    /// Random states per robot.
    pub states: usize,
    /// Seed of the states.
    pub seed: u64,
}

impl Default for DumpOptions {
    fn default() -> Self {
        DumpOptions { random: 10, states: 100, seed: 452 }
    }
}

fn mat4(t: &Isometry3<f64>) -> Value {
    let m = t.to_homogeneous();
    json!((0..4).map(|r| (0..4).map(|c| m[(r, c)]).collect::<Vec<_>>()).collect::<Vec<_>>())
}

/// The robots compared: the report's arm, the arm with unbounded revolute joints (URDF
/// `continuous`, which Pinocchio parametrises by (cos, sin)), and `random` random robots.
pub fn robots(random: usize) -> Vec<(String, Robot)> {
    let arm = Robot::report_arm();
    let unbounded_text = rpr_dh::REPORT_ARM_TOML
        .replace("limits = { lower = \"-pi\", upper = \"pi\", velocity = 3.0, effort = 150.0 }", "");
    let mut out = vec![("report_arm".to_string(), arm)];
    if let Ok(r) = Robot::from_toml_str(&unbounded_text) {
        out.push(("report_arm_continuous".to_string(), r));
    }
    let mut runner = TestRunner::deterministic();
    let strategy = rpr_dh::strategy::robots(1..=7);
    for k in 0..random {
        match strategy.new_tree(&mut runner) {
            Ok(tree) => out.push((format!("random_{k}"), tree.current())),
            Err(e) => eprintln!("cannot draw random robot {k}: {e}"),
        }
    }
    out
}

/// A general serial URDF that rpr did not write: tilted joint axes, arbitrary origins after
/// the first joint, fixed joints with massive links between moving ones, inertial frames
/// turned, a tool with mass. Only the first joint is kept reachable by a DH row.
fn general_urdf(rng: &mut Rng, n: usize, tag: usize) -> String {
    let mut u = |lo: f64, hi: f64| rng.range(lo, hi);
    let mut s = format!("<robot name=\"general {tag}\">\n  <link name=\"base\"/>\n");
    let mut parent = "base".to_string();
    let inertial = |u: &mut dyn FnMut(f64, f64) -> f64| {
        let (a, b, c) = (u(0.05, 0.5), u(0.05, 0.5), u(0.05, 0.5));
        let m = u(0.2, 4.0);
        // A box a x b x c about its centre: diagonal, satisfies the triangle inequality.
        let (ixx, iyy, izz) =
            (m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0);
        format!(
            "<inertial><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><mass value=\"{m}\"/>\
             <inertia ixx=\"{ixx}\" iyy=\"{iyy}\" izz=\"{izz}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
            u(-0.3, 0.3),
            u(-0.3, 0.3),
            u(-0.3, 0.3),
            u(-3.0, 3.0),
            u(-1.5, 1.5),
            u(-3.0, 3.0)
        )
    };
    for i in 0..n {
        let kind = if u(0.0, 1.0) < 0.3 { "prismatic" } else { "revolute" };
        let (xyz, rpy, axis) = if i == 0 {
            ([0.0, 0.0, u(0.0, 0.5)], [0.0, 0.0, u(-3.0, 3.0)], [0.0, 0.0, 1.0])
        } else {
            (
                [u(-0.6, 0.6), u(-0.6, 0.6), u(-0.6, 0.6)],
                [u(-3.0, 3.0), u(-1.5, 1.5), u(-3.0, 3.0)],
                [u(-1.0, 1.0), u(-1.0, 1.0), u(0.2, 1.0)],
            )
        };
        let link = inertial(&mut u);
        s += &format!(
            "  <joint name=\"j{i}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"m{i}\"/>\
             <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/>\
             <limit lower=\"-1.5\" upper=\"1.5\" effort=\"50\" velocity=\"3\"/></joint>\n  <link name=\"m{i}\">{link}</link>\n",
            xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], axis[0], axis[1], axis[2]
        );
        parent = format!("m{i}");
        if u(0.0, 1.0) < 0.5 {
            let link = inertial(&mut u);
            s += &format!(
                "  <joint name=\"f{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"x{i}\"/>\
                 <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/></joint>\n  <link name=\"x{i}\">{link}</link>\n",
                u(-0.4, 0.4),
                u(-0.4, 0.4),
                u(-0.4, 0.4),
                u(-3.0, 3.0),
                u(-1.5, 1.5),
                u(-3.0, 3.0)
            );
            parent = format!("x{i}");
        }
    }
    let link = inertial(&mut u);
    s += &format!(
        "  <joint name=\"tool_joint\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"tool\"/>\
         <origin xyz=\"0.1 0.2 0.3\" rpy=\"0.4 -0.5 0.6\"/></joint>\n  <link name=\"tool\">{link}</link>\n</robot>\n"
    );
    s
}

/// One robot's states and rpr's values at them.
fn states(robot: &Robot, n: usize, rng: &mut Rng, with_links: bool) -> Result<Vec<Value>, String> {
    let dof = robot.dof();
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let q: Vec<f64> = robot
            .joints()
            .iter()
            .map(|j| rng.range(j.limits.lower.max(-3.0), j.limits.upper.min(3.0)))
            .collect();
        let qd: Vec<f64> = (0..dof).map(|_| rng.range(-2.0, 2.0)).collect();
        let qdd: Vec<f64> = (0..dof).map(|_| rng.range(-2.0, 2.0)).collect();
        let frames: Vec<nalgebra::Isometry3<f64>> = rpr_kin::forward_kinematics_alloc(robot, &q)
            .map_err(|e| e.to_string())?
            .iter()
            .map(rpr_kin::to_isometry)
            .collect();
        // URDF link i (MJCF body i) is the moved axis frame: DH frame i · post_i^-1.
        let links: Vec<Value> = if with_links {
            (0..dof).map(|i| mat4(&(frames[i] * robot.placements()[i].post.inverse()))).collect()
        } else {
            vec![]
        };
        let m = rpr_dyn::crba_alloc(robot, &q).map_err(|e| e.to_string())?;
        let g = rpr_dyn::gravity_alloc(robot, &q).map_err(|e| e.to_string())?;
        let tau = rpr_dyn::rnea_alloc(robot, &q, &qd, &qdd).map_err(|e| e.to_string())?;
        let m_rows: Vec<Vec<f64>> = (0..dof).map(|r| (0..dof).map(|c| m[(r, c)]).collect()).collect();
        out.push(json!({
            "q": q, "qd": qd, "qdd": qdd,
            "link_frames": links, "tool": mat4(&frames[dof]),
            "M": m_rows, "G": g, "tau": tau,
        }));
    }
    Ok(out)
}

/// Writes `<name>.urdf`, `<name>.xml` and `<name>.json` for every robot into `dir`;
/// returns the names.
///
/// Besides the exports of [`robots`], `opts.random / 2` (at least one) general URDFs that
/// rpr did not write are imported with `rpr_dh::from_urdf_str`: their `.urdf` is the
/// original (for Pinocchio), their `.xml` the MJCF of the imported robot (for MuJoCo), and
/// rpr's values are those of the imported robot. Their link frames are not DH frames, so
/// only the tool pose is compared for FK (`link_frames` is empty).
pub fn dump(dir: &Path, opts: DumpOptions) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut rng = Rng::new(opts.seed);
    let mut all: Vec<(String, Robot, String, bool)> = robots(opts.random)
        .into_iter()
        .map(|(n, r)| {
            let u = rpr_dh::to_urdf(&r);
            (n, r, u, true)
        })
        .collect();
    for k in 0..(opts.random / 2).max(1) {
        let n = 1 + (rng.unit() * 6.0) as usize;
        let urdf = general_urdf(&mut rng, n, k);
        let robot = rpr_dh::from_urdf_str(&urdf, &format!("imported_{k}.urdf")).map_err(|e| e.to_string())?;
        all.push((format!("imported_{k}"), robot, urdf, false));
    }
    let mut names = vec![];
    for (name, robot, urdf, with_links) in all {
        let write = |ext: &str, text: String| {
            let path = dir.join(format!("{name}.{ext}"));
            std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
        };
        write("urdf", urdf)?;
        write("xml", rpr_dh::to_mjcf(&robot))?;
        let doc = json!({
            "name": name,
            "robot": robot.name(),
            "convention": robot.convention().as_str(),
            "dof": robot.dof(),
            "joints": robot.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
            "kinds": robot.joints().iter().map(|j| j.kind.as_str()).collect::<Vec<_>>(),
            "gravity": robot.gravity().as_slice(),
            "urdf": format!("{name}.urdf"),
            "mjcf": format!("{name}.xml"),
            "states": states(&robot, opts.states, &mut rng, with_links)?,
        });
        let text = serde_json::to_string(&doc).map_err(|e| e.to_string())?;
        write("json", text)?;
        names.push(name);
    }
    Ok(names)
}
