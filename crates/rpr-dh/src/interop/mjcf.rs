//! Export to MJCF, the model format of the MuJoCo simulator.

use std::io;

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, SymmetricEigen, UnitQuaternion, Vector3};
use quick_xml::Writer;
use quick_xml::events::{BytesText, Event};

use super::{Chain, capsule_radius, chain, comment_safe, kind_words, names, num, rotate_inertia, vec3};
use crate::{Link, Robot};

/// The robot as an MJCF (MuJoCo) model.
///
/// Nested `<body>`s named `<joint>_link`, one per rpr joint, each placed at the joint's
/// origin (the same link frames as [`crate::to_urdf`]; the first body's `pos`/`quat` also
/// carry the robot's base offset) and holding a `hinge` or `slide` joint about the joint's
/// axis, an `<inertial>` with the link's mass, COM (`pos`) and inertia tensor about the
/// COM (principal moments and axes), and a thin capsule to the next body for the viewer
/// (no collisions, no mass: `inertiafromgeom="false"`). Massless links and zero principal
/// moments are raised to [`MJCF_MIN_INERTIA`], since MuJoCo refuses them. The tool is a
/// `<site name="tool">`. `<option gravity>` is the robot file's gravity. Angles are
/// radians (`<compiler angle="radian">`).
///
/// MuJoCo requires principal moments with `A + B >= C` exactly. Where a tensor is on that
/// limit and rounding puts the largest moment a hair above the sum of the others, the
/// largest is written as that sum. A link that breaks the inequality by more (rpr loads
/// such published parameter sets with a warning) is written as given with
/// `<compiler balanceinertia="true">`, so MuJoCo loads the model but replaces those
/// moments by their mean: an XML comment names the bodies, whose dynamics then differ
/// between MuJoCo and rpr.
///
/// Joint ranges: `limited="true"` with `range` when both position limits are finite and
/// lower < upper (MuJoCo refuses an empty range; a joint with lower = upper is written
/// unlimited, with a comment); a positive finite effort limit becomes `actuatorfrcrange`;
/// MJCF has no velocity limit. The joint's armature, viscous friction and Coulomb friction
/// are written, when not zero, as MuJoCo's `armature`, `damping` and `frictionloss` (MuJoCo
/// models the latter as a soft dry-friction constraint, which holds a joint at rest where
/// rpr's `fc sign(qd)` is zero at rest).
///
/// ```
/// let xml = rpr_dh::to_mjcf(&rpr_dh::Robot::report_arm());
/// assert!(xml.contains(r#"<joint name="d2" type="slide""#));
/// assert!(xml.contains(r#"<site name="tool""#));
/// assert!(!xml.contains("balanceinertia"));
/// ```
pub fn to_mjcf(robot: &Robot) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    match write_mjcf(&mut w, robot) {
        Ok(()) => String::from_utf8_lossy(&w.into_inner()).into_owned(),
        // Writing to a Vec<u8> has no I/O to fail.
        Err(e) => unreachable!("writing XML to memory failed: {e}"),
    }
}

fn comment(w: &mut Writer<Vec<u8>>, text: &str) -> io::Result<()> {
    w.write_event(Event::Comment(BytesText::from_escaped(format!(" {} ", comment_safe(text)))))
}

fn write_mjcf(w: &mut Writer<Vec<u8>>, robot: &Robot) -> io::Result<()> {
    let chain = chain(robot);
    let names = names(robot);
    let radius = num(capsule_radius(&chain));
    let min = num(MJCF_MIN_INERTIA);
    // Each link's inertia in its body's axes, as MuJoCo will read it.
    let inertials: Vec<Inertial> = robot
        .joints()
        .iter()
        .zip(&chain.links)
        .map(|(j, l)| Inertial::of(&j.link, &l.inertia_frame))
        .collect();
    let unbalanced: Vec<&str> = inertials
        .iter()
        .zip(&names.links)
        .filter(|(i, _)| i.breaks_triangle)
        .map(|(_, n)| n.as_str())
        .collect();
    w.create_element("mujoco").with_attribute(("model", robot.name())).write_inner_content(|w| {
        comment(
            w,
            &format!(
                "Written by rpr from the robot file of {:?} ({} joints). Body frames are the link \
                 frames of rpr's URDF export; the first body's pos/quat include the robot's base offset.",
                robot.name(),
                robot.dof()
            ),
        )?;
        let mut compiler = vec![
            ("angle", "radian"),
            ("inertiafromgeom", "false"),
            ("autolimits", "false"),
            ("boundmass", min.as_str()),
            ("boundinertia", min.as_str()),
        ];
        if !unbalanced.is_empty() {
            comment(
                w,
                &format!(
                    "The inertia of {} breaks the triangle inequality of principal moments (A + B >= C), as \
                     in the published parameter set rpr read (and warned about). MuJoCo refuses that, so \
                     balanceinertia=\"true\" makes it replace those moments by their mean: MuJoCo's \
                     dynamics differ from rpr's for these bodies.",
                    unbalanced.join(", ")
                ),
            )?;
            compiler.push(("balanceinertia", "true"));
        }
        w.create_element("compiler").with_attributes(compiler).write_empty()?;
        let g = vec3(&robot.gravity());
        w.create_element("option").with_attribute(("gravity", g.as_str())).write_empty()?;
        w.create_element("worldbody").write_inner_content(|w| {
            let bodies =
                Bodies { robot, chain: &chain, inertials: &inertials, names: &names.links, radius: &radius };
            bodies.write(w, 0, &names.tool)
        })?;
        Ok(())
    })?;
    Ok(())
}

/// What the nested bodies are written from.
struct Bodies<'a> {
    robot: &'a Robot,
    chain: &'a Chain,
    inertials: &'a [Inertial],
    names: &'a [String],
    radius: &'a str,
}

fn pos_quat(t: &Isometry3<f64>) -> (String, String) {
    let q = t.rotation;
    (vec3(&t.translation.vector), format!("{} {} {} {}", num(q.w), num(q.i), num(q.j), num(q.k)))
}

impl Bodies<'_> {
    /// Body `i` and, inside it, the rest of the chain.
    fn write(&self, w: &mut Writer<Vec<u8>>, i: usize, tool_name: &str) -> io::Result<()> {
        let joint = self.robot.joint(i);
        let link = &self.chain.links[i];
        let at = if i == 0 { self.robot.base_transform() * link.origin } else { link.origin };
        let (pos, quat) = pos_quat(&at);
        let lim = joint.limits;
        let mut attrs: Vec<(&str, String)> = vec![
            ("name", joint.name.clone()),
            ("type", kind_words(joint.kind).1.to_string()),
            ("axis", vec3(&link.axis)),
        ];
        for (key, v) in [
            ("armature", joint.armature),
            ("damping", joint.friction.viscous),
            ("frictionloss", joint.friction.coulomb),
        ] {
            if v != 0.0 {
                attrs.push((key, num(v)));
            }
        }
        let mut notes = Vec::new();
        if lim.lower.is_finite() && lim.upper.is_finite() && lim.lower < lim.upper {
            attrs.push(("limited", "true".to_string()));
            attrs.push(("range", format!("{} {}", num(lim.lower), num(lim.upper))));
        } else {
            attrs.push(("limited", "false".to_string()));
            if lim.lower == lim.upper {
                notes.push(format!(
                    "position limits [{0}, {0}] written unlimited (MuJoCo needs range[0] < range[1])",
                    num(lim.lower)
                ));
            }
        }
        if lim.effort.is_finite() && lim.effort > 0.0 {
            attrs.push(("actuatorfrclimited", "true".to_string()));
            attrs.push(("actuatorfrcrange", format!("{} {}", num(-lim.effort), num(lim.effort))));
        } else if lim.effort == 0.0 {
            notes.push("effort limit 0 not written (MuJoCo needs actuatorfrcrange[0] < [1])".to_string());
        }
        w.create_element("body")
            .with_attributes([
                ("name", self.names[i].as_str()),
                ("pos", pos.as_str()),
                ("quat", quat.as_str()),
            ])
            .write_inner_content(|w| {
                if !notes.is_empty() {
                    comment(w, &format!("joint {:?}: {}", joint.name, notes.join("; ")))?;
                }
                w.create_element("joint")
                    .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
                    .write_empty()?;
                self.inertials[i].write(w)?;
                // The viewer's capsule from this body's origin to the next body's (or the tool).
                let next = match self.chain.links.get(i + 1) {
                    Some(l) => l.origin.translation.vector,
                    None => self.chain.tool.translation.vector,
                };
                if next.norm() > 1e-9 {
                    let fromto = format!("0.0 0.0 0.0 {}", vec3(&next));
                    w.create_element("geom")
                        .with_attributes([
                            ("type", "capsule"),
                            ("fromto", fromto.as_str()),
                            ("size", self.radius),
                            ("contype", "0"),
                            ("conaffinity", "0"),
                            ("rgba", "0.3 0.5 0.8 1"),
                        ])
                        .write_empty()?;
                }
                if i + 1 < self.chain.links.len() {
                    self.write(w, i + 1, tool_name)
                } else {
                    let (pos, quat) = pos_quat(&self.chain.tool);
                    w.create_element("site")
                        .with_attributes([
                            ("name", tool_name),
                            ("pos", pos.as_str()),
                            ("quat", quat.as_str()),
                        ])
                        .write_empty()?;
                    Ok(())
                }
            })?;
        Ok(())
    }
}

/// The smallest mass (kg) and principal moment (kg m^2) the MJCF asks MuJoCo to use
/// (`<compiler boundmass boundinertia>`): MuJoCo refuses moving bodies with a zero mass or
/// principal moment, which thin rods (the report's links 1 and 3) and point masses (its
/// link 2) have. 1e-14 is far below any physical value and changes M by at most that much.
pub const MJCF_MIN_INERTIA: f64 = 1e-14;

/// Tolerance of the triangle check, relative to the largest principal moment: rpr's own
/// (the robot file's validation), so that what rpr loads silently MuJoCo loads as written.
const TRIANGLE_RTOL: f64 = 1e-9;

/// One body's `<inertial>`: mass, COM `frame · com`, and the tensor `R I R^T` in the
/// body's axes (`R` = `frame`'s rotation) as principal moments (`diaginertia`) and
/// principal axes (`quat`). MuJoCo's `fullinertia` would be simpler but rejects a zero
/// principal moment.
#[derive(Debug, Clone, Copy)]
struct Inertial {
    mass: f64,
    com: Vector3<f64>,
    moments: Vector3<f64>,
    axes: UnitQuaternion<f64>,
    /// The moments break `A + B >= C` by more than rounding.
    breaks_triangle: bool,
}

impl Inertial {
    fn of(link: &Link, frame: &Isometry3<f64>) -> Inertial {
        let com: Vector3<f64> = (frame * Point3::from(link.com)).coords;
        let i = rotate_inertia(&frame.rotation, &link.inertia);
        let (moments, axes) = principal(&i);
        let (moments, breaks_triangle) = triangle(moments);
        Inertial { mass: link.mass, com, moments, axes, breaks_triangle }
    }

    fn write(&self, w: &mut Writer<Vec<u8>>) -> io::Result<()> {
        let q = self.axes;
        let quat = format!("{} {} {} {}", num(q.w), num(q.i), num(q.j), num(q.k));
        w.create_element("inertial")
            .with_attributes([
                ("pos", vec3(&self.com).as_str()),
                ("quat", quat.as_str()),
                ("mass", num(self.mass).as_str()),
                ("diaginertia", vec3(&self.moments).as_str()),
            ])
            .write_empty()?;
        Ok(())
    }
}

/// Principal moments that MuJoCo accepts: when the largest exceeds the sum of the other two
/// by rounding only (a tensor on the triangle limit, such as a flat plate's), it becomes
/// that sum, computed as MuJoCo will (`f64` addition, exact once printed by [`num`] and
/// parsed back). Returns also whether the moments break the inequality by more, which is
/// left to `balanceinertia`.
pub(crate) fn triangle(mut m: Vector3<f64>) -> (Vector3<f64>, bool) {
    let big = m.imax();
    let (a, b) = (m[(big + 1) % 3], m[(big + 2) % 3]);
    let sum = a + b;
    if m[big] <= sum {
        return (m, false);
    }
    if m[big] - sum <= TRIANGLE_RTOL * m[big] {
        m[big] = sum;
        return (m, false);
    }
    (m, true)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_on_the_limit_are_clamped_and_others_flagged() {
        // The printed case MuJoCo refused: 0.0026 + 0.0003999999999999999 < 0.003.
        let (m, breaks) = triangle(Vector3::new(0.003, 0.0026, 0.0003999999999999999));
        assert!(!breaks);
        assert_eq!(m[0], 0.0026 + 0.0003999999999999999);
        assert_eq!((m[1], m[2]), (0.0026, 0.0003999999999999999));
        // Satisfied already: unchanged.
        let ok = Vector3::new(0.1, 0.2, 0.25);
        assert_eq!(triangle(ok), (ok, false));
        // Broken by 10 %: flagged, unchanged.
        let bad = Vector3::new(0.1, 0.1, 0.22);
        assert_eq!(triangle(bad), (bad, true));
        // Zero moments (a rod, a point mass) stay as they are.
        assert_eq!(triangle(Vector3::new(0.0, 0.5, 0.5)), (Vector3::new(0.0, 0.5, 0.5), false));
        assert_eq!(triangle(Vector3::zeros()), (Vector3::zeros(), false));
    }
}
