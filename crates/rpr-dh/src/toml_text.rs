//! Helpers for TOML file readers (used by rpr-dh's robot files and rpr-traj's scenario
//! files): positions as line and column, and the TOML reader's messages in the file's words.

/// A number in a robot or scenario file: a TOML number, or a string expression for
/// [`crate::parse_angle`] / [`crate::parse_number`]. (Its serde name appears in the TOML
/// reader's messages; [`NUMBER_OR_EXPRESSION`] turns that into the user's words.)
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(untagged)]
pub enum RawNum {
    /// A TOML integer or float.
    Num(f64),
    /// A string expression such as `"pi/2"`.
    Text(String),
}

/// The TOML reader's message for a value that failed to deserialise as a number or a
/// string expression, in the user's words.
pub const NUMBER_OR_EXPRESSION: (&str, &str) = (
    "data did not match any variant of untagged enum RawNum",
    "expected a number or a string expression such as \"pi/2\"",
);

/// 1-based (line, column) of a byte offset in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text.as_bytes()[..offset];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    let column = String::from_utf8_lossy(&before[line_start..]).chars().count() + 1;
    (line, column)
}

/// The TOML reader's message in the file's words: each (serde's name, the user's words) pair
/// of `words` is replaced, and the key whose value is at `offset`
/// (`key = value` on that line, or inside an inline table) is named when the message does not.
pub fn plain_message(text: &str, offset: usize, message: &str, words: &[(&str, &str)]) -> String {
    let mut m = message.trim().to_string();
    for (from, to) in words {
        m = m.replace(from, to);
    }
    let before = text.get(..offset.min(text.len())).unwrap_or("");
    let line = before.rsplit('\n').next().unwrap_or("");
    let key = line
        .trim_end()
        .strip_suffix('=')
        .map(|k| {
            let k = k.trim_end();
            // The char after the last one that cannot be in a bare key (a byte index on a char boundary).
            let start = k
                .char_indices()
                .rev()
                .find(|&(_, c)| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
                .map_or(0, |(p, c)| p + c.len_utf8());
            &k[start..]
        })
        .filter(|k| !k.is_empty());
    match key {
        Some(k) if !m.contains(&format!("`{k}`")) => format!("field `{k}`: {m}"),
        _ => m,
    }
}
