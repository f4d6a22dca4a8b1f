//! The fastest uniform time scaling of an existing trajectory within the joint limits.
//!
//! Running a trajectory `k` times slower (`t -> k t`) divides the velocities by k and the
//! accelerations by k², so with `w = 1 / k²`:
//!
//! ```text
//! qd_k = qd sqrt(w),   tau_k = G(q) + w (tau − G(q))
//! ```
//!
//! (`tau − G = M qdd + C(q, qd) qd` is homogeneous of degree 2 in the time derivatives).
//! Each sample and joint bounds w to an interval, linear for the efforts and
//! `w <= (v / |qd|)²` for the velocities; the largest w in their intersection is the
//! fastest feasible scaling, found exactly from the samples (no bisection).

use rpr_dh::Robot;
use rpr_dyn::DynData;

use super::RetimeError;
use crate::joint_space::{Sampler, Trajectory};

/// The result of [`uniform_time_scaling`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UniformScaling {
    /// The time factor k (< 1: the trajectory can run faster).
    pub k: f64,
    /// The scaled duration, `k` times the original, s.
    pub duration: f64,
    /// The sample time (of the original trajectory) and the 0-based joint that limit k.
    pub limited_by: Option<(f64, usize)>,
}

/// The smallest `k` such that the trajectory run as `t -> k t` keeps every sample's
/// `|tau_i| <= effort_i` and `|qd_i| <= velocity_i` (samples at the trajectory's dt).
///
/// # Errors
/// Sampling errors; gravity alone exceeding an effort limit at some sample
/// ([`RetimeError::Infeasible`], with s = the sample's time share of the motion).
pub fn uniform_time_scaling(robot: &Robot, traj: &Trajectory) -> Result<UniformScaling, RetimeError> {
    let mut ws = DynData::new(robot);
    let (mut w_hi, mut w_lo) = (f64::INFINITY, 0.0_f64);
    let mut limited_by = None;
    let mut failure: Option<RetimeError> = None;
    let (start, end) = (traj.motion.start(), traj.motion.end());
    let mut sampler = Sampler::new(robot, traj)?;
    while let Some(sample) = sampler.next_sample() {
        let sample = sample?;
        let g = match rpr_dyn::gravity(robot, &mut ws, &sample.q) {
            Ok(g) => g,
            Err(source) => {
                return Err(RetimeError::Dynamics { s: (sample.t - start) / (end - start), source });
            }
        };
        for (j, &gj) in g.iter().enumerate() {
            let lim = robot.joint(j).limits;
            let d = sample.tau[j] - gj;
            let f = lim.effort;
            if f.is_finite() {
                // |g + w d| <= f
                if gj.abs() > f && d == 0.0 && failure.is_none() {
                    failure = Some(RetimeError::Infeasible {
                        s: (sample.t - start) / (end - start),
                        pose: sample.pose,
                        q: sample.q.clone(),
                        joint: j + 1,
                        name: robot.joint(j).name.clone(),
                        effort: f,
                        gravity: gj,
                        reason: "gravity alone exceeds it there",
                    });
                }
                if d != 0.0 {
                    let (b1, b2) = ((f - gj) / d, (-f - gj) / d);
                    let (lo, hi) = if d > 0.0 { (b2, b1) } else { (b1, b2) };
                    w_lo = w_lo.max(lo);
                    if hi < w_hi {
                        w_hi = hi;
                        limited_by = Some((sample.t, j));
                    }
                }
            }
            let (v, qd) = (lim.velocity, sample.qd[j].abs());
            if v.is_finite() && qd > 0.0 {
                let hi = (v / qd) * (v / qd);
                if hi < w_hi {
                    w_hi = hi;
                    limited_by = Some((sample.t, j));
                }
            }
        }
    }
    if let Some(e) = failure {
        return Err(e);
    }
    if w_lo > w_hi || w_hi <= 0.0 {
        return Err(RetimeError::BadOption {
            name: "time scaling",
            value: w_hi,
            rule: "no uniform time scaling keeps the trajectory within the limits",
        });
    }
    if !w_hi.is_finite() {
        return Err(RetimeError::Unbounded { s: 0.0 });
    }
    let k = 1.0 / w_hi.sqrt();
    Ok(UniformScaling { k, duration: k * (end - start), limited_by })
}
