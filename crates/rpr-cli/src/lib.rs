//! # rpr-cli — the `rpr` command line
//!
//! The binary composes the rpr crates: `rpr-dh` (the robot file), `rpr-kin`
//! (forward and inverse kinematics, Jacobians, workspace), `rpr-dyn` (inverse
//! and forward dynamics, simulation) and `rpr-traj` (trajectories and scenario
//! files). This library holds everything the binary needs besides those:
//! the command grammar (`cli`), the vector parser ([`vector`]), output as
//! table/JSON/CSV ([`output`]), atomic file writing (`atomic`), an SVG
//! plotting module ([`svg`]) and the case-study report ([`report`]).
//!
//! Exit codes: 0 on success, 2 on bad input (unreadable or invalid file,
//! malformed or wrong-length vector, unreachable pose, invalid scenario), 1 on
//! anything else. Errors are one sentence on stderr; no input makes it panic.
//!
//! ```
//! // `rpr fk --q 0,2,0 --format json`, run in-process.
//! let mut out = Vec::new();
//! let mut err = Vec::new();
//! let code = rpr_cli::run(["rpr", "fk", "--q", "0,2,0", "--format", "json"], &mut out, &mut err);
//! assert_eq!(code, 0);
//! let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
//! assert!((v["position"][0].as_f64().unwrap() - 1.6).abs() < 1e-12);
//! assert!((v["position"][1].as_f64().unwrap() + 2.0).abs() < 1e-12);
//! ```
#![deny(missing_docs)]

pub(crate) mod atomic;
pub(crate) mod cli;
pub mod commands;
pub mod error;
pub mod output;
pub mod report;
pub mod svg;
pub mod vector;

use std::ffi::OsString;
use std::io::Write;

use clap::Parser;

pub use error::{CliError, Result};

/// What every command gets: the robot, the output format and the output streams.
pub(crate) struct Ctx<'a> {
    /// The robot (`--robot FILE` or the built-in report arm).
    pub robot: rpr_dh::Robot,
    /// True when `--robot` was given (scenario files then do not pick their own robot).
    pub robot_given: bool,
    /// The `--robot` file, when given.
    pub robot_file: Option<std::path::PathBuf>,
    /// The output format.
    pub format: output::Format,
    /// Standard output.
    pub out: &'a mut dyn Write,
    /// Standard error (progress, summaries).
    pub err: &'a mut dyn Write,
    /// True when stderr is a terminal (progress bars are shown only then).
    pub err_is_terminal: bool,
}

/// Runs the command line `args` (program name first), writing to `out` and `err`,
/// and returns the exit code. Never panics on any input: a panic inside a command
/// (a bug) is caught and reported with exit code 1.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match cli::Cli::try_parse_from(commands::derive::route_format(args)) {
        Ok(c) => c,
        Err(e) => {
            if !e.use_stderr() {
                // --help, --version.
                let _ = out.write_all(e.render().to_string().as_bytes());
                return 0;
            }
            // One sentence: clap's message up to its first blank line, then where to look.
            let text = e.render().to_string();
            let msg: Vec<&str> = text.lines().take_while(|l| !l.trim().is_empty()).map(str::trim).collect();
            let msg = msg.join(" ");
            let _ = writeln!(err, "rpr: error: {} (see `rpr --help`)", msg.trim_start_matches("error: "));
            return 2;
        }
    };
    let err_is_terminal = {
        use std::io::IsTerminal;
        std::io::stderr().is_terminal()
    };
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_cli(cli, &mut *out, &mut *err, err_is_terminal)
    }));
    match outcome {
        Ok(Ok(())) => 0,
        Ok(Err(e)) => {
            if !matches!(e, CliError::BrokenPipe) {
                let _ = writeln!(err, "rpr: error: {}", one_line(&e.to_string()));
            }
            e.exit_code()
        }
        Err(_) => {
            let _ =
                writeln!(err, "rpr: internal error (a bug in rpr; please report it with the command line)");
            1
        }
    }
}

/// The last line of defence for the one-line error: control characters that slipped
/// through unescaped (a file name with a newline or ESC in it) are escaped
/// ([`rpr_dh::text::escape`]), and a message longer than 2000 characters keeps its first
/// 1400 and last 400 (where the file and field, and the rule, are), with an ellipsis.
/// Values inside messages are already cut to about 200 characters where they are quoted.
///
/// ```
/// let m = rpr_cli::one_line(&format!("f.toml: value {} is bad\n\u{1b}[2J", "9".repeat(10_000)));
/// assert!(m.len() < 2100 && m.starts_with("f.toml: value 999") && m.ends_with("is bad\\n\\u{1b}[2J"));
/// assert!(m.contains("characters left out"));
/// ```
pub fn one_line(message: &str) -> String {
    const MAX: usize = 2000;
    let m = rpr_dh::text::escape(message);
    let total = m.chars().count();
    if total <= MAX {
        return m;
    }
    let head: String = m.chars().take(1400).collect();
    let tail: String = m.chars().skip(total - 400).collect();
    format!("{head}… ({} characters left out) …{tail}", total - 1800)
}

fn run_cli(cli: cli::Cli, out: &mut dyn Write, err: &mut dyn Write, err_is_terminal: bool) -> Result<()> {
    let (robot, robot_given) = match &cli.robot {
        Some(path) => (rpr_dh::Robot::from_toml_file(path)?, true),
        None => (rpr_dh::Robot::report_arm(), false),
    };
    for w in robot.warnings() {
        let _ = writeln!(err, "rpr: {w}");
    }
    let mut cli = cli;
    if let cli::Command::Derive(a) = &mut cli.command {
        // `rpr derive` reads the robot file's [symbols] table itself.
        a.robot_file = cli.robot.clone();
    }
    let robot_file = cli.robot.clone();
    let mut ctx = Ctx { robot, robot_given, robot_file, format: cli.format, out, err, err_is_terminal };
    // Errors found while sampling a scenario name the scenario file.
    let file = match &cli.command {
        cli::Command::Traj(a) => Some(a.scenario.display().to_string()),
        cli::Command::Simulate(a) => Some(a.scenario.display().to_string()),
        cli::Command::Retime(a) => Some(a.scenario.display().to_string()),
        _ => None,
    };
    commands::dispatch(&mut ctx, cli.command).map_err(|e| match &file {
        Some(f) => e.in_file(f),
        None => e,
    })
}
