//! Proptest strategies that draw random valid robots, for property tests across the
//! workspace (enable the `proptest` feature).
//!
//! ```
//! use proptest::prelude::*;
//! use proptest::strategy::ValueTree;
//! use proptest::test_runner::TestRunner;
//! let mut runner = TestRunner::deterministic();
//! let robot = rpr_dh::strategy::robots(1..=7).new_tree(&mut runner).unwrap().current();
//! assert!((1..=7).contains(&robot.dof()));
//! ```

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;

use crate::{Convention, DhRow, Geometry, Joint, JointKind, Limits, Link, Offset, Origin, Robot, Tool};

/// A random inertia tensor about the COM that is physically valid: a solid box of mass
/// `mass` with random side lengths, turned by a random rotation (so it is symmetric,
/// positive semi-definite and satisfies the triangle inequality).
pub fn inertia(mass: f64) -> impl Strategy<Value = Matrix3<f64>> {
    (0.01f64..0.6, 0.01f64..0.6, 0.01f64..0.6, -PI..PI, -PI..PI, -PI..PI).prop_map(
        move |(x, y, z, r, p, w)| {
            let d = Vector3::new(y * y + z * z, x * x + z * z, x * x + y * y) * (mass / 12.0);
            let rot = Rotation3::from_euler_angles(r, p, w);
            let m = rot.matrix() * Matrix3::from_diagonal(&d) * rot.matrix().transpose();
            (m + m.transpose()) * 0.5
        },
    )
}

/// A random link: mass 0.1..5 kg, COM within 0.5 m of the frame origin, a random valid inertia.
pub fn link() -> impl Strategy<Value = Link> {
    (0.1f64..5.0, -0.5f64..0.5, -0.5f64..0.5, -0.5f64..0.5).prop_flat_map(|(mass, x, y, z)| {
        inertia(mass).prop_map(move |i| Link { mass, com: Vector3::new(x, y, z), inertia: i })
    })
}

/// A random joint (either kind) with a random DH row, finite limits and a random link.
pub fn joint(index: usize) -> impl Strategy<Value = Joint> {
    (
        prop_oneof![Just(JointKind::Revolute), Just(JointKind::Prismatic)],
        -PI..PI,
        -1.0f64..1.0,
        -1.0f64..1.0,
        -PI..PI,
        link(),
        0.5f64..3.0,
        0.5f64..3.0,
    )
        .prop_map(move |(kind, alpha, a, d, theta, link, lo, hi)| Joint {
            name: format!("j{}", index + 1),
            kind,
            geometry: crate::Geometry::Dh(DhRow { alpha, a, d, theta }),
            limits: Limits { lower: -lo, upper: hi, velocity: 5.0, effort: 200.0 },
            link,
            armature: 0.0,
            friction: crate::Friction::NONE,
        })
}

/// A random valid robot with a number of joints in `dof`, mixed revolute and prismatic
/// joints, either convention, a random tool row and gravity of 9.81 m/s^2 in a random direction.
pub fn robots(dof: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Robot> {
    let (lo, hi) = (*dof.start(), *dof.end());
    (lo..=hi)
        .prop_flat_map(|n| {
            let joints: Vec<_> = (0..n).map(joint).collect();
            (
                joints,
                prop_oneof![Just(Convention::Modified), Just(Convention::Standard)],
                (-PI..PI, -1.0f64..1.0, -1.0f64..1.0, -PI..PI),
                (-PI..PI, 0.0f64..PI),
            )
        })
        .prop_map(|(joints, convention, (ta, tb, tc, td), (az, el))| {
            let g = Vector3::new(el.sin() * az.cos(), el.sin() * az.sin(), el.cos()) * 9.81;
            Robot::new("random robot", convention, g, joints, DhRow::new(ta, tb, tc, td))
                .expect("the strategy draws valid robots")
        })
}

/// A random unit axis: half the time a signed coordinate axis (as URDFs mostly have),
/// else any direction.
pub fn axis() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        (0usize..6).prop_map(|k| {
            let mut v = Vector3::zeros();
            v[k % 3] = if k < 3 { 1.0 } else { -1.0 };
            v
        }),
        (-PI..PI, -1.0f64..1.0).prop_map(|(az, z)| {
            let r = (1.0 - z * z).sqrt();
            Vector3::new(r * az.cos(), r * az.sin(), z)
        }),
    ]
}

/// A random offset: translation within 0.6 m per axis, any roll, pitch and yaw (a quarter
/// of them exactly zero, as in real files).
pub fn offset() -> impl Strategy<Value = Offset> {
    (
        (-0.6f64..0.6, -0.6f64..0.6, -0.6f64..0.6),
        prop_oneof![Just((0.0, 0.0, 0.0)), (-PI..PI, -1.5f64..1.5, -PI..PI)],
    )
        .prop_map(|((x, y, z), (r, p, w))| Offset::new(Vector3::new(x, y, z), Vector3::new(r, p, w)))
}

/// A random joint placed by an origin and an arbitrary axis, with finite limits and a
/// random link.
pub fn placed_joint(index: usize) -> impl Strategy<Value = Joint> {
    (
        prop_oneof![Just(JointKind::Revolute), Just(JointKind::Prismatic)],
        offset(),
        axis(),
        link(),
        0.5f64..3.0,
        0.5f64..3.0,
    )
        .prop_map(move |(kind, offset, axis, link, lo, hi)| {
            let origin = Origin { offset, axis: Vector3::z_axis() }.with_axis(axis).expect("unit axis");
            Joint {
                name: format!("j{}", index + 1),
                kind,
                geometry: Geometry::Origin(origin),
                limits: Limits { lower: -lo, upper: hi, velocity: 5.0, effort: 200.0 },
                link,
                armature: 0.0,
                friction: crate::Friction::NONE,
            }
        })
}

/// Random robots placed the URDF way: every joint an origin with an arbitrary axis, a
/// random base offset and tool offset, gravity 9.81 m/s^2 in a random world direction.
pub fn placed_robots(dof: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Robot> {
    let (lo, hi) = (*dof.start(), *dof.end());
    (lo..=hi)
        .prop_flat_map(|n| {
            let joints: Vec<_> = (0..n).map(placed_joint).collect();
            (joints, offset(), offset(), (-PI..PI, 0.0f64..PI))
        })
        .prop_map(|(joints, base, tool, (az, el))| {
            let g = Vector3::new(el.sin() * az.cos(), el.sin() * az.sin(), el.cos()) * 9.81;
            Robot::new("random placed robot", Convention::Modified, g, joints, DhRow::IDENTITY)
                .and_then(|r| r.with_base(base))
                .and_then(|r| r.with_tool(Tool::Offset(tool)))
                .expect("the strategy draws valid robots")
        })
}

/// Random robots of either form, half DH tables ([`robots`]) and half placed the URDF way
/// ([`placed_robots`]): what the algorithms' property tests draw.
pub fn any_robots(dof: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Robot> {
    prop_oneof![robots(dof.clone()), placed_robots(dof)]
}

/// Random armature and friction for each joint of `robot`: each term is 0 with probability
/// 1/3 (so mixed cases, and robots with none, are drawn), else armature in (0, 0.5) kg m²,
/// viscous in (0, 2), Coulomb in (0, 3) (SI units of the joint).
pub fn with_drives(robot: Robot) -> impl Strategy<Value = Robot> {
    let term = |hi: f64| prop_oneof![1 => Just(0.0), 2 => 0.0f64..hi];
    let n = robot.dof();
    proptest::collection::vec((term(0.5), term(2.0), term(3.0)), n).prop_map(move |terms| {
        let joints = robot
            .joints()
            .iter()
            .zip(terms)
            .map(|(j, (ia, b, fc))| j.clone().with_armature(ia).with_friction(crate::Friction::new(b, fc)))
            .collect();
        robot.with_joints(joints).expect("armature and friction >= 0 are valid")
    })
}

/// Random robots of [`any_robots`] with random armature and friction ([`with_drives`]).
pub fn any_robots_with_drives(dof: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Robot> {
    any_robots(dof).prop_flat_map(with_drives)
}

/// The same robot written with `origin`/`axis` joints: joint i's origin is its motion
/// chain placement `P_i` with axis z, its link moved into the motion frame `M_i`, the tool
/// and base offsets those of the chain. Tool poses and dynamics are those of `robot`; link
/// frames are the motion frames (equal to `robot`'s for a modified-DH table).
pub fn as_placed(robot: &Robot) -> Robot {
    let chain = robot.motion_chain();
    let joints = robot
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let (com, inertia) = chain.link_in_motion_frame(i, &j.link.com, &j.link.inertia);
            let offset = Offset::from_transform(&chain.rows[i].placement());
            Joint {
                name: j.name.clone(),
                kind: j.kind,
                geometry: Geometry::Origin(Origin { offset, axis: Vector3::z_axis() }),
                limits: j.limits,
                link: Link { mass: j.link.mass, com, inertia: (inertia + inertia.transpose()) * 0.5 },
                armature: j.armature,
                friction: j.friction,
            }
        })
        .collect();
    Robot::new(robot.name(), Convention::Modified, robot.gravity(), joints, DhRow::IDENTITY)
        .and_then(|r| r.with_base(Offset::from_transform(&chain.base)))
        .and_then(|r| r.with_tool(Tool::Offset(Offset::from_transform(&chain.tool))))
        .expect("a valid robot rewritten is valid")
}

/// The test witness of forward kinematics: every link frame and the tool (last) in the
/// world frame, as full products of the robot's [`crate::Placement`]s,
/// `T(world, i) = base · Π (pre_k · Motion(q_k) · post_k)`. A second, independent
/// implementation that the fast FK of rpr-kin (on the compiled motion chain) is tested
/// against; use `rpr_kin::forward_kinematics` in real code.
pub fn reference_frames(robot: &Robot, q: &[f64]) -> Result<Vec<nalgebra::Isometry3<f64>>, crate::DhError> {
    crate::check_len("q", robot.dof(), q.len())?;
    let mut t = *robot.base_transform();
    let mut out = Vec::with_capacity(robot.dof() + 1);
    for (i, &qi) in q.iter().enumerate() {
        t *= robot.joint_transform(i, qi);
        out.push(t);
    }
    out.push(t * robot.tool_transform());
    Ok(out)
}

/// The tool pose of [`reference_frames`].
pub fn reference_tool_pose(robot: &Robot, q: &[f64]) -> Result<nalgebra::Isometry3<f64>, crate::DhError> {
    Ok(*reference_frames(robot, q)?.last().expect("the tool frame"))
}

/// The parameters of an arm with the report's RPR structure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RprParams {
    /// Link 1 length (the prismatic joint's offset `a_1`), m.
    pub l1: f64,
    /// Link 3 length (the tool row's `a`), m.
    pub l3: f64,
    /// Link masses, kg.
    pub m: [f64; 3],
    /// Gravity magnitude along -y, m/s^2.
    pub g: f64,
}

impl RprParams {
    /// The report's values: l1 = l3 = 0.8 m, 1 kg per link, g = 9.81 m/s^2.
    pub const REPORT: RprParams = RprParams { l1: 0.8, l3: 0.8, m: [1.0, 1.0, 1.0], g: 9.81 };

    /// The RPR arm with these parameters and the report's mass model: rods along x for
    /// links 1 and 3 (COM at the middle, Izz = Iyy = m l^2/12), a point mass for link 2.
    pub fn robot(&self) -> Robot {
        let lim_r = Limits { lower: -PI, upper: PI, velocity: 3.0, effort: 150.0 };
        let lim_p = Limits { lower: 0.0, upper: 6.0, velocity: 4.0, effort: 100.0 };
        let joints = vec![
            Joint::new("theta1", JointKind::Revolute, DhRow::IDENTITY)
                .with_limits(lim_r)
                .with_link(Link::rod_x(self.m[0], self.l1)),
            Joint::new("d2", JointKind::Prismatic, DhRow::new(PI / 2.0, self.l1, 0.0, 0.0))
                .with_limits(lim_p)
                .with_link(Link::point_mass(self.m[1], Vector3::zeros())),
            Joint::new("theta3", JointKind::Revolute, DhRow::new(-PI / 2.0, 0.0, 0.0, 0.0))
                .with_limits(lim_r)
                .with_link(Link::rod_x(self.m[2], self.l3)),
        ];
        Robot::new(
            "RPR arm",
            Convention::Modified,
            Vector3::new(0.0, -self.g, 0.0),
            joints,
            DhRow::new(0.0, self.l3, 0.0, 0.0),
        )
        .expect("RPR parameters give a valid robot")
    }
}

/// Random RPR arms: lengths 0.2..2 m, masses 0.1..5 kg, g 1..20 m/s^2.
pub fn rpr_params() -> impl Strategy<Value = RprParams> {
    (0.2f64..2.0, 0.2f64..2.0, 0.1f64..5.0, 0.1f64..5.0, 0.1f64..5.0, 1.0f64..20.0)
        .prop_map(|(l1, l3, m1, m2, m3, g)| RprParams { l1, l3, m: [m1, m2, m3], g })
}

/// Random RPR arms as robots (see [`rpr_params`]).
pub fn rpr_arms() -> impl Strategy<Value = Robot> {
    rpr_params().prop_map(|p| p.robot())
}
