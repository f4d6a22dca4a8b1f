//! Scenarios to sampled motions: loading (rpr-traj), sampling (rpr-traj's streaming
//! [`rpr_traj::Sampler`]: exact IK, qd = J^-1 xdot, qdd = J^-1 (xddot - Jdot qd), RNEA
//! torques) and collecting the samples into `MotionData`.

use std::path::Path;

use rpr_dh::Robot;
use rpr_traj::{Sampler, TrajError, Trajectory};

use super::data::{Collector, MotionData};
use crate::error::{CliError, Result};

/// Maps a trajectory error: scenario, reachability, singularity and limit problems are bad
/// input (exit 2); failures inside the kinematics or dynamics are not.
pub fn traj_err(e: TrajError) -> CliError {
    match e {
        // Numbers too large for f64 at a sample are the input's fault, like the NonFinite gate.
        TrajError::Kinematics {
            source: rpr_kin::KinError::Overflow { .. } | rpr_kin::KinError::NotFinite { .. },
            ..
        } => CliError::Scenario(e.to_string()),
        TrajError::Kinematics { .. } | TrajError::Dynamics { .. } => CliError::Library(e.to_string()),
        TrajError::Unreachable { .. } => CliError::Unreachable { pose: String::new(), reason: e.to_string() },
        other => CliError::Scenario(other.to_string()),
    }
}

/// A scenario ready to sample: its name, title, robot and trajectory.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// Short name (file stem).
    pub name: String,
    /// The scenario's title.
    pub title: String,
    /// The robot it runs on.
    pub robot: Robot,
    /// The trajectory.
    pub traj: Trajectory,
}

/// The report's three motions, built into the binary (configs/scenarios/*.toml).
pub(crate) const BUILTIN: [(&str, &str); 3] = [
    ("fk-sweep", include_str!("../../../../configs/scenarios/fk-sweep.toml")),
    ("ik-circle", include_str!("../../../../configs/scenarios/ik-circle.toml")),
    ("pick-place", include_str!("../../../../configs/scenarios/pick-place.toml")),
];

/// Removes a top-level `robot = "..."` line, so a scenario runs on the robot given
/// instead (the built-in scenarios name `../rpr.toml`, which need not exist beside the binary).
/// The line is left empty so that line numbers in errors still match the file.
pub(crate) fn strip_robot_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut top_level = true;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            top_level = false;
        }
        let is_robot =
            top_level && t.strip_prefix("robot").is_some_and(|rest| rest.trim_start().starts_with('='));
        if !is_robot {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// Loads a scenario from its text. `file` names it in errors; `base` is the directory
/// relative robot paths start from. With `force_robot` (the built-in motions, or the user
/// gave `--robot`) the scenario runs on `robot` whatever file it names; otherwise on the
/// robot file it names, or the built-in arm.
pub(crate) fn load_str(
    text: &str,
    file: &str,
    base: &Path,
    robot: &Robot,
    force_robot: bool,
) -> Result<Loaded> {
    let sc = if force_robot {
        rpr_traj::Scenario::from_toml_str_named(&strip_robot_line(text), file, base)
    } else {
        rpr_traj::Scenario::from_toml_str_named(text, file, base)
    }
    .map_err(traj_err)?;
    let robot = if force_robot { robot.clone() } else { sc.robot.clone() };
    let name =
        Path::new(file).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| file.into());
    Ok(Loaded { name, title: sc.name.clone(), robot, traj: sc.trajectory })
}

/// Loads a scenario file; the warnings of the robot file it names (see
/// [`rpr_dh::Robot::warnings`]) go to `warn`, one `rpr: warning: ...` line each.
pub fn load_file(
    path: &Path,
    robot: &Robot,
    force_robot: bool,
    warn: &mut dyn std::io::Write,
) -> Result<Loaded> {
    let text = rpr_dh::input::read_text(path).map_err(|source| CliError::ReadFile {
        what: "scenario file",
        path: path.to_path_buf(),
        source,
    })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let loaded = load_str(&text, &path.display().to_string(), &base, robot, force_robot)?;
    if !force_robot {
        for w in loaded.robot.warnings() {
            let _ = writeln!(warn, "rpr: {w}");
        }
    }
    Ok(loaded)
}

/// Samples a loaded scenario in one streaming pass into [`MotionData`] (exact peaks, figure
/// series decimated to what a figure shows, and the snapshot samples: bounded memory for
/// any sample count, see [`super::data`]).
pub(crate) fn collect(l: &Loaded) -> Result<MotionData> {
    let motion = &l.traj.motion;
    let mut breakpoints = vec![motion.start()];
    breakpoints.extend(motion.breakpoints());
    breakpoints.push(motion.end());
    let mut c = Collector::new(&l.name, &l.title, l.robot.dof(), (motion.start(), motion.end()), breakpoints);
    let sampler = Sampler::new(&l.robot, &l.traj).map_err(traj_err)?;
    // On all cores for long motions; the same samples as the serial sampler, bit for bit.
    // The output gate: no sample with a non-finite number reaches a figure, table or summary.
    let head = crate::commands::traj::header(l.robot.dof());
    let mut row = Vec::with_capacity(head.len());
    let mut failure = None;
    sampler
        .for_each_par(|s| {
            if failure.is_some() {
                return;
            }
            row.clear();
            row.push(s.t);
            row.extend(s.pose.iter().chain(&s.q).chain(&s.qd).chain(&s.qdd).chain(&s.tau));
            match crate::output::gate_row("rpr report", &head, &row) {
                Ok(()) => c.push(s.t, s.pose, &s.q, &s.qd, &s.qdd, &s.tau),
                Err(e) => failure = Some(e),
            }
        })
        .map_err(traj_err)?;
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(c.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_only_the_top_level_robot_key() {
        let t = "name = \"x\"\nrobot = \"../rpr.toml\"\nrobots = 1\n[motion]\nrobot = 2\n";
        // The line is blanked, not removed, so error line numbers still match the file.
        assert_eq!(strip_robot_line(t), "name = \"x\"\n\nrobots = 1\n[motion]\nrobot = 2\n");
    }

    #[test]
    fn builtin_scenarios_load_anywhere() {
        let robot = Robot::report_arm();
        for (name, text) in BUILTIN {
            let l = load_str(text, name, Path::new("/nonexistent"), &robot, true).unwrap();
            let d = collect(&l).unwrap();
            assert!(d.len() > 50, "{name}: {}", d.len());
        }
    }
}
