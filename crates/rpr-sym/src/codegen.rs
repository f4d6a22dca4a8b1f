//! A self-contained Rust module (no dependencies) evaluating the derived equations:
//!
//! ```text
//! pub fn mass_matrix(q: &[f64; DOF]) -> [[f64; DOF]; DOF]
//! pub fn coriolis(q: &[f64; DOF], qd: &[f64; DOF]) -> [[f64; DOF]; DOF]
//! pub fn gravity(q: &[f64; DOF]) -> [f64; DOF]
//! pub fn velocity_terms(q: &[f64; DOF], qd: &[f64; DOF]) -> [f64; DOF]       (C qd)
//! pub fn tau(q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]) -> [f64; DOF] (M qdd + C qd + G + F)
//! ```
//!
//! The joints' drive terms as rpr-dyn includes them: the armature `Ia` on M's diagonal (and
//! so in tau), the friction `F = fv qd + fc sign(qd)` in tau only, with a module-local
//! `sign` that is 0 at 0 ([`sign_source`]; `f64::signum(0.0)` is 1). A robot without them
//! gets the module it got before they existed, byte for byte.
//!
//! The parameters are `pub const`s with the file's values (upper-case symbol names). Each
//! function computes `sin_cos` once per revolute joint it needs; cosines and sines of angle
//! sums are built from those by the angle-sum formulas (no further trig calls); every
//! parenthesised subexpression that occurs more than once in a function is computed once
//! into a local.
//!
//! Each function is built twice from one text (`macro_rules! forms`, expanded in `mod plain`
//! and `mod fused`): a baseline build, and on x86-64 an AVX2 + FMA build that the public
//! functions run when the CPU has both ([`CodeTarget::Dispatch`], the default;
//! [`CodeTarget::Portable`] has the baseline build only and no `unsafe`). `portable::` holds
//! the baseline build of each function.
//!
//! ```
//! let robot = rpr_dh::Robot::report_arm();
//! let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
//! let d = rpr_sym::Derivation::new(&robot, spec.as_ref(), "rpr.toml").unwrap();
//! use rpr_sym::codegen::{CodeTarget, rust_module, rust_module_for};
//! assert!(rust_module(&d).contains("#[target_feature(enable = \"avx2,fma\")]"));
//! assert!(!rust_module_for(&d, CodeTarget::Portable).contains("unsafe {"));
//! ```

use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;

use crate::Derivation;
use crate::print::{Angle, Atom, Expr, Printer, Style, rust_trig_name};

/// The angles whose cosine (`true`) or sine (`false`) an expression uses.
fn trig_used(e: &Expr, out: &mut BTreeSet<(bool, Angle)>) {
    match e {
        Expr::Prod(_, m, f) => {
            for (a, _) in m {
                match a {
                    Atom::Cos(ang) => {
                        out.insert((true, ang.clone()));
                    }
                    Atom::Sin(ang) => {
                        out.insert((false, ang.clone()));
                    }
                    _ => {}
                }
            }
            for x in f {
                trig_used(x, out);
            }
        }
        Expr::Sum(items) => items.iter().for_each(|x| trig_used(x, out)),
    }
}

/// Lines defining the trig locals for `needed`, in dependency order.
fn trig_lines(needed: &BTreeSet<(bool, Angle)>) -> Vec<String> {
    let mut have: BTreeSet<String> = BTreeSet::new();
    let mut lines = Vec::new();
    fn single(j: u32, have: &mut BTreeSet<String>, lines: &mut Vec<String>) {
        let (s, c) = (format!("s{}", j + 1), format!("c{}", j + 1));
        if have.insert(c.clone()) {
            have.insert(s.clone());
            lines.push(format!("let ({s}, {c}) = sin_cos(q[{j}]);"));
        }
    }
    // Returns the expression text of cos/sin of `ang` (a name, or a negated name).
    fn ensure(cos: bool, ang: &Angle, have: &mut BTreeSet<String>, lines: &mut Vec<String>) -> String {
        if ang.is_empty() {
            return if cos { "1.0".into() } else { "0.0".into() };
        }
        let negated = ang[0].1 < 0;
        let norm: Angle = if negated { ang.iter().map(|(j, k)| (*j, -k)).collect() } else { ang.clone() };
        let name = rust_trig_name(cos, &norm);
        let sign = if !cos && negated { "-" } else { "" };
        if norm.len() == 1 && norm[0].1 == 1 {
            single(norm[0].0, have, lines);
            return format!("{sign}{name}");
        }
        if !have.contains(&name) {
            // norm = u + t with u one unit of the first joint
            let (j, k) = norm[0];
            let mut t = norm.clone();
            if k == 1 {
                t.remove(0);
            } else {
                t[0].1 -= 1;
            }
            single(j, have, lines);
            let (cu, su) = (format!("c{}", j + 1), format!("s{}", j + 1));
            let ct = ensure(true, &t, have, lines);
            let st = ensure(false, &t, have, lines);
            let body = if cos {
                format!("{cu} * {ct} - {su} * {}", wrap(&st))
            } else {
                format!("{su} * {ct} + {cu} * {}", wrap(&st))
            };
            lines.push(format!("let {name} = {body};"));
            have.insert(name.clone());
        }
        format!("{sign}{name}")
    }
    fn wrap(s: &str) -> String {
        if s.starts_with('-') { format!("({s})") } else { s.to_string() }
    }
    for (cos, ang) in needed {
        ensure(*cos, ang, &mut have, &mut lines);
    }
    lines
}

/// The body of one function: trig locals, shared subexpressions, and the outputs as
/// `let NAME = …;` lines.
fn body(p: &Printer<'_>, outputs: &[(String, Expr)]) -> String {
    let mut needed = BTreeSet::new();
    for (_, e) in outputs {
        trig_used(e, &mut needed);
    }
    // count parenthesised sums by their infix text
    let mut count: HashMap<String, usize> = HashMap::new();
    for (_, e) in outputs {
        p.render_with(e, Style::Rust, &mut |f, s| {
            *count.entry(p.render(f, Style::Infix)).or_insert(0) += 1;
            s
        });
    }
    let mut names: HashMap<String, String> = HashMap::new();
    let mut shared: Vec<String> = Vec::new();
    let mut out_lines: Vec<String> = Vec::new();
    for (name, e) in outputs {
        let text = p.render_with(e, Style::Rust, &mut |f, s| {
            let key = p.render(f, Style::Infix);
            if count.get(&key).copied().unwrap_or(0) < 2 {
                return s;
            }
            if let Some(n) = names.get(&key) {
                return n.clone();
            }
            let n = format!("x{}", names.len() + 1);
            shared.push(format!("let {n} = {s};"));
            names.insert(key, n.clone());
            n
        });
        out_lines.push(format!("let {name} = {text};"));
    }
    let mut s = String::new();
    for l in trig_lines(&needed).iter().chain(shared.iter()).chain(out_lines.iter()) {
        let _ = writeln!(s, "    {l}");
    }
    s
}

/// `x` as a Rust float literal.
fn literal(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The Rust module for a derivation, with the AVX2 + FMA build of [`CodeTarget::Dispatch`]
/// (the expanded forms are printed with operators, not `mad`: only their `sin_cos` is fused
/// there).
pub fn rust_module(d: &Derivation) -> String {
    rust_module_for(d, CodeTarget::Dispatch)
}

/// [`rust_module`] for `target`.
pub fn rust_module_for(d: &Derivation, target: CodeTarget) -> String {
    let p = Printer::new(&d.robot, false);
    let n = d.robot.dof();
    let dy = &d.dynamics;
    let mut s = module_header(d, target);
    let mat = |prefix: &str, m: &Vec<Vec<crate::Poly>>, symmetric: bool| -> Vec<(String, Expr)> {
        let mut v = Vec::new();
        for a in 0..n {
            for b in 0..n {
                if symmetric && b < a {
                    continue;
                }
                v.push((format!("{prefix}{}_{}", a + 1, b + 1), p.expr(&m[a][b])));
            }
        }
        v
    };
    let vecs = |prefix: &str, g: &Vec<crate::Poly>| -> Vec<(String, Expr)> {
        (0..n).map(|a| (format!("{prefix}{}", a + 1), p.expr(&g[a]))).collect()
    };
    // output locals start with `o` (trig locals are c…/s…, shared ones x…)
    let m_out = mat("om", &dy.m, true);
    let c_out = mat("oc", &dy.c, false);
    let g_out = vecs("og", &dy.g);
    let v_out = vecs("ov", &dy.v);

    let mut f = String::new();
    let _ = writeln!(f, "#[inline(always)]\npub fn mass_matrix(q: &[f64; DOF]) -> [[f64; DOF]; DOF] {{");
    f.push_str(&body(&p, &m_out));
    let _ = writeln!(f, "    {}\n}}", mat_value("om", n, true));

    let _ = writeln!(
        f,
        "\n#[inline(always)]\npub fn coriolis(q: &[f64; DOF], qd: &[f64; DOF]) -> [[f64; DOF]; DOF] {{"
    );
    f.push_str(&body(&p, &c_out));
    let _ = writeln!(f, "    {}\n}}", mat_value("oc", n, false));

    let _ = writeln!(
        f,
        "\n#[inline(always)]\npub fn velocity_terms(q: &[f64; DOF], qd: &[f64; DOF]) -> [f64; DOF] {{"
    );
    f.push_str(&body(&p, &v_out));
    let _ = writeln!(f, "    {}\n}}", vec_value("ov", n));

    let _ = writeln!(f, "\n#[inline(always)]\npub fn gravity(q: &[f64; DOF]) -> [f64; DOF] {{");
    f.push_str(&body(&p, &g_out));
    let _ = writeln!(f, "    {}\n}}", vec_value("og", n));

    let _ = writeln!(
        f,
        "\n#[inline(always)]\npub fn tau(q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]) -> [f64; DOF] {{"
    );
    let mut all = m_out.clone();
    all.extend(v_out.clone());
    all.extend(g_out.clone());
    // the friction of the joints that have it
    let f_out: Vec<(String, Expr)> =
        (0..n).filter(|&a| !dy.f[a].is_zero()).map(|a| (format!("of{}", a + 1), p.expr(&dy.f[a]))).collect();
    all.extend(f_out.clone());
    f.push_str(&body(&p, &all));
    for a in 0..n {
        let mut terms: Vec<String> = (0..n)
            .map(|b| {
                let (x, y) = if b < a { (b, a) } else { (a, b) };
                format!("om{}_{} * qdd[{b}]", x + 1, y + 1)
            })
            .collect();
        terms.push(format!("ov{}", a + 1));
        terms.push(format!("og{}", a + 1));
        if !dy.f[a].is_zero() {
            terms.push(format!("of{}", a + 1));
        }
        let _ = writeln!(f, "    let ot{} = {};", a + 1, terms.join(" + "));
    }
    let _ = writeln!(f, "    {}\n}}", vec_value("ot", n));
    f.push_str(&sin_cos_source());
    if d.robot.has_coulomb() {
        f.push_str(sign_source());
    }
    let q = "q: &[f64; DOF]";
    let qqd = "q: &[f64; DOF], qd: &[f64; DOF]";
    let entries = [
        Entry {
            doc: "/// The mass matrix M(q) (symmetric).",
            name: "mass_matrix",
            params: q,
            args: "q",
            ret: "[[f64; DOF]; DOF]",
        },
        Entry {
            doc: "/// The Coriolis matrix C(q, qd) of the Christoffel symbols (Mdot − 2C skew-symmetric).",
            name: "coriolis",
            params: qqd,
            args: "q, qd",
            ret: "[[f64; DOF]; DOF]",
        },
        Entry {
            doc: "/// The velocity terms V(q, qd) = C(q, qd) qd.",
            name: "velocity_terms",
            params: qqd,
            args: "q, qd",
            ret: "[f64; DOF]",
        },
        Entry {
            doc: "/// The gravity torques G(q).",
            name: "gravity",
            params: q,
            args: "q",
            ret: "[f64; DOF]",
        },
        Entry {
            doc: "/// The joint torques (N m) and forces (N): tau = M qdd + V + G.",
            name: "tau",
            params: "q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]",
            args: "q, qd, qdd",
            ret: "[f64; DOF]",
        },
    ];
    s.push_str(&assemble(&f, &entries, target));
    s
}

/// How a generated module's functions are compiled.
///
/// The module is scalar code, so by default the compiler may use only the target's baseline:
/// on x86-64, SSE2's two-operand instructions (a register copy before most operations) and
/// no fused multiply–add, while rpr-dyn's numeric algorithms run an AVX2 + FMA build chosen
/// at run time (through `pulp`). The module has no dependencies, so it carries that choice
/// itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CodeTarget {
    /// On x86-64, each public function runs an AVX2 + FMA build of itself when the CPU has
    /// both (the standard library's `is_x86_feature_detected!`, cached after the first
    /// call; constant when the crate is compiled with them enabled): three-operand VEX
    /// instructions, and each `a·b + c` of the Newton–Euler form one fused multiply–add
    /// (one rounding, so the results differ from the baseline build's, `portable::`, in the
    /// last bits). The module's only `unsafe`, the call of a `#[target_feature]` function
    /// after that check, is in its private `avx` module, under `#![allow(unsafe_code)]`.
    /// Other targets, and x86-64 CPUs without AVX2 or FMA, run the baseline build.
    #[default]
    Dispatch,
    /// The baseline build only, no `unsafe` (for a crate under `#![forbid(unsafe_code)]`).
    Portable,
}

impl CodeTarget {
    /// The `rpr derive` flag that selects it (`""` for the default).
    pub fn flag(self) -> &'static str {
        match self {
            CodeTarget::Dispatch => "",
            CodeTarget::Portable => " --portable",
        }
    }

    /// The module doc lines that say how the module is built.
    pub fn doc(self) -> &'static str {
        match self {
            CodeTarget::Dispatch => {
                "//! On x86-64 CPUs with AVX2 and FMA each function runs a build of itself with both enabled,\n\
                 //! where `mad(a, b, c)` = a*b + c is one fused multiply-add (one rounding; `portable::` holds\n\
                 //! the baseline build, two roundings). Its one `unsafe`, the call after the CPU check, is in\n\
                 //! `mod avx` (`rpr derive --portable`: none).\n"
            }
            CodeTarget::Portable => "//! The baseline target's build only (no `unsafe`).\n",
        }
    }
}

/// The target features of the accelerated build (see [`CodeTarget::Dispatch`]).
pub const AVX_FEATURES: &str = "avx2,fma";

/// A public function of a generated module: the `pub fn` of the same name in `forms`
/// (see `assemble`).
pub(crate) struct Entry<'a> {
    /// Its doc lines, each starting `///`.
    pub doc: &'a str,
    /// Its name.
    pub name: &'a str,
    /// Its parameter list.
    pub params: &'a str,
    /// The same parameters as call arguments.
    pub args: &'a str,
    /// Its return type.
    pub ret: &'a str,
}

/// A generated module after its header: `macro_rules! forms` holding `forms` (the functions'
/// bodies, `#[inline(always)] pub fn`, and the `sin_cos`, `sign` they call, with `a·b + c`
/// written `mad(a, b, c)` where it may be fused), the module `plain` (`mad` in two
/// roundings) and, for [`CodeTarget::Dispatch`] on x86-64, `fused` (`mad` one fused
/// multiply–add) each expanding `forms!()` once, then the public functions over them
/// ([`Entry`]): for `Dispatch`, the AVX2 + FMA build of `fused` when the CPU has both, else
/// `plain`'s, and `portable::` always `plain`'s.
pub(crate) fn assemble(forms: &str, entries: &[Entry<'_>], target: CodeTarget) -> String {
    let dispatch = target == CodeTarget::Dispatch;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n/// The functions' bodies, expanded once per build: `mad(a, b, c)` is the build's a*b + c."
    );
    let _ = writeln!(s, "macro_rules! forms {{\n    () => {{");
    for line in forms.lines() {
        if line.is_empty() {
            s.push('\n');
        } else {
            let _ = writeln!(s, "        {line}");
        }
    }
    let _ = writeln!(s, "    }};\n}}");
    let build = |s: &mut String, name: &str, doc: &str, cfg: &str, body: &str| {
        let _ = writeln!(
            s,
            "\n/// {doc}\n{cfg}mod {name} {{\n    use super::*;\n\n    \
             /// a*b + c.\n    #[inline(always)]\n    fn mad(a: f64, b: f64, c: f64) -> f64 {{\n        {body}\n    }}\n\n    \
             forms!();\n}}"
        );
    };
    build(&mut s, "plain", "The baseline build: a*b + c in two roundings.", "", "a * b + c");
    if dispatch {
        build(
            &mut s,
            "fused",
            "The build `avx` compiles with AVX2 + FMA: a*b + c in one rounding (one instruction there).",
            "#[cfg(target_arch = \"x86_64\")]\n",
            "a.mul_add(b, c)",
        );
    }
    for e in entries {
        let _ = writeln!(s, "\n{}\npub fn {}({}) -> {} {{", e.doc, e.name, e.params, e.ret);
        if dispatch {
            let _ = writeln!(
                s,
                "    #[cfg(target_arch = \"x86_64\")]\n    if let Some(out) = avx::{}({}) {{\n        return out;\n    }}",
                e.name, e.args
            );
        }
        let _ = writeln!(s, "    plain::{}({})\n}}", e.name, e.args);
    }
    if !dispatch {
        return s;
    }
    let _ = writeln!(
        s,
        "\n/// Each function's baseline build, which the functions above run on CPUs without AVX2 and FMA\n\
         /// (and off x86-64): a*b + c in two roundings, so the results differ from the fused build's in\n\
         /// the last bits.\n\
         pub mod portable {{\n    use super::*;"
    );
    for e in entries {
        let _ = writeln!(
            s,
            "\n    /// [`super::{0}`], the baseline build.\n    pub fn {0}({1}) -> {2} {{\n        plain::{0}({3})\n    }}",
            e.name, e.params, e.ret, e.args
        );
    }
    let _ = writeln!(s, "}}");
    let _ = writeln!(
        s,
        "\n/// The AVX2 + FMA build of each function (x86-64), which the public functions run when the CPU\n\
         /// has both.\n\
         #[cfg(target_arch = \"x86_64\")]\n\
         mod avx {{\n    #![allow(unsafe_code)]\n    use super::*;"
    );
    let detected: Vec<String> =
        AVX_FEATURES.split(',').map(|f| format!("std::arch::is_x86_feature_detected!(\"{f}\")")).collect();
    let detected = detected.join(" && ");
    for e in entries {
        let _ = writeln!(
            s,
            "\n    /// `Some(fused::{0}(..))` compiled with AVX2 + FMA when the CPU has both, else `None`.\n    \
             #[inline(always)]\n    pub fn {0}({1}) -> Option<{2}> {{\n        \
             #[target_feature(enable = \"{AVX_FEATURES}\")]\n        \
             unsafe fn build({1}) -> {2} {{\n            fused::{0}({3})\n        }}\n        \
             if {detected} {{\n            \
             // SAFETY: `build` needs the CPU to have its target features, checked just above.\n            \
             Some(unsafe {{ build({3}) }})\n        }} else {{\n            None\n        }}\n    }}",
            e.name, e.params, e.ret, e.args
        );
    }
    let _ = writeln!(s, "}}");
    s
}

/// The `sign` of a generated module whose tau has Coulomb friction: `sign(0) = 0`, as
/// `rpr_dh::Friction::sign` (and NaN for NaN), not `f64::signum` (which is 1 at +0).
pub fn sign_source() -> &'static str {
    "
/// sign(x): 1, -1, or 0 at 0 (the Coulomb friction's convention; f64::signum(0.0) is 1).
#[inline(always)]
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}
"
}

/// The module's doc lines, lint allowances, `DOF` and the parameter `const`s.
fn module_header(d: &Derivation, target: CodeTarget) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "//! The equations of motion of {:?}, generated by `rpr derive --format rust{}`.",
        d.robot.name,
        target.flag()
    );
    let _ = writeln!(s, "//!");
    let _ = writeln!(
        s,
        "//! tau = M(q) qdd + C(q, qd) qd + G(q); joint variables in rad (revolute) and m (prismatic)."
    );
    let drive = d.robot.drive_terms();
    if drive.any() {
        let _ = writeln!(s, "//! Drive terms (the joints' {}), as rpr_dyn includes them:", drive.names());
        for c in drive.clauses() {
            let _ = writeln!(s, "//! - {c}.");
        }
    }
    let _ = writeln!(s, "//! Self-contained: no dependencies. Regenerate rather than edit.");
    s.push_str(target.doc());
    // dead_code: not every parameter enters the equations (a Puma 560's base height d1 does
    // not), and a binary that includes the module as `mod eom;` would warn on its const.
    let _ = writeln!(
        s,
        "#![allow(clippy::all, clippy::pedantic, unused_variables, unused_parens, non_snake_case, dead_code)]"
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "/// The number of joints.");
    let _ = writeln!(s, "pub const DOF: usize = {};", d.robot.dof());
    for (k, prm) in d.robot.params.list.iter().enumerate() {
        let _ = writeln!(s, "/// `{}`, from the robot file ({}).", prm.name, prm.from);
        let _ = writeln!(s, "pub const {}: f64 = {};", d.robot.params.rust_name(k), literal(prm.value));
    }
    s
}

/// `[[om1_1, om1_2, ...], ...]`: the matrix of the locals `{prefix}a_b` (the upper triangle's
/// when `symmetric`).
fn mat_value(prefix: &str, n: usize, symmetric: bool) -> String {
    let rows: Vec<String> = (0..n)
        .map(|a| {
            let cols: Vec<String> = (0..n)
                .map(|b| {
                    let (x, y) = if symmetric && b < a { (b, a) } else { (a, b) };
                    format!("{prefix}{}_{}", x + 1, y + 1)
                })
                .collect();
            format!("[{}]", cols.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

/// `[og1, og2, ...]`.
fn vec_value(prefix: &str, n: usize) -> String {
    let cols: Vec<String> = (0..n).map(|a| format!("{prefix}{}", a + 1)).collect();
    format!("[{}]", cols.join(", "))
}

/// The `sin_cos` every generated module carries: the method of [`rpr_dh::trig::sin_cos`]
/// (the one rpr-dyn's RNEA and closed forms use) written out, so that the module needs no
/// crate: `k = round(x·2/π)`, `r = x − k·π/2` in two parts, near-minimax polynomials of
/// degree 13 (sin) and 14 (cos) in `r`, the quadrant chosen with bit masks (no branch).
/// Within 4e-16 of the standard library's for |x| ≤ 2^19; beyond (and for NaN, ±inf) it
/// calls the standard library's. Its `a·b + c` are calls of the enclosing build's
/// `mad(a, b, c)` (the module's `macro_rules! forms` is expanded in `mod plain` and `mod
/// fused`). The tests hold it bit-equal to rpr-dh's: to [`rpr_dh::trig::sin_cos`] with
/// `mad` in two roundings, to [`rpr_dh::trig::kernel::sin_cos_fused`] with `mad` fused.
pub fn sin_cos_source() -> String {
    use std::f64::consts::FRAC_PI_2;
    let p1 = f64::from_bits(FRAC_PI_2.to_bits() & !((1u64 << 28) - 1));
    let p23 = (FRAC_PI_2 - p1) + 6.123_233_995_736_766e-17;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n/// (sin x, cos x): |x| <= 2^19 by pi/2 reduction and degree-13/14 polynomials (within 4e-16\n\
         /// of the standard library's), the standard library's beyond. Branch-free but for the range.\n\
         #[inline(always)]\n\
         fn sin_cos(x: f64) -> (f64, f64) {{\n    \
         if !(x.abs() <= 524288.0) {{\n        return x.sin_cos();\n    }}\n    \
         const P1: f64 = {};\n    const P23: f64 = {};\n    const MAGIC: f64 = 6755399441055744.0;",
        literal(p1),
        literal(p23)
    );
    s.push_str(SIN_COS_BODY);
    s
}

/// The kernel after its constants (the polynomial coefficients are rpr-dh's), its products
/// and sums as `rpr_dh::trig::kernel::sin_cos_kernel`'s `mad`s.
const SIN_COS_BODY: &str =
    "    const S: [f64; 6] = [-0.16666666666666666, 0.008333333333330948, -0.0001984126983675712,
        2.755731610179909e-6, -2.5051131688000297e-8, 1.5918117983848815e-10];
    const C: [f64; 6] = [0.041666666666666664, -0.0013888888888887398, 2.4801587298764778e-5,
        -2.7557317271258515e-7, 2.0876146170183976e-9, -1.1382625349447592e-11];
    let kt = mad(x, std::f64::consts::FRAC_2_PI, MAGIC);
    let quadrant = kt.to_bits();
    let k = kt - MAGIC;
    let r = mad(-k, P23, mad(-k, P1, x));
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = mad(z4, mad(z, S[5], S[4]), mad(z2, mad(z, S[3], S[2]), mad(z, S[1], S[0])));
    let pc = mad(z4, mad(z, C[5], C[4]), mad(z2, mad(z, C[3], C[2]), mad(z, C[1], C[0])));
    let s = mad(r * z, ps, r);
    let c = mad(z2, pc, mad(-0.5, z, 1.0));
    // quadrant 0: (s, c), 1: (c, -s), 2: (-s, -c), 3: (-c, s)
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let (sb, cb) = ((sb & !swap) | (cb & swap), (cb & !swap) | (sb & swap));
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (f64::from_bits(sb ^ sin_sign), f64::from_bits(cb ^ cos_sign))
}
";

/// Operation counts of one generated function, per evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct OpCounts {
    /// Multiplications (a power `x.powi(k)` counts `k − 1`).
    pub mul: usize,
    /// Additions and subtractions.
    pub add: usize,
    /// `sin_cos` calls (one per revolute joint used).
    pub trig: usize,
    /// `sign` calls (one per joint with Coulomb friction, in `tau`).
    pub sign: usize,
}

/// The operation counts of each function of a module made by [`rust_module`]: (name,
/// counts). Constant subexpressions of parameters (`M2 + M3`, `(1.0 / 3.0)`) are counted
/// as written, though the compiler folds them, so the counts are an upper bound.
pub fn op_counts(module: &str) -> Vec<(String, OpCounts)> {
    let mut out = Vec::new();
    let mut current: Option<(String, OpCounts, String)> = None;
    // the bodies are in `macro_rules! forms` (see `assemble`), once
    let mut in_forms = false;
    for line in module.lines() {
        if line.starts_with("macro_rules! forms") {
            in_forms = true;
            continue;
        }
        if !in_forms {
            continue;
        }
        if line == "}" {
            break;
        }
        let body = line.trim();
        if let Some(rest) = body.strip_prefix("pub fn ") {
            let name = rest.split('(').next().unwrap_or("").to_string();
            let end = format!("{}}}", &line[..line.len() - line.trim_start().len()]);
            current = Some((name, OpCounts::default(), end));
            continue;
        }
        if current.as_ref().is_some_and(|(_, _, end)| line == end) {
            if let Some((name, c, _)) = current.take() {
                out.push((name, c));
            }
            continue;
        }
        let Some((_, c, _)) = current.as_mut() else { continue };
        if body.contains("= sin_cos(q[") {
            c.trig += 1;
            continue;
        }
        // constant fractions are folded
        let mut text = body.to_string();
        while let Some(i) = text.find(".0 / ") {
            let end = text[i..].find(".0)").map_or(text.len(), |e| i + e + 3);
            let start = text[..i].rfind('(').unwrap_or(i);
            text.replace_range(start..end, "K");
        }
        c.sign += text.matches("sign(").count();
        c.mul += text.matches('*').count();
        for part in text.split(".powi(").skip(1) {
            let k: usize = part.split(')').next().and_then(|x| x.parse().ok()).unwrap_or(1);
            c.mul += k.saturating_sub(1);
        }
        c.add += text.matches(" + ").count() + text.matches(" - ").count();
    }
    out
}
