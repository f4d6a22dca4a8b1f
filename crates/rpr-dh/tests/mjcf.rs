//! MJCF export: structure, FK of the exported bodies computed here, inertial data back to
//! the links, gravity.

mod xml_tree;

use nalgebra::{Isometry3, Matrix3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rpr_dh::strategy::reference_frames;
use rpr_dh::strategy::robots;
use rpr_dh::{JointKind, Robot, to_mjcf};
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
