//! The generic RNEA ([`crate::rnea`]) over many states, in the joint-major
//! structure-of-arrays layout of [`crate::batch`], serial (one reused workspace) and
//! parallel (one workspace per rayon task).

use rayon::prelude::*;
use rpr_dh::{Robot, check_len};

use crate::{DynError, DynWorkspace, rnea};

/// States per rayon task in [`rnea_batch_par`].
pub const RNEA_PAR_CHUNK: usize = 1024;

/// The buffers of [`rnea_batch`]: a [`DynWorkspace`] and one state gathered from the
/// batch. Build it once per robot; reuse it for any number of batches.
#[derive(Debug, Clone)]
pub struct BatchWorkspace {
    dynamics: DynWorkspace,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl BatchWorkspace {
    /// Allocates the buffers for `robot`.
    pub fn new(robot: &Robot) -> BatchWorkspace {
        let n = robot.dof();
        BatchWorkspace {
            dynamics: DynWorkspace::new(robot),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// The dynamics workspace inside (its [`DynWorkspace::tau`] holds the last state's
    /// torques).
    pub fn dynamics(&self) -> &DynWorkspace {
        &self.dynamics
    }
}

/// Number of states in a joint-major batch of `dof` joints held in `len` values, or the
/// dimension error naming `what`.
fn states(what: &'static str, dof: usize, len: usize) -> Result<usize, DynError> {
    let n = len / dof.max(1);
    check_len(what, dof * n, len)?;
    Ok(n)
}

fn check(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Result<usize, DynError> {
    let dof = robot.dof();
    let n = states("tau batch (a multiple of the joint count)", dof, tau.len())?;
    check_len("q batch", dof * n, q.len())?;
    check_len("qd batch", dof * n, qd.len())?;
    check_len("qdd batch", dof * n, qdd.len())?;
    Ok(n)
}

/// Inverse dynamics `tau = M(q) qdd + C(q, qd) qd + G(q)` of many states of any chain, by
/// RNEA with one reused workspace, into the caller's `tau`. Allocates nothing.
///
/// Layout (joint-major structure of arrays, `n` states): `q[j * n + i]` is joint `j` of
/// state `i`, and likewise `qd`, `qdd` and `tau`; every slice holds `robot.dof() * n`
/// values, `n = tau.len() / dof`. A length that is not that is a [`DynError::Robot`]
/// dimension error naming the slice.
///
/// ```
/// use rpr_dyn::batch::{BatchWorkspace, rnea_batch};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = BatchWorkspace::new(&robot);
/// // Two states: (theta1, d2, theta3) = (0, 1, 0) and (0.5, 2, -0.5), at rest.
/// let q = [0.0, 0.5, 1.0, 2.0, 0.0, -0.5];
/// let mut tau = [0.0; 6];
/// rnea_batch(&robot, &mut ws, &q, &[0.0; 6], &[0.0; 6], &mut tau).unwrap();
/// let one = rpr_dyn::rnea_alloc(&robot, &[0.5, 2.0, -0.5], &[0.0; 3], &[0.0; 3]).unwrap();
/// assert!((0..3).all(|j| (tau[2 * j + 1] - one[j]).abs() < 1e-12));
/// ```
pub fn rnea_batch(
    robot: &Robot,
    ws: &mut BatchWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), DynError> {
    let n = check(robot, q, qd, qdd, tau)?;
    if ws.q.len() != robot.dof() {
        return Err(DynError::WorkspaceMismatch { workspace: ws.q.len(), robot: robot.dof() });
    }
    run_range(robot, ws, n, 0, n, q, qd, qdd, robot.dof(), &mut |j, i, t| tau[j * n + i] = t)
}

/// States `first..first + count` of a joint-major batch of `n` states; `put(j, i, tau)`
/// receives joint `j` of state `first + i`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn run_range(
    robot: &Robot,
    ws: &mut BatchWorkspace,
    n: usize,
    first: usize,
    count: usize,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    dof: usize,
    put: &mut impl FnMut(usize, usize, f64),
) -> Result<(), DynError> {
    for i in 0..count {
        let s = first + i;
        for j in 0..dof {
            ws.q[j] = q[j * n + s];
            ws.qd[j] = qd[j * n + s];
            ws.qdd[j] = qdd[j * n + s];
        }
        let t = rnea(robot, &mut ws.dynamics, &ws.q, &ws.qd, &ws.qdd)?;
        for (j, &tj) in t.iter().enumerate() {
            put(j, i, tj);
        }
    }
    Ok(())
}

/// [`rnea_batch`] split across rayon's thread pool in chunks of [`RNEA_PAR_CHUNK`] states,
/// each task with its own [`BatchWorkspace`]; the result equals the serial one bit for
/// bit. Allocates one workspace per task and rayon's bookkeeping, never per state.
pub fn rnea_batch_par(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), DynError> {
    let n = check(robot, q, qd, qdd, tau)?;
    let dof = robot.dof();
    if n == 0 {
        return Ok(());
    }
    // Each task owns, for every joint row j, the sub-slice of that row over its states.
    let mut rows: Vec<std::slice::ChunksMut<'_, f64>> =
        tau.chunks_mut(n).map(|row| row.chunks_mut(RNEA_PAR_CHUNK)).collect();
    let tasks: Vec<Vec<&mut [f64]>> = (0..n.div_ceil(RNEA_PAR_CHUNK))
        .map(|_| rows.iter_mut().map(|r| r.next().expect("every row has the same chunks")).collect())
        .collect();
    tasks.into_par_iter().enumerate().try_for_each_init(
        || BatchWorkspace::new(robot),
        |ws, (c, mut out)| {
            let first = c * RNEA_PAR_CHUNK;
            let count = out[0].len();
            run_range(robot, ws, n, first, count, q, qd, qdd, dof, &mut |j, i, t| out[j][i] = t)
        },
    )
}
