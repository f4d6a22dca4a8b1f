//! Symbols and units as a textbook prints them, for the report's page text (headings,
//! tables, captions): `theta1` as θ₁, its rate as θ̇₁, `m/s^2` as m/s².
//!
//! The command-line tables and CSV keep the ASCII forms (they are read by programs and
//! typed by people); only what the report shows a reader goes through here.

/// Greek letter names and their letters (lower case).
const GREEK: [(&str, char); 24] = [
    ("alpha", 'α'),
    ("beta", 'β'),
    ("gamma", 'γ'),
    ("delta", 'δ'),
    ("epsilon", 'ε'),
    ("zeta", 'ζ'),
    ("eta", 'η'),
    ("theta", 'θ'),
    ("iota", 'ι'),
    ("kappa", 'κ'),
    ("lambda", 'λ'),
    ("mu", 'μ'),
    ("nu", 'ν'),
    ("xi", 'ξ'),
    ("omicron", 'ο'),
    ("pi", 'π'),
    ("rho", 'ρ'),
    ("sigma", 'σ'),
    ("tau", 'τ'),
    ("upsilon", 'υ'),
    ("phi", 'φ'),
    ("chi", 'χ'),
    ("psi", 'ψ'),
    ("omega", 'ω'),
];

// Digits as subscripts: one definition, shared with the arm drawings' labels.
use crate::svg::arm::subscript;

/// A joint or quantity name as a symbol: a Greek letter name or one Latin letter, then
/// digits (an optional `_` between), becomes the letter with a subscript; any other name is
/// returned as it is (a joint called `shoulder` stays `shoulder`).
pub fn symbol(name: &str) -> String {
    as_symbol(name).unwrap_or_else(|| name.to_string())
}

fn as_symbol(name: &str) -> Option<String> {
    let split = name.find(|c: char| c.is_ascii_digit() || c == '_').unwrap_or(name.len());
    let (head, tail) = name.split_at(split);
    let digits = tail.strip_prefix('_').unwrap_or(tail);
    if !digits.chars().all(|c| c.is_ascii_digit()) || (tail.starts_with('_') && digits.is_empty()) {
        return None;
    }
    let letter = match GREEK.iter().find(|(n, _)| *n == head) {
        Some((_, g)) => g.to_string(),
        None if head.len() == 1 && head.chars().all(|c| c.is_ascii_alphabetic()) => head.to_string(),
        None => return None,
    };
    Some(letter + &subscript(digits))
}

/// The time derivative of order 1 or 2 of a named joint variable: θ̇₁, d̈₂ (a dot or two
/// over the letter); a name that is not a symbol becomes "d/dt name" or "d²/dt² name".
pub fn rate(name: &str, order: usize) -> String {
    let mark = if order >= 2 { '\u{308}' } else { '\u{307}' };
    match as_symbol(name) {
        Some(s) => {
            let mut chars = s.chars();
            let first = chars.next().map(String::from).unwrap_or_default();
            format!("{first}{mark}{}", chars.as_str())
        }
        None if order >= 2 => format!("d²/dt² {name}"),
        None => format!("d/dt {name}"),
    }
}

/// A unit as printed: powers as superscripts ("rad/s^2" → "rad/s²", "kg m^2" → "kg m²").
pub fn unit(u: &str) -> String {
    u.replace("^-1", "⁻¹").replace("^2", "²").replace("^3", "³")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_are_not_symbols_stay_as_they_are() {
        for n in ["thetaX", "theta1a", "ab1", "1", "", "_1", "q_"] {
            assert_eq!(symbol(n), n);
        }
        assert_eq!(symbol("theta"), "θ");
        assert_eq!(rate("q", 1), "q\u{307}");
        assert_eq!(rate("tau3", 2), "τ\u{308}₃");
        assert_eq!(subscript("x9"), "x₉");
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn symbol() {
        use crate::report::typeset::symbol;
        assert_eq!(symbol("theta1"), "θ₁");
        assert_eq!(symbol("d2"), "d₂");
        assert_eq!(symbol("q_10"), "q₁₀");
        assert_eq!(symbol("phi"), "φ");
        assert_eq!(symbol("shoulder"), "shoulder");
    }

    #[test]
    fn rate() {
        use crate::report::typeset::rate;
        assert_eq!(rate("theta1", 1), "θ\u{307}₁");
        assert_eq!(rate("d2", 2), "d\u{308}₂");
        assert_eq!(rate("elbow", 1), "d/dt elbow");
    }

    #[test]
    fn unit() {
        assert_eq!(crate::report::typeset::unit("m/s^2"), "m/s²");
        assert_eq!(crate::report::typeset::unit("N m"), "N m");
    }
}
