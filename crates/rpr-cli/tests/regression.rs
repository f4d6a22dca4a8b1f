//! Regression tests for the report's dynamics errors (PHYSICS.md, "Where the report errs",
//! items 4–12): each evaluates the expression the report prints (its section 4.1) and shows
//! that it differs from the true value, computed by rpr-dyn's generic CRBA / RNEA, at a
//! stated state of the report's arm.
//!
//! The printed expressions are the report module's ([`rpr_cli::report::errata`]), the one
//! place they are written down: these tests pin the same functions the report's errata
//! table and its dashed "ME-452 report" curves evaluate. (They live in rpr-cli for that
//! reason; rpr-dyn has no copy of the report's wrong formulas.)

use nalgebra::{Matrix3, Vector3};
use rpr_cli::report::errata::{Params, report_gravity, report_mass_matrix, report_velocity};
use rpr_dh::Robot;
use rpr_dyn::*;

// The report arm's parameters (configs/rpr.toml), as the assertions below state them;
// `the_report_arm_has_the_stated_parameters` checks them against the robot.
const L1: f64 = 0.8;
const L3: f64 = 0.8;
const M1: f64 = 1.0;
const M2: f64 = 1.0;
const M3: f64 = 1.0;
const G: f64 = 9.81;

fn params() -> Params {
    Params::of(&Robot::report_arm()).expect("the report arm is an RPR arm")
}

/// The report's printed M(q).
fn report_m(q: &Vector3<f64>) -> Matrix3<f64> {
    let m = report_mass_matrix(&params(), q.as_slice());
    Matrix3::from_fn(|i, j| m[i][j])
}

/// The report's printed V(q, qd).
fn report_v(q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
    Vector3::from(report_velocity(&params(), q.as_slice(), qd.as_slice()))
}

/// The report's printed G2.
fn report_g2(q: &Vector3<f64>) -> f64 {
    report_gravity(&params(), q.as_slice())[1]
}

#[test]
fn the_report_arm_has_the_stated_parameters() {
    let p = params();
    assert_eq!((p.l1, p.l3, p.m, p.g), (L1, L3, [M1, M2, M3], G));
}

fn true_m(q: &Vector3<f64>) -> Matrix3<f64> {
    let m = crba_alloc(&Robot::report_arm(), q.as_slice()).unwrap();
    Matrix3::from_fn(|i, j| m[(i, j)])
}

fn true_v(q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
    Vector3::from_column_slice(
        &velocity_terms_alloc(&Robot::report_arm(), q.as_slice(), qd.as_slice()).unwrap(),
    )
}

/// V from a mass matrix function by its Christoffel symbols, with central differences
/// (test only): `V_i = Σ_jk (∂_k M_ij − ½ ∂_i M_jk) qd_j qd_k`.
fn christoffel_v(
    m: impl Fn(&Vector3<f64>) -> Matrix3<f64>,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
) -> Vector3<f64> {
    let h = 1e-6;
    let dm: Vec<Matrix3<f64>> = (0..3)
        .map(|k| {
            let mut e = Vector3::zeros();
            e[k] = h;
            (m(&(q + e)) - m(&(q - e))) / (2.0 * h)
        })
        .collect();
    Vector3::from_fn(|i, _| {
        let mut s = 0.0;
        for j in 0..3 {
            for k in 0..3 {
                s += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
            }
        }
        s
    })
}

#[test]
fn error_4_report_m11_depends_on_theta1_the_true_one_does_not() {
    // 4 m2 l1 s1 c1 d2 = 2 m2 l1 d2 sin(2 theta1): 3.2 kg m^2 between theta1 = 0 and pi/4.
    let (a, b) = (Vector3::new(0.0, 2.0, -0.4), Vector3::new(std::f64::consts::FRAC_PI_4, 2.0, -0.4));
    let (ra, rb) = (report_m(&a)[(0, 0)], report_m(&b)[(0, 0)]);
    assert!((ra - rb + 2.0 * M2 * L1 * 2.0).abs() < 1e-12, "report M11: {ra} vs {rb}");
    let (ta, tb) = (true_m(&a)[(0, 0)], true_m(&b)[(0, 0)]);
    assert!((ta - tb).abs() < 1e-12, "true M11: {ta} vs {tb}");
}

#[test]
fn error_5_report_m11_lacks_m3_l1_l3_c3() {
    // At theta1 = 0 the report's spurious s1 c1 term vanishes; what is left is the missing term.
    let q = Vector3::new(0.0, 2.0, -0.4);
    let diff = true_m(&q)[(0, 0)] - report_m(&q)[(0, 0)];
    assert!((diff - M3 * L1 * L3 * q.z.cos()).abs() < 1e-12, "difference {diff}");
    assert!(diff.abs() > 0.5);
}

#[test]
fn error_6_report_m12_depends_on_theta1_and_lacks_m3_l3_c3_over_2() {
    let (a, b) = (Vector3::new(0.3, 2.0, -0.4), Vector3::new(1.2, 2.0, -0.4));
    assert!((report_m(&a)[(0, 1)] - report_m(&b)[(0, 1)]).abs() > 0.5);
    assert!((true_m(&a)[(0, 1)] - true_m(&b)[(0, 1)]).abs() < 1e-12);
    // At theta1 = pi/4 (cos 2 theta1 = 0) the report gives -m3 l1; the truth adds
    // -m2 l1 - m3 l3 c3 / 2.
    let q = Vector3::new(std::f64::consts::FRAC_PI_4, 2.0, -0.4);
    let (r, t) = (report_m(&q)[(0, 1)], true_m(&q)[(0, 1)]);
    assert!((r + M3 * L1).abs() < 1e-12);
    assert!((t - r + M2 * L1 + M3 * L3 * q.z.cos() / 2.0).abs() < 1e-12, "{t} vs {r}");
}

#[test]
fn error_7_report_m13_lacks_m3_l1_l3_c3_over_2() {
    let q = Vector3::new(0.7, 2.5, 0.3);
    let diff = true_m(&q)[(0, 2)] - report_m(&q)[(0, 2)];
    assert!((diff - M3 * L1 * L3 * q.z.cos() / 2.0).abs() < 1e-12, "difference {diff}");
    assert!(diff.abs() > 0.3);
}

#[test]
fn error_8_report_m23_is_zero_the_true_one_is_minus_m3_l3_c3_over_2() {
    let q = Vector3::new(0.7, 2.5, 0.3);
    assert_eq!(report_m(&q)[(1, 2)], 0.0);
    let t = true_m(&q)[(1, 2)];
    assert!((t + M3 * L3 * q.z.cos() / 2.0).abs() < 1e-12);
    assert!(t.abs() > 0.3, "{t}");
}

#[test]
fn error_9_report_g2_is_zero_the_true_one_is_minus_m2_plus_m3_g_c1() {
    let q = Vector3::new(0.3, 2.0, -0.4);
    assert_eq!(report_g2(&q), 0.0);
    let g = gravity_alloc(&Robot::report_arm(), q.as_slice()).unwrap();
    assert!((g[1] + (M2 + M3) * G * q.x.cos()).abs() < 1e-12);
    assert!(g[1].abs() > 18.0, "{}", g[1]);
}

#[test]
fn error_10_report_v1_is_wrong() {
    // A term missing a factor d2 (2 m2 w1 v2 for 2 m2 d2 w1 v2) and theta1-dependent terms.
    let qd = Vector3::new(1.0, 1.0, 0.0);
    let q = Vector3::new(0.0, 3.0, 0.0);
    let (r, t) = (report_v(&q, &qd)[0], true_v(&q, &qd)[0]);
    assert!((r - t).abs() > 1.0, "report V1 {r} vs true {t}");
    let q2 = Vector3::new(1.0, 3.0, 0.0);
    assert!((report_v(&q2, &qd)[0] - r).abs() > 1.0);
    assert!((true_v(&q2, &qd)[0] - t).abs() < 1e-12);
}

#[test]
fn error_11_report_v2_depends_on_theta1_and_lacks_the_centrifugal_term() {
    // Pure theta1 spin at theta1 = 0: the report gives 0, the truth -mu d2 w1^2 + k s3 w1^2.
    let qd = Vector3::new(1.0, 0.0, 0.0);
    let q = Vector3::new(0.0, 2.0, 0.5);
    assert_eq!(report_v(&q, &qd)[1], 0.0);
    let t = true_v(&q, &qd)[1];
    let want = -(M2 + M3) * q.y + M3 * L3 / 2.0 * q.z.sin();
    assert!((t - want).abs() < 1e-12, "{t} vs {want}");
    let q2 = Vector3::new(0.7, 2.0, 0.5);
    assert!((report_v(&q2, &qd)[1] - report_v(&q, &qd)[1]).abs() > 1.0);
    assert!((true_v(&q2, &qd)[1] - t).abs() < 1e-12);
}

#[test]
fn error_12_report_v3_lacks_the_w1_squared_term() {
    let qd = Vector3::new(1.0, 0.0, 0.0);
    let q = Vector3::new(0.3, 2.0, 0.5);
    let r = report_v(&q, &qd)[2];
    let t = true_v(&q, &qd)[2];
    let k = M3 * L3 / 2.0;
    assert!((t - k * (L1 * q.z.sin() + q.y * q.z.cos())).abs() < 1e-12);
    assert!((r - t).abs() > 0.5, "report V3 {r} vs true {t}");
}

#[test]
fn errors_10_to_12_report_v_is_not_even_consistent_with_its_own_m() {
    let q = Vector3::new(0.3, 2.0, 0.5);
    let qd = Vector3::new(0.8, -0.6, 1.1);
    let own = christoffel_v(report_m, &q, &qd);
    let printed = report_v(&q, &qd);
    assert!((own - printed).abs().max() > 0.5, "{own} vs {printed}");
    // The same construction on the true M gives the true V (so the check is sound).
    let from_true = christoffel_v(true_m, &q, &qd);
    assert!((from_true - true_v(&q, &qd)).abs().max() < 1e-6);
}
