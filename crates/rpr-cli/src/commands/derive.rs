//! `rpr derive`: the equations of motion in closed form (Lagrange's equations expanded in
//! the robot's named parameters, simplified as a textbook prints them; see rpr-sym).
//!
//! Formats: `markdown` (default; LaTeX math blocks), `latex` (a standalone snippet, needs
//! amsmath), `json` (every entry a string in rpr-sym's plain infix grammar, which SymPy's
//! `sympify` reads unchanged; meant for Mathematica's `ToExpression[s, TraditionalForm]`), `rust`
//! (a self-contained module: `tau`, `mass_matrix`, `coriolis`, `velocity_terms`,
//! `gravity`). The symmetric M prints each entry once (markdown, latex); JSON gives the
//! full matrices. The joints' armature and friction are included as rpr-dyn includes them
//! (M with the armature, tau with both, C, V, G rigid; see rpr-sym's `lagrange` and `ne`).

use std::collections::BTreeSet;
use std::ffi::OsString;
use std::fmt::Write as _;

use rpr_dh::JointKind;
use rpr_sym::codegen::CodeTarget;
use rpr_sym::model::DriveTerms;
use rpr_sym::ne::{Inputs, NeForm, NeStyle};
use rpr_sym::print::{Atom, Expr, Printer, Style, latex_name};
use rpr_sym::{Derivation, Poly, SymRobot, SymbolSpec};
use serde_json::{Value, json};

use crate::Ctx;
use crate::cli::{DeriveArgs, DeriveForm, DeriveFormat};
use crate::error::{CliError, Result};
use crate::output::{Format, num};

/// The help text after the options.
pub const AFTER_HELP: &str = "\
Examples:
  rpr derive                                   M, C, V, G of the report's arm, in its notation (m1, l1, d2, ...)
  rpr derive --what M,G --format latex         a LaTeX snippet
  rpr derive --format json --numeric           every entry as a plain infix string, with the file's numbers
  rpr --robot configs/puma560.toml derive --format rust > puma.rs
  rpr --robot configs/ur5.toml derive --format rust --portable > ur5.rs   no unsafe, no AVX2 + FMA build

Formats (--format): markdown (default), latex, json, rust. --what: fk, J, M, C, V, G, tau.
Parameter names come from the robot file's [symbols] table, else m1, a1, d1, cx1, Ixx1, ..., g, and
Ia1, fv1, fc1 for the joints' armature and friction, which M (armature) and tau (both) include (README).
JSON grammar: numbers, names, + - * / ^, parentheses, sin( ), cos( ), sqrt( ), sign( ) (0 at 0); q1.. qd1.. qdd1.. are the joint variables.";

/// The argument list with every `--format` after the `derive` subcommand renamed to the
/// subcommand's own `--derive-format` (the global `--format` takes table, json or csv;
/// `rpr derive --format latex` must work as written). Other command lines pass unchanged.
pub fn route_format<I, T>(args: I) -> Vec<OsString>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let mut v: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let mut i = 1;
    while i < v.len() {
        let a = v[i].to_string_lossy();
        if a == "--robot" || a == "--format" {
            i += 2;
        } else if a.starts_with('-') {
            i += 1;
        } else {
            break;
        }
    }
    if v.get(i).is_some_and(|a| a == "derive") {
        for a in v.iter_mut().skip(i + 1) {
            let s = a.to_string_lossy().into_owned();
            if s == "--format" {
                *a = "--derive-format".into();
            } else if let Some(rest) = s.strip_prefix("--format=") {
                *a = format!("--derive-format={rest}").into();
            }
        }
    }
    v
}

/// The quantities `--what` selects.
#[derive(Debug, Clone, Copy, Default)]
struct What {
    fk: bool,
    j: bool,
    m: bool,
    c: bool,
    v: bool,
    g: bool,
    tau: bool,
}

fn parse_what(text: &str) -> Result<What> {
    let mut w = What::default();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        match item.to_ascii_lowercase().as_str() {
            "fk" => w.fk = true,
            "j" => w.j = true,
            "m" => w.m = true,
            "c" => w.c = true,
            "v" => w.v = true,
            "g" => w.g = true,
            "tau" => w.tau = true,
            _ => {
                return Err(CliError::BadArgument(format!(
                    "--what: {item:?} is not one of fk, J, M, C, V, G, tau"
                )));
            }
        }
    }
    if !(w.fk || w.j || w.m || w.c || w.v || w.g || w.tau) {
        return Err(CliError::BadArgument(
            "--what: the list is empty; name at least one of fk, J, M, C, V, G, tau".into(),
        ));
    }
    Ok(w)
}

/// The largest chain `rpr derive` expands fully (beyond it the expanded entries run to
/// tens of thousands of terms; use the Newton–Euler form).
pub const MAX_DERIVE_JOINTS: usize = 6;

/// The largest chain `--form auto` expands: more joints get the Newton–Euler form (the
/// expanded tau of a 6-joint arm is thousands of terms: Puma 560 6313 multiplications).
pub const AUTO_EXPAND_JOINTS: usize = 3;

/// The largest chain of the Newton–Euler form (its size grows linearly with the joints).
pub const MAX_NE_JOINTS: usize = 64;

/// Runs `rpr derive`.
pub fn run(ctx: &mut Ctx<'_>, a: &DeriveArgs) -> Result<()> {
    let format = match (a.derive_format, ctx.format) {
        (Some(f), _) => f,
        (None, Format::Json) => DeriveFormat::Json,
        (None, Format::Table) => DeriveFormat::Markdown,
        (None, Format::Csv) => {
            return Err(CliError::BadArgument(
                "rpr derive prints equations, not tables: use --format markdown, latex, json or rust".into(),
            ));
        }
    };
    let what = parse_what(&a.what)?;
    if a.portable && (format != DeriveFormat::Rust || a.stats) {
        return Err(CliError::BadArgument(
            "--portable: only for the generated Rust (--format rust, without --stats)".into(),
        ));
    }
    let target = if a.portable { CodeTarget::Portable } else { CodeTarget::Dispatch };
    let robot = &ctx.robot;
    let form = a.form.unwrap_or(if robot.dof() > AUTO_EXPAND_JOINTS {
        DeriveForm::NewtonEuler
    } else {
        DeriveForm::Expanded
    });
    if form == DeriveForm::Expanded && robot.dof() > MAX_DERIVE_JOINTS {
        return Err(CliError::BadArgument(format!(
            "rpr derive: the robot has {} joints; full expansion is limited to {MAX_DERIVE_JOINTS} (use --form newton-euler)",
            robot.dof()
        )));
    }
    if robot.dof() > MAX_NE_JOINTS {
        return Err(CliError::BadArgument(format!(
            "rpr derive: the robot has {} joints; the limit is {MAX_NE_JOINTS}",
            robot.dof()
        )));
    }
    let (text, file) = match &a.robot_file {
        Some(p) => (
            std::fs::read_to_string(p)
                .map_err(|e| CliError::BadArgument(format!("cannot read robot file {}: {e}", p.display())))?,
            p.display().to_string(),
        ),
        None => (rpr_dh::REPORT_ARM_TOML.to_string(), "configs/rpr.toml (built in)".to_string()),
    };
    let spec = SymbolSpec::from_robot_toml(&text, &file).map_err(|e| CliError::BadArgument(e.to_string()))?;
    if form == DeriveForm::NewtonEuler {
        let model =
            SymRobot::new(robot, spec.as_ref(), &file).map_err(|e| CliError::BadArgument(e.to_string()))?;
        let out = newton_euler(&model, what, format, a.numeric, a.stats, target);
        ctx.out.write_all(out.as_bytes()).map_err(CliError::output)?;
        return ctx.out.flush().map_err(CliError::output);
    }
    let d = Derivation::new(robot, spec.as_ref(), &file).map_err(|e| CliError::BadArgument(e.to_string()))?;
    if a.stats {
        let module = rpr_sym::codegen::rust_module(&d);
        let mut s = format!(
            "operation counts per evaluation of the generated Rust for {:?} (upper bounds: constant parameter subexpressions are counted, the compiler folds them):\n",
            robot.name()
        );
        for (name, c) in rpr_sym::codegen::op_counts(&module) {
            let _ = write!(
                s,
                "  {name:<15} {:>6} multiplications {:>6} additions {:>3} sin_cos",
                c.mul, c.add, c.trig
            );
            if d.robot.has_coulomb() {
                let _ = write!(s, " {:>3} sign", c.sign);
            }
            s.push('\n');
        }
        ctx.out.write_all(s.as_bytes()).map_err(CliError::output)?;
        return ctx.out.flush().map_err(CliError::output);
    }
    let out = match format {
        DeriveFormat::Rust => rpr_sym::codegen::rust_module_for(&d, target),
        DeriveFormat::Json => {
            let mut s = serde_json::to_string_pretty(&json_of(&d, what, a.numeric)).unwrap_or_default();
            s.push('\n');
            s
        }
        DeriveFormat::Markdown => math_document(&d, what, a.numeric, true),
        DeriveFormat::Latex => math_document(&d, what, a.numeric, false),
    };
    ctx.out.write_all(out.as_bytes()).map_err(CliError::output)?;
    ctx.out.flush().map_err(CliError::output)
}

/// The entries of every selected quantity: (section title, json key, [(latex name, poly)]).
type Section<'a> = (String, &'static str, Vec<(String, &'a Poly)>);

/// What a heading adds for a robot with drive terms (armature, friction): which of them the
/// quantity holds, as rpr-dyn's function for it does (`rpr_dyn::drive`).
struct DriveNotes {
    m: String,
    rigid: String,
    tau: String,
}

impl DriveNotes {
    fn of(model: &SymRobot) -> DriveNotes {
        let t = model.drive_terms();
        if !t.any() {
            return DriveNotes { m: String::new(), rigid: String::new(), tau: String::new() };
        }
        let mut tau = Vec::new();
        if t.armature {
            tau.push("M holds the armature Ia".to_string());
        }
        if t.friction() {
            tau.push(format!("F_j = {} the friction{}", t.friction_law("fv_j", "fc_j", "q̇_j"), sign_zero(t)));
        }
        DriveNotes {
            m: if t.armature {
                ", with the joints' armature Ia on the diagonal (as rpr_dyn's crba)".to_string()
            } else {
                String::new()
            },
            rigid: format!(" (the rigid bodies' only, as rpr_dyn's: without the joints' {})", t.names()),
            tau: format!(", with the joints' drive terms: {}", tau.join(", ")),
        }
    }
}

/// `" (sign(0) = 0)"` where the robot's Coulomb friction uses the sign.
fn sign_zero(t: DriveTerms) -> &'static str {
    if t.coulomb { " (sign(0) = 0)" } else { "" }
}

fn sections(d: &Derivation, what: What, once: bool) -> Vec<Section<'_>> {
    let n = d.robot.dof();
    let notes = DriveNotes::of(&d.robot);
    let k = &d.kinematics;
    let dy = &d.dynamics;
    let idx = |i: usize, j: usize| {
        if n >= 10 { format!("{},{}", i + 1, j + 1) } else { format!("{}{}", i + 1, j + 1) }
    };
    let mut out: Vec<Section<'_>> = Vec::new();
    if what.fk {
        let mut v = Vec::new();
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            v.push((format!("p_{axis}"), &k.tool.p[i]));
        }
        for i in 0..3 {
            for j in 0..3 {
                v.push((format!("R_{{{}}}", idx(i, j)), &k.tool.r[i][j]));
            }
        }
        out.push(("Forward kinematics: the tool position p and orientation R (world frame)".into(), "fk", v));
    }
    if what.j {
        let mut v = Vec::new();
        let rows = ["v_x", "v_y", "v_z", r"\omega_x", r"\omega_y", r"\omega_z"];
        let cols = &d.jacobian;
        for (r, name) in rows.iter().enumerate() {
            for (j, col) in cols.iter().enumerate() {
                v.push((format!("J_{{{},{}}}\\;({name})", r + 1, j + 1), &col[r]));
            }
        }
        out.push((
            "The geometric Jacobian J of the tool point (rows v_x, v_y, v_z, ω_x, ω_y, ω_z)".into(),
            "J",
            v,
        ));
    }
    if what.m {
        let mut v = Vec::new();
        for i in 0..n {
            for j in 0..n {
                if once && j < i {
                    continue;
                }
                v.push((format!("M_{{{}}}", idx(i, j)), &dy.m[i][j]));
            }
        }
        let title = if once {
            format!("The mass matrix M(q) (symmetric: the entries on and above the diagonal){}", notes.m)
        } else {
            format!("The mass matrix M(q){}", notes.m)
        };
        out.push((title, "M", v));
    }
    if what.c {
        let mut v = Vec::new();
        for i in 0..n {
            for j in 0..n {
                v.push((format!("C_{{{}}}", idx(i, j)), &dy.c[i][j]));
            }
        }
        out.push((format!("The Coriolis matrix C(q, q̇) of the Christoffel symbols{}", notes.rigid), "C", v));
    }
    if what.v {
        out.push((
            format!("The velocity terms V(q, q̇) = C(q, q̇) q̇{}", notes.rigid),
            "V",
            (0..n).map(|i| (format!("V_{{{}}}", i + 1), &dy.v[i])).collect(),
        ));
    }
    if what.g {
        out.push((
            format!("The gravity terms G(q){}", notes.rigid),
            "G",
            (0..n).map(|i| (format!("G_{{{}}}", i + 1), &dy.g[i])).collect(),
        ));
    }
    if what.tau {
        let f = if d.robot.has_friction() { " + F" } else { "" };
        out.push((
            format!("The joint torques τ = M q̈ + V + G{f}{}", notes.tau),
            "tau",
            (0..n).map(|i| (format!(r"\tau_{{{}}}", i + 1), &dy.tau[i])).collect(),
        ));
    }
    out
}

/// The angle sums (two or more joints) an expression uses.
fn sums_used(e: &Expr, out: &mut BTreeSet<(bool, Vec<(u32, i32)>)>) {
    match e {
        Expr::Prod(_, m, f) => {
            for (a, _) in m {
                match a {
                    Atom::Cos(ang) if ang.len() > 1 || ang[0].1 != 1 => {
                        out.insert((true, ang.clone()));
                    }
                    Atom::Sin(ang) if ang.len() > 1 || ang[0].1 != 1 => {
                        out.insert((false, ang.clone()));
                    }
                    _ => {}
                }
            }
            f.iter().for_each(|x| sums_used(x, out));
        }
        Expr::Sum(items) => items.iter().for_each(|x| sums_used(x, out)),
    }
}

fn joint_symbol(kind: JointKind, i: usize) -> String {
    match kind {
        JointKind::Revolute => format!(r"\theta_{{{}}}", i + 1),
        JointKind::Prismatic => format!("d_{{{}}}", i + 1),
    }
}

/// `label &= text` lines joined by `\\`, each ending in a newline.
fn aligned(entries: &[(String, String)]) -> String {
    let mut s = String::new();
    for (k, (label, text)) in entries.iter().enumerate() {
        let end = if k + 1 < entries.len() { r" \\" } else { "" };
        let _ = writeln!(s, "{label} &= {text}{end}");
    }
    s
}

/// The legend of the short names: `c_i`, `s_i` (when `revolute`) and the angle sums used.
fn short_names(p: &Printer<'_>, sums: &BTreeSet<(bool, Vec<(u32, i32)>)>, revolute: bool) -> Vec<String> {
    let mut legend: Vec<String> = Vec::new();
    if revolute {
        legend.push(r"c_{i} = \cos\theta_{i}, \; s_{i} = \sin\theta_{i}".into());
    }
    for (cos, ang) in sums {
        let short = p.atom(&if *cos { Atom::Cos(ang.clone()) } else { Atom::Sin(ang.clone()) }, Style::Latex);
        let arg: Vec<String> = ang
            .iter()
            .enumerate()
            .map(|(k, (j, m))| {
                let sign = if *m < 0 {
                    "-"
                } else if k > 0 {
                    "+"
                } else {
                    ""
                };
                let mag = if m.unsigned_abs() == 1 { String::new() } else { m.unsigned_abs().to_string() };
                format!("{sign} {mag}\\theta_{{{}}}", j + 1)
            })
            .collect();
        if short.starts_with('c') || short.starts_with('s') {
            legend.push(format!(
                r"{short} = \{}({})",
                if *cos { "cos" } else { "sin" },
                arg.join(" ").trim()
            ));
        }
    }
    legend
}

/// The note of a robot with drive terms (markdown; empty without them). The plain-text
/// one (LaTeX comments, JSON) is rpr-sym's [`DriveTerms::note`].
fn drive_md(t: DriveTerms) -> String {
    if !t.any() {
        return String::new();
    }
    let mut v = Vec::new();
    if t.armature {
        v.push("M holds the armature Ia_j on its diagonal (as `crba`), and τ with it".to_string());
    }
    if t.friction() {
        v.push(format!(
            "τ adds the friction F_j = {}{} (as `rnea`)",
            t.friction_law("fv_j", "fc_j", "q̇_j"),
            sign_zero(t)
        ));
    }
    format!(
        "**Drive terms.** These equations hold the joints' {} as rpr_dyn's functions do: {}, and C, V and G are the rigid bodies' only (as `coriolis_matrix`, `velocity_terms`, `gravity`).",
        t.names(),
        v.join(", ")
    )
}

/// The `grammar` entry of the JSON: `sign( )` where the robot's Coulomb friction uses it.
fn grammar(model: &SymRobot, tail: &str) -> String {
    let sign = if model.has_coulomb() { ", sign( ) (0 at 0)" } else { "" };
    format!("numbers, names, + - * / ^ (power), parentheses, sin( ), cos( ), sqrt( ){sign}; {tail}")
}

/// Markdown (`md`) or a LaTeX snippet.
fn math_document(d: &Derivation, what: What, numeric: bool, md: bool) -> String {
    let p = Printer::new(&d.robot, numeric);
    let secs = sections(d, what, true);
    let mut s = String::new();
    let name = &d.robot.name;
    let rev: Vec<usize> =
        (0..d.robot.dof()).filter(|&i| d.robot.joints[i].kind == JointKind::Revolute).collect();
    let vars: Vec<String> = d
        .robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let unit = if j.kind == JointKind::Revolute { "rad" } else { "m" };
            if md {
                format!("${}$ ({unit}, joint {:?})", joint_symbol(j.kind, i), j.name)
            } else {
                format!("{} = {} ({unit})", j.name, joint_symbol(j.kind, i))
            }
        })
        .collect();
    let mut sums = BTreeSet::new();
    let rendered: Vec<Vec<(String, String)>> = secs
        .iter()
        .map(|(_, _, entries)| {
            entries
                .iter()
                .map(|(label, poly)| {
                    let e = p.expr(poly);
                    sums_used(&e, &mut sums);
                    (label.clone(), p.render(&e, Style::Latex))
                })
                .collect()
        })
        .collect();
    let legend = short_names(&p, &sums, !rev.is_empty());
    let params: Vec<&rpr_sym::Param> = d.robot.params.list.iter().collect();
    if md {
        let _ = writeln!(s, "# The equations of motion of {name:?}\n");
        let _ = writeln!(
            s,
            "Derived by `rpr derive` from Lagrange's equations, τ = M(q) q̈ + C(q, q̇) q̇ + G(q), expanded and simplified{}.\n",
            if numeric { ", with the robot file's numbers" } else { "" }
        );
        if d.robot.has_drive_terms() {
            let _ = writeln!(s, "{}\n", drive_md(d.robot.drive_terms()));
        }
        let _ = writeln!(s, "**Joint variables:** {}.\n", vars.join(", "));
        if !legend.is_empty() {
            let _ = writeln!(s, "**Short names:** ${}$.\n", legend.join(r", \quad "));
        }
        if !numeric && !params.is_empty() {
            let _ = writeln!(s, "**Parameters** (`--numeric` substitutes the values):\n");
            let _ = writeln!(s, "| symbol | value | from |\n|---|---|---|");
            for prm in &params {
                let _ = writeln!(s, "| ${}$ | {} | `{}` |", latex_name(&prm.name), prm.value, prm.from);
            }
            let _ = writeln!(s);
        }
        for ((title, _, _), entries) in secs.iter().zip(&rendered) {
            let _ = writeln!(
                s,
                "## {title}\n\n$$\n\\begin{{aligned}}\n{}\\end{{aligned}}\n$$\n",
                aligned(entries)
            );
        }
    } else {
        let _ = writeln!(s, "% The equations of motion of {name:?}, by `rpr derive` (needs amsmath).");
        let _ = writeln!(s, "% tau = M(q) qdd + C(q, qd) qd + G(q). Joint variables: {}.", vars.join(", "));
        if d.robot.has_drive_terms() {
            let _ = writeln!(s, "% {}", d.robot.drive_terms().note());
        }
        if !legend.is_empty() {
            let _ = writeln!(s, "% Short names: ${}$.", legend.join(", "));
        }
        if !numeric {
            for prm in &params {
                let _ = writeln!(s, "% {} = {} ({})", prm.name, prm.value, prm.from);
            }
        }
        for ((title, _, _), entries) in secs.iter().zip(&rendered) {
            let _ = writeln!(s, "% {title}\n\\begin{{align*}}\n{}\\end{{align*}}", aligned(entries));
        }
    }
    s
}

/// The JSON of `rpr derive --format json`.
fn json_of(d: &Derivation, what: What, numeric: bool) -> Value {
    let p = Printer::new(&d.robot, numeric);
    let n = d.robot.dof();
    let text = |poly: &Poly| Value::String(p.infix(poly));
    let mat = |m: &Vec<Vec<Poly>>| {
        Value::Array(m.iter().map(|r| Value::Array(r.iter().map(text).collect())).collect())
    };
    let vecj = |v: &Vec<Poly>| Value::Array(v.iter().map(text).collect());
    let mut params = serde_json::Map::new();
    if !numeric {
        for prm in &d.robot.params.list {
            params.insert(prm.name.clone(), json!({ "value": num(prm.value), "from": prm.from }));
        }
    }
    let vars: Vec<Value> = d
        .robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            json!({
                "joint": j.name,
                "q": format!("q{}", i + 1),
                "qd": format!("qd{}", i + 1),
                "qdd": format!("qdd{}", i + 1),
                "unit": if j.kind == JointKind::Revolute { "rad" } else { "m" },
            })
        })
        .collect();
    let mut v = json!({
        "robot": d.robot.name,
        "grammar": grammar(&d.robot, "SymPy: sympify(s); Mathematica: ToExpression[s, TraditionalForm]"),
        "variables": vars,
        "parameters": Value::Object(params),
    });
    if d.robot.has_drive_terms() {
        v["drive_terms"] = Value::String(d.robot.drive_terms().note());
    }
    let k = &d.kinematics;
    if what.fk {
        let rows: Vec<Value> = (0..3)
            .map(|i| {
                let mut r: Vec<Value> = (0..3).map(|j| text(&k.tool.r[i][j])).collect();
                r.push(text(&k.tool.p[i]));
                Value::Array(r)
            })
            .chain(std::iter::once(json!(["0", "0", "0", "1"])))
            .collect();
        v["T"] = Value::Array(rows);
    }
    if what.j {
        let cols = &d.jacobian;
        v["J"] =
            Value::Array((0..6).map(|r| Value::Array((0..n).map(|j| text(&cols[j][r])).collect())).collect());
    }
    if what.m {
        v["M"] = mat(&d.dynamics.m);
    }
    if what.c {
        v["C"] = mat(&d.dynamics.c);
    }
    if what.v {
        v["V"] = vecj(&d.dynamics.v);
    }
    if what.g {
        v["G"] = vecj(&d.dynamics.g);
    }
    if what.tau {
        v["tau"] = vecj(&d.dynamics.tau);
    }
    v
}

/// How a printed sequence of the Newton–Euler form is built.
#[derive(Debug, Clone, Copy)]
enum NeBuild {
    /// The form with these inputs kept ([`NeForm::new`]).
    Inputs(Inputs),
    /// The Coriolis matrix ([`NeForm::coriolis`]): n² outputs, row by row.
    Coriolis,
}

/// One printed sequence: (key, title, how it is built, output label).
type NeSeq = (&'static str, String, NeBuild, &'static str);

/// The sequences the Newton–Euler form gives for `what` (`drive`: the robot's armature and
/// friction, which tau and M q̈ include as rpr-dyn's `rnea` and `crba` do).
fn ne_sequences(what: What, drive: DriveTerms) -> Vec<NeSeq> {
    let mut v = Vec::new();
    if what.tau {
        let mut title = "The joint torques τ = M q̈ + C q̇ + G".to_string();
        if drive.armature {
            title.push_str(" + Ia q̈");
        }
        if drive.friction() {
            title = format!("{title} + {}", drive.friction_law("fv", "fc", "q̇"));
        }
        v.push(("tau", title, NeBuild::Inputs(Inputs::ALL), r"\tau"));
    }
    if what.m {
        v.push((
            "M_qdd",
            if drive.armature {
                "The inertial torques (M(q) + Ia) q̈, the armature Ia on M's diagonal as in rpr_dyn's crba (q̇ = 0, g = 0; column j of M is this with q̈ = e_j)"
            } else {
                "The inertial torques M(q) q̈ (q̇ = 0, g = 0; column j of M is this with q̈ = e_j)"
            }
            .to_string(),
            NeBuild::Inputs(Inputs::INERTIAL),
            r"(M\ddot{q})",
        ));
    }
    if what.c {
        v.push((
            "C",
            "The Coriolis matrix C(q, q̇) of the Christoffel symbols: C_ij = ½ ∂V_i/∂q̇_j, from the velocity terms' sequence and its derivatives (∂_j x = ∂x/∂q̇_j)".to_string(),
            NeBuild::Coriolis,
            "C",
        ));
    }
    if what.v {
        v.push((
            "V",
            "The velocity terms V = C(q, q̇) q̇ (q̈ = 0, g = 0)".to_string(),
            NeBuild::Inputs(Inputs::VELOCITY),
            "V",
        ));
    }
    if what.g {
        v.push((
            "G",
            "The gravity terms G(q) (q̇ = q̈ = 0)".to_string(),
            NeBuild::Inputs(Inputs::GRAVITY),
            "G",
        ));
    }
    v
}

fn ne_form(model: &SymRobot, build: NeBuild, numeric: bool) -> NeForm {
    match build {
        NeBuild::Inputs(inputs) => NeForm::new(model, inputs, numeric),
        NeBuild::Coriolis => NeForm::coriolis(model, numeric),
    }
}

/// `rpr derive --form newton-euler`: the customised Newton–Euler form in `format`.
fn newton_euler(
    model: &SymRobot,
    what: What,
    format: DeriveFormat,
    numeric: bool,
    stats: bool,
    target: CodeTarget,
) -> String {
    if stats {
        return ne_stats(model, numeric);
    }
    let skipped: Vec<&str> = [(what.fk, "fk"), (what.j, "J")].iter().filter(|w| w.0).map(|w| w.1).collect();
    let note = if skipped.is_empty() {
        String::new()
    } else {
        format!(
            "not given by the Newton–Euler form: {} (use --form expanded, up to {MAX_DERIVE_JOINTS} joints)",
            skipped.join(", ")
        )
    };
    // The form is the form of tau: its sequence always prints, then M q̈, C, V, G if asked.
    let seqs = ne_sequences(What { tau: true, ..what }, model.drive_terms());
    let forms: Vec<NeForm> = seqs.iter().map(|s| ne_form(model, s.2, numeric)).collect();
    match format {
        DeriveFormat::Rust => rpr_sym::ne::rust_module_for(model, target),
        DeriveFormat::Json => ne_json(model, &seqs, &forms, numeric, &note),
        DeriveFormat::Markdown => ne_math(model, &seqs, &forms, numeric, &note, true),
        DeriveFormat::Latex => ne_math(model, &seqs, &forms, numeric, &note, false),
    }
}

/// `--stats` of the Newton–Euler form.
fn ne_stats(model: &SymRobot, numeric: bool) -> String {
    let mut s = format!(
        "operation counts per evaluation of the Newton–Euler form of {:?} (inertial parameters grouped; constants of the parameters alone, such as MS = m c, J and the grouped MR, MSR, JR, are counted apart: they are computed once):\n",
        model.name
    );
    let all =
        ne_sequences(What { tau: true, m: true, v: true, g: true, ..What::default() }, model.drive_terms());
    for (key, _, build, _) in all {
        let f = ne_form(model, build, numeric);
        let ((m, a), (pm, pa)) = f.ops();
        let sign =
            if model.has_coulomb() { format!(" {:>3} sign", f.sign_joints().len()) } else { String::new() };
        let _ = writeln!(
            s,
            "  {key:<6} {m:>6} multiplications {a:>6} additions {:>3} sin_cos{sign}   ({} intermediates; parameter constants {pm} multiplications {pa} additions)",
            f.trig_joints().len(),
            f.exprs.len()
        );
    }
    s
}

/// The outputs of `f` as LaTeX lines `label_i &= …` (`label_ij` for the n² entries of C).
fn ne_output_lines(f: &NeForm, n: usize, label: &str) -> Vec<String> {
    let matrix = f.tau.len() == n * n && n > 1 && label == "C";
    f.tau
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let sub = if matrix { matrix_index(k / n, k % n, n) } else { (k + 1).to_string() };
            format!("{label}_{{{sub}}} &= {}", f.text(e, NeStyle::Latex))
        })
        .collect()
}

/// `ij` (1-based), or `i,j` from 10 joints on.
fn matrix_index(i: usize, j: usize, n: usize) -> String {
    if n >= 10 { format!("{},{}", i + 1, j + 1) } else { format!("{}{}", i + 1, j + 1) }
}

/// The JSON of the Newton–Euler form.
fn ne_json(model: &SymRobot, seqs: &[NeSeq], forms: &[NeForm], numeric: bool, note: &str) -> String {
    let n = model.dof();
    let mut v = json!({
        "robot": model.name,
        "form": "newton-euler",
        "grammar": grammar(model, "each intermediate is defined before it is used"),
        "variables": (0..n).map(|i| json!({
            "joint": model.joints[i].name,
            "q": format!("q{}", i + 1),
            "qd": format!("qd{}", i + 1),
            "qdd": format!("qdd{}", i + 1),
            "unit": if model.joints[i].kind == JointKind::Revolute { "rad" } else { "m" },
        })).collect::<Vec<_>>(),
    });
    if !numeric {
        let mut params = serde_json::Map::new();
        for prm in &model.params.list {
            params.insert(prm.name.clone(), json!({ "value": num(prm.value), "from": prm.from }));
        }
        v["parameters"] = Value::Object(params);
    }
    if !note.is_empty() {
        v["note"] = Value::String(note.to_string());
    }
    if model.has_drive_terms() {
        v["drive_terms"] = Value::String(model.drive_terms().note());
    }
    for ((key, _, build, _), f) in seqs.iter().zip(forms) {
        let seq: Vec<Value> = f
            .exprs
            .iter()
            .enumerate()
            .map(|(k, e)| json!({ "name": f.names[k], "expr": f.text(e, NeStyle::Infix) }))
            .collect();
        let vals: Vec<Value> = f.tau.iter().map(|e| Value::String(f.text(e, NeStyle::Infix))).collect();
        let vals = match build {
            NeBuild::Coriolis => {
                Value::Array(vals.chunks(n.max(1)).map(|r| Value::Array(r.to_vec())).collect())
            }
            NeBuild::Inputs(_) => Value::Array(vals),
        };
        if *key == "tau" {
            v["intermediates"] = Value::Array(seq);
            v["tau"] = vals;
        } else {
            v[*key] = json!({ "intermediates": seq, "values": vals });
        }
    }
    let mut s = serde_json::to_string_pretty(&v).unwrap_or_default();
    s.push('\n');
    s
}

/// The Newton–Euler form as markdown (`md`) or a LaTeX snippet.
fn ne_math(
    model: &SymRobot,
    seqs: &[NeSeq],
    forms: &[NeForm],
    numeric: bool,
    note: &str,
    md: bool,
) -> String {
    let mut s = String::new();
    if md {
        let _ = writeln!(s, "# The inverse dynamics of {:?}: customised Newton–Euler form\n", model.name);
        let _ = writeln!(
            s,
            "Khalil & Kleinfinger's form: each quantity is named once, in evaluation order, with zeros and ones folded and nothing expanded. Frames are the joint axis frames; w, wd: angular velocity and acceleration; vd: linear acceleration of the frame origin (gravity enters as vd₀ = −g); U = [wd]× + [w]×²; MS = m c, J: inertia about the origin; MR, MSR, JR: the grouped inertial parameters (Khalil's regrouping: for a revolute joint i, the mass, the first moment along z_i and JR_i,yy are carried into link i − 1, exactly, and JR_i,xx = XX_i − YY_i); F, N: link force and moment; f, n: the force and moment joint i transmits (with the grouped parameters); c_i = cos θ_i, s_i = sin θ_i.\n"
        );
        if !note.is_empty() {
            let _ = writeln!(s, "*{note}.*\n");
        }
        if model.has_drive_terms() {
            let _ = writeln!(s, "{}\n", drive_md(model.drive_terms()));
        }
        if !numeric && !model.params.list.is_empty() {
            let _ = writeln!(s, "**Parameters** (`--numeric` substitutes the values):\n");
            let _ = writeln!(s, "| symbol | value | from |\n|---|---|---|");
            for prm in &model.params.list {
                let _ = writeln!(s, "| ${}$ | {} | `{}` |", latex_name(&prm.name), prm.value, prm.from);
            }
            let _ = writeln!(s);
        }
    } else {
        let _ = writeln!(
            s,
            "% The inverse dynamics of {:?} in the customised Newton-Euler form (inertial parameters grouped), by `rpr derive` (needs amsmath).",
            model.name
        );
        if !note.is_empty() {
            let _ = writeln!(s, "% {note}.");
        }
        if model.has_drive_terms() {
            let _ = writeln!(s, "% {}", model.drive_terms().note());
        }
        if !numeric {
            for prm in &model.params.list {
                let _ = writeln!(s, "% {} = {} ({})", prm.name, prm.value, prm.from);
            }
        }
    }
    for ((_, title, _, label), f) in seqs.iter().zip(forms) {
        let mut lines: Vec<String> = f
            .exprs
            .iter()
            .enumerate()
            .map(|(k, e)| format!("{} &= {}", f.name_text(k, NeStyle::Latex), f.text(e, NeStyle::Latex)))
            .collect();
        lines.extend(ne_output_lines(f, model.dof(), label));
        if md {
            let _ = writeln!(
                s,
                "## {title}\n\n$$\n\\begin{{aligned}}\n{}\n\\end{{aligned}}\n$$\n",
                lines.join(" \\\\\n")
            );
        } else {
            let _ = writeln!(s, "% {title}\n\\begin{{align*}}\n{}\n\\end{{align*}}", lines.join(" \\\\\n"));
        }
    }
    s
}
