//! Printing as a textbook would: angle sums collapsed, like terms collected, common factors
//! pulled out; rendered as LaTeX, as the plain infix grammar of [`crate::parse`](mod@crate::parse), or as
//! Rust.
//!
//! # Simplification
//!
//! 1. **Angle sums.** `c_A c_B − s_A s_B → c_{A+B}`, `c_A c_B + s_A s_B → c_{A−B}`,
//!    `s_A c_B ± c_A s_B → s_{A±B}` (pairs of terms with the same rest and equal or
//!    opposite coefficients), repeated until nothing changes: `c1 c3 − s1 s3` prints as
//!    `c13`, `cos(q1 + q3)`.
//! 2. **Factoring**, recursively: the common monomial and numeric content; then grouping by
//!    the rates and accelerations (for `V` and `tau`); then by the dynamic parameters
//!    (masses, inertias), merging a group whose geometric factor is contained in another's
//!    (`m2 (l1² + d2²) + m3 (l1² + d2² + …)` → `(m2 + m3)(l1² + d2²) + m3 (…)`); then by the
//!    joint-position part.
//!
//! Nothing here changes a value: the tests evaluate the printed text against the
//! canonical polynomial.

use std::collections::BTreeMap;

use rpr_dh::JointKind;

use crate::coef::Coef;
use crate::model::SymRobot;
use crate::poly::{Poly, Var};
use crate::symbols::ParamKind;

/// An angle `Σ k_j q_j` (revolute joints, 0-based), sorted by joint, nonzero `k`.
pub type Angle = Vec<(u32, i32)>;

/// A printable factor.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Atom {
    /// A dynamic parameter (mass, inertia).
    Dyn(u32),
    /// Gravity.
    Grav(u32),
    /// A length.
    Len(u32),
    /// Prismatic position.
    Pos(u32),
    /// `cos` of an angle.
    Cos(Angle),
    /// `sin` of an angle.
    Sin(Angle),
    /// Rate.
    Vel(u32),
    /// Acceleration.
    Acc(u32),
    /// `sign(qd_i)` (Coulomb friction): grouped with the rates.
    Sign(u32),
}

impl Atom {
    fn is_dyn(&self) -> bool {
        matches!(self, Atom::Dyn(_))
    }
    fn is_rate(&self) -> bool {
        matches!(self, Atom::Vel(_) | Atom::Acc(_) | Atom::Sign(_))
    }
    fn is_joint(&self) -> bool {
        matches!(self, Atom::Pos(_) | Atom::Cos(_) | Atom::Sin(_))
    }
}

/// A product of atoms with exponents, sorted.
pub type AMono = Vec<(Atom, u32)>;

/// A coefficient times a monomial.
pub type Term = (Coef, AMono);

/// A factored expression: `coef · mono · Π factors`, or a sum of such.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// `coef · mono · Π factors` (each factor a [`Expr::Sum`]).
    Prod(Coef, AMono, Vec<Expr>),
    /// A sum of two or more products.
    Sum(Vec<Expr>),
}

fn amono_mul(a: &AMono, b: &AMono) -> AMono {
    let mut m: BTreeMap<Atom, u32> = BTreeMap::new();
    for (x, e) in a.iter().chain(b.iter()) {
        *m.entry(x.clone()).or_insert(0) += e;
    }
    m.into_iter().collect()
}

/// `a / b` when `b` divides `a`.
fn amono_div(a: &AMono, b: &AMono) -> Option<AMono> {
    let mut m: BTreeMap<Atom, u32> = a.iter().cloned().collect();
    for (x, e) in b {
        let have = m.get_mut(x)?;
        if *have < *e {
            return None;
        }
        *have -= e;
        if *have == 0 {
            m.remove(x);
        }
    }
    Some(m.into_iter().collect())
}

fn angle_combine(a: &Angle, b: &Angle, sign: i32) -> Angle {
    let mut m: BTreeMap<u32, i32> = a.iter().copied().collect();
    for &(j, k) in b {
        *m.entry(j).or_insert(0) += sign * k;
    }
    m.into_iter().filter(|(_, k)| *k != 0).collect()
}

/// `(angle with first coefficient positive, true when it was negated)`.
fn angle_normal(a: Angle) -> (Angle, bool) {
    if a.first().is_some_and(|(_, k)| *k < 0) {
        (a.into_iter().map(|(j, k)| (j, -k)).collect(), true)
    } else {
        (a, false)
    }
}

fn disjoint(a: &Angle, b: &Angle) -> bool {
    a.iter().all(|(j, _)| b.iter().all(|(i, _)| i != j))
}

/// Undoes the canonical `s² → 1 − c²` where it shortens: `k X − k X c_i²` → `k X s_i²`.
pub fn sines_back(mut terms: BTreeMap<AMono, Coef>) -> BTreeMap<AMono, Coef> {
    loop {
        let mut found: Vec<(AMono, AMono, AMono, Coef)> = Vec::new();
        let mut used: std::collections::HashSet<AMono> = std::collections::HashSet::new();
        for (m, &c) in &terms {
            if used.contains(m) {
                continue;
            }
            for (a, e) in m {
                let Atom::Cos(ang) = a else { continue };
                if *e < 2 || ang.len() != 1 {
                    continue;
                }
                let Some(base) = amono_div(m, &vec![(a.clone(), 2)]) else { continue };
                if used.contains(&base) || !terms.get(&base).is_some_and(|cb| cb.same(c.neg())) {
                    continue;
                }
                let new = amono_mul(&base, &vec![(Atom::Sin(ang.clone()), 2)]);
                used.insert(m.clone());
                used.insert(base.clone());
                found.push((m.clone(), base, new, c.neg()));
                break;
            }
        }
        if found.is_empty() {
            return terms;
        }
        for (t, u, new, k) in found {
            terms.remove(&t);
            terms.remove(&u);
            let e = terms.entry(new.clone()).or_insert(Coef::ZERO);
            *e = e.add(k);
            if e.is_zero() {
                terms.remove(&new);
            }
        }
    }
}

/// Collapses angle sums (see the module docs) in a term map: passes over all terms, each
/// pass replacing every disjoint matching pair it finds, until a pass finds none.
pub fn collapse(mut terms: BTreeMap<AMono, Coef>) -> BTreeMap<AMono, Coef> {
    loop {
        let mut used: std::collections::HashSet<AMono> = std::collections::HashSet::new();
        let mut replace: Vec<(AMono, AMono, AMono, Coef)> = Vec::new();
        for (m, &c) in &terms {
            if used.contains(m) {
                continue;
            }
            if let Some((u, new, k)) = pair_of(&terms, m, c, &used) {
                used.insert(m.clone());
                used.insert(u.clone());
                replace.push((m.clone(), u, new, k));
            }
        }
        if replace.is_empty() {
            return terms;
        }
        for (t, u, new, k) in replace {
            terms.remove(&t);
            terms.remove(&u);
            let e = terms.entry(new.clone()).or_insert(Coef::ZERO);
            *e = e.add(k);
            if e.is_zero() {
                terms.remove(&new);
            }
        }
    }
}

/// The partner of term `c · m` for an angle-sum collapse, if there is one: (partner,
/// collapsed monomial, its coefficient).
fn pair_of(
    terms: &BTreeMap<AMono, Coef>,
    m: &AMono,
    c: Coef,
    used: &std::collections::HashSet<AMono>,
) -> Option<(AMono, AMono, Coef)> {
    let trig: Vec<&Atom> =
        m.iter().map(|(a, _)| a).filter(|a| matches!(a, Atom::Cos(_) | Atom::Sin(_))).collect();
    for x in &trig {
        for y in &trig {
            if x == y {
                continue;
            }
            let (a, b) = match (x, y) {
                (Atom::Cos(a), Atom::Cos(b)) if a < b => (a, b),
                (Atom::Sin(a), Atom::Cos(b)) => (a, b),
                _ => continue,
            };
            if !disjoint(a, b) {
                continue;
            }
            let pair: AMono = vec![((*x).clone(), 1), ((*y).clone(), 1)];
            let Some(rest) = amono_div(m, &amono_mul(&pair, &Vec::new())) else { continue };
            let (partner_atoms, sum_is_cos) = match x {
                Atom::Cos(_) => (vec![(Atom::Sin(a.clone()), 1), (Atom::Sin(b.clone()), 1)], true),
                _ => (vec![(Atom::Cos(a.clone()), 1), (Atom::Sin(b.clone()), 1)], false),
            };
            let partner = amono_mul(&rest, &partner_atoms);
            if used.contains(&partner) || &partner == m {
                continue;
            }
            let Some(&cu) = terms.get(&partner) else { continue };
            // cos: cAcB − sAsB = c(A+B), cAcB + sAsB = c(A−B)
            // sin: sAcB + cAsB = s(A+B), sAcB − cAsB = s(A−B)
            let plus = if sum_is_cos { cu.same(c.neg()) } else { cu.same(c) };
            let minus = if sum_is_cos { cu.same(c) } else { cu.same(c.neg()) };
            if !(plus || minus) {
                continue;
            }
            let angle = angle_combine(a, b, if plus { 1 } else { -1 });
            let (angle, flipped) = angle_normal(angle);
            let (atom, k) = if sum_is_cos {
                (Atom::Cos(angle), c)
            } else if flipped {
                (Atom::Sin(angle), c.neg())
            } else {
                (Atom::Sin(angle), c)
            };
            return Some((partner, amono_mul(&rest, &vec![(atom, 1)]), k));
        }
    }
    None
}

/// Sorting key of a term inside a sum: joint-free terms first, then by degree in the joint
/// quantities, then by the atoms.
fn term_key(t: &Term) -> (u32, u32, AMono) {
    let rate: u32 = t.1.iter().filter(|(a, _)| a.is_rate()).map(|(_, e)| e).sum();
    let joint: u32 = t.1.iter().filter(|(a, _)| a.is_joint()).map(|(_, e)| e).sum();
    (rate, joint, t.1.clone())
}

/// The common content of exact coefficients: the gcd of the numerators, over the common
/// denominator when every denominator is the same; negative when every coefficient is.
fn content(terms: &[Term]) -> Coef {
    let mut g: Option<Coef> = None;
    let mut all_exact = true;
    for (c, _) in terms {
        if !c.is_exact() {
            all_exact = false;
            break;
        }
        g = Some(match g {
            None => c.abs(),
            Some(x) => x.gcd(*c).unwrap_or(Coef::ONE),
        });
    }
    let dens: Vec<i128> =
        terms.iter().filter_map(|(c, _)| if let Coef::Rat(_, d) = c { Some(*d) } else { None }).collect();
    let mut k = match (all_exact, g) {
        (true, Some(Coef::Rat(n, d))) => {
            if dens.iter().all(|x| *x == d) {
                Coef::rat(n, d)
            } else {
                Coef::rat(n, 1)
            }
        }
        _ => Coef::ONE,
    };
    if terms.iter().all(|(c, _)| c.is_negative()) {
        k = k.neg();
    }
    k
}

fn common_mono(terms: &[Term]) -> AMono {
    let mut g: AMono = terms[0].1.clone();
    for (_, m) in &terms[1..] {
        g.retain_mut(|(a, e)| match m.iter().find(|(b, _)| b == a) {
            Some((_, f)) => {
                *e = (*e).min(*f);
                true
            }
            None => false,
        });
    }
    g
}

/// `a · b` as one product (sums become factors).
fn expr_mul(a: Expr, b: Expr) -> Expr {
    let parts = |e: Expr| match e {
        Expr::Prod(c, m, f) => (c, m, f),
        s @ Expr::Sum(_) => (Coef::ONE, Vec::new(), vec![s]),
    };
    let (ca, ma, mut fa) = parts(a);
    let (cb, mb, fb) = parts(b);
    fa.extend(fb);
    Expr::Prod(ca.mul(cb), amono_mul(&ma, &mb), fa)
}

fn sum_of(items: Vec<Expr>) -> Expr {
    // a group with no common factor is spliced into the sum, not parenthesised
    let mut flat: Vec<Expr> = Vec::with_capacity(items.len());
    for it in items {
        match it {
            Expr::Prod(c, m, mut f) if c.is_one() && m.is_empty() && f.len() == 1 => match f.pop() {
                Some(Expr::Sum(inner)) => flat.extend(inner),
                Some(other) => flat.push(expr_mul(Expr::Prod(Coef::ONE, Vec::new(), Vec::new()), other)),
                None => {}
            },
            Expr::Sum(inner) => flat.extend(inner),
            other => flat.push(other),
        }
    }
    if flat.len() == 1 {
        flat.pop().unwrap_or(Expr::Prod(Coef::ZERO, Vec::new(), Vec::new()))
    } else {
        Expr::Sum(flat)
    }
}

/// Splits terms by the sub-monomial of the atoms for which `pred` holds.
fn split_by(terms: &[Term], pred: fn(&Atom) -> bool) -> Vec<(AMono, Vec<Term>)> {
    let mut groups: BTreeMap<AMono, Vec<Term>> = BTreeMap::new();
    for (c, m) in terms {
        let key: AMono = m.iter().filter(|(a, _)| pred(a)).cloned().collect();
        let rest: AMono = m.iter().filter(|(a, _)| !pred(a)).cloned().collect();
        groups.entry(key).or_default().push((*c, rest));
    }
    groups.into_iter().collect()
}

/// Groups split by `pred`, with the keys of groups whose rests are equal summed:
/// `qd1 X + qd3 X → (qd1 + qd3) X`. Each item is (sum of keys, rest).
fn split_merged(terms: &[Term], pred: fn(&Atom) -> bool) -> Vec<(Vec<Term>, Vec<Term>)> {
    let mut out: Vec<(Vec<Term>, Vec<Term>)> = Vec::new();
    for (key, rest) in split_by(terms, pred) {
        match out.iter_mut().find(|(_, r)| same_terms(r, &rest)) {
            Some(g) => g.0.push((Coef::ONE, key)),
            None => out.push((vec![(Coef::ONE, key)], rest)),
        }
    }
    out
}

fn same_terms(a: &[Term], b: &[Term]) -> bool {
    a.len() == b.len() && a.iter().all(|(c, m)| b.iter().any(|(d, n)| n == m && c.same(*d)))
}

/// `b − a` when every term of `a` is in `b` with the same coefficient.
fn minus_contained(a: &[Term], b: &[Term]) -> Option<Vec<Term>> {
    if a.len() >= b.len() || !a.iter().all(|(c, m)| b.iter().any(|(d, n)| n == m && c.same(*d))) {
        return None;
    }
    Some(b.iter().filter(|(_, n)| !a.iter().any(|(_, m)| m == n)).cloned().collect())
}

/// `√c` when `c` is an exact positive square of a rational.
fn rat_sqrt(c: Coef) -> Option<Coef> {
    let Coef::Rat(n, d) = c else { return None };
    let isqrt = |x: i128| -> Option<i128> {
        if x < 0 {
            return None;
        }
        let r = (x as f64).sqrt().round() as i128;
        (r - 1..=r + 1).find(|k| *k >= 0 && k.checked_mul(*k) == Some(x))
    };
    Some(Coef::rat(isqrt(n)?, isqrt(d)?))
}

/// `√(c m)` when it is a monomial: `c` an exact square, every exponent even.
fn term_sqrt((c, m): &Term) -> Option<Term> {
    let root = rat_sqrt(*c)?;
    m.iter().all(|(_, e)| e % 2 == 0).then(|| (root, m.iter().map(|(a, e)| (a.clone(), e / 2)).collect()))
}

/// A perfect square among `terms`: `(sign, root, the other terms)` with
/// `sign · (root₀ + root₁)²` equal to three of the terms (two squares, `sign` times each,
/// and twice their product, either sign).
fn square_in(terms: &[Term]) -> Option<(Coef, Vec<Term>, Vec<Term>)> {
    let n = terms.len();
    for sign in [Coef::ONE, Coef::MINUS_ONE] {
        for i in 0..n {
            let Some(ra) = term_sqrt(&(terms[i].0.mul(sign), terms[i].1.clone())) else { continue };
            for j in i + 1..n {
                let Some(rb) = term_sqrt(&(terms[j].0.mul(sign), terms[j].1.clone())) else { continue };
                let cross = amono_mul(&ra.1, &rb.1);
                let twice = ra.0.mul(rb.0).mul(Coef::int(2)).mul(sign);
                let Some(k) = (0..n).find(|&k| k != i && k != j && terms[k].1 == cross) else { continue };
                let rb = if terms[k].0.same(twice) {
                    rb
                } else if terms[k].0.same(twice.neg()) {
                    (rb.0.neg(), rb.1)
                } else {
                    continue;
                };
                let rest = (0..n).filter(|&t| t != i && t != j && t != k).map(|t| terms[t].clone()).collect();
                return Some((sign, vec![ra.clone(), rb], rest));
            }
        }
    }
    None
}

/// Factors a list of terms (see the module docs).
pub fn factor(mut terms: Vec<Term>) -> Expr {
    terms.retain(|(c, _)| !c.is_zero());
    terms.sort_by_key(term_key);
    match terms.len() {
        0 => return Expr::Prod(Coef::ZERO, Vec::new(), Vec::new()),
        1 => {
            let (c, m) = terms.pop().unwrap_or((Coef::ZERO, Vec::new()));
            return Expr::Prod(c, m, Vec::new());
        }
        _ => {}
    }
    let g = common_mono(&terms);
    let mut k = content(&terms);
    if g.is_empty() && k.abs().is_one() {
        // a bare minus sign stays on the terms: −a − b, not −(a + b)
        k = Coef::ONE;
    }
    if !g.is_empty() || !k.is_one() {
        let inner: Vec<Term> =
            terms.iter().map(|(c, m)| (c.div(k), amono_div(m, &g).unwrap_or_default())).collect();
        return expr_mul(Expr::Prod(k, g, Vec::new()), factor(inner));
    }
    // By rates and accelerations.
    let only = |pred: fn(&Atom) -> bool| terms.iter().all(|(_, m)| m.iter().all(|(a, _)| pred(a)));
    if split_by(&terms, Atom::is_rate).len() >= 2 && !only(Atom::is_rate) {
        let groups = split_merged(&terms, Atom::is_rate);
        return sum_of(groups.into_iter().map(|(keys, rest)| expr_mul(factor(rest), factor(keys))).collect());
    }
    // By dynamic parameters, merging contained geometric factors.
    let by_dyn = split_by(&terms, Atom::is_dyn);
    if by_dyn.len() >= 2 && !only(Atom::is_dyn) {
        let mut groups: Vec<(Vec<Term>, Vec<Term>)> =
            by_dyn.into_iter().map(|(key, rest)| (vec![(Coef::ONE, key)], rest)).collect();
        let mut changed = true;
        while changed {
            changed = false;
            'pairs: for a in 0..groups.len() {
                for b in 0..groups.len() {
                    if a == b {
                        continue;
                    }
                    if a < b && same_terms(&groups[a].1, &groups[b].1) {
                        let pb = groups.remove(b).0;
                        groups[a].0.extend(pb);
                        changed = true;
                        break 'pairs;
                    }
                    if let Some(rest) = minus_contained(&groups[a].1, &groups[b].1) {
                        let pb = groups[b].0.clone();
                        groups[a].0.extend(pb);
                        groups[b].1 = rest;
                        changed = true;
                        break 'pairs;
                    }
                }
            }
        }
        return sum_of(groups.into_iter().map(|(p, r)| expr_mul(factor(p), factor(r))).collect());
    }
    // By the joint part.
    let by_joint = split_by(&terms, Atom::is_joint);
    if by_joint.len() >= 2 && by_joint.iter().any(|(_, r)| r.len() >= 2) && !only(Atom::is_joint) {
        let groups = split_merged(&terms, Atom::is_joint);
        return sum_of(groups.into_iter().map(|(keys, rest)| expr_mul(factor(rest), factor(keys))).collect());
    }
    // A perfect square: a² X² ± 2ab XY + b² Y² = (a X ± b Y)² (with the other terms beside).
    if let Some((sign, root, rest)) = square_in(&terms) {
        let r = factor(root);
        let square = Expr::Prod(sign, Vec::new(), vec![r.clone(), r]);
        return if rest.is_empty() { square } else { sum_of(vec![square, factor(rest)]) };
    }
    Expr::Sum(terms.into_iter().map(|(c, m)| Expr::Prod(c, m, Vec::new())).collect())
}

/// The output languages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// LaTeX math.
    Latex,
    /// The plain infix grammar of [`crate::parse`](mod@crate::parse).
    Infix,
    /// A Rust expression over `q`, `qd`, `qdd`, the parameter constants and the trig locals.
    Rust,
    /// Presentation MathML (the content of a `<math>` element).
    MathMl,
}

/// Prints polynomials of one model.
#[derive(Debug, Clone, Copy)]
pub struct Printer<'a> {
    robot: &'a SymRobot,
    numeric: bool,
}

impl<'a> Printer<'a> {
    /// A printer for `robot`; `numeric` substitutes the parameters' values.
    pub fn new(robot: &'a SymRobot, numeric: bool) -> Printer<'a> {
        Printer { robot, numeric }
    }

    /// The model.
    pub fn robot(&self) -> &'a SymRobot {
        self.robot
    }

    /// The terms of `p` with printable atoms, angle sums collapsed.
    pub fn terms(&self, p: &Poly) -> Vec<Term> {
        let params = &self.robot.params;
        let p = if self.numeric { p.substitute(&|v| params.value_of(v)) } else { p.clone() };
        let mut map: BTreeMap<AMono, Coef> = BTreeMap::new();
        for (m, c) in p.terms() {
            let am: AMono = m
                .iter()
                .map(|&(v, e)| {
                    let a = match v {
                        Var::Param(k) => match params.list[k as usize].kind {
                            ParamKind::Mass
                            | ParamKind::Inertia
                            | ParamKind::Armature
                            | ParamKind::Friction => Atom::Dyn(k),
                            ParamKind::Gravity => Atom::Grav(k),
                            ParamKind::Length => Atom::Len(k),
                        },
                        Var::Pos(i) => Atom::Pos(i),
                        Var::Sin(i) => Atom::Sin(vec![(i, 1)]),
                        Var::Cos(i) => Atom::Cos(vec![(i, 1)]),
                        Var::Vel(i) => Atom::Vel(i),
                        Var::Acc(i) => Atom::Acc(i),
                        Var::Sign(i) => Atom::Sign(i),
                    };
                    (a, e)
                })
                .collect();
            let mut am = am;
            am.sort();
            map.insert(am, c);
        }
        collapse(sines_back(map)).into_iter().map(|(m, c)| (c, m)).collect()
    }

    /// `p` factored.
    pub fn expr(&self, p: &Poly) -> Expr {
        factor(self.terms(p))
    }

    /// `p` as LaTeX.
    pub fn latex(&self, p: &Poly) -> String {
        self.render(&self.expr(p), Style::Latex)
    }

    /// `p` in the plain infix grammar.
    pub fn infix(&self, p: &Poly) -> String {
        self.render(&self.expr(p), Style::Infix)
    }

    /// The name of an atom in a style.
    pub fn atom(&self, a: &Atom, style: Style) -> String {
        let params = &self.robot.params;
        let joint_is_rev = |i: u32| self.robot.joints[i as usize].kind == JointKind::Revolute;
        let var_latex = |i: u32, dots: &str| {
            let base = if joint_is_rev(i) { r"\theta" } else { "d" };
            if dots.is_empty() {
                format!("{base}_{{{}}}", i + 1)
            } else {
                format!("{dots}{{{base}}}_{{{}}}", i + 1)
            }
        };
        let mathml_var = |i: u32, dots: u32| {
            let base = if joint_is_rev(i) { "<mi>&#x3b8;</mi>" } else { "<mi>d</mi>" };
            let base = match dots {
                0 => base.to_string(),
                1 => format!("<mover accent=\"true\">{base}<mo>&#x2d9;</mo></mover>"),
                _ => format!("<mover accent=\"true\">{base}<mo>&#xa8;</mo></mover>"),
            };
            format!("<msub>{base}<mn>{}</mn></msub>", i + 1)
        };
        match (a, style) {
            (Atom::Dyn(k) | Atom::Grav(k) | Atom::Len(k), Style::Latex) => {
                latex_name(&params.list[*k as usize].name)
            }
            (Atom::Dyn(k) | Atom::Grav(k) | Atom::Len(k), Style::Infix) => {
                params.list[*k as usize].name.clone()
            }
            (Atom::Dyn(k) | Atom::Grav(k) | Atom::Len(k), Style::Rust) => params.rust_name(*k as usize),
            (Atom::Dyn(k) | Atom::Grav(k) | Atom::Len(k), Style::MathMl) => {
                mathml_name(&params.list[*k as usize].name)
            }
            (Atom::Pos(i), Style::MathMl) => mathml_var(*i, 0),
            (Atom::Vel(i), Style::MathMl) => mathml_var(*i, 1),
            (Atom::Acc(i), Style::MathMl) => mathml_var(*i, 2),
            (Atom::Pos(i), Style::Latex) => var_latex(*i, ""),
            (Atom::Pos(i), Style::Infix) => format!("q{}", i + 1),
            (Atom::Pos(i), Style::Rust) => format!("q[{i}]"),
            (Atom::Vel(i), Style::Latex) => var_latex(*i, r"\dot"),
            (Atom::Vel(i), Style::Infix) => format!("qd{}", i + 1),
            (Atom::Vel(i), Style::Rust) => format!("qd[{i}]"),
            (Atom::Acc(i), Style::Latex) => var_latex(*i, r"\ddot"),
            (Atom::Acc(i), Style::Infix) => format!("qdd{}", i + 1),
            (Atom::Acc(i), Style::Rust) => format!("qdd[{i}]"),
            (Atom::Sign(i), _) => sign_text(&self.atom(&Atom::Vel(*i), style), style),
            (Atom::Cos(ang) | Atom::Sin(ang), _) => {
                let cos = matches!(a, Atom::Cos(_));
                match style {
                    Style::Latex => {
                        if ang.iter().all(|(_, k)| *k == 1) {
                            let sep = if ang.iter().any(|(j, _)| *j >= 9) { "," } else { "" };
                            let idx: Vec<String> = ang.iter().map(|(j, _)| (j + 1).to_string()).collect();
                            format!("{}_{{{}}}", if cos { "c" } else { "s" }, idx.join(sep))
                        } else {
                            let arg = angle_text(ang, |j| format!(r"\theta_{{{}}}", j + 1));
                            format!(r"{}\left({arg}\right)", if cos { r"\cos" } else { r"\sin" })
                        }
                    }
                    Style::Infix => {
                        let arg = angle_text(ang, |j| format!("q{}", j + 1));
                        format!("{}({arg})", if cos { "cos" } else { "sin" })
                    }
                    Style::Rust => rust_trig_name(cos, ang),
                    Style::MathMl => {
                        if ang.iter().all(|(_, k)| *k == 1) {
                            let sep = if ang.iter().any(|(j, _)| *j >= 9) { "," } else { "" };
                            let idx: Vec<String> = ang.iter().map(|(j, _)| (j + 1).to_string()).collect();
                            format!(
                                "<msub><mi>{}</mi><mn>{}</mn></msub>",
                                if cos { "c" } else { "s" },
                                idx.join(sep)
                            )
                        } else {
                            let mut arg = String::new();
                            for (k, &(j, m)) in ang.iter().enumerate() {
                                if m < 0 {
                                    arg.push_str("<mo>&#x2212;</mo>");
                                } else if k > 0 {
                                    arg.push_str("<mo>+</mo>");
                                }
                                if m.unsigned_abs() != 1 {
                                    arg.push_str(&format!("<mn>{}</mn>", m.unsigned_abs()));
                                }
                                arg.push_str(&mathml_var(j, 0));
                            }
                            format!(
                                "<mi>{}</mi><mrow><mo>(</mo>{arg}<mo>)</mo></mrow>",
                                if cos { "cos" } else { "sin" }
                            )
                        }
                    }
                }
            }
        }
    }

    /// An expression rendered in a style.
    pub fn render(&self, e: &Expr, style: Style) -> String {
        self.render_with(e, style, &mut |_, s| s)
    }

    /// Renders, passing every parenthesised sum through `hook` (used by the code
    /// generator to name common subexpressions).
    pub fn render_with(
        &self,
        e: &Expr,
        style: Style,
        hook: &mut dyn FnMut(&Expr, String) -> String,
    ) -> String {
        match e {
            Expr::Sum(items) => {
                let mut out = String::new();
                for (k, it) in items.iter().enumerate() {
                    let (neg, body) = self.signed(it, style, hook);
                    match (k, neg, style) {
                        (_, true, Style::MathMl) => out.push_str("<mo>&#x2212;</mo>"),
                        (0, false, _) => {}
                        (_, false, Style::MathMl) => out.push_str("<mo>+</mo>"),
                        (0, true, _) => out.push('-'),
                        (_, true, _) => out.push_str(" - "),
                        (_, false, _) => out.push_str(" + "),
                    }
                    out.push_str(&body);
                }
                out
            }
            Expr::Prod(..) => {
                let (neg, body) = self.signed(e, style, hook);
                match (neg, style) {
                    (true, Style::MathMl) => format!("<mo>&#x2212;</mo>{body}"),
                    (true, _) => format!("-{body}"),
                    (false, _) => body,
                }
            }
        }
    }

    /// `(negative, |product|)`.
    fn signed(
        &self,
        e: &Expr,
        style: Style,
        hook: &mut dyn FnMut(&Expr, String) -> String,
    ) -> (bool, String) {
        let Expr::Prod(c, m, factors) = e else {
            let s = self.render_with(e, style, hook);
            return (false, paren(&s, style));
        };
        let neg = c.is_negative();
        let c = c.abs();
        let mut parts: Vec<String> = Vec::new();
        let (dyn_sums, other_sums): (Vec<&Expr>, Vec<&Expr>) =
            factors.iter().partition(|f| sum_atoms(f).iter().all(Atom::is_dyn));
        // equal factors print once, with an exponent: (a + b)², not (a + b)(a + b)
        let mut runs: Vec<(&Expr, u32)> = Vec::new();
        for f in dyn_sums.iter().chain(other_sums.iter()) {
            match runs.last_mut() {
                Some((g, e)) if *g == *f => *e += 1,
                _ => runs.push((*f, 1)),
            }
        }
        let dyn_count = runs.iter().take_while(|(f, _)| dyn_sums.contains(f)).count();
        for (f, e) in runs {
            let inner = self.render_with(f, style, hook);
            let hooked = hook(f, inner);
            let base = if style != Style::MathMl && hooked.bytes().all(|c| c.is_ascii_alphanumeric()) {
                hooked
            } else {
                paren(&hooked, style)
            };
            parts.push(power(base, e, style));
        }
        // atoms go between the mass sums and the other sums
        let mut atoms: Vec<String> = Vec::new();
        for (a, e) in m {
            atoms.push(power(self.atom(a, style), *e, style));
        }
        let mut ordered: Vec<String> = parts[..dyn_count].to_vec();
        ordered.extend(atoms);
        ordered.extend(parts[dyn_count..].iter().cloned());
        let num = coef_text(c, style);
        let body = match (style, ordered.is_empty()) {
            (Style::Rust, true) => num.unwrap_or_else(|| "1.0".into()),
            (_, true) => num.unwrap_or_else(|| "1".into()),
            (Style::MathMl, false) => {
                let mut s = num.unwrap_or_default();
                s.push_str(&ordered.join("<mo>&#x2062;</mo>"));
                s
            }
            (Style::Latex, false) => {
                let mut s = num.map(|n| format!("{n} ")).unwrap_or_default();
                s.push_str(&ordered.join(" "));
                s
            }
            (_, false) => {
                let mut v: Vec<String> = num.into_iter().collect();
                v.extend(ordered);
                v.join("*")
            }
        };
        (neg, body)
    }
}

/// `sign(rate)` in `style`, `rate` the rate's text.
fn sign_text(rate: &str, style: Style) -> String {
    match style {
        Style::Latex => format!(r"\operatorname{{sign}}({rate})"),
        Style::MathMl => format!("<mi>sign</mi><mo>&#x2061;</mo><mrow><mo>(</mo>{rate}<mo>)</mo></mrow>"),
        Style::Infix | Style::Rust => format!("sign({rate})"),
    }
}

/// `base` to the power `e` in `style`.
fn power(base: String, e: u32, style: Style) -> String {
    match (e, style) {
        (1, _) => base,
        (e, Style::Latex) => format!("{base}^{{{e}}}"),
        (e, Style::Infix) => format!("{base}^{e}"),
        (e, Style::Rust) => format!("{base}.powi({e})"),
        (e, Style::MathMl) => format!("<msup><mrow>{base}</mrow><mn>{e}</mn></msup>"),
    }
}

fn sum_atoms(e: &Expr) -> Vec<Atom> {
    match e {
        Expr::Prod(_, m, f) => m.iter().map(|(a, _)| a.clone()).chain(f.iter().flat_map(sum_atoms)).collect(),
        Expr::Sum(items) => items.iter().flat_map(sum_atoms).collect(),
    }
}

fn paren(s: &str, style: Style) -> String {
    match style {
        Style::Latex => format!(r"\left({s}\right)"),
        Style::MathMl => format!("<mrow><mo>(</mo>{s}<mo>)</mo></mrow>"),
        _ => format!("({s})"),
    }
}

/// A coefficient's text (`None` for one).
fn coef_text(c: Coef, style: Style) -> Option<String> {
    if c.is_one() {
        return None;
    }
    Some(match (c, style) {
        (Coef::Rat(n, 1), Style::Rust) => format!("{n}.0"),
        (Coef::Rat(n, 1), Style::MathMl) => format!("<mn>{n}</mn>"),
        (Coef::Rat(n, d), Style::MathMl) => format!("<mfrac><mn>{n}</mn><mn>{d}</mn></mfrac>"),
        (Coef::Float(x), Style::MathMl) => format!("<mn>{}</mn>", plain_decimal(x)),
        (Coef::Rat(n, 1), _) => n.to_string(),
        (Coef::Rat(n, d), Style::Latex) => format!(r"\tfrac{{{n}}}{{{d}}}"),
        (Coef::Rat(n, d), Style::Infix) => format!("{n}/{d}"),
        (Coef::Rat(n, d), Style::Rust) => format!("({n}.0 / {d}.0)"),
        (Coef::Float(x), Style::Rust) => format!("{x:?}"),
        (Coef::Float(x), _) => plain_decimal(x),
    })
}

/// A float in plain decimal notation (no exponent), rounded to 15 significant digits so
/// that the last-bit noise of sums of products (`19.620000000000005`) does not print.
pub fn plain_decimal(x: f64) -> String {
    let rounded: f64 = format!("{x:.14e}").parse().unwrap_or(x);
    format!("{rounded}")
}

fn angle_text(ang: &Angle, name: impl Fn(u32) -> String) -> String {
    let mut s = String::new();
    for (k, &(j, m)) in ang.iter().enumerate() {
        let mag = m.unsigned_abs();
        let coef = if mag == 1 { String::new() } else { format!("{mag}*") };
        match (k, m < 0) {
            (0, true) => s.push('-'),
            (0, false) => {}
            (_, true) => s.push_str(" - "),
            (_, false) => s.push_str(" + "),
        }
        s.push_str(&coef);
        s.push_str(&name(j));
    }
    s
}

/// The Rust local holding a cosine or sine: `c13`, `s2`, `c1m3` (for q1 − q3), `c1x2` (2 q1).
pub fn rust_trig_name(cos: bool, ang: &Angle) -> String {
    let mut s = String::from(if cos { "c" } else { "s" });
    for (k, &(j, m)) in ang.iter().enumerate() {
        if k > 0 {
            s.push(if m < 0 { 'm' } else { '_' });
        }
        s.push_str(&(j + 1).to_string());
        if m.unsigned_abs() != 1 {
            s.push_str(&format!("x{}", m.unsigned_abs()));
        }
    }
    s
}

/// The letters of the drive terms' default names (`Ia1` → `I_{a1}`, `fv1` → `f_{v1}`,
/// `fc1` → `f_{c1}`), subscripted as the inertia elements are.
const DRIVE_NAMES: [&str; 3] = ["Ia", "fv", "fc"];

/// A symbol's MathML: `m1` → `<msub><mi>m</mi><mn>1</mn></msub>`, `Ixx2` → I with
/// subscript `xx2`.
pub fn mathml_name(name: &str) -> String {
    let split = name.find(|c: char| c.is_ascii_digit()).unwrap_or(name.len());
    let (letters, digits) = name.split_at(split);
    if !digits.bytes().all(|c| c.is_ascii_digit()) {
        return format!("<mi>{name}</mi>");
    }
    let mut chars = letters.chars();
    let first = chars.next().unwrap_or('x');
    let rest: String = chars.collect();
    let sub = if digits.is_empty() { String::new() } else { format!("<mn>{digits}</mn>") };
    if rest.is_empty() {
        if digits.is_empty() {
            format!("<mi>{first}</mi>")
        } else {
            format!("<msub><mi>{first}</mi>{sub}</msub>")
        }
    } else if (rest.len() <= 2 && rest.chars().all(|c| "xyz".contains(c))) || DRIVE_NAMES.contains(&letters) {
        format!("<msub><mi>{first}</mi><mrow><mi>{rest}</mi>{sub}</mrow></msub>")
    } else if digits.is_empty() {
        format!("<mi>{letters}</mi>")
    } else {
        format!("<msub><mi>{letters}</mi>{sub}</msub>")
    }
}

/// A symbol's LaTeX: `m1` → `m_{1}`, `Ixx2` → `I_{xx2}`, `cx1` → `c_{x1}`, `fv1` → `f_{v1}`,
/// `alpha1` → `\alpha_{1}`.
pub fn latex_name(name: &str) -> String {
    const GREEK: [&str; 12] =
        ["alpha", "beta", "gamma", "delta", "theta", "lambda", "mu", "rho", "sigma", "tau", "phi", "omega"];
    let split = name.find(|c: char| c.is_ascii_digit()).unwrap_or(name.len());
    let (letters, digits) = name.split_at(split);
    if !digits.bytes().all(|c| c.is_ascii_digit()) {
        return format!(r"\mathit{{{name}}}");
    }
    let sub = |s: &str| if s.is_empty() { String::new() } else { format!("_{{{s}}}") };
    if GREEK.contains(&letters) {
        return format!(r"\{letters}{}", sub(digits));
    }
    let mut chars = letters.chars();
    let first = chars.next().unwrap_or('x');
    let rest: String = chars.collect();
    if rest.is_empty() {
        format!("{first}{}", sub(digits))
    } else if (rest.len() <= 2 && rest.chars().all(|c| "xyz".contains(c))) || DRIVE_NAMES.contains(&letters) {
        format!("{first}_{{{rest}{digits}}}")
    } else {
        format!(r"\mathit{{{letters}}}{}", sub(digits))
    }
}
