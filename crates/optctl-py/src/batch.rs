//! One state or a batch: the driver of every `Model` method.
//!
//! Inputs of shape `(n,)` are one state, evaluated with the GIL held in the model's own
//! workspace. Inputs of shape `(N, n)` are a batch: the arrays are borrowed read-only,
//! the GIL is released, and the states are split into contiguous chunks evaluated in
//! parallel on a rayon pool of [`get_num_threads`] threads (one workspace per worker; a
//! single thread runs the loop on the calling thread). The result has shape `(N, ...)`.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use numpy::{PyArrayMethods, PyReadonlyArrayDyn};
use optctl_dyn::Model;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays::{Arg, Raw, array_out, check_finite, data_mut, shape_text};
use crate::errors::model_err;
use crate::kernels::{Kernel, Workspace};

/// Threads set by [`set_num_threads`] (0: the default).
static THREADS: AtomicUsize = AtomicUsize::new(0);
/// The pool of the current thread count (built on first use).
static POOL: Mutex<Option<Arc<rayon::ThreadPool>>> = Mutex::new(None);

/// Fewest states per parallel chunk.
const MIN_CHUNK: usize = 16;

/// The default number of threads: `OPTCTL_NUM_THREADS`, else the available cores.
fn default_threads() -> usize {
    std::env::var("OPTCTL_NUM_THREADS")
        .ok()
        .and_then(|s| s.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Sets the number of threads batches run on (`None`: the default, the environment
/// variable `OPTCTL_NUM_THREADS` or else the number of cores). 1 runs batches on the
/// calling thread (still with the GIL released).
#[pyfunction]
#[pyo3(signature = (n))]
pub fn set_num_threads(n: Option<usize>) -> PyResult<()> {
    if n == Some(0) {
        return Err(PyValueError::new_err(
            "the number of threads must be at least 1",
        ));
    }
    THREADS.store(n.unwrap_or(0), Ordering::SeqCst);
    if let Ok(mut p) = POOL.lock() {
        *p = None;
    }
    Ok(())
}

/// The number of threads batches run on.
#[pyfunction]
pub fn get_num_threads() -> usize {
    match THREADS.load(Ordering::SeqCst) {
        0 => default_threads(),
        n => n,
    }
}

/// The pool for batches, or `None` to run on the calling thread.
pub fn pool() -> PyResult<Option<Arc<rayon::ThreadPool>>> {
    let n = get_num_threads();
    if n <= 1 {
        return Ok(None);
    }
    let mut guard = POOL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(p) = guard.as_ref()
        && p.current_num_threads() == n
    {
        return Ok(Some(p.clone()));
    }
    let p = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .thread_name(|i| format!("optctl-{i}"))
        .build()
        .map_err(|e| PyValueError::new_err(format!("cannot start {n} threads: {e}")))?;
    let p = Arc::new(p);
    *guard = Some(p.clone());
    Ok(Some(p))
}

/// Evaluates `kernel` at the state(s) given by `objs` (one object per
/// [`Kernel::inputs`]): one state `(n,)` with the GIL held in `single`, or a batch
/// `(N, n)` in parallel with the GIL released. Bad shapes and non-finite values raise
/// `ModelError` naming the argument (and the state of a batch).
pub fn evaluate<'py>(
    py: Python<'py>,
    model: &Model<f64>,
    single: &Mutex<Workspace>,
    kernel: Kernel,
    objs: &[&Bound<'py, PyAny>],
) -> PyResult<Bound<'py, PyAny>> {
    let names = kernel.inputs();
    debug_assert_eq!(names.len(), objs.len());
    let n = model.dof();
    let shape = kernel.out_shape(n, model.num_params());
    let mut slots: [Option<Arg<'py>>; 4] = [None, None, None, None];
    for (k, (obj, name)) in objs.iter().zip(names).enumerate() {
        slots[k] = Some(Arg::extract(obj, name).map_err(model_err)?);
    }
    let args = &slots[..objs.len()];
    let lead = batch_size(args, n).map_err(model_err)?;
    let Some(count) = lead else {
        // One state, GIL held, in the model's workspace (a fresh one if it is in use,
        // which only a re-entrant call could cause).
        let mut fresh = None;
        let mut guard = single.try_lock();
        let ws: &mut Workspace = match guard.as_deref_mut() {
            Ok(ws) => ws,
            Err(_) => fresh.insert(Workspace::new(model)),
        };
        let (dims, nd) = shape.dims(None);
        let out = array_out(py, &dims[..nd]);
        {
            let Workspace { data, y, scratch } = ws;
            let mut xs: [&[f64]; 4] = [&[]; 4];
            for ((x, arg), s) in xs
                .iter_mut()
                .zip(args.iter().flatten())
                .zip(scratch.iter_mut())
            {
                *x = arg.vector(n, s).map_err(model_err)?;
            }
            // SAFETY: `out` is new and referenced nowhere else.
            let o = unsafe { data_mut(&out) };
            kernel
                .eval(model, data, y, &xs[..args.len()], o)
                .map_err(model_err)?;
        }
        return Ok(out.into_any());
    };
    // A batch: borrow the inputs read-only for the whole run, release the GIL.
    let guards: Vec<PyReadonlyArrayDyn<'py, f64>> = args
        .iter()
        .flatten()
        .map(|a| {
            a.array()
                .try_readonly()
                .map_err(|e| model_err(format!("{}: {e}", a.name)))
        })
        .collect::<PyResult<_>>()?;
    let raws: Vec<Raw> = args.iter().flatten().map(|a| a.raw()).collect();
    let (dims, nd) = shape.dims(Some(count));
    let out = array_out(py, &dims[..nd]);
    // SAFETY: `out` is new and referenced nowhere else.
    let o = unsafe { data_mut(&out) };
    let pool = pool()?;
    let block = shape.len();
    let result = py.detach(|| run_states(model, kernel, names, &raws, count, block, o, pool));
    drop(guards);
    result.map_err(model_err)?;
    Ok(out.into_any())
}

/// `None` for one state (all inputs `(n,)`), `Some(N)` for a batch (all `(N, n)`).
pub fn batch_size(args: &[Option<Arg<'_>>], n: usize) -> Result<Option<usize>, String> {
    let mut all = args.iter().flatten();
    let Some(first) = all.next() else {
        return Ok(None);
    };
    match first.shape() {
        [m] if *m == n => {}
        [_, m] if *m == n => {}
        s => {
            return Err(format!(
                "{} has shape {}: expected ({n},) for one state or (N, {n}) for a batch of N \
                 (the model has {n} coordinates)",
                first.name,
                shape_text(s)
            ));
        }
    }
    for a in all {
        if a.shape() != first.shape() {
            let want = match first.shape() {
                [_] => format!("({n},) like {}", first.name),
                s => format!("({}, {n}) like {}", s[0], first.name),
            };
            return Err(format!(
                "{} has shape {}: expected {want}",
                a.name,
                shape_text(a.shape()),
            ));
        }
    }
    Ok((first.ndim() == 2).then(|| first.shape()[0]))
}

/// Runs `kernel` over `count` states read from `raws` into `out` (`block` values per
/// state), serially or on `pool`; the error of the first failing state.
#[allow(clippy::too_many_arguments)]
fn run_states(
    model: &Model<f64>,
    kernel: Kernel,
    names: &[&str],
    raws: &[Raw],
    count: usize,
    block: usize,
    out: &mut [f64],
    pool: Option<Arc<rayon::ThreadPool>>,
) -> Result<(), String> {
    if count == 0 || block == 0 {
        return Ok(());
    }
    let one = |ws: &mut Workspace, k: usize, o: &mut [f64]| -> Result<(), String> {
        let Workspace { data, y, scratch } = ws;
        let mut xs: [&[f64]; 4] = [&[]; 4];
        for (j, ((x, raw), s)) in xs.iter_mut().zip(raws).zip(scratch.iter_mut()).enumerate() {
            // SAFETY: `k < count` rows; the arrays are alive and read-only borrowed by
            // the caller for the whole run.
            let v = unsafe { raw.row(k, s) };
            check_finite(names[j], v, Some(k))?;
            *x = v;
        }
        kernel
            .eval(model, data, y, &xs[..raws.len()], o)
            .map_err(|e| format!("state {k}: {e}"))
    };
    let threads = pool.as_ref().map_or(1, |p| p.current_num_threads());
    if threads <= 1 || count < 2 * MIN_CHUNK {
        let mut ws = Workspace::new(model);
        for (k, o) in out.chunks_mut(block).enumerate() {
            one(&mut ws, k, o)?;
        }
        return Ok(());
    }
    let pool = pool.expect("threads > 1 means a pool");
    let chunk = count.div_ceil(4 * threads).max(MIN_CHUNK);
    let results: Vec<Result<(), String>> = pool.install(|| {
        out.par_chunks_mut(chunk * block)
            .enumerate()
            .map_init(
                || Workspace::new(model),
                |ws, (c, o)| {
                    for (r, ob) in o.chunks_mut(block).enumerate() {
                        one(ws, c * chunk + r, ob)?;
                    }
                    Ok(())
                },
            )
            .collect()
    });
    results.into_iter().collect()
}
