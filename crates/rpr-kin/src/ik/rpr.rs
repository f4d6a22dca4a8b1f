//! Closed-form inverse kinematics of the planar RPR arm, every branch.
//!
//! **Structure recognised.** Three joints, revolute–prismatic–revolute, on a planar arm
//! ([`Robot::is_planar`]). The geometry is read off the robot at q = 0 (nothing is a
//! constant of the code): joint 1 turns by `s1 q1` (s1 = ±1) about the point c1, joint 2
//! slides along the in-plane unit direction u, joint 3 turns by `s3 q3` about c3, and the
//! tool point is p0 with tool angle phi0. This covers the report's row pattern (modified
//! DH, alpha = (0, pi/2, -pi/2), l1 = a of joint 2, l3 = a of the tool) **and** any
//! nonzero offsets (theta offsets, d offsets, a_0, a_2, d_3, tool d/theta) or the standard
//! convention, handled exactly, as long as the arm stays planar. Other structures are
//! rejected with [`KinError::NotRpr`] saying why (number of joints, joint kinds, or the
//! joint that is not planar).
//!
//! **Solution** (a product of exponentials in the plane). With b = c3 − c1 and
//! r0 = p0 − c3, the forward kinematics is
//! `p = c1 + R(s1 q1) [ b + q2 u + R(s3 q3) r0 ]` and `phi = phi0 + s1 q1 + s3 q3`. So the
//! wrist point
//!
//! ```text
//! w = p − c1 − R(phi − phi0) r0                 (report's arm: w = (x', y') = (x − l3 cos phi, y − l3 sin phi))
//! |w|² = |b + q2 u|² = l1² + (q2 + b·u)²        l1 = |b − (b·u) u|, the base axis's distance to the slide line
//! q2 = −b·u ± r,  r = sqrt(|w|² − l1²)           branches "d2+" and "d2−"   (report's arm: d2 = ±sqrt(x'² + y'² − l1²))
//! s1 q1 = angle(w) − angle(b + q2 u) = atan2(w) − beta0 ∓ sigma atan2(r, l1)
//!                                                (report's arm: t1 = atan2(y', x') + atan2(d2, l1))
//! s3 q3 = phi − phi0 − s1 q1                      (report's arm: t3 = phi − t1)
//! ```
//!
//! where e1 is the unit vector from the base axis to the foot of its perpendicular on the
//! slide line (so b = l1 e1 + (b·u) u), beta0 its angle and sigma = ±1 with u = sigma z × e1.
//!
//! Revolute angles are wrapped to (−pi, pi] (or shifted by 2 pi when that alone brings
//! them within the joint's limits). `|w| < l1` is [`KinError::Unreachable`] with the
//! shortfall in metres; at `|w| = l1` (d2 = 0 for the report's arm, the singular
//! configuration, det J = −d2) the two branches coincide. Cost: one `sin_cos`, one
//! `sqrt`, two `atan2`; no allocation.
//!
//! The report's own formula (its eq. 9, a half-angle form with discriminant
//! `d2² − l1² − x'²`) is wrong: the discriminant must be `d2² + l1² − x'²` (= y'²). See
//! PHYSICS.md, errors 1–2; the tests keep a copy of the printed formula to show it
//! returning NaN for the reachable pose (1.5, 1.0, pi/2).

use std::f64::consts::TAU;
use std::fmt;
use std::str::FromStr;

use rpr_dh::{JointKind, Limits, Robot};

use crate::data::KinData;
use crate::error::KinError;
use crate::planar::PlanarModel;
use crate::pose::{PlanarPose, wrap_angle};
use rpr_dh::trig;

/// The two branches of the RPR inverse: the larger and the smaller root for the prismatic
/// joint (for the report's arm: d2 > 0 and d2 < 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RprBranch {
    /// `q2 = −b·u + sqrt(|w|² − l1²)`; named `"d2+"`.
    D2Plus,
    /// `q2 = −b·u − sqrt(|w|² − l1²)`; named `"d2-"`.
    D2Minus,
}

impl RprBranch {
    /// Both branches, in the order [`RprArm::solve`] returns them.
    pub const ALL: [RprBranch; 2] = [RprBranch::D2Plus, RprBranch::D2Minus];

    /// `"d2+"` or `"d2-"`.
    pub fn name(self) -> &'static str {
        match self {
            RprBranch::D2Plus => "d2+",
            RprBranch::D2Minus => "d2-",
        }
    }
}

impl fmt::Display for RprBranch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for RprBranch {
    type Err = String;
    /// Parses `"d2+"` / `"d2-"` (also `"+"`, `"-"`, `"plus"`, `"minus"`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "d2+" | "+" | "plus" | "d2plus" => Ok(RprBranch::D2Plus),
            "d2-" | "-" | "minus" | "d2minus" => Ok(RprBranch::D2Minus),
            other => Err(format!("unknown RPR branch {other:?}; use \"d2+\" or \"d2-\"")),
        }
    }
}

/// One closed-form solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RprSolution {
    /// Joint values (rad, m, rad); revolute angles in (−pi, pi] unless shifted into the limits.
    pub q: [f64; 3],
    /// Which root.
    pub branch: RprBranch,
    /// True when every joint is within its position limits.
    pub within_limits: bool,
}

/// An arm recognised as a planar RPR structure, with its geometry (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RprArm {
    s1: f64,
    s3: f64,
    c1: [f64; 2],
    /// b·u: where the slide line's foot point sits along u.
    bu: f64,
    /// Angle of e1, the unit vector from the base axis to the slide line's foot point.
    beta0: f64,
    /// ±1: u = sigma · perp(e1).
    sigma: f64,
    r0: [f64; 2],
    phi0: f64,
    l1: f64,
    l3: f64,
    limits: [Limits; 3],
}

impl RprArm {
    /// Recognises the RPR structure, or says why the robot is not one
    /// ([`KinError::NotRpr`]).
    ///
    /// ```
    /// let arm = rpr_kin::RprArm::recognise(&rpr_dh::Robot::report_arm()).unwrap();
    /// assert!((arm.l1() - 0.8).abs() < 1e-15 && (arm.l3() - 0.8).abs() < 1e-15);
    /// ```
    pub fn recognise(robot: &Robot) -> Result<RprArm, KinError> {
        RprArm::recognise_with(robot, &PlanarModel::new(robot))
    }

    /// [`RprArm::recognise`] given the robot's planar model (or why it has none), so that a
    /// `KinData` builds that model once.
    pub(crate) fn recognise_with(
        robot: &Robot,
        planar: &Result<PlanarModel, KinError>,
    ) -> Result<RprArm, KinError> {
        let no = |reason: String| KinError::NotRpr { robot: robot.name().to_string(), reason };
        if robot.dof() != 3 {
            return Err(no(format!(
                "it has {} joints; the closed form needs exactly 3 (revolute, prismatic, revolute)",
                robot.dof()
            )));
        }
        let kinds: Vec<JointKind> = robot.joints().iter().map(|j| j.kind).collect();
        if kinds != [JointKind::Revolute, JointKind::Prismatic, JointKind::Revolute] {
            let k: Vec<&str> = kinds.iter().map(|k| k.as_str()).collect();
            return Err(no(format!(
                "its joints are {}; the closed form needs revolute, prismatic, revolute",
                k.join(", ")
            )));
        }
        let model = planar.as_ref().map_err(|e| match e {
            KinError::NotPlanar { reason, .. } => no(format!("it is not planar ({reason})")),
            other => other.clone(),
        })?;
        let [j1, j2, j3] = [model.joints[0], model.joints[1], model.joints[2]];
        let (c1, u, c3) = (j1.v, j2.v, j3.v);
        let b = [c3[0] - c1[0], c3[1] - c1[1]];
        let bu = b[0] * u[0] + b[1] * u[1];
        let bp = [b[0] - bu * u[0], b[1] - bu * u[1]];
        let r0 = [model.p0[0] - c3[0], model.p0[1] - c3[1]];
        let h = bp[0].hypot(bp[1]);
        // e1 ⟂ u with b⊥ = h e1; when the slide line passes through the base axis (h = 0)
        // any perpendicular does: take -perp(u).
        let e1 = if h > 1e-12 { [bp[0] / h, bp[1] / h] } else { [u[1], -u[0]] };
        let sigma = (e1[0] * u[1] - e1[1] * u[0]).signum();
        let lim = |i: usize| robot.joint(i).limits;
        Ok(RprArm {
            s1: j1.s,
            s3: j3.s,
            c1,
            bu,
            beta0: e1[1].atan2(e1[0]),
            sigma,
            r0,
            phi0: model.phi0,
            l1: h,
            l3: r0[0].hypot(r0[1]),
            limits: [lim(0), lim(1), lim(2)],
        })
    }

    /// Distance of the base joint's axis from the prismatic joint's line, m (the report's
    /// l1 = a of joint 2): the smallest reachable wrist distance.
    pub fn l1(&self) -> f64 {
        self.l1
    }

    /// Distance from the wrist axis to the tool point, m (the report's l3 = the tool's a).
    pub fn l3(&self) -> f64 {
        self.l3
    }

    /// Every branch for the planar target, `[d2+, d2-]`, each flagged within or outside
    /// the joint limits. Allocates nothing.
    ///
    /// Errors: [`KinError::Unreachable`] (with the shortfall), [`KinError::NotFinite`],
    /// [`KinError::InfiniteSolutions`] (wrist point on the base axis with l1 = 0).
    ///
    /// ```
    /// use rpr_kin::{PlanarPose, RprArm};
    /// let arm = RprArm::recognise(&rpr_dh::Robot::report_arm()).unwrap();
    /// let [plus, minus] = arm.solve(PlanarPose::new(1.5, 2.0, std::f64::consts::FRAC_PI_2)).unwrap();
    /// assert!((plus.q[1] - 1.7464249).abs() < 1e-7 && plus.within_limits);
    /// assert!((minus.q[1] + 1.7464249).abs() < 1e-7 && !minus.within_limits); // d2 < 0 is below the limit
    /// ```
    pub fn solve(&self, target: PlanarPose) -> Result<[RprSolution; 2], KinError> {
        let PlanarPose { x, y, phi } = target;
        if !(x.is_finite() && y.is_finite() && phi.is_finite()) {
            let (index, value) =
                [x, y, phi].into_iter().enumerate().find(|(_, v)| !v.is_finite()).unwrap_or((0, x));
            return Err(KinError::NotFinite { what: "target pose", index, value });
        }
        let (sp, cp) = trig::sin_cos(phi - self.phi0);
        let r0 = self.r0;
        let w = [x - self.c1[0] - (cp * r0[0] - sp * r0[1]), y - self.c1[1] - (sp * r0[0] + cp * r0[1])];
        let ww = w[0] * w[0] + w[1] * w[1];
        if !ww.is_finite() {
            return Err(KinError::Overflow { x, y, phi, quantity: "the wrist distance squared |w|^2" });
        }
        let ll = self.l1 * self.l1;
        let disc = ww - ll;
        let r = if disc >= 0.0 {
            disc.sqrt()
        } else if disc >= -1e-12 * ll {
            // Rounding just inside the boundary (relative to l1^2: an absolute tolerance
            // would take the whole hole of a micro-scale arm for its boundary).
            0.0
        } else {
            let distance = ww.sqrt();
            return Err(KinError::Unreachable {
                x,
                y,
                phi,
                distance,
                minimum: self.l1,
                short: self.l1 - distance,
            });
        };
        if ww == 0.0 {
            // |b + q2 u| = |w| = 0: only possible with l1 = 0, and then every theta1 works.
            return Err(KinError::InfiniteSolutions {
                pose: target.to_string(),
                reason: "the wrist point lies on the base joint's axis, so every theta1 reaches it",
            });
        }
        // v = b + q2 u = l1 e1 ± r u has angle beta0 ± sigma·gamma, gamma = atan2(r, l1); the
        // base turns v onto w: s1 q1 = angle(w) − angle(v). Both atan2 run in parallel with
        // nothing after the sqrt but one of them.
        let aw = trig::atan2(w[1], w[0]) - self.beta0;
        let sg = self.sigma * trig::atan2(r, self.l1);
        let sols = [
            self.branch(RprBranch::D2Plus, phi, r - self.bu, aw - sg),
            self.branch(RprBranch::D2Minus, phi, -r - self.bu, aw + sg),
        ];
        if sols.iter().any(|s| s.q.iter().any(|v| !v.is_finite())) {
            return Err(KinError::Overflow { x, y, phi, quantity: "a joint value of the solution" });
        }
        Ok(sols)
    }

    /// One branch's joint vector from its slide `q2` and base angle `th` (rad), wrapped and
    /// checked against the limits.
    #[inline(always)]
    fn branch(&self, branch: RprBranch, phi: f64, q2: f64, th: f64) -> RprSolution {
        let q1 = fit_angle(self.s1 * th, &self.limits[0]);
        let q3 = fit_angle(self.s3 * (phi - self.phi0 - th), &self.limits[2]);
        // `&`, not `&&`: no data-dependent branches
        let within_limits =
            inside(&self.limits[0], q1) & inside(&self.limits[1], q2) & inside(&self.limits[2], q3);
        RprSolution { q: [q1, q2, q3], branch, within_limits }
    }
}

/// `lower <= q <= upper` without a branch.
#[inline(always)]
fn inside(lim: &Limits, q: f64) -> bool {
    (lim.lower <= q) & (q <= lim.upper)
}

/// Wraps to (−pi, pi]; when that is outside the limits but a 2 pi shift is inside, the shift.
#[inline]
fn fit_angle(a: f64, lim: &Limits) -> f64 {
    let w = wrap_angle(a);
    if inside(lim, w) {
        w
    } else if lim.contains(w + TAU) {
        w + TAU
    } else if lim.contains(w - TAU) {
        w - TAU
    } else {
        w
    }
}

/// Closed-form inverse kinematics of an RPR arm (both branches, `[d2+, d2-]`), using the
/// structure recognised when the `KinData` was built. Allocates nothing.
///
/// Errors: [`KinError::NotRpr`] (saying why the structure is not RPR), and those of
/// [`RprArm::solve`].
///
/// ```
/// use rpr_kin::{PlanarPose, KinData, ik_closed_form};
/// let robot = rpr_dh::Robot::report_arm();
/// let ws = KinData::new(&robot);
/// let sols = ik_closed_form(&robot, &ws, PlanarPose::new(1.6, -2.0, 0.0)).unwrap();
/// assert!((sols[0].q[1] - 2.0).abs() < 1e-12 && sols[0].q[0].abs() < 1e-12);
/// ```
pub fn ik_closed_form(robot: &Robot, ws: &KinData, target: PlanarPose) -> Result<[RprSolution; 2], KinError> {
    ws.check(robot);
    match &ws.rpr {
        Ok(arm) => arm.solve(target),
        Err(reason) => Err(KinError::NotRpr { robot: ws.name.clone(), reason: reason.clone() }),
    }
}
