//! Parameter symbols: which numbers of a robot stay symbolic, and under what names.
//!
//! A robot file may name its parameters in an optional `[symbols]` table (it is read by
//! [`SymbolSpec::from_robot_toml`]; rpr-dh accepts and ignores the table):
//!
//! ```toml
//! [symbols]
//! gravity = "g"                       # the magnitude: gravity = g · (its unit direction)
//! tool = { a = "l3" }                 # the tool row's a (and d)
//!
//! [symbols.joint.d2]                  # by joint name
//! a = "l1"                            # the row's a and d
//! mass = "m2"
//!
//! [symbols.joint.theta1]
//! mass = "m1"
//! com = ["l1/2", "0", "0"]            # an expression in the file's symbols
//! inertia = { iyy = "m1*l1^2/12", izz = "m1*l1^2/12" }
//! armature = "Jm1"                    # the joint's drive terms (robot file: armature, friction)
//! friction = { viscous = "b1", coulomb = "tc1" }
//! ```
//!
//! Each value is either a **name** (a new parameter whose value is the file's number there;
//! a name used twice must have the same value both times) or an **expression** in the
//! names of this table, in the grammar of [`crate::parse`](mod@crate::parse), that must equal the file's
//! number to 1e-9 relative. A name is an ASCII letter followed by letters and digits
//! (no underscore: Mathematica reads `x_1` as a pattern), at most 24 characters, and not
//! one of the reserved words `sin cos sqrt sign pi e E I S N O Q oo beta gamma zeta lambda`
//! nor of the forms `q<n>`, `qd<n>`, `qdd<n>`, `c<n>`, `s<n>` (the joint variables and
//! the short names of cosines and sines).
//!
//! Every number without an entry is named by default when it is nonzero, and folded to 0
//! when it is zero:
//!
//! | number | default name (joint i, 1-based; n joints) |
//! |---|---|
//! | a, modified DH (Craig's `a_{i-1}`) | `a{i-1}` (tool: `a{n}`) |
//! | a, standard DH | `a{i}` (tool: `a{n+1}`) |
//! | d of a revolute joint | `d{i}` (tool: `d{n+1}`) |
//! | d of a prismatic joint (an offset added to the variable) | `d{i}0` |
//! | link mass | `m{i}` |
//! | COM x, y, z | `cx{i}`, `cy{i}`, `cz{i}` |
//! | inertia about the COM | `Ixx{i}`, `Iyy{i}`, `Izz{i}`, `Ixy{i}`, `Ixz{i}`, `Iyz{i}` |
//! | gravity | `g` when it lies along one base axis, else `gx`, `gy`, `gz` |
//! | joint armature (`armature`) | `Ia{i}` |
//! | viscous friction (`friction.viscous`) | `fv{i}` |
//! | Coulomb friction (`friction.coulomb`) | `fc{i}` |
//!
//! (the armature and friction names are those of rpr-dyn's regressor columns). A joint
//! without armature or friction (the robot file's default, 0) has no symbol for it, and
//! the derived equations have no term: a robot without drive terms derives exactly as
//! before they existed.
//!
//! Angles (alpha, theta offsets) and origin/axis placements stay numbers; multiples of
//! pi/2 are exact (cos = 0, ±1).

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::coef::Coef;
use crate::parse::{Meaning, parse, to_poly};
use crate::poly::{Poly, Var};

/// What a parameter is (used to group terms when printing: masses and inertias are the
/// dynamic parameters that textbooks factor out).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// A length, m.
    Length,
    /// A mass, kg.
    Mass,
    /// An inertia element, kg m^2.
    Inertia,
    /// A gravity acceleration, m/s^2.
    Gravity,
    /// A joint's armature (reflected rotor inertia), kg m^2 (revolute) or kg (prismatic).
    Armature,
    /// A joint's friction coefficient: viscous (N m s/rad, N s/m) or Coulomb (N m, N).
    Friction,
}

/// One named parameter and its value from the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The symbol, e.g. `m1`.
    pub name: String,
    /// The file's value (SI units).
    pub value: f64,
    /// What it is.
    pub kind: ParamKind,
    /// Where it first came from, e.g. `symbols.joint.d2.a` or `joint 2 a (default name)`.
    pub from: String,
}

/// The parameters of a derivation, in the order they were named.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Params {
    /// The parameters; `Var::Param(k)` is `list[k]`.
    pub list: Vec<Param>,
}

impl Params {
    /// The index of a name.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|p| p.name == name)
    }

    /// The `const` name of parameter `k` in generated Rust: the symbol in upper case; or,
    /// where another symbol has the same upper case (`m1` and `M1`) or it would be `DOF` (the
    /// module's joint count), the upper case, `_` and `k + 1` (`M1_3`). Symbols have no
    /// underscore, so the result names no other parameter, and the generated module's own
    /// names (functions, locals, intermediates) all hold a lower-case letter.
    pub fn rust_name(&self, k: usize) -> String {
        let up = self.list[k].name.to_uppercase();
        let clash =
            up == "DOF" || self.list.iter().enumerate().any(|(i, p)| i != k && p.name.to_uppercase() == up);
        if clash { format!("{up}_{}", k + 1) } else { up }
    }

    /// The values as a substitution for [`Poly::substitute`].
    pub fn value_of(&self, v: Var) -> Option<Coef> {
        match v {
            Var::Param(k) => {
                // integers stay exact; other values print as the file's decimals
                let x = self.list[k as usize].value;
                Some(if x.fract() == 0.0 && x.abs() < 1e15 { Coef::from_f64(x) } else { Coef::Float(x) })
            }
            _ => None,
        }
    }
}

/// A `[symbols]` table as written.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SymbolSpec {
    /// The gravity magnitude's name.
    pub gravity: Option<String>,
    /// The tool row's lengths.
    pub tool: Option<RowSymbols>,
    /// Per joint, by joint name.
    #[serde(default)]
    pub joint: BTreeMap<String, JointSymbols>,
}

/// Names of a DH row's lengths.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RowSymbols {
    /// `a`.
    pub a: Option<String>,
    /// `d`.
    pub d: Option<String>,
}

/// Names of one joint's numbers.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointSymbols {
    /// The row's `a`.
    pub a: Option<String>,
    /// The row's `d`.
    pub d: Option<String>,
    /// The link's mass.
    pub mass: Option<String>,
    /// The link's COM, `[x, y, z]`.
    pub com: Option<[String; 3]>,
    /// The link's inertia elements.
    pub inertia: Option<InertiaSymbols>,
    /// The joint's armature.
    pub armature: Option<String>,
    /// The joint's friction coefficients.
    pub friction: Option<FrictionSymbols>,
}

/// Names of a joint's friction coefficients.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrictionSymbols {
    /// The viscous coefficient `b` (`friction.viscous`).
    pub viscous: Option<String>,
    /// The Coulomb coefficient `fc` (`friction.coulomb`).
    pub coulomb: Option<String>,
}

/// Names of the inertia elements.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct InertiaSymbols {
    pub ixx: Option<String>,
    pub iyy: Option<String>,
    pub izz: Option<String>,
    pub ixy: Option<String>,
    pub ixz: Option<String>,
    pub iyz: Option<String>,
}

/// A `[symbols]` entry (or a robot's numbers) that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: `{field}` = {value:?} {reason}")]
pub struct SymbolError {
    /// The file.
    pub file: String,
    /// The dotted field, e.g. `symbols.joint.d2.a`.
    pub field: String,
    /// The value written.
    pub value: String,
    /// What is wrong, and the rule.
    pub reason: String,
}

impl SymbolSpec {
    /// The `[symbols]` table of a robot file's text (`None` when it has none).
    pub fn from_robot_toml(text: &str, file: &str) -> Result<Option<SymbolSpec>, SymbolError> {
        let err = |field: &str, value: String, reason: String| SymbolError {
            file: file.to_string(),
            field: field.to_string(),
            value,
            reason,
        };
        let table: toml::Table = toml::from_str(text)
            .map_err(|e| err("symbols", String::new(), format!("cannot be read: {e}")))?;
        match table.get("symbols") {
            None => Ok(None),
            Some(v) => v.clone().try_into::<SymbolSpec>().map(Some).map_err(|e| {
                err("symbols", String::new(), format!("is not a valid symbols table: {}", e.message()))
            }),
        }
    }
}

/// Why `name` cannot be a parameter symbol, if it cannot.
pub fn bad_name(name: &str) -> Option<String> {
    const RESERVED: [&str; 17] = [
        "sin", "cos", "sqrt", "sign", "pi", "e", "E", "I", "S", "N", "O", "Q", "oo", "beta", "gamma", "zeta",
        "lambda",
    ];
    let b = name.as_bytes();
    if b.is_empty() || b.len() > 24 {
        return Some("is not 1 to 24 characters long".into());
    }
    if !b[0].is_ascii_alphabetic() || !b.iter().all(u8::is_ascii_alphanumeric) {
        return Some("is not a name: an ASCII letter followed by letters and digits (no underscore)".into());
    }
    if RESERVED.contains(&name) {
        return Some(
            "is a reserved word (sin cos sqrt sign pi e E I S N O Q oo beta gamma zeta lambda)".into(),
        );
    }
    for prefix in ["qdd", "qd", "q", "c", "s"] {
        if let Some(rest) = name.strip_prefix(prefix) {
            if !rest.is_empty() && rest.bytes().all(|c| c.is_ascii_digit()) {
                return Some(format!(
                    "is reserved: `{prefix}<n>` names a joint variable or a cosine/sine (q, qd, qdd, c, s)"
                ));
            }
        }
    }
    None
}

/// One number of the robot to name: where it is, its default name, its value and kind,
/// and the file's entry for it.
pub(crate) struct Slot<'a> {
    pub field: String,
    pub default: String,
    pub value: f64,
    pub kind: ParamKind,
    pub entry: Option<&'a str>,
}

/// Resolves every slot to a polynomial in the parameters: named entries first, then
/// expressions, then defaults.
pub(crate) fn resolve(slots: &[Slot<'_>], file: &str) -> Result<(Params, Vec<Poly>), SymbolError> {
    let mut params = Params::default();
    let err = |s: &Slot<'_>, reason: String| SymbolError {
        file: file.to_string(),
        field: s.field.clone(),
        value: s.entry.unwrap_or_default().to_string(),
        reason,
    };
    let mut out = vec![Poly::zero(); slots.len()];
    let mut done = vec![false; slots.len()];
    // 1. bare names
    for (k, s) in slots.iter().enumerate() {
        let Some(e) = s.entry.map(str::trim) else { continue };
        if !e.bytes().next().is_some_and(|c| c.is_ascii_alphabetic())
            || !e.bytes().all(|c| c.is_ascii_alphanumeric() || c == b'_')
        {
            continue;
        }
        if let Some(why) = bad_name(e) {
            return Err(err(s, why));
        }
        match params.find(e) {
            Some(i) => {
                let p = &params.list[i];
                if !close(p.value, s.value) {
                    return Err(err(
                        s,
                        format!(
                            "names the value {} here but {} at `{}`; one symbol, one value",
                            s.value, p.value, p.from
                        ),
                    ));
                }
                out[k] = Poly::var(Var::Param(i as u32));
            }
            None => {
                params.list.push(Param {
                    name: e.to_string(),
                    value: s.value,
                    kind: s.kind,
                    from: s.field.clone(),
                });
                out[k] = Poly::var(Var::Param(params.list.len() as u32 - 1));
            }
        }
        done[k] = true;
    }
    // 2. expressions in those names
    let names: std::collections::HashMap<String, Meaning> = params
        .list
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.clone(), Meaning::Var(Var::Param(i as u32))))
        .collect();
    for (k, s) in slots.iter().enumerate() {
        let Some(e) = s.entry else { continue };
        if done[k] {
            continue;
        }
        let ast = parse(e).map_err(|pe| err(s, format!("does not parse: {pe}")))?;
        let poly = to_poly(&ast, &names).map_err(|why| {
            err(s, format!("is not a polynomial in the table's names ({why}); write a name or an expression such as \"l1/2\""))
        })?;
        let v = poly.eval(&|v| match v {
            Var::Param(i) => params.list[i as usize].value,
            _ => f64::NAN,
        });
        if !close(v, s.value) {
            return Err(err(
                s,
                format!("evaluates to {v}, but the file's value is {}; they must agree to 1e-9", s.value),
            ));
        }
        out[k] = poly;
        done[k] = true;
    }
    // 3. defaults for the remaining nonzero numbers
    for (k, s) in slots.iter().enumerate() {
        if done[k] || s.value == 0.0 {
            continue;
        }
        let mut name = s.default.clone();
        while params.find(&name).is_some() {
            name.push('b');
        }
        params.list.push(Param {
            name,
            value: s.value,
            kind: s.kind,
            from: format!("{} (default name)", s.field),
        });
        out[k] = Poly::var(Var::Param(params.list.len() as u32 - 1));
    }
    Ok((params, out))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_checked() {
        assert!(bad_name("m1").is_none());
        assert!(bad_name("Ixx2").is_none());
        assert!(bad_name("l_1").is_some());
        assert!(bad_name("q2").is_some());
        assert!(bad_name("c13").is_some());
        assert!(bad_name("I").is_some());
        assert!(bad_name("1m").is_some());
        assert!(bad_name("").is_some());
    }
}
