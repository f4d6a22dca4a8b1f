//! RNEA on `LANES` states at once: the recursion of `rnea.rs` with every scalar replaced by
//! a short array of lanes, one state per lane, so that each vector operation of the
//! recursion becomes one SIMD instruction (the compiler's straight-line vectoriser turns
//! the fixed-length lane loops into AVX2 code under the run-time dispatch of
//! [`crate::batch`]).
//!
//! Per body, in its motion frame `J_i` (see `rnea.rs` for the equations and the sources):
//! the joint transform `R = Rc Rz(q)`, `p = pc` (revolute; the sine and cosine from the
//! vectorisable [`rpr_dh::trig::sin_cos`]) or `R = Rc`, `p = pc + Rc e_z q` (prismatic); the outward
//! pass for `w`, `wd`, `a` and the body's net force and moment; the inward pass for the
//! joint forces, to which the joints' armature and friction ([`crate::drive`]) are added
//! when the robot has any (a second copy of the kernel, chosen once per call). The body
//! constants are computed here from the robot as in [`crate::DynData::new`], so the two
//! implementations share no code.

use std::array::from_fn;

use nalgebra::{Matrix3, Vector3};
use rpr_dh::{JointKind, Robot};

use rpr_dh::trig::SINCOS_LIMIT;
use rpr_dh::trig::kernel::{mad, sin_cos_kernel};

/// States per lane group.
pub(crate) const LANES: usize = 4;

type Ln = [f64; LANES];
type V3 = [Ln; 3];
type M3 = [[Ln; 3]; 3];

/// Constants of body i in its motion frame `J_i` (row-major matrices).
#[derive(Debug, Clone, Copy)]
struct Body {
    revolute: bool,
    /// Rotation and origin of the axis frame in `J_{i-1}`.
    rc: [[f64; 3]; 3],
    pc: [f64; 3],
    mass: f64,
    /// First moment `m c`, kg m.
    h: [f64; 3],
    /// Inertia about the origin of `J_i`, kg m^2.
    io: [[f64; 3]; 3],
    /// The joint's armature, viscous and Coulomb coefficients.
    ia: f64,
    fv: f64,
    fc: f64,
}

/// Per-call state of body i over the lanes.
#[derive(Debug, Clone, Copy)]
struct Node {
    r: M3,
    p: V3,
    f: V3,
    n: V3,
}

const ZERO: Ln = [0.0; LANES];
const NODE: Node = Node { r: [[ZERO; 3]; 3], p: [ZERO; 3], f: [ZERO; 3], n: [ZERO; 3] };

/// The buffers of the lane-parallel RNEA for one robot.
#[derive(Debug, Clone)]
pub(crate) struct LaneRnea {
    bodies: Vec<Body>,
    nodes: Vec<Node>,
    /// Some joint has armature or friction.
    drive: bool,
    /// The last, partial group of a batch, padded: q, qd, qdd, tau (dof x LANES each).
    pad: Vec<f64>,
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    from_fn(|r| from_fn(|c| m[(r, c)]))
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl LaneRnea {
    pub(crate) fn new(robot: &Robot) -> LaneRnea {
        let placements = robot.placements();
        let bodies = robot
            .joints()
            .iter()
            .enumerate()
            .map(|(i, joint)| {
                let pl = &placements[i];
                let before = if i == 0 { pl.pre } else { placements[i - 1].post * pl.pre };
                let post_r = *pl.post.rotation.to_rotation_matrix().matrix();
                let link = &joint.link;
                let c = post_r * link.com + pl.post.translation.vector;
                let ic = post_r * link.inertia * post_r.transpose();
                let io = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * link.mass;
                Body {
                    revolute: joint.kind == JointKind::Revolute,
                    rc: rows(before.rotation.to_rotation_matrix().matrix()),
                    pc: arr(&before.translation.vector),
                    mass: link.mass,
                    h: arr(&(c * link.mass)),
                    io: rows(&((io + io.transpose()) * 0.5)),
                    ia: joint.armature,
                    fv: joint.friction.viscous,
                    fc: joint.friction.coulomb,
                }
            })
            .collect();
        let n = robot.dof();
        LaneRnea {
            bodies,
            nodes: vec![NODE; n],
            drive: robot.has_drive_terms(),
            pad: vec![0.0; 4 * n * LANES],
        }
    }

    pub(crate) fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Torques of states `from..to` of a joint-major batch of `n` states (lengths checked
    /// by the caller), into `tau`, a joint-major batch of `n_out` states, at states
    /// `out_from..out_from + (to - from)`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run(
        &mut self,
        gravity: Vector3<f64>,
        (q, qd, qdd): (&[f64], &[f64], &[f64]),
        n: usize,
        (from, to): (usize, usize),
        tau: &mut [f64],
        n_out: usize,
        out_from: usize,
    ) {
        // The joints' armature and friction: a kernel with them only for a robot that has them.
        let drive = self.drive;
        let args = ((q, qd, qdd), n, (from, to));
        #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
        if let Some(simd) = pulp::x86::V3::try_new() {
            // One kernel per `vectorize` call: a closure holding both is too large for the
            // compiler to inline into the AVX2+FMA context, and compiled outside it every
            // `mul_add` became a call of libm's `fma` (38 ns -> 1.3 us per state).
            match drive {
                true => simd.vectorize(
                    #[inline(always)]
                    || self.run_with::<true, true>(gravity, args, tau, n_out, out_from),
                ),
                false => simd.vectorize(
                    #[inline(always)]
                    || self.run_with::<true, false>(gravity, args, tau, n_out, out_from),
                ),
            }
            return;
        }
        match drive {
            true => self.run_with::<false, true>(gravity, args, tau, n_out, out_from),
            false => self.run_with::<false, false>(gravity, args, tau, n_out, out_from),
        }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn run_with<const F: bool, const D: bool>(
        &mut self,
        gravity: Vector3<f64>,
        ((q, qd, qdd), n, (from, to)): Inputs<'_>,
        tau: &mut [f64],
        n_out: usize,
        out_from: usize,
    ) {
        let a0 = [[-gravity.x; LANES], [-gravity.y; LANES], [-gravity.z; LANES]];
        let full = from + (to - from) / LANES * LANES;
        let mut i = from;
        while i < full {
            let at = Strides { n_in: n, i_in: i, n_out, i_out: out_from + (i - from) };
            group::<F, D>(&self.bodies, &mut self.nodes, a0, (q, qd, qdd), at, tau);
            i += LANES;
        }
        if full < to {
            // The partial last group, through padded buffers of stride LANES.
            let dof = self.bodies.len();
            let count = to - full;
            let (pq, rest) = self.pad.split_at_mut(dof * LANES);
            let (pqd, rest) = rest.split_at_mut(dof * LANES);
            let (pqdd, ptau) = rest.split_at_mut(dof * LANES);
            for j in 0..dof {
                for l in 0..LANES {
                    let (k, s) = (j * LANES + l, j * n + full + l);
                    (pq[k], pqd[k], pqdd[k]) =
                        if l < count { (q[s], qd[s], qdd[s]) } else { (0.0, 0.0, 0.0) };
                }
            }
            let at = Strides { n_in: LANES, i_in: 0, n_out: LANES, i_out: 0 };
            group::<F, D>(&self.bodies, &mut self.nodes, a0, (pq, pqd, pqdd), at, ptau);
            let o = out_from + (full - from);
            for j in 0..dof {
                tau[j * n_out + o..j * n_out + o + count]
                    .copy_from_slice(&ptau[j * LANES..j * LANES + count]);
            }
        }
    }
}

/// A joint-major batch of `n` states and the range `from..to` of them to run.
type Inputs<'a> = ((&'a [f64], &'a [f64], &'a [f64]), usize, (usize, usize));

/// Where a lane group reads and writes: joint `j` of its first state is at
/// `j * n_in + i_in` in the inputs and `j * n_out + i_out` in the output.
#[derive(Debug, Clone, Copy)]
struct Strides {
    n_in: usize,
    i_in: usize,
    n_out: usize,
    i_out: usize,
}

// ---- lane arithmetic (each a fixed-length loop the compiler turns into one instruction)

#[inline(always)]
fn add(a: Ln, b: Ln) -> Ln {
    from_fn(|l| a[l] + b[l])
}

#[inline(always)]
fn sub(a: Ln, b: Ln) -> Ln {
    from_fn(|l| a[l] - b[l])
}

#[inline(always)]
fn mul(a: Ln, b: Ln) -> Ln {
    from_fn(|l| a[l] * b[l])
}

/// `a b + c` per lane.
#[inline(always)]
fn fma<const F: bool>(a: Ln, b: Ln, c: Ln) -> Ln {
    from_fn(|l| mad::<F>(a[l], b[l], c[l]))
}

/// `a b - c d` per lane.
#[inline(always)]
fn mms<const F: bool>(a: Ln, b: Ln, c: Ln, d: Ln) -> Ln {
    fma::<F>(a, b, from_fn(|l| -(c[l] * d[l])))
}

#[inline(always)]
fn sp(x: f64) -> Ln {
    [x; LANES]
}

#[inline(always)]
fn vadd(a: V3, b: V3) -> V3 {
    [add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2])]
}

#[inline(always)]
fn cross<const F: bool>(a: &V3, b: &V3) -> V3 {
    [mms::<F>(a[1], b[2], a[2], b[1]), mms::<F>(a[2], b[0], a[0], b[2]), mms::<F>(a[0], b[1], a[1], b[0])]
}

/// `Rᵀ v`.
#[inline(always)]
fn rt_mul<const F: bool>(r: &M3, v: &V3) -> V3 {
    from_fn(|c| fma::<F>(r[2][c], v[2], fma::<F>(r[1][c], v[1], mul(r[0][c], v[0]))))
}

/// `R v`.
#[inline(always)]
fn r_mul<const F: bool>(r: &M3, v: &V3) -> V3 {
    from_fn(|i| fma::<F>(r[i][2], v[2], fma::<F>(r[i][1], v[1], mul(r[i][0], v[0]))))
}

/// `M v` for a constant matrix.
#[inline(always)]
fn c_mul<const F: bool>(m: &[[f64; 3]; 3], v: &V3) -> V3 {
    from_fn(|i| fma::<F>(sp(m[i][2]), v[2], fma::<F>(sp(m[i][1]), v[1], mul(sp(m[i][0]), v[0]))))
}

#[inline(always)]
fn load(s: &[f64], at: usize) -> Ln {
    from_fn(|l| s[at + l])
}

/// Sine and cosine of each lane; `std`'s where a lane is beyond the vectorised range.
#[inline(always)]
fn sin_cos_lanes<const F: bool>(x: Ln) -> (Ln, Ln) {
    let in_range = x.iter().fold(true, |ok, x| ok & (x.abs() <= SINCOS_LIMIT));
    let sc: [(f64, f64); LANES] =
        if in_range { from_fn(|l| sin_cos_kernel::<F>(x[l])) } else { from_fn(|l| x[l].sin_cos()) };
    (from_fn(|l| sc[l].0), from_fn(|l| sc[l].1))
}

/// `sign(x)` per lane ([`rpr_dh::Friction::sign`]).
#[inline(always)]
fn sign(x: Ln) -> Ln {
    from_fn(|l| rpr_dh::Friction::sign(x[l]))
}

/// RNEA for one group of LANES states of joint-major batches (see [`Strides`]), with the
/// joints' armature and friction when `D`.
#[inline(always)]
fn group<const F: bool, const D: bool>(
    bodies: &[Body],
    nodes: &mut [Node],
    a0: V3,
    (q, qd, qdd): (&[f64], &[f64], &[f64]),
    at: Strides,
    tau: &mut [f64],
) {
    let (n, i) = (at.n_in, at.i_in);
    let dof = bodies.len();
    let mut w = [ZERO; 3];
    let mut wd = [ZERO; 3];
    let mut a = a0;
    for (j, (b, node)) in bodies.iter().zip(nodes.iter_mut()).enumerate() {
        let (qj, qdj, qddj) = (load(q, j * n + i), load(qd, j * n + i), load(qdd, j * n + i));
        let (r, p): (M3, V3) = if b.revolute {
            let (s, c) = sin_cos_lanes::<F>(qj);
            let rc = &b.rc;
            (
                from_fn(|row| {
                    [
                        fma::<F>(sp(rc[row][0]), c, mul(sp(rc[row][1]), s)),
                        mms::<F>(sp(rc[row][1]), c, sp(rc[row][0]), s),
                        sp(rc[row][2]),
                    ]
                }),
                from_fn(|row| sp(b.pc[row])),
            )
        } else {
            (
                from_fn(|row| from_fn(|col| sp(b.rc[row][col]))),
                from_fn(|row| fma::<F>(sp(b.rc[row][2]), qj, sp(b.pc[row]))),
            )
        };
        let ap = vadd(vadd(a, cross::<F>(&wd, &p)), cross::<F>(&w, &cross::<F>(&w, &p)));
        let wl = rt_mul::<F>(&r, &w);
        let wdl = rt_mul::<F>(&r, &wd);
        let al = rt_mul::<F>(&r, &ap);
        if b.revolute {
            w = [wl[0], wl[1], add(wl[2], qdj)];
            wd = [fma::<F>(wl[1], qdj, wdl[0]), sub(wdl[1], mul(wl[0], qdj)), add(wdl[2], qddj)];
            a = al;
        } else {
            w = wl;
            wd = wdl;
            let k = add(qdj, qdj);
            a = [fma::<F>(k, wl[1], al[0]), sub(al[1], mul(k, wl[0])), add(al[2], qddj)];
        }
        let h = [sp(b.h[0]), sp(b.h[1]), sp(b.h[2])];
        let m = sp(b.mass);
        let iw = c_mul::<F>(&b.io, &w);
        let f = vadd(
            vadd([mul(m, a[0]), mul(m, a[1]), mul(m, a[2])], cross::<F>(&wd, &h)),
            cross::<F>(&w, &cross::<F>(&w, &h)),
        );
        let nn = vadd(vadd(c_mul::<F>(&b.io, &wd), cross::<F>(&w, &iw)), cross::<F>(&h, &a));
        *node = Node { r, p, f, n: nn };
    }
    let mut fc = [ZERO; 3];
    let mut nc = [ZERO; 3];
    for j in (0..dof).rev() {
        let node = &nodes[j];
        let mut f = node.f;
        let mut m = node.n;
        if j + 1 < dof {
            let child = &nodes[j + 1];
            let rf = r_mul::<F>(&child.r, &fc);
            f = vadd(f, rf);
            m = vadd(m, vadd(r_mul::<F>(&child.r, &nc), cross::<F>(&child.p, &rf)));
        }
        let mut t = if bodies[j].revolute { m[2] } else { f[2] };
        if D {
            let b = &bodies[j];
            let (qdj, qddj) = (load(qd, j * n + i), load(qdd, j * n + i));
            t = fma::<F>(sp(b.ia), qddj, fma::<F>(sp(b.fv), qdj, fma::<F>(sp(b.fc), sign(qdj), t)));
        }
        let o = j * at.n_out + at.i_out;
        tau[o..o + LANES].copy_from_slice(&t);
        fc = f;
        nc = m;
    }
}
