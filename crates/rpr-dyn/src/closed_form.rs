//! The RPR arm's dynamics in closed form (PHYSICS.md), a second implementation independent
//! of the recursive algorithms, with fixed-size types.
//!
//! # Model
//!
//! q = (theta1, d2, theta3) on Craig's modified DH table
//!
//! | i | alpha_{i-1} | a_{i-1} | d_i | theta_i | joint |
//! |---|---|---|---|---|---|
//! | 1 | 0 | 0 | any | t1 + offset | revolute |
//! | 2 | pi/2 | l1 | d2 + offset | 0 | prismatic |
//! | 3 | -pi/2 | 0 | any | t3 + offset | revolute |
//!
//! Every revolute axis is parallel to the base z, so every link turns about z only and
//! the Lagrangian is exact with these inertial parameters, read from the robot file:
//! link 1: mass m1, COM (r1, 0, ·) in frame 1, `Izz1` about the COM; link 2: mass m2 at
//! the origin of frame 2 (COM (0, ·, 0): its y2 = z1 component leaves the plane), `Iyy2`
//! (its axis y2 is z1); link 3: mass m3, COM (r3, 0, ·) in frame 3, `Izz3`. The other
//! inertia entries never enter (the angular velocities are along z). The report's arm has
//! r1 = l1/2, r3 = l3/2, Izz = m l²/12, Iyy2 = 0. Gravity may point anywhere: its
//! out-of-plane part does no work.
//!
//! With `mu = m2 + m3`, `k = m3 r3`, `J1 = Izz1 + m1 r1² + Iyy2`, `J3 = Izz3 + m3 r3²`,
//! `P = l1 c3 − d2 s3`, `Q = l1 s3 + d2 c3` (so `∂P/∂d2 = −s3`, `∂P/∂t3 = −Q`):
//!
//! ```text
//! M11 = J1 + J3 + mu (l1² + d2²) + 2 k P     M12 = −(mu l1 + k c3)    M13 = J3 + k P
//! M22 = mu                                   M23 = −k c3              M33 = J3
//! ```
//!
//! (PHYSICS.md's M with r = l/2, Izz = m l²/12.) The only non-zero partial derivatives are
//! `∂2 M11 = 2a`, `∂3 M11 = −2b`, `∂3 M12 = s`, `∂2 M13 = −s`, `∂3 M13 = −b`, `∂3 M23 = s`
//! with `a = mu d2 − k s3`, `b = k Q`, `s = k s3`. The Christoffel symbols
//! `Γ_ijk = ½ (∂k M_ij + ∂j M_ik − ∂i M_jk)` that are not zero are
//! `Γ112 = a`, `Γ113 = Γ133 = −b`, `Γ211 = −a`, `Γ213 = Γ233 = s`, `Γ311 = b`, `Γ312 = −s`
//! (and their j↔k mirrors), so `C_ij = Σ_k Γ_ijk qd_k` is
//!
//! ```text
//!      [ a v2 − b w3     a w1    −b (w1 + w3) ]
//! C =  [ −a w1 + s w3    0        s (w1 + w3) ]      (w1, v2, w3) = qd
//!      [ b w1 − s v2    −s w1     0           ]
//! V = C qd = ( 2 a w1 v2 − b w3 (2 w1 + w3),  −mu d2 w1² + s (w1 + w3)²,  b w1² − 2 s w1 v2 )
//! ```
//!
//! (V agrees with the peers' hand-derived C header.) With `U = −Σ m g·p_com`,
//! `u = (c1, s1)`, `n = (−s1, c1)`, `e⊥ = (−s13, c13)` and `A = m1 r1 + mu l1`:
//!
//! ```text
//! G1 = −[A g·n + mu d2 g·u + k g·e⊥]    G2 = mu g·n    G3 = −k g·e⊥
//! ```
//!
//! which for `g = (0, −g, 0)` is PHYSICS.md's `G1 = g [m1 l1 c1/2 + mu (l1 c1 + d2 s1)
//! + m3 l3 c13/2]`, `G2 = −mu g c1`, `G3 = m3 g l3 c13/2`.
//!
//! The joints' armature and friction ([`crate::drive`]) add `Ia_j` to `M_jj` and
//! `Ia_j qdd_j + b_j qd_j + fc_j sign(qd_j)` to `tau_j`, as in the recursive algorithms;
//! `V` and `G` stay the rigid bodies'.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix3, Vector3};
use rpr_dh::trig::kernel::mad;
use rpr_dh::trig::sin_cos;
use rpr_dh::{JointKind, MotionRow, Robot};

use crate::DynError;

/// Tolerance of the structure checks (rad for angles, m for lengths).
const TOL: f64 = 1e-9;

/// The closed-form dynamics of an RPR arm, built from its robot file.
///
/// ```
/// use nalgebra::Vector3;
/// use rpr_dyn::{RprClosedForm, rnea_alloc};
/// let robot = rpr_dh::Robot::report_arm();
/// let cf = RprClosedForm::from_robot(&robot).unwrap();
/// let (q, qd, qdd) = (Vector3::new(0.3, 2.0, -0.4), Vector3::new(0.5, -0.2, 1.0), Vector3::new(1.0, 2.0, 3.0));
/// let tau = cf.tau(&q, &qd, &qdd);
/// let generic = rnea_alloc(&robot, q.as_slice(), qd.as_slice(), qdd.as_slice()).unwrap();
/// assert!((0..3).all(|i| (tau[i] - generic[i]).abs() < 1e-10));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RprClosedForm {
    /// Joint offsets added to q (theta1 rad, d2 m, theta3 rad).
    pub(crate) offset: Vector3<f64>,
    pub(crate) l1: f64,
    pub(crate) mu: f64,
    pub(crate) k: f64,
    pub(crate) j3: f64,
    /// J1 + J3 + mu l1²
    pub(crate) c0: f64,
    /// mu l1
    pub(crate) mul1: f64,
    /// A = m1 r1 + mu l1
    pub(crate) a: f64,
    /// In-plane gravity (gx, gy), m/s^2.
    pub(crate) gx: f64,
    pub(crate) gy: f64,
    /// The products [`body`] needs, folded once.
    pub(crate) folded: Constants,
}

impl RprClosedForm {
    /// Reads the lengths, masses, inertias and gravity of an arm with the RPR structure
    /// (see the module docs); [`DynError::NotRpr`] names the first joint and field that
    /// differ from it.
    pub fn from_robot(robot: &Robot) -> Result<RprClosedForm, DynError> {
        let bad = |reason: String| DynError::NotRpr { robot: robot.name().to_string(), reason };
        if robot.dof() != 3 {
            return Err(bad(format!("it has {} joints, the RPR arm has 3", robot.dof())));
        }
        // The closed form reads the motion chain (rpr-dh's geometry module): Craig rows
        // between frames whose z is each joint's axis, the links' data in those frames, and
        // gravity in the base frame, whatever form (standard or modified DH, origin and
        // axis) the file used.
        let chain = robot.motion_chain();
        let j = robot.joints();
        let mut rows = [(0.0, 0.0, 0.0, 0.0); 3];
        let mut links = [(Vector3::zeros(), Matrix3::zeros()); 3];
        for i in 0..3 {
            rows[i] = match chain.rows[i] {
                MotionRow::Dh { alpha, a, theta, d } => (alpha, a, theta, d),
                MotionRow::General(_) => {
                    return Err(bad(format!(
                        "joint {} ({:?}) is not placed by a DH row from the previous joint's axis",
                        i + 1,
                        j[i].name
                    )));
                }
            };
            links[i] = chain.link_in_motion_frame(i, &j[i].link.com, &j[i].link.inertia);
        }
        let kinds = [JointKind::Revolute, JointKind::Prismatic, JointKind::Revolute];
        for (i, (joint, kind)) in j.iter().zip(kinds).enumerate() {
            if joint.kind != kind {
                return Err(bad(format!(
                    "joint {} ({:?}) is {}, the RPR arm's joint {} is {}",
                    i + 1,
                    joint.name,
                    joint.kind.as_str(),
                    i + 1,
                    kind.as_str()
                )));
            }
        }
        let want = |i: usize, field: &str, value: f64, expected: f64, what: &str| {
            if (value - expected).abs() <= TOL {
                Ok(())
            } else {
                Err(bad(format!(
                    "joint {} ({:?}) has {field} = {value}, the closed form needs {expected} ({what})",
                    i + 1,
                    j[i].name
                )))
            }
        };
        want(0, "alpha", rows[0].0, 0.0, "the base axis is z0")?;
        want(0, "a", rows[0].1, 0.0, "joint 1 on the base origin")?;
        want(1, "alpha", rows[1].0, FRAC_PI_2, "the slide lies in the plane")?;
        want(1, "theta", rows[1].2, 0.0, "no twist of the slide")?;
        want(2, "alpha", rows[2].0, -FRAC_PI_2, "the wrist axis parallel to z0")?;
        want(2, "a", rows[2].1, 0.0, "the wrist on the slide")?;
        let (l1, m1, m2, m3) = (rows[1].1, j[0].link.mass, j[1].link.mass, j[2].link.mass);
        want(0, "link.com[1]", links[0].0.y, 0.0, "link 1's COM on x1")?;
        want(1, "link.com[0]", links[1].0.x, 0.0, "link 2's COM on the slide axis")?;
        want(1, "link.com[2]", links[1].0.z, 0.0, "link 2's COM at the slide point")?;
        want(2, "link.com[1]", links[2].0.y, 0.0, "link 3's COM on x3")?;
        let (r1, r3) = (links[0].0.x, links[2].0.x);
        let izz1 = links[0].1[(2, 2)];
        let iyy2 = links[1].1[(1, 1)];
        let izz3 = links[2].1[(2, 2)];
        let mu = m2 + m3;
        let k = m3 * r3;
        let j1 = izz1 + m1 * r1 * r1 + iyy2;
        let j3 = izz3 + m3 * r3 * r3;
        let g = chain.gravity;
        let offset = Vector3::new(rows[0].2, rows[1].3, rows[2].2);
        let (c0, mul1, a) = (j1 + j3 + mu * l1 * l1, mu * l1, m1 * r1 + mu * l1);
        let folded = Constants {
            drive: robot.has_drive_terms(),
            ia: std::array::from_fn(|i| j[i].armature),
            fv: std::array::from_fn(|i| j[i].friction.viscous),
            fc: std::array::from_fn(|i| j[i].friction.coulomb),
            o1: offset.x,
            o2: offset.y,
            o3: offset.z,
            mu,
            k,
            kl1: k * l1,
            j3,
            c0,
            mul1,
            agx: a * g.x,
            agy: a * g.y,
            mugx: mu * g.x,
            mugy: mu * g.y,
            kgx: k * g.x,
            kgy: k * g.y,
        };
        Ok(RprClosedForm { offset, l1, mu, k, j3, c0, mul1, a, gx: g.x, gy: g.y, folded })
    }

    /// Inverse dynamics `tau = M qdd + V + G + Ia qdd + F(qd)` (N m, N, N m; the joints'
    /// armature and friction skipped when the robot has none). Allocates nothing.
    #[inline]
    pub fn tau(&self, q: &Vector3<f64>, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> Vector3<f64> {
        let mut t = self.rigid(q, qd, qdd);
        if self.folded.drive {
            t = drive_terms::<false>(&self.folded, (*qd).into(), (*qdd).into(), t);
        }
        Vector3::from(t)
    }

    /// The rigid bodies' `M qdd + V + G`.
    #[inline(always)]
    fn rigid(&self, q: &Vector3<f64>, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> [f64; 3] {
        let (s1, c1) = sin_cos(q.x + self.offset.x);
        let (s3, c3) = sin_cos(q.z + self.offset.z);
        body::<false>(&self.folded, [s1, c1, s3, c3], (*q).into(), (*qd).into(), (*qdd).into())
    }

    /// `g·n`, `g·u`, `g·e⊥` with `u = (c1, s1)`, `n = (−s1, c1)`, `e⊥ = (−s13, c13)`.
    #[inline(always)]
    fn gravity_dots(&self, s1: f64, c1: f64, s3: f64, c3: f64) -> (f64, f64, f64) {
        let c13 = c1 * c3 - s1 * s3;
        let s13 = s1 * c3 + c1 * s3;
        (-self.gx * s1 + self.gy * c1, self.gx * c1 + self.gy * s1, -self.gx * s13 + self.gy * c13)
    }

    /// The mass matrix `M(q)` (symmetric; kg, kg m, kg m^2), with the joints' armature on
    /// its diagonal.
    pub fn mass_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        let (d2, t3) = (q.y + self.offset.y, q.z + self.offset.z);
        let (s3, c3) = sin_cos(t3);
        let kp = self.k * (self.l1 * c3 - d2 * s3);
        let m11 = self.c0 + self.mu * d2 * d2 + 2.0 * kp;
        let m12 = -(self.mul1 + self.k * c3);
        let m13 = self.j3 + kp;
        let m23 = -self.k * c3;
        let ia = &self.folded.ia;
        Matrix3::new(m11 + ia[0], m12, m13, m12, self.mu + ia[1], m23, m13, m23, self.j3 + ia[2])
    }

    /// The Coriolis matrix `C(q, qd)` from the Christoffel symbols of M (module docs):
    /// `C qd = V` and `Mdot − 2C` is skew-symmetric.
    pub fn coriolis(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
        let (d2, t3) = (q.y + self.offset.y, q.z + self.offset.z);
        let (s3, c3) = sin_cos(t3);
        let (w1, v2, w3) = (qd.x, qd.y, qd.z);
        let s = self.k * s3;
        let a = self.mu * d2 - s;
        let b = self.k * (self.l1 * s3 + d2 * c3);
        Matrix3::new(
            a * v2 - b * w3,
            a * w1,
            -b * (w1 + w3),
            -a * w1 + s * w3,
            0.0,
            s * (w1 + w3),
            b * w1 - s * v2,
            -s * w1,
            0.0,
        )
    }

    /// The velocity terms `V(q, qd) = C(q, qd) qd` (rigid bodies; no friction).
    pub fn velocity_terms(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from(self.rigid(q, qd, &Vector3::zeros())) - self.gravity(q)
    }

    /// The gravity torques `G(q) = ∂U/∂q`.
    pub fn gravity(&self, q: &Vector3<f64>) -> Vector3<f64> {
        let (t1, d2, t3) = (q.x + self.offset.x, q.y + self.offset.y, q.z + self.offset.z);
        let (s1, c1) = sin_cos(t1);
        let (s3, c3) = sin_cos(t3);
        let (gn, gu, ge) = self.gravity_dots(s1, c1, s3, c3);
        Vector3::new(-(self.a * gn + self.mu * d2 * gu + self.k * ge), self.mu * gn, -self.k * ge)
    }
}

/// The constants of the closed form (module docs):
/// `mu = m2 + m3`, `k = m3 r3`, `J1 = Izz1 + m1 r1² + Iyy2`, `J3 = Izz3 + m3 r3²`,
/// `A = m1 r1 + mu l1`, with the gravity products folded in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Constants {
    /// Some joint has armature or friction (then [`drive_terms`] adds them).
    pub(crate) drive: bool,
    /// Armature, viscous and Coulomb coefficients per joint.
    pub(crate) ia: [f64; 3],
    pub(crate) fv: [f64; 3],
    pub(crate) fc: [f64; 3],
    /// Joint offsets (rad, m, rad).
    pub(crate) o1: f64,
    pub(crate) o2: f64,
    pub(crate) o3: f64,
    pub(crate) mu: f64,
    pub(crate) k: f64,
    /// k l1
    pub(crate) kl1: f64,
    pub(crate) j3: f64,
    /// J1 + J3 + mu l1²
    pub(crate) c0: f64,
    /// mu l1
    pub(crate) mul1: f64,
    /// A gx, A gy, mu gx, mu gy, k gx, k gy (in-plane gravity, m/s^2)
    pub(crate) agx: f64,
    pub(crate) agy: f64,
    pub(crate) mugx: f64,
    pub(crate) mugy: f64,
    pub(crate) kgx: f64,
    pub(crate) kgy: f64,
}

/// `tau + Ia qdd + b qd + fc sign(qd)` per joint: the joints' terms of [`crate::drive`], for
/// [`RprClosedForm::tau`] and the batch kernel.
#[inline(always)]
pub(crate) fn drive_terms<const FMA: bool>(
    c: &Constants,
    qd: [f64; 3],
    qdd: [f64; 3],
    tau: [f64; 3],
) -> [f64; 3] {
    let m = mad::<FMA>;
    std::array::from_fn(|j| {
        m(c.ia[j], qdd[j], m(c.fv[j], qd[j], m(c.fc[j], rpr_dh::Friction::sign(qd[j]), tau[j])))
    })
}

/// One state of the rigid closed form, `tau = M qdd + V + G` (module docs), given the sines and
/// cosines `[s1, c1, s3, c3]` of the offset angles `theta1 + o1`, `theta3 + o3`: the one
/// definition of the formula, for [`RprClosedForm::tau`] (unfused) and the batch kernel
/// (`crate::batch`, fused under AVX2 + FMA).
#[inline(always)]
pub(crate) fn body<const FMA: bool>(
    c: &Constants,
    sc: [f64; 4],
    q: [f64; 3],
    qd: [f64; 3],
    qdd: [f64; 3],
) -> [f64; 3] {
    let m = mad::<FMA>;
    let [s1, c1, s3, c3] = sc;
    let d2 = q[1] + c.o2;
    let [w1, v2, w3] = qd;
    let [a1, a2, a3] = qdd;
    let kc3 = c.k * c3;
    let ks3 = c.k * s3;
    // k P = k (l1 c3 - d2 s3), b = k Q = k (l1 s3 + d2 c3), a = mu d2 - k s3
    let kp = m(-d2, ks3, c.kl1 * c3);
    let b = m(d2, kc3, c.kl1 * s3);
    let mud2 = c.mu * d2;
    let a = mud2 - ks3;
    let m11 = m(mud2, d2, m(2.0, kp, c.c0));
    let m12 = -(c.mul1 + kc3);
    let m13 = c.j3 + kp;
    let m23 = -kc3;
    let ww = w1 + w3;
    let w1v2 = w1 * v2;
    let w1w1 = w1 * w1;
    // V = (2 a w1 v2 - b w3 (2 w1 + w3), -mu d2 w1² + k s3 (w1 + w3)², b w1² - 2 k s3 w1 v2)
    let v1 = m(2.0 * a, w1v2, -(b * w3 * (w1 + ww)));
    let vv2 = m(-mud2, w1w1, ks3 * ww * ww);
    let v3 = m(b, w1w1, -2.0 * ks3 * w1v2);
    // G1 = -(A g·n + mu d2 g·u + k g·e⊥), G2 = mu g·n, G3 = -k g·e⊥
    // with g·n = -gx s1 + gy c1, g·u = gx c1 + gy s1, g·e⊥ = -gx s13 + gy c13
    let c13 = m(c1, c3, -(s1 * s3));
    let s13 = m(s1, c3, c1 * s3);
    let agn = m(-c.agx, s1, c.agy * c1);
    let mugn = m(-c.mugx, s1, c.mugy * c1);
    let mugu = m(c.mugx, c1, c.mugy * s1);
    let kge = m(-c.kgx, s13, c.kgy * c13);
    let g1 = -m(mugu, d2, agn + kge);
    let g2 = mugn;
    let g3 = -kge;
    [
        m(m11, a1, m(m12, a2, m(m13, a3, v1 + g1))),
        m(m12, a1, m(c.mu, a2, m(m23, a3, vv2 + g2))),
        m(m13, a1, m(m23, a2, m(c.j3, a3, v3 + g3))),
    ]
}
