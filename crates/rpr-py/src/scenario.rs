//! `rpr.load_scenario(path)` and `rpr.Scenario`: a motion of a robot, sampled with exact
//! joint velocities, accelerations and torques (`traj`), and its time-optimal retiming
//! (`retime`), each as a dict of numpy arrays with the columns of `rpr traj`.

use std::ffi::CString;
use std::path::PathBuf;

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rpr_cli::CliError;
use rpr_cli::commands::{retime, traj};
use rpr_cli::report::motions::{self, Loaded, traj_err};

use crate::errors::{argument, from_cli};
use crate::robot::Robot;

/// A scenario: a robot (the file it names, or the report's arm) and a motion of its tool
/// or joints, with a sampling step. Load one with ``rpr.load_scenario(path)``.
#[pyclass(module = "rpr", frozen)]
pub struct Scenario {
    loaded: Loaded,
    file: String,
}

/// Samples as columns: t, x, y, phi (n = 1 each) and q, qd, qdd, tau (n each).
struct Columns {
    n: usize,
    t: Vec<f64>,
    pose: [Vec<f64>; 3],
    joint: [Vec<f64>; 4],
}

impl Columns {
    fn new(n: usize) -> Columns {
        Columns { n, t: Vec::new(), pose: Default::default(), joint: Default::default() }
    }

    /// Adds one row in the column order of `rpr traj` (t, x, y, phi, q.., qd.., qdd.., tau..).
    fn push(&mut self, row: &[f64]) {
        self.t.push(row[0]);
        for (c, &v) in self.pose.iter_mut().zip(&row[1..4]) {
            c.push(v);
        }
        for (p, c) in self.joint.iter_mut().enumerate() {
            c.extend_from_slice(&row[4 + p * self.n..4 + (p + 1) * self.n]);
        }
    }

    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        let count = self.t.len();
        d.set_item("t", PyArray1::from_vec(py, self.t))?;
        for (name, c) in ["x", "y", "phi"].into_iter().zip(self.pose) {
            d.set_item(name, PyArray1::from_vec(py, c))?;
        }
        for (name, c) in ["q", "qd", "qdd", "tau"].into_iter().zip(self.joint) {
            d.set_item(name, PyArray1::from_vec(py, c).reshape([count, self.n])?)?;
        }
        Ok(d)
    }
}

/// One sample as a row of `rpr traj`'s columns.
fn row_of(row: &mut Vec<f64>, t: f64, pose: &[f64; 3], joint: [&[f64]; 4]) {
    row.clear();
    row.push(t);
    row.extend_from_slice(pose);
    for j in joint {
        row.extend_from_slice(j);
    }
}

impl Scenario {
    fn err(&self, e: CliError) -> PyErr {
        from_cli(e.in_file(&self.file))
    }
}

#[pymethods]
impl Scenario {
    /// The scenario's title (its ``name``).
    #[getter]
    fn title(&self) -> &str {
        &self.loaded.title
    }

    /// The file name's stem.
    #[getter]
    fn name(&self) -> &str {
        &self.loaded.name
    }

    /// The robot the scenario runs on.
    #[getter]
    fn robot(&self) -> Robot {
        Robot::new(self.loaded.robot.clone())
    }

    /// The sampling step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.loaded.traj.dt
    }

    /// The motion's duration, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.loaded.traj.motion.end() - self.loaded.traj.motion.start()
    }

    fn __repr__(&self) -> String {
        format!(
            "rpr.Scenario({:?}, file={:?}, robot={:?})",
            self.loaded.title,
            self.file,
            self.loaded.robot.name()
        )
    }

    /// Samples the motion every dt seconds (default: the scenario's dt), as ``rpr traj``:
    /// exact inverse kinematics, qd = J^-1 xdot, qdd = J^-1 (xddot - Jdot qd) and the RNEA
    /// torques tau = M qdd + C qd + G + Ia qdd + b qd + fc sign(qd) (``Robot.rnea``, the
    /// joints' armature and friction included). At a via point where the acceleration
    /// jumps the time appears twice (the values just before and just after).
    ///
    /// Returns a dict of numpy arrays: ``t`` (N,) s; ``x``, ``y`` (N,) m and ``phi`` (N,)
    /// rad, the planar tool pose; ``q``, ``qd``, ``qdd``, ``tau`` (N, n) in rad or m,
    /// rad/s or m/s, rad/s^2 or m/s^2, N m or N. Raises ``rpr.ScenarioError`` (a
    /// singularity, a joint limit, too many samples) or ``rpr.UnreachableError``.
    #[pyo3(signature = (dt=None))]
    fn traj<'py>(&self, py: Python<'py>, dt: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
        let mut t = self.loaded.traj.clone();
        if let Some(dt) = dt {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(argument(format!(
                    "argument `dt`: {dt}: the sampling step must be positive and finite (s)"
                )));
            }
            t.dt = dt;
        }
        let robot = &self.loaded.robot;
        let n = robot.dof();
        let columns = py.detach(|| -> Result<Columns, CliError> {
            let head = traj::header(n);
            let sampler = rpr_traj::Sampler::new(robot, &t).map_err(traj_err)?;
            let mut cols = Columns::new(n);
            let mut row = Vec::with_capacity(head.len());
            let mut refused = None;
            sampler
                .for_each(|s| {
                    if refused.is_some() {
                        return;
                    }
                    row_of(&mut row, s.t, &s.pose, [&s.q, &s.qd, &s.qdd, &s.tau]);
                    match rpr_cli::output::gate_row("rpr traj", &head, &row) {
                        Ok(()) => cols.push(&row),
                        Err(e) => refused = Some(e),
                    }
                })
                .map_err(traj_err)?;
            refused.map_or(Ok(cols), Err)
        });
        columns.map_err(|e| self.err(e))?.into_dict(py)
    }

    /// The time-optimal motion along the scenario's path within every joint's effort and
    /// velocity limits (TOPP-RA on ``stages`` stages), as ``rpr retime``, sampled at the
    /// scenario's dt and at its end.
    ///
    /// Returns the dict of ``traj()`` (``t``, ``x``, ``y``, ``phi``, ``q``, ``qd``,
    /// ``qdd``, ``tau``) plus ``duration`` (the optimal duration, s),
    /// ``original_duration`` (the scenario's, s), ``uniform_duration`` (the best uniform
    /// time scaling of the scenario's motion, s, or None when there is none) and
    /// ``active`` (a list of {"s": (from, to), "limit": "effort" | "velocity" | ...,
    /// "joint": 1-based index or None}: which limit is active along the path s in [0, 1]).
    #[pyo3(signature = (stages=400, max_stages=rpr_traj::retime::MAX_STAGES))]
    fn retime<'py>(&self, py: Python<'py>, stages: usize, max_stages: usize) -> PyResult<Bound<'py, PyDict>> {
        let robot = &self.loaded.robot;
        let tr = &self.loaded.traj;
        let n = robot.dof();
        let done = py.detach(|| -> Result<_, CliError> {
            retime::check_stages(stages, max_stages)?;
            let r = retime::optimal(robot, tr, stages, max_stages)?;
            let original = tr.motion.end() - tr.motion.start();
            let uniform = retime::uniform(robot, tr).ok().map(|u| u.duration);
            let cap = (tr.max_samples, "the scenario's max_samples");
            let head = traj::header(n);
            let mut cols = Columns::new(n);
            let mut row = Vec::with_capacity(head.len());
            rpr_cli::output::gate_row(
                "rpr retime",
                &["optimal duration", "original duration"],
                &[r.duration, original],
            )?;
            retime::for_each_sample(robot, &r, tr.dt, cap.0, cap.1, |s| {
                row_of(&mut row, s.t, &s.pose, [&s.q, &s.qd, &s.qdd, &s.tau]);
                rpr_cli::output::gate_row("rpr retime", &head, &row)?;
                cols.push(&row);
                Ok(())
            })?;
            let active: Vec<(f64, f64, &'static str, Option<usize>)> = retime::active_runs(&r)
                .iter()
                .map(|(a, b, c)| (*a, *b, c.name(), c.joint().map(|j| j + 1)))
                .collect();
            Ok((cols, r.duration, original, uniform, active))
        });
        let (cols, duration, original, uniform, active) = done.map_err(|e| self.err(e))?;
        let d = cols.into_dict(py)?;
        d.set_item("duration", duration)?;
        d.set_item("original_duration", original)?;
        d.set_item("uniform_duration", uniform)?;
        let runs = active
            .into_iter()
            .map(|(a, b, limit, joint)| {
                let run = PyDict::new(py);
                run.set_item("s", (a, b))?;
                run.set_item("limit", limit)?;
                run.set_item("joint", joint)?;
                Ok(run)
            })
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("active", runs)?;
        Ok(d)
    }
}

/// Loads a scenario file (TOML): its motion and the robot file it names (relative to the
/// scenario's directory), or the report's arm when it names none. Raises
/// ``rpr.ScenarioError`` naming the file and field when the file cannot be read or is
/// invalid, ``rpr.RobotFileError`` for the robot file it names. The robot file's
/// warnings are issued as ``UserWarning``.
#[pyfunction]
pub fn load_scenario(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
    let mut warnings: Vec<u8> = Vec::new();
    let loaded =
        motions::load_file(&path, &rpr_dh::Robot::report_arm(), false, &mut warnings).map_err(from_cli)?;
    for line in String::from_utf8_lossy(&warnings).lines() {
        let text = CString::new(line.trim_start_matches("rpr: ").replace('\0', " ")).unwrap_or_default();
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 1)?;
    }
    Ok(Scenario { loaded, file: path.display().to_string() })
}
