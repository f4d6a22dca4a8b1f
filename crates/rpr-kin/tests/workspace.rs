//! Reachable and dexterous workspace: the report's arm (a disc), a 2R arm (an annulus,
//! so a hole), the dexterous region against the closed-form inverse, and errors.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Vector3;
use rpr_dh::{Convention, DhRow, Joint, JointKind, Limits, Robot};
use rpr_kin::*;

fn opts(resolution: usize) -> WorkspaceOptions {
    WorkspaceOptions { resolution, ..Default::default() }
}

#[test]
fn report_arm_reaches_a_disc() {
    let robot = Robot::report_arm();
    let w = workspace_analysis(&robot, &[], &opts(64)).unwrap();
    let reach = w.reachable;
    let r = 0.8 + (0.8f64 * 0.8 + 36.0).sqrt();
    let h = reach.cell;
    assert!((reach.area - PI * r * r).abs() < 2.0 * PI * r * h, "area {} vs {}", reach.area, PI * r * r);
    for (b, want) in reach.bounds.iter().zip([-r, -r, r, r]) {
        assert!((b - want).abs() < 2.0 * h, "bounds {:?}", reach.bounds);
    }
    assert_eq!(reach.boundary.len(), 1, "a disc has one outline");
    let outline = &reach.boundary[0];
    for p in outline {
        let d = p[0].hypot(p[1]);
        assert!((d - r).abs() < 2.0 * h, "vertex {p:?} at {d}");
    }
    assert!(reach.contains(0.0, 0.0) && reach.contains(6.0, 0.0) && !reach.contains(7.5, 0.0));
    assert_eq!(reach.points().len() as f64 * h * h, reach.area);
    assert!(w.dexterous.is_none());
}

#[test]
fn symmetry_shortcut_matches_the_full_sweep() {
    for robot in [Robot::report_arm(), two_r(1.0, 0.5)] {
        let fast = workspace_analysis(&robot, &[], &opts(64)).unwrap().reachable;
        let slow = workspace_analysis(&robot, &[], &WorkspaceOptions { exploit_symmetry: false, ..opts(64) })
            .unwrap()
            .reachable;
        assert_eq!((fast.nx, fast.ny, fast.origin), (slow.nx, slow.ny, slow.origin));
        let differ = fast.occupied.iter().zip(&slow.occupied).filter(|(a, b)| a != b).count();
        let boundary_cells: usize = slow.boundary.iter().map(|l| l.len()).sum::<usize>().max(1);
        // They may differ only in boundary cells.
        assert!(differ <= 4 * boundary_cells.max(64), "{differ} cells differ");
        assert!((fast.area - slow.area).abs() / slow.area < 0.03, "{} vs {}", fast.area, slow.area);
        assert_eq!(fast.boundary.len(), slow.boundary.len());
        assert!(fast.samples * 10 < slow.samples);
    }
}

#[test]
fn default_resolution_is_fast() {
    let robot = Robot::report_arm();
    let t = std::time::Instant::now();
    let w = workspace_analysis(&robot, &[0.0, FRAC_PI_2], &WorkspaceOptions::default()).unwrap();
    let dt = t.elapsed();
    assert_eq!(w.reachable.nx.max(w.reachable.ny), 257.min(w.reachable.nx.max(w.reachable.ny)));
    // generous: tests run at opt-level 1 on a shared machine
    assert!(dt.as_secs_f64() < 5.0, "{dt:?}");
}

#[test]
fn dexterous_region_agrees_with_the_closed_form() {
    let robot = Robot::report_arm();
    let phis = [0.0, FRAC_PI_2, PI, -FRAC_PI_2];
    let w = workspace_analysis(&robot, &phis, &opts(48)).unwrap();
    assert_eq!(w.dexterity_method, Some(DexterityMethod::ClosedForm));
    let dex = w.dexterous.unwrap();
    assert!(dex.area > 0.0 && dex.area < w.reachable.area);
    let ws = KinData::new(&robot);
    let (mut inside, mut outside) = (0, 0);
    for iy in 0..dex.ny {
        for ix in 0..dex.nx {
            let c = dex.cell_centre(ix, iy);
            let ok = phis.iter().all(|&phi| {
                ik_closed_form(&robot, &ws, PlanarPose::new(c[0], c[1], phi))
                    .is_ok_and(|s| s.iter().any(|b| b.within_limits))
            });
            assert_eq!(ok, dex.occupied[iy * dex.nx + ix], "cell {c:?}");
            if dex.occupied[iy * dex.nx + ix] {
                inside += 1;
                assert!(w.reachable.occupied[iy * dex.nx + ix]);
            } else {
                outside += 1;
            }
        }
    }
    assert!(inside > 100 && outside > 100);
}

fn two_r(l1: f64, l2: f64) -> Robot {
    let lim = Limits { lower: -PI, upper: PI, velocity: 1.0, effort: 1.0 };
    let joints = vec![
        Joint::new("q1", JointKind::Revolute, DhRow::IDENTITY).with_limits(lim),
        Joint::new("q2", JointKind::Revolute, DhRow::new(0.0, l1, 0.0, 0.0)).with_limits(lim),
    ];
    Robot::new("2R", Convention::Modified, Vector3::zeros(), joints, DhRow::new(0.0, l2, 0.0, 0.0)).unwrap()
}

#[test]
fn two_link_arm_reaches_an_annulus_with_a_hole() {
    let robot = two_r(1.0, 0.5);
    let w = workspace_analysis(&robot, &[0.0], &opts(96)).unwrap();
    let reach = &w.reachable;
    let h = reach.cell;
    let want = PI * (1.5f64.powi(2) - 0.5f64.powi(2));
    assert!((reach.area - want).abs() < 2.0 * PI * 2.0 * h, "area {} vs {want}", reach.area);
    assert_eq!(reach.boundary.len(), 2, "outer outline and the hole");
    let area = |l: &Vec<[f64; 2]>| {
        let n = l.len();
        (0..n).map(|i| l[i][0] * l[(i + 1) % n][1] - l[(i + 1) % n][0] * l[i][1]).sum::<f64>() / 2.0
    };
    assert!(area(&reach.boundary[0]) > 0.0 && area(&reach.boundary[1]) < 0.0, "outer CCW, hole CW");
    assert!(!reach.contains(0.0, 0.0) && reach.contains(1.0, 0.0));
    // No closed form for 2R: the sampled method, a subset of the reachable region.
    assert_eq!(w.dexterity_method, Some(DexterityMethod::Sampled));
    let dex = w.dexterous.as_ref().unwrap();
    assert!(dex.occupied.iter().zip(&reach.occupied).all(|(d, r)| !d || *r));
    assert!(dex.area > 0.0 && dex.area < reach.area);
}

#[test]
fn workspace_errors() {
    use rpr_kin::KinError;
    let spatial = Robot::new(
        "spatial",
        Convention::Modified,
        Vector3::zeros(),
        vec![
            Joint::new("a", JointKind::Revolute, DhRow::IDENTITY),
            Joint::new("b", JointKind::Revolute, DhRow::new(FRAC_PI_2, 0.5, 0.0, 0.0)),
        ],
        DhRow::new(0.0, 0.3, 0.0, 0.0),
    )
    .unwrap();
    assert!(matches!(workspace_analysis(&spatial, &[], &opts(32)), Err(KinError::NotPlanar { .. })));
    let free = Robot::new(
        "free slider",
        Convention::Modified,
        Vector3::zeros(),
        vec![Joint::new("s", JointKind::Prismatic, DhRow::new(FRAC_PI_2, 0.0, 0.0, 0.0))],
        DhRow::IDENTITY,
    )
    .unwrap();
    assert!(matches!(workspace_analysis(&free, &[], &opts(32)), Err(KinError::BadOption { .. })));
    let robot = Robot::report_arm();
    assert!(workspace_analysis(&robot, &[], &opts(0)).is_err());
    assert!(workspace_analysis(&robot, &[f64::NAN], &opts(16)).is_err());
}

/// `workspace_analysis` with `parallel: true` on pools of 2 and 3 threads equals the serial
/// computation (`parallel: false`) exactly: every cell, area, bound, outline and count.
fn assert_parallel_equals_serial(robot: &Robot, phis: &[f64], o: &WorkspaceOptions) {
    let serial = workspace_analysis(robot, phis, &WorkspaceOptions { parallel: false, ..o.clone() }).unwrap();
    for threads in [2, 3] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let par = pool
            .install(|| workspace_analysis(robot, phis, &WorkspaceOptions { parallel: true, ..o.clone() }))
            .unwrap();
        assert!(
            par == serial,
            "{}: {threads} threads differ from serial (phis {phis:?}, {o:?})",
            robot.name()
        );
    }
}

#[test]
fn parallel_workspace_equals_serial_on_the_report_arm() {
    let robot = Robot::report_arm();
    for exploit_symmetry in [true, false] {
        let o = WorkspaceOptions { exploit_symmetry, ..opts(48) };
        assert_parallel_equals_serial(&robot, &[], &o);
        assert_parallel_equals_serial(&robot, &[0.0, FRAC_PI_2], &o);
    }
    assert_parallel_equals_serial(&robot, &[0.3], &WorkspaceOptions::default());
    // The 2R arm: symmetry shortcut, and the sampled dexterity (angle masks merged by OR).
    assert_parallel_equals_serial(&two_r(1.0, 0.5), &[], &opts(64));
    assert_parallel_equals_serial(&two_r(1.0, 0.5), &[0.0, 1.0], &opts(64));
}

/// A random planar chain: revolute joints act about z, prismatic ones slide in the plane
/// (alpha = +-pi/2 turns the joint axis between the two, as on the report's arm); limits
/// that do not make a full turn, so the general sweep (no shortcut) runs.
fn planar_chain(kinds: &[bool], lengths: &[f64], spans: &[f64]) -> Robot {
    let mut vertical = true; // the current joint axis is the base z
    let joints = kinds
        .iter()
        .enumerate()
        .map(|(i, &revolute)| {
            let a = if i == 0 { 0.0 } else { lengths[i - 1] };
            let alpha = match (vertical, revolute) {
                (true, false) => FRAC_PI_2,
                (false, true) => -FRAC_PI_2,
                _ => 0.0,
            };
            vertical = revolute;
            let (kind, lim) = if revolute {
                (
                    JointKind::Revolute,
                    Limits { lower: -spans[i], upper: 0.5 * spans[i], velocity: 1.0, effort: 1.0 },
                )
            } else {
                (
                    JointKind::Prismatic,
                    Limits { lower: 0.0, upper: 0.3 * spans[i], velocity: 1.0, effort: 1.0 },
                )
            };
            Joint::new(format!("q{}", i + 1), kind, DhRow::new(alpha, a, 0.0, 0.0)).with_limits(lim)
        })
        .collect();
    let tool = DhRow::new(0.0, lengths[kinds.len() - 1], 0.0, 0.0);
    Robot::new("random planar", Convention::Modified, Vector3::zeros(), joints, tool).unwrap()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(8))]

    #[test]
    fn parallel_workspace_equals_serial_on_random_planar_arms(
        kinds in proptest::collection::vec(proptest::bool::ANY, 1..=4),
        lengths in proptest::collection::vec(0.1..1.5f64, 4),
        spans in proptest::collection::vec(0.3..3.0f64, 4),
        phi in -3.0..3.0f64,
        symmetric in proptest::bool::ANY,
    ) {
        let robot = planar_chain(&kinds, &lengths, &spans);
        let o = WorkspaceOptions { resolution: 24, exploit_symmetry: symmetric, ..Default::default() };
        assert_parallel_equals_serial(&robot, &[], &o);
        assert_parallel_equals_serial(&robot, &[phi], &o);
    }
}
