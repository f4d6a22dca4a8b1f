//! The plain infix grammar of `rpr derive --format json`, and its reader.
//!
//! ```text
//! expr    := term (("+" | "-") term)*
//! term    := unary (("*" | "/") unary)*
//! unary   := ("-" | "+") unary | power
//! power   := atom ("^" unary)?                  right-associative, binds tighter than unary minus
//! atom    := number | name | func "(" expr ")" | "(" expr ")"
//! func    := "sin" | "cos" | "sqrt" | "sign"     sign(x) = 1, -1, or 0 at x = 0
//! number  := digits ["." digits]                no exponent: 0.00001, not 1e-5
//! name    := letter (letter | digit)*           ASCII; no underscore
//! ```
//!
//! Joint variables are `q1 … qn` (rad or m), rates `qd1 …`, accelerations `qdd1 …`;
//! `sign( )` appears only as `sign(qd<i>)`, in the Coulomb friction term `fc<i>*sign(qd<i>)`
//! (SymPy's `sign` and Mathematica's `Sign` are 0 at 0 too).
//! `-x^2` is `-(x^2)`; `^` is the power (SymPy's `sympify` reads it so by default). The
//! same text is read unchanged by SymPy (`sympify(s)`; `scripts/check-derive-sympy.py`)
//! and is meant for Mathematica's `ToExpression[s, TraditionalForm]` (not checked: no
//! Mathematica here).

use std::collections::HashMap;

use crate::coef::Coef;
use crate::poly::{Poly, Var};

/// An expression tree as read.
#[derive(Debug, Clone, PartialEq)]
pub enum Ast {
    /// A number.
    Num(Coef),
    /// A name.
    Sym(String),
    /// `a + b`.
    Add(Box<Ast>, Box<Ast>),
    /// `a - b`.
    Sub(Box<Ast>, Box<Ast>),
    /// `a * b`.
    Mul(Box<Ast>, Box<Ast>),
    /// `a / b`.
    Div(Box<Ast>, Box<Ast>),
    /// `a ^ b`.
    Pow(Box<Ast>, Box<Ast>),
    /// `-a`.
    Neg(Box<Ast>),
    /// `sin(a)`.
    Sin(Box<Ast>),
    /// `cos(a)`.
    Cos(Box<Ast>),
    /// `sqrt(a)`.
    Sqrt(Box<Ast>),
    /// `sign(a)`: 1, −1, or 0 at 0.
    Sign(Box<Ast>),
}

/// Why a text is not an expression of the grammar, or not a polynomial.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{reason} (at character {at})")]
pub struct ParseError {
    /// 0-based character position.
    pub at: usize,
    /// What is wrong.
    pub reason: String,
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn err<T>(&self, reason: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError { at: self.i, reason: reason.into() })
    }
    fn skip(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.s.get(self.i).copied()
    }
    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn expr(&mut self) -> Result<Ast, ParseError> {
        let mut a = self.term()?;
        loop {
            if self.eat(b'+') {
                a = Ast::Add(Box::new(a), Box::new(self.term()?));
            } else if self.eat(b'-') {
                a = Ast::Sub(Box::new(a), Box::new(self.term()?));
            } else {
                return Ok(a);
            }
        }
    }
    fn term(&mut self) -> Result<Ast, ParseError> {
        let mut a = self.unary()?;
        loop {
            if self.eat(b'*') {
                a = Ast::Mul(Box::new(a), Box::new(self.unary()?));
            } else if self.eat(b'/') {
                a = Ast::Div(Box::new(a), Box::new(self.unary()?));
            } else {
                return Ok(a);
            }
        }
    }
    fn unary(&mut self) -> Result<Ast, ParseError> {
        if self.eat(b'-') {
            return Ok(Ast::Neg(Box::new(self.unary()?)));
        }
        if self.eat(b'+') {
            return self.unary();
        }
        let base = self.atom()?;
        if self.eat(b'^') {
            return Ok(Ast::Pow(Box::new(base), Box::new(self.unary()?)));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Ast, ParseError> {
        match self.peek() {
            Some(b'(') => {
                self.i += 1;
                let e = self.expr()?;
                if !self.eat(b')') {
                    return self.err("expected `)`");
                }
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let start = self.i;
                while self.i < self.s.len() && (self.s[self.i].is_ascii_digit() || self.s[self.i] == b'.') {
                    self.i += 1;
                }
                let text = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
                match text.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(Ast::Num(number_coef(text, x))),
                    _ => Err(ParseError { at: start, reason: format!("`{text}` is not a number") }),
                }
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let start = self.i;
                while self.i < self.s.len() && self.s[self.i].is_ascii_alphanumeric() {
                    self.i += 1;
                }
                let name = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("").to_string();
                if self.peek() == Some(b'(') {
                    self.i += 1;
                    let arg = Box::new(self.expr()?);
                    if !self.eat(b')') {
                        return self.err("expected `)`");
                    }
                    return match name.as_str() {
                        "sin" => Ok(Ast::Sin(arg)),
                        "cos" => Ok(Ast::Cos(arg)),
                        "sqrt" => Ok(Ast::Sqrt(arg)),
                        "sign" => Ok(Ast::Sign(arg)),
                        _ => Err(ParseError {
                            at: start,
                            reason: format!("`{name}` is not a function (sin, cos, sqrt, sign)"),
                        }),
                    };
                }
                Ok(Ast::Sym(name))
            }
            Some(c) => self.err(format!("unexpected `{}`", c as char)),
            None => self.err("unexpected end of expression"),
        }
    }
}

/// A decimal literal as an exact rational when it has few digits (`0.8` → 4/5), else a float.
fn number_coef(text: &str, x: f64) -> Coef {
    let (int, frac) = text.split_once('.').unwrap_or((text, ""));
    if int.len() + frac.len() <= 18 {
        let digits = format!("{int}{frac}");
        if let Ok(n) = digits.parse::<i128>() {
            return Coef::rat(n, 10i128.pow(frac.len() as u32));
        }
    }
    Coef::Float(x)
}

/// Reads an expression of the grammar.
///
/// ```
/// let e = rpr_sym::parse("-(m2 + m3)*g*cos(q1)").unwrap();
/// let vars = std::collections::HashMap::from([("m2", 1.0), ("m3", 2.0), ("g", 9.81), ("q1", 0.0)]);
/// assert!((rpr_sym::parse::eval(&e, &|n| vars.get(n).copied()).unwrap() + 3.0 * 9.81).abs() < 1e-12);
/// ```
pub fn parse(text: &str) -> Result<Ast, ParseError> {
    let mut p = Parser { s: text.as_bytes(), i: 0 };
    let e = p.expr()?;
    if p.peek().is_some() {
        return p.err("unexpected text after the expression");
    }
    Ok(e)
}

/// The value of an expression, with `vars` giving each name's value; `None` names the
/// first unknown name as an error.
pub fn eval(e: &Ast, vars: &dyn Fn(&str) -> Option<f64>) -> Result<f64, String> {
    let r = |a: &Ast| eval(a, vars);
    Ok(match e {
        Ast::Num(c) => c.to_f64(),
        Ast::Sym(n) => vars(n).ok_or_else(|| format!("unknown name `{n}`"))?,
        Ast::Add(a, b) => r(a)? + r(b)?,
        Ast::Sub(a, b) => r(a)? - r(b)?,
        Ast::Mul(a, b) => r(a)? * r(b)?,
        Ast::Div(a, b) => r(a)? / r(b)?,
        Ast::Pow(a, b) => r(a)?.powf(r(b)?),
        Ast::Neg(a) => -r(a)?,
        Ast::Sin(a) => r(a)?.sin(),
        Ast::Cos(a) => r(a)?.cos(),
        Ast::Sqrt(a) => r(a)?.sqrt(),
        Ast::Sign(a) => rpr_dh::Friction::sign(r(a)?),
    })
}

/// What a name stands for when an expression is turned into a [`Poly`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Meaning {
    /// A polynomial variable (a parameter, a prismatic position, a rate …).
    Var(Var),
    /// The angle of revolute joint `i`: allowed only inside `sin( )` and `cos( )`.
    Angle(u32),
}

/// Turns an expression into a canonical polynomial: `sin` and `cos` of integer
/// combinations of joint angles (plus a constant) are expanded by the angle-sum formulas;
/// `sign( )` only of a joint rate (`sign(qd2)` is [`Var::Sign`]); division only by
/// numbers, powers only by non-negative integers, no `sqrt`.
pub fn to_poly(e: &Ast, names: &HashMap<String, Meaning>) -> Result<Poly, String> {
    let r = |a: &Ast| to_poly(a, names);
    Ok(match e {
        Ast::Num(c) => Poly::constant(*c),
        Ast::Sym(n) => match names.get(n) {
            Some(Meaning::Var(v)) => Poly::var(*v),
            Some(Meaning::Angle(_)) => {
                return Err(format!("the angle `{n}` appears outside sin( ) or cos( )"));
            }
            None => return Err(format!("unknown name `{n}`")),
        },
        Ast::Add(a, b) => r(a)?.add(&r(b)?),
        Ast::Sub(a, b) => r(a)?.sub(&r(b)?),
        Ast::Mul(a, b) => r(a)?.mul(&r(b)?),
        Ast::Div(a, b) => {
            let d = r(b)?.as_constant().filter(|c| !c.is_zero());
            match d {
                Some(d) => r(a)?.scale(Coef::ONE.div(d)),
                None => return Err("division by something that is not a nonzero number".into()),
            }
        }
        Ast::Pow(a, b) => match r(b)?.as_constant() {
            Some(Coef::Rat(k, 1)) if (0..=64).contains(&k) => r(a)?.pow(k as u32),
            _ => return Err("a power that is not a whole number from 0 to 64".into()),
        },
        Ast::Neg(a) => r(a)?.neg(),
        Ast::Sin(a) | Ast::Cos(a) => {
            let (ks, c) =
                linear(a, names).ok_or("sin( ) and cos( ) take integer combinations of joint angles")?;
            let (sp, cp) = trig_of_sum(&ks, c);
            if matches!(e, Ast::Sin(_)) { sp } else { cp }
        }
        Ast::Sqrt(_) => return Err("sqrt( ) is not a polynomial".into()),
        Ast::Sign(a) => {
            let p = r(a)?;
            let rate = match p.terms().collect::<Vec<_>>().as_slice() {
                [(m, c)] if c.is_one() => match m.as_slice() {
                    [(Var::Vel(i), 1)] => Some(*i),
                    _ => None,
                },
                _ => None,
            };
            match rate {
                Some(i) => Poly::var(Var::Sign(i)),
                None => return Err("sign( ) takes a joint rate (sign(qd1))".into()),
            }
        }
    })
}

/// `a` as `Σ k_j q_j + c` over revolute angles, with integer `k_j`.
fn linear(a: &Ast, names: &HashMap<String, Meaning>) -> Option<(Vec<(u32, i64)>, f64)> {
    let add = |x: (Vec<(u32, i64)>, f64), y: (Vec<(u32, i64)>, f64), s: i64| {
        let mut ks = x.0;
        for (j, k) in y.0 {
            match ks.iter_mut().find(|(i, _)| *i == j) {
                Some(e) => e.1 += s * k,
                None => ks.push((j, s * k)),
            }
        }
        ks.retain(|(_, k)| *k != 0);
        (ks, x.1 + s as f64 * y.1)
    };
    match a {
        Ast::Num(c) => Some((Vec::new(), c.to_f64())),
        Ast::Sym(n) => match names.get(n)? {
            Meaning::Angle(j) => Some((vec![(*j, 1)], 0.0)),
            Meaning::Var(_) => None,
        },
        Ast::Add(x, y) => Some(add(linear(x, names)?, linear(y, names)?, 1)),
        Ast::Sub(x, y) => Some(add(linear(x, names)?, linear(y, names)?, -1)),
        Ast::Neg(x) => Some(add((Vec::new(), 0.0), linear(x, names)?, -1)),
        Ast::Div(x, y) => {
            let (lx, ly) = (linear(x, names)?, linear(y, names)?);
            if !lx.0.is_empty() || !ly.0.is_empty() || ly.1 == 0.0 {
                return None;
            }
            Some((Vec::new(), lx.1 / ly.1))
        }
        Ast::Mul(x, y) => {
            let (lx, ly) = (linear(x, names)?, linear(y, names)?);
            let (k, l) = if lx.0.is_empty() {
                (lx.1, ly)
            } else if ly.0.is_empty() {
                (ly.1, lx)
            } else {
                return None;
            };
            if k.fract() != 0.0 {
                return None;
            }
            let ks = l.0.iter().map(|(j, m)| (*j, m * k as i64)).filter(|(_, m)| *m != 0).collect();
            Some((ks, l.1 * k))
        }
        _ => None,
    }
}

/// `(sin, cos)` of `Σ k_j q_j + c` as canonical polynomials in `s_j`, `c_j`.
pub fn trig_of_sum(ks: &[(u32, i64)], c: f64) -> (Poly, Poly) {
    let (sc, cc) = crate::exact_sin_cos(c);
    let mut s = Poly::constant(sc);
    let mut co = Poly::constant(cc);
    for &(j, k) in ks {
        let (sk, ck) = multiple_angle(j, k);
        // sin(A + B) = sA cB + cA sB; cos(A + B) = cA cB − sA sB
        let ns = s.mul(&ck).add(&co.mul(&sk));
        let nc = co.mul(&ck).sub(&s.mul(&sk));
        s = ns;
        co = nc;
    }
    (s, co)
}

/// `(sin k q_j, cos k q_j)`.
fn multiple_angle(j: u32, k: i64) -> (Poly, Poly) {
    let (s1, c1) = (Poly::var(Var::Sin(j)), Poly::var(Var::Cos(j)));
    let (mut s, mut c) = (Poly::zero(), Poly::one());
    for _ in 0..k.unsigned_abs() {
        let ns = s.mul(&c1).add(&c.mul(&s1));
        let nc = c.mul(&c1).sub(&s.mul(&s1));
        s = ns;
        c = nc;
    }
    if k < 0 { (s.neg(), c) } else { (s, c) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grammar_precedence() {
        let v = |n: &str| match n {
            "x" => Some(3.0),
            _ => None,
        };
        assert_eq!(eval(&parse("-x^2").unwrap(), &v).unwrap(), -9.0);
        assert_eq!(eval(&parse("2^3^2").unwrap(), &v).unwrap(), 512.0);
        assert_eq!(eval(&parse("1 - 2 - 3").unwrap(), &v).unwrap(), -4.0);
        assert_eq!(eval(&parse("12/2/3").unwrap(), &v).unwrap(), 2.0);
        assert_eq!(eval(&parse("x*-1").unwrap(), &v).unwrap(), -3.0);
        assert_eq!(eval(&parse("2*sign(x - 5)").unwrap(), &v).unwrap(), -2.0);
        assert_eq!(eval(&parse("sign(x - 3)").unwrap(), &v).unwrap(), 0.0);
        assert_eq!(eval(&parse("sign(x)").unwrap(), &v).unwrap(), 1.0);
        assert!(parse("x +").is_err());
        assert!(parse("foo(x)").is_err());
        assert!(parse("x_1").is_err());
        assert!(parse("1e-5").is_err());
    }

    #[test]
    fn trig_of_sums_expand_canonically() {
        let names =
            HashMap::from([("q1".to_string(), Meaning::Angle(0)), ("q3".to_string(), Meaning::Angle(2))]);
        let a = to_poly(&parse("cos(q1 + q3)").unwrap(), &names).unwrap();
        let b = to_poly(&parse("cos(q1)*cos(q3) - sin(q1)*sin(q3)").unwrap(), &names).unwrap();
        assert_eq!(a, b);
        let two = to_poly(&parse("sin(2*q1) - 2*sin(q1)*cos(q1)").unwrap(), &names).unwrap();
        assert!(two.is_zero());
        let shifted =
            to_poly(&parse("cos(q1 + 3.14159265358979323846/2) + sin(q1)").unwrap(), &names).unwrap();
        assert!(shifted.is_zero(), "{shifted:?}");
    }

    #[test]
    fn sign_of_a_rate_is_its_variable() {
        let names = HashMap::from([
            ("qd2".to_string(), Meaning::Var(Var::Vel(1))),
            ("fc2".to_string(), Meaning::Var(Var::Param(0))),
            ("q1".to_string(), Meaning::Angle(0)),
        ]);
        let p = to_poly(&parse("fc2*sign(qd2)").unwrap(), &names).unwrap();
        assert_eq!(p, Poly::var(Var::Param(0)).mul(&Poly::var(Var::Sign(1))));
        for bad in ["sign(q1)", "sign(2*qd2)", "sign(fc2)", "sign(qd2 + 1)"] {
            assert!(to_poly(&parse(bad).unwrap(), &names).is_err(), "{bad}");
        }
        assert!(parse("signum(qd2)").is_err());
    }
}
