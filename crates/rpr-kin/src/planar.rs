//! The planar pose (x, y, phi) of an arm whose motion stays in planes parallel to the base
//! x-y plane, from a two-dimensional product of exponentials.
//!
//! For a planar arm ([`Robot::is_planar`]) every revolute axis is `s_i · z` (`s_i = ±1`)
//! through a point `c_i` and every prismatic axis a direction `u_i` in the plane. At q = 0
//! these, the tool point `p0` and the tool x-axis angle `phi0` are read off the 3-D forward
//! kinematics once (in [`KinData::new`](crate::KinData::new)). Then
//!
//! ```text
//! G(q) = g_1(q_1) · g_2(q_2) ··· g_n(q_n),   (x, y) = G(q) p0,   phi = phi0 + Σ_revolute s_i q_i
//! ```
//!
//! with `g_i` a rotation by `s_i q_i` about `c_i` or a translation by `q_i u_i` (the
//! spatial product of exponentials, Lynch & Park ch. 4, restricted to the plane). The
//! current centre of joint i is `G_{i-1}(c_i)` and its direction `R(G_{i-1}) u_i`, which
//! is all the planar Jacobian needs. Cost per joint: one complex multiply and, for a
//! revolute joint, one `sin_cos`.

use rpr_dh::{JointKind, Robot};

use crate::data::KinData;
use crate::error::{KinError, check_vec};
use crate::forward::{Axis, Rt, compile, fk_core};
use crate::pose::{PlanarPose, wrap_angle};
use rpr_dh::trig;

/// Tolerance of the planar checks on unit vectors.
const PLANAR_TOL: f64 = 1e-9;

/// One joint of the planar model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PlanarJoint {
    pub kind: JointKind,
    /// Revolute: +1 or -1, the axis's direction along base z. Prismatic: 0.
    pub s: f64,
    /// Revolute: the centre (x, y) at q = 0, m. Prismatic: the unit direction at q = 0.
    pub v: [f64; 2],
}

/// The planar model of an arm (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PlanarModel {
    pub joints: Vec<PlanarJoint>,
    /// Tool point at q = 0, m.
    pub p0: [f64; 2],
    /// Tool x-axis angle at q = 0, rad, in (-pi, pi].
    pub phi0: f64,
    /// Tool point height (constant for a planar arm), m.
    pub z: f64,
}

/// `z × v` for v in the plane: a quarter turn counter-clockwise.
#[inline(always)]
pub(crate) fn perp(v: [f64; 2]) -> [f64; 2] {
    [-v[1], v[0]]
}

impl PlanarModel {
    /// Reads the planar model off the robot, or says why it is not planar.
    pub(crate) fn new(robot: &Robot) -> Result<PlanarModel, KinError> {
        let not_planar = |reason: String| KinError::NotPlanar { robot: robot.name().to_string(), reason };
        let n = robot.dof();
        let rows = compile(robot);
        let mut rts = vec![crate::Pose::identity(); n + 1];
        let mut axes = vec![Axis::default(); n];
        let q0 = vec![0.0; n];
        fk_core::<false>(&rows, &q0, &mut rts, Some(&mut axes));
        let mut joints = Vec::with_capacity(n);
        for (i, (j, ax)) in robot.joints().iter().zip(&axes).enumerate() {
            let z = ax.z;
            match j.kind {
                JointKind::Revolute => {
                    if (z.z.abs() - 1.0).abs() > PLANAR_TOL {
                        return Err(not_planar(format!(
                            "joint {} ({}) is revolute about ({}, {}, {}) at q = 0, not about base z",
                            i + 1,
                            rpr_dh::text::quote(&j.name),
                            rpr_dh::text::num(z.x),
                            rpr_dh::text::num(z.y),
                            rpr_dh::text::num(z.z)
                        )));
                    }
                    joints.push(PlanarJoint { kind: j.kind, s: z.z.signum(), v: [ax.p.x, ax.p.y] });
                }
                JointKind::Prismatic => {
                    if z.z.abs() > PLANAR_TOL {
                        return Err(not_planar(format!(
                            "joint {} ({}) slides along ({}, {}, {}) at q = 0, out of the base x-y plane",
                            i + 1,
                            rpr_dh::text::quote(&j.name),
                            rpr_dh::text::num(z.x),
                            rpr_dh::text::num(z.y),
                            rpr_dh::text::num(z.z)
                        )));
                    }
                    let l = (z.x * z.x + z.y * z.y).sqrt();
                    joints.push(PlanarJoint { kind: j.kind, s: 0.0, v: [z.x / l, z.y / l] });
                }
            }
        }
        if !robot.is_planar() {
            return Err(not_planar(
                "a joint axis leaves the planar directions away from q = 0 (Robot::is_planar is false)"
                    .into(),
            ));
        }
        let t = Rt::from_pose(&rts[n]);
        let (xx, xy) = (t.x[0], t.x[1]);
        if (xx * xx + xy * xy).sqrt() < 1e-6 {
            return Err(not_planar(
                "the tool x axis is parallel to base z, so the tool angle phi is undefined".into(),
            ));
        }
        Ok(PlanarModel { joints, p0: [t.p[0], t.p[1]], phi0: wrap_angle(xy.atan2(xx)), z: t.p[2] })
    }

    /// The planar pose at `q`; with `pc`, also each joint's current centre (revolute) or
    /// direction (prismatic).
    #[inline(always)]
    pub(crate) fn eval(&self, q: &[f64], mut pc: Option<&mut [[f64; 2]]>) -> PlanarPose {
        // G = (rotation (c, s), translation t)
        let (mut c, mut s) = (1.0, 0.0);
        let mut t = [0.0, 0.0];
        let mut phi = self.phi0;
        for (i, j) in self.joints.iter().enumerate() {
            let qi = q[i];
            match j.kind {
                JointKind::Revolute => {
                    // current centre G(v)
                    let cc = [c * j.v[0] - s * j.v[1] + t[0], s * j.v[0] + c * j.v[1] + t[1]];
                    if let Some(pc) = pc.as_deref_mut() {
                        pc[i] = cc;
                    }
                    let th = j.s * qi;
                    phi += th;
                    let (st, ct) = trig::sin_cos(th);
                    let (nc, ns) = (c * ct - s * st, s * ct + c * st);
                    c = nc;
                    s = ns;
                    // new t = G(v) - R_new v
                    t = [cc[0] - (c * j.v[0] - s * j.v[1]), cc[1] - (s * j.v[0] + c * j.v[1])];
                }
                JointKind::Prismatic => {
                    let u = [c * j.v[0] - s * j.v[1], s * j.v[0] + c * j.v[1]];
                    if let Some(pc) = pc.as_deref_mut() {
                        pc[i] = u;
                    }
                    t[0] += qi * u[0];
                    t[1] += qi * u[1];
                }
            }
        }
        PlanarPose {
            x: c * self.p0[0] - s * self.p0[1] + t[0],
            y: s * self.p0[0] + c * self.p0[1] + t[1],
            phi,
        }
    }
}

/// The planar pose (x m, y m, phi rad) of the tool at `q`, for a planar arm; `phi` is
/// continuous in q, not wrapped (see [`PlanarPose`]). Allocates nothing.
///
/// Errors: [`KinError::NotPlanar`] (the arm is not planar, with the joint that breaks it),
/// [`KinError::Dimension`], [`KinError::NotFinite`].
///
/// ```
/// use rpr_kin::{KinData, planar_pose};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let p = planar_pose(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
/// assert!((p.x - 1.6).abs() < 1e-12 && (p.y + 2.0).abs() < 1e-12 && p.phi == 0.0);
/// ```
pub fn planar_pose(robot: &Robot, ws: &KinData, q: &[f64]) -> Result<PlanarPose, KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    Ok(ws.planar_model()?.eval(q, None))
}
