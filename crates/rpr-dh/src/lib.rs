//! # rpr-dh — the robot description
//!
//! A serial chain of revolute and prismatic joints described by a
//! Denavit–Hartenberg table (Craig's modified or the standard convention), with
//! each link's mass, centre of mass and inertia, joint limits, the gravity
//! acceleration and a tool row. Loaded from (and written to) a TOML robot file,
//! validated with errors that name the file, line, joint, field, value and rule.
//! The other rpr crates (`rpr-kin`, `rpr-dyn`, `rpr-traj`) take a `&Robot`.
//!
//! ```
//! use rpr_dh::Robot;
//! // The ME-452 report's RPR arm, built in (identical to configs/rpr.toml).
//! let robot = Robot::report_arm();
//! assert_eq!(robot.dof(), 3);
//! // Joint 2 (the slide d2) at 2 m: T(1, 2) = RotX(pi/2) TransX(0.8) TransZ(2).
//! let t12 = robot.joint_transform(1, 2.0);
//! assert!((t12.translation.vector - nalgebra::Vector3::new(0.8, -2.0, 0.0)).norm() < 1e-12);
//! // Every robot compiles into motion frames for the algorithms (rpr-kin, rpr-dyn):
//! // the report's table is already in Craig's form.
//! assert!(matches!(robot.motion_chain().rows[1], rpr_dh::MotionRow::Dh { a: 0.8, .. }));
//!
//! // A misspelt key is an error that names the line.
//! let err = Robot::from_toml_str("[[joint]]\nkind = \"revolute\"\nalpah = 0.0\n").unwrap_err();
//! assert!(err.to_string().contains(":3:"), "{err}");
//! ```
//!
//! ## Frames
//!
//! Frame i is the frame reached after joint i (its whole DH row, or its origin and
//! motion about its axis); link i's COM and inertia are expressed in frame i. The joint
//! transform is `T(i-1, i)(q_i) = pre_i · Motion(q_i) · post_i` ([`Placement`]), with
//! `Motion` a rotation about z (revolute, rad) or a translation along z (prismatic, m);
//! the world sees frame 0 through the base offset. [`geometry`] has the joint forms and
//! the [`MotionChain`] they compile into. Forward kinematics itself is rpr-kin's
//! (`rpr_kin::forward_kinematics`).
//!
//! ## Shared pieces
//!
//! [`trig`] holds the branch-free `sin_cos` and `atan2` every crate's hot paths use;
//! [`interop`] the URDF/MJCF export and URDF import (the default feature `interop`; without it
//! the crate has no XML dependency); [`toml_reader`] the one spanned-TOML
//! reader of robot and scenario files; [`input`] the size-capped file reader every
//! input file goes through; [`rng`] the seeded SplitMix64 generator of the random restarts
//! (and of the tests that draw the same stream). Behind features, for the other crates'
//! tests: `proptest` (`strategy`, random valid robots), `alloc-count` (`alloc_count`,
//! a per-thread counting global allocator) and `test-rng` (`test_rng`, the deterministic
//! generator of uniform numbers of the tests, benches and examples).
#![deny(missing_docs)]

#[cfg(feature = "alloc-count")]
pub mod alloc_count;
mod angle;
mod dh;
mod error;
pub mod geometry;
pub mod input;
#[cfg(feature = "interop")]
pub mod interop;
mod io;
pub mod rng;
mod robot;
#[cfg(feature = "proptest")]
pub mod strategy;
#[cfg(any(test, feature = "test-rng"))]
pub mod test_rng;
pub mod text;
pub mod toml_reader;
mod toml_text;
pub mod trig;

pub use angle::{AngleError, parse_angle, parse_number};
pub use dh::{Convention, DhRow, JointKind, dh_transform, joint_motion};
pub use error::{DhError, Location, Rule, check_len};
pub use geometry::{Geometry, MotionChain, MotionRow, Offset, Origin, Tool, axis_rotation, rpy_rotation};
#[cfg(feature = "interop")]
pub use interop::{
    ImportError, MJCF_MIN_INERTIA, UNBOUNDED_LIMIT, UrdfImport, from_urdf_str, import_urdf, to_mjcf, to_urdf,
};
pub use robot::{Friction, Joint, Limits, Link, MAX_JOINTS, Placement, Robot};

/// The robot file of the ME-452 report's RPR arm (`configs/rpr.toml`), built in.
pub const REPORT_ARM_TOML: &str = include_str!("../../../configs/rpr.toml");

impl Robot {
    /// The ME-452 report's RPR arm: [`REPORT_ARM_TOML`] parsed.
    ///
    /// q = (theta1 rad, d2 m, theta3 rad); l1 = l3 = 0.8 m, 1 kg per link,
    /// gravity (0, -9.81, 0) m/s^2.
    pub fn report_arm() -> Robot {
        match Robot::from_toml_str_named(REPORT_ARM_TOML, "configs/rpr.toml") {
            Ok(r) => r,
            // The built-in file is checked by this crate's tests.
            Err(e) => unreachable!("the built-in configs/rpr.toml is invalid: {e}"),
        }
    }
}
