//! The RPR closed form against the generic recursive algorithms, and its own properties.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rpr_dh::strategy::{inertia, rpr_arms};
use rpr_dh::{Convention, DhRow, Joint, Robot};
use rpr_dyn::*;

fn vec3(r: std::ops::Range<f64>) -> impl Strategy<Value = Vector3<f64>> {
    (r.clone(), r.clone(), r).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// An RPR arm with general inertia: any inertia tensors (rotated boxes), COMs of links 1
/// and 3 anywhere on x (and off the plane), link 2's COM off the plane, joint offsets,
/// d offsets of the revolute rows, gravity in any direction.
fn general_rpr() -> impl Strategy<Value = Robot> {
    (
        rpr_dh::strategy::rpr_params(),
        (inertia(1.0), inertia(2.0), inertia(0.5)),
        (vec3(-0.8..0.8), vec3(-0.8..0.8), vec3(-0.8..0.8)),
        vec3(-1.0..1.0),
        vec3(-12.0..12.0),
    )
        .prop_map(|(p, (i1, i2, i3), (c1, c2, c3), off, g)| {
            let base = p.robot();
            let mut j: Vec<Joint> = base.joints().to_vec();
            j[0].link.inertia = i1 * j[0].link.mass;
            j[1].link.inertia = i2 * j[1].link.mass;
            j[2].link.inertia = i3 * j[2].link.mass;
            j[0].link.com = Vector3::new(c1.x, 0.0, c1.z);
            j[1].link.com = Vector3::new(0.0, c2.y, 0.0);
            j[2].link.com = Vector3::new(c3.x, 0.0, c3.z);
            j[0].dh_mut().unwrap().theta = off.x;
            j[1].dh_mut().unwrap().d = off.y;
            j[2].dh_mut().unwrap().theta = off.z;
            j[0].dh_mut().unwrap().d = 0.3 * off.y;
            j[2].dh_mut().unwrap().d = -0.7 * off.x;
            Robot::new("general RPR", Convention::Modified, g, j, *base.tool().dh().unwrap()).unwrap()
        })
}

fn state() -> impl Strategy<Value = (Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    (vec3(-3.0..3.0), vec3(-3.0..3.0), vec3(-5.0..5.0)).prop_map(|(mut q, qd, qdd)| {
        q.y = q.y.abs() + 0.1;
        (q, qd, qdd)
    })
}

fn agree(
    robot: &Robot,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    qdd: &Vector3<f64>,
) -> Result<(), TestCaseError> {
    let cf = RprClosedForm::from_robot(robot).unwrap();
    let mut ws = DynData::new(robot);
    let tol = |x: f64| 1e-10 * (1.0 + x.abs());
    let tau = cf.tau(q, qd, qdd);
    let want = rnea(robot, &mut ws, q.as_slice(), qd.as_slice(), qdd.as_slice()).unwrap();
    for i in 0..3 {
        prop_assert!((tau[i] - want[i]).abs() < tol(want[i]), "tau{}: {} vs {}", i + 1, tau[i], want[i]);
    }
    let m = cf.mass_matrix(q);
    let want = crba(robot, &mut ws, q.as_slice()).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            prop_assert!((m[(i, j)] - want[(i, j)]).abs() < tol(want[(i, j)]), "M{}{}", i + 1, j + 1);
        }
    }
    let c = cf.coriolis(q, qd);
    let want = coriolis_matrix(robot, &mut ws, q.as_slice(), qd.as_slice()).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            prop_assert!(
                (c[(i, j)] - want[(i, j)]).abs() < tol(want[(i, j)]),
                "C{}{}: {} vs {}",
                i + 1,
                j + 1,
                c[(i, j)],
                want[(i, j)]
            );
        }
    }
    let g = cf.gravity(q);
    let want = gravity(robot, &mut ws, q.as_slice()).unwrap();
    for i in 0..3 {
        prop_assert!((g[i] - want[i]).abs() < tol(want[i]), "G{}", i + 1);
    }
    let v = cf.velocity_terms(q, qd);
    let want = velocity_terms(robot, &mut ws, q.as_slice(), qd.as_slice()).unwrap();
    for i in 0..3 {
        prop_assert!((v[i] - want[i]).abs() < tol(want[i]), "V{}", i + 1);
    }
    let cqd = c * qd;
    prop_assert!((cqd - v).abs().max() < 1e-10 * (1.0 + v.abs().max()));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn closed_form_equals_generic_on_the_report_arm((q, qd, qdd) in state()) {
        agree(&Robot::report_arm(), &q, &qd, &qdd)?;
    }

    #[test]
    fn closed_form_equals_generic_on_random_rpr_arms(robot in rpr_arms(), (q, qd, qdd) in state()) {
        agree(&robot, &q, &qd, &qdd)?;
    }

    #[test]
    fn closed_form_equals_generic_with_general_inertia(robot in general_rpr(), (q, qd, qdd) in state()) {
        agree(&robot, &q, &qd, &qdd)?;
    }

    #[test]
    fn closed_form_mdot_minus_2c_is_skew(robot in rpr_arms(), (q, qd, _) in state()) {
        let cf = RprClosedForm::from_robot(&robot).unwrap();
        let h = 1e-6;
        let mdot: Matrix3<f64> = (cf.mass_matrix(&(q + qd * h)) - cf.mass_matrix(&(q - qd * h))) / (2.0 * h);
        let s = mdot - cf.coriolis(&q, &qd) * 2.0;
        prop_assert!((s + s.transpose()).abs().max() < 1e-6 * (1.0 + mdot.abs().max()));
    }
}

#[test]
fn other_structures_are_named_errors() {
    let report = Robot::report_arm();
    let j = report.joints().to_vec();
    let g = report.gravity();
    let tool = *report.tool().dh().unwrap();
    let err = |robot: Robot| RprClosedForm::from_robot(&robot).unwrap_err().to_string();

    // The same numbers read as a standard table are another arm: its slide is not in the plane.
    let standard = Robot::new("std", Convention::Standard, g, j.clone(), tool).unwrap();
    let e = err(standard);
    assert!(e.contains("joint "), "{e}");

    let two = Robot::new("two", Convention::Modified, g, j[..2].to_vec(), tool).unwrap();
    assert!(err(two).contains("it has 2 joints"));

    let mut rrr = j.clone();
    rrr[1].kind = rpr_dh::JointKind::Revolute;
    let e = err(Robot::new("rrr", Convention::Modified, g, rrr, tool).unwrap());
    assert!(e.contains("joint 2 (\"d2\") is revolute"), "{e}");

    let mut twisted = j.clone();
    *twisted[2].dh_mut().unwrap() = DhRow::new(-1.0, 0.0, 0.0, 0.0);
    let e = err(Robot::new("twisted", Convention::Modified, g, twisted, tool).unwrap());
    assert!(e.contains("joint 3 (\"theta3\") has alpha = -1"), "{e}");

    let mut off_axis = j.clone();
    off_axis[2].link.com.y = 0.1;
    let e = err(Robot::new("off", Convention::Modified, g, off_axis, tool).unwrap());
    assert!(e.contains("link.com[1] = 0.1"), "{e}");
}
