//! The command-line grammar (clap derive): global options and one struct per command.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::output::Format;

const EXAMPLES: &str = "\
Examples:
  rpr report                                  the ME-452 case study -> ./rpr-report/ (index.html, summary.md, SVGs)
  rpr fk --q 0,2,0                            tool pose at theta1 = 0, d2 = 2 m, theta3 = 0
  rpr ik --pose 1.5,2.0,pi/2 --all            every closed-form branch for (x, y, phi)
  rpr jacobian --q=-0.5,1,2 --format json     J, J6, det, manipulability (negative values work)
  rpr dynamics --q 0.3,2,0.1 --qd 0.1,0.2,0.3 --qdd 0,0,0
  rpr traj configs/scenarios/pick-place.toml --format csv > samples.csv
  rpr --robot my_arm.toml workspace --out ws.svg
  rpr retime configs/scenarios/pick-place.toml  the time-optimal motion along the same path
  rpr export urdf > rpr.urdf                  the arm for ROS / Pinocchio (mjcf: MuJoCo)
  rpr import urdf arm.urdf > arm.toml         a URDF chain (--tip LINK in a tree) as a robot file

Angles accept expressions: pi/2, -3*pi/4, 90deg. Exit status: 0 success, 2 bad input, 1 other errors.";

/// rpr — kinematics, dynamics and trajectories of serial robot arms from a DH table.
#[derive(Debug, Parser)]
#[command(name = "rpr", version, about, long_about = None, after_help = EXAMPLES, propagate_version = true)]
pub struct Cli {
    /// The robot file (TOML); the default is the ME-452 report's RPR arm (configs/rpr.toml, built in).
    #[arg(long, global = true, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Output format: table for people, json or csv for programs.
    #[arg(long, global = true, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Forward kinematics: the tool pose and every joint frame at q.
    #[command(
        after_help = "Example:\n  rpr fk --q 0,2,0\n  -> position (1.6, -2, 0) m, phi 0 rad on the report's arm.\n\nJSON keys: q, position, phi (planar arms), rpy, T, frames."
    )]
    Fk(FkArgs),
    /// Inverse kinematics: joint vectors that reach a pose (closed form for the RPR arm, numeric otherwise).
    #[command(
        after_help = "Examples:\n  rpr ik --pose 1.5,2.0,pi/2 --all       x, y (m), phi (rad) of a planar arm, every branch\n  rpr ik --pose 0.5,0.2,0.3,0,0,pi/2      x, y, z, roll, pitch, yaw of a spatial arm (R = Rz(yaw) Ry(pitch) Rx(roll))\n  rpr ik --position 1.5,2.0,0             position only\n\nJSON keys: solutions [{q, branch, within_limits, residual}]."
    )]
    Ik(IkArgs),
    /// The Jacobians at q: planar (x, y, phi) rows, the geometric 6xN, det, manipulability.
    #[command(
        after_help = "Example:\n  rpr jacobian --q 0,2,0 --format json\n\nJSON keys: J, J6, det, manipulability, singular."
    )]
    Jacobian(QArgs),
    /// Inverse dynamics: tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd), with M, C, V = C qd and G
    /// (M with the joints' armature, F = b qd + fc sign(qd) their friction).
    #[command(
        after_help = "Example:\n  rpr dynamics --q 1.815985,1.746425,-0.245189 --qd 0,0,0 --qdd 0.1,0,0\n\nJSON keys: tau, M, C, V, G, and F for a robot with armature or friction. Units: N m (revolute), N (prismatic)."
    )]
    Dynamics(DynamicsArgs),
    /// Forward dynamics: qdd = M(q)^-1 (tau - C(q, qd) qd - G(q) - F(qd)) (M with the armature).
    #[command(after_help = "Example:\n  rpr forward --q 0,2,0 --qd 0,0,0 --tau 0,0,0\n\nJSON keys: qdd.")]
    Forward(ForwardArgs),
    /// Samples a scenario's trajectory: pose, q, qd, qdd and torques per time step (streamed).
    #[command(
        after_help = "Example:\n  rpr traj configs/scenarios/pick-place.toml --format csv\n\nCSV header: t,x,y,phi,q1..qN,qd1..qdN,qdd1..qddN,tau1..tauN (one row per sample).\nA limits summary (peak |tau| and |qd| per joint against the limits) goes to stderr."
    )]
    Traj(TrajArgs),
    /// Simulates a scenario with forward dynamics: planned (feed-forward) torques or a computed-torque controller.
    #[command(
        after_help = "Examples:\n  rpr simulate configs/scenarios/pick-place.toml --format csv\n  rpr simulate configs/scenarios/pick-place.toml --controller ct --kp 100 --kd 20\n\nPrints the simulated states; the tracking error summary goes to stderr (and into the JSON)."
    )]
    Simulate(SimulateArgs),
    /// The reachable workspace: area, bounds, and an SVG figure.
    #[command(
        after_help = "Example:\n  rpr workspace --out workspace.svg\n  rpr workspace --phi 0,pi/2 --resolution 256 --format json\n\nJSON keys: reachable and dexterous {area, bounds, cell, cells, samples, boundary_loops}, phis."
    )]
    Workspace(WorkspaceArgs),
    /// The whole ME-452 case study: every figure as SVG, animations, index.html and summary.md.
    #[command(
        after_help = "Examples:\n  rpr report                         the report's three motions -> ./rpr-report/\n  rpr report my-motion.toml --out out/\n\nOpen rpr-report/index.html in a browser; summary.md holds the key numbers and\nthe list of the ME-452 report's errors with the size of each."
    )]
    Report(ReportArgs),
    /// The robot as a URDF (ROS, Pinocchio, RViz) or MJCF (MuJoCo) model.
    #[command(
        after_help = "Examples:\n  rpr export urdf > rpr.urdf                    the built-in arm as URDF\n  rpr --robot my_arm.toml export mjcf --out my_arm.xml\n\nURDF has no gravity: the robot's gravity goes into an <rpr gravity=\"...\"/> element that URDF\nreaders ignore (set it in your tool); MJCF carries it in <option gravity=\"...\"/>. See docs/interop.md."
    )]
    Export(ExportArgs),
    /// A URDF chain (of a serial arm or of a tree, to a tip link) as an rpr robot file (TOML).
    #[command(
        after_help = "Examples:\n  rpr import urdf arm.urdf > arm.toml\n  rpr import urdf panda.urdf --tip panda_hand --out panda.toml && rpr --robot panda.toml fk --q 0,0,0,-1.5,0,1.5,0.8\n\nThe chain runs from the root link to --tip (default: the chain with the most movable joints;\nwhen several tie, the error lists the candidate tips). Joints off the chain are locked at 0 and\ntheir links' mass is added to the chain link they hang from; fixed joints are merged. The joints\nare DH rows when the chain is a DH chain, else origin/axis joints with the URDF's numbers.\nA summary goes to stderr. Bad input exits with status 2, naming the file, line and joint.\nSee docs/interop.md."
    )]
    Import(ImportArgs),
    /// The time-optimal motion along a scenario's path (TOPP-RA) within the effort and velocity limits.
    #[command(
        after_help = "Examples:\n  rpr retime configs/scenarios/pick-place.toml --format csv > fast.csv\n  rpr retime configs/scenarios/pick-place.toml --stages 800 --out fast.csv --format csv\n\nThe summary (optimal duration, the scenario's own duration, the best uniform time scaling, and\nwhich limit is active along the path s in [0, 1]) goes to stderr, or to stdout with --out.\nSamples: t,x,y,phi,q1..qN,qd1..qdN,qdd1..qddN,tau1..tauN (as `rpr traj`), at the scenario's dt.\nA path no motion can follow within the limits exits with status 2, naming s and the joint."
    )]
    Retime(RetimeArgs),
    /// The equations of motion in closed form: FK, J, M, C, V, G, tau, as LaTeX, plain infix (JSON) or Rust.
    #[command(after_help = crate::commands::derive::AFTER_HELP)]
    Derive(DeriveArgs),
    /// Identifies the base inertial parameters from measured samples (weighted least squares) and writes the robot file.
    #[command(after_help = IDENTIFY_HELP)]
    Identify(IdentifyArgs),
    /// An exciting trajectory for identification: a Fourier series per joint within the limits, as a scenario.
    #[command(after_help = EXCITE_HELP)]
    Excite(ExciteArgs),
}

const IDENTIFY_HELP: &str = "\
Examples:
  rpr --robot arm.toml excite --out excite.toml
  rpr simulate excite.toml --controller ct --format csv > data.csv
  rpr --robot arm.toml identify data.csv --out identified.toml --physical

DATA.csv has the columns of `rpr traj` / `rpr simulate` (by name): q1..qN, qd1..qdN,
qdd1..qddN, tau1..tauN; with --filter only t, q1..qN and tau1..tauN (qd and qdd are the
exact derivatives of a zero-phase smoothing spline of q, cutoff --cutoff Hz).
Prints each base parameter (a combination of standard parameters such as m2 + m3) with its
estimate, standard deviation and the --robot file's value, the condition number and the
residual torque RMS per joint. JSON keys: samples, base_parameters [{name, value, std, prior}],
condition, condition_unweighted, residual_rms, tau_rms, sigma, weighted_sigma, joint_terms,
physical, out.";

const EXCITE_HELP: &str = "\
Examples:
  rpr --robot configs/puma560.toml excite --duration 10 --harmonics 5 --out excite.toml
  rpr excite --format csv > samples.csv          exact samples (t, q, qd, qdd, tau) of the series

The scenario is a joint-space C2 spline through the series sampled at 50 K points per period
(`rpr traj`, `rpr simulate` run it); the series' coefficients and its condition number are in
its comments. A summary (condition number, peaks against the limits) goes to stderr.";

/// Arguments of `rpr identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// The samples (CSV with a header; the columns of `rpr traj` / `rpr simulate`).
    #[arg(value_name = "DATA.csv")]
    pub data: PathBuf,
    /// Write the robot file with the identified parameters here (atomically).
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// Identify viscous and Coulomb friction per joint too (written to --out as `friction`; without it they are held at the robot file's values).
    #[arg(long)]
    pub friction: bool,
    /// Identify the motor (armature) inertia per joint too (written to --out as `armature`; without it held at the robot file's value).
    #[arg(long)]
    pub armature: bool,
    /// Derive qd and qdd from t and q (zero-phase smoothing spline); qd and qdd columns may be missing.
    #[arg(long)]
    pub filter: bool,
    /// Cutoff of --filter, Hz (the response is 1/2 there).
    #[arg(long, value_name = "HZ", default_value_t = 10.0, allow_hyphen_values = true)]
    pub cutoff: f64,
    /// Project the parameters onto physically consistent ones before writing them.
    #[arg(long)]
    pub physical: bool,
    /// Print the time of each stage (reading, QR, writing) to stderr.
    #[arg(long, visible_alias = "verbose")]
    pub stats: bool,
}

/// Arguments of `rpr excite`.
#[derive(Debug, Args)]
pub struct ExciteArgs {
    /// The period T of the series (and the scenario's duration), s.
    #[arg(long, value_name = "T", default_value_t = 10.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// Harmonics K per joint (base frequency 1/T).
    #[arg(long, value_name = "K", default_value_t = 5)]
    pub harmonics: usize,
    /// Seed of the random restarts (the result is the same for the same seed).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Random restarts of the search.
    #[arg(long, default_value_t = 4)]
    pub restarts: usize,
    /// Condition-number evaluations per restart.
    #[arg(long, default_value_t = 600)]
    pub evaluations: usize,
    /// Grid times over the period at which the condition number and the limits are evaluated.
    #[arg(long, default_value_t = 200)]
    pub grid: usize,
    /// Sampling step of the scenario written, s.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.01, allow_hyphen_values = true)]
    pub dt: f64,
    /// Design for friction identification too (viscous and Coulomb base parameters).
    #[arg(long)]
    pub friction: bool,
    /// Write the scenario (or, with --format csv, the samples) here (atomically).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// The model formats of `rpr export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// URDF (ROS, RViz, MoveIt, Pinocchio, Gazebo).
    Urdf,
    /// MJCF (MuJoCo).
    Mjcf,
}

/// Arguments of `rpr export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The model format: urdf or mjcf.
    #[arg(value_enum, value_name = "FORMAT")]
    pub model: ExportFormat,
    /// Write the model to this file (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// The formats `rpr import` reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ImportFormat {
    /// URDF: a tree of revolute, continuous, prismatic and fixed joints (one chain is imported).
    Urdf,
}

/// Arguments of `rpr import`.
#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The model format: urdf.
    #[arg(value_enum, value_name = "FORMAT")]
    pub model: ImportFormat,
    /// The model file.
    pub file: PathBuf,
    /// The link that ends the chain (its frame is the tool); default: the end of the chain
    /// with the most movable joints.
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Write the robot file (TOML) here (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Arguments of `rpr retime`.
#[derive(Debug, Args)]
pub struct RetimeArgs {
    /// The scenario file (TOML); its motion's path is retimed.
    pub scenario: PathBuf,
    /// Number of stages of the s grid (more: closer to the true optimum, slower).
    #[arg(long, value_name = "N", default_value_t = 400)]
    pub stages: usize,
    /// Cap on --stages (memory grows by about 0.7 kB per stage for a 3-joint arm).
    #[arg(long, value_name = "N", default_value_t = rpr_traj::retime::MAX_STAGES)]
    pub max_stages: usize,
    /// Write the samples to this file (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `--q` alone.
#[derive(Debug, Args)]
pub struct QArgs {
    /// Joint values, comma-separated (rad for revolute joints, m for prismatic), e.g. 0,2,0 or -0.5,pi/2,1.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
}

/// Arguments of `rpr fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    /// Joint values, comma-separated (rad for revolute joints, m for prismatic), e.g. 0,2,0.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
}

/// Arguments of `rpr ik`.
#[derive(Debug, Args)]
#[group(required = true, multiple = false)]
pub struct IkTarget {
    /// Target pose: x,y,phi (planar arms; m, m, rad) or x,y,z,roll,pitch,yaw (spatial; m and rad).
    #[arg(long, value_name = "POSE", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// Target position only: x,y,z (m).
    #[arg(long, value_name = "XYZ", allow_hyphen_values = true)]
    pub position: Option<String>,
}

/// Arguments of `rpr ik`.
#[derive(Debug, Args)]
pub struct IkArgs {
    /// The target.
    #[command(flatten)]
    pub target: IkTarget,
    /// Print every solution (each closed-form branch), not only the first within the limits.
    #[arg(long)]
    pub all: bool,
    /// Starting guess for the numeric solver (joint values, comma-separated).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub seed: Option<String>,
}

/// Arguments of `rpr dynamics`.
#[derive(Debug, Args)]
pub struct DynamicsArgs {
    /// Joint positions (rad or m).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
    /// Joint velocities (rad/s or m/s); zeros when omitted.
    #[arg(long, value_name = "QD", allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Joint accelerations (rad/s^2 or m/s^2); zeros when omitted.
    #[arg(long, value_name = "QDD", allow_hyphen_values = true)]
    pub qdd: Option<String>,
}

/// Arguments of `rpr forward`.
#[derive(Debug, Args)]
pub struct ForwardArgs {
    /// Joint positions (rad or m).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: String,
    /// Joint velocities; zeros when omitted.
    #[arg(long, value_name = "QD", allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Joint torques (N m) or forces (N); zeros when omitted.
    #[arg(long, value_name = "TAU", allow_hyphen_values = true)]
    pub tau: Option<String>,
}

/// Arguments of `rpr traj`.
#[derive(Debug, Args)]
pub struct TrajArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Sampling step in seconds (overrides the scenario's dt).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub dt: Option<f64>,
}

/// The controller of `rpr simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Controller {
    /// Apply the planned (inverse-dynamics) torques open loop.
    Ff,
    /// Computed torque: tau = M (qdd_ref + Kd e_dot + Kp e) + C qd + G.
    Ct,
}

/// Arguments of `rpr simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// The controller.
    #[arg(long, value_enum, default_value_t = Controller::Ff)]
    pub controller: Controller,
    /// Proportional gain of the computed-torque controller, 1/s^2.
    #[arg(long, default_value_t = 100.0, allow_hyphen_values = true)]
    pub kp: f64,
    /// Derivative gain of the computed-torque controller, 1/s.
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub kd: f64,
    /// Integration step, s.
    #[arg(long, value_name = "SECONDS", default_value_t = 1e-3, allow_hyphen_values = true)]
    pub step: f64,
}

/// Arguments of `rpr workspace`.
#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// Write the workspace figure (SVG) to this file.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Grid cells along the longer side of the bounding box.
    #[arg(long, default_value_t = 128)]
    pub resolution: usize,
    /// Cap on the joint samples of the sweep (past it the joint steps grow; an arm that needs
    /// more than this even at two values per joint, 2^joints, is refused).
    #[arg(long, value_name = "N", default_value_t = 20_000_000)]
    pub max_samples: usize,
    /// Tool angles of the dexterous workspace (rad, comma-separated); default k pi/4.
    #[arg(long, value_name = "PHIS", allow_hyphen_values = true)]
    pub phi: Option<String>,
}

/// Arguments of `rpr report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Scenario files to run; the report's three motions (fk-sweep, ik-circle, pick-place) when none.
    pub scenarios: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "rpr-report")]
    pub out: PathBuf,
    /// Write into DIR even if it holds files that rpr did not write (not in its .rpr-manifest).
    #[arg(long)]
    pub force: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn grammar_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn negative_vectors_parse_both_ways() {
        for args in [["rpr", "fk", "--q", "-0.5,1,2"], ["rpr", "fk", "--q=-0.5,1,2", ""]] {
            let args: Vec<&str> = args.into_iter().filter(|a| !a.is_empty()).collect();
            let cli = Cli::try_parse_from(args).unwrap();
            match cli.command {
                Command::Fk(a) => assert_eq!(a.q, "-0.5,1,2"),
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn global_options_anywhere() {
        let cli = Cli::try_parse_from(["rpr", "jacobian", "--q", "0,2,0", "--format", "json"]).unwrap();
        assert_eq!(cli.format, Format::Json);
        let cli = Cli::try_parse_from(["rpr", "--robot", "x.toml", "fk", "--q", "0,2,0"]).unwrap();
        assert_eq!(cli.robot.unwrap(), PathBuf::from("x.toml"));
        assert!(Cli::try_parse_from(["rpr", "ik"]).is_err());
        assert!(Cli::try_parse_from(["rpr", "ik", "--pose", "1,2,3", "--position", "1,2,3"]).is_err());
    }
}

/// What `rpr derive` prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DeriveFormat {
    /// Markdown with LaTeX math blocks (for people; the default).
    Markdown,
    /// A standalone LaTeX snippet.
    Latex,
    /// JSON: every entry a string in the plain infix grammar (SymPy, Mathematica).
    Json,
    /// A self-contained Rust module: tau, mass_matrix, coriolis, velocity_terms, gravity.
    Rust,
}

/// The form `rpr derive` gives the equations in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DeriveForm {
    /// Every entry expanded in closed form (Lagrange's equations).
    Expanded,
    /// The customised Newton-Euler form: a sequence of named intermediates, then tau.
    NewtonEuler,
}

/// Arguments of `rpr derive`.
#[derive(Debug, Args)]
pub struct DeriveArgs {
    /// The quantities, comma-separated: fk, J, M, C, V, G, tau (default fk,M,C,V,G).
    #[arg(long, value_name = "LIST", default_value = "fk,M,C,V,G")]
    pub what: String,
    /// Output: markdown (default), latex, json or rust. Written `--format`, like every command's.
    #[arg(long = "derive-format", value_enum, value_name = "FORMAT")]
    pub derive_format: Option<DeriveFormat>,
    /// Substitute the robot file's numbers for the parameter symbols.
    #[arg(long)]
    pub numeric: bool,
    /// Print the operation counts (multiplications, additions, sin_cos calls) per evaluation of the generated Rust functions instead.
    #[arg(long)]
    pub stats: bool,
    /// With --format rust: the baseline build only, no `unsafe` (for a crate under
    /// #![forbid(unsafe_code)]). By default the module also carries an AVX2 + FMA build of
    /// each function, which it runs on x86-64 CPUs that have both.
    #[arg(long)]
    pub portable: bool,
    /// The form: expanded (Lagrange, closed form) or newton-euler (Khalil's customised
    /// Newton-Euler sequence). Default: newton-euler for more than 3 joints, else expanded.
    #[arg(long, value_enum, value_name = "FORM")]
    pub form: Option<DeriveForm>,
    /// The robot file (set from the global `--robot`).
    #[arg(skip)]
    pub robot_file: Option<PathBuf>,
}
