//! Torques for many states at once: the RPR closed form vectorised over a
//! structure-of-arrays batch ([`RprBatch`]), the generic RNEA over a batch, four states
//! per SIMD instruction ([`rnea_batch`]; [`rnea_batch_loop`] is the plain loop over
//! [`crate::rnea`]), both also split across cores with rayon ([`RprBatch::tau_par`],
//! [`rnea_batch_par`]). The sine–cosine pair of the kernels is rpr-dh's vectorisable
//! [`rpr_dh::trig::sin_cos`] (its branch-free core, `rpr_dh::trig::kernel`), fused multiply–adds under the AVX2 + FMA dispatch.
//!
//! # Layout
//!
//! Structure of arrays: one slice per joint quantity, indexed by state. The closed form
//! takes three slices per quantity (`q = [theta1s, d2s, theta3s]`); the generic RNEA one
//! joint-major slice per quantity (`q[j * n + i]` = joint `j` of state `i`, so
//! `&q[j * n..(j + 1) * n]` is joint `j`'s slice). Outputs are the caller's buffers in
//! the same layout; the serial functions allocate nothing.
//!
//! # Agreement
//!
//! [`RprBatch::tau`] reproduces [`crate::RprClosedForm::tau`] and [`rnea_batch`]
//! and [`rnea_batch_loop`] reproduce [`crate::rnea`] to ~1e-15 relative (the tests hold them to 1e-12); the
//! parallel variants reproduce the serial ones bit for bit, whatever the thread count.
//!
//! ```
//! use rpr_dyn::batch::RprBatch;
//! let robot = rpr_dh::Robot::report_arm();
//! let batch = RprBatch::from_robot(&robot).unwrap();
//! let n = 10_000;
//! let t1: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
//! let (d2, t3, zero) = (vec![2.0; n], vec![0.0; n], vec![0.0; n]);
//! let (mut o1, mut o2, mut o3) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
//! // Holding torques G(q) along a sweep of theta1, on all cores.
//! batch.tau_par([&t1, &d2, &t3], [&zero; 3], [&zero; 3], [&mut o1, &mut o2, &mut o3]).unwrap();
//! // G2 = -(m2 + m3) g cos(theta1)
//! assert!((o2[0] + 2.0 * 9.81).abs() < 1e-12);
//! ```

mod closed_form;
mod rnea;
mod rnea_lanes;

pub use closed_form::{PAR_CHUNK, RprBatch};
pub use rnea::{BatchData, RNEA_PAR_CHUNK, rnea_batch, rnea_batch_loop, rnea_batch_par};
