//! Shared by the tests that compile a generated module with rustc from PATH.

use std::process::Command;

/// `v` as a Rust array literal that reads back to the same f64s (`{:?}` is round-trip).
pub fn array_literal(v: &[f64]) -> String {
    format!("[{}]", v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", "))
}

/// Writes `module` as `eom.rs` beside a `main.rs` holding `mod eom;` and `fn main() { body }`
/// in a temporary directory, compiles it with rustc, runs it, and returns each line of its
/// stdout split at `|` into the numbers of each part. On a compile failure the directory is
/// kept and named in the panic message.
pub fn run_generated(tag: &str, module: &str, body: &str) -> Vec<Vec<Vec<f64>>> {
    let dir = tempfile::Builder::new().prefix(&format!("rpr-sym-{tag}-")).tempdir().unwrap();
    std::fs::write(dir.path().join("eom.rs"), module).unwrap();
    std::fs::write(dir.path().join("main.rs"), format!("mod eom;\nfn main() {{\n{body}}}\n")).unwrap();
    let exe = dir.path().join("eom-check");
    let status = Command::new("rustc")
        .args(["--edition", "2021", "-C", "opt-level=0", "-o"])
        .arg(&exe)
        .arg(dir.path().join("main.rs"))
        .status()
        .expect("rustc on PATH");
    if !status.success() {
        panic!("the generated module does not compile ({})", dir.keep().display());
    }
    let out = Command::new(&exe).output().unwrap();
    assert!(out.status.success());
    let nums = |s: &str| -> Vec<f64> {
        s.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
            .filter(|t| !t.is_empty())
            .map(|t| t.parse::<f64>().unwrap())
            .collect()
    };
    String::from_utf8(out.stdout).unwrap().lines().map(|l| l.split('|').map(nums).collect()).collect()
}

/// Whether `module`, as `eom.rs` beside an empty `main.rs` holding `mod eom;`, compiles
/// (rustc from PATH; its messages captured, not printed).
pub fn compiles(tag: &str, module: &str) -> bool {
    let dir = tempfile::Builder::new().prefix(&format!("rpr-sym-{tag}-")).tempdir().unwrap();
    std::fs::write(dir.path().join("eom.rs"), module).unwrap();
    std::fs::write(dir.path().join("main.rs"), "mod eom;\nfn main() {}\n").unwrap();
    Command::new("rustc")
        .args(["--edition", "2021", "-C", "opt-level=0", "-o"])
        .arg(dir.path().join("eom-check"))
        .arg(dir.path().join("main.rs"))
        .output()
        .expect("rustc on PATH")
        .status
        .success()
}

/// A planar 3R arm whose `[symbols]` table picks names that collide in generated code
/// unless guarded: `m1` and `M1` (one Rust const name in upper case), `dof` (the module's
/// `DOF`), `x1` and `t1` (the Newton–Euler form's hoisted products and temporaries).
pub const COLLIDING_NAMES_TOML: &str = r#"
name = "colliding names"
convention = "modified"
gravity = [0.0, -9.81, 0.0]
[[joint]]
name = "j1"
kind = "revolute"
limits = { lower = "-pi", upper = "pi" }
link = { mass = 2.0, com = [0.3, 0.05, 0.0], inertia = { ixx = 0.01, iyy = 0.1, izz = 0.1 } }
[[joint]]
name = "j2"
kind = "revolute"
alpha = "pi/2"
a = 0.5
limits = { lower = "-pi", upper = "pi" }
link = { mass = 1.5, com = [0.25, 0.0, 0.02], inertia = { ixx = 0.02, iyy = 0.05, izz = 0.05 } }
[[joint]]
name = "j3"
kind = "revolute"
a = 0.4
d = 0.1
limits = { lower = "-pi", upper = "pi" }
link = { mass = 1.0, com = [0.2, 0.0, 0.0], inertia = { ixx = 0.01, iyy = 0.02, izz = 0.02 } }
[symbols]
gravity = "g"
[symbols.joint.j1]
mass = "m1"
[symbols.joint.j2]
mass = "M1"
a = "x1"
com = ["t1", "0", "x2"]
[symbols.joint.j3]
mass = "dof"
a = "DOF"
d = "x3"
"#;
