//! The RPR closed form ([`RprClosedForm`]) over many states at once, in
//! structure-of-arrays layout, vectorised.
//!
//! The loop body is the closed form of `closed_form.rs` (`tau = M qdd + V + G`, 2 sine–cosine
//! pairs and ~70 flops; its one definition, `closed_form::body`, which the scalar form calls too) with the vectorisable [`rpr_dh::trig::sin_cos`] pair in place of libm's, so
//! the compiler turns the whole loop into SIMD code. At run time the kernel is dispatched
//! (by `pulp`, which keeps the `unsafe` of `#[target_feature]` inside it) to an AVX2 + FMA
//! build where the CPU has them (4 states per instruction, fused multiply–adds), else to
//! the baseline build (SSE2 on x86-64: 2 states per instruction, unfused). The parallel
//! variant splits the states into fixed chunks handled by rayon's pool; every state goes
//! through the same arithmetic, so it gives bit-for-bit the serial result.

use rayon::prelude::*;
use rpr_dh::trig::SINCOS_LIMIT;
use rpr_dh::trig::kernel::sin_cos_kernel;
use rpr_dh::{Robot, check_len};

use crate::closed_form::{Constants, body, drive_terms};
use crate::{DynError, RprClosedForm};

/// States per rayon task in [`RprBatch::tau_par`]: large enough that the split costs
/// nothing, small enough that 2–16 cores share 10^5 states evenly.
pub const PAR_CHUNK: usize = 4096;

/// The closed-form inverse dynamics of an RPR arm for batches of states, with the arm's
/// constants read from its robot file (the structure is checked by
/// [`RprClosedForm::from_robot`], whose scalar result it reproduces to ~1e-15).
///
/// States and torques are structure-of-arrays: `q[0]` holds theta1 of every state,
/// `q[1]` d2, `q[2]` theta3, and likewise `qd`, `qdd` and the caller's output `tau`
/// (`tau[0]` N m, `tau[1]` N, `tau[2]` N m). All twelve slices have the same length.
///
/// ```
/// use rpr_dyn::batch::RprBatch;
/// use rpr_dyn::RprClosedForm;
/// use nalgebra::Vector3;
/// let robot = rpr_dh::Robot::report_arm();
/// let batch = RprBatch::from_robot(&robot).unwrap();
/// let (t1, d2, t3) = ([0.1, 0.2, 0.3], [1.0, 1.5, 2.0], [-0.5, 0.0, 0.5]);
/// let (v, a) = ([0.5; 3], [1.0; 3]);
/// let (mut o1, mut o2, mut o3) = ([0.0; 3], [0.0; 3], [0.0; 3]);
/// batch.tau([&t1, &d2, &t3], [&v, &v, &v], [&a, &a, &a], [&mut o1, &mut o2, &mut o3]).unwrap();
/// let one = batch.scalar().tau(&Vector3::new(0.2, 1.5, 0.0), &Vector3::repeat(0.5), &Vector3::repeat(1.0));
/// assert!((o1[1] - one.x).abs() < 1e-12 && (o2[1] - one.y).abs() < 1e-12 && (o3[1] - one.z).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RprBatch {
    c: Constants,
    scalar: RprClosedForm,
}

impl RprBatch {
    /// Reads the arm's lengths, masses, inertias, offsets and gravity through
    /// [`RprClosedForm::from_robot`] (whose structure errors, [`DynError::NotRpr`], it
    /// returns), with the products the kernel needs folded there.
    pub fn from_robot(robot: &Robot) -> Result<RprBatch, DynError> {
        let scalar = RprClosedForm::from_robot(robot)?;
        let c = scalar.folded;
        Ok(RprBatch { c, scalar })
    }

    /// The scalar closed form of the same arm.
    pub fn scalar(&self) -> &RprClosedForm {
        &self.scalar
    }

    /// Inverse dynamics `tau = M(q) qdd + V(q, qd) + G(q)` of every state, into the
    /// caller's `tau` (see the type docs for the layout). Vectorised; allocates nothing.
    /// A slice of another length than `tau[0]` is a [`DynError::Robot`] dimension error
    /// naming it.
    pub fn tau(
        &self,
        q: [&[f64]; 3],
        qd: [&[f64]; 3],
        qdd: [&[f64]; 3],
        tau: [&mut [f64]; 3],
    ) -> Result<(), DynError> {
        check_lengths(&q, &qd, &qdd, &tau)?;
        let [o1, o2, o3] = tau;
        self.run(q, qd, qdd, o1, o2, o3);
        Ok(())
    }

    /// [`RprBatch::tau`] split across rayon's thread pool in chunks of [`PAR_CHUNK`]
    /// states; the result equals the serial one bit for bit. Allocates only rayon's
    /// per-call bookkeeping, never per state.
    pub fn tau_par(
        &self,
        q: [&[f64]; 3],
        qd: [&[f64]; 3],
        qdd: [&[f64]; 3],
        tau: [&mut [f64]; 3],
    ) -> Result<(), DynError> {
        check_lengths(&q, &qd, &qdd, &tau)?;
        let [o1, o2, o3] = tau;
        o1.par_chunks_mut(PAR_CHUNK)
            .zip(o2.par_chunks_mut(PAR_CHUNK))
            .zip(o3.par_chunks_mut(PAR_CHUNK))
            .enumerate()
            .for_each(|(c, ((o1, o2), o3))| {
                let (from, to) = (c * PAR_CHUNK, c * PAR_CHUNK + o1.len());
                self.run(sub(q, from, to), sub(qd, from, to), sub(qdd, from, to), o1, o2, o3);
            });
        Ok(())
    }

    /// The dispatched kernel, then the scalar fix-up of states whose angles are beyond the
    /// vectorised sine's range (or not finite).
    fn run(
        &self,
        q: [&[f64]; 3],
        qd: [&[f64]; 3],
        qdd: [&[f64]; 3],
        o1: &mut [f64],
        o2: &mut [f64],
        o3: &mut [f64],
    ) {
        let c = &self.c;
        // The joints' armature and friction: a kernel with them only for a robot that has them.
        let all_in_range = if c.drive {
            dispatch::<true>(c, [q, qd, qdd], [&mut *o1, &mut *o2, &mut *o3])
        } else {
            dispatch::<false>(c, [q, qd, qdd], [&mut *o1, &mut *o2, &mut *o3])
        };
        if all_in_range {
            return;
        }
        let in_range = |t: f64| t.abs() <= SINCOS_LIMIT;
        for i in 0..o1.len() {
            let (x1, x3) = (q[0][i] + c.o1, q[2][i] + c.o3);
            if !(in_range(x1) && in_range(x3)) {
                let (s1, c1) = x1.sin_cos();
                let (s3, c3) = x3.sin_cos();
                let state = |s: [&[f64]; 3]| [s[0][i], s[1][i], s[2][i]];
                let mut t = body::<false>(c, [s1, c1, s3, c3], state(q), state(qd), state(qdd));
                if c.drive {
                    t = drive_terms::<false>(c, state(qd), state(qdd), t);
                }
                (o1[i], o2[i], o3[i]) = (t[0], t[1], t[2]);
            }
        }
    }
}

/// States `from..to` of each of three slices.
fn sub(s: [&[f64]; 3], from: usize, to: usize) -> [&[f64]; 3] {
    [&s[0][from..to], &s[1][from..to], &s[2][from..to]]
}

fn check_lengths(
    q: &[&[f64]; 3],
    qd: &[&[f64]; 3],
    qdd: &[&[f64]; 3],
    tau: &[&mut [f64]; 3],
) -> Result<(), DynError> {
    const NAMES: [[&str; 3]; 4] = [
        ["q[0] (theta1)", "q[1] (d2)", "q[2] (theta3)"],
        ["qd[0]", "qd[1]", "qd[2]"],
        ["qdd[0]", "qdd[1]", "qdd[2]"],
        ["tau[0]", "tau[1]", "tau[2]"],
    ];
    let n = tau[0].len();
    for (names, lens) in NAMES.iter().zip([
        [q[0].len(), q[1].len(), q[2].len()],
        [qd[0].len(), qd[1].len(), qd[2].len()],
        [qdd[0].len(), qdd[1].len(), qdd[2].len()],
        [tau[0].len(), tau[1].len(), tau[2].len()],
    ]) {
        for (name, len) in names.iter().zip(lens) {
            check_len(name, n, len)?;
        }
    }
    Ok(())
}

/// [`kernel`] compiled for AVX2 + FMA where the CPU has them, else as built.
#[inline(always)]
fn dispatch<const DRIVE: bool>(c: &Constants, s: States<'_>, o: [&mut [f64]; 3]) -> bool {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return simd.vectorize(
            #[inline(always)]
            || kernel::<true, DRIVE>(c, s, o),
        );
    }
    kernel::<false, DRIVE>(c, s, o)
}

/// q, qd, qdd of a batch, three slices each.
type States<'a> = [[&'a [f64]; 3]; 3];

/// The loop over states (with the joints' terms when `DRIVE`); lengths are checked by the caller. Re-slicing every input to
/// the output's length lets the compiler drop the bounds checks and vectorise. Returns
/// whether every angle was within the vectorised sine's range (else the caller redoes
/// the states that were not).
#[inline(always)]
fn kernel<const FMA: bool, const DRIVE: bool>(
    c: &Constants,
    [q, qd, qdd]: States<'_>,
    o: [&mut [f64]; 3],
) -> bool {
    let [o1, o2, o3] = o;
    let n = o1.len();
    let (o2, o3) = (&mut o2[..n], &mut o3[..n]);
    let (t1, d2, t3) = (&q[0][..n], &q[1][..n], &q[2][..n]);
    let (w1, v2, w3) = (&qd[0][..n], &qd[1][..n], &qd[2][..n]);
    let (a1, a2, a3) = (&qdd[0][..n], &qdd[1][..n], &qdd[2][..n]);
    let mut all_in_range = true;
    for i in 0..n {
        let (x1, x3) = (t1[i] + c.o1, t3[i] + c.o3);
        all_in_range &= (x1.abs() <= SINCOS_LIMIT) & (x3.abs() <= SINCOS_LIMIT);
        let (s1, c1) = sin_cos_kernel::<FMA>(x1);
        let (s3, c3) = sin_cos_kernel::<FMA>(x3);
        let (v, acc) = ([w1[i], v2[i], w3[i]], [a1[i], a2[i], a3[i]]);
        let mut t = body::<FMA>(c, [s1, c1, s3, c3], [t1[i], d2[i], t3[i]], v, acc);
        if DRIVE {
            t = drive_terms::<FMA>(c, v, acc, t);
        }
        o1[i] = t[0];
        o2[i] = t[1];
        o3[i] = t[2];
    }
    all_in_range
}
