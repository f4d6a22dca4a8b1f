//! The generated Rust module compiles (rustc from PATH) and agrees with rpr-dyn's RNEA,
//! CRBA, Coriolis matrix and gravity, for the report arm and the Puma 560.

mod common;

use common::{array_literal, compiles, run_generated};
use rpr_dh::Robot;

fn states(n: usize) -> Vec<[Vec<f64>; 3]> {
    // deterministic, varied states; the last with every other rate exactly zero (the
    // Coulomb friction's sign(0) = 0)
    (0..5)
        .map(|k| {
            let f =
                |o: f64| (0..n).map(|i| ((i as f64 + 1.0) * 0.7 + k as f64 * 1.3 + o).sin() * 1.5).collect();
            let mut qd: Vec<f64> = f(0.4);
            if k == 4 {
                qd.iter_mut().step_by(2).for_each(|x| *x = 0.0);
            }
            [f(0.0), qd, f(0.9)]
        })
        .collect()
}

fn compile_and_check(robot: &Robot, text: &str, file: &str, tag: &str) {
    let spec = rpr_sym::SymbolSpec::from_robot_toml(text, file).unwrap();
    let d = rpr_sym::Derivation::new(robot, spec.as_ref(), file).unwrap();
    let module = rpr_sym::codegen::rust_module(&d);
    let n = robot.dof();
    let mut body = String::new();
    for [q, qd, qdd] in states(n) {
        for build in ["eom", "eom::portable"] {
            body.push_str(&format!(
                "    {{ let q = {}; let qd = {}; let qdd = {};\n      let m = {build}::mass_matrix(&q); let c = {build}::coriolis(&q, &qd); let g = {build}::gravity(&q); let t = {build}::tau(&q, &qd, &qdd); let v = {build}::velocity_terms(&q, &qd);\n      println!(\"{{:?}}|{{:?}}|{{:?}}|{{:?}}|{{:?}}\", m, c, g, t, v); }}\n",
                array_literal(&q),
                array_literal(&qd),
                array_literal(&qdd)
            ));
        }
    }
    let lines = run_generated(&format!("codegen-{tag}"), &module, &body);
    assert_eq!(lines.len(), 2 * states(n).len());
    let twice = states(n).into_iter().flat_map(|s| [s.clone(), s]);
    for (parts, [q, qd, qdd]) in lines.iter().zip(twice) {
        let m = rpr_dyn::crba_alloc(robot, &q).unwrap();
        let c = rpr_dyn::coriolis_matrix_alloc(robot, &q, &qd).unwrap();
        let g = rpr_dyn::gravity_alloc(robot, &q).unwrap();
        let t = rpr_dyn::rnea_alloc(robot, &q, &qd, &qdd).unwrap();
        let v = rpr_dyn::velocity_terms_alloc(robot, &q, &qd).unwrap();
        let close = |a: f64, b: f64, s: f64| (a - b).abs() <= 1e-10 * s.max(1.0);
        let ms = m.abs().max();
        for i in 0..n {
            for j in 0..n {
                assert!(close(parts[0][i * n + j], m[(i, j)], ms), "{tag} M{i}{j}");
                assert!(close(parts[1][i * n + j], c[(i, j)], c.abs().max()), "{tag} C{i}{j}");
            }
            let ts = t.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            assert!(close(parts[2][i], g[i], 1.0), "{tag} G{i}: {} vs {}", parts[2][i], g[i]);
            assert!(close(parts[3][i], t[i], ts), "{tag} tau{i}: {} vs {}", parts[3][i], t[i]);
            assert!(close(parts[4][i], v[i], ts), "{tag} V{i}");
        }
    }
}

#[test]
fn report_arm_module_compiles_and_matches_rnea() {
    compile_and_check(&Robot::report_arm(), rpr_dh::REPORT_ARM_TOML, "configs/rpr.toml", "rpr");
}

#[test]
fn puma560_module_compiles_and_matches_rnea() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/puma560.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let robot = Robot::from_toml_str_named(&text, path).unwrap();
    compile_and_check(&robot, &text, path, "puma");
}

/// The report arm with armature and friction (joint 3 with none): the module's M holds the
/// armature (crba), its tau the friction (rnea), C, V, G stay the rigid bodies'; `--stats`
/// counts one `sign` per joint with Coulomb friction.
#[test]
fn report_arm_with_drive_terms_compiles_and_matches_rnea() {
    let robot = Robot::report_arm();
    let mut joints = robot.joints().to_vec();
    joints[0] = joints[0].clone().with_armature(0.3).with_friction(rpr_dh::Friction::new(0.5, 1.5));
    joints[1] = joints[1].clone().with_friction(rpr_dh::Friction::new(0.0, 2.0));
    let robot = robot.with_joints(joints).unwrap();
    compile_and_check(&robot, rpr_dh::REPORT_ARM_TOML, "configs/rpr.toml", "rpr-drive");
    let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
    let d = rpr_sym::Derivation::new(&robot, spec.as_ref(), "rpr.toml").unwrap();
    let module = rpr_sym::codegen::rust_module(&d);
    assert!(module.contains("let om1_1 = ") && module.contains("IA1"), "the armature is in M");
    let counts = rpr_sym::codegen::op_counts(&module);
    let get = |n: &str| counts.iter().find(|(name, _)| name == n).unwrap().1;
    assert_eq!(get("tau").sign, 2);
    assert_eq!(get("velocity_terms").sign, 0);
    let plain = rpr_sym::Derivation::new(&Robot::report_arm(), spec.as_ref(), "rpr.toml").unwrap();
    let bare = rpr_sym::codegen::op_counts(&rpr_sym::codegen::rust_module(&plain));
    let bare_tau = bare.iter().find(|(name, _)| name == "tau").unwrap().1;
    // fv1 qd1 + fc1 sign(qd1) + fc2 sign(qd2) and the armature in M11: three to five more
    // multiplications, four more additions
    assert!(
        get("tau").mul > bare_tau.mul && get("tau").add >= bare_tau.add + 4,
        "{:?} vs {bare_tau:?}",
        get("tau")
    );
}

#[test]
fn operation_counts_of_the_report_arm() {
    let robot = Robot::report_arm();
    let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
    let d = rpr_sym::Derivation::new(&robot, spec.as_ref(), "rpr.toml").unwrap();
    let counts = rpr_sym::codegen::op_counts(&rpr_sym::codegen::rust_module(&d));
    let get = |n: &str| counts.iter().find(|(name, _)| name == n).unwrap().1;
    // trig once per revolute joint used: M needs theta3 only, tau both revolute joints
    assert_eq!(get("mass_matrix").trig, 1);
    assert_eq!(get("tau").trig, 2);
    assert!(get("tau").mul > 20 && get("tau").mul < 200, "{:?}", get("tau"));
    assert!(get("gravity").add >= 4);
}

/// `--portable` modules have no `unsafe`: they compile under `#![forbid(unsafe_code)]`,
/// which the default module, with its AVX2 + FMA build, does not.
#[test]
fn portable_module_has_no_unsafe() {
    let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
    let d = rpr_sym::Derivation::new(&Robot::report_arm(), spec.as_ref(), "rpr.toml").unwrap();
    let portable = rpr_sym::codegen::rust_module_for(&d, rpr_sym::codegen::CodeTarget::Portable);
    let default = rpr_sym::codegen::rust_module(&d);
    assert!(
        !portable.contains("unsafe {") && !portable.contains("unsafe fn") && default.contains("unsafe {")
    );
    assert!(compiles("portable", &format!("#![forbid(unsafe_code)]\n{portable}")));
    assert!(!compiles("forbid", &format!("#![forbid(unsafe_code)]\n{default}")));
    // the same bodies, so the same operation counts
    assert_eq!(rpr_sym::codegen::op_counts(&portable), rpr_sym::codegen::op_counts(&default));
}

/// Symbols that would collide as Rust names (`m1`/`M1`, `dof`/`DOF`) get distinct consts,
/// and the module still compiles and agrees with rpr-dyn.
#[test]
fn colliding_symbol_names_get_distinct_consts() {
    let text = common::COLLIDING_NAMES_TOML;
    let robot = Robot::from_toml_str_named(text, "colliding.toml").unwrap();
    let spec = rpr_sym::SymbolSpec::from_robot_toml(text, "colliding.toml").unwrap();
    let d = rpr_sym::Derivation::new(&robot, spec.as_ref(), "colliding.toml").unwrap();
    let module = rpr_sym::codegen::rust_module(&d);
    let consts: Vec<&str> =
        module.lines().filter_map(|l| l.strip_prefix("pub const ")?.split(':').next()).collect();
    let mut unique = consts.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), consts.len(), "{consts:?}");
    for name in ["M1_", "DOF_", "X1", "T1"] {
        assert!(consts.iter().any(|c| c.starts_with(name)), "{name} in {consts:?}");
    }
    compile_and_check(&robot, text, "colliding.toml", "colliding");
}

/// The `sin_cos` every generated module carries gives the same bits as rpr-dh's (the one
/// rpr-dyn uses), inside its range and beyond it (where both hand over to the standard
/// library): with the baseline build's `mad` (two roundings) `rpr_dh::trig::sin_cos`'s,
/// with the fused build's `rpr_dh::trig::kernel::sin_cos_fused`'s.
#[test]
fn generated_sin_cos_is_rpr_dh_s() {
    let source = rpr_sym::codegen::sin_cos_source();
    let module = format!(
        "pub mod plain {{\n    fn mad(a: f64, b: f64, c: f64) -> f64 {{ a * b + c }}\n    {source}\n    pub fn sc(x: f64) -> (f64, f64) {{ sin_cos(x) }}\n}}\n\
         pub mod fused {{\n    fn mad(a: f64, b: f64, c: f64) -> f64 {{ a.mul_add(b, c) }}\n    {source}\n    pub fn sc(x: f64) -> (f64, f64) {{ sin_cos(x) }}\n}}\n"
    );
    let mut xs: Vec<f64> = (0..400).map(|k| (k as f64 * 0.7371).sin() * 10f64.powi(k % 7 - 1)).collect();
    xs.extend([
        0.0,
        -0.0,
        1e-300,
        std::f64::consts::FRAC_PI_4,
        3.0 * std::f64::consts::FRAC_PI_2,
        524_287.9,
        6e5,
        -1e12,
    ]);
    let body: String = xs
        .iter()
        .map(|x| format!("    println!(\"{{:?}}|{{:?}}\", eom::plain::sc({x:?}), eom::fused::sc({x:?}));\n"))
        .collect();
    let lines = run_generated("sin-cos", &module, &body);
    assert_eq!(lines.len(), xs.len());
    let mut differ = 0;
    for (x, line) in xs.iter().zip(&lines) {
        let (s, c) = rpr_dh::trig::sin_cos(*x);
        assert_eq!((line[0][0].to_bits(), line[0][1].to_bits()), (s.to_bits(), c.to_bits()), "x = {x:e}");
        let (s, c) = rpr_dh::trig::kernel::sin_cos_fused(*x);
        assert_eq!(
            (line[1][0].to_bits(), line[1][1].to_bits()),
            (s.to_bits(), c.to_bits()),
            "fused, x = {x:e}"
        );
        differ += usize::from(line[0] != line[1]);
    }
    // the two builds are different arithmetic (else the fused one is not fused)
    assert!(differ > 0);
}

/// Perfect squares print as a textbook prints them: the Puma 560's M22 holds
/// m2 ((a2 + cx2)² + cy2²), not m2 (a2² + 2 a2 cx2 + cx2² + cy2²), and the squared
/// trig factors of the wrist inertias.
#[test]
fn puma560_prints_perfect_squares() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/puma560.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let robot = Robot::from_toml_str_named(&text, path).unwrap();
    let spec = rpr_sym::SymbolSpec::from_robot_toml(&text, path).unwrap();
    let d = rpr_sym::Derivation::new(&robot, spec.as_ref(), path).unwrap();
    let m22 = d.infix(&d.dynamics.m[1][1]);
    assert!(m22.starts_with("m2*((a2 + cx2)^2 + cy2^2) + "), "{m22}");
    assert!(m22.contains("Ixx6*(cos(q4)*sin(q6) + cos(q5)*cos(q6)*sin(q4))^2"), "{m22}");
    assert!(d.latex(&d.dynamics.m[1][1]).contains(r"\left(a_{2} + c_{x2}\right)^{2}"));
}
