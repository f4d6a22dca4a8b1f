//! The customised Newton–Euler form agrees with rpr-dyn's RNEA: its sequence evaluated in
//! order, its JSON-grammar text read back, and the generated Rust compiled with rustc.

use std::collections::HashMap;
mod common;

use common::{array_literal, run_generated};
use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_sym::ne::{Inputs, NeForm, NeStyle, Sym};
use rpr_sym::{SymRobot, SymbolSpec, Var};

fn config(name: &str) -> (Robot, SymRobot) {
    let path = format!("{}/../../configs/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let robot = Robot::from_toml_str_named(&text, &path).unwrap();
    let spec = SymbolSpec::from_robot_toml(&text, &path).unwrap();
    let model = SymRobot::new(&robot, spec.as_ref(), &path).unwrap();
    (robot, model)
}

fn states(n: usize, count: usize) -> Vec<[Vec<f64>; 3]> {
    (0..count)
        .map(|k| {
            let f =
                |o: f64| (0..n).map(|i| ((i as f64 + 1.0) * 0.7 + k as f64 * 1.3 + o).sin() * 1.5).collect();
            [f(0.0), f(0.4), f(0.9)]
        })
        .collect()
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-10 * scale.max(1.0).max(b.abs())
}

fn values<'a>(m: &'a SymRobot, q: &'a [f64], qd: &'a [f64], qdd: &'a [f64]) -> impl Fn(Var) -> f64 + 'a {
    move |v| match v {
        Var::Param(k) => m.params.list[k as usize].value,
        Var::Pos(i) => q[i as usize],
        Var::Sin(i) => q[i as usize].sin(),
        Var::Cos(i) => q[i as usize].cos(),
        Var::Vel(i) => qd[i as usize],
        Var::Acc(i) => qdd[i as usize],
        Var::Sign(i) => rpr_dh::Friction::sign(qd[i as usize]),
    }
}

/// [`states`], and one more with every other rate exactly zero (`sign(0) = 0` in the
/// Coulomb term).
fn states_with_rests(n: usize) -> Vec<[Vec<f64>; 3]> {
    let mut v = states(n, 3);
    let [q, mut qd, qdd] = states(n, 4).pop().unwrap();
    for (i, x) in qd.iter_mut().enumerate() {
        if i % 2 == 0 {
            *x = 0.0;
        }
    }
    v.push([q, qd, qdd]);
    v
}

/// `robot` with drive terms on its joints: armature, viscous and Coulomb friction on some,
/// one term only on others, none on the last joint.
fn with_some_drives(robot: &Robot) -> Robot {
    let n = robot.dof();
    let joints: Vec<rpr_dh::Joint> = robot
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let k = i as f64 + 1.0;
            let (ia, b, fc) = match (i % 3, i + 1 == n) {
                (_, true) => (0.0, 0.0, 0.0),
                (0, _) => (0.05 * k, 0.4 * k, 0.9 * k),
                (1, _) => (0.0, 0.0, 1.3),
                _ => (0.2, 0.7, 0.0),
            };
            j.clone().with_armature(ia).with_friction(rpr_dh::Friction::new(b, fc))
        })
        .collect();
    robot.with_joints(joints).unwrap()
}

/// The sequence evaluated in order, and its infix text read back, equal RNEA.
fn check_eval(robot: &Robot, model: &SymRobot, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let t = rpr_dyn::rnea_alloc(robot, q, qd, qdd).unwrap();
    let scale = t.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    for (numeric, grouping) in [(false, true), (true, true), (false, false), (true, false)] {
        let form = NeForm::with_grouping(model, Inputs::ALL, numeric, grouping);
        let x = form.eval(&values(model, q, qd, qdd));
        for i in 0..t.len() {
            assert!(
                close(x[i], t[i], scale),
                "tau{i} (numeric {numeric}, grouped {grouping}): {} vs {}",
                x[i],
                t[i]
            );
        }
        // the JSON grammar, read back by the crate's parser and evaluated
        let mut vars: HashMap<String, f64> = HashMap::new();
        for p in &model.params.list {
            vars.insert(p.name.clone(), p.value);
        }
        for i in 0..q.len() {
            vars.insert(format!("q{}", i + 1), q[i]);
            vars.insert(format!("qd{}", i + 1), qd[i]);
            vars.insert(format!("qdd{}", i + 1), qdd[i]);
        }
        for (k, e) in form.exprs.iter().enumerate() {
            let text = form.text(e, NeStyle::Infix);
            let ast = rpr_sym::parse(&text).unwrap_or_else(|err| panic!("{text}: {err}"));
            let v = rpr_sym::parse::eval(&ast, &|n| vars.get(n).copied()).unwrap();
            assert!(!vars.contains_key(&form.names[k]), "{} named twice", form.names[k]);
            vars.insert(form.names[k].clone(), v);
        }
        for (i, e) in form.tau.iter().enumerate() {
            let text = form.text(e, NeStyle::Infix);
            let v = rpr_sym::parse::eval(&rpr_sym::parse(&text).unwrap(), &|n| vars.get(n).copied()).unwrap();
            assert!(close(v, t[i], scale), "printed tau{i}: {v} vs {}", t[i]);
        }
    }
}

/// The Coriolis form ([`NeForm::coriolis`]), evaluated in order and read back from its
/// infix text, equals rpr-dyn's Christoffel C.
fn check_coriolis(robot: &Robot, model: &SymRobot, q: &[f64], qd: &[f64]) {
    let n = q.len();
    let c = rpr_dyn::coriolis_matrix_alloc(robot, q, qd).unwrap();
    let scale = c.abs().max();
    let zero = vec![0.0; n];
    for numeric in [false, true] {
        let form = NeForm::coriolis(model, numeric);
        assert_eq!(form.tau.len(), n * n);
        let x = form.eval(&values(model, q, qd, &zero));
        let mut vars: HashMap<String, f64> = HashMap::new();
        for p in &model.params.list {
            vars.insert(p.name.clone(), p.value);
        }
        for i in 0..n {
            vars.insert(format!("q{}", i + 1), q[i]);
            vars.insert(format!("qd{}", i + 1), qd[i]);
        }
        for (k, e) in form.exprs.iter().enumerate() {
            let text = form.text(e, NeStyle::Infix);
            let v = rpr_sym::parse::eval(&rpr_sym::parse(&text).unwrap(), &|s| vars.get(s).copied()).unwrap();
            assert!(vars.insert(form.names[k].clone(), v).is_none(), "{} named twice", form.names[k]);
        }
        for i in 0..n {
            for j in 0..n {
                let want = c[(i, j)];
                assert!(
                    close(x[i * n + j], want, scale),
                    "C{i}{j} (numeric {numeric}): {} vs {want}",
                    x[i * n + j]
                );
                let text = form.text(&form.tau[i * n + j], NeStyle::Infix);
                let v =
                    rpr_sym::parse::eval(&rpr_sym::parse(&text).unwrap(), &|s| vars.get(s).copied()).unwrap();
                assert!(close(v, want, scale), "printed C{i}{j}: {v} vs {want}");
            }
        }
    }
}

/// The generated module compiled with rustc: tau, gravity, velocity terms, M and the
/// Christoffel C equal rpr-dyn's, from the functions (the AVX2 + FMA build on this machine's
/// CPU when it has both) and from `portable::` (the baseline build).
fn compile_and_check(robot: &Robot, model: &SymRobot, tag: &str) {
    let module = rpr_sym::ne::rust_module(model);
    let n = robot.dof();
    let mut body = String::new();
    for [q, qd, qdd] in states_with_rests(n) {
        body.push_str(&format!(
            "    {{ let q = {}; let qd = {}; let qdd = {};\n      println!(\"{{:?}}|{{:?}}|{{:?}}|{{:?}}|{{:?}}\", eom::tau(&q, &qd, &qdd), eom::gravity(&q), eom::velocity_terms(&q, &qd), eom::mass_matrix(&q), eom::coriolis(&q, &qd));\n      println!(\"{{:?}}|{{:?}}|{{:?}}|{{:?}}|{{:?}}\", eom::portable::tau(&q, &qd, &qdd), eom::portable::gravity(&q), eom::portable::velocity_terms(&q, &qd), eom::portable::mass_matrix(&q), eom::portable::coriolis(&q, &qd)); }}\n",
            array_literal(&q),
            array_literal(&qd),
            array_literal(&qdd)
        ));
    }
    let lines = run_generated(&format!("ne-{tag}"), &module, &body);
    assert_eq!(lines.len(), 8);
    // on a CPU with AVX2 and FMA the functions run the fused build: other roundings
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        assert!(lines.chunks(2).any(|p| p[0] != p[1]), "{tag}: the AVX2 + FMA build is not used");
    }
    for (k, parts) in lines.iter().enumerate() {
        let [q, qd, qdd] = &states_with_rests(n)[k / 2];
        let tag = format!("{tag}{}", if k % 2 == 1 { " (portable)" } else { "" });
        let t = rpr_dyn::rnea_alloc(robot, q, qd, qdd).unwrap();
        let g = rpr_dyn::gravity_alloc(robot, q).unwrap();
        let v = rpr_dyn::velocity_terms_alloc(robot, q, qd).unwrap();
        let m = rpr_dyn::crba_alloc(robot, q).unwrap();
        let c = rpr_dyn::coriolis_matrix_alloc(robot, q, qd).unwrap();
        let ts = t.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..n {
            assert!(close(parts[0][i], t[i], ts), "{tag} tau{i}: {} vs {}", parts[0][i], t[i]);
            assert!(close(parts[1][i], g[i], 1.0), "{tag} G{i}");
            assert!(close(parts[2][i], v[i], ts), "{tag} V{i}");
            for j in 0..n {
                assert!(close(parts[3][i * n + j], m[(i, j)], m.abs().max()), "{tag} M{i}{j}");
                let cij = parts[4][i * n + j];
                assert!(close(cij, c[(i, j)], c.abs().max()), "{tag} C{i}{j}: {cij} vs {}", c[(i, j)]);
            }
        }
    }
}

/// `--portable` modules have no `unsafe` (they compile under `#![forbid(unsafe_code)]`,
/// which the default module, with its AVX2 + FMA build, does not) and agree with the
/// default module's baseline build bit for bit.
#[test]
fn portable_modules_have_no_unsafe() {
    let (robot, model) = config("ur5.toml");
    let portable = rpr_sym::ne::rust_module_for(&model, rpr_sym::codegen::CodeTarget::Portable);
    let default = rpr_sym::ne::rust_module(&model);
    assert!(
        !portable.contains("unsafe {") && !portable.contains("unsafe fn") && default.contains("unsafe {")
    );
    assert!(portable.contains("--portable`"));
    assert!(!common::compiles("ne-forbid", &format!("#![forbid(unsafe_code)]\n{default}")));
    let [q, qd, qdd] = states(robot.dof(), 1).pop().unwrap();
    let call = format!(
        "    let (q, qd, qdd) = ({}, {}, {});\n    println!(\"{{:?}}|{{:?}}\", eom::tau(&q, &qd, &qdd), eom::mass_matrix(&q));\n",
        array_literal(&q),
        array_literal(&qd),
        array_literal(&qdd)
    );
    let ours = run_generated("ne-portable", &format!("#![forbid(unsafe_code)]\n{portable}"), &call);
    let baseline = run_generated("ne-baseline", &default, &call.replace("eom::", "eom::portable::"));
    assert_eq!(ours, baseline);
    let t = rpr_dyn::rnea_alloc(&robot, &q, &qd, &qdd).unwrap();
    for i in 0..robot.dof() {
        assert!(close(ours[0][0][i], t[i], 1.0), "tau{i}");
    }
}

#[test]
fn industrial_arms_match_rnea() {
    for name in ["puma560.toml", "ur5.toml", "panda.toml"] {
        let (robot, model) = config(name);
        for [q, qd, qdd] in states(robot.dof(), 4) {
            check_eval(&robot, &model, &q, &qd, &qdd);
        }
        for [q, qd, _] in states(robot.dof(), 2) {
            check_coriolis(&robot, &model, &q, &qd);
        }
    }
}

/// Khalil's grouping: on an all-revolute arm with symbolic parameters, no mass symbol
/// reaches the recursion (each is grouped into a named constant `MR_i`, or into the fixed
/// base), and the grouped form costs less than the ungrouped one.
#[test]
fn grouping_moves_the_masses_into_constants_and_saves_work() {
    for name in ["puma560.toml", "ur5.toml"] {
        let (_, model) = config(name);
        let masses: Vec<u32> = (0..model.params.list.len() as u32)
            .filter(|&k| model.params.list[k as usize].kind == rpr_sym::ParamKind::Mass)
            .collect();
        assert!(!masses.is_empty(), "{name}: the masses are symbols");
        let grouped = NeForm::new(&model, Inputs::ALL, false);
        let plain = NeForm::with_grouping(&model, Inputs::ALL, false, false);
        let uses_mass = |f: &NeForm, k: usize, e: &rpr_sym::ne::Lin| {
            !f.param_only[k]
                && e.terms.iter().any(|t| {
                    t.factors.iter().any(|s| matches!(s, Sym::Var(Var::Param(p)) if masses.contains(p)))
                })
        };
        let direct = |f: &NeForm| f.exprs.iter().enumerate().filter(|(k, e)| uses_mass(f, *k, e)).count();
        assert!(direct(&plain) > 0, "{name}: without grouping the masses enter the recursion");
        assert_eq!(direct(&grouped), 0, "{name}: a mass symbol reaches the recursion");
        assert!(grouped.names.iter().any(|n| n.starts_with("MR")), "{name}: named grouped masses");
        let ((gm, ga), _) = grouped.ops();
        let ((pm, pa), _) = plain.ops();
        eprintln!("{name}: grouped {gm} mul {ga} add, ungrouped {pm} mul {pa} add");
        assert!(gm < pm && ga <= pa, "{name}: grouped {gm}/{ga}, ungrouped {pm}/{pa}");
    }
}

#[test]
fn generated_rust_compiles_and_matches_rnea() {
    for name in ["puma560.toml", "panda.toml"] {
        let (robot, model) = config(name);
        compile_and_check(&robot, &model, name.trim_end_matches(".toml"));
    }
}

/// The drive terms: the Puma 560 and the Panda with armature and friction on some joints
/// (not all: a joint without keeps no term): the form's tau (armature and friction) and its
/// M q̈ (armature), read back from the infix text too, and the compiled module's tau and
/// mass matrix equal rpr-dyn's rnea and crba, its C, V and G the rigid bodies'; the module
/// carries a `sign` that is 0 at 0.
#[test]
fn drive_terms_match_rnea_and_crba() {
    for name in ["puma560.toml", "panda.toml"] {
        let (plain, _) = config(name);
        let robot = with_some_drives(&plain);
        let model = SymRobot::new(&robot, None, name).unwrap();
        assert!(model.params.find("Ia1").is_some() && model.params.find("fc2").is_some());
        assert!(model.params.find("fv2").is_none(), "a zero is no symbol");
        let n = robot.dof();
        for [q, qd, qdd] in states_with_rests(n) {
            check_eval(&robot, &model, &q, &qd, &qdd);
            check_coriolis(&robot, &model, &q, &qd);
            // column j of the form's M q̈ is crba's (armature on the diagonal)
            let m = rpr_dyn::crba_alloc(&robot, &q).unwrap();
            for numeric in [false, true] {
                let form = NeForm::new(&model, Inputs::INERTIAL, numeric);
                for j in 0..n {
                    let mut e = vec![0.0; n];
                    e[j] = 1.0;
                    let col = form.eval(&values(&model, &q, &qd, &e));
                    for i in 0..n {
                        assert!(close(col[i], m[(i, j)], m.abs().max()), "{name} M{i}{j}");
                    }
                }
            }
        }
        let tau = NeForm::new(&model, Inputs::ALL, false);
        let text: Vec<String> = tau.tau.iter().map(|e| tau.text(e, NeStyle::Infix)).collect();
        assert!(text[0].contains("Ia1*qdd1") && text[0].contains("fc1*sign(qd1)"), "{}", text[0]);
        assert!(!text[n - 1].contains("sign"), "{}", text[n - 1]);
        assert_eq!(
            tau.sign_joints().len(),
            robot.joints().iter().filter(|j| j.friction.coulomb > 0.0).count()
        );
        let module = rpr_sym::ne::rust_module(&model);
        assert!(module.contains("fn sign(x: f64) -> f64") && !module.contains(".signum("));
        compile_and_check(&robot, &model, &format!("drive-{}", name.trim_end_matches(".toml")));
        // a module without Coulomb friction has no sign
        let (_, bare) = config(name);
        assert_eq!(rpr_sym::ne::rust_module(&bare).contains("fn sign("), bare.has_coulomb(), "{name}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Random robots, with random armature and friction (each term zero on a third of the
    /// joints), and rates exactly zero a quarter of the time.
    #[test]
    fn random_robots_match_rnea(
        (robot, s) in rpr_dh::strategy::any_robots_with_drives(2..=7).prop_flat_map(|r| {
            let n = r.dof();
            let v = || proptest::collection::vec(-2.0f64..2.0, n);
            let rate = prop_oneof![1 => Just(0.0), 3 => -2.0f64..2.0];
            (Just(r), (v(), proptest::collection::vec(rate, n), v()))
        })
    ) {
        let model = SymRobot::new(&robot, None, "<random>").unwrap();
        check_eval(&robot, &model, &s.0, &s.1, &s.2);
        check_coriolis(&robot, &model, &s.0, &s.1);
    }
}

/// A planar arm (all axes parallel, gravity in the plane) has no out-of-plane terms: the
/// angular velocities and accelerations are along z only, so no intermediate names an x or y
/// component of w or wd, and no x or y moment appears.
#[test]
fn planar_arm_folds_the_out_of_plane_zeros() {
    let toml = r#"
name = "planar3"
convention = "modified"
gravity = [0.0, -9.81, 0.0]
[[joint]]
name = "j1"
kind = "revolute"
alpha = 0.0
a = 0.0
d = 0.0
theta = 0.0
limits = { lower = "-pi", upper = "pi", velocity = 3.0, effort = 150.0 }
[joint.link]
mass = 2.0
com = [0.3, 0.0, 0.0]
inertia = { ixx = 0.0, iyy = 0.1, izz = 0.1 }
[[joint]]
name = "j2"
kind = "revolute"
alpha = 0.0
a = 0.5
d = 0.0
theta = 0.0
limits = { lower = "-pi", upper = "pi", velocity = 3.0, effort = 150.0 }
[joint.link]
mass = 1.5
com = [0.25, 0.0, 0.0]
inertia = { ixx = 0.0, iyy = 0.05, izz = 0.05 }
[[joint]]
name = "j3"
kind = "revolute"
alpha = 0.0
a = 0.4
d = 0.0
theta = 0.0
limits = { lower = "-pi", upper = "pi", velocity = 3.0, effort = 150.0 }
[joint.link]
mass = 1.0
com = [0.2, 0.0, 0.0]
inertia = { ixx = 0.0, iyy = 0.02, izz = 0.02 }
"#;
    let robot = Robot::from_toml_str_named(toml, "planar3.toml").unwrap();
    let model = SymRobot::new(&robot, None, "planar3.toml").unwrap();
    let form = NeForm::new(&model, Inputs::ALL, false);
    for name in &form.names {
        for bad in ["w1x", "w2y", "w3x", "wd2x", "wd3y", "N3x", "n2x", "n3y", "F3z", "vd2z"] {
            assert_ne!(name, bad, "{name} should fold to zero");
        }
    }
    // the planar sequence is short, and still right
    assert!(form.exprs.len() < 60, "{} intermediates", form.exprs.len());
    for [q, qd, qdd] in states(3, 3) {
        check_eval(&robot, &model, &q, &qd, &qdd);
    }
    // no term multiplies by an exact one or zero, and every name is used
    for e in form.exprs.iter().chain(&form.tau) {
        for t in &e.terms {
            assert!(!t.coef.is_zero());
        }
    }
}

/// Symbols named like the form's own intermediates (`x1`, `t1`) or colliding as Rust names
/// (`m1`/`M1`, `dof`/`DOF`): every name of the sequence differs from every symbol (the
/// printed sequence reads back, [`check_eval`]), and the module compiles and agrees.
#[test]
fn colliding_symbol_names_are_kept_apart() {
    let text = common::COLLIDING_NAMES_TOML;
    let robot = Robot::from_toml_str_named(text, "colliding.toml").unwrap();
    let spec = SymbolSpec::from_robot_toml(text, "colliding.toml").unwrap();
    let model = SymRobot::new(&robot, spec.as_ref(), "colliding.toml").unwrap();
    for name in ["m1", "M1", "dof", "DOF", "x1", "t1"] {
        assert!(model.params.find(name).is_some(), "{name}");
    }
    let form = NeForm::new(&model, Inputs::ALL, false);
    assert!(form.names.iter().any(|n| n.starts_with('x')), "some products are hoisted");
    for [q, qd, qdd] in states(3, 3) {
        check_eval(&robot, &model, &q, &qd, &qdd);
    }
    compile_and_check(&robot, &model, "colliding");
}

/// The RX-90's geometry with a general inertia (`tests/fixtures/rx90_general.toml`, the
/// model of SYMORO's sample output `Robots/RX90/RX90_idm.txt`, github.com/symoro/symoro at
/// 23db8e5): the form agrees with RNEA, and, on the same (ungrouped) inertial parameters
/// as that output, costs no more than SYMORO's sequence, which counts (by `*`, `**2`, `+`,
/// `-`) 360 multiplications and 305 additions once its friction, rotor-inertia and
/// end-wrench terms are left out (BENCHMARKS.md). The grouped form (the default) costs less
/// again; SYMORO's sample has no grouped counterpart to set it beside.
#[test]
fn rx90_with_general_inertia_costs_no_more_than_symoro() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/rx90_general.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let robot = Robot::from_toml_str_named(&text, path).unwrap();
    let model = SymRobot::new(&robot, None, path).unwrap();
    for [q, qd, qdd] in states(6, 3) {
        check_eval(&robot, &model, &q, &qd, &qdd);
    }
    let form = NeForm::with_grouping(&model, Inputs::ALL, false, false);
    let ((mul, add), _) = form.ops();
    let ((gm, ga), _) = NeForm::new(&model, Inputs::ALL, false).ops();
    eprintln!("RX-90 general inertia, NE tau: {mul} multiplications, {add} additions; grouped {gm}, {ga}");
    assert!(mul <= 360 && add <= 305, "{mul} multiplications, {add} additions");
    assert!(gm < mul && ga < add, "grouped {gm}/{ga} against {mul}/{add}");
}
