//! Polynomials over exact or float coefficients in the variables of a serial chain:
//! parameters, `cos q_i` and `sin q_i` of revolute joints, prismatic positions `q_i`,
//! rates `qd_i`, accelerations `qdd_i` and the signs `sign(qd_i)` of the Coulomb friction.
//!
//! Every polynomial is kept in the canonical form of the ring
//! `R[c_i, s_i]/(s_i² + c_i² − 1)`: no `s_i` appears with an exponent above one
//! (`s_i² → 1 − c_i²` is applied at every product). Two trigonometric polynomials are equal
//! as functions exactly when their canonical forms are equal, so `is_zero` and `==` are
//! symbolic identities, not numerical tests.

use std::collections::BTreeMap;

use crate::coef::Coef;

/// One variable. The order (parameters first, then joint quantities) is the print order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Var {
    /// Parameter `k` of the [`crate::Params`] table.
    Param(u32),
    /// The position `q_i` of prismatic joint `i` (0-based), m.
    Pos(u32),
    /// `sin q_i` of revolute joint `i`.
    Sin(u32),
    /// `cos q_i` of revolute joint `i`.
    Cos(u32),
    /// The rate `qd_i`.
    Vel(u32),
    /// The acceleration `qdd_i`.
    Acc(u32),
    /// `sign(qd_i)` (1, −1, or 0 at `qd_i = 0`), the factor of joint `i`'s Coulomb
    /// friction. An independent variable of the algebra: it only ever multiplies a
    /// parameter (`fc_i sign(qd_i)`), and it is not a function of `q` (`diff_q` leaves it).
    Sign(u32),
}

/// A product of variables with positive exponents, sorted by variable.
pub type Mono = Vec<(Var, u32)>;

/// A polynomial: monomials with their nonzero coefficients.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Poly {
    terms: BTreeMap<Mono, Coef>,
}

/// The product of two monomials.
pub fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            std::cmp::Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                out.push((a[i].0, a[i].1 + b[j].1));
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

/// The exponent of `v` in `m`.
pub fn mono_exp(m: &Mono, v: Var) -> u32 {
    m.iter().find(|(w, _)| *w == v).map_or(0, |(_, e)| *e)
}

/// `m` with the exponent of `v` changed by `delta` (the result must stay non-negative).
pub fn mono_shift(m: &Mono, v: Var, delta: i32) -> Mono {
    let mut out: Mono = m.clone();
    match out.iter().position(|(w, _)| *w == v) {
        Some(k) => {
            let e = out[k].1 as i32 + delta;
            if e == 0 {
                out.remove(k);
            } else {
                out[k].1 = e as u32;
            }
        }
        None => {
            if delta > 0 {
                out.push((v, delta as u32));
                out.sort_by_key(|(w, _)| *w);
            }
        }
    }
    out
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// A constant.
    pub fn constant(c: Coef) -> Poly {
        let mut p = Poly::zero();
        p.add_term(Vec::new(), c);
        p
    }

    /// The constant one.
    pub fn one() -> Poly {
        Poly::constant(Coef::ONE)
    }

    /// A single variable.
    pub fn var(v: Var) -> Poly {
        let mut p = Poly::zero();
        p.add_term(vec![(v, 1)], Coef::ONE);
        p
    }

    /// The terms, in canonical order.
    pub fn terms(&self) -> impl Iterator<Item = (&Mono, Coef)> {
        self.terms.iter().map(|(m, c)| (m, *c))
    }

    /// The number of terms.
    #[allow(clippy::len_without_is_empty)] // `is_zero` is the empty test
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value when the polynomial is a constant.
    pub fn as_constant(&self) -> Option<Coef> {
        match self.terms.len() {
            0 => Some(Coef::ZERO),
            1 => self.terms.get(&Vec::new()).copied(),
            _ => None,
        }
    }

    /// Adds `c · m` (reducing `s_i² → 1 − c_i²`).
    pub fn add_term(&mut self, m: Mono, c: Coef) {
        if c.is_zero() {
            return;
        }
        if let Some(&(v, e)) = m.iter().find(|(v, e)| matches!(v, Var::Sin(_)) && *e >= 2) {
            let Var::Sin(j) = v else { unreachable!("matched a sine") };
            let base = mono_shift(&m, v, -2);
            let _ = e;
            self.add_term(base.clone(), c);
            self.add_term(mono_shift(&base, Var::Cos(j), 2), c.neg());
            return;
        }
        match self.terms.get_mut(&m) {
            Some(old) => {
                let s = old.add(c);
                if s.is_zero() {
                    self.terms.remove(&m);
                } else {
                    *old = s;
                }
            }
            None => {
                self.terms.insert(m, c);
            }
        }
    }

    /// `self + o`.
    pub fn add(&self, o: &Poly) -> Poly {
        let mut r = self.clone();
        r.add_assign(o);
        r
    }

    /// `self += o`.
    pub fn add_assign(&mut self, o: &Poly) {
        for (m, c) in &o.terms {
            self.add_term(m.clone(), *c);
        }
    }

    /// `self += k · o`.
    pub fn add_scaled(&mut self, o: &Poly, k: Coef) {
        for (m, c) in &o.terms {
            self.add_term(m.clone(), c.mul(k));
        }
    }

    /// `self - o`.
    pub fn sub(&self, o: &Poly) -> Poly {
        let mut r = self.clone();
        r.add_scaled(o, Coef::MINUS_ONE);
        r
    }

    /// `-self`.
    pub fn neg(&self) -> Poly {
        self.scale(Coef::MINUS_ONE)
    }

    /// `k · self`.
    pub fn scale(&self, k: Coef) -> Poly {
        let mut r = Poly::zero();
        r.add_scaled(self, k);
        r
    }

    /// `self · o`.
    pub fn mul(&self, o: &Poly) -> Poly {
        let mut r = Poly::zero();
        for (a, ca) in &self.terms {
            for (b, cb) in &o.terms {
                r.add_term(mono_mul(a, b), ca.mul(*cb));
            }
        }
        r
    }

    /// `self ^ k`.
    pub fn pow(&self, k: u32) -> Poly {
        let mut r = Poly::one();
        for _ in 0..k {
            r = r.mul(self);
        }
        r
    }

    /// `∂self/∂q_j` for joint `j` (revolute: `∂c = −s`, `∂s = c`; prismatic: `∂q = 1`).
    pub fn diff_q(&self, j: u32) -> Poly {
        let mut r = Poly::zero();
        for (m, c) in &self.terms {
            for &(v, e) in m {
                let (dv, sign) = match v {
                    Var::Cos(k) if k == j => (Some(Var::Sin(j)), Coef::MINUS_ONE),
                    Var::Sin(k) if k == j => (Some(Var::Cos(j)), Coef::ONE),
                    Var::Pos(k) if k == j => (None, Coef::ONE),
                    _ => continue,
                };
                let base = mono_shift(m, v, -1);
                let mono = match dv {
                    Some(w) => mono_mul(&base, &vec![(w, 1)]),
                    None => base,
                };
                r.add_term(mono, c.mul(sign).mul(Coef::int(e as i64)));
            }
        }
        r
    }

    /// `∂self/∂v` for a variable that is not a joint angle (a rate, an acceleration, a
    /// parameter).
    pub fn diff_var(&self, v: Var) -> Poly {
        let mut r = Poly::zero();
        for (m, c) in &self.terms {
            let e = mono_exp(m, v);
            if e > 0 {
                r.add_term(mono_shift(m, v, -1), c.mul(Coef::int(e as i64)));
            }
        }
        r
    }

    /// Replaces every variable `v` for which `f(v)` is `Some(x)` by the number `x`.
    pub fn substitute(&self, f: &dyn Fn(Var) -> Option<Coef>) -> Poly {
        let mut r = Poly::zero();
        for (m, c) in &self.terms {
            let mut k = *c;
            let mut rest = Vec::with_capacity(m.len());
            for &(v, e) in m {
                match f(v) {
                    Some(x) => k = k.mul(x.powi(e)),
                    None => rest.push((v, e)),
                }
            }
            r.add_term(rest, k);
        }
        r
    }

    /// The value, with `f` giving every variable's value.
    pub fn eval(&self, f: &dyn Fn(Var) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(m, c)| m.iter().fold(c.to_f64(), |acc, &(v, e)| acc * f(v).powi(e as i32)))
            .sum()
    }

    /// True when some term contains a variable for which `pred` holds.
    pub fn mentions(&self, pred: &dyn Fn(Var) -> bool) -> bool {
        self.terms.keys().any(|m| m.iter().any(|(v, _)| pred(*v)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pythagoras_is_one_and_derivatives_are_exact() {
        let c = Poly::var(Var::Cos(0));
        let s = Poly::var(Var::Sin(0));
        assert_eq!(c.mul(&c).add(&s.mul(&s)), Poly::one());
        // d/dq (s c) = c² − s² = 2c² − 1
        let d = s.mul(&c).diff_q(0);
        let want = c.mul(&c).scale(Coef::int(2)).sub(&Poly::one());
        assert_eq!(d, want);
        assert!(s.pow(3).sub(&s.sub(&s.mul(&c.pow(2)))).is_zero());
    }
}
