//! The one error type of the `rpr` command line, and its exit codes.

use std::path::PathBuf;

/// Everything that can stop an `rpr` command. [`CliError::exit_code`] maps each
/// variant to the process exit code: 2 for bad input, 1 for anything else.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// A robot file that cannot be read or is invalid (the message names file, line, joint, field).
    #[error("{0}")]
    Robot(#[from] rpr_dh::DhError),
    /// An input file (scenario, ...) that cannot be read.
    #[error("cannot read {what} {path}: {source}")]
    ReadFile {
        /// What the file is for (`"scenario file"`).
        what: &'static str,
        /// The path as given.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A malformed number in a command-line vector.
    #[error("--{flag}: item {index} {reason}")]
    BadNumber {
        /// The flag, without dashes (`"q"`).
        flag: String,
        /// 1-based position of the item in the list.
        index: usize,
        /// Why it does not parse.
        reason: String,
    },
    /// A command-line vector of the wrong length.
    #[error("--{flag} has {got} values but {expected} are needed ({what})")]
    WrongLength {
        /// The flag, without dashes.
        flag: String,
        /// How many values the robot or command needs.
        expected: usize,
        /// How many were given.
        got: usize,
        /// What the values mean, e.g. "one per joint of the 3-joint arm".
        what: String,
    },
    /// An argument that is well formed but not acceptable.
    #[error("{0}")]
    BadArgument(String),
    /// A pose no joint vector reaches.
    #[error("{reason}")]
    Unreachable {
        /// The requested pose, as text.
        pose: String,
        /// The whole sentence (from the kinematics library), naming the pose and how far off it is.
        reason: String,
    },
    /// A scenario file that parses but is invalid (the message names file and field).
    #[error("{0}")]
    Scenario(String),
    /// An error from one of the libraries that is not the user's fault.
    #[error("{0}")]
    Library(String),
    /// An output file that cannot be written.
    #[error("cannot write {path}: {source}")]
    WriteFile {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// Writing to standard output or error failed (other than a closed pipe).
    #[error("cannot write the output: {0}")]
    Output(#[source] std::io::Error),
    /// Standard output was closed by the reader (`rpr traj ... | head`): not an error to report.
    #[error("output closed")]
    BrokenPipe,
    /// A command whose library has not landed in this build.
    #[error("`rpr {command}` is not available yet: it needs {needs}, which this build does not provide")]
    NotAvailable {
        /// The command.
        command: &'static str,
        /// What it needs.
        needs: &'static str,
    },
}

impl CliError {
    /// The process exit code: 2 for bad input (unreadable or invalid files,
    /// malformed or wrong-length vectors, unreachable poses, invalid scenarios),
    /// 0 for a closed output pipe, 1 for anything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Robot(_)
            | CliError::ReadFile { .. }
            | CliError::BadNumber { .. }
            | CliError::WrongLength { .. }
            | CliError::BadArgument(_)
            | CliError::Unreachable { .. }
            | CliError::Scenario(_) => 2,
            CliError::BrokenPipe => 0,
            CliError::Library(_)
            | CliError::WriteFile { .. }
            | CliError::Output(_)
            | CliError::NotAvailable { .. } => 1,
        }
    }

    /// Names the input file in a message that comes from sampling its motion (an unreachable
    /// pose, a singularity, a joint limit at some t), which the libraries report without it.
    /// Messages that already name the file, and other variants, are returned unchanged.
    ///
    /// ```
    /// use rpr_cli::CliError;
    /// let e = CliError::Scenario("at t = 0.5 s joint 2 (\"d2\") is at 6.1, outside its limits [0, 6]".into());
    /// assert!(e.in_file("s.toml").to_string().starts_with("s.toml: at t = 0.5 s"));
    /// ```
    pub fn in_file(self, file: &str) -> CliError {
        let prefix = |m: String| if m.contains(file) { m } else { format!("{file}: {m}") };
        match self {
            CliError::Scenario(m) => CliError::Scenario(prefix(m)),
            CliError::Library(m) => CliError::Library(prefix(m)),
            CliError::Unreachable { pose, reason } => CliError::Unreachable { pose, reason: prefix(reason) },
            other => other,
        }
    }

    /// Wraps an error of writing to stdout/stderr, recognising a closed pipe.
    pub fn output(e: std::io::Error) -> CliError {
        if e.kind() == std::io::ErrorKind::BrokenPipe { CliError::BrokenPipe } else { CliError::Output(e) }
    }
}

/// The result type of the command line.
pub type Result<T, E = CliError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes() {
        let e = CliError::WrongLength { flag: "q".into(), expected: 3, got: 2, what: "joints".into() };
        assert_eq!(e.exit_code(), 2);
        assert_eq!(e.to_string(), "--q has 2 values but 3 are needed (joints)");
        assert_eq!(CliError::NotAvailable { command: "ik", needs: "rpr-kin" }.exit_code(), 1);
        let pipe = std::io::Error::new(std::io::ErrorKind::BrokenPipe, "x");
        assert_eq!(CliError::output(pipe).exit_code(), 0);
    }
}
