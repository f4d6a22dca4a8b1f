//! Export to MJCF, the model format of the MuJoCo simulator.

use std::io;

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, SymmetricEigen, UnitQuaternion, Vector3};
use quick_xml::Writer;
use quick_xml::events::{BytesText, Event};

use super::{
    ChainLink, capsule_radius, chain, comment_safe, kind_words, link_names, num, rotate_inertia, vec3,
};
use crate::{Link, Robot};

/// The robot as an MJCF (MuJoCo) model.
///
/// Nested `<body>`s named `<joint>_link`, one per rpr joint, each placed at the joint's
/// origin `post_{i-1} · pre_i` (the same link frames as [`crate::to_urdf`]) and holding a
/// `hinge` or `slide` joint about its z axis, an `<inertial>` with the link's mass, COM
/// (`pos`) and inertia tensor about the COM (principal moments and axes), and a
/// thin capsule to the next body for the viewer (no collisions, no mass:
/// `inertiafromgeom="false"`). Massless links and zero principal moments are raised to
/// [`MJCF_MIN_INERTIA`], since MuJoCo refuses them. The tool is a `<site name="tool">`. `<option gravity>` is
/// the robot file's gravity. Angles are radians (`<compiler angle="radian">`).
///
/// Joint ranges: `limited="true"` with `range` when both position limits are finite;
/// a finite effort limit becomes `actuatorfrcrange`; MJCF has no velocity limit. Joint
/// damping, armature and friction loss are MuJoCo's defaults, zero.
///
/// ```
/// let xml = rpr_dh::to_mjcf(&rpr_dh::Robot::report_arm());
/// assert!(xml.contains(r#"<joint name="d2" type="slide""#));
/// assert!(xml.contains(r#"<site name="tool""#));
/// ```
pub fn to_mjcf(robot: &Robot) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    match write_mjcf(&mut w, robot) {
        Ok(()) => String::from_utf8_lossy(&w.into_inner()).into_owned(),
        // Writing to a Vec<u8> has no I/O to fail.
        Err(e) => unreachable!("writing XML to memory failed: {e}"),
    }
}

fn write_mjcf(w: &mut Writer<Vec<u8>>, robot: &Robot) -> io::Result<()> {
    let (links, tool) = chain(robot);
    let (_, names, tool_name) = link_names(robot);
    let radius = num(capsule_radius(&links, &tool));
    let min = num(MJCF_MIN_INERTIA);
    w.create_element("mujoco").with_attribute(("model", robot.name())).write_inner_content(|w| {
        let text = format!(
            "Written by rpr from the robot file of {:?} ({} DH, {} joints). Body frames are the \
             joints' moved axis frames, as in rpr's URDF export.",
            robot.name(),
            robot.convention().as_str(),
            robot.dof()
        );
        w.write_event(Event::Comment(BytesText::from_escaped(format!(" {} ", comment_safe(&text)))))?;
        w.create_element("compiler")
            .with_attributes([
                ("angle", "radian"),
                ("inertiafromgeom", "false"),
                ("autolimits", "false"),
                ("boundmass", min.as_str()),
                ("boundinertia", min.as_str()),
            ])
            .write_empty()?;
        let g = vec3(&robot.gravity());
        w.create_element("option").with_attribute(("gravity", g.as_str())).write_empty()?;
        w.create_element("worldbody")
            .write_inner_content(|w| write_body(w, robot, &links, &names, 0, &tool, &tool_name, &radius))?;
        Ok(())
    })?;
    Ok(())
}

/// Body `i` and, inside it, the rest of the chain.
#[allow(clippy::too_many_arguments)]
fn write_body(
    w: &mut Writer<Vec<u8>>,
    robot: &Robot,
    links: &[ChainLink],
    names: &[String],
    i: usize,
    tool: &Isometry3<f64>,
    tool_name: &str,
    radius: &str,
) -> io::Result<()> {
    let joint = robot.joint(i);
    let link = &links[i];
    let pos = vec3(&link.origin.translation.vector);
    let q = link.origin.rotation;
    let quat = format!("{} {} {} {}", num(q.w), num(q.i), num(q.j), num(q.k));
    w.create_element("body")
        .with_attributes([("name", names[i].as_str()), ("pos", pos.as_str()), ("quat", quat.as_str())])
        .write_inner_content(|w| {
            let lim = joint.limits;
            let mut attrs: Vec<(&str, String)> = vec![
                ("name", joint.name.clone()),
                ("type", kind_words(joint.kind).1.to_string()),
                ("axis", "0.0 0.0 1.0".to_string()),
            ];
            if lim.lower.is_finite() && lim.upper.is_finite() {
                attrs.push(("limited", "true".to_string()));
                attrs.push(("range", format!("{} {}", num(lim.lower), num(lim.upper))));
            } else {
                attrs.push(("limited", "false".to_string()));
            }
            if lim.effort.is_finite() {
                attrs.push(("actuatorfrclimited", "true".to_string()));
                attrs.push(("actuatorfrcrange", format!("{} {}", num(-lim.effort), num(lim.effort))));
            }
            w.create_element("joint")
                .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
                .write_empty()?;
            write_inertial(w, &joint.link, &link.inertia_frame)?;
            // The viewer's capsule from this body's origin to the next body's (or the tool).
            let next = if i + 1 < links.len() {
                links[i + 1].origin.translation.vector
            } else {
                tool.translation.vector
            };
            if next.norm() > 1e-9 {
                let fromto = format!("0.0 0.0 0.0 {}", vec3(&next));
                w.create_element("geom")
                    .with_attributes([
                        ("type", "capsule"),
                        ("fromto", fromto.as_str()),
                        ("size", radius),
                        ("contype", "0"),
                        ("conaffinity", "0"),
                        ("rgba", "0.3 0.5 0.8 1"),
                    ])
                    .write_empty()?;
            }
            if i + 1 < links.len() {
                write_body(w, robot, links, names, i + 1, tool, tool_name, radius)
            } else {
                let pos = vec3(&tool.translation.vector);
                let q = tool.rotation;
                let quat = format!("{} {} {} {}", num(q.w), num(q.i), num(q.j), num(q.k));
                w.create_element("site")
                    .with_attributes([("name", tool_name), ("pos", pos.as_str()), ("quat", quat.as_str())])
                    .write_empty()?;
                Ok(())
            }
        })?;
    Ok(())
}

/// The smallest mass (kg) and principal moment (kg m^2) the MJCF asks MuJoCo to use
/// (`<compiler boundmass boundinertia>`): MuJoCo refuses moving bodies with a zero mass or
/// principal moment, which thin rods (the report's links 1 and 3) and point masses (its
/// link 2) have. 1e-14 is far below any physical value and changes M by at most that much.
pub const MJCF_MIN_INERTIA: f64 = 1e-14;

/// `<inertial>`: mass, COM `frame · com`, and the tensor `R I R^T` in the body's axes
/// (`R` = `frame`'s rotation) as principal moments (`diaginertia`) and principal axes
/// (`quat`). MuJoCo's `fullinertia` would be simpler but rejects a zero principal moment.
fn write_inertial(w: &mut Writer<Vec<u8>>, link: &Link, frame: &Isometry3<f64>) -> io::Result<()> {
    let com: Vector3<f64> = (frame * Point3::from(link.com)).coords;
    let i = rotate_inertia(&frame.rotation, &link.inertia);
    let (moments, axes) = principal(&i);
    let quat = format!("{} {} {} {}", num(axes.w), num(axes.i), num(axes.j), num(axes.k));
    w.create_element("inertial")
        .with_attributes([
            ("pos", vec3(&com).as_str()),
            ("quat", quat.as_str()),
            ("mass", num(link.mass).as_str()),
            ("diaginertia", vec3(&moments).as_str()),
        ])
        .write_empty()?;
    Ok(())
}

/// Principal moments (negative rounding noise clamped to zero) and the rotation whose
/// columns are the principal axes: `I = R diag(moments) R^T`.
pub(crate) fn principal(i: &Matrix3<f64>) -> (Vector3<f64>, UnitQuaternion<f64>) {
    if i.iter().all(|&x| x == 0.0) {
        return (Vector3::zeros(), UnitQuaternion::identity());
    }
    let eig = SymmetricEigen::new(*i);
    let mut v = eig.eigenvectors;
    if v.determinant() < 0.0 {
        v.set_column(2, &(-v.column(2)));
    }
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(v));
    (eig.eigenvalues.map(|x| x.max(0.0)), rot)
}
