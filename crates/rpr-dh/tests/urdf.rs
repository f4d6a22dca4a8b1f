//! URDF export and import: structure, FK of the exported file computed here from its
//! origins and axes, round trips, and import errors.
#![cfg(feature = "interop")]

mod xml_tree;

use std::f64::consts::PI;

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rpr_dh::strategy::{placed_robots, reference_frames, reference_tool_pose, robots};
use rpr_dh::{Convention, ImportError, JointKind, Robot, UNBOUNDED_LIMIT, from_urdf_str, to_urdf};
use xml_tree::{El, diff, origin, parse, turn};

/// Joint values inside the limits: `u` in [0, 1) mapped onto each range (or [-2, 2] when unbounded).
fn q_at(robot: &Robot, u: &[f64]) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .zip(u)
        .map(|(j, &u)| {
            let (lo, hi) = (j.limits.lower.max(-2.0), j.limits.upper.min(2.0));
            lo + (hi - lo) * u
        })
        .collect()
}

fn joints_of(doc: &El) -> Vec<&El> {
    doc.all("joint").collect()
}

/// FK of a URDF chain computed from its elements: `T = Π origin_k · Motion(axis_k, q_k)`,
/// every link frame by name, and the pose of the link called `tool`.
fn urdf_fk(doc: &El, q: &[f64]) -> (Vec<(String, Isometry3<f64>)>, Isometry3<f64>) {
    let mut frames = vec![];
    let mut t = Isometry3::identity();
    let mut k = 0;
    let mut parent = doc
        .all("link")
        .find(|l| !doc.all("joint").any(|j| j.kid("child").unwrap().attr("link") == l.attr("name")))
        .unwrap()
        .attr("name")
        .unwrap()
        .to_string();
    loop {
        let Some(j) =
            doc.all("joint").find(|j| j.kid("parent").unwrap().attr("link") == Some(parent.as_str()))
        else {
            break;
        };
        let axis = j.kid("axis").map(|a| a.v3("xyz").normalize()).unwrap_or(Vector3::x());
        let motion = match j.attr("type").unwrap() {
            "fixed" => Isometry3::identity(),
            "revolute" | "continuous" => {
                k += 1;
                Isometry3::rotation(axis * q[k - 1])
            }
            "prismatic" => {
                k += 1;
                Isometry3::from_parts(Translation3::from(axis * q[k - 1]), UnitQuaternion::identity())
            }
            other => panic!("{other}"),
        };
        t = t * origin(j) * motion;
        parent = j.kid("child").unwrap().attr("link").unwrap().to_string();
        frames.push((parent.clone(), t));
    }
    let tool = frames.iter().find(|(n, _)| n == "tool").unwrap().1;
    (frames, tool)
}

#[test]
fn report_arm_has_one_joint_per_rpr_joint_with_type_axis_and_limits() {
    let robot = Robot::report_arm();
    let doc = parse(&to_urdf(&robot));
    assert_eq!(doc.name, "robot");
    assert_eq!(doc.attr("name"), Some("RPR planar arm (ME-452)"));
    let joints = joints_of(&doc);
    assert_eq!(joints.len(), 4);
    let want = [("theta1", "revolute"), ("d2", "prismatic"), ("theta3", "revolute"), ("tool_joint", "fixed")];
    for (j, (name, kind)) in joints.iter().zip(want) {
        assert_eq!(j.attr("name"), Some(name));
        assert_eq!(j.attr("type"), Some(kind));
    }
    for (j, rj) in joints.iter().zip(robot.joints()) {
        assert_eq!(j.kid("axis").unwrap().v3("xyz"), Vector3::z());
        let l = j.kid("limit").unwrap();
        assert_eq!(l.num("lower"), rj.limits.lower);
        assert_eq!(l.num("upper"), rj.limits.upper);
        assert_eq!(l.num("effort"), rj.limits.effort);
        assert_eq!(l.num("velocity"), rj.limits.velocity);
    }
    // base_link, three links, tool; gravity carried in the extension element.
    assert_eq!(doc.all("link").count(), 5);
    assert_eq!(doc.kid("rpr").unwrap().v3("gravity"), Vector3::new(0.0, -9.81, 0.0));
    // The report's FK value at q = (0, 2, 0): (1.6, -2.0).
    let (_, tool) = urdf_fk(&doc, &[0.0, 2.0, 0.0]);
    assert!((tool.translation.vector - Vector3::new(1.6, -2.0, 0.0)).norm() < 1e-12);
}

#[test]
fn unbounded_limits_become_continuous_or_large_finite_values() {
    let mut text = rpr_dh::REPORT_ARM_TOML.to_string();
    // theta1 and d2 without limits.
    text = text.replace("limits = { lower = \"-pi\", upper = \"pi\", velocity = 3.0, effort = 150.0 }", "");
    text = text.replace(
        "limits = { lower = 0.0, upper = 6.0, velocity = 4.0, effort = 100.0 }",
        "limits = { upper = 6.0 }",
    );
    let robot = Robot::from_toml_str(&text).unwrap();
    let urdf = to_urdf(&robot);
    let doc = parse(&urdf);
    let j = joints_of(&doc);
    assert_eq!(j[0].attr("type"), Some("continuous"));
    assert_eq!(j[0].kid("limit").unwrap().num("effort"), UNBOUNDED_LIMIT);
    assert_eq!(j[1].attr("type"), Some("prismatic"));
    let l = j[1].kid("limit").unwrap();
    assert_eq!((l.num("lower"), l.num("upper")), (-UNBOUNDED_LIMIT, 6.0));
    assert!(urdf.contains("joint \"d2\": unbounded lower, effort, velocity written as +-1e16"), "{urdf}");
    // And back: infinite again.
    let back = from_urdf_str(&urdf, "arm.urdf").unwrap();
    assert_eq!(back.joint(0).limits, rpr_dh::Limits::UNBOUNDED);
    assert_eq!(back.joint(1).limits.lower, f64::NEG_INFINITY);
    assert_eq!(back.joint(1).limits.upper, 6.0);
    assert_eq!(back.joint(1).limits.effort, f64::INFINITY);
}

/// Link i's mass, COM in the base frame and inertia in base axes at the given frames.
fn world_inertia(robot: &Robot, frames: &[Isometry3<f64>]) -> Vec<(f64, Vector3<f64>, Matrix3<f64>)> {
    robot
        .joints()
        .iter()
        .zip(frames)
        .map(|(j, f)| {
            let r = f.rotation.to_rotation_matrix();
            (j.link.mass, (f * Point3::from(j.link.com)).coords, turn(r.matrix(), &j.link.inertia))
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Inertial blocks give back the link's mass, COM and inertia (frame i = link frame · post_i);
    /// joint types, axes and limits match.
    #[test]
    fn inertial_blocks_reproduce_the_links(robot in robots(1..=7)) {
        let doc = parse(&to_urdf(&robot));
        let joints = joints_of(&doc);
        prop_assert_eq!(joints.len(), robot.dof() + 1);
        for (i, (j, rj)) in joints.iter().zip(robot.joints()).enumerate() {
            prop_assert_eq!(j.attr("name"), Some(rj.name.as_str()));
            let kind = match rj.kind { JointKind::Revolute => "revolute", JointKind::Prismatic => "prismatic" };
            prop_assert_eq!(j.attr("type"), Some(kind));
            prop_assert_eq!(j.kid("axis").unwrap().v3("xyz"), Vector3::z());
            let l = j.kid("limit").unwrap();
            prop_assert_eq!((l.num("lower"), l.num("upper")), (rj.limits.lower, rj.limits.upper));
            let child = j.kid("child").unwrap().attr("link").unwrap();
            let link = doc.all("link").find(|l| l.attr("name") == Some(child)).unwrap();
            let inertial = link.kid("inertial").unwrap();
            let f = origin(inertial);
            let post = robot.placements()[i].post;
            let com = (post.inverse() * f * Point3::origin()).coords;
            let e = inertial.kid("inertia").unwrap();
            let raw = Matrix3::new(
                e.num("ixx"), e.num("ixy"), e.num("ixz"),
                e.num("ixy"), e.num("iyy"), e.num("iyz"),
                e.num("ixz"), e.num("iyz"), e.num("izz"),
            );
            let r = (post.rotation.inverse() * f.rotation).to_rotation_matrix();
            let inertia = turn(r.matrix(), &raw);
            prop_assert_eq!(inertial.kid("mass").unwrap().num("value"), rj.link.mass);
            prop_assert!((com - rj.link.com).norm() < 1e-12);
            prop_assert!((inertia - rj.link.inertia).abs().max() < 1e-12);
        }
        prop_assert_eq!(joints[robot.dof()].attr("type"), Some("fixed"));
        // Each visual cylinder runs from its link's origin to the next joint's (or the tool's).
        for (i, j) in joints.iter().take(robot.dof()).enumerate() {
            let child = j.kid("child").unwrap().attr("link").unwrap();
            let link = doc.all("link").find(|l| l.attr("name") == Some(child)).unwrap();
            let next = origin(joints[i + 1]).translation.vector;
            match link.kid("visual") {
                Some(v) => {
                    let at = origin(v);
                    let len = v.kid("geometry").unwrap().kid("cylinder").unwrap().num("length");
                    let half = at.rotation * Vector3::z() * (len / 2.0);
                    let (a, b) = (at.translation.vector - half, at.translation.vector + half);
                    prop_assert!(a.norm() < 1e-12 && (b - next).norm() < 1e-12, "{} {}", a, b);
                }
                None => prop_assert!(next.norm() < 1e-9),
            }
        }
    }

    /// FK from the exported URDF's origins and axes equals rpr's FK, both conventions.
    #[test]
    fn urdf_fk_equals_rpr_fk(robot in robots(1..=7), u in prop::collection::vec(0.0f64..1.0, 7)) {
        let q = q_at(&robot, &u);
        let doc = parse(&to_urdf(&robot));
        let (links, tool) = urdf_fk(&doc, &q);
        let frames = reference_frames(&robot, &q).unwrap();
        prop_assert!(diff(&tool, &frames[robot.dof()]) < 1e-12);
        for i in 0..robot.dof() {
            // URDF link i is the moved axis frame; DH frame i = link frame · post_i.
            let dh = links[i].1 * robot.placements()[i].post;
            prop_assert!(diff(&dh, &frames[i]) < 1e-12, "frame {}: {}", i + 1, diff(&dh, &frames[i]));
        }
    }

    /// TOML -> URDF -> TOML keeps tool pose, frames' origins and axes of motion, each link's
    /// inertia in the base frame, limits, names and gravity at random q; modified-DH robots
    /// come back equal number for number.
    #[test]
    fn toml_urdf_toml_round_trip(robot in robots(1..=7), u in prop::collection::vec(0.0f64..1.0, 7)) {
        let robot = Robot::from_toml_str(&robot.to_toml_string()).unwrap();
        let urdf = to_urdf(&robot);
        let back = from_urdf_str(&urdf, "random.urdf").unwrap();
        let back = Robot::from_toml_str(&back.to_toml_string()).unwrap();
        prop_assert_eq!(back.convention(), Convention::Modified);
        prop_assert_eq!(back.dof(), robot.dof());
        prop_assert_eq!(back.name(), robot.name());
        prop_assert!((back.gravity() - robot.gravity()).norm() < 1e-12);
        let q = q_at(&robot, &u);
        let (a, b) = (reference_frames(&robot, &q).unwrap(), reference_frames(&back, &q).unwrap());
        prop_assert!(diff(&a[robot.dof()], &b[robot.dof()]) < 1e-12);
        // The frames differ between conventions but the bodies they carry do not.
        let (wa, wb) = (world_inertia(&robot, &a), world_inertia(&back, &b));
        for (i, ((ma, ca, ia), (mb, cb, ib))) in wa.iter().zip(&wb).enumerate() {
            prop_assert_eq!(ma, mb);
            prop_assert!((ca - cb).norm() < 1e-12, "link {}", i + 1);
            prop_assert!((ia - ib).abs().max() < 1e-12, "link {}", i + 1);
        }
        for (ja, jb) in robot.joints().iter().zip(back.joints()) {
            prop_assert_eq!(&ja.name, &jb.name);
            prop_assert_eq!(ja.kind, jb.kind);
            prop_assert_eq!(ja.limits, jb.limits);
        }
        if robot.convention() == Convention::Modified {
            for (ja, jb) in robot.joints().iter().zip(back.joints()) {
                for (x, y) in [(ja.dh().unwrap().alpha, jb.dh().unwrap().alpha), (ja.dh().unwrap().a, jb.dh().unwrap().a), (ja.dh().unwrap().d, jb.dh().unwrap().d), (ja.dh().unwrap().theta, jb.dh().unwrap().theta)] {
                    prop_assert!((x - y).abs() < 1e-12, "{}: {} vs {}", ja.name, x, y);
                }
                prop_assert!((ja.link.com - jb.link.com).norm() < 1e-12);
                prop_assert!((ja.link.inertia - jb.link.inertia).abs().max() < 1e-12);
                prop_assert_eq!(ja.link.mass, jb.link.mass);
            }
            let (ta, tb) = (robot.tool().dh().unwrap(), back.tool().dh().unwrap());
            for (x, y) in [(ta.alpha, tb.alpha), (ta.a, tb.a), (ta.d, tb.d), (ta.theta, tb.theta)] {
                prop_assert!((x - y).abs() < 1e-12, "tool: {} vs {}", x, y);
            }
        }
    }

    /// A general serial URDF (arbitrary axes, origins after the first joint, fixed joints in
    /// the middle, inertial frames turned, a tool with mass) imports to a robot whose FK and
    /// link inertias in the base frame equal the URDF's own.
    #[test]
    fn general_urdf_imports_with_the_same_kinematics_and_inertia(
        n in 1usize..=5,
        params in prop::collection::vec(
            (prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-PI..PI), prop::array::uniform3(-1.0f64..1.0),
             any::<bool>(), any::<bool>(), 0.1f64..3.0, prop::array::uniform3(-0.3f64..0.3), prop::array::uniform3(-PI..PI)),
            6),
        u in prop::collection::vec(0.0f64..1.0, 6),
    ) {
        let mut s = String::from("<robot name=\"general\">\n<link name=\"l0\"/>\n");
        let mut parent = "l0".to_string();
        let inertial = |m: f64, c: [f64; 3], r: [f64; 3]| format!(
            "<inertial><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><mass value=\"{m}\"/>\
             <inertia ixx=\"0.3\" iyy=\"0.2\" izz=\"0.25\" ixy=\"0.01\" ixz=\"-0.02\" iyz=\"0.03\"/></inertial>",
            c[0], c[1], c[2], r[0], r[1], r[2]);
        for (i, (xyz, r, axis, prismatic, fixed_after, m, c, ir)) in params.iter().take(n).enumerate() {
            // Half the chains start with a joint that a DH row reaches (axis: the base z, origin
            // on it), so that both output forms are drawn.
            let reachable = *prismatic ^ *fixed_after;
            let (xyz, r) = if i == 0 && reachable { ([0.0, 0.0, xyz[2]], [0.0, 0.0, r[2]]) } else { (*xyz, *r) };
            let axis = if i == 0 && reachable { [0.0, 0.0, 1.0] } else { *axis };
            let kind = if *prismatic { "prismatic" } else { "revolute" };
            s += &format!(
                "<joint name=\"j{i}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"m{i}\"/>\
                 <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/>\
                 <limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"3\"/></joint>\n",
                xyz[0], xyz[1], xyz[2], r[0], r[1], r[2], axis[0], axis[1], axis[2]);
            s += &format!("<link name=\"m{i}\">{}</link>\n", inertial(*m, *c, *ir));
            parent = format!("m{i}");
            if *fixed_after {
                s += &format!(
                    "<joint name=\"f{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"x{i}\"/>\
                     <origin xyz=\"{} 0.1 {}\" rpy=\"0.3 {} 0.2\"/></joint>\n<link name=\"x{i}\">{}</link>\n",
                    c[0], c[1], ir[0], inertial(0.5, [0.1, 0.0, 0.2], [0.0, 0.4, 0.0]));
                parent = format!("x{i}");
            }
        }
        s += &format!("<joint name=\"tj\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"tool\"/>\
            <origin xyz=\"0.2 -0.1 0.3\" rpy=\"0.5 -0.7 1.1\"/></joint>\n<link name=\"tool\">{}</link>\n</robot>\n",
            inertial(0.2, [0.0, 0.0, 0.05], [0.0, 0.0, 0.0]));
        let robot = from_urdf_str(&s, "general.urdf").unwrap_or_else(|e| panic!("{e}\n{s}"));
        prop_assert_eq!(robot.dof(), n);
        let q: Vec<f64> = u.iter().take(n).map(|u| -2.0 + 4.0 * u).collect();
        let doc = parse(&s);
        let (links, tool) = urdf_fk(&doc, &q);
        let rf = reference_frames(&robot, &q).unwrap();
        prop_assert!(diff(&tool, &rf[n]) < 1e-12, "{}", diff(&tool, &rf[n]));
        // Total spatial inertia of each moving body (its link plus the links fixed to it), in the base frame.
        let body_of = |name: &str| -> usize { name[1..].parse().unwrap() };
        let mut want = vec![(0.0, Vector3::zeros(), Matrix3::zeros()); n];
        for (name, frame) in &links {
            let l = doc.all("link").find(|l| l.attr("name") == Some(name.as_str())).unwrap();
            let Some(inr) = l.kid("inertial") else { continue };
            let body = if name == "tool" { n - 1 } else { body_of(name) };
            let f = frame * origin(inr);
            let m = inr.kid("mass").unwrap().num("value");
            let e = inr.kid("inertia").unwrap();
            let raw = Matrix3::new(e.num("ixx"), e.num("ixy"), e.num("ixz"), e.num("ixy"), e.num("iyy"), e.num("iyz"),
                e.num("ixz"), e.num("iyz"), e.num("izz"));
            // Inertia about the base origin: moments and first moments add.
            let c = f.translation.vector;
            let about_origin = turn(f.rotation.to_rotation_matrix().matrix(), &raw)
                + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
            want[body].0 += m;
            want[body].1 += c * m;
            want[body].2 += about_origin;
        }
        for (i, (j, f)) in robot.joints().iter().zip(&rf).enumerate() {
            let c = (f * Point3::from(j.link.com)).coords;
            let about_origin = turn(f.rotation.to_rotation_matrix().matrix(), &j.link.inertia)
                + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * j.link.mass;
            prop_assert!((j.link.mass - want[i].0).abs() < 1e-12);
            prop_assert!((c * j.link.mass - want[i].1).norm() < 1e-11, "link {i}");
            prop_assert!((about_origin - want[i].2).abs().max() < 1e-11, "link {i}");
        }
    }
}

fn import_err(text: &str) -> ImportError {
    from_urdf_str(text, "bad.urdf").unwrap_err()
}

/// A robot with links a and b (and c in `HEAD3`).
const HEAD: &str = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n";
const HEAD3: &str = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<link name=\"c\"/>\n";

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>{extra}</joint>\n"
    )
}

#[test]
fn a_tree_whose_chains_tie_is_an_error_listing_the_candidate_tips() {
    let text = format!(
        "{HEAD3}{}{}</robot>",
        joint("left", "revolute", "a", "b", "<axis xyz=\"0 0 1\"/>"),
        joint("right", "revolute", "a", "c", "<axis xyz=\"0 0 1\"/>")
    );
    let e = import_err(&text);
    assert!(
        matches!(&e, ImportError::AmbiguousChain { movable: 1, candidates, .. } if candidates == &["b", "c"]),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_eq!(
        msg,
        "bad.urdf: the URDF has several chains with 1 movable joints; choose one with --tip: b, c"
    );
    // With a tip, the other branch is locked.
    let i = rpr_dh::import_urdf(&text, "tree.urdf", Some("c")).unwrap();
    assert_eq!((i.robot.dof(), i.robot.joint(0).name.as_str()), (1, "right"));
    assert_eq!(i.locked, ["left"]);
}

#[test]
fn a_first_joint_that_no_dh_row_reaches_imports_as_origin_and_axis_joints() {
    // Axis tilted towards the base x axis, then an origin off the plane of base x and the axis:
    // once refused, now origin/axis joints with the file's numbers and the same kinematics.
    for extra in
        ["<origin rpy=\"0 1.0 0\"/><axis xyz=\"0 0 1\"/>", "<origin xyz=\"0 0.5 0\"/><axis xyz=\"0 0 1\"/>"]
    {
        let text = format!("{HEAD}{}</robot>", joint("j", "revolute", "a", "b", extra));
        let i = rpr_dh::import_urdf(&text, "first.urdf", None).unwrap();
        assert!(!i.dh, "{text}");
        let o = i.robot.joint(0).geometry.origin().copied().unwrap();
        let doc = parse(&text);
        let want = origin(doc.all("joint").next().unwrap());
        assert!(diff(&o.offset.transform(), &want) < 1e-15);
        assert_eq!(o.axis.into_inner(), Vector3::z());
        for q in [0.0, 0.7, -2.0] {
            let t = reference_tool_pose(&i.robot, &[q]).unwrap();
            assert!(diff(&t, &(want * Isometry3::rotation(Vector3::z() * q))) < 1e-15);
        }
    }
}

#[test]
fn floating_and_planar_joints_are_errors_naming_them() {
    for kind in ["floating", "planar", "ball"] {
        let text = format!("{HEAD}{}</robot>", joint("free", kind, "a", "b", ""));
        let msg = import_err(&text).to_string();
        assert!(msg.contains(&format!("joint \"free\" is of type \"{kind}\"")), "{msg}");
        assert!(msg.contains("rpr supports revolute, continuous, prismatic and fixed"), "{msg}");
    }
}

#[test]
fn other_import_errors_name_what_is_wrong() {
    let cases: Vec<(String, &str)> = vec![
        ("<robot><link name=\"a\">\n</robot>".into(), "bad.urdf:2:"),
        ("<sdf/>".into(), "the root element is <sdf>"),
        ("<robot name=\"empty\"/>".into(), "bad.urdf: the URDF has no <link>"),
        (
            format!("{HEAD}{}</robot>", joint("j", "revolute", "a", "zz", "")),
            "its child link \"zz\" is not defined",
        ),
        (
            format!("{HEAD}{}</robot>", joint("j", "revolute", "a", "b", "<origin xyz=\"0 0 x\"/>")),
            "joint \"j\": <origin xyz>=\"0 0 x\" is not a number",
        ),
        (
            format!("{HEAD}{}</robot>", joint("j", "revolute", "a", "b", "<axis xyz=\"0 0 0\"/>")),
            "<axis xyz>=\"0 0 0\" is zero",
        ),
        (
            format!(
                "{HEAD3}{}{}</robot>",
                joint("j", "revolute", "a", "b", ""),
                joint("k", "revolute", "b", "c", "<mimic joint=\"j\"/>")
            ),
            "joint \"k\" mimics joint \"j\"",
        ),
        (
            format!("{HEAD}{}</robot>", joint("j", "fixed", "a", "b", "")),
            "no revolute, continuous or prismatic joint",
        ),
        (
            format!(
                "{HEAD}{}</robot>",
                joint(
                    "j",
                    "revolute",
                    "a",
                    "b",
                    "<axis xyz=\"0 0 1\"/><limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"
                )
            ),
            "has lower > upper",
        ),
        (
            format!(
                "{HEAD}{}{}</robot>",
                joint("j", "revolute", "a", "b", ""),
                joint("k", "revolute", "a", "b", "")
            ),
            "link \"b\" is the child of joints",
        ),
    ];
    for (text, want) in cases {
        let msg = import_err(&text).to_string();
        assert!(msg.contains(want), "{msg}\nwanted: {want}");
    }
}

#[test]
fn urdf_without_rpr_gravity_gets_urdf_gravity() {
    let text = format!("{HEAD}{}</robot>", joint("j", "continuous", "a", "b", "<axis xyz=\"0 0 1\"/>"));
    let robot = from_urdf_str(&text, "plain.urdf").unwrap();
    assert_eq!(robot.gravity(), Vector3::new(0.0, 0.0, -9.81));
    assert_eq!(robot.joint(0).limits, rpr_dh::Limits::UNBOUNDED);
}

#[test]
fn names_with_xml_characters_survive_export_and_import() {
    let text = rpr_dh::REPORT_ARM_TOML
        .replace("name = \"RPR planar arm (ME-452)\"", "name = \"arm <a & b> \\\"q\\\" -- x\"")
        .replace("name = \"d2\"", "name = \"d<2>&\"");
    let robot = Robot::from_toml_str(&text).unwrap();
    for xml in [to_urdf(&robot), rpr_dh::to_mjcf(&robot)] {
        let doc = parse(&xml);
        assert!(doc.attr("name").or(doc.attr("model")) == Some(robot.name()), "{xml}");
    }
    let back = from_urdf_str(&to_urdf(&robot), "x.urdf").unwrap();
    assert_eq!(back.name(), robot.name());
    assert_eq!(back.joint(1).name, "d<2>&");
}

#[test]
fn fixed_joints_before_the_first_moving_joint_fold_into_its_row() {
    // base --fixed (up 0.3, turned 0.5 about z)--> plate --revolute about z--> l1 --fixed--> tool
    let text = r#"<robot name="on a plate">
      <link name="base"/><link name="plate"/><link name="l1"/><link name="tool"/>
      <joint name="mount" type="fixed"><parent link="base"/><child link="plate"/>
        <origin xyz="0 0 0.3" rpy="0 0 0.5"/></joint>
      <joint name="q1" type="revolute"><parent link="plate"/><child link="l1"/>
        <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
      <joint name="tcp" type="fixed"><parent link="l1"/><child link="tool"/>
        <origin xyz="0.5 0 0"/></joint>
    </robot>"#;
    let robot = from_urdf_str(text, "plate.urdf").unwrap();
    assert_eq!(robot.dof(), 1);
    let dh = robot.joint(0).dh().unwrap();
    assert!((dh.d - 0.4).abs() < 1e-15 && (dh.theta - 0.5).abs() < 1e-15, "{dh:?}");
    let t = reference_tool_pose(&robot, &[0.25]).unwrap();
    let want = Vector3::new(0.5 * 0.75f64.cos(), 0.5 * 0.75f64.sin(), 0.4);
    assert!((t.translation.vector - want).norm() < 1e-15);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Robots placed the URDF way (origin/axis joints, a base, an xyz/rpy tool): FK from the
    /// exported URDF's own elements (root link `world`, the base as a fixed joint) gives rpr's
    /// link frames and tool pose; the inertial blocks are the links' data in their own frames.
    #[test]
    fn placed_robots_export_their_own_frames(robot in placed_robots(1..=7), u in prop::collection::vec(0.0f64..1.0, 7)) {
        let q = q_at(&robot, &u);
        let urdf = to_urdf(&robot);
        let doc = parse(&urdf);
        let has_world = doc.all("link").any(|l| l.attr("name") == Some("world"));
        prop_assert_eq!(has_world, !robot.base().is_identity());
        let (links, tool) = urdf_fk(&doc, &q);
        let frames = reference_frames(&robot, &q).unwrap();
        prop_assert!(diff(&tool, &frames[robot.dof()]) < 1e-12);
        for (i, j) in robot.joints().iter().enumerate() {
            let name = format!("{}_link", j.name);
            let f = links.iter().find(|(n, _)| *n == name).unwrap().1;
            prop_assert!(diff(&f, &frames[i]) < 1e-12, "link {}", i + 1);
            let el = doc.all("link").find(|l| l.attr("name") == Some(name.as_str())).unwrap();
            let inertial = el.kid("inertial").unwrap();
            prop_assert!((origin(inertial).translation.vector - j.link.com).norm() == 0.0);
            prop_assert_eq!(inertial.kid("mass").unwrap().num("value"), j.link.mass);
        }
    }

    /// Export then import of placed robots: the same tool pose and link inertias (1e-12); the
    /// import keeps origin/axis joints with the very numbers written (or, when the chain
    /// happens to be a DH chain, DH rows with the same kinematics).
    #[test]
    fn placed_robots_round_trip_through_urdf(robot in placed_robots(1..=7), u in prop::collection::vec(0.0f64..1.0, 7)) {
        let import = rpr_dh::import_urdf(&to_urdf(&robot), "placed.urdf", None).unwrap();
        prop_assert!(import.locked.is_empty() && import.dropped.is_empty());
        let back = Robot::from_toml_str(&import.robot.to_toml_string()).unwrap();
        same_robot(&robot, &back, &q_at(&robot, &u))?;
        if !import.dh {
            prop_assert_eq!(back.base(), robot.base());
            prop_assert_eq!(back.tool(), robot.tool());
            for (a, b) in robot.joints().iter().zip(back.joints()) {
                let (oa, ob) = (a.geometry.origin().unwrap(), b.geometry.origin().unwrap());
                prop_assert_eq!(oa.offset, ob.offset);
                prop_assert!((oa.axis.into_inner() - ob.axis.into_inner()).norm() < 1e-15);
                prop_assert_eq!(a.link.mass, b.link.mass);
                prop_assert_eq!(a.link.com, b.link.com);
                prop_assert!((a.link.inertia - b.link.inertia).abs().max() < 1e-15);
            }
        }
    }

    /// DH robots with a base offset: exported with a root link `world`, imported with the
    /// same kinematics and inertias (as DH rows behind a base, or origin/axis joints).
    #[test]
    fn dh_robots_with_a_base_round_trip_through_urdf(
        robot in robots(1..=7),
        base in rpr_dh::strategy::offset(),
        u in prop::collection::vec(0.0f64..1.0, 7),
    ) {
        let robot = robot.with_base(base).unwrap();
        let back = from_urdf_str(&to_urdf(&robot), "based.urdf").unwrap();
        same_robot(&robot, &back, &q_at(&robot, &u))?;
    }

    /// Any robot rewritten with origin/axis joints (`as_placed`) survives the round trip too.
    #[test]
    fn as_placed_robots_round_trip_through_urdf(robot in robots(1..=7), u in prop::collection::vec(0.0f64..1.0, 7)) {
        let placed = rpr_dh::strategy::as_placed(&robot);
        let back = from_urdf_str(&to_urdf(&placed), "as-placed.urdf").unwrap();
        same_robot(&placed, &back, &q_at(&robot, &u))?;
    }
}

/// Same names, kinds, limits and gravity; the same tool pose and each link's mass, COM and
/// inertia in the world frame at `q`, to 1e-12.
fn same_robot(a: &Robot, b: &Robot, q: &[f64]) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.dof(), b.dof());
    prop_assert_eq!(a.name(), b.name());
    prop_assert!((a.gravity() - b.gravity()).norm() < 1e-12);
    for (ja, jb) in a.joints().iter().zip(b.joints()) {
        prop_assert_eq!(&ja.name, &jb.name);
        prop_assert_eq!(ja.kind, jb.kind);
        prop_assert_eq!(ja.limits, jb.limits);
    }
    let (fa, fb) = (reference_frames(a, q).unwrap(), reference_frames(b, q).unwrap());
    prop_assert!(diff(&fa[a.dof()], &fb[b.dof()]) < 1e-12, "tool: {}", diff(&fa[a.dof()], &fb[b.dof()]));
    for (i, ((ma, ca, ia), (mb, cb, ib))) in
        world_inertia(a, &fa).iter().zip(&world_inertia(b, &fb)).enumerate()
    {
        prop_assert!((ma - mb).abs() < 1e-12, "link {}", i + 1);
        prop_assert!((ca - cb).norm() < 1e-12, "link {}: {}", i + 1, (ca - cb).norm());
        prop_assert!((ia - ib).abs().max() < 1e-12, "link {}: {}", i + 1, (ia - ib).abs().max());
    }
    Ok(())
}

#[test]
fn an_imported_robot_with_a_diagonal_axis_reads_back_from_its_file_equal() {
    // The urdf_import fuzz target's first find: an export of configs/planar-3r-standard.toml
    // with one axis changed to "1.0 0.0 1.0".
    let text = include_str!("urdf_fixtures/fuzz_axis_round_trip.urdf");
    let robot = rpr_dh::import_urdf(text, "fuzz.urdf", None).unwrap().robot;
    let again = rpr_dh::Robot::from_toml_str(&robot.to_toml_string()).unwrap();
    assert_eq!(robot, again);
}

/// `<dynamics damping friction>` is the joint's viscous and Coulomb friction, both ways;
/// URDF has no armature, so export names it in a comment and import reads 0.
#[test]
fn joint_dynamics_are_viscous_and_coulomb_friction_both_ways() {
    let text = format!(
        "{HEAD}{}</robot>\n",
        joint(
            "j",
            "revolute",
            "a",
            "b",
            "<axis xyz=\"0 0 1\"/><dynamics damping=\"0.7\" friction=\"1.25\"/>"
        )
    );
    let r = from_urdf_str(&text, "d.urdf").unwrap();
    assert_eq!(r.joint(0).friction, rpr_dh::Friction::new(0.7, 1.25));
    let with_armature = {
        let j = r.joint(0).clone().with_armature(0.3);
        r.with_joints(vec![j]).unwrap()
    };
    let urdf = to_urdf(&with_armature);
    let doc = parse(&urdf);
    let d = doc.all("joint").find(|j| j.attr("name") == Some("j")).unwrap().kid("dynamics").unwrap();
    assert_eq!((d.attr("damping"), d.attr("friction")), (Some("0.7"), Some("1.25")));
    assert!(urdf.contains("armature 0.3 not written"), "{urdf}");
    let back = from_urdf_str(&urdf, "back.urdf").unwrap();
    assert_eq!((back.joint(0).friction, back.joint(0).armature), (r.joint(0).friction, 0.0));
    // No friction: no <dynamics>.
    assert!(!to_urdf(&Robot::report_arm()).contains("<dynamics"));
    // A negative damping is refused by the robot's validation, naming the joint.
    let bad = format!(
        "{HEAD}{}</robot>\n",
        joint("j", "revolute", "a", "b", "<axis xyz=\"0 0 1\"/><dynamics damping=\"-1\"/>")
    );
    let msg = import_err(&bad).to_string();
    assert!(msg.contains("friction.viscous") && msg.contains("-1") && msg.contains("bad.urdf"), "{msg}");
}
