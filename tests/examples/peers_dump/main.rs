//! Exports the report's arm and random robots as URDF and MJCF, with random states and
//! rpr's FK, M, G and RNEA torques at them, for `scripts/check-peers.sh`, which compares
//! them with Pinocchio and MuJoCo.
//!
//! `cargo run -p rpr-tests --example peers_dump -- --out DIR [--random 10] [--states 100] [--seed 452]`

mod dump;

use std::process::ExitCode;

fn main() -> ExitCode {
    let mut opts = dump::DumpOptions::default();
    let mut out: Option<String> = None;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it.next();
        let parsed = match (flag.as_str(), value) {
            ("--out", Some(v)) => {
                out = Some(v.clone());
                Ok(())
            }
            ("--random", Some(v)) => {
                v.parse().map(|n| opts.random = n).map_err(|e| format!("--random {v}: {e}"))
            }
            ("--states", Some(v)) => {
                v.parse().map(|n| opts.states = n).map_err(|e| format!("--states {v}: {e}"))
            }
            ("--seed", Some(v)) => v.parse().map(|n| opts.seed = n).map_err(|e| format!("--seed {v}: {e}")),
            _ => Err(format!("unknown or incomplete argument {flag:?}")),
        };
        if let Err(e) = parsed {
            eprintln!("peers_dump: {e}");
            return ExitCode::from(2);
        }
    }
    let Some(out) = out else {
        eprintln!("usage: peers_dump --out DIR [--random N] [--states N] [--seed S]");
        return ExitCode::from(2);
    };
    match dump::dump(std::path::Path::new(&out), opts) {
        Ok(names) => {
            println!("wrote {} robots to {out}: {}", names.len(), names.join(", "));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("peers_dump: {e}");
            ExitCode::FAILURE
        }
    }
}
