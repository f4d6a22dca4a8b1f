//! The customised Newton–Euler form (Khalil & Kleinfinger 1987; the form OpenSYMORO prints):
//! the inverse dynamics as a sequence of named intermediate quantities, each a short sum of
//! products of earlier quantities, joint variables and parameters, with nothing expanded.
//!
//! The recursion runs in the *axis frames* of the joints (frame `i` has its z axis on joint
//! `i`; for modified DH these are the link frames). For link `i` with `R = R(i−1, i)(q_i)`,
//! `p = p(i−1, i)`, `z = (0, 0, 1)`:
//!
//! ```text
//! forward:  wj_i  = Rᵀ w_{i−1}
//!           w_i   = wj_i + qd_i z                          (revolute; wj_i if prismatic)
//!           wd_i  = Rᵀ wd_{i−1} + qdd_i z + wj_i × qd_i z    (revolute; Rᵀ wd_{i−1} if prismatic)
//!           U_i   = [wd_i]× + [w_i]×²
//!           vd_i  = Rᵀ (vd_{i−1} + U_{i−1} p) (+ 2 w_i × qd_i z + qdd_i z if prismatic)
//!           F_i   = m_i vd_i + U_i MS_i,   N_i = J_i wd_i + w_i × (J_i w_i)
//! backward: fr_{i+1} = R(i, i+1) f_{i+1}
//!           f_i   = F_i + fr_{i+1}
//!           n_i   = N_i + R(i, i+1) n_{i+1} + p(i, i+1) × fr_{i+1} + MS_i × vd_i
//!           tau_i = n_i,z (revolute) or f_i,z (prismatic)
//!                   + Ia_i qdd_i + fv_i qd_i + fc_i sign(qd_i)   (the drive terms, Inputs::drive)
//! ```
//!
//! with `vd_root = −g` (gravity enters as a base acceleration), `MS_i = m_i c_i` the first
//! moment and `J_i = I_i + m_i (|c_i|² 1 − c_i c_iᵀ)` the inertia about the frame origin
//! (both parameter-only; [`NeForm::param_only`] marks them). These are then grouped as
//! Khalil & Kleinfinger do (an exact rewriting that leaves `tau` unchanged): for a revolute
//! joint `i` the mass, the first moment along `z_i` and the part `YY_i diag(1, 1, 0)` of the
//! inertia, which `q_i` does not move, are carried into link `i − 1`; for a prismatic joint
//! the inertia is; what is moved away is an exact zero in link `i` (named grouped constants
//! `MR`, `MSR`, `JR` when the parameters are symbolic; [`NeForm::with_grouping`]). Every scalar is built with
//! zero and one folded: a product with an exact zero vanishes, a factor exactly one is not
//! written, an entry that is a single (possibly negated) variable is not given a name.
//! A sum is named before it is multiplied (no expansion), equal right-hand sides share one
//! name, products of two quantities used more than once are named once, and quantities
//! that `tau` does not use are dropped.

use std::collections::HashMap;
use std::fmt::Write as _;

use rpr_dh::JointKind;

use crate::codegen::{CodeTarget, Entry, assemble};
use crate::coef::Coef;
use crate::model::{SymRobot, SymTransform};
use crate::poly::{Poly, Var};
use crate::print::plain_decimal;

/// One factor of a product: a variable of the chain or an earlier intermediate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Sym {
    /// A parameter or joint variable.
    Var(Var),
    /// Intermediate `k` of the sequence.
    Tmp(u32),
}

/// `coef · Π factors` (factors sorted, repeated for powers).
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The coefficient (never zero).
    pub coef: Coef,
    /// The factors.
    pub factors: Vec<Sym>,
}

/// A sum of products.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Lin {
    /// The terms (none: zero).
    pub terms: Vec<Term>,
}

impl Lin {
    /// Zero.
    pub fn zero() -> Lin {
        Lin::default()
    }

    /// A constant.
    pub fn constant(c: Coef) -> Lin {
        let mut l = Lin::zero();
        l.push(Term { coef: c, factors: Vec::new() });
        l
    }

    /// One factor.
    pub fn sym(s: Sym) -> Lin {
        Lin { terms: vec![Term { coef: Coef::ONE, factors: vec![s] }] }
    }

    /// True when exactly zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    fn push(&mut self, t: Term) {
        if t.coef.is_zero() {
            return;
        }
        if let Some(k) = self.terms.iter().position(|u| u.factors == t.factors) {
            let c = self.terms[k].coef.add(t.coef);
            if c.is_zero() {
                self.terms.remove(k);
            } else {
                self.terms[k].coef = c;
            }
        } else {
            self.terms.push(t);
        }
    }

    /// `self + o`.
    pub fn add(&self, o: &Lin) -> Lin {
        let mut l = self.clone();
        for t in &o.terms {
            l.push(t.clone());
        }
        l
    }

    /// `self − o`.
    pub fn sub(&self, o: &Lin) -> Lin {
        self.add(&o.scale(Coef::MINUS_ONE))
    }

    /// `k · self`.
    pub fn scale(&self, k: Coef) -> Lin {
        let mut l = Lin::zero();
        for t in &self.terms {
            l.push(Term { coef: t.coef.mul(k), factors: t.factors.clone() });
        }
        l
    }

    /// The constant value, when there are no factors.
    fn as_constant(&self) -> Option<Coef> {
        match self.terms.as_slice() {
            [] => Some(Coef::ZERO),
            [t] if t.factors.is_empty() => Some(t.coef),
            _ => None,
        }
    }

    /// True for zero, a constant, or `±1 · one factor`: nothing to name.
    fn atomic(&self) -> bool {
        match self.terms.as_slice() {
            [] => true,
            [t] => t.factors.is_empty() || (t.factors.len() == 1 && t.coef.abs().is_one()),
            _ => false,
        }
    }

    /// The number of multiplications and additions of one evaluation as written.
    pub fn ops(&self) -> (usize, usize) {
        let mut mul = 0;
        for t in &self.terms {
            mul += t.factors.len().saturating_sub(1);
            if !t.coef.abs().is_one() && !t.factors.is_empty() {
                mul += 1;
            }
        }
        (mul, self.terms.len().saturating_sub(1))
    }

    /// The value, given the value of every factor.
    pub fn eval(&self, f: &dyn Fn(Sym) -> f64) -> f64 {
        self.terms.iter().map(|t| t.factors.iter().fold(t.coef.to_f64(), |a, &s| a * f(s))).sum()
    }
}

/// A 3-vector of scalars.
type V3 = [Lin; 3];

/// The customised Newton–Euler form of a robot's inverse dynamics.
#[derive(Debug, Clone)]
pub struct NeForm {
    /// The intermediates' names, in evaluation order.
    pub names: Vec<String>,
    /// Their right-hand sides (in joint variables, parameters and earlier intermediates).
    pub exprs: Vec<Lin>,
    /// True where the right-hand side depends on parameters only (a constant per robot).
    pub param_only: Vec<bool>,
    /// The outputs: the joint torques (forces for prismatic joints), or, for
    /// [`NeForm::coriolis`], the entries of C row by row.
    pub tau: Vec<Lin>,
    /// Parameter names, for printing.
    params: Vec<String>,
    /// Their `const` names in Rust ([`crate::Params::rust_name`]).
    rust_params: Vec<String>,
}

/// Which inputs the form keeps (an input left out is exactly zero and folds away).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Inputs {
    /// The joint rates `qd`.
    pub qd: bool,
    /// The joint accelerations `qdd`.
    pub qdd: bool,
    /// Gravity.
    pub gravity: bool,
    /// The joints' drive terms of the kept inputs: the armature `Ia_i qdd_i` (with `qdd`)
    /// and the friction `fv_i qd_i + fc_i sign(qd_i)` (with `qd`), for the joints that have
    /// them. rpr-dyn's `rnea` has both, `crba` the armature; `velocity_terms`,
    /// `coriolis_matrix` and `gravity` neither.
    pub drive: bool,
}

impl Inputs {
    /// All inputs: `tau(q, qd, qdd)`, drive terms included (rpr-dyn's `rnea`).
    pub const ALL: Inputs = Inputs { qd: true, qdd: true, gravity: true, drive: true };
    /// `(M + Ia) qdd`: `qd = 0`, `g = 0` (column `j` of rpr-dyn's `crba` at `qdd = e_j`).
    pub const INERTIAL: Inputs = Inputs { qd: false, qdd: true, gravity: false, drive: true };
    /// `C(q, qd) qd`, the rigid bodies' (rpr-dyn's `velocity_terms`).
    pub const VELOCITY: Inputs = Inputs { qd: true, qdd: false, gravity: false, drive: false };
    /// `G(q)` (rpr-dyn's `gravity`).
    pub const GRAVITY: Inputs = Inputs { qd: false, qdd: false, gravity: true, drive: false };
}

const AXES: [&str; 3] = ["x", "y", "z"];

struct Builder {
    names: Vec<String>,
    exprs: Vec<Lin>,
    param_only: Vec<bool>,
    cse: HashMap<String, u32>,
    numeric: Option<Vec<f64>>,
    taken: Vec<String>,
    counter: usize,
}

fn key(l: &Lin) -> String {
    let mut s = String::new();
    for t in &l.terms {
        let _ = write!(s, "{:?}{:?};", t.coef, t.factors);
    }
    s
}

impl Builder {
    fn depends(&self, l: &Lin) -> bool {
        l.terms.iter().any(|t| {
            t.factors.iter().any(|s| match s {
                Sym::Var(Var::Param(_)) => false,
                Sym::Var(_) => true,
                Sym::Tmp(k) => !self.param_only[*k as usize],
            })
        })
    }

    /// `l` under `name`, unless it is atomic or already named.
    fn name(&mut self, l: Lin, name: &str) -> Lin {
        if l.atomic() {
            return l;
        }
        // a negated or scaled copy of a named sum shares its name
        let k = key(&l);
        if let Some(&t) = self.cse.get(&k) {
            return Lin::sym(Sym::Tmp(t));
        }
        // a parameter's symbol is never an intermediate's name
        let mut name = name.to_string();
        while self.taken.contains(&name) {
            name = format!("ne{name}");
        }
        let id = self.exprs.len() as u32;
        let po = !self.depends(&l);
        self.names.push(name);
        self.exprs.push(l);
        self.param_only.push(po);
        self.cse.insert(k, id);
        Lin::sym(Sym::Tmp(id))
    }

    fn temp(&mut self, l: Lin) -> Lin {
        if l.atomic() {
            return l;
        }
        self.counter += 1;
        let n = format!("t{}", self.counter);
        self.name(l, &n)
    }

    /// `a · b`, sums named first (nothing is expanded).
    fn mul(&mut self, a: &Lin, b: &Lin) -> Lin {
        if a.is_zero() || b.is_zero() {
            return Lin::zero();
        }
        if let Some(c) = a.as_constant() {
            return b.scale(c);
        }
        if let Some(c) = b.as_constant() {
            return a.scale(c);
        }
        let a = if a.terms.len() > 1 { self.temp(a.clone()) } else { a.clone() };
        let b = if b.terms.len() > 1 { self.temp(b.clone()) } else { b.clone() };
        let (ta, tb) = (&a.terms[0], &b.terms[0]);
        let mut factors = ta.factors.clone();
        factors.extend_from_slice(&tb.factors);
        factors.sort();
        Lin { terms: vec![Term { coef: ta.coef.mul(tb.coef), factors }] }
    }

    fn poly(&self, p: &Poly) -> Lin {
        let mut l = Lin::zero();
        for (m, c) in p.terms() {
            let mut coef = c;
            let mut factors = Vec::new();
            for &(v, e) in m {
                match (v, &self.numeric) {
                    (Var::Param(k), Some(vals)) => {
                        coef = coef.mul(Coef::from_f64(vals[k as usize]).powi(e));
                    }
                    _ => factors.extend(std::iter::repeat_n(Sym::Var(v), e as usize)),
                }
            }
            l.push(Term { coef, factors });
        }
        l
    }

    fn dot(&mut self, a: [&Lin; 3], b: [&Lin; 3]) -> Lin {
        let mut s = Lin::zero();
        for k in 0..3 {
            s = s.add(&self.mul(a[k], b[k]));
        }
        s
    }

    fn cross(&mut self, a: &V3, b: &V3) -> [Lin; 3] {
        std::array::from_fn(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let p = self.mul(&a[j], &b[k]);
            let q = self.mul(&a[k], &b[j]);
            p.sub(&q)
        })
    }

    fn named3(&mut self, v: [Lin; 3], base: &str) -> V3 {
        let mut out: V3 = Default::default();
        for (i, l) in v.into_iter().enumerate() {
            out[i] = self.name(l, &format!("{base}{}", AXES[i]));
        }
        out
    }

    /// `rᵀ v` or `r v`.
    fn rot(&mut self, r: &[[Lin; 3]; 3], v: &V3, transpose: bool) -> [Lin; 3] {
        std::array::from_fn(|i| {
            let row: [&Lin; 3] =
                if transpose { [&r[0][i], &r[1][i], &r[2][i]] } else { [&r[i][0], &r[i][1], &r[i][2]] };
            self.dot(row, [&v[0], &v[1], &v[2]])
        })
    }
}

/// A link's inertial parameters in its joint's axis frame: the mass `m`, the first moment
/// `MS = m c` and the inertia `J` about the frame origin (symmetric, both triangles filled).
#[derive(Debug, Clone, Default)]
struct Inertial {
    m: Lin,
    ms: V3,
    j: [[Lin; 3]; 3],
}

impl Inertial {
    fn add(&mut self, o: &Inertial) {
        self.m = self.m.add(&o.m);
        for a in 0..3 {
            self.ms[a] = self.ms[a].add(&o.ms[a]);
            for c in 0..3 {
                self.j[a][c] = self.j[a][c].add(&o.j[a][c]);
            }
        }
    }
}

/// The constant part `K_i = post_{i−1} · pre_i` of joint `i`'s transform between axis
/// frames (`T = K_i · Motion_i(q_i)`).
struct Frame {
    r: [[Lin; 3]; 3],
    p: V3,
}

impl Builder {
    fn start(robot: &SymRobot, numeric: bool, params: &[String]) -> Builder {
        Builder {
            names: Vec::new(),
            exprs: Vec::new(),
            param_only: Vec::new(),
            cse: HashMap::new(),
            numeric: numeric.then(|| robot.params.list.iter().map(|p| p.value).collect()),
            taken: params.to_vec(),
            counter: 0,
        }
    }

    /// `r i0 rᵀ` (symmetric: the lower triangle mirrors the upper).
    fn rotate_inertia(&mut self, r: &[[Lin; 3]; 3], i0: &[[Lin; 3]; 3]) -> [[Lin; 3]; 3] {
        let mut ir: [[Lin; 3]; 3] = Default::default();
        for a in 0..3 {
            for c in a..3 {
                let mut s = Lin::zero();
                for x in 0..3 {
                    for y in 0..3 {
                        let t = self.mul(&r[a][x], &i0[x][y]);
                        s = s.add(&self.mul(&t, &r[c][y]));
                    }
                }
                ir[a][c] = s.clone();
                ir[c][a] = s;
            }
        }
        ir
    }

    /// The constant parts of the joint transforms.
    fn frames(&mut self, robot: &SymRobot) -> Vec<Frame> {
        (0..robot.dof())
            .map(|i| {
                let prev = if i == 0 { &robot.base } else { &robot.joints[i - 1].post };
                let k: SymTransform = prev.mul(&robot.joints[i].pre);
                Frame {
                    r: std::array::from_fn(|a| std::array::from_fn(|c| self.poly(&k.r[a][c]))),
                    p: std::array::from_fn(|a| self.poly(&k.p[a])),
                }
            })
            .collect()
    }

    /// Each link's mass, first moment and inertia about the origin, in its axis frame:
    /// `c = post · com`, `MS = m c`, `J = r I rᵀ + m (|c|² 1 − c cᵀ)`.
    fn inertials(&mut self, robot: &SymRobot) -> Vec<Inertial> {
        let mut out = Vec::with_capacity(robot.dof());
        for (i, j) in robot.joints.iter().enumerate() {
            let l = i + 1;
            let post = &j.post;
            let r: [[Lin; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|c| self.poly(&post.r[a][c])));
            let m = self.poly(&j.mass);
            let m = self.name(m, &format!("m{l}"));
            let com0: V3 = std::array::from_fn(|a| self.poly(&j.com[a]));
            let rc = self.rot(&r, &com0, false);
            let com: V3 = std::array::from_fn(|a| rc[a].add(&self.poly(&post.p[a])));
            let com = self.named3(com, &format!("rc{l}"));
            let msv: [Lin; 3] = std::array::from_fn(|a| self.mul(&m, &com[a]));
            let ms = self.named3(msv, &format!("MS{l}"));
            let i0: [[Lin; 3]; 3] =
                std::array::from_fn(|a| std::array::from_fn(|c| self.poly(&j.inertia[a][c])));
            let mut jj = self.rotate_inertia(&r, &i0);
            for a in 0..3 {
                for c in a..3 {
                    // + m (|c|² δ − c cᵀ)
                    let mut s = jj[a][c].clone();
                    if a == c {
                        for x in (0..3).filter(|&x| x != a) {
                            s = s.add(&self.mul(&com[x], &ms[x]));
                        }
                    } else {
                        s = s.sub(&self.mul(&com[a], &ms[c]));
                    }
                    jj[a][c] = self.name(s, &format!("J{l}{}{}", AXES[a], AXES[c]));
                    jj[c][a] = jj[a][c].clone();
                }
            }
            out.push(Inertial { m, ms, j: jj });
        }
        out
    }

    /// Khalil's grouping of the inertial parameters (Khalil & Kleinfinger 1987; Khalil &
    /// Dombre, *Modeling, identification and control of robots*, §12.3), from the last link
    /// down, an exact rewriting of the parameters that leaves every `tau` unchanged:
    ///
    /// - revolute joint `i`: the part of link `i` that a rotation about `z_i` leaves alone,
    ///   the mass `MR_i` at the origin, the first moment `MSR_i,z` along `z_i` and the
    ///   inertia `JR_i,yy · diag(1, 1, 0)`, moves with link `i − 1` whatever `q_i` is; it is
    ///   carried into link `i − 1` by the constant `K_i = (R, p)` (with `z = R e_z`,
    ///   `h = MSR_i,z z`: `m += MR_i`, `MS += h + MR_i p`, `J += JR_i,yy (1 − z zᵀ) +
    ///   2 (p·h) 1 − p hᵀ − h pᵀ + MR_i (|p|² 1 − p pᵀ)`), and link `i` keeps
    ///   `JR_i,xx = XX − YY`, the products of inertia, `MSR_i,x`, `MSR_i,y`, `ZZ`;
    /// - prismatic joint `i`: link `i` turns with link `i − 1`, so its inertia about its
    ///   origin moves there whole, `J_{i−1} += R J_i Rᵀ` (no mass, no first moment: no
    ///   parallel-axis term), and link `i` keeps its mass and first moment.
    ///
    /// Link 1's share goes to the fixed base and drops out. Everything moved away is an
    /// exact zero, so the recursion folds its terms away.
    fn group(&mut self, robot: &SymRobot, frames: &[Frame], links: &mut [Inertial]) {
        for i in (0..robot.dof()).rev() {
            let l = i + 1;
            let link = &mut links[i];
            let sub = match robot.joints[i].kind {
                JointKind::Revolute => {
                    let m = self.name(std::mem::take(&mut link.m), &format!("MR{l}"));
                    let mz = self.name(std::mem::take(&mut link.ms[2]), &format!("MSR{l}z"));
                    let yy = self.name(std::mem::take(&mut link.j[1][1]), &format!("JR{l}yy"));
                    let xx = link.j[0][0].sub(&yy);
                    link.j[0][0] = self.name(xx, &format!("JR{l}xx"));
                    for a in 0..2 {
                        link.ms[a] = self.name(link.ms[a].clone(), &format!("MSR{l}{}", AXES[a]));
                    }
                    for (a, c) in [(0, 1), (0, 2), (1, 2), (2, 2)] {
                        let e = self.name(link.j[a][c].clone(), &format!("JR{l}{}{}", AXES[a], AXES[c]));
                        link.j[a][c] = e.clone();
                        link.j[c][a] = e;
                    }
                    self.revolute_share(&frames[i], &m, &mz, &yy)
                }
                JointKind::Prismatic => {
                    let mut j: [[Lin; 3]; 3] = Default::default();
                    for a in 0..3 {
                        for c in a..3 {
                            let e = link.j[a][c].clone();
                            j[a][c] = self.name(e, &format!("JR{l}{}{}", AXES[a], AXES[c]));
                            j[c][a] = j[a][c].clone();
                        }
                    }
                    link.j = Default::default();
                    Inertial { j: self.rotate_inertia(&frames[i].r, &j), ..Inertial::default() }
                }
            };
            if i > 0 {
                links[i - 1].add(&sub);
            }
        }
    }

    /// The revolute share of link `i` (mass `m` at the origin, first moment `mz` along z,
    /// inertia `yy · diag(1, 1, 0)`) in the axis frame of joint `i − 1`, through `k`.
    fn revolute_share(&mut self, k: &Frame, m: &Lin, mz: &Lin, yy: &Lin) -> Inertial {
        let z: V3 = std::array::from_fn(|a| k.r[a][2].clone());
        let p = &k.p;
        let h: V3 = std::array::from_fn(|a| self.mul(mz, &z[a]));
        let ms: V3 = std::array::from_fn(|a| h[a].add(&self.mul(m, &p[a])));
        let mut j: [[Lin; 3]; 3] = Default::default();
        for a in 0..3 {
            for c in a..3 {
                let zz = self.mul(&z[a], &z[c]);
                let mut s =
                    if a == c { Lin::constant(Coef::ONE).sub(&zz) } else { zz.scale(Coef::MINUS_ONE) };
                s = self.mul(yy, &s);
                if a == c {
                    for x in (0..3).filter(|&x| x != a) {
                        let two_h = h[x].scale(Coef::int(2));
                        s = s.add(&self.mul(&p[x], &two_h));
                        let pp = self.mul(&p[x], &p[x]);
                        s = s.add(&self.mul(m, &pp));
                    }
                } else {
                    s = s.sub(&self.mul(&p[a], &h[c])).sub(&self.mul(&h[a], &p[c]));
                    let pp = self.mul(&p[a], &p[c]);
                    s = s.sub(&self.mul(m, &pp));
                }
                j[a][c] = s.clone();
                j[c][a] = s;
            }
        }
        Inertial { m: m.clone(), ms, j }
    }

    /// The joint rotations and translations between axis frames, `K_i · Motion_i`, named.
    fn joint_transforms(&mut self, robot: &SymRobot, frames: &[Frame]) -> (Vec<[[Lin; 3]; 3]>, Vec<V3>) {
        let n = robot.dof();
        let mut rots: Vec<[[Lin; 3]; 3]> = Vec::with_capacity(n);
        let mut ps: Vec<V3> = Vec::with_capacity(n);
        for (i, k) in frames.iter().enumerate() {
            let kr = &k.r;
            let mut p = k.p.clone();
            let mut r = kr.clone();
            match robot.joints[i].kind {
                JointKind::Revolute => {
                    let (s, c) =
                        (Lin::sym(Sym::Var(Var::Sin(i as u32))), Lin::sym(Sym::Var(Var::Cos(i as u32))));
                    for a in 0..3 {
                        let x = self.mul(&kr[a][0], &c).add(&self.mul(&kr[a][1], &s));
                        let y = self.mul(&kr[a][1], &c).sub(&self.mul(&kr[a][0], &s));
                        r[a][0] = self.name(x, &format!("R{}{}x", i + 1, AXES[a]));
                        r[a][1] = self.name(y, &format!("R{}{}y", i + 1, AXES[a]));
                    }
                }
                JointKind::Prismatic => {
                    let q = Lin::sym(Sym::Var(Var::Pos(i as u32)));
                    for a in 0..3 {
                        p[a] = p[a].add(&self.mul(&kr[a][2], &q));
                    }
                }
            }
            let p = self.named3(p, &format!("p{}", i + 1));
            rots.push(r);
            ps.push(p);
        }
        (rots, ps)
    }

    /// `U = [wd]× + [w]×²`, named `U{l}ab`.
    fn u_matrix(&mut self, w: &V3, wd: &V3, l: usize) -> [[Lin; 3]; 3] {
        let mut u: [[Lin; 3]; 3] = Default::default();
        for a in 0..3 {
            for c in 0..3 {
                let mut s = Lin::zero();
                if a == c {
                    for x in (0..3).filter(|&x| x != a) {
                        s = s.sub(&self.mul(&w[x], &w[x]));
                    }
                } else {
                    s = self.mul(&w[a], &w[c]);
                    let k = 3 - a - c;
                    let sign = if (c + 3 - a) % 3 == 1 { Coef::MINUS_ONE } else { Coef::ONE };
                    s = s.add(&wd[k].scale(sign));
                }
                u[a][c] = self.name(s, &format!("U{l}{}{}", AXES[a], AXES[c]));
            }
        }
        u
    }

    /// The forward recursion: per link, `(vd_i, F_i, N_i)`.
    fn forward(
        &mut self,
        robot: &SymRobot,
        inputs: Inputs,
        rots: &[[[Lin; 3]; 3]],
        ps: &[V3],
        links: &[Inertial],
    ) -> Vec<[V3; 3]> {
        let mut w: V3 = Default::default();
        let mut wd: V3 = Default::default();
        let mut vd: V3 = if inputs.gravity {
            std::array::from_fn(|a| self.poly(&robot.gravity[a]).scale(Coef::MINUS_ONE))
        } else {
            Default::default()
        };
        let mut u: [[Lin; 3]; 3] = Default::default();
        let mut out = Vec::with_capacity(robot.dof());
        for (i, (r, link)) in rots.iter().zip(links).enumerate() {
            let l = i + 1;
            let qd = if inputs.qd { Lin::sym(Sym::Var(Var::Vel(i as u32))) } else { Lin::zero() };
            let qdd = if inputs.qdd { Lin::sym(Sym::Var(Var::Acc(i as u32))) } else { Lin::zero() };
            // vd_i = Rᵀ (vd + U p)
            let up = self.rot(&u, &ps[i], false);
            let base: V3 = std::array::from_fn(|a| vd[a].add(&up[a]));
            let base = self.named3(base, &format!("vp{l}"));
            let mut vdn = self.rot(r, &base, true);
            let wj = self.rot(r, &w, true);
            let wj = self.named3(wj, &format!("wj{l}"));
            let wdr = self.rot(r, &wd, true);
            let prismatic = robot.joints[i].kind == JointKind::Prismatic;
            if prismatic {
                w = wj;
                wd = wdr;
            } else {
                w = [wj[0].clone(), wj[1].clone(), wj[2].add(&qd)];
                let x = wdr[0].add(&self.mul(&qd, &wj[1]));
                let y = wdr[1].sub(&self.mul(&qd, &wj[0]));
                wd = [x, y, wdr[2].add(&qdd)];
            }
            w = self.named3(w, &format!("w{l}"));
            wd = self.named3(wd, &format!("wd{l}"));
            if prismatic {
                // + 2 w × (qd z) + qdd z
                let two_qd = qd.scale(Coef::int(2));
                vdn[0] = vdn[0].add(&self.mul(&w[1], &two_qd));
                vdn[1] = vdn[1].sub(&self.mul(&w[0], &two_qd));
                vdn[2] = vdn[2].add(&qdd);
            }
            vd = self.named3(vdn, &format!("vd{l}"));
            u = self.u_matrix(&w, &wd, l);
            // F = m vd + U MS, N = J wd + w × (J w)
            let ums = self.rot(&u, &link.ms, false);
            let f: V3 = std::array::from_fn(|a| self.mul(&link.m, &vd[a]).add(&ums[a]));
            let f = self.named3(f, &format!("F{l}"));
            let jw = self.rot(&link.j, &w, false);
            let jw = self.named3(jw, &format!("Jw{l}"));
            let jwd = self.rot(&link.j, &wd, false);
            let wxjw = self.cross(&w, &jw);
            let nn: V3 = std::array::from_fn(|a| jwd[a].add(&wxjw[a]));
            let nn = self.named3(nn, &format!("N{l}"));
            out.push([vd.clone(), f, nn]);
        }
        out
    }

    /// The backward recursion: the joint torques (forces for prismatic joints).
    fn backward(
        &mut self,
        robot: &SymRobot,
        rots: &[[[Lin; 3]; 3]],
        ps: &[V3],
        links: &[Inertial],
        fwd: &[[V3; 3]],
    ) -> Vec<Lin> {
        let n = robot.dof();
        let mut f_next: V3 = Default::default();
        let mut n_next: V3 = Default::default();
        let mut tau = vec![Lin::zero(); n];
        for i in (0..n).rev() {
            let l = i + 1;
            let [vd, ff, nn] = &fwd[i];
            let (fr, rn, pxf) = if i + 1 < n {
                let r = &rots[i + 1];
                let fr = self.rot(r, &f_next, false);
                let fr = self.named3(fr, &format!("fr{}", i + 2));
                let rn = self.rot(r, &n_next, false);
                let pxf = self.cross(&ps[i + 1], &fr);
                (fr, rn, pxf)
            } else {
                Default::default()
            };
            let f: V3 = std::array::from_fn(|a| ff[a].add(&fr[a]));
            let msxvd = self.cross(&links[i].ms, vd);
            let nv: V3 = std::array::from_fn(|a| nn[a].add(&rn[a]).add(&pxf[a]).add(&msxvd[a]));
            let f = self.named3(f, &format!("f{l}"));
            let nv = self.named3(nv, &format!("n{l}"));
            tau[i] = match robot.joints[i].kind {
                JointKind::Revolute => nv[2].clone(),
                JointKind::Prismatic => f[2].clone(),
            };
            f_next = f;
            n_next = nv;
        }
        tau
    }

    /// `tau_i += Ia_i qdd_i` (with `qdd`) `+ fv_i qd_i + fc_i sign(qd_i)` (with `qd`), the
    /// joints' drive terms; exact zeros (a joint without them) fold away.
    fn drive(&mut self, robot: &SymRobot, inputs: Inputs, tau: &mut [Lin]) {
        for (i, j) in robot.joints.iter().enumerate() {
            let v = |x: Var| Lin::sym(Sym::Var(x));
            let mut terms: Vec<(&Poly, Lin)> = Vec::new();
            if inputs.qdd {
                terms.push((&j.armature, v(Var::Acc(i as u32))));
            }
            if inputs.qd {
                terms.push((&j.viscous, v(Var::Vel(i as u32))));
                terms.push((&j.coulomb, v(Var::Sign(i as u32))));
            }
            for (k, x) in terms {
                let k = self.poly(k);
                let t = self.mul(&k, &x);
                tau[i] = tau[i].add(&t);
            }
        }
    }
}

impl NeForm {
    /// The form of `robot`'s `tau(q, qd, qdd)` with the inputs `inputs` kept; parameters
    /// symbolic, or substituted by their values when `numeric`; the inertial parameters
    /// grouped (see [`NeForm::with_grouping`]).
    pub fn new(robot: &SymRobot, inputs: Inputs, numeric: bool) -> NeForm {
        NeForm::with_grouping(robot, inputs, numeric, true)
    }

    /// As [`NeForm::new`], with Khalil's grouping of the inertial parameters when `grouping`
    /// (the masses, first moments and inertias that a joint's motion leaves alone are moved
    /// into the link before it, exactly, so that they vanish from the recursion; symbolic
    /// parameters then give named constants `MR_i`, `MSR_i`, `JR_i`, see `Builder::group`), or
    /// each link's own parameters when not.
    pub fn with_grouping(robot: &SymRobot, inputs: Inputs, numeric: bool, grouping: bool) -> NeForm {
        let params: Vec<String> = robot.params.list.iter().map(|p| p.name.clone()).collect();
        let mut b = Builder::start(robot, numeric, &params);
        let mut links = b.inertials(robot);
        let frames = b.frames(robot);
        if grouping {
            b.group(robot, &frames, &mut links);
        }
        let (rots, ps) = b.joint_transforms(robot, &frames);
        let fwd = b.forward(robot, inputs, &rots, &ps, &links);
        let mut tau = b.backward(robot, &rots, &ps, &links, &fwd);
        if inputs.drive {
            b.drive(robot, inputs, &mut tau);
        }
        let rust_params = (0..params.len()).map(|k| robot.params.rust_name(k)).collect();
        let mut form =
            NeForm { names: b.names, exprs: b.exprs, param_only: b.param_only, tau, params, rust_params };
        form.hoist_products();
        form.prune();
        form
    }

    /// The Coriolis matrix of the Christoffel symbols as a form: the velocity-terms sequence
    /// (`qdd = 0`, `g = 0`) followed by its derivatives, whose outputs ([`NeForm::tau`]) are
    /// the `n²` entries `C_ij`, row by row.
    ///
    /// `V(q, qd) = Γ(qd, qd)` is the quadratic form of the Christoffel symbols of the first
    /// kind (symmetric in their last two indices) and `C(q, qd) y = Γ(qd, y)`, so
    /// `C e_j = ½ ∂V/∂qd_j`: each intermediate `x` of the sequence that depends on `qd_j`
    /// gets its derivative `∂x/∂qd_j`, named `xDj` (by the product rule on `x`'s terms;
    /// every derivative is a name, a constant or zero, so the terms stay products).
    pub fn coriolis(robot: &SymRobot, numeric: bool) -> NeForm {
        let v = NeForm::new(robot, Inputs::VELOCITY, numeric);
        let n = robot.dof();
        let mut out = v.clone();
        let mut taken: std::collections::HashSet<String> = v.params.iter().chain(&v.names).cloned().collect();
        let half = Coef::Rat(1, 2);
        let mut entries = vec![Lin::zero(); n * n];
        for j in 0..n {
            let var = Var::Vel(j as u32);
            let mut d: Vec<Lin> = Vec::with_capacity(v.exprs.len());
            for (k, e) in v.exprs.iter().enumerate() {
                let de = partial(e, var, &d);
                if de.atomic() {
                    d.push(de);
                    continue;
                }
                let mut name = format!("{}D{}", v.names[k], j + 1);
                while taken.contains(&name) {
                    name = format!("ne{name}");
                }
                taken.insert(name.clone());
                let po = de.terms.iter().all(|t| {
                    t.factors.iter().all(|s| match s {
                        Sym::Var(Var::Param(_)) => true,
                        Sym::Tmp(i) => out.param_only[*i as usize],
                        Sym::Var(_) => false,
                    })
                });
                out.names.push(name);
                out.exprs.push(de);
                out.param_only.push(po);
                d.push(Lin::sym(Sym::Tmp(out.exprs.len() as u32 - 1)));
            }
            for i in 0..n {
                entries[i * n + j] = partial(&v.tau[i], var, &d).scale(half);
            }
        }
        out.tau = entries;
        out.prune();
        out
    }

    /// Names each product of two intermediates or variables that occurs in more than one
    /// term of the sequence (computed once, used twice or more).
    fn hoist_products(&mut self) {
        let mut count: HashMap<(Sym, Sym), usize> = HashMap::new();
        let all = self.exprs.iter().chain(self.tau.iter());
        for l in all {
            for t in &l.terms {
                if t.factors.len() == 2 {
                    *count.entry((t.factors[0], t.factors[1])).or_default() += 1;
                }
            }
        }
        let mut hoisted: HashMap<(Sym, Sym), u32> = HashMap::new();
        let mut names = Vec::new();
        let mut exprs: Vec<Lin> = Vec::new();
        let mut param_only = Vec::new();
        let mut remap: Vec<u32> = Vec::with_capacity(self.exprs.len());
        let mut k = 0;
        // the hoisted names x1, x2, ... skip any a parameter or an intermediate holds
        let taken: std::collections::HashSet<&str> =
            self.params.iter().chain(&self.names).map(String::as_str).collect();
        let rewrite = |l: &Lin,
                       remap: &[u32],
                       hoisted: &mut HashMap<(Sym, Sym), u32>,
                       names: &mut Vec<String>,
                       exprs: &mut Vec<Lin>,
                       param_only: &mut Vec<bool>,
                       k: &mut usize| {
            let mut out = Lin::zero();
            for t in &l.terms {
                let factors: Vec<Sym> = t
                    .factors
                    .iter()
                    .map(|s| match s {
                        Sym::Tmp(j) => Sym::Tmp(remap[*j as usize]),
                        v => *v,
                    })
                    .collect();
                if t.factors.len() == 2 && count[&(t.factors[0], t.factors[1])] > 1 {
                    let id = *hoisted.entry((t.factors[0], t.factors[1])).or_insert_with(|| {
                        *k += 1;
                        while taken.contains(format!("x{k}").as_str()) {
                            *k += 1;
                        }
                        let po = factors.iter().all(|s| match s {
                            Sym::Var(Var::Param(_)) => true,
                            Sym::Tmp(j) => param_only[*j as usize],
                            _ => false,
                        });
                        names.push(format!("x{k}"));
                        exprs.push(Lin { terms: vec![Term { coef: Coef::ONE, factors: factors.clone() }] });
                        param_only.push(po);
                        (exprs.len() - 1) as u32
                    });
                    out.push(Term { coef: t.coef, factors: vec![Sym::Tmp(id)] });
                } else {
                    out.push(Term { coef: t.coef, factors });
                }
            }
            out
        };
        for (i, l) in self.exprs.iter().enumerate() {
            let e = rewrite(l, &remap, &mut hoisted, &mut names, &mut exprs, &mut param_only, &mut k);
            names.push(self.names[i].clone());
            exprs.push(e);
            param_only.push(self.param_only[i]);
            remap.push((exprs.len() - 1) as u32);
        }
        let tau: Vec<Lin> = self
            .tau
            .iter()
            .map(|l| rewrite(l, &remap, &mut hoisted, &mut names, &mut exprs, &mut param_only, &mut k))
            .collect();
        self.names = names;
        self.exprs = exprs;
        self.param_only = param_only;
        self.tau = tau;
    }

    /// Drops the intermediates `tau` does not use.
    fn prune(&mut self) {
        let n = self.exprs.len();
        let mut live = vec![false; n];
        let mark = |l: &Lin, live: &mut Vec<bool>| {
            for t in &l.terms {
                for s in &t.factors {
                    if let Sym::Tmp(k) = s {
                        live[*k as usize] = true;
                    }
                }
            }
        };
        for l in &self.tau {
            mark(l, &mut live);
        }
        for k in (0..n).rev() {
            if live[k] {
                let e = self.exprs[k].clone();
                mark(&e, &mut live);
            }
        }
        let mut remap = vec![u32::MAX; n];
        let mut names = Vec::new();
        let mut exprs = Vec::new();
        let mut po = Vec::new();
        let fix = |l: &Lin, remap: &[u32]| Lin {
            terms: l
                .terms
                .iter()
                .map(|t| Term {
                    coef: t.coef,
                    factors: t
                        .factors
                        .iter()
                        .map(|s| match s {
                            Sym::Tmp(k) => Sym::Tmp(remap[*k as usize]),
                            v => *v,
                        })
                        .collect(),
                })
                .collect(),
        };
        for k in 0..n {
            if live[k] {
                remap[k] = exprs.len() as u32;
                exprs.push(fix(&self.exprs[k], &remap));
                names.push(self.names[k].clone());
                po.push(self.param_only[k]);
            }
        }
        self.tau = self.tau.iter().map(|l| fix(l, &remap)).collect();
        self.names = names;
        self.exprs = exprs;
        self.param_only = po;
    }

    /// The torques at a state, evaluating the sequence in order (`var` gives the value of
    /// each parameter and joint variable).
    pub fn eval(&self, var: &dyn Fn(Var) -> f64) -> Vec<f64> {
        let mut vals: Vec<f64> = Vec::with_capacity(self.exprs.len());
        for e in &self.exprs {
            let v = e.eval(&|s| match s {
                Sym::Var(v) => var(v),
                Sym::Tmp(k) => vals[k as usize],
            });
            vals.push(v);
        }
        self.tau
            .iter()
            .map(|e| {
                e.eval(&|s| match s {
                    Sym::Var(v) => var(v),
                    Sym::Tmp(k) => vals[k as usize],
                })
            })
            .collect()
    }

    /// Multiplications and additions of one evaluation: (joint-dependent, parameter-only).
    pub fn ops(&self) -> ((usize, usize), (usize, usize)) {
        let (mut dep, mut par) = ((0, 0), (0, 0));
        for (e, &po) in self.exprs.iter().zip(&self.param_only) {
            let (m, a) = e.ops();
            let t = if po { &mut par } else { &mut dep };
            t.0 += m;
            t.1 += a;
        }
        for e in &self.tau {
            let (m, a) = e.ops();
            dep.0 += m;
            dep.1 += a;
        }
        (dep, par)
    }

    /// The revolute joints whose sine or cosine the form uses (one `sin_cos` each).
    pub fn trig_joints(&self) -> Vec<u32> {
        let mut js: Vec<u32> = Vec::new();
        for l in self.exprs.iter().chain(&self.tau) {
            for t in &l.terms {
                for s in &t.factors {
                    if let Sym::Var(Var::Sin(j) | Var::Cos(j)) = s {
                        if !js.contains(j) {
                            js.push(*j);
                        }
                    }
                }
            }
        }
        js.sort_unstable();
        js
    }

    /// The joints whose `sign(qd_j)` the form uses (the Coulomb friction; one `sign` each).
    pub fn sign_joints(&self) -> Vec<u32> {
        let mut js: Vec<u32> = Vec::new();
        for l in self.exprs.iter().chain(&self.tau) {
            for t in &l.terms {
                for s in &t.factors {
                    if let Sym::Var(Var::Sign(j)) = s {
                        if !js.contains(j) {
                            js.push(*j);
                        }
                    }
                }
            }
        }
        js.sort_unstable();
        js
    }

    /// One factor in `style`.
    fn sym_text(&self, s: Sym, style: NeStyle) -> String {
        match (s, style) {
            (Sym::Tmp(k), NeStyle::Latex) => latex_tmp(&self.names[k as usize]),
            (Sym::Tmp(k), _) => self.names[k as usize].clone(),
            (Sym::Var(v), st) => {
                let (name, i) = match v {
                    Var::Param(k) => {
                        let p = &self.params[k as usize];
                        return match st {
                            NeStyle::Rust => self.rust_params[k as usize].clone(),
                            NeStyle::Latex => crate::print::latex_name(p),
                            NeStyle::Infix => p.clone(),
                        };
                    }
                    Var::Sign(i) => {
                        let j = i + 1;
                        return match st {
                            NeStyle::Rust => format!("sign(qd[{i}])"),
                            NeStyle::Latex => format!(r"\operatorname{{sign}}(\dot{{q}}_{{{j}}})"),
                            NeStyle::Infix => format!("sign(qd{j})"),
                        };
                    }
                    Var::Pos(i) => ("q", i),
                    Var::Sin(i) => ("s", i),
                    Var::Cos(i) => ("c", i),
                    Var::Vel(i) => ("qd", i),
                    Var::Acc(i) => ("qdd", i),
                };
                let j = i + 1;
                match (st, name) {
                    (NeStyle::Infix, "s") => format!("sin(q{j})"),
                    (NeStyle::Infix, "c") => format!("cos(q{j})"),
                    (NeStyle::Infix, _) => format!("{name}{j}"),
                    (NeStyle::Rust, "s" | "c") => format!("{name}{j}"),
                    (NeStyle::Rust, _) => format!("{name}[{i}]"),
                    (NeStyle::Latex, "s" | "c") => format!("{name}_{{{j}}}"),
                    (NeStyle::Latex, "q") => format!("d_{{{j}}}"),
                    (NeStyle::Latex, "qd") => format!(r"\dot{{q}}_{{{j}}}"),
                    (NeStyle::Latex, _) => format!(r"\ddot{{q}}_{{{j}}}"),
                }
            }
        }
    }

    /// `l` as text in `style`.
    pub fn text(&self, l: &Lin, style: NeStyle) -> String {
        if l.is_zero() {
            return match style {
                NeStyle::Rust => "0.0".into(),
                _ => "0".into(),
            };
        }
        let mul = match style {
            NeStyle::Latex => r" \, ",
            _ => "*",
        };
        let mut s = String::new();
        for (k, t) in l.terms.iter().enumerate() {
            let neg = t.coef.is_negative();
            let c = t.coef.abs();
            match (k, neg) {
                (0, true) => s.push('-'),
                (0, false) => {}
                (_, true) => s.push_str(" - "),
                (_, false) => s.push_str(" + "),
            }
            let mut parts: Vec<String> = Vec::new();
            if !c.is_one() || t.factors.is_empty() {
                parts.push(coef_text(c, style));
            }
            for f in &t.factors {
                parts.push(self.sym_text(*f, style));
            }
            let sep = if style == NeStyle::Rust { " * " } else { mul };
            s.push_str(&parts.join(sep));
        }
        s
    }

    /// `l` as Rust with each product that is added to a sum written `mad(a, b, sum)` (the
    /// generated module's `a·b + c`, fused in its AVX2 + FMA build): the terms that are one
    /// factor or a constant first, then each product of `a` (the coefficient and all
    /// factors but the last) and `b` (the last factor) accumulated by one `mad`. With no such
    /// leading term the first product is an ordinary product.
    pub fn rust_text(&self, l: &Lin) -> String {
        if l.terms.len() < 2 {
            return self.text(l, NeStyle::Rust);
        }
        let product = |t: &Term| !(t.factors.is_empty() || (t.factors.len() == 1 && t.coef.abs().is_one()));
        let mut order: Vec<&Term> = l.terms.iter().filter(|t| !product(t)).collect();
        order.extend(l.terms.iter().filter(|t| product(t)));
        let one = |t: &Term| self.text(&Lin { terms: vec![t.clone()] }, NeStyle::Rust);
        let mut acc = one(order[0]);
        for t in &order[1..] {
            if !product(t) {
                let text = one(t);
                match text.strip_prefix('-') {
                    Some(rest) => acc = format!("{acc} - {rest}"),
                    None => acc = format!("{acc} + {text}"),
                }
                continue;
            }
            let (last, rest) = t.factors.split_last().expect("a product has a factor");
            let a = one(&Term { coef: t.coef, factors: rest.to_vec() });
            acc = format!("mad({a}, {}, {acc})", self.sym_text(*last, NeStyle::Rust));
        }
        acc
    }

    /// The name of intermediate `k` in `style`.
    pub fn name_text(&self, k: usize, style: NeStyle) -> String {
        self.sym_text(Sym::Tmp(k as u32), style)
    }
}

/// `∂e/∂var`, given the derivative `d[k]` of each intermediate `k` that `e` may use (each
/// zero, a constant or `±1 ·` one factor).
fn partial(e: &Lin, var: Var, d: &[Lin]) -> Lin {
    let mut out = Lin::zero();
    for t in &e.terms {
        for (i, f) in t.factors.iter().enumerate() {
            let df = match f {
                Sym::Var(v) if *v == var => Lin::constant(Coef::ONE),
                Sym::Var(_) => continue,
                Sym::Tmp(k) => d[*k as usize].clone(),
            };
            let Some(dt) = df.terms.first() else { continue };
            let mut factors = t.factors.clone();
            factors.remove(i);
            factors.extend_from_slice(&dt.factors);
            factors.sort();
            out.push(Term { coef: t.coef.mul(dt.coef), factors });
        }
    }
    out
}

/// How [`NeForm::text`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NeStyle {
    /// The plain infix grammar of [`crate::parse`](mod@crate::parse).
    Infix,
    /// LaTeX.
    Latex,
    /// A Rust expression.
    Rust,
}

fn coef_text(c: Coef, style: NeStyle) -> String {
    match (c, style) {
        (Coef::Rat(n, 1), NeStyle::Rust) => format!("{n}.0"),
        (Coef::Rat(n, 1), _) => n.to_string(),
        (Coef::Rat(n, d), NeStyle::Rust) => format!("({n}.0 / {d}.0)"),
        (Coef::Rat(n, d), NeStyle::Latex) => format!(r"\tfrac{{{n}}}{{{d}}}"),
        (Coef::Rat(n, d), NeStyle::Infix) => format!("({n}/{d})"),
        (Coef::Float(x), NeStyle::Rust) => {
            let s = format!("{x:?}");
            if s.contains('.') || s.contains('e') { s } else { format!("{s}.0") }
        }
        (Coef::Float(x), _) => plain_decimal(x),
    }
}

/// `wd2x` → `\dot{\omega}_{2x}`, `U3xy` → `U_{3,xy}`, `t7` → `t_{7}`, and a derivative
/// `w2xD3` ([`NeForm::coriolis`]) → `\partial_{3} \omega_{2,x}`.
fn latex_tmp(name: &str) -> String {
    if let Some((base, j)) = name.rsplit_once('D') {
        if !base.is_empty() && !j.is_empty() && j.bytes().all(|c| c.is_ascii_digit()) {
            return format!(r"\partial_{{{j}}} {}", latex_tmp(base));
        }
    }
    let split = name.find(|c: char| c.is_ascii_digit()).unwrap_or(name.len());
    let (head, rest) = name.split_at(split);
    let head = match head {
        "w" => r"\omega",
        "wd" => r"\dot{\omega}",
        "wj" => r"\omega^{j}",
        "vd" => r"\dot{v}",
        "vp" => r"\dot{v}^{p}",
        "Jw" => r"(J\omega)",
        "fr" => r"(Rf)",
        "MS" => r"\mathit{MS}",
        "MSR" => r"\mathit{MSR}",
        "MR" => r"\mathit{MR}",
        "JR" => r"\mathit{JR}",
        "ne" => r"\mathit{ne}",
        "rc" => r"\rho",
        h => h,
    };
    let d = rest.find(|c: char| !c.is_ascii_digit()).unwrap_or(rest.len());
    let (num, axes) = rest.split_at(d);
    if axes.is_empty() { format!("{head}_{{{num}}}") } else { format!("{head}_{{{num},{axes}}}") }
}

/// A self-contained Rust module evaluating the Newton–Euler form: `tau`, `gravity`
/// (`qd = qdd = 0`), `velocity_terms` (`C qd`: `qdd = 0`, `g = 0`), `mass_matrix`
/// (column `j` is the form with `qd = 0`, `g = 0`, `qdd = e_j`, trig computed once) and
/// `coriolis` (the Christoffel `C`, column `j` from `velocity_terms` by polarisation, see
/// `BODIES`), each with the AVX build of [`CodeTarget::Dispatch`]. The joints' drive terms
/// as rpr-dyn includes them ([`Inputs::drive`]): `tau` has the armature and friction,
/// `mass_matrix` the armature, the others neither. Parameter-only intermediates are
/// `const`s (folded by the compiler); the module carries its own `sin_cos`
/// ([`crate::codegen::sin_cos_source`]).
pub fn rust_module(robot: &SymRobot) -> String {
    rust_module_for(robot, CodeTarget::Dispatch)
}

/// [`rust_module`] for `target`.
pub fn rust_module_for(robot: &SymRobot, target: CodeTarget) -> String {
    let mut s = module_header(robot, target);
    // Each form has its own module so that the names of its intermediates are private.
    let drive = robot.drive_terms();
    let m_qdd = if drive.armature { "(M(q) + Ia) qdd" } else { "M(q) qdd" };
    let friction = drive.friction_law("fv", "fc", "qd");
    let friction = if friction.is_empty() { String::new() } else { format!(" + {friction}") };
    let tau_doc = format!("/// tau = {m_qdd} + C(q, qd) qd + G(q){friction}.");
    let inertial_doc =
        format!("/// {m_qdd}: the form with qd = 0, g = 0 (sc: the (sin, cos) of each joint angle).");
    let forms = [
        (
            "tau",
            Inputs::ALL,
            "pub fn tau(q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]) -> [f64; DOF]",
            false,
            tau_doc.as_str(),
        ),
        (
            "gravity",
            Inputs::GRAVITY,
            "pub fn gravity(q: &[f64; DOF]) -> [f64; DOF]",
            false,
            "/// G(q): the form with qd = qdd = 0.",
        ),
        (
            "velocity_terms",
            Inputs::VELOCITY,
            "pub fn velocity_terms(q: &[f64; DOF], sc: &[(f64, f64); DOF], qd: &[f64; DOF]) -> [f64; DOF]",
            true,
            "/// C(q, qd) qd: the form with qdd = 0, g = 0 (sc: the (sin, cos) of each joint angle).",
        ),
        (
            "inertial",
            Inputs::INERTIAL,
            "pub fn inertial(q: &[f64; DOF], sc: &[(f64, f64); DOF], qdd: &[f64; DOF]) -> [f64; DOF]",
            true,
            inertial_doc.as_str(),
        ),
    ];
    // the forms, their public bodies, sin_cos and sign: expanded once per build (`assemble`)
    let mut f = String::new();
    for (name, inputs, sig, trig_from_array, doc) in forms {
        let form = NeForm::new(robot, inputs, false);
        let _ = writeln!(f, "mod ne_{name} {{\n    use super::*;");
        for (k, e) in form.exprs.iter().enumerate() {
            if form.param_only[k] {
                let _ = writeln!(f, "    const {}: f64 = {};", form.names[k], form.text(e, NeStyle::Rust));
            }
        }
        let _ = writeln!(f, "    {doc}\n    #[inline(always)]\n    {sig} {{");
        for j in form.trig_joints() {
            if trig_from_array {
                let _ = writeln!(f, "        let (s{0}, c{0}) = sc[{j}];", j + 1);
            } else {
                let _ = writeln!(f, "        let (s{0}, c{0}) = sin_cos(q[{j}]);", j + 1);
            }
        }
        for (k, e) in form.exprs.iter().enumerate() {
            if !form.param_only[k] {
                let _ = writeln!(f, "        let {} = {};", form.names[k], form.rust_text(e));
            }
        }
        let outs: Vec<String> = form.tau.iter().map(|t| form.rust_text(t)).collect();
        let _ = writeln!(f, "        [{}]", outs.join(", "));
        let _ = writeln!(f, "    }}\n}}\n");
    }
    f.push_str(BODIES);
    f.push_str(&crate::codegen::sin_cos_source());
    if robot.has_coulomb() {
        f.push_str(crate::codegen::sign_source());
    }
    let tau_doc = format!("/// tau = {m_qdd} + C(q, qd) qd + G(q){friction}, by the Newton–Euler form.");
    let m_doc = if drive.armature {
        "/// M(q) + Ia (the armature on the diagonal, as rpr_dyn's crba), column j = the form with\n/// qd = 0, g = 0, qdd = e_j (one sin_cos per joint)."
    } else {
        "/// M(q), column j = the form with qd = 0, g = 0, qdd = e_j (one sin_cos per joint)."
    };
    let q = "q: &[f64; DOF]";
    let qqd = "q: &[f64; DOF], qd: &[f64; DOF]";
    let entries = [
        Entry {
            doc: &tau_doc,
            name: "tau",
            params: "q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]",
            args: "q, qd, qdd",
            ret: "[f64; DOF]",
        },
        Entry { doc: "/// G(q).", name: "gravity", params: q, args: "q", ret: "[f64; DOF]" },
        Entry {
            doc: "/// C(q, qd) qd.",
            name: "velocity_terms",
            params: qqd,
            args: "q, qd",
            ret: "[f64; DOF]",
        },
        Entry { doc: m_doc, name: "mass_matrix", params: q, args: "q", ret: "[[f64; DOF]; DOF]" },
        Entry {
            doc: "/// C(q, qd), the Coriolis matrix of the Christoffel symbols (C qd = V, Mdot - 2C skew):\n\
                  /// column j = (V(qd + h e_j) - V(qd - h e_j)) / (4 h), h = max(1, |qd|), since V is the\n\
                  /// quadratic form of the symmetric Christoffel symbols (polarisation).",
            name: "coriolis",
            params: qqd,
            args: "q, qd",
            ret: "[[f64; DOF]; DOF]",
        },
    ];
    s.push_str(&assemble(&f, &entries, target));
    s
}

/// The module's doc lines, lint allowances, `DOF` and the parameter `const`s.
fn module_header(robot: &SymRobot, target: CodeTarget) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "//! The inverse dynamics of {:?} in the customised Newton–Euler form, generated by `rpr derive --form newton-euler --format rust{}`.",
        robot.name,
        target.flag()
    );
    let _ = writeln!(s, "//! Self-contained: no dependencies. Regenerate rather than edit.");
    s.push_str(target.doc());
    let _ = writeln!(
        s,
        "#![allow(clippy::all, clippy::pedantic, unused_variables, unused_parens, non_snake_case, non_upper_case_globals, dead_code)]\n"
    );
    let _ = writeln!(s, "/// The number of joints.\npub const DOF: usize = {};", robot.dof());
    for (k, prm) in robot.params.list.iter().enumerate() {
        let _ = writeln!(s, "/// `{}`, from the robot file ({}).", prm.name, prm.from);
        let v = format!("{:?}", prm.value);
        let v = if v.contains('.') || v.contains('e') { v } else { format!("{v}.0") };
        let _ = writeln!(s, "pub const {}: f64 = {v};", robot.params.rust_name(k));
    }
    s
}

/// The bodies of [`rust_module`]'s public functions over its per-form modules (inlined
/// into each build, with the forms).
///
/// `coriolis`: V(q, qd) = Γ(qd, qd) is a quadratic form in qd with Γ the Christoffel
/// symbols of the first kind (symmetric in their last two indices), and the Christoffel
/// Coriolis matrix is C(q, qd) y = Γ(qd, y). Polarisation gives its column j exactly (but
/// for rounding) from two evaluations of V: C e_j = (V(qd + h e_j) − V(qd − h e_j)) / (4h),
/// any h ≠ 0; h = max(1, |qd|∞) keeps the two on the scale of qd.
const BODIES: &str = "#[inline(always)]
pub fn tau(q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]) -> [f64; DOF] {
    ne_tau::tau(q, qd, qdd)
}

#[inline(always)]
pub fn gravity(q: &[f64; DOF]) -> [f64; DOF] {
    ne_gravity::gravity(q)
}

/// (sin, cos) of each joint variable (used by the revolute joints' rotations only).
#[inline(always)]
fn trig(q: &[f64; DOF]) -> [(f64, f64); DOF] {
    let mut sc = [(0.0, 1.0); DOF];
    for j in 0..DOF {
        sc[j] = sin_cos(q[j]);
    }
    sc
}

#[inline(always)]
pub fn velocity_terms(q: &[f64; DOF], qd: &[f64; DOF]) -> [f64; DOF] {
    ne_velocity_terms::velocity_terms(q, &trig(q), qd)
}

#[inline(always)]
pub fn mass_matrix(q: &[f64; DOF]) -> [[f64; DOF]; DOF] {
    let sc = trig(q);
    let mut m = [[0.0; DOF]; DOF];
    for j in 0..DOF {
        let mut e = [0.0; DOF];
        e[j] = 1.0;
        let col = ne_inertial::inertial(q, &sc, &e);
        for i in 0..DOF {
            m[i][j] = col[i];
        }
    }
    m
}

/// Column j = (V(qd + h e_j) - V(qd - h e_j)) / (4 h), h = max(1, |qd|) (polarisation).
#[inline(always)]
pub fn coriolis(q: &[f64; DOF], qd: &[f64; DOF]) -> [[f64; DOF]; DOF] {
    let sc = trig(q);
    let h = qd.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let mut c = [[0.0; DOF]; DOF];
    for j in 0..DOF {
        let (mut a, mut b) = (*qd, *qd);
        a[j] += h;
        b[j] -= h;
        let va = ne_velocity_terms::velocity_terms(q, &sc, &a);
        let vb = ne_velocity_terms::velocity_terms(q, &sc, &b);
        for i in 0..DOF {
            c[i][j] = (va[i] - vb[i]) / (4.0 * h);
        }
    }
    c
}
";
