//! Time laws: boundary conditions, exact derivatives (checked against central differences),
//! trapezoid limits.
#![allow(clippy::needless_range_loop)] // per-axis checks read best with indices

use proptest::prelude::*;
use rpr_traj::{Cubic, Linear, Quintic, Side, TimeLaw, Trapezoid};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// Checks velocity, acceleration and jerk against central differences of the level below.
fn check_derivatives(law: &dyn TimeLaw, tau: f64) {
    let h = 1e-5;
    let (m, p) = (law.eval(tau - h, Side::Right), law.eval(tau + h, Side::Right));
    let d = law.eval(tau, Side::Right);
    for i in 0..law.dim() {
        let fd_v = (p.pos[i] - m.pos[i]) / (2.0 * h);
        let fd_a = (p.vel[i] - m.vel[i]) / (2.0 * h);
        let fd_j = (p.acc[i] - m.acc[i]) / (2.0 * h);
        assert!(close(d.vel[i], fd_v, 1e-6), "vel {} vs {fd_v} at {tau}", d.vel[i]);
        assert!(close(d.acc[i], fd_a, 1e-6), "acc {} vs {fd_a} at {tau}", d.acc[i]);
        assert!(close(d.jerk[i], fd_j, 1e-6), "jerk {} vs {fd_j} at {tau}", d.jerk[i]);
    }
}

fn vec3() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-5.0..5.0f64, 3)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn cubic_meets_its_boundary_conditions(t in 0.1..5.0f64, p0 in vec3(), v0 in vec3(), p1 in vec3(), v1 in vec3()) {
        let c = Cubic::new(t, &p0, &v0, &p1, &v1).unwrap();
        let (a, b) = (c.eval(0.0, Side::Right), c.eval(t, Side::Left));
        for i in 0..3 {
            prop_assert!(close(a.pos[i], p0[i], 1e-12) && close(a.vel[i], v0[i], 1e-12));
            prop_assert!(close(b.pos[i], p1[i], 1e-10) && close(b.vel[i], v1[i], 1e-10));
        }
        check_derivatives(&c, t * 0.37);
    }

    #[test]
    fn quintic_meets_its_boundary_conditions(
        t in 0.1..5.0f64, p0 in vec3(), v0 in vec3(), a0 in vec3(), p1 in vec3(), v1 in vec3(), a1 in vec3()
    ) {
        let q = Quintic::new(t, &p0, &v0, &a0, &p1, &v1, &a1).unwrap();
        let (a, b) = (q.eval(0.0, Side::Right), q.eval(t, Side::Left));
        for i in 0..3 {
            prop_assert!(close(a.pos[i], p0[i], 1e-12) && close(a.vel[i], v0[i], 1e-12) && close(a.acc[i], a0[i], 1e-12));
            prop_assert!(close(b.pos[i], p1[i], 1e-9), "{} {}", b.pos[i], p1[i]);
            prop_assert!(close(b.vel[i], v1[i], 1e-9) && close(b.acc[i], a1[i], 1e-9));
        }
        check_derivatives(&q, t * 0.61);
    }

    #[test]
    fn trapezoid_from_limits_never_exceeds_them(
        p0 in vec3(), p1 in vec3(),
        vmax in proptest::collection::vec(0.1..3.0f64, 3),
        amax in proptest::collection::vec(0.1..10.0f64, 3),
    ) {
        prop_assume!(p0.iter().zip(&p1).any(|(a, b)| (a - b).abs() > 1e-3));
        let tr = Trapezoid::from_limits(&p0, &p1, &vmax, &amax).unwrap();
        let t = tr.duration();
        let (a, b) = (tr.eval(0.0, Side::Right), tr.eval(t, Side::Left));
        let mut some_limit_reached = false;
        for i in 0..3 {
            prop_assert!(close(a.pos[i], p0[i], 1e-12) && a.vel[i] == 0.0);
            prop_assert!(close(b.pos[i], p1[i], 1e-9) && b.vel[i].abs() < 1e-12);
        }
        for k in 0..=400 {
            let tau = t * k as f64 / 400.0;
            for side in [Side::Left, Side::Right] {
                let d = tr.eval(tau, side);
                for i in 0..3 {
                    prop_assert!(d.vel[i].abs() <= vmax[i] * (1.0 + 1e-12), "v {} > {}", d.vel[i], vmax[i]);
                    prop_assert!(d.acc[i].abs() <= amax[i] * (1.0 + 1e-12), "a {} > {}", d.acc[i], amax[i]);
                    some_limit_reached |= close(d.acc[i].abs(), amax[i], 1e-9);
                }
            }
        }
        // Time-optimal among synchronised profiles: some axis uses its whole acceleration.
        prop_assert!(some_limit_reached);
        check_derivatives(&tr, t * 0.5 + 1e-3);
    }

    #[test]
    fn trapezoid_from_duration_ends_at_rest(p0 in vec3(), p1 in vec3(), t in 0.1..5.0f64, blend in 0.05..0.5f64) {
        let tr = Trapezoid::from_duration(&p0, &p1, t, blend).unwrap();
        let b = tr.eval(t, Side::Left);
        for i in 0..3 {
            prop_assert!(close(b.pos[i], p1[i], 1e-10) && b.vel[i].abs() < 1e-10);
        }
        // Position and velocity are continuous at the blend points; the acceleration jumps.
        for &bp in &tr.breakpoints() {
            let (l, r) = (tr.eval(bp, Side::Left), tr.eval(bp, Side::Right));
            for i in 0..3 {
                prop_assert!(close(l.pos[i], r.pos[i], 1e-12) && close(l.vel[i], r.vel[i], 1e-12));
            }
        }
    }
}

#[test]
fn trapezoid_triangular_when_the_cruise_speed_is_not_reached() {
    // 1 m with a = 1 m/s^2 and v = 10 m/s: triangular, T = 2 s, peak 1 m/s.
    let tr = Trapezoid::from_limits(&[0.0], &[1.0], &[10.0], &[1.0]).unwrap();
    assert!(close(tr.duration(), 2.0, 1e-15));
    assert_eq!(tr.breakpoints(), vec![1.0]);
    assert!(close(tr.eval(1.0, Side::Left).vel[0], 1.0, 1e-15));
    assert_eq!(tr.eval(1.0, Side::Left).acc[0], 1.0);
    assert_eq!(tr.eval(1.0, Side::Right).acc[0], -1.0);
}

#[test]
fn linear_is_uniform() {
    let l = Linear::new(2.0, &[1.0], &[5.0]).unwrap();
    for k in 0..=10 {
        let d = l.eval(0.2 * k as f64, Side::Right);
        assert!(close(d.pos[0], 1.0 + 0.4 * k as f64, 1e-15));
        assert_eq!((d.vel[0], d.acc[0], d.jerk[0]), (2.0, 0.0, 0.0));
    }
}

#[test]
fn bad_inputs_are_errors() {
    assert!(Cubic::new(0.0, &[0.0], &[0.0], &[1.0], &[0.0]).is_err());
    assert!(Cubic::new(-1.0, &[0.0], &[0.0], &[1.0], &[0.0]).is_err());
    assert!(Cubic::new(f64::NAN, &[0.0], &[0.0], &[1.0], &[0.0]).is_err());
    assert!(Cubic::new(1.0, &[0.0], &[0.0], &[1.0, 2.0], &[0.0]).is_err());
    assert!(Quintic::rest_to_rest(1.0, &[f64::INFINITY], &[1.0]).is_err());
    assert!(Trapezoid::from_duration(&[0.0], &[1.0], 1.0, 0.6).is_err());
    assert!(Trapezoid::from_duration(&[0.0], &[1.0], 1.0, 0.0).is_err());
    assert!(Trapezoid::from_limits(&[0.0], &[1.0], &[0.0], &[1.0]).is_err());
    assert!(Trapezoid::from_limits(&[0.0], &[1.0], &[1.0], &[f64::INFINITY]).is_err());
    assert!(Trapezoid::from_limits(&[1.0], &[1.0], &[1.0], &[1.0]).is_err());
    assert!(Linear::new(1.0, &[0.0], &[1.0, 1.0]).is_err());
}
