//! Via-point plans: the report's pick-and-place coefficients, C1 / C2 continuity on random
//! via-point sets, sampling.
#![allow(clippy::needless_range_loop)] // per-axis checks read best with indices

use proptest::prelude::*;
use rpr_traj::{Motion, Plan, Profile, SampleTimes, Side, TrajError, Via, Waypoint};
use std::f64::consts::FRAC_PI_2;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

fn pick_place() -> Plan {
    Plan::through(
        &[
            Waypoint::new(0.0, [1.5, 2.0, FRAC_PI_2]),
            Waypoint::new(1.0, [2.5, 2.0, FRAC_PI_2]),
            Waypoint::new(2.0, [2.5, 2.5, FRAC_PI_2]),
        ],
        Profile::Cubic,
        &Via::Stop,
    )
    .unwrap()
}

#[test]
fn planner_reproduces_the_reports_coefficients() {
    let plan = pick_place();
    let segs = plan.segments();
    let starts = plan.segment_starts();
    let a = segs[0].poly().unwrap();
    let b = segs[1].poly().unwrap();
    // Segment A on [0, 1]: x = 1.5 + 3t^2 - 2t^3, y = 2.0.
    let xa = a.global_coefficients(0, starts[0]);
    let ya = a.global_coefficients(1, starts[0]);
    for (got, want) in xa.iter().zip([1.5, 0.0, 3.0, -2.0, 0.0, 0.0]) {
        assert!(close(*got, want, 1e-14), "x_A {xa:?}");
    }
    for (got, want) in ya.iter().zip([2.0, 0.0, 0.0, 0.0, 0.0, 0.0]) {
        assert!(close(*got, want, 1e-14), "y_A {ya:?}");
    }
    // Segment B on [1, 2]: x = 2.5, y = 4.5 - 6t + 4.5t^2 - t^3 (in the global time).
    let xb = b.global_coefficients(0, starts[1]);
    let yb = b.global_coefficients(1, starts[1]);
    for (got, want) in xb.iter().zip([2.5, 0.0, 0.0, 0.0, 0.0, 0.0]) {
        assert!(close(*got, want, 1e-14), "x_B {xb:?}");
    }
    for (got, want) in yb.iter().zip([4.5, -6.0, 4.5, -1.0, 0.0, 0.0]) {
        assert!(close(*got, want, 1e-13), "y_B {yb:?}");
    }
    // And the evaluation agrees with those polynomials everywhere, phi held.
    for k in 0..=200 {
        let t = k as f64 * 0.01;
        let d = plan.eval(t, Side::Right).unwrap();
        let (x, y) = if t < 1.0 {
            (1.5 + 3.0 * t * t - 2.0 * t.powi(3), 2.0)
        } else {
            (2.5, 4.5 - 6.0 * t + 4.5 * t * t - t.powi(3))
        };
        assert!(close(d.pos[0], x, 1e-13) && close(d.pos[1], y, 1e-13) && d.pos[2] == FRAC_PI_2, "t = {t}");
    }
}

#[test]
fn pick_place_samples_at_dt_001_have_two_values_at_the_via_point() {
    let motion = Motion::Plan(pick_place());
    let times = SampleTimes::new(&motion, 0.01, None).unwrap();
    assert_eq!(times.len(), 202);
    let all: Vec<_> = times.collect();
    assert_eq!(all.len(), 202);
    assert_eq!(all[0].t, 0.0);
    assert_eq!(all[201].t, 2.0);
    assert_eq!((all[100].t, all[100].side), (1.0, Some(Side::Left)));
    assert_eq!((all[101].t, all[101].side), (1.0, Some(Side::Right)));
    assert!(all.windows(2).all(|w| w[0].t <= w[1].t));
    let l = motion.eval(1.0, Side::Left).unwrap();
    let r = motion.eval(1.0, Side::Right).unwrap();
    assert!(close(l.acc[0], -6.0, 1e-12) && r.acc[0] == 0.0 && close(r.acc[1], 3.0, 1e-12));
}

#[test]
fn sampling_errors() {
    let motion = Motion::Plan(pick_place());
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        assert!(matches!(SampleTimes::new(&motion, dt, None), Err(TrajError::BadDt { .. })), "{dt}");
    }
    // 2 s at 1e-9 s is 2e9 samples: over the default cap of 1e8, an error, not an allocation.
    let err = SampleTimes::new(&motion, 1e-9, None).unwrap_err();
    assert!(matches!(err, TrajError::TooManySamples { cap: 100_000_000, .. }), "{err}");
    assert!(SampleTimes::new(&motion, 0.01, Some(201)).is_err());
    assert!(SampleTimes::new(&motion, 0.01, Some(202)).is_ok());
}

#[test]
fn breakpoints_closer_than_the_merge_tolerance_are_counted_exactly() {
    // Segments of 1e-9 s next to grid points at dt = 0.01: boundaries 1e-9 s apart, both
    // within 1e-6 dt of the grid point t = 1.
    let w = |t: f64, x: f64| Waypoint::new(t, [x]);
    for wps in [
        vec![w(0.0, 0.0), w(1.0, 1.0), w(1.0 + 1e-9, 2.0), w(2.0, 0.0)],
        vec![w(0.0, 0.0), w(1.0 - 1e-9, 1.0), w(1.0, 2.0), w(2.0, 0.0)],
        vec![w(0.0, 0.0), w(1e-9, 1.0), w(2.0 - 1e-9, 2.0), w(2.0, 0.0)],
    ] {
        let times = SampleTimes::new(
            &Motion::Plan(Plan::through(&wps, Profile::Cubic, &Via::Stop).unwrap()),
            0.01,
            None,
        )
        .unwrap();
        let n = times.len();
        let all: Vec<_> = times.collect();
        assert_eq!(all.len(), n);
        for w in &wps {
            assert!(all.iter().any(|s| s.t == w.t), "{} not sampled", w.t);
        }
    }
}

#[test]
fn waypoint_errors() {
    let w = |t: f64, x: f64| Waypoint::new(t, [x]);
    let e = Plan::through(&[w(0.0, 0.0), w(1.0, 1.0), w(1.0, 2.0)], Profile::Cubic, &Via::Stop).unwrap_err();
    assert!(matches!(e, TrajError::TimesNotIncreasing { index: 2, .. }), "{e}");
    let e = Plan::through(&[w(0.0, 0.0), w(1.0, 1.0), w(0.5, 2.0)], Profile::Cubic, &Via::Stop).unwrap_err();
    assert!(e.to_string().contains("waypoint 2 is at t = 0.5 s"), "{e}");
    assert!(Plan::through(&[w(0.0, 0.0)], Profile::Cubic, &Via::Stop).is_err());
    assert!(
        Plan::through(&[w(0.0, 0.0), Waypoint::new(1.0, [1.0, 2.0])], Profile::Cubic, &Via::Stop).is_err()
    );
    assert!(Plan::through(&[w(0.0, 0.0), w(1.0, 1.0)], Profile::Linear, &Via::continuous()).is_err());
    assert!(
        Plan::through(&[w(0.0, 0.0), w(1.0, 1.0)], Profile::Trapezoid { blend: 0.3 }, &Via::continuous())
            .is_err()
    );
    assert!(Plan::through(&[w(0.0, 0.0), w(f64::NAN, 1.0)], Profile::Cubic, &Via::Stop).is_err());
    assert!(matches!(pick_place().eval(2.5, Side::Right), Err(TrajError::TimeOutOfRange { .. })));
}

/// Random via-point sets: 2..7 waypoints of 3 axes with increasing times.
fn waypoints() -> impl Strategy<Value = Vec<Waypoint>> {
    (2usize..7).prop_flat_map(|n| {
        (
            -1.0..1.0f64,
            proptest::collection::vec(0.2..2.0f64, n - 1),
            proptest::collection::vec(proptest::collection::vec(-3.0..3.0f64, 3), n),
        )
            .prop_map(|(t0, gaps, points)| {
                let mut t = t0;
                let mut out = vec![Waypoint::new(t, points[0].clone())];
                for (g, p) in gaps.iter().zip(&points[1..]) {
                    t += g;
                    out.push(Waypoint::new(t, p.clone()));
                }
                out
            })
    })
}

/// Checks that the plan passes through the waypoints and is continuous at them up to `order`
/// (1: velocity, 2: acceleration); returns the largest acceleration jump seen.
fn check_plan(plan: &Plan, wps: &[Waypoint], order: usize) -> f64 {
    let mut max_jump: f64 = 0.0;
    for (k, w) in wps.iter().enumerate() {
        let l = plan.eval(w.t, Side::Left).unwrap();
        let r = plan.eval(w.t, Side::Right).unwrap();
        for i in 0..3 {
            assert!(close(l.pos[i], w.at[i], 1e-9) && close(r.pos[i], w.at[i], 1e-9), "waypoint {k}");
            if order >= 1 {
                assert!(close(l.vel[i], r.vel[i], 1e-9), "velocity jump at waypoint {k}: {l:?} {r:?}");
            }
            if order >= 2 {
                assert!(
                    close(l.acc[i], r.acc[i], 1e-8),
                    "acceleration jump at waypoint {k}: {} {}",
                    l.acc[i],
                    r.acc[i]
                );
            }
            max_jump = max_jump.max((l.acc[i] - r.acc[i]).abs());
        }
    }
    max_jump
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn stop_is_c1_and_rests_at_every_waypoint(wps in waypoints()) {
        for profile in [Profile::Cubic, Profile::Quintic, Profile::Trapezoid { blend: 0.25 }] {
            let plan = Plan::through(&wps, profile, &Via::Stop).unwrap();
            check_plan(&plan, &wps, 1);
            for w in &wps {
                let d = plan.eval(w.t, Side::Right).unwrap();
                prop_assert!(d.vel.iter().all(|v| v.abs() < 1e-9));
            }
        }
    }

    #[test]
    fn continuous_is_c2_with_the_chosen_end_velocities(
        wps in waypoints(),
        v0 in proptest::collection::vec(-2.0..2.0f64, 3),
        v1 in proptest::collection::vec(-2.0..2.0f64, 3),
    ) {
        let via = Via::Continuous { start_velocity: Some(v0.clone()), end_velocity: Some(v1.clone()) };
        for profile in [Profile::Cubic, Profile::Quintic] {
            let plan = Plan::through(&wps, profile, &via).unwrap();
            check_plan(&plan, &wps, 2);
            let (a, b) = (plan.eval(plan.start(), Side::Right).unwrap(), plan.eval(plan.end(), Side::Left).unwrap());
            for i in 0..3 {
                prop_assert!(close(a.vel[i], v0[i], 1e-9) && close(b.vel[i], v1[i], 1e-9));
            }
            // Sampling sees no jump at the via points: one sample each.
            let times = SampleTimes::new(&Motion::Plan(plan.clone()), 0.1, None).unwrap();
            prop_assert!(times.clone().all(|s| s.side.is_none()));
            prop_assert_eq!(times.len(), times.count());
        }
    }

    #[test]
    fn sample_times_are_ordered_and_include_every_boundary(wps in waypoints(), dt in 0.003..0.5f64) {
        let plan = Plan::through(&wps, Profile::Cubic, &Via::Stop).unwrap();
        let times = SampleTimes::new(&Motion::Plan(plan), dt, None).unwrap();
        let n = times.len();
        let all: Vec<_> = times.collect();
        prop_assert_eq!(all.len(), n);
        prop_assert!(all.windows(2).all(|w| w[0].t < w[1].t || (w[0].t == w[1].t && w[0].side == Some(Side::Left))));
        prop_assert!(all.windows(2).all(|w| w[1].t - w[0].t <= dt * (1.0 + 1e-9)));
        for w in &wps[1..wps.len() - 1] {
            prop_assert_eq!(all.iter().filter(|s| s.t == w.t).count(), 2);
        }
        prop_assert_eq!(all[0].t, wps[0].t);
        prop_assert_eq!(all[n - 1].t, wps[wps.len() - 1].t);
    }
}
