//! Output for people (`--format table`) and programs (`--format json|csv`).
//!
//! Every command builds one [`serde_json::Value`] with the documented keys;
//! [`emit`] prints it in the chosen format. JSON numbers are full-precision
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

/// A JSON number from an `f64`; NaN and infinities (which JSON lacks) become `null`.
pub fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map(Value::Number).unwrap_or(Value::Null)
}

/// A JSON array of numbers.
pub fn vec_json(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| num(x)).collect())
}

/// A JSON matrix (array of rows) from a row-major closure.
pub fn mat_json(rows: usize, cols: usize, at: impl Fn(usize, usize) -> f64) -> Value {
    Value::Array((0..rows).map(|i| Value::Array((0..cols).map(|j| num(at(i, j))).collect())).collect())
}

/// A 4x4 homogeneous transform as a JSON matrix.
pub fn iso_json(t: &nalgebra::Isometry3<f64>) -> Value {
    let m = t.to_homogeneous();
    mat_json(4, 4, |i, j| m[(i, j)])
}

/// Prints `value` to `out` in `format`. `units` maps top-level keys to the unit shown
/// in tables (e.g. `("position", "m")`).
pub fn emit(value: &Value, format: Format, units: &[(&str, &str)], out: &mut dyn Write) -> Result<()> {
    let text = render(value, format, units);
    out.write_all(text.as_bytes()).map_err(CliError::output)?;
    out.flush().map_err(CliError::output)
}

/// [`emit`] into a string.
///
/// ```
/// use rpr_cli::output::{render, Format};
/// let v = serde_json::json!({ "q": [0.0, 2.0, 0.0], "det": -2.0 });
/// assert_eq!(render(&v, Format::Csv, &[]), "key,value\nq[0],0.0\nq[1],2.0\nq[2],0.0\ndet,-2.0\n");
/// assert!(render(&v, Format::Json, &[]).contains("\"det\": -2.0"));
/// ```
pub fn render(value: &Value, format: Format, units: &[(&str, &str)]) -> String {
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
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// A number for people: 6 decimals, trailing zeros trimmed, `-0` shown as `0`.
pub fn fmt_num(x: f64) -> String {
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
    fn non_finite_is_null() {
        assert_eq!(num(f64::NAN), Value::Null);
        assert_eq!(num(1.5), json!(1.5));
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
