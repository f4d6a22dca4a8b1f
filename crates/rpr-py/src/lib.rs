//! # rpr — Python bindings of the rpr crates
//!
//! A Python extension module (PyO3, stable ABI `abi3` for CPython >= 3.9, built by
//! maturin: `pip install ./crates/rpr-py`) over rpr-dh, rpr-kin, rpr-dyn and rpr-traj:
//!
//! - `rpr.Robot.from_toml(path)`, `rpr.Robot.from_urdf(path, tip=None)`,
//!   `rpr.Robot.report_arm()`; `dof`, `joint_names`, limits, gravity, the joints' drive
//!   terms (`armature`, `viscous_friction`, `coulomb_friction`);
//! - `fk(q)` (4x4), `frames(q)` (n x 4 x 4), `jacobian(q)` and `jacobian_dot(q, qd)` (6 x n),
//!   `ik(pose, all=False)` (solutions with branch and within-limits flags);
//! - `rnea(q, qd, qdd)`, `crba(q)`, `coriolis(q, qd)`, `gravity(q)`,
//!   `forward_dynamics(q, qd, tau)` (with the armature and friction, as rpr-dyn's
//!   `drive` module tabulates), `joint_friction(qd)`, and the `*_batch` versions over
//!   (N, n) arrays, which release the GIL and run on rayon's pool;
//! - `rpr.load_scenario(path)` with `Scenario.traj()` and `Scenario.retime()`, dicts of
//!   numpy arrays;
//! - exceptions `rpr.RprError` and its subclasses ([`errors`]), carrying the one-line
//!   messages of the `rpr` command line.
//!
//! The type stubs are `rpr.pyi` beside this crate's `Cargo.toml`; the tests are pytest
//! files in `tests/`, run by `scripts/check-python.sh`.
#![deny(missing_docs)]

pub mod arrays;
pub mod batch;
pub mod errors;
pub mod robot;
pub mod scenario;

use pyo3::prelude::*;

/// Kinematics, dynamics and trajectories of serial robot arms (rpr, in Rust).
///
/// Robot.from_toml / from_urdf / report_arm build a model; its methods take joint vectors
/// of shape (n,) (numpy arrays, lists) and batches of shape (N, n); SI units throughout.
#[pymodule(name = "rpr")]
fn rpr_py(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<robot::IkSolution>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_function(wrap_pyfunction!(scenario::load_scenario, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
