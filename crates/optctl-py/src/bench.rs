//! Timing of the Rust side alone, for the speed comparison of `bench/speed.py`: the same
//! computations as a batch or a law call, in a plain Rust loop over preloaded states with
//! one workspace, the GIL released, no Python in between.

use std::time::Instant;

use optctl_dyn::Model;
use pyo3::prelude::*;

use crate::arrays::Arg;
use crate::errors::model_err;
use crate::kernels::{Kernel, Workspace};
use crate::law_core::Sample;
use crate::laws::PyAdaptiveLaw;
use crate::model::PyModel;

fn kernel(method: &str, t11: f64) -> PyResult<Kernel> {
    Ok(match method {
        "rnea" => Kernel::Rnea,
        "mass_matrix" => Kernel::MassMatrix,
        "coriolis" => Kernel::Coriolis,
        "generalized_gravity" => Kernel::Gravity,
        "mdot" => Kernel::Mdot,
        "forward_dynamics" => Kernel::ForwardDynamics,
        "regressor" => Kernel::Regressor,
        "regressor_slotine_li" => Kernel::RegressorSlotineLi,
        "regressor_paper" => Kernel::RegressorPaper { t11 },
        other => return Err(model_err(format!("unknown method '{other}'"))),
    })
}

/// The rows of `(N, n)` inputs, copied once into contiguous Rust vectors.
fn states(inputs: &[Bound<'_, PyAny>], n: usize) -> PyResult<(usize, Vec<Vec<f64>>)> {
    let mut out = Vec::new();
    let mut count = None;
    for obj in inputs {
        let a = Arg::extract(obj, "input").map_err(model_err)?;
        let [rows, cols] = a.shape() else {
            return Err(model_err("inputs must be (N, n) arrays"));
        };
        if *cols != n || count.is_some_and(|c| c != *rows) {
            return Err(model_err("inputs must all be (N, n) with the model's n"));
        }
        count = Some(*rows);
        let raw = a.raw();
        let mut v = vec![0.0; rows * n];
        let mut s = vec![0.0; n];
        for k in 0..*rows {
            // SAFETY: GIL held, the array lives in `a`, `k < rows`.
            v[k * n..(k + 1) * n].copy_from_slice(unsafe { raw.row(k, &mut s) });
        }
        out.push(v);
    }
    Ok((count.unwrap_or(0), out))
}

/// Best wall time in seconds over `repeat` runs of a Rust loop evaluating `method` (a
/// `Model` method name) at every state of the `(N, n)` arrays `inputs`, one thread, each
/// result copied into a preallocated output (resident in memory: one untimed pass runs
/// first) as a batch writes its new array.
#[pyfunction]
#[pyo3(name = "_rust_loop_seconds", signature = (model, method, inputs, t11 = 1.0, repeat = 5))]
pub fn rust_loop_seconds(
    py: Python<'_>,
    model: &Bound<'_, PyModel>,
    method: &str,
    inputs: Vec<Bound<'_, PyAny>>,
    t11: f64,
    repeat: usize,
) -> PyResult<f64> {
    let m: &Model<f64> = model.get().model();
    let k = kernel(method, t11)?;
    if inputs.len() != k.inputs().len() {
        return Err(model_err(format!(
            "{method} takes {} inputs",
            k.inputs().len()
        )));
    }
    let n = m.dof();
    let (count, x) = states(&inputs, n)?;
    let block = k.out_shape(n, m.num_params()).len();
    Ok(py.detach(|| {
        let mut ws = Workspace::new(m);
        let mut out = vec![0.0; count * block];
        let pass = |ws: &mut Workspace, out: &mut [f64]| {
            for s in 0..count {
                let mut args: [&[f64]; 4] = [&[]; 4];
                for (j, v) in x.iter().enumerate() {
                    args[j] = &v[s * n..(s + 1) * n];
                }
                let Workspace { data, y, .. } = ws;
                let _ = k.eval(
                    m,
                    data,
                    y,
                    &args[..x.len()],
                    &mut out[s * block..(s + 1) * block],
                );
            }
        };
        // An untimed pass first: the output's pages are resident when the clock runs.
        pass(&mut ws, &mut out);
        let mut best = f64::INFINITY;
        for _ in 0..repeat.max(1) {
            let t0 = Instant::now();
            pass(&mut ws, &mut out);
            best = best.min(t0.elapsed().as_secs_f64());
        }
        std::hint::black_box(&out);
        best
    }))
}

/// Best wall time in seconds per call over `repeat` runs of `count` calls of `AdaptiveLaw.step`
/// on the Rust side alone (at one sample, the estimates restored afterwards).
#[pyfunction]
#[pyo3(name = "_rust_law_step_seconds", signature = (law, x, count = 10000, repeat = 5))]
pub fn rust_law_step_seconds(
    py: Python<'_>,
    law: &Bound<'_, PyAdaptiveLaw>,
    x: [Vec<f64>; 5],
    count: usize,
    repeat: usize,
) -> PyResult<f64> {
    let mut law = law.borrow_mut();
    let core = law.as_super().core.adaptive_mut()?;
    let saved = core.thetahat().to_vec();
    let sample = Sample {
        q: &x[0],
        qd: &x[1],
        q_r: &x[2],
        qd_r: &x[3],
        qdd_r: &x[4],
    };
    let best = py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeat.max(1) {
            let t0 = Instant::now();
            for _ in 0..count {
                if core.step(1e-3, &sample).is_err() {
                    return f64::NAN;
                }
            }
            best = best.min(t0.elapsed().as_secs_f64() / count.max(1) as f64);
        }
        best
    });
    core.set_thetahat(&saved).map_err(model_err)?;
    if best.is_nan() {
        return Err(model_err("the law could not be evaluated at this sample"));
    }
    Ok(best)
}
