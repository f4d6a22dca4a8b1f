//! MJCF export: structure, FK of the exported bodies computed here, inertial data back to
//! the links, gravity.
#![cfg(feature = "interop")]

mod xml_tree;

use nalgebra::{Isometry3, Matrix3, Point3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rpr_dh::strategy::{placed_robots, reference_frames, robots};
use rpr_dh::{Convention, DhRow, Joint, JointKind, Link, Robot, to_mjcf};
use xml_tree::{El, diff, parse, turn};

fn quat(e: &El, k: &str) -> UnitQuaternion<f64> {
    let v = e.nums(k);
    UnitQuaternion::from_quaternion(Quaternion::new(v[0], v[1], v[2], v[3]))
}

fn pose(e: &El) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(e.v3("pos")), quat(e, "quat"))
}

/// The chain of nested bodies, outermost first.
fn bodies(doc: &El) -> Vec<&El> {
    let mut out = vec![];
    let mut at = doc.kid("worldbody").unwrap();
    while let Some(b) = at.kid("body") {
        out.push(b);
        at = b;
    }
    out
}

#[test]
fn report_arm_model_has_hinges_a_slide_ranges_gravity_and_a_tool_site() {
    let robot = Robot::report_arm();
    let doc = parse(&to_mjcf(&robot));
    assert_eq!(doc.name, "mujoco");
    assert_eq!(doc.attr("model"), Some(robot.name()));
    assert_eq!(doc.kid("compiler").unwrap().attr("angle"), Some("radian"));
    assert_eq!(doc.kid("option").unwrap().v3("gravity"), Vector3::new(0.0, -9.81, 0.0));
    let b = bodies(&doc);
    assert_eq!(b.len(), 3);
    let kinds = ["hinge", "slide", "hinge"];
    for ((body, j), kind) in b.iter().zip(robot.joints()).zip(kinds) {
        let joints: Vec<&El> = body.all("joint").collect();
        assert_eq!(joints.len(), 1);
        assert_eq!(joints[0].attr("name"), Some(j.name.as_str()));
        assert_eq!(joints[0].attr("type"), Some(kind));
        assert_eq!(joints[0].v3("axis"), Vector3::z());
        assert_eq!(joints[0].attr("limited"), Some("true"));
        assert_eq!(joints[0].nums("range"), vec![j.limits.lower, j.limits.upper]);
        assert_eq!(joints[0].nums("actuatorfrcrange"), vec![-j.limits.effort, j.limits.effort]);
    }
    let site = b[2].kid("site").unwrap();
    assert_eq!(site.attr("name"), Some("tool"));
    assert_eq!(site.v3("pos"), Vector3::new(0.8, 0.0, 0.0));
}

#[test]
fn unbounded_joints_are_not_limited() {
    let text = rpr_dh::REPORT_ARM_TOML
        .replace("limits = { lower = \"-pi\", upper = \"pi\", velocity = 3.0, effort = 150.0 }", "");
    let robot = Robot::from_toml_str(&text).unwrap();
    let doc = parse(&to_mjcf(&robot));
    let j = bodies(&doc)[0].kid("joint").unwrap();
    assert_eq!(j.attr("limited"), Some("false"));
    assert_eq!(j.attr("range"), None);
    assert_eq!(j.attr("actuatorfrcrange"), None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Composing the bodies' pos/quat with the joints' motions gives rpr's frames (body i is
    /// the moved axis frame; DH frame i = body · post_i) and tool pose; the inertial blocks
    /// give back each link's mass, COM and inertia.
    #[test]
    fn bodies_reproduce_fk_and_inertia(robot in robots(1..=7), u in prop::collection::vec(0.0f64..1.0, 7)) {
        let q: Vec<f64> = robot.joints().iter().zip(&u).map(|(j, u)| j.limits.lower + (j.limits.upper - j.limits.lower) * u).collect();
        let doc = parse(&to_mjcf(&robot));
        prop_assert!((doc.kid("option").unwrap().v3("gravity") - robot.gravity()).norm() == 0.0);
        let b = bodies(&doc);
        prop_assert_eq!(b.len(), robot.dof());
        let frames = reference_frames(&robot, &q).unwrap();
        let mut t = Isometry3::identity();
        for (i, (body, j)) in b.iter().zip(robot.joints()).enumerate() {
            let joint = body.kid("joint").unwrap();
            let axis = joint.v3("axis");
            let motion = match (joint.attr("type").unwrap(), j.kind) {
                ("hinge", JointKind::Revolute) => Isometry3::rotation(axis * q[i]),
                ("slide", JointKind::Prismatic) => Isometry3::from_parts(Translation3::from(axis * q[i]), UnitQuaternion::identity()),
                (other, kind) => panic!("{other} for {kind:?}"),
            };
            t = t * pose(body) * motion;
            let post = robot.placements()[i].post;
            prop_assert!(diff(&(t * post), &frames[i]) < 1e-12);
            let inr = body.kid("inertial").unwrap();
            prop_assert_eq!(inr.num("mass"), j.link.mass);
            let d = inr.v3("diaginertia");
            let r = quat(inr, "quat").to_rotation_matrix();
            let in_body = turn(r.matrix(), &Matrix3::from_diagonal(&d));
            let back = turn(post.rotation.inverse().to_rotation_matrix().matrix(), &in_body);
            prop_assert!((back - j.link.inertia).abs().max() < 1e-12, "{}", (back - j.link.inertia).abs().max());
            let com = (post.inverse() * Point3::from(inr.v3("pos"))).coords;
            prop_assert!((com - j.link.com).norm() < 1e-12);
        }
        let site = b[robot.dof() - 1].kid("site").unwrap();
        prop_assert!(diff(&(t * pose(site)), &frames[robot.dof()]) < 1e-12);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Robots placed the URDF way: the first body carries the base, each body is the robot
    /// file's link frame (its joint's axis as written), the inertials are the links' data.
    #[test]
    fn placed_bodies_reproduce_fk_and_inertia(robot in placed_robots(1..=7), u in prop::collection::vec(0.0f64..1.0, 7)) {
        let q: Vec<f64> = robot.joints().iter().zip(&u).map(|(j, u)| j.limits.lower + (j.limits.upper - j.limits.lower) * u).collect();
        let doc = parse(&to_mjcf(&robot));
        let b = bodies(&doc);
        let frames = reference_frames(&robot, &q).unwrap();
        let mut t = Isometry3::identity();
        for (i, (body, j)) in b.iter().zip(robot.joints()).enumerate() {
            let joint = body.kid("joint").unwrap();
            let axis = joint.v3("axis");
            prop_assert!((axis - j.geometry.origin().unwrap().axis.into_inner()).norm() == 0.0);
            let motion = match j.kind {
                JointKind::Revolute => Isometry3::rotation(axis * q[i]),
                JointKind::Prismatic => Isometry3::from_parts(Translation3::from(axis * q[i]), UnitQuaternion::identity()),
            };
            t = t * pose(body) * motion;
            prop_assert!(diff(&t, &frames[i]) < 1e-12, "body {}: {}", i, diff(&t, &frames[i]));
            let inr = body.kid("inertial").unwrap();
            let r = quat(inr, "quat").to_rotation_matrix();
            let inertia = turn(r.matrix(), &Matrix3::from_diagonal(&inr.v3("diaginertia")));
            prop_assert!((inertia - j.link.inertia).abs().max() < 1e-12);
            prop_assert!((inr.v3("pos") - j.link.com).norm() == 0.0);
        }
        let site = b[robot.dof() - 1].kid("site").unwrap();
        prop_assert!(diff(&(t * pose(site)), &frames[robot.dof()]) < 1e-12);
    }

    /// A tensor exactly on the triangle limit (a flat plate: Izz = Ixx + Iyy), turned at
    /// random: the printed principal moments, parsed back, satisfy A + B >= C as MuJoCo checks
    /// it (f64 sums), and no balancing is asked for.
    #[test]
    fn on_limit_inertia_prints_moments_that_satisfy_the_triangle_inequality(
        (ixx, iyy) in (1e-4f64..1.0, 1e-4f64..1.0),
        (r, p, y) in (-3.1f64..3.1, -1.5f64..1.5, -3.1f64..3.1),
    ) {
        let rot = Rotation3::from_euler_angles(r, p, y);
        let diag = Matrix3::from_diagonal(&Vector3::new(ixx, iyy, ixx + iyy));
        let inertia = rot.matrix() * diag * rot.matrix().transpose();
        let xml = to_mjcf(&one_link(Link { mass: 1.0, com: Vector3::zeros(), inertia: (inertia + inertia.transpose()) * 0.5 }));
        prop_assert!(!xml.contains("balanceinertia"), "{}", xml);
        let d = bodies(&parse(&xml))[0].kid("inertial").unwrap().v3("diaginertia");
        for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
            prop_assert!(d[a] + d[b] >= d[c], "{} + {} < {}", d[a], d[b], d[c]);
        }
        prop_assert!((d.sum() - 2.0 * (ixx + iyy)).abs() < 1e-12);
    }
}

/// One revolute joint about z carrying `link`.
fn one_link(link: Link) -> Robot {
    let joint = Joint::new("q1", JointKind::Revolute, DhRow::IDENTITY).with_link(link);
    Robot::new("one link", Convention::Modified, Vector3::new(0.0, 0.0, -9.81), vec![joint], DhRow::IDENTITY)
        .unwrap()
}

#[test]
fn the_printed_on_limit_case_is_clamped() {
    // A plate with Ixx = 0.0026, Iyy = 0.0004, Izz = 0.003 turned 0.8 rad about x: its
    // eigenvalues come out as 0.0026, 0.003, 0.0003999999999999997 (so 0.0026 + 0.0004 - 3e-19
    // < 0.003), which MuJoCo refuses ("A + B >= C"), as it did "0.003 0.0026 0.0003999999999999999".
    let rot = Rotation3::from_euler_angles(0.8, 0.0, 0.0);
    let i = rot.matrix()
        * Matrix3::from_diagonal(&Vector3::new(0.0026, 0.0004, 0.003))
        * rot.matrix().transpose();
    let xml =
        to_mjcf(&one_link(Link { mass: 0.5, com: Vector3::zeros(), inertia: (i + i.transpose()) * 0.5 }));
    let d = bodies(&parse(&xml))[0].kid("inertial").unwrap().v3("diaginertia");
    for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        assert!(d[a] + d[b] >= d[c], "{} + {} < {}", d[a], d[b], d[c]);
    }
    assert!((d.sum() - 0.006).abs() < 1e-15, "{d}");
}

#[test]
fn a_link_that_breaks_the_triangle_inequality_is_balanced_by_mujoco_and_named() {
    // Puma-560-like published numbers: Izz = 0.35 > Ixx + Iyy = 0.3.
    let text = rpr_dh::REPORT_ARM_TOML.replacen(
        "inertia = { ixx = 0.0, iyy = 0.05333333333333334, izz = 0.05333333333333334 }",
        "inertia = { ixx = 0.1, iyy = 0.2, izz = 0.35 }",
        1,
    );
    let robot = Robot::from_toml_str(&text).unwrap();
    assert_eq!(robot.warnings().len(), 1, "{:?}", robot.warnings());
    let xml = to_mjcf(&robot);
    let doc = parse(&xml);
    assert_eq!(doc.kid("compiler").unwrap().attr("balanceinertia"), Some("true"));
    assert!(xml.contains("The inertia of theta1_link breaks the triangle inequality"), "{xml}");
    assert!(xml.contains("MuJoCo's dynamics differ from rpr's for these bodies"), "{xml}");
    // Written as given (MuJoCo does the balancing, as the comment says).
    let d = bodies(&doc)[0].kid("inertial").unwrap().v3("diaginertia");
    assert!((d.sum() - 0.65).abs() < 1e-15);
    // The report's arm itself needs nothing of the kind.
    assert!(!to_mjcf(&Robot::report_arm()).contains("balanceinertia"));
}

#[test]
fn empty_ranges_and_zero_efforts_are_not_written() {
    // MuJoCo refuses range[0] >= range[1] and actuatorfrcrange "0 0" (SolidWorks exports
    // write limit lower="0" upper="0" effort="0" for "not given").
    let text = rpr_dh::REPORT_ARM_TOML.replace(
        "limits = { lower = \"-pi\", upper = \"pi\", velocity = 3.0, effort = 150.0 }",
        "limits = { lower = 0.0, upper = 0.0, effort = 0.0 }",
    );
    let robot = Robot::from_toml_str(&text).unwrap();
    let xml = to_mjcf(&robot);
    let j = bodies(&parse(&xml))[0].kid("joint").unwrap().clone();
    assert_eq!(j.attr("limited"), Some("false"));
    assert_eq!((j.attr("range"), j.attr("actuatorfrcrange")), (None, None));
    assert!(xml.contains("joint \"theta1\": position limits [0.0, 0.0] written unlimited"), "{xml}");
    assert!(xml.contains("effort limit 0 not written"), "{xml}");
}

#[test]
fn armature_and_friction_become_armature_damping_and_frictionloss() {
    let robot = Robot::report_arm();
    let mut joints = robot.joints().to_vec();
    joints[1] = joints[1].clone().with_armature(0.5).with_friction(rpr_dh::Friction::new(2.0, 3.5));
    let doc = parse(&to_mjcf(&robot.with_joints(joints).unwrap()));
    let b = bodies(&doc);
    let j = b[1].kid("joint").unwrap();
    assert_eq!(
        (j.attr("armature"), j.attr("damping"), j.attr("frictionloss")),
        (Some("0.5"), Some("2.0"), Some("3.5"))
    );
    // Zero terms are MuJoCo's defaults and not written.
    let j0 = b[0].kid("joint").unwrap();
    assert_eq!((j0.attr("armature"), j0.attr("damping"), j0.attr("frictionloss")), (None, None, None));
}
