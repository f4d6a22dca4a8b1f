//! The generic RNEA ([`crate::rnea`]) over many states, in the joint-major
//! structure-of-arrays layout of [`crate::batch`]: lane-parallel (four states per SIMD
//! instruction, `rnea_lanes.rs`), serial or split across cores, and the plain loop over
//! [`crate::rnea`] with one reused `DynData` as the reference.

use rayon::prelude::*;
use rpr_dh::{Robot, check_len};

use super::rnea_lanes::{LANES, LaneRnea};
use crate::{DynData, DynError, rnea};

/// States per rayon task in [`rnea_batch_par`] (a multiple of the lane count, so the
/// parallel run groups the states exactly as the serial one).
pub const RNEA_PAR_CHUNK: usize = 1024;
const _: () = assert!(RNEA_PAR_CHUNK % LANES == 0);

/// The buffers of [`rnea_batch`] and [`rnea_batch_loop`] for one robot: the lane-parallel
/// RNEA's body constants and per-body lanes, a [`DynData`] and one gathered state.
/// Build it once per robot; reuse it for any number of batches.
#[derive(Debug, Clone)]
pub struct BatchData {
    lanes: LaneRnea,
    dynamics: DynData,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl BatchData {
    /// Precomputes the body constants of `robot` and allocates the buffers.
    pub fn new(robot: &Robot) -> BatchData {
        let n = robot.dof();
        BatchData {
            lanes: LaneRnea::new(robot),
            dynamics: DynData::new(robot),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// Number of joints of the robot this data was built for.
    pub fn dof(&self) -> usize {
        self.lanes.dof()
    }

    fn check(&self, robot: &Robot) -> Result<(), DynError> {
        self.dynamics.check(robot)
    }
}

/// The number of states `n` of a joint-major batch, checking every length.
fn check(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Result<usize, DynError> {
    let dof = robot.dof();
    let n = tau.len() / dof.max(1);
    check_len("tau batch (a multiple of the joint count)", dof * n, tau.len())?;
    check_len("q batch", dof * n, q.len())?;
    check_len("qd batch", dof * n, qd.len())?;
    check_len("qdd batch", dof * n, qdd.len())?;
    Ok(n)
}

/// Inverse dynamics `tau = M(q) qdd + C(q, qd) qd + G(q) + Ia qdd + b qd + fc sign(qd)` (the
/// joints' drive terms as in [`crate::rnea`]; see [`crate::drive`]) of many states of any chain,
/// by RNEA on four states at a time (one per SIMD lane), into the caller's `tau`. Allocates
/// nothing. Agrees with [`crate::rnea`] to rounding (~1e-15 relative).
///
/// Layout (joint-major structure of arrays, `n` states): `q[j * n + i]` is joint `j` of
/// state `i`, and likewise `qd`, `qdd` and `tau`; every slice holds `robot.dof() * n`
/// values, `n = tau.len() / dof`. A length that is not that is a [`DynError::Robot`]
/// dimension error naming the slice; a `BatchData` of another robot size is
/// [`DynError::DataMismatch`]. The `BatchData` must come from this robot (or an
/// identical copy; gravity is read from `robot` on each call).
///
/// ```
/// use rpr_dyn::batch::{BatchData, rnea_batch};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = BatchData::new(&robot);
/// // Two states: (theta1, d2, theta3) = (0, 1, 0) and (0.5, 2, -0.5), at rest.
/// let q = [0.0, 0.5, 1.0, 2.0, 0.0, -0.5];
/// let mut tau = [0.0; 6];
/// rnea_batch(&robot, &mut ws, &q, &[0.0; 6], &[0.0; 6], &mut tau).unwrap();
/// let one = rpr_dyn::rnea_alloc(&robot, &[0.5, 2.0, -0.5], &[0.0; 3], &[0.0; 3]).unwrap();
/// assert!((0..3).all(|j| (tau[2 * j + 1] - one[j]).abs() < 1e-12));
/// ```
pub fn rnea_batch(
    robot: &Robot,
    ws: &mut BatchData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), DynError> {
    let n = check(robot, q, qd, qdd, tau)?;
    ws.check(robot)?;
    ws.lanes.run(robot.motion_chain().gravity, (q, qd, qdd), n, (0, n), tau, n, 0);
    Ok(())
}

/// [`rnea_batch`] split across rayon's thread pool in chunks of [`RNEA_PAR_CHUNK`] states,
/// each task with its own lane buffers; the result equals the serial one bit for bit.
/// Allocates per task (its buffers) and rayon's bookkeeping, never per state.
pub fn rnea_batch_par(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), DynError> {
    let n = check(robot, q, qd, qdd, tau)?;
    if n == 0 {
        return Ok(());
    }
    let dof = robot.dof();
    let gravity = robot.motion_chain().gravity;
    // Each task owns, for every joint row j, the sub-slice of that row over its states.
    let mut rows: Vec<std::slice::ChunksMut<'_, f64>> =
        tau.chunks_mut(n).map(|row| row.chunks_mut(RNEA_PAR_CHUNK)).collect();
    let tasks: Vec<Vec<&mut [f64]>> = (0..n.div_ceil(RNEA_PAR_CHUNK))
        .map(|_| rows.iter_mut().map(|r| r.next().expect("every row has the same chunks")).collect())
        .collect();
    tasks.into_par_iter().enumerate().for_each_init(
        || (LaneRnea::new(robot), vec![0.0; dof * RNEA_PAR_CHUNK]),
        |(lanes, out), (c, mut rows)| {
            let (from, count) = (c * RNEA_PAR_CHUNK, rows[0].len());
            // Into a task-local joint-major block of `count` states, then into the rows.
            lanes.run(gravity, (q, qd, qdd), n, (from, from + count), out, count, 0);
            for (j, row) in rows.iter_mut().enumerate() {
                row.copy_from_slice(&out[j * count..(j + 1) * count]);
            }
        },
    );
    Ok(())
}

/// The reference path of [`rnea_batch`]: [`crate::rnea`] on each state in turn, with the
/// batch data's [`DynData`] reused (same layout and errors). Allocates nothing.
pub fn rnea_batch_loop(
    robot: &Robot,
    ws: &mut BatchData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), DynError> {
    let n = check(robot, q, qd, qdd, tau)?;
    ws.check(robot)?;
    let dof = robot.dof();
    for i in 0..n {
        for j in 0..dof {
            ws.q[j] = q[j * n + i];
            ws.qd[j] = qd[j * n + i];
            ws.qdd[j] = qdd[j * n + i];
        }
        let t = rnea(robot, &mut ws.dynamics, &ws.q, &ws.qd, &ws.qdd)?;
        for (j, &tj) in t.iter().enumerate() {
            tau[j * n + i] = tj;
        }
    }
    Ok(())
}
