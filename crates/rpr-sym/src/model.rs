//! The robot with symbolic parameters: transforms whose entries are polynomials.

use nalgebra::{Isometry3, Vector3};
use rpr_dh::{Convention, Geometry, JointKind, Robot, Tool};

use crate::coef::Coef;
use crate::exact_sin_cos;
use crate::poly::{Poly, Var};
use crate::symbols::{ParamKind, Params, Slot, SymbolError, SymbolSpec, resolve};

/// A 3-vector of polynomials.
pub type PVec = [Poly; 3];

/// A rigid transform with polynomial entries: `x ↦ r x + p`.
#[derive(Debug, Clone, PartialEq)]
pub struct SymTransform {
    /// Rotation, rows.
    pub r: [[Poly; 3]; 3],
    /// Translation.
    pub p: PVec,
}

/// `a · b` for polynomial vectors.
pub fn dot(a: &PVec, b: &PVec) -> Poly {
    let mut s = a[0].mul(&b[0]);
    s.add_assign(&a[1].mul(&b[1]));
    s.add_assign(&a[2].mul(&b[2]));
    s
}

/// `a × b`.
pub fn cross(a: &PVec, b: &PVec) -> PVec {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

/// `a - b`.
pub fn vsub(a: &PVec, b: &PVec) -> PVec {
    [a[0].sub(&b[0]), a[1].sub(&b[1]), a[2].sub(&b[2])]
}

/// A float that is within 1e-15 of 0 or ±1 snapped onto it, then kept exact if rational.
fn snap(x: f64) -> Coef {
    for t in [0.0, 1.0, -1.0] {
        if (x - t).abs() <= 1e-15 {
            return Coef::from_f64(t);
        }
    }
    Coef::from_f64(x)
}

impl SymTransform {
    /// The identity.
    pub fn identity() -> SymTransform {
        let z = Poly::zero;
        let o = Poly::one;
        SymTransform { r: [[o(), z(), z()], [z(), o(), z()], [z(), z(), o()]], p: [z(), z(), z()] }
    }

    /// A numeric transform.
    pub fn numeric(t: &Isometry3<f64>) -> SymTransform {
        let m = t.rotation.to_rotation_matrix().into_inner();
        let c = |x: f64| Poly::constant(snap(x));
        let v = t.translation.vector;
        SymTransform {
            r: std::array::from_fn(|i| std::array::from_fn(|j| c(m[(i, j)]))),
            p: [c(v.x), c(v.y), c(v.z)],
        }
    }

    /// `self · o`.
    pub fn mul(&self, o: &SymTransform) -> SymTransform {
        let r = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut s = Poly::zero();
                for k in 0..3 {
                    s.add_assign(&self.r[i][k].mul(&o.r[k][j]));
                }
                s
            })
        });
        let p = std::array::from_fn(|i| {
            let mut s = self.p[i].clone();
            for k in 0..3 {
                s.add_assign(&self.r[i][k].mul(&o.p[k]));
            }
            s
        });
        SymTransform { r, p }
    }

    /// `r v`.
    pub fn rotate(&self, v: &PVec) -> PVec {
        std::array::from_fn(|i| dot(&self.r[i], v))
    }

    /// `rᵀ v`.
    pub fn rotate_back(&self, v: &PVec) -> PVec {
        std::array::from_fn(|i| {
            let col = [self.r[0][i].clone(), self.r[1][i].clone(), self.r[2][i].clone()];
            dot(&col, v)
        })
    }

    /// Column `j` of the rotation.
    pub fn column(&self, j: usize) -> PVec {
        [self.r[0][j].clone(), self.r[1][j].clone(), self.r[2][j].clone()]
    }

    /// The point `r x + p`.
    pub fn apply(&self, x: &PVec) -> PVec {
        let rx = self.rotate(x);
        [rx[0].add(&self.p[0]), rx[1].add(&self.p[1]), rx[2].add(&self.p[2])]
    }
}

fn k(c: Coef) -> Poly {
    Poly::constant(c)
}

/// `RotX(alpha) TransX(a) RotZ(theta) TransZ(d)` (Craig), angles numeric, lengths symbolic.
fn modified_row(alpha: f64, a: &Poly, theta: f64, d: &Poly) -> SymTransform {
    let (sa, ca) = exact_sin_cos(alpha);
    let (st, ct) = exact_sin_cos(theta);
    let z = Poly::zero;
    SymTransform {
        r: [
            [k(ct), k(st.neg()), z()],
            [k(st.mul(ca)), k(ct.mul(ca)), k(sa.neg())],
            [k(st.mul(sa)), k(ct.mul(sa)), k(ca)],
        ],
        p: [a.clone(), d.scale(sa.neg()), d.scale(ca)],
    }
}

/// `RotZ(theta) TransZ(d)`.
fn z_screw(theta: f64, d: &Poly) -> SymTransform {
    let (st, ct) = exact_sin_cos(theta);
    let z = Poly::zero;
    SymTransform {
        r: [[k(ct), k(st.neg()), z()], [k(st), k(ct), z()], [z(), z(), Poly::one()]],
        p: [z(), z(), d.clone()],
    }
}

/// `TransX(a) RotX(alpha)`.
fn x_screw(a: &Poly, alpha: f64) -> SymTransform {
    let (sa, ca) = exact_sin_cos(alpha);
    let z = Poly::zero;
    SymTransform {
        r: [[Poly::one(), z(), z()], [z(), k(ca), k(sa.neg())], [z(), k(sa), k(ca)]],
        p: [a.clone(), z(), z()],
    }
}

/// The motion of joint `i` about or along its z axis.
pub fn motion(kind: JointKind, i: u32) -> SymTransform {
    let mut t = SymTransform::identity();
    match kind {
        JointKind::Revolute => {
            let (s, c) = (Poly::var(Var::Sin(i)), Poly::var(Var::Cos(i)));
            t.r[0][0] = c.clone();
            t.r[0][1] = s.neg();
            t.r[1][0] = s;
            t.r[1][1] = c;
        }
        JointKind::Prismatic => t.p[2] = Poly::var(Var::Pos(i)),
    }
    t
}

/// One joint of the symbolic model: `T(i-1, i)(q) = pre · Motion(q) · post`.
#[derive(Debug, Clone, PartialEq)]
pub struct SymJoint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The joint's name in the file.
    pub name: String,
    /// From frame i-1 to the joint's axis frame.
    pub pre: SymTransform,
    /// From the moved axis frame to frame i.
    pub post: SymTransform,
    /// Link mass.
    pub mass: Poly,
    /// Link COM in frame i.
    pub com: PVec,
    /// Link inertia about the COM in frame i.
    pub inertia: [[Poly; 3]; 3],
    /// The joint's armature `Ia` (zero when the file has none).
    pub armature: Poly,
    /// The joint's viscous friction coefficient `fv` (zero when none).
    pub viscous: Poly,
    /// The joint's Coulomb friction `fc` (zero when none).
    pub coulomb: Poly,
}

impl SymJoint {
    /// True when the joint has armature or friction (some drive term is not an exact zero).
    pub fn has_drive_terms(&self) -> bool {
        !(self.armature.is_zero() && self.viscous.is_zero() && self.coulomb.is_zero())
    }

    /// True when the joint has viscous or Coulomb friction.
    pub fn has_friction(&self) -> bool {
        !(self.viscous.is_zero() && self.coulomb.is_zero())
    }
}

/// Which of the joints' drive terms (`rpr_dyn::drive`) a robot has, on some joint: what
/// the derived M (the armature `Ia` on its diagonal) and tau (that and the friction
/// `F = fv q̇ + fc sign(q̇)`) hold beyond the rigid bodies' terms.
///
/// ```
/// use rpr_sym::{SymRobot, model::DriveTerms};
///
/// let arm = SymRobot::new(&rpr_dh::Robot::report_arm(), None, "rpr.toml").unwrap();
/// assert_eq!(arm.drive_terms(), DriveTerms::default());
/// let viscous = DriveTerms { viscous: true, ..DriveTerms::default() };
/// assert_eq!(viscous.names(), "viscous friction");
/// assert_eq!(viscous.friction_law("fv", "fc", "qd"), "fv qd");
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DriveTerms {
    /// Some joint has armature (rotor inertia) `Ia`, in kg m² (revolute) or kg (prismatic).
    pub armature: bool,
    /// Some joint has viscous friction `fv`.
    pub viscous: bool,
    /// Some joint has Coulomb friction `fc`.
    pub coulomb: bool,
}

impl DriveTerms {
    /// The drive terms of a numeric robot: the kinds some joint has nonzero.
    pub fn of(robot: &Robot) -> DriveTerms {
        let j = robot.joints();
        DriveTerms {
            armature: j.iter().any(|j| j.armature != 0.0),
            viscous: j.iter().any(|j| j.friction.viscous != 0.0),
            coulomb: j.iter().any(|j| j.friction.coulomb != 0.0),
        }
    }

    /// True when some joint has some drive term.
    pub fn any(self) -> bool {
        self.armature || self.friction()
    }

    /// True when some joint has viscous or Coulomb friction.
    pub fn friction(self) -> bool {
        self.viscous || self.coulomb
    }

    /// The terms present, in words: `"armature and friction"`, `"viscous friction"`, …
    /// (empty when there are none).
    pub fn names(self) -> String {
        let friction = match (self.viscous, self.coulomb) {
            (true, true) => "friction",
            (true, false) => "viscous friction",
            (false, true) => "Coulomb friction",
            (false, false) => "",
        };
        match (self.armature, friction.is_empty()) {
            (true, true) => "armature".to_string(),
            (true, false) => format!("armature and {friction}"),
            (false, _) => friction.to_string(),
        }
    }

    /// The friction torque with the terms present, written with the given names of the
    /// coefficients and the rate: `"fv qd + fc sign(qd)"`, `"fc sign(qd)"`, … (empty when
    /// there is no friction).
    pub fn friction_law(self, fv: &str, fc: &str, rate: &str) -> String {
        let mut parts = Vec::new();
        if self.viscous {
            parts.push(format!("{fv} {rate}"));
        }
        if self.coulomb {
            parts.push(format!("{fc} sign({rate})"));
        }
        parts.join(" + ")
    }

    /// What each quantity holds, as plain-text clauses (empty when there are no drive
    /// terms): M's armature, tau's friction, and that C, V and G are the rigid bodies'.
    pub fn clauses(self) -> Vec<String> {
        let mut v = Vec::new();
        if self.armature {
            v.push("M (and so tau) holds the armature Ia on its diagonal (as rpr_dyn's crba)".to_string());
        }
        if self.friction() {
            let zero = if self.coulomb { ", sign(0) = 0" } else { "" };
            v.push(format!(
                "tau adds the friction F = {}{zero} (as rpr_dyn's rnea)",
                self.friction_law("fv", "fc", "qd")
            ));
        }
        if self.any() {
            v.push("C, V and G are the rigid bodies' only".to_string());
        }
        v
    }

    /// [`clauses`](Self::clauses) as one plain-text sentence, `"Drive terms: …."` (empty when
    /// there are no drive terms).
    pub fn note(self) -> String {
        let c = self.clauses();
        if c.is_empty() {
            String::new()
        } else {
            format!("Drive terms ({}): {}.", self.names(), c.join("; "))
        }
    }
}

/// The robot with symbolic parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct SymRobot {
    /// The robot's name.
    pub name: String,
    /// Joints.
    pub joints: Vec<SymJoint>,
    /// World to frame 0 (numeric).
    pub base: SymTransform,
    /// Last frame to the tool.
    pub tool: SymTransform,
    /// Gravity acceleration in the world frame.
    pub gravity: PVec,
    /// The parameters and their values.
    pub params: Params,
}

impl SymRobot {
    /// The symbolic model of `robot`, named by `spec` (the file's `[symbols]` table) and
    /// the default names (see [`crate::symbols`]). `file` names the file in errors.
    ///
    /// ```
    /// let robot = rpr_dh::Robot::report_arm();
    /// let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
    /// let model = rpr_sym::SymRobot::new(&robot, spec.as_ref(), "rpr.toml").unwrap();
    /// let names: Vec<&str> = model.params.list.iter().map(|p| p.name.as_str()).collect();
    /// assert_eq!(names, ["g", "l3", "m1", "l1", "m2", "m3"]);
    /// ```
    pub fn new(robot: &Robot, spec: Option<&SymbolSpec>, file: &str) -> Result<SymRobot, SymbolError> {
        let empty = SymbolSpec::default();
        let spec = spec.unwrap_or(&empty);
        let n = robot.dof();
        let conv = robot.convention();
        check_joint_names(robot, spec, file)?;
        let (mut slots, single) = gravity_slots(robot, spec, file)?;
        let g = robot.gravity();
        let gnorm = g.norm();
        // Tool lengths.
        let tool_row = robot.tool().dh().copied();
        if let (Some(ts), None) = (&spec.tool, tool_row) {
            if ts.a.is_some() || ts.d.is_some() {
                return Err(bad(
                    file,
                    "symbols.tool".into(),
                    "",
                    "names DH lengths, but the tool is given by xyz/rpy",
                ));
            }
        }
        let tool_start = slots.len();
        if let Some(row) = tool_row {
            let a_index = if conv == Convention::Modified { n } else { n + 1 };
            let ts = spec.tool.as_ref();
            slots.push(Slot {
                field: "symbols.tool.a".into(),
                default: format!("a{a_index}"),
                value: row.a,
                kind: ParamKind::Length,
                entry: ts.and_then(|t| t.a.as_deref()),
            });
            slots.push(Slot {
                field: "symbols.tool.d".into(),
                default: format!("d{}", n + 1),
                value: row.d,
                kind: ParamKind::Length,
                entry: ts.and_then(|t| t.d.as_deref()),
            });
        }
        let joint_start = slots.len();
        for (i, j) in robot.joints().iter().enumerate() {
            slots.extend(joint_slots(j, i, spec.joint.get(&j.name), conv, file)?);
        }
        // the drive terms after every link's parameters (a robot without them adds none)
        let drive_start = slots.len();
        for (i, j) in robot.joints().iter().enumerate() {
            slots.extend(drive_slots(j, i, spec.joint.get(&j.name)));
        }
        let (params, polys) = resolve(&slots, file)?;

        let gravity: PVec = if single {
            let dir: Vector3<f64> = g / gnorm;
            std::array::from_fn(|i| polys[0].scale(snap(dir[i])))
        } else {
            [polys[0].clone(), polys[1].clone(), polys[2].clone()]
        };
        let tool = match robot.tool() {
            Tool::Dh(row) => {
                let (a, d) = (&polys[tool_start], &polys[tool_start + 1]);
                match conv {
                    Convention::Modified => modified_row(row.alpha, a, row.theta, d),
                    Convention::Standard => z_screw(row.theta, d).mul(&x_screw(a, row.alpha)),
                }
            }
            Tool::Offset(o) => SymTransform::numeric(&o.transform()),
        };
        let joints = robot
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let s = &polys[joint_start + i * PER_JOINT..joint_start + (i + 1) * PER_JOINT];
                let d = &polys[drive_start + i * DRIVE_PER_JOINT..drive_start + (i + 1) * DRIVE_PER_JOINT];
                sym_joint(robot, i, j, s, d)
            })
            .collect();
        Ok(SymRobot {
            name: robot.name().to_string(),
            joints,
            base: SymTransform::numeric(robot.base_transform()),
            tool,
            gravity,
            params,
        })
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// True when some joint has armature or friction.
    pub fn has_drive_terms(&self) -> bool {
        self.joints.iter().any(SymJoint::has_drive_terms)
    }

    /// True when some joint has armature.
    pub fn has_armature(&self) -> bool {
        self.joints.iter().any(|j| !j.armature.is_zero())
    }

    /// True when some joint has viscous or Coulomb friction.
    pub fn has_friction(&self) -> bool {
        self.joints.iter().any(SymJoint::has_friction)
    }

    /// Which drive terms some joint has, for the notes that say what each printed
    /// quantity holds.
    pub fn drive_terms(&self) -> DriveTerms {
        DriveTerms {
            armature: self.has_armature(),
            viscous: self.joints.iter().any(|j| !j.viscous.is_zero()),
            coulomb: self.joints.iter().any(|j| !j.coulomb.is_zero()),
        }
    }

    /// True when some joint has Coulomb friction (the equations use `sign(qd_i)`).
    pub fn has_coulomb(&self) -> bool {
        self.joints.iter().any(|j| !j.coulomb.is_zero())
    }
}

/// The parameter slots per joint: `a`, `d`, mass, COM (3), inertia (6).
const PER_JOINT: usize = 2 + 1 + 3 + 6;

/// The drive slots per joint: armature, viscous, Coulomb.
const DRIVE_PER_JOINT: usize = 3;

/// The [`DRIVE_PER_JOINT`] slots of joint `i`: `Ia{i}`, `fv{i}`, `fc{i}` by default (the
/// names of rpr-dyn's regressor columns), zero (no symbol, no term) where the file has none.
fn drive_slots<'a>(
    j: &rpr_dh::Joint,
    i: usize,
    js: Option<&'a crate::symbols::JointSymbols>,
) -> [Slot<'a>; 3] {
    let at = |f: &str| format!("symbols.joint.{}.{f}", j.name);
    let fr = js.and_then(|s| s.friction.as_ref());
    [
        Slot {
            field: at("armature"),
            default: format!("Ia{}", i + 1),
            value: j.armature,
            kind: ParamKind::Armature,
            entry: js.and_then(|s| s.armature.as_deref()),
        },
        Slot {
            field: at("friction.viscous"),
            default: format!("fv{}", i + 1),
            value: j.friction.viscous,
            kind: ParamKind::Friction,
            entry: fr.and_then(|f| f.viscous.as_deref()),
        },
        Slot {
            field: at("friction.coulomb"),
            default: format!("fc{}", i + 1),
            value: j.friction.coulomb,
            kind: ParamKind::Friction,
            entry: fr.and_then(|f| f.coulomb.as_deref()),
        },
    ]
}

fn bad(file: &str, field: String, value: &str, reason: &str) -> SymbolError {
    SymbolError { file: file.to_string(), field, value: value.to_string(), reason: reason.to_string() }
}

/// Every `[symbols.joint.NAME]` names a joint of `robot`.
fn check_joint_names(robot: &Robot, spec: &SymbolSpec, file: &str) -> Result<(), SymbolError> {
    for name in spec.joint.keys() {
        if !robot.joints().iter().any(|j| &j.name == name) {
            let names: Vec<&str> = robot.joints().iter().map(|j| j.name.as_str()).collect();
            return Err(bad(
                file,
                format!("symbols.joint.{name}"),
                name,
                &format!("is not a joint of this robot; its joints are {}", names.join(", ")),
            ));
        }
    }
    Ok(())
}

/// The [`PER_JOINT`] slots of joint `i` (`js`: its `[symbols.joint.NAME]` table).
fn joint_slots<'a>(
    j: &rpr_dh::Joint,
    i: usize,
    js: Option<&'a crate::symbols::JointSymbols>,
    conv: Convention,
    file: &str,
) -> Result<Vec<Slot<'a>>, SymbolError> {
    let mut slots = Vec::with_capacity(PER_JOINT);
    let at = |f: &str| format!("symbols.joint.{}.{f}", j.name);
    let row = j.dh().copied();
    if row.is_none() && js.is_some_and(|s| s.a.is_some() || s.d.is_some()) {
        return Err(bad(file, at("a"), "", "names DH lengths, but this joint is placed by origin/axis"));
    }
    let (a, d) = row.map_or((0.0, 0.0), |r| (r.a, r.d));
    let a_index = if conv == Convention::Modified { i } else { i + 1 };
    let d_default = match j.kind {
        JointKind::Revolute => format!("d{}", i + 1),
        JointKind::Prismatic => format!("d{}0", i + 1),
    };
    slots.push(Slot {
        field: at("a"),
        default: format!("a{a_index}"),
        value: a,
        kind: ParamKind::Length,
        entry: js.and_then(|s| s.a.as_deref()),
    });
    slots.push(Slot {
        field: at("d"),
        default: d_default,
        value: d,
        kind: ParamKind::Length,
        entry: js.and_then(|s| s.d.as_deref()),
    });
    slots.push(Slot {
        field: at("mass"),
        default: format!("m{}", i + 1),
        value: j.link.mass,
        kind: ParamKind::Mass,
        entry: js.and_then(|s| s.mass.as_deref()),
    });
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        slots.push(Slot {
            field: format!("{}[{k}]", at("com")),
            default: format!("c{axis}{}", i + 1),
            value: j.link.com[k],
            kind: ParamKind::Length,
            entry: js.and_then(|s| s.com.as_ref()).map(|c| c[k].as_str()),
        });
    }
    let ins = js.and_then(|s| s.inertia.as_ref());
    let elems: [(&str, (usize, usize), Option<&String>); 6] = [
        ("xx", (0, 0), ins.and_then(|s| s.ixx.as_ref())),
        ("yy", (1, 1), ins.and_then(|s| s.iyy.as_ref())),
        ("zz", (2, 2), ins.and_then(|s| s.izz.as_ref())),
        ("xy", (0, 1), ins.and_then(|s| s.ixy.as_ref())),
        ("xz", (0, 2), ins.and_then(|s| s.ixz.as_ref())),
        ("yz", (1, 2), ins.and_then(|s| s.iyz.as_ref())),
    ];
    for (e, (r, c), entry) in elems {
        slots.push(Slot {
            field: format!("{}.i{e}", at("inertia")),
            default: format!("I{e}{}", i + 1),
            value: j.link.inertia[(r, c)],
            kind: ParamKind::Inertia,
            entry: entry.map(String::as_str),
        });
    }
    Ok(slots)
}

/// Joint `i` of the model, from its [`PER_JOINT`] resolved slots `s` and its
/// [`DRIVE_PER_JOINT`] drive slots `d`.
fn sym_joint(robot: &Robot, i: usize, j: &rpr_dh::Joint, s: &[Poly], d: &[Poly]) -> SymJoint {
    let (pre, post) = match (&j.geometry, robot.convention()) {
        (Geometry::Dh(row), Convention::Modified) => {
            (modified_row(row.alpha, &s[0], row.theta, &s[1]), SymTransform::identity())
        }
        (Geometry::Dh(row), Convention::Standard) => (z_screw(row.theta, &s[1]), x_screw(&s[0], row.alpha)),
        (Geometry::Origin(_), _) => {
            let p = &robot.placements()[i];
            (SymTransform::numeric(&p.pre), SymTransform::numeric(&p.post))
        }
    };
    let inertia = [
        [s[6].clone(), s[9].clone(), s[10].clone()],
        [s[9].clone(), s[7].clone(), s[11].clone()],
        [s[10].clone(), s[11].clone(), s[8].clone()],
    ];
    SymJoint {
        kind: j.kind,
        name: j.name.clone(),
        pre,
        post,
        mass: s[2].clone(),
        com: [s[3].clone(), s[4].clone(), s[5].clone()],
        inertia,
        armature: d[0].clone(),
        viscous: d[1].clone(),
        coulomb: d[2].clone(),
    }
}

/// The gravity's slots: one magnitude `g` (true) when gravity lies along one axis or the
/// file names it, else its three components.
fn gravity_slots<'a>(
    robot: &Robot,
    spec: &'a SymbolSpec,
    file: &str,
) -> Result<(Vec<Slot<'a>>, bool), SymbolError> {
    let mut slots: Vec<Slot<'_>> = Vec::new();
    let g = robot.gravity();
    let axes = (0..3).filter(|&i| g[i] != 0.0).count();
    let gnorm = g.norm();
    let single = axes == 1 || (spec.gravity.is_some() && gnorm > 0.0);
    if spec.gravity.is_some() && gnorm == 0.0 {
        return Err(bad(
            file,
            "symbols.gravity".into(),
            spec.gravity.as_deref().unwrap_or(""),
            "names a gravity that is zero",
        ));
    }
    if single {
        slots.push(Slot {
            field: "symbols.gravity".into(),
            default: "g".into(),
            value: gnorm,
            kind: ParamKind::Gravity,
            entry: spec.gravity.as_deref(),
        });
    } else {
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            slots.push(Slot {
                field: format!("gravity[{i}]"),
                default: format!("g{axis}"),
                value: g[i],
                kind: ParamKind::Gravity,
                entry: None,
            });
        }
    }
    Ok((slots, single))
}
