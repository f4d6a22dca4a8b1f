//! Shared helpers of the rpr-kin integration tests: random planar robots and RPR arms
//! with offsets, and finite-difference references.
#![allow(dead_code)]

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Vector3;
use proptest::prelude::*;
use rpr_dh::{Convention, DhRow, Joint, JointKind, Limits, Link, Robot};

/// A right angle multiple: 0, pi/2, -pi/2 or pi.
fn quarter() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(FRAC_PI_2), Just(-FRAC_PI_2), Just(PI)]
}

/// Random planar robots (1..=4 joints, both conventions, mixed kinds): DH rows with twists
/// that are multiples of pi/2, kept when `KinData::new` finds them planar.
pub fn planar_robots() -> impl Strategy<Value = Robot> {
    let joint = (
        prop_oneof![3 => Just(JointKind::Revolute), 1 => Just(JointKind::Prismatic)],
        quarter(),
        -1.0f64..1.0,
        -1.0f64..1.0,
        -PI..PI,
        quarter(),
    );
    (
        prop::collection::vec(joint, 1..=4),
        prop_oneof![Just(Convention::Modified), Just(Convention::Standard)],
        (quarter(), -1.0f64..1.0, -1.0f64..1.0, -PI..PI),
    )
        .prop_filter_map("not planar", |(js, conv, (ta, tb, tc, td))| {
            let joints: Vec<Joint> = js
                .into_iter()
                .enumerate()
                .map(|(i, (kind, alpha, a, d, theta, qtheta))| {
                    let theta = if kind == JointKind::Revolute { theta } else { qtheta };
                    Joint::new(format!("j{}", i + 1), kind, DhRow::new(alpha, a, d, theta))
                        .with_limits(Limits { lower: -2.5, upper: 2.5, velocity: 1.0, effort: 1.0 })
                        .with_link(Link::point_mass(1.0, Vector3::zeros()))
                })
                .collect();
            let r =
                Robot::new("planar", conv, Vector3::new(0.0, -9.81, 0.0), joints, DhRow::new(ta, tb, tc, td))
                    .ok()?;
            rpr_kin::KinData::new(&r).is_planar().then_some(r)
        })
}

/// Random planar RPR arms in modified DH with every offset that keeps them planar:
/// theta offsets of joints 1 and 3 and the tool, d offsets, a_0, a_2, tool a and d.
pub fn rpr_offset_arms() -> impl Strategy<Value = Robot> {
    (
        (-PI..PI, -0.5f64..0.5, -0.5f64..0.5),
        (0.2f64..2.0, -0.5f64..0.5),
        (-PI..PI, -0.5f64..0.5, -0.5f64..0.5),
        (0.2f64..2.0, -0.5f64..0.5, -PI..PI),
        prop::bool::ANY,
    )
        .prop_map(|((t1, a0, d1), (l1, d2), (t3, a2, d3), (l3, dt, tt), flip)| {
            let s = if flip { -1.0 } else { 1.0 };
            let lim_r = Limits { lower: -PI, upper: PI, velocity: 3.0, effort: 1.0 };
            let lim_p = Limits { lower: -6.0, upper: 6.0, velocity: 3.0, effort: 1.0 };
            let joints = vec![
                Joint::new("theta1", JointKind::Revolute, DhRow::new(0.0, a0, d1, t1)).with_limits(lim_r),
                Joint::new("d2", JointKind::Prismatic, DhRow::new(s * FRAC_PI_2, l1, d2, 0.0))
                    .with_limits(lim_p),
                Joint::new("theta3", JointKind::Revolute, DhRow::new(-s * FRAC_PI_2, a2, d3, t3))
                    .with_limits(lim_r),
            ];
            Robot::new(
                "RPR with offsets",
                Convention::Modified,
                Vector3::zeros(),
                joints,
                DhRow::new(0.0, l3, dt, tt),
            )
            .expect("valid")
        })
}

/// A joint vector inside the limits (unbounded joints in [-2, 2]), from unit samples.
pub fn q_in_limits(robot: &Robot, u: &[f64]) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .zip(u)
        .map(|(j, &t)| {
            let (lo, hi) = (j.limits.lower.max(-2.0), j.limits.upper.min(2.0));
            lo + (hi - lo) * t
        })
        .collect()
}

/// True when a and b are the same angle modulo 2 pi (to tol).
pub fn same_angle(a: f64, b: f64, tol: f64) -> bool {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d) < tol
}

/// Random planar RPR arms in *standard* DH (the axis of joint i is z_{i-1}): joint 1 turns
/// about base z, joint 1's twist pi/2 lays z_1 (the slide axis) in the plane, joint 2's
/// twist -pi/2 brings z_2 (joint 3's axis) back up; random lengths and offsets.
pub fn rpr_standard_arms() -> impl Strategy<Value = Robot> {
    ((-PI..PI, 0.2f64..2.0, -0.5f64..0.5), (-0.5f64..0.5, -0.5f64..0.5), (-PI..PI, 0.2f64..2.0, -0.5f64..0.5))
        .prop_map(|((t1, l1, d1), (d2, a2), (t3, l3, d3))| {
            let lim_r = Limits { lower: -PI, upper: PI, velocity: 3.0, effort: 1.0 };
            let lim_p = Limits { lower: -6.0, upper: 6.0, velocity: 3.0, effort: 1.0 };
            let joints = vec![
                Joint::new("theta1", JointKind::Revolute, DhRow::new(FRAC_PI_2, l1, d1, t1))
                    .with_limits(lim_r),
                Joint::new("d2", JointKind::Prismatic, DhRow::new(-FRAC_PI_2, a2, d2, 0.0))
                    .with_limits(lim_p),
                Joint::new("theta3", JointKind::Revolute, DhRow::new(0.0, l3, d3, t3)).with_limits(lim_r),
            ];
            Robot::new("standard RPR", Convention::Standard, Vector3::zeros(), joints, DhRow::IDENTITY)
                .expect("valid")
        })
}
