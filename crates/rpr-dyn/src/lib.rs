//! # rpr-dyn — dynamics of serial chains of revolute and prismatic joints
//!
//! The joint-space equation of motion
//!
//! ```text
//! tau = M(q) qdd + C(q, qd) qd + G(q) + Ia qdd + F(qd)
//! ```
//!
//! (the last two terms are the joints' armature and friction, zero unless the robot file
//! gives them: [`drive`] says which function includes which)
//!
//! for any `rpr_dh::Robot` (either DH convention), with an immutable robot and a
//! caller-owned [`DynData`] (Pinocchio's Model/Data split): the in-place functions
//! allocate nothing; each has an allocating `*_alloc` twin for one-off calls.
//!
//! | quantity | in-place function (`DynData`) | file |
//! |---|---|---|
//! | `tau(q, qd, qdd)` (RNEA, with armature and friction) | [`rnea`] | `rnea.rs` |
//! | `G(q)` (rigid bodies) | [`gravity`] | `rnea.rs` |
//! | `V = C qd` (rigid bodies, no friction) | [`velocity_terms`] | `rnea.rs` |
//! | `RNEA(q, qd, 0) = V + G + F` | [`nonlinear_effects`] | `rnea.rs` |
//! | `M(q)` (CRBA, armature on the diagonal) | [`crba`] | `crba.rs` |
//! | `C(q, qd)`, `Mdot - 2C` skew | [`coriolis_matrix`] | `coriolis.rs` |
//! | `F(qd) = b qd + fc sign(qd)`: joint friction | [`joint_friction`] | `drive.rs` |
//! | `qdd = (M + Ia)⁻¹ (tau - V - G - F)` | [`forward_dynamics`] | `forward.rs` |
//! | kinetic, potential, total energy; power | [`energy`], [`power`] | `energy.rs` |
//! | the RPR arm in closed form (tau, M, C, V, G) | [`RprClosedForm`] | `closed_form.rs` |
//! | `tau = Y(q, qd, qdd) pi`: the torque regressor, standard parameters | [`regressor()`] | `regressor.rs` |
//! | base parameters: identifiable combinations, `Y_b`, `beta = C pi` | [`BaseParameters`] | `base.rs` |
//! | identification: weighted least squares of the base parameters (streaming QR, SVD), physical consistency, smoothing spline, exciting trajectories | [`identify`] | `identify/` |
//! | simulation: RK4, Dormand–Prince 5(4), joint limits | [`simulate`] | `simulate.rs`, `rk4.rs`, `dopri5.rs` |
//!
//! Units: SI throughout (rad, m, s, kg, N, N m). Gravity is the robot file's gravity
//! *acceleration* (`Robot::gravity`, e.g. (0, −9.81, 0) m/s^2), entering the recursions as
//! a base acceleration `−g`. Link mass, COM and inertia are those of the robot file
//! (inertia about the COM, in frame i).
//!
//! # Example: the report's arm
//!
//! ```
//! use nalgebra::{DVector, Vector3};
//! use rpr_dyn::*;
//! let robot = rpr_dh::Robot::report_arm();
//! let mut ws = DynData::new(&robot);
//! let (q, qd, qdd) = ([0.3, 2.0, -0.2], [0.1, 0.2, 0.3], [1.0, 0.0, -1.0]);
//!
//! // Inverse dynamics by RNEA (allocation-free; the slice borrows the `DynData`).
//! let tau = rnea(&robot, &mut ws, &q, &qd, &qdd)?.to_vec();
//!
//! // The same torque from its parts: M qdd + C qd + G.
//! let m = crba(&robot, &mut ws, &q)?.clone();
//! let c = coriolis_matrix(&robot, &mut ws, &q, &qd)?.clone();
//! let g = DVector::from_column_slice(gravity(&robot, &mut ws, &q)?);
//! let parts = &m * DVector::from_column_slice(&qdd) + &c * DVector::from_column_slice(&qd) + g;
//! assert!((0..3).all(|i| (parts[i] - tau[i]).abs() < 1e-12));
//!
//! // And from the independent closed form of PHYSICS.md, built from the same robot file.
//! let cf = RprClosedForm::from_robot(&robot)?;
//! let t = cf.tau(&Vector3::from(q), &Vector3::from(qd), &Vector3::from(qdd));
//! assert!((0..3).all(|i| (t[i] - tau[i]).abs() < 1e-12));
//!
//! // Forward dynamics undoes it.
//! let back = forward_dynamics(&robot, &mut ws, &q, &qd, &tau)?;
//! assert!((0..3).all(|i| (back[i] - qdd[i]).abs() < 1e-10));
//! # Ok::<(), rpr_dyn::DynError>(())
//! ```
//!
//! # Frames
//!
//! Internally each body is handled in its joint's motion frame, where the joint axis is z
//! and the transform from the previous one has Craig's form
//! `RotX(alpha) TransX(a) RotZ(theta) TransZ(d)` in either DH convention (see
//! [`DynData`]); the tests check that it places every link where `rpr_dh`'s
//! `Robot::frames` does (potential energy on random robots of both conventions).
#![deny(missing_docs)]
// Joint-indexed numerics read more clearly with index loops over several arrays.
#![allow(clippy::needless_range_loop)]

pub mod base;
pub mod batch;
mod closed_form;
mod coriolis;
mod crba;
mod data;
mod dopri5;
pub mod drive;
mod energy;
mod error;
mod forward;
pub mod identify;
pub mod regressor;
mod rk4;
mod rnea;
mod simulate;

pub use base::BaseParameters;
pub use closed_form::RprClosedForm;
pub use coriolis::{coriolis_matrix, coriolis_matrix_alloc};
pub use crba::{crba, crba_alloc};
pub use data::DynData;
pub use drive::joint_friction;
pub use energy::{Energy, energy, kinetic_energy, potential_energy, power};
pub use error::DynError;
pub use forward::{forward_dynamics, forward_dynamics_alloc};
pub use regressor::{
    RegressorData, RegressorOptions, parameter_names, regressor, regressor_alloc, regressor_into,
    set_standard_parameters, standard_parameters,
};
pub use rnea::{
    gravity, gravity_alloc, nonlinear_effects, rnea, rnea_alloc, velocity_terms, velocity_terms_alloc,
};
pub use simulate::{ClampEvent, Integrator, LimitPolicy, SimOptions, SimSample, Simulation, simulate};
