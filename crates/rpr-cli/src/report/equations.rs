//! "The equations of motion of the arm": the derived M, V and G (rpr-sym, in the robot
//! file's notation), and each of the report's wrong entries (PHYSICS.md, "Where the report
//! errs", items 4–12) beside the correct one. The report's entries are written here as
//! printed (in rpr-sym's grammar) and go through the same simplifying printer.

use rpr_sym::parse::{Meaning, parse, to_poly};
use rpr_sym::print::{Printer, Style};
use rpr_sym::{Derivation, Poly, Var};

use super::page::{Block, MathCell};
use crate::error::{CliError, Result};

/// The report's printed entries (section 4), q1 = theta1, q2 = d2, q3 = theta3.
const REPORT_ENTRIES: [(&str, (usize, usize), &str); 8] = [
    (
        "M",
        (0, 0),
        "m1*l1^2/3 + m2*l1^2 + m2*q2^2 + 4*m2*l1*sin(q1)*cos(q1)*q2 + m3*l1^2 + m3*q2^2 + l3^2*m3/3 - m3*l3*sin(q3)*q2",
    ),
    ("M", (0, 1), "m2*l1*sin(q1)^2 - m2*l1*cos(q1)^2 - m3*l1"),
    ("M", (0, 2), "l3^2*m3/3 - m3*l3*sin(q3)*q2/2"),
    ("M", (1, 2), "0"),
    ("G", (1, 0), "m2*g*cos(q1) - m3*g*cos(q1)"),
    (
        "V",
        (0, 0),
        "2*m2*qd1*qd2 + 8*m2*l1*sin(q1)*cos(q1)*qd2*qd1 + 4*m2*l1*cos(q1)^2*q2*qd1^2 - 4*m2*l1*sin(q1)^2*q2*qd1^2 + 2*m3*q2*qd2*qd1 - m3*l3*cos(q3)*q2*qd1*qd3 - m3*l3*sin(q3)*qd2*(qd1 + qd3/2) - m3*l3*cos(q3)*q2*qd3^2/2",
    ),
    ("V", (1, 0), "4*m2*l1*sin(q1)*cos(q1)*qd1^2"),
    ("V", (2, 0), "-m3*l3*cos(q3)*q2*qd1*qd3/2 - m3*l3*sin(q3)*qd2*qd1/2"),
];

fn cell(p: &Printer<'_>, poly: &Poly) -> MathCell {
    let e = p.expr(poly);
    MathCell::Math { latex: p.render(&e, Style::Latex), mathml: p.render(&e, Style::MathMl) }
}

/// The section's blocks for the report's arm (robots with the report's symbols l1, l3,
/// m1..m3, g); `None` for other robots.
pub fn blocks(robot: &rpr_dh::Robot) -> Result<Option<Vec<Block>>> {
    if robot.dof() != 3 || super::errata::Params::of(robot).is_none() {
        return Ok(None);
    }
    let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "configs/rpr.toml")
        .map_err(|e| CliError::Library(e.to_string()))?;
    // The built-in file's names fit any RPR arm only if its numbers agree; else default names.
    let d = match Derivation::new(robot, spec.as_ref(), "configs/rpr.toml") {
        Ok(d) => d,
        Err(_) => Derivation::new(robot, None, "robot").map_err(|e| CliError::Library(e.to_string()))?,
    };
    let p = Printer::new(&d.robot, false);
    let dy = &d.dynamics;
    let drive = d.robot.drive_terms();
    let mut b = vec![Block::Heading(2, "The equations of motion of the arm".into())];
    let mut intro = format!(
        "Derived by rpr derive (Lagrange's equations expanded in the arm's parameters and simplified; tau = M(q) qdd + V(q, qd) + G(q){}, V = C(q, qd) qd). c1 = cos theta1, s3 = sin theta3, c13 = cos(theta1 + theta3). The same entries, checked against RNEA/CRBA on random states, come from `rpr derive`.",
        if drive.friction() { " + F(qd)" } else { "" }
    );
    if drive.any() {
        intro = format!("{intro} {}", drive.note());
    }
    b.push(Block::Para(intro));
    let mut rows = Vec::new();
    for i in 0..3 {
        for j in i..3 {
            rows.push(vec![MathCell::Text(format!("M{}{}", i + 1, j + 1)), cell(&p, &dy.m[i][j])]);
        }
    }
    for i in 0..3 {
        rows.push(vec![MathCell::Text(format!("V{}", i + 1)), cell(&p, &dy.v[i])]);
    }
    for i in 0..3 {
        rows.push(vec![MathCell::Text(format!("G{}", i + 1)), cell(&p, &dy.g[i])]);
    }
    b.push(Block::MathTable(vec!["entry".into(), "derived".into()], rows));

    // The report's entries beside the correct ones (only with the report's own names).
    let names = d.robot.params.list.iter().map(|x| x.name.as_str()).collect::<Vec<_>>();
    if ["l1", "l3", "m1", "m2", "m3", "g"].iter().all(|n| names.contains(n)) {
        let mut table: std::collections::HashMap<String, Meaning> = std::collections::HashMap::new();
        for (k, prm) in d.robot.params.list.iter().enumerate() {
            table.insert(prm.name.clone(), Meaning::Var(Var::Param(k as u32)));
        }
        table.insert("q1".into(), Meaning::Angle(0));
        table.insert("q2".into(), Meaning::Var(Var::Pos(1)));
        table.insert("q3".into(), Meaning::Angle(2));
        for i in 0..3u32 {
            table.insert(format!("qd{}", i + 1), Meaning::Var(Var::Vel(i)));
        }
        let mut rows = Vec::new();
        for (what, (i, j), text) in REPORT_ENTRIES {
            let ast = parse(text).map_err(|e| CliError::Library(format!("report entry {what}: {e}")))?;
            let printed =
                to_poly(&ast, &table).map_err(|e| CliError::Library(format!("report entry {what}: {e}")))?;
            // The report models the rigid bodies alone: its M is set against theirs, without
            // the armature the robot file may add on the diagonal.
            let (label, truth) = match what {
                "M" if i == j => {
                    (format!("M{}{}", i + 1, j + 1), dy.m[i][j].sub(&d.robot.joints[i].armature))
                }
                "M" => (format!("M{}{}", i + 1, j + 1), dy.m[i][j].clone()),
                "G" => (format!("G{}", i + 1), dy.g[i].clone()),
                _ => (format!("V{}", i + 1), dy.v[i].clone()),
            };
            let wrong = printed.sub(&truth);
            rows.push(vec![MathCell::Text(label), cell(&p, &printed), cell(&p, &truth), cell(&p, &wrong)]);
        }
        let rigid = if drive.armature {
            " The report models the rigid bodies alone, so its M is set against the rigid bodies' M, without the robot file's armature Ia."
        } else {
            ""
        };
        b.push(Block::Para(format!(
            "The report's entries as printed (section 4; PHYSICS.md items 4-12), beside the correct ones; the last column is the report's minus the correct (0 where the report is right).{rigid}"
        )));
        b.push(Block::MathTable(
            vec![
                "entry".into(),
                "the report (as printed)".into(),
                "correct".into(),
                "report − correct".into(),
            ],
            rows,
        ));
    }
    Ok(Some(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::page::{blocks_html, blocks_md};

    #[test]
    fn the_section_shows_the_derived_and_the_reports_entries() {
        let blocks = blocks(&rpr_dh::Robot::report_arm()).unwrap().unwrap();
        let tables: Vec<&Vec<Vec<MathCell>>> = blocks
            .iter()
            .filter_map(|b| if let Block::MathTable(_, r) = b { Some(r) } else { None })
            .collect();
        assert_eq!(tables.len(), 2);
        let latex = |c: &MathCell| match c {
            MathCell::Math { latex, .. } => latex.clone(),
            MathCell::Text(t) => t.clone(),
        };
        // derived: M11..M33, V1..V3, G1..G3
        assert_eq!(tables[0].len(), 12);
        assert_eq!(latex(&tables[0][10][1]), r"-\left(m_{2} + m_{3}\right) g c_{1}");
        // the report's G2 beside the correct one, and the report's M23 = 0
        let g2 = tables[1].iter().find(|r| latex(&r[0]) == "G2").unwrap();
        assert_eq!(latex(&g2[1]), r"\left(m_{2} - m_{3}\right) g c_{1}");
        assert_eq!(latex(&g2[2]), r"-\left(m_{2} + m_{3}\right) g c_{1}");
        let m23 = tables[1].iter().find(|r| latex(&r[0]) == "M23").unwrap();
        assert_eq!(latex(&m23[1]), "0");
        assert_eq!(tables[1].len(), 8);
        let html = blocks_html(&blocks);
        assert!(html.contains("<math xmlns=\"http://www.w3.org/1998/Math/MathML\">"));
        assert!(html.contains("<msub><mi>m</mi><mn>2</mn></msub>") && !html.contains("<script"));
        let md = blocks_md(&blocks);
        assert!(md.contains("## The equations of motion of the arm"));
        assert!(!md.contains("Drive terms") && !md.contains("armature"));
    }

    /// A report arm whose file adds armature and friction: the derived M11 holds the
    /// armature and the intro says so, while the report's M11 is set against the rigid
    /// bodies' M11, so the armature is not counted as the report's error.
    #[test]
    fn the_armature_is_not_the_reports_error() {
        let arm = rpr_dh::Robot::report_arm();
        let mut joints = arm.joints().to_vec();
        joints[0] = joints[0].clone().with_armature(0.2).with_friction(rpr_dh::Friction::new(0.5, 0.0));
        let robot = arm.with_joints(joints).unwrap();
        let with = blocks(&robot).unwrap().unwrap();
        let tables: Vec<&Vec<Vec<MathCell>>> =
            with.iter().filter_map(|b| if let Block::MathTable(_, r) = b { Some(r) } else { None }).collect();
        let latex = |c: &MathCell| match c {
            MathCell::Math { latex, .. } => latex.clone(),
            MathCell::Text(t) => t.clone(),
        };
        assert!(latex(&tables[0][0][1]).contains("I_{a1}"), "{}", latex(&tables[0][0][1]));
        let plain = blocks(&rpr_dh::Robot::report_arm()).unwrap().unwrap();
        let plain_tables: Vec<&Vec<Vec<MathCell>>> = plain
            .iter()
            .filter_map(|b| if let Block::MathTable(_, r) = b { Some(r) } else { None })
            .collect();
        let m11 = tables[1].iter().find(|r| latex(&r[0]) == "M11").unwrap();
        let m11_plain = plain_tables[1].iter().find(|r| latex(&r[0]) == "M11").unwrap();
        for k in 1..4 {
            assert_eq!(latex(&m11[k]), latex(&m11_plain[k]), "column {k}");
        }
        let md = blocks_md(&with);
        assert!(md.contains("+ F(qd)") && md.contains("Drive terms (armature and viscous friction)"), "{md}");
        assert!(md.contains("without the robot file's armature Ia"), "{md}");
    }
}
