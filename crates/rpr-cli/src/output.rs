//! Output for people (`--format table`) and programs (`--format json|csv`).
//!
//! Every command builds one [`serde_json::Value`] with the documented keys;
//! `emit` prints it in the chosen format. JSON numbers are full-precision
//! doubles (shortest representation that reads back to the same `f64`);
//! matrices are arrays of rows. CSV is `key,value` with one row per scalar,
//! keys such as `T[0][3]` or `solutions[1].q[2]`. Tables round to 6
//! significant decimals and show units.

use std::io::Write;

use serde_json::{Map, Value};

use crate::error::{CliError, Result};

/// The output format of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned text for people (rounded, with units).
    Table,
    /// JSON, full-precision doubles, matrices as arrays of rows.
    Json,
    /// Comma-separated values.
    Csv,
}

/// What [`num`] puts where a NaN or infinity was: a placeholder that [`gate`] (run by
/// [`emit`] on every result) refuses, so a non-finite number never reaches the output as
/// `null` (which means "absent" in rpr's JSON) or as text.
const NOT_FINITE: &str = "\u{0}rpr: not a finite number";

/// A JSON number from an `f64`. NaN and infinities (which JSON lacks) become a placeholder
/// that [`gate`] refuses: they are never printed.
pub(crate) fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map(Value::Number).unwrap_or_else(|| Value::String(NOT_FINITE.into()))
}

/// The finiteness gate of every result: refuses a value holding a number that is NaN or
/// infinite (see [`num`]), naming the first such entry (`tau[1]`, `solutions[0].q[1]`).
/// Such numbers come only from inputs too large for f64 (`--qd 1e200`), so the error is
/// bad input (exit 2). `null`s, which mean "absent" (the Jacobian of a non-planar arm),
/// pass.
pub(crate) fn gate(v: &Value, command: &str) -> Result<()> {
    fn find(v: &Value, path: String) -> Option<String> {
        match v {
            Value::String(s) if s == NOT_FINITE => Some(path),
            Value::Array(a) => a.iter().enumerate().find_map(|(i, x)| find(x, format!("{path}[{i}]"))),
            Value::Object(o) => o
                .iter()
                .find_map(|(k, x)| find(x, if path.is_empty() { k.clone() } else { format!("{path}.{k}") })),
            _ => None,
        }
    }
    match find(v, String::new()) {
        None => Ok(()),
        Some(at) => Err(CliError::BadArgument(format!(
            "{command}: {at} overflows to a non-finite number; the inputs are too large for f64 arithmetic"
        ))),
    }
}

/// The finiteness gate of one sample row (the columns of `rpr traj`, `rpr simulate`,
/// `rpr retime`, the report's tables), before it is written: the first value that is NaN
/// or infinite is refused, naming its column and the row's time (column `t`, the first).
///
/// ```
/// let cols = ["t", "q1", "tau1"];
/// assert!(rpr_cli::output::gate_row("rpr traj", &cols, &[0.5, 1.0, 2.0]).is_ok());
/// let e = rpr_cli::output::gate_row("rpr traj", &cols, &[0.5, 1.0, f64::INFINITY]).unwrap_err();
/// assert!(e.to_string().contains("tau1 at t = 0.5 s"), "{e}");
/// assert!(!e.to_string().contains("inf"), "{e}");
/// ```
pub fn gate_row<S: AsRef<str>>(command: &str, columns: &[S], values: &[f64]) -> Result<()> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => {
            let col = columns.get(i).map_or_else(|| format!("column {}", i + 1), |c| c.as_ref().to_string());
            let t = values.first().copied().filter(|t| t.is_finite());
            let at = t.map(|t| format!(" at t = {} s", rpr_dh::text::num(t))).unwrap_or_default();
            Err(CliError::BadArgument(format!(
                "{command}: {col}{at} overflows to a non-finite number; the motion or the inputs are too large for f64 arithmetic"
            )))
        }
    }
}

/// A JSON array of numbers.
pub fn vec_json(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| num(x)).collect())
}

/// A JSON matrix (array of rows) from a row-major closure.
pub(crate) fn mat_json(rows: usize, cols: usize, at: impl Fn(usize, usize) -> f64) -> Value {
    Value::Array((0..rows).map(|i| Value::Array((0..cols).map(|j| num(at(i, j))).collect())).collect())
}

/// A 4x4 homogeneous transform as a JSON matrix.
pub(crate) fn iso_json(t: &nalgebra::Isometry3<f64>) -> Value {
    let m = t.to_homogeneous();
    mat_json(4, 4, |i, j| m[(i, j)])
}

/// Prints `value` to `out` in `format`. `units` maps top-level keys to the unit shown
/// in tables (e.g. `("position", "m")`).
///
/// Every value passes [`gate`] first: nothing non-finite is printed, and `command` (`"rpr
/// fk"`) names the command in the error.
pub(crate) fn emit(
    value: &Value,
    command: &str,
    format: Format,
    units: &[(&str, &str)],
    out: &mut dyn Write,
) -> Result<()> {
    gate(value, command)?;
    let text = render(value, format, units);
    out.write_all(text.as_bytes()).map_err(CliError::output)?;
    out.flush().map_err(CliError::output)
}

/// [`emit`] into a string.
pub(crate) fn render(value: &Value, format: Format, units: &[(&str, &str)]) -> String {
    match format {
        Format::Json => {
            let mut s = serde_json::to_string_pretty(value).unwrap_or_else(|_| "null".into());
            s.push('\n');
            s
        }
        Format::Csv => {
            let mut s = String::from("key,value\n");
            flatten(value, String::new(), &mut s);
            s
        }
        Format::Table => {
            let mut s = String::new();
            if let Value::Object(map) = value {
                table_object(map, units, 0, &mut s);
            } else {
                s.push_str(&scalar_text(value));
                s.push('\n');
            }
            s
        }
    }
}

fn flatten(v: &Value, key: String, out: &mut String) {
    match v {
        Value::Object(map) => {
            for (k, x) in map {
                let sub = if key.is_empty() { k.clone() } else { format!("{key}.{k}") };
                flatten(x, sub, out);
            }
        }
        Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                flatten(x, format!("{key}[{i}]"), out);
            }
        }
        _ => {
            out.push_str(&csv_field(&key));
            out.push(',');
            let s = match v {
                Value::String(s) => csv_field(s),
                Value::Null => String::new(),
                other => other.to_string(),
            };
            out.push_str(&s);
            out.push('\n');
        }
    }
}

/// Quotes a CSV field when it holds a comma, quote or newline.
pub(crate) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// A number for people: 6 decimals, trailing zeros trimmed, `-0` shown as `0`.
pub(crate) fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    // Rounding noise of exact zeros (cos(pi/2) = 6e-17) reads as 0 for people.
    if x.abs() < 1e-12 {
        return "0".into();
    }
    if x != 0.0 && (x.abs() >= 1e7 || x.abs() < 1e-4) {
        return format!("{x:.6e}");
    }
    let mut s = format!("{x:.6}");
    while s.ends_with('0') {
        s.pop();
    }
    if s.ends_with('.') {
        s.pop();
    }
    if s == "-0" { "0".into() } else { s }
}

fn scalar_text(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map(fmt_num).unwrap_or_else(|| n.to_string()),
        Value::String(s) => s.clone(),
        Value::Bool(b) => if *b { "yes" } else { "no" }.into(),
        Value::Null => "-".into(),
        other => other.to_string(),
    }
}

fn is_number_array(v: &Value) -> Option<&Vec<Value>> {
    match v {
        Value::Array(a) if a.iter().all(|x| x.is_number() || x.is_null()) => Some(a),
        _ => None,
    }
}

fn is_matrix(v: &Value) -> Option<Vec<&Vec<Value>>> {
    match v {
        Value::Array(rows) if !rows.is_empty() => {
            let rs: Option<Vec<_>> = rows.iter().map(is_number_array).collect();
            rs.filter(|r| r.iter().all(|x| !x.is_empty()))
        }
        _ => None,
    }
}

fn table_object(map: &Map<String, Value>, units: &[(&str, &str)], indent: usize, out: &mut String) {
    let width = map.keys().map(|k| k.len()).max().unwrap_or(0);
    let pad = " ".repeat(indent);
    for (k, v) in map {
        let unit =
            units.iter().find(|(key, _)| key == k).map(|(_, u)| format!("  ({u})")).unwrap_or_default();
        if let Some(items) = is_number_array(v) {
            let parts: Vec<String> = items.iter().map(scalar_text).collect();
            out.push_str(&format!("{pad}{k:<width$}  [{}]{unit}\n", parts.join(", ")));
        } else if let Some(rows) = is_matrix(v) {
            out.push_str(&format!("{pad}{k}{unit}\n"));
            matrix_lines(&rows, indent + 2, out);
        } else if let Value::Array(items) = v {
            if items.is_empty() {
                out.push_str(&format!("{pad}{k:<width$}  (none)\n"));
                continue;
            }
            out.push_str(&format!("{pad}{k}{unit}\n"));
            for (i, item) in items.iter().enumerate() {
                match item {
                    Value::Object(m) => {
                        out.push_str(&format!("{pad}  [{}]\n", i + 1));
                        table_object(m, units, indent + 4, out);
                    }
                    other => {
                        if let Some(rows) = is_matrix(other) {
                            out.push_str(&format!("{pad}  [{}]\n", i + 1));
                            matrix_lines(&rows, indent + 4, out);
                        } else {
                            out.push_str(&format!("{pad}  [{}] {}\n", i + 1, scalar_text(other)));
                        }
                    }
                }
            }
        } else if let Value::Object(m) = v {
            out.push_str(&format!("{pad}{k}\n"));
            table_object(m, units, indent + 2, out);
        } else {
            out.push_str(&format!("{pad}{k:<width$}  {}{unit}\n", scalar_text(v)));
        }
    }
}

fn matrix_lines(rows: &[&Vec<Value>], indent: usize, out: &mut String) {
    let cells: Vec<Vec<String>> = rows.iter().map(|r| r.iter().map(scalar_text).collect()).collect();
    let cols = cells.iter().map(|r| r.len()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|j| cells.iter().filter_map(|r| r.get(j)).map(|c| c.len()).max().unwrap_or(0))
        .collect();
    for r in &cells {
        let line: Vec<String> =
            r.iter().enumerate().map(|(j, c)| format!("{c:>w$}", w = widths[j])).collect();
        out.push_str(&format!("{}{}\n", " ".repeat(indent), line.join("  ")));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn json_keeps_full_precision_and_order() {
        let v = json!({ "z": 0.1 + 0.2, "a": 1.0 / 3.0 });
        let s = render(&v, Format::Json, &[]);
        assert!(s.find("\"z\"").unwrap() < s.find("\"a\"").unwrap());
        let back: Value = serde_json::from_str(&s).unwrap();
        assert_eq!(back["z"].as_f64().unwrap(), 0.1 + 0.2);
        assert_eq!(back["a"].as_f64().unwrap(), 1.0 / 3.0);
    }

    #[test]
    fn non_finite_never_passes_the_gate() {
        assert_eq!(num(1.5), json!(1.5));
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let v = json!({ "a": { "b": [num(1.0), num(x)] } });
            let e = gate(&v, "rpr x").unwrap_err().to_string();
            assert!(e.contains("a.b[1]"), "{e}");
            let mut out = Vec::new();
            assert!(emit(&v, "rpr x", Format::Json, &[], &mut out).is_err() && out.is_empty());
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
        /// Any value with a non-finite number anywhere is refused by both gates; any value
        /// of finite numbers passes.
        #[test]
        fn the_gate_refuses_any_non_finite_value(
            xs in proptest::collection::vec(proptest::num::f64::ANY, 1..12),
            k in 0usize..12,
        ) {
            let bad = xs.iter().any(|x| !x.is_finite());
            let v = json!({ "t": num(0.0), "rows": [vec_json(&xs[..xs.len() / 2]), vec_json(&xs[xs.len() / 2..])] });
            proptest::prop_assert_eq!(gate(&v, "rpr p").is_err(), bad);
            let cols: Vec<String> = (0..xs.len()).map(|i| format!("c{i}")).collect();
            proptest::prop_assert_eq!(gate_row("rpr p", &cols, &xs).is_err(), bad);
            // Replacing one entry by NaN is always caught.
            let mut ys = xs.clone();
            let i = k % ys.len();
            ys[i] = f64::NAN;
            proptest::prop_assert!(gate_row("rpr p", &cols, &ys).is_err());
            let v = json!({ "v": vec_json(&ys) });
            proptest::prop_assert!(gate(&v, "rpr p").is_err());
        }
    }

    #[test]
    fn table_shows_matrices_and_units() {
        let v = json!({ "position": [1.6, -2.0, 0.0], "T": [[1.0, 0.0], [0.0, 1.0]],
                        "solutions": [{ "branch": "d2+", "q": [1.0, 2.0] }], "singular": false });
        let s = render(&v, Format::Table, &[("position", "m")]);
        assert!(s.contains("[1.6, -2, 0]  (m)"), "{s}");
        assert!(s.contains("  1  0\n  0  1\n"), "{s}");
        assert!(s.contains("[1]") && s.contains("d2+") && s.contains("no"), "{s}");
    }

    #[test]
    fn csv_flattens_nested_keys() {
        let v = json!({ "solutions": [{ "q": [1.0], "branch": "a,b" }] });
        let s = render(&v, Format::Csv, &[]);
        assert_eq!(s, "key,value\nsolutions[0].q[0],1.0\nsolutions[0].branch,\"a,b\"\n");
    }

    #[test]
    fn numbers_for_people() {
        assert_eq!(fmt_num(1.60000000001), "1.6");
        assert_eq!(fmt_num(-0.00001), "-1.000000e-5");
        assert_eq!(fmt_num(4e-16), "0");
        assert_eq!(fmt_num(-0.0), "0");
        assert_eq!(fmt_num(2.0), "2");
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn gate() {
        use crate::output::{gate, num};
        let v = serde_json::json!({ "tau": [num(1.0), num(f64::NAN)], "J": null });
        let e = gate(&v, "rpr dynamics").unwrap_err();
        assert!(e.to_string().contains("rpr dynamics: tau[1]"), "{e}");
        assert_eq!(e.exit_code(), 2);
        assert!(gate(&serde_json::json!({ "J": null, "x": num(2.0) }), "rpr fk").is_ok());
    }

    #[test]
    fn render() {
        use crate::output::{Format, render};
        let v = serde_json::json!({ "q": [0.0, 2.0, 0.0], "det": -2.0 });
        assert_eq!(render(&v, Format::Csv, &[]), "key,value\nq[0],0.0\nq[1],2.0\nq[2],0.0\ndet,-2.0\n");
        assert!(render(&v, Format::Json, &[]).contains("\"det\": -2.0"));
    }
}
