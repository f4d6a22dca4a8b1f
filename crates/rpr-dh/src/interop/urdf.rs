//! Export to URDF, the Unified Robot Description Format of ROS (read by RViz, Pinocchio,
//! MoveIt, Gazebo, MuJoCo's URDF loader, ...).

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};

use super::{
    ChainLink, UNBOUNDED_LIMIT, capsule_radius, chain, comment_safe, finite_limit, kind_words, names, num,
    offset_of, vec3, z_onto,
};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::{Joint, JointKind, Link, Offset, Robot};

/// The robot as a URDF document.
///
/// One `<joint>` per rpr joint (same name, `revolute`, `continuous` or `prismatic`), one
/// `<link>` per joint (`<name>_link`, with the link's mass, COM and inertia tensor about
/// the COM), a `base_link` (frame 0), and a `fixed` joint `tool_joint` to a massless link
/// `tool` at the tool frame. A joint given by an origin and axis keeps its `xyz`, `rpy` and
/// axis, and its link frame is the robot file's; a DH joint has axis z and origin
/// `post_{i-1} · pre_i`. A base offset becomes a root link `world` and a fixed joint
/// `base_joint` to `base_link` (none when the base is the identity). See the
/// [module docs](crate::interop) for frames, gravity (which URDF lacks: consumers must set
/// it) and unbounded limits. A joint's friction becomes `<dynamics damping friction>`
/// (viscous and Coulomb, as [`crate::from_urdf_str`] reads them back); URDF has no
/// armature field, so a nonzero armature is named in an XML comment and not written.
///
/// ```
/// let urdf = rpr_dh::to_urdf(&rpr_dh::Robot::report_arm());
/// assert!(urdf.starts_with("<?xml"));
/// assert!(urdf.contains(r#"<axis xyz="0.0 0.0 1.0"/>"#));
/// assert!(urdf.contains(r#"<link name="tool"/>"#));
/// assert!(!urdf.contains(r#"<link name="world""#)); // no base offset
/// ```
pub fn to_urdf(robot: &Robot) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    match write_urdf(&mut w, robot) {
        Ok(()) => String::from_utf8_lossy(&w.into_inner()).into_owned(),
        // Writing to a Vec<u8> has no I/O to fail.
        Err(e) => unreachable!("writing XML to memory failed: {e}"),
    }
}

fn comment(w: &mut Writer<Vec<u8>>, text: &str) -> io::Result<()> {
    w.write_event(Event::Comment(BytesText::from_escaped(format!(" {} ", comment_safe(text)))))
}

fn write_urdf(w: &mut Writer<Vec<u8>>, robot: &Robot) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("utf-8"), None)))?;
    comment(w, &header(robot))?;
    let chain = chain(robot);
    let names = names(robot);
    let g = robot.gravity();
    let radius = capsule_radius(&chain);
    w.create_element("robot").with_attribute(("name", robot.name())).write_inner_content(|w| {
        comment(
            w,
            &format!(
                "URDF has no gravity: readers assume (0, 0, -9.81) m/s^2. This robot's gravity is ({}) \
                 m/s^2 in the world frame (the root link); set it in the consumer (Pinocchio: \
                 model.gravity.linear). <rpr gravity> is rpr's extension, ignored by URDF readers.",
                vec3(&g).replace(' ', ", ")
            ),
        )?;
        w.create_element("rpr").with_attribute(("gravity", vec3(&g).as_str())).write_empty()?;
        if !robot.base().is_identity() {
            comment(w, "The robot file's [base]: frame 0 (base_link) in the world frame.")?;
            w.create_element("link").with_attribute(("name", names.world.as_str())).write_empty()?;
            fixed_joint(w, &names.base_joint, &names.world, &names.base, robot.base())?;
        }
        w.create_element("link").with_attribute(("name", names.base.as_str())).write_empty()?;
        let mut parent = names.base.as_str();
        for (i, (joint, link)) in robot.joints().iter().zip(&chain.links).enumerate() {
            let child = names.links[i].as_str();
            write_joint(w, joint, link, parent, child)?;
            let next =
                chain.links.get(i + 1).map_or(chain.tool.translation.vector, |l| l.origin.translation.vector);
            write_link(w, child, &joint.link, &link.inertia_frame, &next, radius)?;
            parent = child;
        }
        fixed_joint(w, &names.tool_joint, parent, &names.tool, &chain.tool_offset)?;
        w.create_element("link").with_attribute(("name", names.tool.as_str())).write_empty()?;
        Ok(())
    })?;
    Ok(())
}

/// The opening comment: who wrote the file and what its link frames are.
fn header(robot: &Robot) -> String {
    let placed = robot.joints().iter().filter(|j| j.dh().is_none()).count();
    format!(
        "Written by rpr from the robot file of {:?} ({} joints{}). Link frames: for joints given by \
         an origin and axis, the robot file's link frames; for DH joints, the joints' moved axis \
         frames (in modified DH, the DH frames).",
        robot.name(),
        robot.dof(),
        if placed == robot.dof() {
            " given by origin and axis".to_string()
        } else if placed == 0 {
            format!(", {} DH", robot.convention().as_str())
        } else {
            format!(", {placed} given by origin and axis, the others {} DH", robot.convention().as_str())
        }
    )
}

/// The `<joint>` of `joint` (placed as `link`) from `parent` to `child`, after a comment on
/// the limits it had to write as finite numbers.
fn write_joint(
    w: &mut Writer<Vec<u8>>,
    joint: &Joint,
    link: &ChainLink,
    parent: &str,
    child: &str,
) -> io::Result<()> {
    let lim = joint.limits;
    let continuous = joint.kind == JointKind::Revolute && lim.lower.is_infinite() && lim.upper.is_infinite();
    let kind = if continuous { "continuous" } else { kind_words(joint.kind).0 };
    let unbounded: Vec<&str> = [
        ("lower", lim.lower, !continuous),
        ("upper", lim.upper, !continuous),
        ("effort", lim.effort, true),
        ("velocity", lim.velocity, true),
    ]
    .iter()
    .filter(|(_, v, shown)| *shown && v.is_infinite())
    .map(|(n, _, _)| *n)
    .collect();
    if joint.armature != 0.0 {
        comment(
            w,
            &format!(
                "joint {:?}: armature {} not written (URDF has no armature field)",
                joint.name,
                num(joint.armature)
            ),
        )?;
    }
    if !unbounded.is_empty() {
        comment(
            w,
            &format!(
                "joint {:?}: unbounded {} written as +-{} (URDF needs finite numbers)",
                joint.name,
                unbounded.join(", "),
                num(UNBOUNDED_LIMIT)
            ),
        )?;
    }
    w.create_element("joint")
        .with_attributes([("name", joint.name.as_str()), ("type", kind)])
        .write_inner_content(|w| {
            w.create_element("parent").with_attribute(("link", parent)).write_empty()?;
            w.create_element("child").with_attribute(("link", child)).write_empty()?;
            origin(w, &link.offset)?;
            w.create_element("axis").with_attribute(("xyz", vec3(&link.axis).as_str())).write_empty()?;
            let effort = num(finite_limit(lim.effort));
            let velocity = num(finite_limit(lim.velocity));
            if continuous {
                w.create_element("limit")
                    .with_attributes([("effort", effort.as_str()), ("velocity", velocity.as_str())])
                    .write_empty()?;
            } else {
                let (lower, upper) = (num(finite_limit(lim.lower)), num(finite_limit(lim.upper)));
                w.create_element("limit")
                    .with_attributes([
                        ("lower", lower.as_str()),
                        ("upper", upper.as_str()),
                        ("effort", effort.as_str()),
                        ("velocity", velocity.as_str()),
                    ])
                    .write_empty()?;
            }
            if !joint.friction.is_zero() {
                let (damping, friction) = (num(joint.friction.viscous), num(joint.friction.coulomb));
                w.create_element("dynamics")
                    .with_attributes([("damping", damping.as_str()), ("friction", friction.as_str())])
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}

/// A `fixed` joint from `parent` to `child` at `at`.
fn fixed_joint(
    w: &mut Writer<Vec<u8>>,
    name: &str,
    parent: &str,
    child: &str,
    at: &Offset,
) -> io::Result<()> {
    w.create_element("joint").with_attributes([("name", name), ("type", "fixed")]).write_inner_content(
        |w| {
            w.create_element("parent").with_attribute(("link", parent)).write_empty()?;
            w.create_element("child").with_attribute(("link", child)).write_empty()?;
            origin(w, at)
        },
    )?;
    Ok(())
}

fn origin(w: &mut Writer<Vec<u8>>, at: &Offset) -> io::Result<()> {
    let (xyz, rpy) = (vec3(&at.xyz), vec3(&at.rpy));
    w.create_element("origin")
        .with_attributes([("xyz", xyz.as_str()), ("rpy", rpy.as_str())])
        .write_empty()?;
    Ok(())
}

/// A `<link>` whose inertia, given in DH frame i = `frame` (in the link frame), is
/// written with its origin at `frame · com` and axes turned by `frame`'s rotation, and
/// whose `<visual>` is a cylinder of `radius` from the link origin to `next` (the next
/// joint's origin, or the tool), for RViz.
fn write_link(
    w: &mut Writer<Vec<u8>>,
    name: &str,
    link: &Link,
    frame: &Isometry3<f64>,
    next: &Vector3<f64>,
    radius: f64,
) -> io::Result<()> {
    let el = w.create_element("link").with_attribute(("name", name));
    let length = next.norm();
    if *link == Link::MASSLESS && length <= 1e-9 {
        el.write_empty()?;
        return Ok(());
    }
    el.write_inner_content(|w| {
        if *link != Link::MASSLESS {
            w.create_element("inertial").write_inner_content(|w| {
                let com = Isometry3::from_parts((frame * Point3::from(link.com)).into(), frame.rotation);
                origin(w, &offset_of(&com))?;
                w.create_element("mass").with_attribute(("value", num(link.mass).as_str())).write_empty()?;
                let i = &link.inertia;
                let v = [i[(0, 0)], i[(0, 1)], i[(0, 2)], i[(1, 1)], i[(1, 2)], i[(2, 2)]].map(num);
                w.create_element("inertia")
                    .with_attributes([
                        ("ixx", v[0].as_str()),
                        ("ixy", v[1].as_str()),
                        ("ixz", v[2].as_str()),
                        ("iyy", v[3].as_str()),
                        ("iyz", v[4].as_str()),
                        ("izz", v[5].as_str()),
                    ])
                    .write_empty()?;
                Ok(())
            })?;
        }
        if length > 1e-9 {
            // A cylinder lies along z of its origin, centred on it.
            let at = Isometry3::from_parts((next * 0.5).into(), z_onto(&(next / length)));
            w.create_element("visual").write_inner_content(|w| {
                origin(w, &offset_of(&at))?;
                w.create_element("geometry").write_inner_content(|w| {
                    w.create_element("cylinder")
                        .with_attributes([("radius", num(radius).as_str()), ("length", num(length).as_str())])
                        .write_empty()?;
                    Ok(())
                })?;
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}
