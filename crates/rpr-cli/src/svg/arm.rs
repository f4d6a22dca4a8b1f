//! Drawing an arm: links, joints, coordinate frames and centres of mass, projected
//! on the base x-y plane (the plane of a planar arm; a top view of a spatial one).
//!
//! The geometry comes from the robot description alone (its frames by [`rpr_kin::forward_kinematics_alloc`]),
//! so the drawing shows what the DH table says: each DH row's `a` (modified
//! convention) or `d` (standard) offset is a segment of the link polyline, a
//! prismatic joint's travel is the segment after its sleeve.

use nalgebra::{Isometry3, Point3, Vector3};
use rpr_dh::{Convention, JointKind, Robot, Tool};

use super::plot::{AnimFrame, Shape};
use crate::error::Result;

/// The drawable geometry of an arm at one joint vector, in base coordinates (m).
#[derive(Debug, Clone)]
pub struct ArmGeometry {
    /// The link polyline from the base to the tool point.
    pub chain: Vec<Vector3<f64>>,
    /// Joint markers: position of the joint's axis (revolute) or sleeve (prismatic), and its kind.
    pub joints: Vec<(Vector3<f64>, JointKind)>,
    /// Frames 0 (base), 1..n and the tool.
    pub frames: Vec<Isometry3<f64>>,
    /// Each link's centre of mass (links with mass only), with its 1-based link index.
    pub coms: Vec<(usize, Vector3<f64>)>,
    /// The tool point.
    pub tool: Vector3<f64>,
    /// The joint vector drawn.
    pub q: Vec<f64>,
}

/// Computes the [`ArmGeometry`] of `robot` at `q` (checked length).
pub fn geometry(robot: &Robot, q: &[f64]) -> Result<ArmGeometry> {
    let frames: Vec<Isometry3<f64>> = rpr_kin::forward_kinematics_alloc(robot, q)
        .map_err(crate::commands::ik::kin_err)?
        .iter()
        .map(rpr_kin::to_isometry)
        .collect();
    let n = robot.dof();
    let base = *robot.base_transform();
    let mut chain = vec![base.translation.vector];
    let mut joints = Vec::with_capacity(n);
    let mut coms = Vec::new();
    let mut prev = base;
    let push = |chain: &mut Vec<Vector3<f64>>, p: Vector3<f64>| {
        if chain.last().is_none_or(|l: &Vector3<f64>| (l - p).norm() > 1e-12) {
            chain.push(p);
        }
    };
    for i in 0..n {
        let joint = robot.joint(i);
        let axis = prev * robot.placements()[i].pre;
        joints.push((axis.translation.vector, joint.kind));
        let mid = match (joint.dh(), robot.convention()) {
            (Some(row), Convention::Modified) => prev * Point3::new(row.a, 0.0, 0.0),
            (Some(row), Convention::Standard) => {
                let d_total = row.d + if joint.kind == JointKind::Prismatic { q[i] } else { 0.0 };
                Point3::from(prev.translation.vector + prev.rotation * Vector3::new(0.0, 0.0, d_total))
            }
            // An origin: the link runs straight to the joint frame.
            (None, _) => Point3::from(axis.translation.vector),
        };
        push(&mut chain, mid.coords);
        push(&mut chain, frames[i].translation.vector);
        if joint.link.mass > 0.0 {
            coms.push((i + 1, (frames[i] * Point3::from(joint.link.com)).coords));
        }
        prev = frames[i];
    }
    let mid = match (robot.tool(), robot.convention()) {
        (Tool::Dh(row), Convention::Modified) => prev * Point3::new(row.a, 0.0, 0.0),
        (Tool::Dh(row), Convention::Standard) => {
            Point3::from(prev.translation.vector + prev.rotation * Vector3::new(0.0, 0.0, row.d))
        }
        (Tool::Offset(_), _) => Point3::from(prev.translation.vector),
    };
    push(&mut chain, mid.coords);
    let tool = frames[n].translation.vector;
    push(&mut chain, tool);
    let mut all = vec![base];
    all.extend(frames.iter().copied());
    Ok(ArmGeometry { chain, joints, frames: all, coms, tool, q: q.to_vec() })
}

/// How to draw an arm.
#[derive(Debug, Clone)]
pub struct ArmStyle {
    /// Link colour.
    pub color: String,
    /// Link width, px.
    pub width: f64,
    /// Opacity 0..1 (ghosted snapshots are lighter).
    pub opacity: f64,
    /// Draw every frame's axes.
    pub frames: bool,
    /// Draw the centres of mass.
    pub coms: bool,
    /// Draw the joint variables (θᵢ arcs, dᵢ dimension lines).
    pub variables: bool,
    /// Axis arrow length, px.
    pub axis_len: f64,
}

impl Default for ArmStyle {
    fn default() -> Self {
        ArmStyle {
            color: "#333333".into(),
            width: 6.0,
            opacity: 1.0,
            frames: false,
            coms: false,
            variables: false,
            axis_len: 34.0,
        }
    }
}

fn xy(v: &Vector3<f64>) -> (f64, f64) {
    (v.x, v.y)
}

/// Digits as Unicode subscripts ("12" → "₁₂"); other characters unchanged.
pub fn subscript(s: &str) -> String {
    s.chars().map(|c| c.to_digit(10).and_then(|d| char::from_u32(0x2080 + d)).unwrap_or(c)).collect()
}

/// The shapes of an arm drawing (links, base, joints, optionally frames, joint variables and COMs).
pub fn shapes(g: &ArmGeometry, style: &ArmStyle) -> Vec<Shape> {
    let mut out = Vec::new();
    // The base: a small hatched block under the first joint.
    let b = g.chain[0];
    out.push(Shape::Path {
        points: vec![(b.x - 0.15, b.y - 0.08), (b.x + 0.15, b.y - 0.08)],
        color: "#555".into(),
        width: 4.0,
        opacity: style.opacity,
        dashed: false,
    });
    out.push(Shape::Path {
        points: g.chain.iter().map(xy).collect(),
        color: style.color.clone(),
        width: style.width,
        opacity: style.opacity,
        dashed: false,
    });
    for (p, kind) in &g.joints {
        out.push(Shape::Joint {
            at: xy(p),
            prismatic: *kind == JointKind::Prismatic,
            r: if *kind == JointKind::Prismatic { 6.5 } else { 6.0 },
            opacity: style.opacity,
        });
    }
    out.push(Shape::Joint { at: xy(&g.tool), prismatic: false, r: 3.0, opacity: style.opacity });
    if style.frames {
        out.extend(frame_shapes(g, style.axis_len));
    }
    if style.variables {
        out.extend(joint_variables(g));
    }
    if style.coms {
        for (i, c) in &g.coms {
            out.push(Shape::Com { at: xy(c), label: format!("C{}", subscript(&i.to_string())) });
        }
    }
    out
}

/// Every frame's axes: frames sharing an origin share one tag ("{2,3}"), and axes of
/// theirs that coincide share one arrow ("x₂,₃"); an axis normal to the drawing is a
/// ⊙ (toward the reader) or ⊗ (away) at the origin.
fn frame_shapes(g: &ArmGeometry, len: f64) -> Vec<Shape> {
    let n = g.frames.len();
    let name = |k: usize| if k + 1 == n { "tool".to_string() } else { k.to_string() };
    let sub = |k: usize| if k + 1 == n { "\u{209c}".to_string() } else { subscript(&k.to_string()) };
    let same =
        |a: &Isometry3<f64>, b: &Isometry3<f64>| (a.translation.vector - b.translation.vector).norm() < 1e-9;
    let mut out = Vec::new();
    let mut first = 0;
    while first < n {
        let mut last = first;
        while last + 1 < n && same(&g.frames[first], &g.frames[last + 1]) {
            last += 1;
        }
        let origin = xy(&g.frames[first].translation.vector);
        // Axes normal to the drawing, toward the reader and away from it.
        let (mut toward, mut away): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
        let mut colors: (Option<usize>, Option<usize>) = (None, None);
        for (k, letter) in ["x", "y", "z"].into_iter().enumerate() {
            // Distinct directions of this axis among the group's frames, with their frames.
            let mut dirs: Vec<(Vector3<f64>, Vec<usize>)> = Vec::new();
            for f in first..=last {
                let d = g.frames[f].rotation * Vector3::ith(k, 1.0);
                match dirs.iter_mut().find(|(e, _)| e.dot(&d) > 1.0 - 1e-9) {
                    Some((_, fs)) => fs.push(f),
                    None => dirs.push((d, vec![f])),
                }
            }
            for (d, fs) in dirs {
                let label = format!("{letter}{}", fs.iter().map(|&f| sub(f)).collect::<Vec<_>>().join(","));
                let color = super::draw::axis_color(k).to_string();
                if d.x.hypot(d.y) >= 0.3 {
                    out.push(Shape::Arrow { from: origin, dir: (d.x, d.y), len, color, label });
                } else if d.z > 0.0 {
                    toward.push(label);
                    colors.0.get_or_insert(k);
                } else {
                    away.push(label);
                    colors.1.get_or_insert(k);
                }
            }
        }
        // One symbol an origin: ⊙ with the axes toward the reader, the opposite ones named
        // beside them ("z₃ (y₂ = −z₃)"); ⊗ when all point away.
        let color = super::draw::axis_color(colors.0.or(colors.1).unwrap_or(2)).to_string();
        match (toward.is_empty(), away.is_empty()) {
            (false, false) => out.push(Shape::OutOfPlane {
                at: origin,
                toward: true,
                color,
                label: format!("{} ({} = \u{2212}{})", toward.join(", "), away.join(", "), toward[0]),
            }),
            (false, true) => {
                out.push(Shape::OutOfPlane { at: origin, toward: true, color, label: toward.join(", ") })
            }
            (true, false) => {
                out.push(Shape::OutOfPlane { at: origin, toward: false, color, label: away.join(", ") })
            }
            (true, true) => {}
        }
        let names: Vec<String> = (first..=last).map(name).collect();
        out.push(Shape::Tag {
            at: origin,
            text: format!("{{{}}}", names.join(",")),
            color: "#333".into(),
            prefer: (-1.0, 1.0),
        });
        first = last + 1;
    }
    out
}

/// The joint variables as a textbook draws them: a revolute joint's angle θᵢ as an
/// arc at its frame from xᵢ at θᵢ = 0 to xᵢ (when its axis is normal to the drawing),
/// a prismatic joint's travel dᵢ as a dimension line from its sleeve to its frame.
fn joint_variables(g: &ArmGeometry) -> Vec<Shape> {
    let mut out = Vec::new();
    for (i, (sleeve, kind)) in g.joints.iter().enumerate() {
        let f = &g.frames[i + 1];
        let z = f.rotation * Vector3::z();
        let num = subscript(&(i + 1).to_string());
        let q = g.q.get(i).copied().unwrap_or(0.0);
        match kind {
            JointKind::Revolute if z.z.abs() > 0.99 => {
                let x = f.rotation * Vector3::x();
                let to = x.y.atan2(x.x);
                out.push(Shape::Arc {
                    center: xy(&f.translation.vector),
                    r: 24.0,
                    from: to - q * z.z.signum(),
                    to,
                    color: "#6a3d9a".into(),
                    label: format!("\u{3b8}{num}"),
                });
            }
            JointKind::Prismatic if z.z.abs() < 0.1 => out.push(Shape::Dimension {
                from: xy(sleeve),
                to: xy(&f.translation.vector),
                offset: 18.0,
                color: "#6a3d9a".into(),
                label: format!("d{num}"),
            }),
            _ => {}
        }
    }
    out
}

/// One animation frame of the arm at `q`.
pub fn anim_frame(robot: &Robot, q: &[f64]) -> Result<AnimFrame> {
    let g = geometry(robot, q)?;
    Ok(AnimFrame {
        links: g.chain.iter().map(xy).collect(),
        joints: g.joints.iter().map(|(p, k)| (xy(p), *k == JointKind::Prismatic)).collect(),
        tool: xy(&g.tool),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_arm_geometry_at_home() {
        let robot = Robot::report_arm();
        let g = geometry(&robot, &[0.0, 2.0, 0.0]).unwrap();
        // base (0,0) -> l1 along x (0.8, 0) -> slide d2 along -y to (0.8, -2) -> l3 along x to (1.6, -2).
        let pts: Vec<(f64, f64)> = g.chain.iter().map(xy).collect();
        let want = [(0.0, 0.0), (0.8, 0.0), (0.8, -2.0), (1.6, -2.0)];
        assert_eq!(pts.len(), want.len(), "{pts:?}");
        for (p, w) in pts.iter().zip(want) {
            assert!((p.0 - w.0).abs() < 1e-12 && (p.1 - w.1).abs() < 1e-12, "{pts:?}");
        }
        assert_eq!(g.joints.len(), 3);
        assert_eq!(g.joints[1].1, JointKind::Prismatic);
        assert!((g.joints[1].0 - Vector3::new(0.8, 0.0, 0.0)).norm() < 1e-12);
        // COMs: rod 1 middle, the slider point, rod 3 middle.
        assert_eq!(g.coms.len(), 3);
        assert!((g.coms[0].1 - Vector3::new(0.4, 0.0, 0.0)).norm() < 1e-12);
        assert!((g.coms[1].1 - Vector3::new(0.8, -2.0, 0.0)).norm() < 1e-12);
        assert!((g.coms[2].1 - Vector3::new(1.2, -2.0, 0.0)).norm() < 1e-12);
        assert!((g.tool - Vector3::new(1.6, -2.0, 0.0)).norm() < 1e-12);
        assert_eq!(g.frames.len(), 5);
    }

    #[test]
    fn wrong_length_is_an_error() {
        assert!(geometry(&Robot::report_arm(), &[0.0]).is_err());
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn subscript() {
        assert_eq!(crate::svg::arm::subscript("0,1"), "\u{2080},\u{2081}");
    }
}
