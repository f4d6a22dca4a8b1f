//! A bounded fuzz of the loaders inside `cargo test` (the long runs are cargo-fuzz, `fuzz/`):
//! random byte strings, and random mutations of the shipped robot and scenario files (lines
//! deleted, duplicated or swapped; bytes deleted, duplicated or changed), go into
//! `Robot::from_toml_str` and `Scenario::from_toml_str_named`. Each must return an error or
//! a valid value, never panic; a robot that loads must round-trip; a scenario that loads must
//! sample to finite values at its start, middle and end.

use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_traj::{JointEvaluator, Scenario};

fn file(rel: &str) -> String {
    std::fs::read_to_string(rpr_tests::workspace_root().join(rel)).unwrap()
}

fn robot_seeds() -> Vec<String> {
    vec![file("configs/rpr.toml"), file("configs/planar-3r-standard.toml")]
}

fn scenario_seeds() -> Vec<String> {
    ["fk-sweep", "ik-circle", "pick-place"]
        .iter()
        .map(|n| file(&format!("configs/scenarios/{n}.toml")).replace("robot = \"../rpr.toml\"", ""))
        .collect()
}

/// One edit of a text.
#[derive(Debug, Clone)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    DeleteByte(usize),
    DuplicateByte(usize),
    SetByte(usize, u8),
    /// Replaces a number-looking token with a nasty value.
    Number(usize, &'static str),
}

fn edit() -> impl Strategy<Value = Edit> {
    let nasty = prop::sample::select(vec![
        "nan", "inf", "-inf", "-1.0", "0", "1e308", "-1e308", "1e-320", "\"pi/0\"", "\"\"", "[]", "{}",
        "1e6", "-0.0",
    ]);
    prop_oneof![
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        any::<usize>().prop_map(Edit::DeleteByte),
        any::<usize>().prop_map(Edit::DuplicateByte),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::SetByte(i, b)),
        (any::<usize>(), nasty).prop_map(|(i, v)| Edit::Number(i, v)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for e in edits {
        let s = String::from_utf8_lossy(&bytes).into_owned();
        let mut lines: Vec<&str> = s.lines().collect();
        let n = lines.len().max(1);
        match *e {
            Edit::DeleteLine(i) if !lines.is_empty() => {
                lines.remove(i % n);
                bytes = lines.join("\n").into_bytes();
            }
            Edit::DuplicateLine(i) if !lines.is_empty() => {
                let l = lines[i % n];
                lines.insert(i % n, l);
                bytes = lines.join("\n").into_bytes();
            }
            Edit::SwapLines(a, b) if !lines.is_empty() => {
                lines.swap(a % n, b % n);
                bytes = lines.join("\n").into_bytes();
            }
            Edit::DeleteByte(i) if !bytes.is_empty() => {
                let k = i % bytes.len();
                bytes.remove(k);
            }
            Edit::DuplicateByte(i) if !bytes.is_empty() => {
                let k = i % bytes.len();
                bytes.insert(k, bytes[k]);
            }
            Edit::SetByte(i, b) if !bytes.is_empty() => {
                let k = i % bytes.len();
                bytes[k] = b;
            }
            Edit::Number(i, v) => {
                // The i-th value after an `=` that starts with a digit or a sign.
                let spots: Vec<usize> = s
                    .match_indices("= ")
                    .map(|(p, _)| p + 2)
                    .filter(|&p| s[p..].starts_with(|c: char| c.is_ascii_digit() || c == '-'))
                    .collect();
                if !spots.is_empty() {
                    let p = spots[i % spots.len()];
                    let end = s[p..]
                        .find(|c: char| !(c.is_ascii_alphanumeric() || ".-+".contains(c)))
                        .map_or(s.len(), |e| p + e);
                    bytes = format!("{}{}{}", &s[..p], v, &s[end..]).into_bytes();
                }
            }
            _ => {}
        }
    }
    bytes
}

fn check_robot(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else { return };
    match Robot::from_toml_str(text) {
        Ok(robot) => {
            let again = Robot::from_toml_str(&robot.to_toml_string())
                .unwrap_or_else(|e| panic!("a loaded robot must round-trip: {e}\n{text}"));
            assert_eq!(robot, again);
            for j in robot.joints() {
                assert!(j.link.mass >= 0.0 && j.link.mass.is_finite());
                assert!(j.limits.lower <= j.limits.upper, "{:?}", j.limits);
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

fn check_scenario(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else { return };
    let base = std::path::Path::new("/nonexistent-rpr-fuzz-dir");
    match Scenario::from_toml_str_named(text, "fuzz.toml", base) {
        Ok(s) => {
            let (t0, t1) = (s.trajectory.motion.start(), s.trajectory.motion.end());
            assert!(t0.is_finite() && t1.is_finite() && t1 > t0, "{t0} .. {t1}");
            if let Ok(mut ev) = JointEvaluator::new(&s.robot, &s.trajectory) {
                for t in [t0, 0.5 * (t0 + t1), t1] {
                    if let Ok(p) = ev.eval(t, None) {
                        let all = p.q.iter().chain(&p.qd).chain(&p.qdd).chain(&p.tau);
                        assert!(all.into_iter().all(|v| v.is_finite()), "t = {t}: {p:?}\n{text}");
                    }
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check_robot(&bytes);
        check_scenario(&bytes);
    }

    #[test]
    fn mutated_robot_files_never_panic(seed in 0usize..2, edits in prop::collection::vec(edit(), 1..6)) {
        let seeds = robot_seeds();
        check_robot(&apply(&seeds[seed], &edits));
    }

    #[test]
    fn mutated_scenario_files_never_panic(seed in 0usize..3, edits in prop::collection::vec(edit(), 1..6)) {
        let seeds = scenario_seeds();
        check_scenario(&apply(&seeds[seed], &edits));
    }
}

#[test]
fn the_unmutated_seeds_load() {
    for s in robot_seeds() {
        Robot::from_toml_str(&s).unwrap();
    }
    for s in scenario_seeds() {
        Scenario::from_toml_str_named(&s, "seed.toml", std::path::Path::new("")).unwrap();
    }
}
