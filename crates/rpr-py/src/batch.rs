//! The batch calls: many states of shape (N, n) at once, with the GIL released, split
//! across rayon's pool. Each task owns its scratch data; the results are those of the single
//! calls (RNEA to rounding, through rpr-dyn's lane-parallel batch kernel; the others
//! exactly, through the same functions).

use numpy::{PyArray2, PyArrayDyn, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;
use rpr_dh::Robot;
use rpr_dyn::batch::{BatchData, RNEA_PAR_CHUNK, rnea_batch};
use rpr_dyn::{DynData, DynError};

use crate::arrays::{same_count, states};
use crate::errors;

/// States per rayon task of the per-state batch calls (CRBA, Coriolis, gravity, forward
/// dynamics): a few microseconds of work each.
const CHUNK: usize = 256;

fn slice<'a>(a: &'a PyReadonlyArray2<'_, f64>) -> &'a [f64] {
    a.as_slice().expect("states() checked C-contiguity")
}

/// A failure at one state: the dynamics error, prefixed with the state's index.
fn at_state(k: usize, e: DynError) -> PyErr {
    let err = errors::dynamics(e);
    Python::attach(|py| {
        let msg = format!("state {k} (row {k} of the inputs): {}", err.value(py));
        PyErr::from_type(err.get_type(py), msg)
    })
}

/// Runs `f(ws, k, out_row)` for every state k on rayon's pool, `width` outputs per state.
fn per_state(
    robot: &Robot,
    count: usize,
    out: &mut [f64],
    width: usize,
    f: impl Fn(&mut DynData, usize, &mut [f64]) -> Result<(), DynError> + Sync,
) -> Result<(), (usize, DynError)> {
    if count == 0 || width == 0 {
        return Ok(());
    }
    out.par_chunks_mut(CHUNK * width).enumerate().try_for_each_init(
        || DynData::new(robot),
        |ws, (c, block)| {
            for (i, row) in block.chunks_mut(width).enumerate() {
                let k = c * CHUNK + i;
                f(ws, k, row).map_err(|e| (k, e))?;
            }
            Ok(())
        },
    )
}

/// `Robot.rnea_batch`.
pub fn rnea<'py>(
    py: Python<'py>,
    robot: &Robot,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = robot.dof();
    let (q, qd, qdd) = (states(q, "q", n)?, states(qd, "qd", n)?, states(qdd, "qdd", n)?);
    let count = same_count(&[("q", &q), ("qd", &qd), ("qdd", &qdd)])?;
    let out = PyArray2::<f64>::zeros(py, [count, n], false);
    {
        let mut w = out.readwrite();
        let tau = w.as_slice_mut().expect("a new array is contiguous");
        let (q, qd, qdd) = (slice(&q), slice(&qd), slice(&qdd));
        py.detach(|| rnea_rows(robot, q, qd, qdd, tau)).map_err(errors::dynamics)?;
    }
    Ok(out)
}

/// RNEA of row-major states (`q[k * n + j]`): each task gathers its chunk of states into
/// the joint-major layout of [`rnea_batch`], runs the lane-parallel kernel and scatters
/// the torques back.
fn rnea_rows(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> Result<(), DynError> {
    let n = robot.dof();
    if tau.is_empty() || n == 0 {
        return Ok(());
    }
    tau.par_chunks_mut(RNEA_PAR_CHUNK * n).enumerate().try_for_each_init(
        || (BatchData::new(robot), vec![0.0; 4 * n * RNEA_PAR_CHUNK]),
        |(ws, buf), (c, rows)| {
            let m = rows.len() / n;
            let first = c * RNEA_PAR_CHUNK * n;
            let (ins, out) = buf.split_at_mut(3 * n * RNEA_PAR_CHUNK);
            let (bq, rest) = ins.split_at_mut(n * RNEA_PAR_CHUNK);
            let (bqd, bqdd) = rest.split_at_mut(n * RNEA_PAR_CHUNK);
            let (bq, bqd, bqdd, bt) =
                (&mut bq[..n * m], &mut bqd[..n * m], &mut bqdd[..n * m], &mut out[..n * m]);
            for i in 0..m {
                for j in 0..n {
                    let src = first + i * n + j;
                    bq[j * m + i] = q[src];
                    bqd[j * m + i] = qd[src];
                    bqdd[j * m + i] = qdd[src];
                }
            }
            rnea_batch(robot, ws, bq, bqd, bqdd, bt)?;
            for i in 0..m {
                for j in 0..n {
                    rows[i * n + j] = bt[j * m + i];
                }
            }
            Ok(())
        },
    )
}

/// Copies an n x n nalgebra matrix into a row-major slice.
fn write_matrix(m: &nalgebra::DMatrix<f64>, out: &mut [f64]) {
    let n = m.nrows();
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = m[(i, j)];
        }
    }
}

/// A per-state batch call: reads the (N, n) arguments `args`, allocates the output of
/// shape (N, dims...) and runs `f(ws, rows, out_row)` for every state on rayon's pool with
/// the GIL released; `rows[i]` is state k's row of `args[i]`.
fn per_state_call<'py>(
    py: Python<'py>,
    robot: &Robot,
    args: &[(&str, &Bound<'py, PyAny>)],
    dims: &[usize],
    f: impl Fn(&mut DynData, [&[f64]; 3], &mut [f64]) -> Result<(), DynError> + Sync,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let n = robot.dof();
    let arrays = args.iter().map(|(name, a)| states(a, name, n)).collect::<PyResult<Vec<_>>>()?;
    let named: Vec<(&str, &PyReadonlyArray2<'_, f64>)> = args.iter().map(|a| a.0).zip(&arrays).collect();
    let count = same_count(&named)?;
    let mut shape = vec![count];
    shape.extend_from_slice(dims);
    let width: usize = dims.iter().product();
    let out = PyArrayDyn::<f64>::zeros(py, shape, false);
    {
        let mut w = out.readwrite();
        let out = w.as_slice_mut().expect("a new array is contiguous");
        let inputs: Vec<&[f64]> = arrays.iter().map(slice).collect();
        py.detach(|| {
            per_state(robot, count, out, width, |ws, k, row| {
                let mut rows: [&[f64]; 3] = [&[]; 3];
                for (r, input) in rows.iter_mut().zip(&inputs) {
                    *r = &input[k * n..(k + 1) * n];
                }
                f(ws, rows, row)
            })
        })
        .map_err(|(k, e)| at_state(k, e))?;
    }
    Ok(out)
}

/// `Robot.crba_batch`: (N, n) -> (N, n, n).
pub fn crba<'py>(
    py: Python<'py>,
    robot: &Robot,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let n = robot.dof();
    per_state_call(py, robot, &[("q", q)], &[n, n], |ws, [q, _, _], row| {
        write_matrix(rpr_dyn::crba(robot, ws, q)?, row);
        Ok(())
    })
}

/// `Robot.coriolis_batch`: (N, n), (N, n) -> (N, n, n).
pub fn coriolis<'py>(
    py: Python<'py>,
    robot: &Robot,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let n = robot.dof();
    per_state_call(py, robot, &[("q", q), ("qd", qd)], &[n, n], |ws, [q, qd, _], row| {
        write_matrix(rpr_dyn::coriolis_matrix(robot, ws, q, qd)?, row);
        Ok(())
    })
}

/// `Robot.gravity_batch`: (N, n) -> (N, n).
pub fn gravity<'py>(
    py: Python<'py>,
    robot: &Robot,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    per_state_call(py, robot, &[("q", q)], &[robot.dof()], |ws, [q, _, _], row| {
        row.copy_from_slice(rpr_dyn::gravity(robot, ws, q)?);
        Ok(())
    })
}

/// `Robot.forward_dynamics_batch`: (N, n) x 3 -> (N, n).
pub fn forward_dynamics<'py>(
    py: Python<'py>,
    robot: &Robot,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    per_state_call(
        py,
        robot,
        &[("q", q), ("qd", qd), ("tau", tau)],
        &[robot.dof()],
        |ws, [q, qd, tau], row| {
            row.copy_from_slice(rpr_dyn::forward_dynamics(robot, ws, q, qd, tau)?);
            Ok(())
        },
    )
}
