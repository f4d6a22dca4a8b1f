//! Base parameters: the counts (by hand for the report arm, from the literature for the
//! Puma 560), their physical meaning against PHYSICS.md, and `Y_b beta = Y pi`.

use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_dyn::regressor::*;
use rpr_dyn::{BaseParameters, rnea_alloc};

fn puma() -> Robot {
    Robot::from_toml_str_named(include_str!("../../../configs/puma560.toml"), "configs/puma560.toml").unwrap()
}

/// Numbers in [-1, 1) from the shared test generator, seeded with `seed`.
fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut g = rpr_dh::test_rng::Lcg(seed);
    move || g.symmetric()
}

/// `Y_b beta = Y pi = tau` at fresh states (not those the base parameters came from).
fn check_base_regressor(robot: &Robot, base: &BaseParameters, pi: &[f64], seed: u64) {
    let n = robot.dof();
    let opts = base.options();
    let (p, b) = (opts.columns(n), base.count());
    let beta = base.base_from_standard(pi).unwrap();
    let mut ws = RegressorData::new(robot);
    let mut rand = lcg(seed);
    let (mut y, mut yb) = (vec![0.0; n * p], vec![0.0; n * b]);
    for _ in 0..20 {
        let q: Vec<f64> = (0..n).map(|_| 1.5 * rand()).collect();
        let qd: Vec<f64> = (0..n).map(|_| 2.0 * rand()).collect();
        let qdd: Vec<f64> = (0..n).map(|_| 3.0 * rand()).collect();
        regressor(robot, &mut ws, opts, &q, &qd, &qdd, &mut y).unwrap();
        base.base_regressor(&y, &mut yb).unwrap();
        for j in 0..n {
            let full: f64 = (0..p).map(|k| y[j * p + k] * pi[k]).sum();
            let reduced: f64 = (0..b).map(|k| yb[j * b + k] * beta[k]).sum();
            let scale: f64 = 1.0 + (0..p).map(|k| (y[j * p + k] * pi[k]).abs()).sum::<f64>();
            assert!((full - reduced).abs() <= 1e-9 * scale, "joint {j}: Y pi {full} vs Y_b beta {reduced}");
        }
    }
}

#[test]
fn report_arm_has_nine_base_parameters_that_match_physics_md() {
    // By hand (T and U linear in the parameters; a combination is unidentifiable iff its
    // energy functions vanish). Every joint axis is parallel to the base z, so each link
    // moves in the plane and only m, the in-plane first moments and the inertia about
    // the plane's normal act (4 per link, 12). With e = (c1, s1), e⊥ = (-s1, c1):
    //   link 1 (turns about z1 = z0 through the fixed origin): T = Izz1 q1d²/2,
    //     U = g (mx1 s1 + my1 c1): Izz1, mx1, my1.
    //   link 2 (slides along z2 = -e⊥; normal y2 = z0; origin l1 e + d2 z2):
    //     m2: T = [(l1 q1d - d2d)² + d2² q1d²]/2, U = g (l1 s1 - d2 c1);
    //     mx2: T = l1 q1d² - q1d d2d, U = g s1;  mz2: T = d2 q1d², U = -g c1;
    //     Iyy2: T = q1d²/2, the same function as Izz1 -> "Izz1 + Iyy2".
    //   link 3 (turns about z3 ∥ z0 at the origin of frame 2): m3 has link 2's mass
    //     functions (same origin) -> "m2 + m3"; mx3, my3, Izz3 are independent
    //     (q3-dependent kinetic terms, U = g (mx3 sin q13 + my3 cos q13)).
    // m2's d2d² term, mz2's d2 q1d² term and mx2's q1d d2d term are each unique, so the
    // remaining nine are independent: mx1, my1, Izz1 + Iyy2, m2 + m3, mx2, mz2, mx3,
    // my3, Izz3.
    let robot = Robot::report_arm();
    let base = BaseParameters::of(&robot, RegressorOptions::RIGID).unwrap();
    assert_eq!(base.count(), 9, "{base}");
    assert_eq!(base.pivoted_rank(), 9);
    let text = base.descriptions();
    assert_eq!(
        text,
        ["Izz1 + Iyy2", "m1*cx1", "m1*cy1", "m2*cx2", "m2*cz2", "m2 + m3", "Izz3", "m3*cx3", "m3*cy3"],
        "{base}"
    );
    // The values against PHYSICS.md's closed forms (l1 = l3 = 0.8, m = 1 kg per link):
    // M22 = m2 + m3 = 2; M33 = m3 l3²/3 = Izz3; G3 = m3 g l3 c13 / 2 = g mx3 c13;
    // M11 at d2 = 0, q3 = pi/2: m1 l1²/3 + (m2 + m3) l1² + m3 l3²/3 - m3 l3 d2 s3 (d2 = 0)
    // = (Izz1 + Iyy2) + (m2 + m3) l1² + Izz3.
    let beta = base.base_from_standard(&standard_parameters(&robot)).unwrap();
    let (l, g) = (0.8, 9.81);
    let want = [l * l / 3.0, l / 2.0, 0.0, 0.0, 0.0, 2.0, l * l / 3.0, l / 2.0, 0.0];
    for (k, (a, b)) in beta.iter().zip(want).enumerate() {
        assert!((a - b).abs() < 1e-12, "beta{} = {} = {a}, want {b}", k + 1, text[k]);
    }
    let m = rpr_dyn::crba_alloc(&robot, &[0.3, 0.0, std::f64::consts::FRAC_PI_2]).unwrap();
    assert!((m[(1, 1)] - beta[5]).abs() < 1e-12);
    assert!((m[(2, 2)] - beta[6]).abs() < 1e-12);
    assert!((m[(0, 0)] - (beta[0] + beta[5] * l * l + beta[6])).abs() < 1e-12);
    let q = [0.3, 1.2, -0.7];
    let gq = rpr_dyn::gravity_alloc(&robot, &q).unwrap();
    assert!((gq[2] - g * beta[7] * (q[0] + q[2]).cos()).abs() < 1e-12);
    check_base_regressor(&robot, &base, &standard_parameters(&robot), 1);
}

#[test]
fn report_arm_joint_terms() {
    // Viscous and Coulomb friction add one identifiable parameter per joint (6); of the
    // armatures, Ia1 turns with link 1 alone (its column is Izz1's: "Izz1 + Iyy2 + Ia1"),
    // Ia2 and Ia3 act on their own joints only: 9 + 6 + 2 = 17.
    let robot = Robot::report_arm();
    let friction = BaseParameters::of(&robot, RegressorOptions::FRICTION).unwrap();
    assert_eq!(friction.count(), 15, "{friction}");
    let all = BaseParameters::of(&robot, RegressorOptions::ALL).unwrap();
    assert_eq!(all.count(), 17, "{all}");
    assert!(all.descriptions().contains(&"Izz1 + Iyy2 + Ia1".to_string()), "{all}");
    let mut pi = standard_parameters(&robot);
    pi.extend([0.1, 0.2, 0.3, 1.0, 2.0, 3.0, 0.01, 0.02, 0.03]);
    check_base_regressor(&robot, &all, &pi, 2);
}

#[test]
fn puma560_has_the_literature_count() {
    // Khalil's regrouping rules for revolute chains (Gautier & Khalil, 1990; Khalil &
    // Dombre, "Modeling, Identification and Control of Robots", §12): YYj, MZj and Mj of
    // every link regroup into link j-1 (7 per link, 42), and link 1, turning about the
    // fixed axis parallel to gravity, keeps only ZZ1R (-6): 36 base parameters for the
    // Puma 560 without friction or motor inertias. Friction adds 12. Of the armatures,
    // Ia1 turns with ZZ1R; Ia2's column is ZZ2's (joint 2 is perpendicular to joint 1, so
    // link 2's inertia about its own axis acts on joint 2 alone, as Ia2 qdd2): they
    // regroup too, and Ia3..Ia6 are identifiable: 36 + 12 + 4 = 52.
    let robot = puma();
    let base = BaseParameters::of(&robot, RegressorOptions::RIGID).unwrap();
    assert_eq!(base.count(), 36, "{base}");
    assert_eq!(base.pivoted_rank(), 36);
    // Standard DH: joint 1 turns about z0, which is ±y of frame 1 (alpha1 = pi/2), so
    // link 1's one parameter is its inertia about y1, with the inertias of the links
    // after it folded in.
    assert!(base.descriptions()[0].starts_with("Iyy1 - 0.18645124 m2 + Iyy2"), "{base}");
    // Link 2's frame is a2 = 0.4318 m along x2 from joint 2 (standard DH): the first
    // moment about the joint axis is mx2 + a2 (m2 + ...), and the inertia about the axis,
    // Izz2 + 2 a2 mx2 + a2² m2, is 2 a2 times that plus Izz2 - a2² m2.
    let text = base.descriptions();
    assert!(text.iter().any(|t| t.starts_with("Izz2 - 0.18645124 m2 - 0.18645124 m3")), "{base}");
    assert!(text.iter().any(|t| t.starts_with("m2*cx2 + 0.4318 m2")), "{base}");
    check_base_regressor(&robot, &base, &standard_parameters(&robot), 3);
    let all = BaseParameters::of(&robot, RegressorOptions::ALL).unwrap();
    assert_eq!(all.count(), 52, "{all}");
    let text = all.descriptions();
    assert!(text.iter().any(|t| t.starts_with("Izz2 - ") && t.ends_with(" + Ia2")), "{all}");
    for j in 3..=6 {
        assert!(text.contains(&format!("Ia{j}")), "{all}");
    }
}

#[test]
fn a_combination_prints_its_geometry() {
    // A 2R planar arm with gravity in the plane (modified DH, a1 = 0.3 m): link 2's
    // mass acts on link 1 as a point mass at (0.3, 0, 0): m2 folds into link 1's first
    // moment with 0.3 and into its inertia with 0.09.
    let robot = Robot::from_toml_str(
        "gravity = [0.0, -9.81, 0.0]\n\
         [[joint]]\nkind = \"revolute\"\n[joint.link]\nmass = 2.0\ncom = [0.1, 0.0, 0.0]\n\
         inertia = { ixx = 0.01, iyy = 0.02, izz = 0.03 }\n\
         [[joint]]\nkind = \"revolute\"\na = 0.3\n[joint.link]\nmass = 1.5\ncom = [0.2, 0.05, 0.0]\n\
         inertia = { ixx = 0.01, iyy = 0.02, izz = 0.04 }\n",
    )
    .unwrap();
    let base = BaseParameters::of(&robot, RegressorOptions::RIGID).unwrap();
    assert_eq!(
        base.descriptions(),
        ["Izz1 + 0.09 m2", "m1*cx1 + 0.3 m2", "m1*cy1", "Izz2", "m2*cx2", "m2*cy2"],
        "{base}"
    );
    check_base_regressor(&robot, &base, &standard_parameters(&robot), 4);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn base_regressor_reproduces_the_torque(robot in rpr_dh::strategy::any_robots(1..=6), seed in any::<u64>()) {
        let base = BaseParameters::of(&robot, RegressorOptions::RIGID).unwrap();
        prop_assert_eq!(base.count(), base.pivoted_rank(), "{}", base);
        prop_assert!(base.count() <= 10 * robot.dof());
        let pi = standard_parameters(&robot);
        check_base_regressor(&robot, &base, &pi, seed);
        // And tau itself.
        let n = robot.dof();
        let (q, qd, qdd) = (vec![0.2; n], vec![-0.3; n], vec![0.5; n]);
        let y = regressor_alloc(&robot, RegressorOptions::RIGID, &q, &qd, &qdd).unwrap();
        let beta = base.base_from_standard(&pi).unwrap();
        let tau = rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
        for j in 0..n {
            let t: f64 = base.independent().iter().zip(&beta).map(|(&c, b)| y[(j, c)] * b).sum();
            prop_assert!((t - tau[j]).abs() <= 1e-9 * (1.0 + tau[j].abs()), "{} vs {}", t, tau[j]);
        }
    }
}

#[test]
fn degenerate_inputs() {
    use faer::Mat;
    // Wrong column count: an error, not a panic.
    let e = BaseParameters::from_stacked(Mat::<f64>::zeros(10, 5).as_ref(), 1, RegressorOptions::RIGID);
    assert!(e.unwrap_err().to_string().contains("stacked regressor columns"));
    // Nothing acts: no base parameters, every standard one unidentifiable.
    let none =
        BaseParameters::from_stacked(Mat::<f64>::zeros(20, 10).as_ref(), 1, RegressorOptions::RIGID).unwrap();
    assert_eq!((none.count(), none.unidentifiable().len()), (0, 10));
    // Too few states for the columns.
    let robot = Robot::report_arm();
    assert!(BaseParameters::from_random_states(&robot, RegressorOptions::RIGID, 9, 1).is_err());
    // A massless single revolute joint about gravity: nothing but Izz1... which is 0 here,
    // yet identifiable (the regressor does not depend on the values).
    let one = Robot::from_toml_str("[[joint]]\nkind = \"revolute\"\n").unwrap();
    let base = BaseParameters::of(&one, RegressorOptions::RIGID).unwrap();
    assert_eq!(base.descriptions(), ["Izz1"]);
    assert_eq!(base.unidentifiable().len(), 9);
}
