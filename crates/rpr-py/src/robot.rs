//! `rpr.Robot`: a robot model with its kinematics and dynamics, one state at a time or in
//! batches.

use std::ffi::CString;
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

use numpy::{PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use rpr_cli::CliError;
use rpr_dh::JointKind;

use crate::arrays::{mat_out, pose_rows, vec_out, vector};
use crate::batch;
use crate::errors::{self, argument, from_cli};

/// Locks a scratch `KinData` or `DynData`; a panic elsewhere never leaves it unusable (every call overwrites it).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// A serial robot arm of revolute and prismatic joints (either DH convention, or joints
/// placed the URDF way), with its links' masses and inertias, joint limits and gravity.
///
/// Build one with ``Robot.from_toml(path)``, ``Robot.from_urdf(path, tip=None)`` or
/// ``Robot.report_arm()``. Units are SI throughout: joint positions in rad (revolute) or
/// m (prismatic), velocities in rad/s or m/s, accelerations in rad/s^2 or m/s^2, torques
/// in N m and forces in N. Joint vectors have shape (n,), batches of states (N, n).
///
/// Single calls accept numpy arrays, lists or tuples; float64 arrays are read in place
/// and must be C-contiguous. Batch calls (``*_batch``) take (N, n) arrays, release the
/// GIL and run on every core.
///
/// Besides the rigid links, each joint may have a drive (the robot file's ``armature`` and
/// ``friction = { viscous, coulomb }``, 0 by default): the rotor inertia Ia reflected to
/// the joint (kg m^2 or kg), viscous friction b (N m s/rad or N s/m) and Coulomb friction
/// fc (N m or N). ``rnea``, ``forward_dynamics`` and their batches include all three,
/// ``crba`` adds Ia to the diagonal, ``joint_friction`` is b qd + fc sign(qd) alone, and
/// ``coriolis`` and ``gravity`` are the rigid links' only:
///
///     tau = (M(q) + diag(Ia)) qdd + C(q, qd) qd + G(q) + b qd + fc sign(qd),  sign(0) = 0
#[pyclass(module = "rpr", frozen)]
pub struct Robot {
    pub(crate) robot: rpr_dh::Robot,
    kin: Mutex<rpr_kin::KinData>,
    dynamics: Mutex<rpr_dyn::DynData>,
}

impl Robot {
    /// Wraps a robot, with fresh scratch data.
    pub fn new(robot: rpr_dh::Robot) -> Robot {
        Robot {
            kin: Mutex::new(rpr_kin::KinData::new(&robot)),
            dynamics: Mutex::new(rpr_dyn::DynData::new(&robot)),
            robot,
        }
    }

    /// The robot file's warnings (a broken triangle inequality, ...) as Python warnings.
    fn warn(&self, py: Python<'_>) -> PyResult<()> {
        for w in self.robot.warnings() {
            let text = CString::new(w.replace('\0', " ")).unwrap_or_default();
            PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 2)?;
        }
        Ok(())
    }

    fn n(&self) -> usize {
        self.robot.dof()
    }

    /// One value per joint, base first, as a new array of shape (n,).
    fn per_joint<'py>(
        &self,
        py: Python<'py>,
        value: impl Fn(&rpr_dh::Joint) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.robot.joints().iter().map(value))
    }

    /// A per-joint vector of the state (q, qd) by `f` (`rpr_dyn::velocity_terms`,
    /// `nonlinear_effects`), the arguments checked and named as `q` and `qd`.
    fn of_state<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        f: StateFn,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd) = (vector(q, "q", self.n())?, vector(qd, "qd", self.n())?);
        let mut ws = lock(&self.dynamics);
        let out = f(&self.robot, &mut ws, q.as_slice(), qd.as_slice()).map_err(errors::dynamics)?;
        Ok(vec_out(py, out))
    }
}

/// An allocation-free rpr-dyn function of (q, qd) with one value per joint.
type StateFn = for<'w> fn(
    &rpr_dh::Robot,
    &'w mut rpr_dyn::DynData,
    &[f64],
    &[f64],
) -> Result<&'w [f64], rpr_dyn::DynError>;

#[pymethods]
impl Robot {
    /// Loads a robot file (TOML, v1; see the README of rpr). Raises ``rpr.RobotFileError``
    /// naming the file, line, column, joint, field, value and rule when the file cannot be
    /// read or is invalid. A file that loads with warnings (an inertia breaking the
    /// triangle inequality) issues one ``UserWarning`` each.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Robot> {
        let robot = rpr_dh::Robot::from_toml_file(&path).map_err(|e| from_cli(CliError::Robot(e)))?;
        let r = Robot::new(robot);
        r.warn(py)?;
        Ok(r)
    }

    /// Imports the serial chain of a URDF from its root link to the link ``tip`` (by
    /// default the chain with the most movable joints), as ``rpr import urdf FILE --tip
    /// LINK`` does: fixed joints are merged, other branches dropped. Raises
    /// ``rpr.RobotFileError`` when the file cannot be read, is not a URDF, or has no such
    /// chain.
    #[staticmethod]
    #[pyo3(signature = (path, tip=None))]
    fn from_urdf(py: Python<'_>, path: PathBuf, tip: Option<&str>) -> PyResult<Robot> {
        let text = rpr_dh::input::read_text(&path).map_err(|source| {
            from_cli(CliError::ReadFile { what: "URDF file", path: path.clone(), source })
        })?;
        let import = rpr_dh::import_urdf(&text, &path.display().to_string(), tip)
            .map_err(|e| errors::RobotFileError::new_err(e.to_string()))?;
        let r = Robot::new(import.robot);
        r.warn(py)?;
        Ok(r)
    }

    /// The case study's 3-DOF planar RPR arm (configs/rpr.toml): q = (theta1 rad, d2 m,
    /// theta3 rad), l1 = l3 = 0.8 m, three 1 kg links, gravity 9.81 m/s^2 along -y.
    #[staticmethod]
    fn report_arm() -> Robot {
        Robot::new(rpr_dh::Robot::report_arm())
    }

    /// The robot's name (the file's ``name``).
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// The number of joints n.
    #[getter]
    fn dof(&self) -> usize {
        self.n()
    }

    /// The joint names, base first.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// The joint kinds, base first: "revolute" or "prismatic".
    #[getter]
    fn joint_kinds(&self) -> Vec<&'static str> {
        self.robot
            .joints()
            .iter()
            .map(|j| if j.kind == JointKind::Revolute { "revolute" } else { "prismatic" })
            .collect()
    }

    /// The position limits, shape (n, 2): lower and upper, rad or m (+-inf when unbounded).
    #[getter]
    fn position_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> =
            self.robot.joints().iter().flat_map(|j| [j.limits.lower, j.limits.upper]).collect();
        PyArray1::from_vec(py, flat).reshape([self.n(), 2])
    }

    /// The velocity limits, shape (n,): rad/s or m/s (inf when unbounded).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, |j| j.limits.velocity)
    }

    /// The effort limits, shape (n,): N m or N (inf when unbounded).
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, |j| j.limits.effort)
    }

    /// The armature Ia, shape (n,): each drive's rotor inertia reflected to its joint,
    /// kg m^2 (revolute) or kg (prismatic); the file's ``armature``, 0 when absent. It adds
    /// Ia qdd to ``rnea`` and diag(Ia) to ``crba``.
    #[getter]
    fn armature<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, |j| j.armature)
    }

    /// The viscous friction coefficients b, shape (n,): N m s/rad (revolute) or N s/m
    /// (prismatic); the file's ``friction.viscous``, 0 when absent.
    #[getter]
    fn viscous_friction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, |j| j.friction.viscous)
    }

    /// The Coulomb friction levels fc, shape (n,): N m (revolute) or N (prismatic); the
    /// file's ``friction.coulomb``, 0 when absent.
    #[getter]
    fn coulomb_friction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, |j| j.friction.coulomb)
    }

    /// The gravity acceleration in the world frame, shape (3,), m/s^2.
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = self.robot.gravity();
        vec_out(py, &[g.x, g.y, g.z])
    }

    /// True when every joint axis is parallel to the base z axis (a planar arm: IK takes
    /// poses (x, y, phi)).
    #[getter]
    fn is_planar(&self) -> bool {
        self.robot.is_planar()
    }

    /// The warnings the robot file loaded with (also issued as ``UserWarning``).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.robot.warnings().to_vec()
    }

    /// The robot as a robot file (TOML text), as ``rpr import urdf`` writes it.
    fn to_toml(&self) -> String {
        self.robot.to_toml_string()
    }

    fn __repr__(&self) -> String {
        format!("rpr.Robot({:?}, dof={}, joints={:?})", self.robot.name(), self.n(), self.joint_names())
    }

    /// Forward kinematics: the tool pose T(world, tool)(q) as a 4x4 homogeneous matrix
    /// (rotation block: the tool's x, y, z axes in the world frame; last column: its
    /// position, m).
    ///
    /// q: shape (n,), rad or m. Returns an ndarray of shape (4, 4).
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector(q, "q", self.n())?;
        let mut ws = lock(&self.kin);
        let t = rpr_kin::tool_pose(&self.robot, &mut ws, q.as_slice()).map_err(errors::kin)?;
        PyArray1::from_slice(py, &pose_rows(&t)).reshape([4, 4])
    }

    /// Every joint frame: ``frames(q)[i]`` is T(world, i+1)(q), the 4x4 pose of joint
    /// i+1's frame (positions in m), for i = 0 .. n-1; the tool is ``fk(q)``.
    ///
    /// q: shape (n,), rad or m. Returns an ndarray of shape (n, 4, 4).
    fn frames<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let q = vector(q, "q", self.n())?;
        let n = self.n();
        let mut ws = lock(&self.kin);
        let frames = rpr_kin::forward_kinematics(&self.robot, &mut ws, q.as_slice()).map_err(errors::kin)?;
        let flat: Vec<f64> = frames[..n].iter().flat_map(pose_rows).collect();
        PyArray1::from_vec(py, flat).reshape([n, 4, 4])
    }

    /// The geometric Jacobian J(q), shape (6, n), in the world frame: rows 0-2 map joint
    /// rates to the tool's linear velocity (v = J[:3] qd, m/s), rows 3-5 to its angular
    /// velocity (w = J[3:] qd, rad/s). Column i is z_i x (p_tool - p_i) over z_i for a
    /// revolute joint, z_i over 0 for a prismatic one.
    ///
    /// q: shape (n,), rad or m.
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector(q, "q", self.n())?;
        let mut ws = lock(&self.kin);
        let j = rpr_kin::jacobian(&self.robot, &mut ws, q.as_slice()).map_err(errors::kin)?;
        Ok(mat_out(py, &nalgebra::DMatrix::from_column_slice(6, self.n(), j.as_slice())))
    }

    /// The time derivative of the geometric Jacobian, Jdot = dJ/dt (q, qd), shape (6, n),
    /// so that the tool's acceleration is J qdd + Jdot qd (m/s^2 over rad/s^2).
    ///
    /// q: shape (n,), rad or m; qd: shape (n,), rad/s or m/s.
    fn jacobian_dot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (q, qd) = (vector(q, "q", self.n())?, vector(qd, "qd", self.n())?);
        let mut ws = lock(&self.kin);
        let j =
            rpr_kin::jacobian_dot(&self.robot, &mut ws, q.as_slice(), qd.as_slice()).map_err(errors::kin)?;
        Ok(mat_out(py, &nalgebra::DMatrix::from_column_slice(6, self.n(), j.as_slice())))
    }

    /// Inverse kinematics, as ``rpr ik``: the closed form with every branch for RPR arms
    /// and planar targets, the numeric solver otherwise.
    ///
    /// pose: (x, y, phi) for a planar arm (m, m, rad); (x, y, z, roll, pitch, yaw) with
    /// URDF's rpy, R = Rz(yaw) Ry(pitch) Rx(roll) (m, rad); or a 4x4 homogeneous matrix.
    /// all: every solution (True), or only the first one within the joint position limits
    /// (False). seed: an initial joint vector for the numeric solver.
    ///
    /// Returns a list of ``rpr.IkSolution`` (q, branch, within_limits, residual, method).
    /// Raises ``rpr.UnreachableError`` when no joint vector reaches the pose, or (with
    /// all=False) when only joint vectors outside the position limits do.
    #[pyo3(signature = (pose, all=false, seed=None))]
    fn ik(
        &self,
        py: Python<'_>,
        pose: &Bound<'_, PyAny>,
        all: bool,
        seed: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<IkSolution>> {
        let seed = match seed {
            Some(s) => Some(vector(s, "seed", self.n())?.as_slice().to_vec()),
            None => None,
        };
        let (target, target_json) = ik_target(py, &self.robot, pose)?;
        let (v, any_within) =
            rpr_cli::commands::ik::ik_json(&self.robot, &target, target_json.clone(), all, seed)
                .map_err(from_cli)?;
        if !any_within && !all {
            return Err(from_cli(rpr_cli::commands::ik::outside_limits(&self.robot, &target_json, &v)));
        }
        let method = v["method"].as_str().unwrap_or("").to_string();
        let solutions = v["solutions"].as_array().cloned().unwrap_or_default();
        solutions
            .iter()
            .map(|s| {
                let q: Vec<f64> =
                    s["q"].as_array().into_iter().flatten().filter_map(|x| x.as_f64()).collect();
                Ok(IkSolution {
                    q: PyArray1::from_vec(py, q).unbind(),
                    branch: s["branch"].as_str().unwrap_or("").to_string(),
                    within_limits: s["within_limits"].as_bool().unwrap_or(false),
                    residual: s["residual"].as_f64().unwrap_or(f64::NAN),
                    method: method.clone(),
                })
            })
            .collect()
    }

    /// Inverse dynamics by the recursive Newton-Euler algorithm, the joints' drive terms
    /// included:
    ///
    ///     tau = M(q) qdd + C(q, qd) qd + G(q) + Ia qdd + b qd + fc sign(qd)
    ///
    /// with M, C, G the rigid links' (``crba`` without the armature, ``coriolis``,
    /// ``gravity``), Ia = ``armature`` (kg m^2 or kg), b = ``viscous_friction`` (N m s/rad
    /// or N s/m), fc = ``coulomb_friction`` (N m or N), elementwise, and sign(0) = 0; so
    /// rnea = crba(q) qdd + coriolis(q, qd) qd + gravity(q) + joint_friction(qd).
    ///
    /// q: shape (n,), rad or m; qd: shape (n,), rad/s or m/s; qdd: shape (n,), rad/s^2
    /// or m/s^2. Returns tau, shape (n,): joint torques in N m (revolute) and forces in N
    /// (prismatic). Gravity is the robot file's gravity acceleration (m/s^2), entering as
    /// a base acceleration -g. Allocation-free in Rust; see ``rnea_batch`` for many states.
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n();
        let (q, qd, qdd) = (vector(q, "q", n)?, vector(qd, "qd", n)?, vector(qdd, "qdd", n)?);
        let mut ws = lock(&self.dynamics);
        let tau = rpr_dyn::rnea(&self.robot, &mut ws, q.as_slice(), qd.as_slice(), qdd.as_slice())
            .map_err(errors::dynamics)?;
        Ok(vec_out(py, tau))
    }

    /// The joint-space mass (inertia) matrix with the armature, M(q) + diag(Ia), by the
    /// composite-rigid-body algorithm (M the rigid links', Ia = ``armature``): symmetric
    /// positive (semi-)definite, with kinetic energy T = qd^T (M(q) + diag(Ia)) qd / 2 (the
    /// rotors' included). It is the matrix of qdd in ``rnea`` and the one
    /// ``forward_dynamics`` inverts.
    ///
    /// q: shape (n,), rad or m. Returns an array of shape (n, n): kg m^2 between revolute
    /// joints, kg between prismatic ones, kg m mixed.
    fn crba<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector(q, "q", self.n())?;
        let mut ws = lock(&self.dynamics);
        let m = rpr_dyn::crba(&self.robot, &mut ws, q.as_slice()).map_err(errors::dynamics)?;
        Ok(mat_out(py, m))
    }

    /// The Coriolis matrix C(q, qd) from the Christoffel symbols of the mass matrix M,
    ///
    ///     C_ij = sum_k c_ijk qd_k,  c_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2,
    ///
    /// the rigid links' only: the armature is constant (its derivatives vanish) and friction
    /// is not in C. So C qd = rnea(q, qd, 0) - gravity(q) - joint_friction(qd), and
    /// Mdot - 2C is skew-symmetric.
    ///
    /// q: shape (n,), rad or m; qd: shape (n,), rad/s or m/s. Returns C, shape (n, n)
    /// (C qd in N m or N).
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (q, qd) = (vector(q, "q", self.n())?, vector(qd, "qd", self.n())?);
        let mut ws = lock(&self.dynamics);
        let c = rpr_dyn::coriolis_matrix(&self.robot, &mut ws, q.as_slice(), qd.as_slice())
            .map_err(errors::dynamics)?;
        Ok(mat_out(py, c))
    }

    /// The gravity torques G(q) = RNEA(q, 0, 0) = dU/dq (U the potential energy), the
    /// torques that hold the arm still at q: the rigid links' only, since the drive terms
    /// vanish at rest (Ia 0 = 0, b 0 = 0 and sign(0) = 0; Coulomb friction has no stiction).
    ///
    /// q: shape (n,), rad or m. Returns G, shape (n,): N m or N.
    fn gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vector(q, "q", self.n())?;
        let mut ws = lock(&self.dynamics);
        let g = rpr_dyn::gravity(&self.robot, &mut ws, q.as_slice()).map_err(errors::dynamics)?;
        Ok(vec_out(py, g))
    }

    /// The velocity (centrifugal and Coriolis) terms of the rigid links,
    ///
    ///     V(q, qd) = C(q, qd) qd = rnea(q, qd, 0) - gravity(q) - joint_friction(qd),
    ///
    /// by one RNEA pass with zero gravity and zero acceleration (cheaper than forming
    /// ``coriolis``): no drive terms (the armature multiplies qdd, friction is apart).
    ///
    /// q: shape (n,), rad or m; qd: shape (n,), rad/s or m/s. Returns V, shape (n,): N m or N.
    fn velocity_terms<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.of_state(py, q, qd, rpr_dyn::velocity_terms)
    }

    /// The nonlinear effects, the torques that give zero acceleration (Pinocchio's
    /// ``nonLinearEffects``, with the joint friction):
    ///
    ///     h(q, qd) = rnea(q, qd, 0) = C(q, qd) qd + G(q) + b qd + fc sign(qd),
    ///
    /// so rnea(q, qd, qdd) = crba(q) qdd + h(q, qd), and forward dynamics is
    /// qdd = crba(q)^-1 (tau - h).
    ///
    /// q: shape (n,), rad or m; qd: shape (n,), rad/s or m/s. Returns h, shape (n,): N m or N.
    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.of_state(py, q, qd, rpr_dyn::nonlinear_effects)
    }

    /// The kinetic energy, the rotors' included,
    ///
    ///     T(q, qd) = qd^T (M(q) + diag(Ia)) qd / 2,
    ///
    /// in J, summed over the links' velocities by one outward pass (no mass matrix) plus the
    /// armature's sum of Ia qd_j^2 / 2. q: shape (n,), rad or m; qd: shape (n,), rad/s or m/s.
    fn kinetic_energy(&self, q: &Bound<'_, PyAny>, qd: &Bound<'_, PyAny>) -> PyResult<f64> {
        let (q, qd) = (vector(q, "q", self.n())?, vector(qd, "qd", self.n())?);
        let mut ws = lock(&self.dynamics);
        rpr_dyn::kinetic_energy(&self.robot, &mut ws, q.as_slice(), qd.as_slice()).map_err(errors::dynamics)
    }

    /// The potential energy of gravity,
    ///
    ///     U(q) = -sum_i m_i g . p_i(q),
    ///
    /// in J, with g = ``gravity_vector`` (m/s^2) and p_i the world position (m) of link i's
    /// centre of mass, measured from the world origin (U = 0 where g . p = 0); its gradient
    /// is dU/dq = ``gravity(q)``. q: shape (n,), rad or m.
    fn potential_energy(&self, q: &Bound<'_, PyAny>) -> PyResult<f64> {
        let q = vector(q, "q", self.n())?;
        let mut ws = lock(&self.dynamics);
        rpr_dyn::potential_energy(&self.robot, &mut ws, q.as_slice()).map_err(errors::dynamics)
    }

    /// The joint friction alone, elementwise
    ///
    ///     F(qd) = b qd + fc sign(qd),   sign(0) = 0
    ///
    /// (b = ``viscous_friction``, N m s/rad or N s/m; fc = ``coulomb_friction``, N m or N):
    /// the part of ``rnea`` that depends on qd but is not C(q, qd) qd. A joint at rest
    /// (qd exactly 0) feels no Coulomb friction (no stiction).
    ///
    /// qd: shape (n,), rad/s or m/s. Returns F, shape (n,): N m or N.
    fn joint_friction<'py>(
        &self,
        py: Python<'py>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let qd = vector(qd, "qd", self.n())?;
        let mut ws = lock(&self.dynamics);
        let f = rpr_dyn::joint_friction(&self.robot, &mut ws, qd.as_slice()).map_err(errors::dynamics)?;
        Ok(vec_out(py, f))
    }

    /// Forward dynamics, the joint accelerations the torques produce, the drive terms
    /// included (the inverse of ``rnea`` in qdd):
    ///
    ///     qdd = (M(q) + diag(Ia))^-1 (tau - C(q, qd) qd - G(q) - b qd - fc sign(qd))
    ///
    /// (M + diag(Ia) = ``crba(q)``, factorised by Cholesky; b qd + fc sign(qd) =
    /// ``joint_friction(qd)``). q: shape (n,), rad or m; qd: shape (n,), rad/s or m/s; tau:
    /// shape (n,), N m or N. Returns qdd, shape (n,): rad/s^2 or m/s^2. Raises
    /// ``rpr.ArgumentError`` when M(q) + diag(Ia) is singular (links without mass or
    /// inertia, and no armature, along a joint's motion), naming the joint.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n();
        let (q, qd, tau) = (vector(q, "q", n)?, vector(qd, "qd", n)?, vector(tau, "tau", n)?);
        let mut ws = lock(&self.dynamics);
        let qdd =
            rpr_dyn::forward_dynamics(&self.robot, &mut ws, q.as_slice(), qd.as_slice(), tau.as_slice())
                .map_err(errors::dynamics)?;
        Ok(vec_out(py, qdd))
    }

    /// ``rnea`` for N states at once, the drive terms included: tau[k] = M(q[k]) qdd[k] +
    /// C(q[k], qd[k]) qd[k] + G(q[k]) + Ia qdd[k] + b qd[k] + fc sign(qd[k]). Four states
    /// per SIMD instruction, split across every core, the GIL released.
    ///
    /// q, qd, qdd: C-contiguous float64 arrays of shape (N, n) (rad or m, rad/s or m/s,
    /// rad/s^2 or m/s^2). Returns tau, shape (N, n): N m or N. Equals ``rnea`` on each
    /// row to rounding (~1e-15 relative).
    fn rnea_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        batch::rnea(py, &self.robot, q, qd, qdd)
    }

    /// ``crba`` for N states: M[k] = M(q[k]) + diag(Ia), the armature included. q: shape
    /// (N, n), rad or m. Returns an array of shape (N, n, n), equal to ``crba`` on each
    /// row. Runs on every core, the GIL released.
    fn crba_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        batch::crba(py, &self.robot, q)
    }

    /// ``coriolis`` for N states: C[k] = C(q[k], qd[k]), the rigid links' (no drive terms).
    /// q, qd: shape (N, n). Returns an array of shape (N, n, n), equal to ``coriolis`` on
    /// each row. Runs on every core, the GIL released.
    fn coriolis_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        batch::coriolis(py, &self.robot, q, qd)
    }

    /// ``gravity`` for N states: G[k] = G(q[k]), the rigid links' (no drive terms). q:
    /// shape (N, n), rad or m. Returns an array of shape (N, n), N m or N, equal to
    /// ``gravity`` on each row. Runs on every core, the GIL released.
    fn gravity_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        batch::gravity(py, &self.robot, q)
    }

    /// ``forward_dynamics`` for N states, the drive terms included: qdd[k] = (M + diag(Ia))^-1
    /// (tau[k] - C qd[k] - G - b qd[k] - fc sign(qd[k])) at q[k], qd[k]. q, qd, tau: shape
    /// (N, n). Returns an array of shape (N, n), rad/s^2 or m/s^2, equal to
    /// ``forward_dynamics`` on each row. Runs on every core, the GIL released; a singular
    /// M + diag(Ia) names the state.
    fn forward_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        batch::forward_dynamics(py, &self.robot, q, qd, tau)
    }
}

/// The target of `Robot.ik` and its JSON (for the messages), as `rpr ik` reads `--pose`.
fn ik_target(
    py: Python<'_>,
    robot: &rpr_dh::Robot,
    pose: &Bound<'_, PyAny>,
) -> PyResult<(rpr_kin::IkTarget, serde_json::Value)> {
    let numpy = py.import("numpy")?;
    let a = numpy.call_method1("asarray", (pose, numpy.getattr("float64")?)).map_err(|_| {
        argument("argument `pose`: expected (x, y, phi), (x, y, z, roll, pitch, yaw) or a 4x4 matrix")
    })?;
    let shape: Vec<usize> = a.getattr("shape")?.extract()?;
    let flat: Vec<f64> = a.call_method0("ravel")?.extract()?;
    if let Some(i) = flat.iter().position(|x| !x.is_finite()) {
        return Err(argument(format!("argument `pose`: value {} (item {i}) is not finite", flat[i])));
    }
    let json = rpr_cli::output::vec_json(&flat);
    match shape.as_slice() {
        [3] if robot.is_planar() => {
            Ok((rpr_kin::IkTarget::Planar(rpr_kin::PlanarPose::new(flat[0], flat[1], flat[2])), json))
        }
        [6] => {
            let iso = nalgebra::Isometry3::from_parts(
                nalgebra::Translation3::new(flat[0], flat[1], flat[2]),
                nalgebra::UnitQuaternion::from_euler_angles(flat[3], flat[4], flat[5]),
            );
            Ok((rpr_kin::IkTarget::Pose(rpr_kin::from_isometry(&iso)), json))
        }
        [4, 4] => {
            let m = nalgebra::Matrix4::from_row_slice(&flat);
            let r = m.fixed_view::<3, 3>(0, 0).into_owned();
            let off = (r.transpose() * r - nalgebra::Matrix3::identity()).abs().max();
            let bottom = (m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]);
            if off > 1e-9 || r.determinant() < 0.0 || bottom != (0.0, 0.0, 0.0, 1.0) {
                return Err(argument(format!(
                    "argument `pose`: a 4x4 pose needs a rotation block (R^T R = I to 1e-9, det R = +1; off by {off:.3e}) and a last row (0, 0, 0, 1)"
                )));
            }
            let rot = nalgebra::Rotation3::from_matrix_unchecked(r);
            let t = nalgebra::Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
            let json = serde_json::Value::Array(
                (0..4).map(|i| rpr_cli::output::vec_json(&flat[i * 4..i * 4 + 4])).collect(),
            );
            Ok((rpr_kin::IkTarget::Pose(nalgebra::IsometryMatrix3::from_parts(t, rot)), json))
        }
        got => Err(argument(format!(
            "argument `pose`: expected shape {} or (6,) (x, y, z m, roll, pitch, yaw rad) or (4, 4), got shape {}",
            if robot.is_planar() { "(3,) (x, y m, phi rad)" } else { "(6,)" },
            crate::arrays::shape_text(got)
        ))),
    }
}

/// One inverse-kinematics solution.
#[pyclass(module = "rpr", frozen, get_all)]
pub struct IkSolution {
    /// The joint vector, shape (n,), rad or m.
    q: Py<PyArray1<f64>>,
    /// The branch: "d2+" / "d2-" for the RPR closed form, "numeric" (or the solver's
    /// name) otherwise.
    branch: String,
    /// True when every joint is within its position limits.
    within_limits: bool,
    /// The forward-kinematics error at q against the target (m and rad).
    residual: f64,
    /// "closed-form" or "numeric".
    method: String,
}

#[pymethods]
impl IkSolution {
    fn __repr__(&self, py: Python<'_>) -> String {
        let q: Vec<f64> = self.q.bind(py).to_vec().unwrap_or_default();
        format!(
            "rpr.IkSolution(q={q:?}, branch={:?}, within_limits={}, residual={:e}, method={:?})",
            self.branch,
            if self.within_limits { "True" } else { "False" },
            self.residual,
            self.method
        )
    }
}
