//! `optctl.simulate(scenario)` and `optctl.simulate_toml(text)`: a scenario run exactly as
//! `optctl simulate` runs it (`Scenario::parse` / `from_file`, `prepare`, `simulate`),
//! with the GIL released, returned as numpy arrays (the columns of `trajectory.csv`) and
//! the summary (the keys of `summary.json`).

use std::path::{Path, PathBuf};

use numpy::PyArray1;
use optctl_sim::diagnosis::simulate_diagnosed;
use optctl_sim::{LogRow, Scenario, SimError, SimResult};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{array_out, data_mut};
use crate::design::PyDesign;
use crate::errors::{ScenarioError, SimulationError};
use crate::toml_value::scenario_text;

/// What a run returns besides the log.
struct Run {
    result: SimResult,
    name: String,
    joint_names: Vec<String>,
    theta_names: Vec<String>,
    design: optctl_core::Design,
}

/// Why a scenario did not run: bad input (`ScenarioError`, the CLI's exit code 2) or a
/// failed run (`SimulationError`, exit code 1), with the message.
enum Failure {
    Input(String),
    Run(String),
}

impl Failure {
    /// Classifies as `optctl simulate` does; `file` prefixes the errors of the run itself.
    fn of(e: SimError, file: Option<&str>) -> Self {
        let msg = match file {
            Some(f) => format!("{f}: {e}"),
            None => e.to_string(),
        };
        match e {
            SimError::Scenario { .. }
            | SimError::Config(_)
            | SimError::Ctrl(_)
            | SimError::Synth(_)
            | SimError::Io { .. } => Failure::Input(msg),
            _ => Failure::Run(msg),
        }
    }

    fn into_err(self) -> PyErr {
        match self {
            Failure::Input(m) => ScenarioError::new_err(m),
            Failure::Run(m) => SimulationError::new_err(m),
        }
    }
}

/// Parses (text or file), prepares and runs.
fn run(text: Option<&str>, file: &str, path: Option<&Path>, base: &Path) -> Result<Run, Failure> {
    let scenario = match (text, path) {
        (Some(t), _) => Scenario::parse(t, file),
        (None, Some(p)) => Scenario::from_file(p),
        (None, None) => Err(SimError::Config("no scenario".into())),
    }
    .map_err(|e| Failure::of(e, None))?;
    let models = scenario
        .build_models(base)
        .map_err(|e| Failure::of(e.in_file(file), None))?;
    let mut prep = scenario
        .prepare_with(&models, base, file)
        .map_err(|e| Failure::of(e, None))?;
    // With the stability diagnosis and limit checks, as `optctl simulate` (summary warnings).
    let (result, _) = simulate_diagnosed(&scenario, &models, &mut prep, None, |_| {})
        .map_err(|e| Failure::of(e, Some(file)))?;
    Ok(Run {
        result,
        name: prep.name,
        joint_names: prep.joint_names,
        theta_names: prep.theta_names,
        design: prep.design,
    })
}

/// Runs the scenario `scenario`: a path (str or os.PathLike) to a TOML file, whose
/// relative paths resolve against its folder, or a dict with the keys of a scenario file
/// (docs/scenario.md; relative paths resolve against `base_dir`, default the current
/// folder). Returns a dict of numpy arrays, one row per log sample: `t` (N,), `q`, `qd`,
/// `q_r`, `tau`, `u` (N, n), `V` (28), `V_X` (50), `J` (16), `J_eq52`, `J_star`, `L`,
/// `L_star`, `dVdt`, `dVXdt` (N,), `thetahat` (N, p); and `summary` (the keys of
/// summary.json), `name`, `joint_names`, `theta_names` and `design`. The same numbers as
/// `optctl simulate`. Raises `ScenarioError` for a scenario that cannot run,
/// `SimulationError` for a run that fails.
#[pyfunction]
#[pyo3(signature = (scenario, base_dir = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    base_dir: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Ok(d) = scenario.cast::<PyDict>() {
        let text = scenario_text(d).map_err(|e| ScenarioError::new_err(format!("<dict>: {e}")))?;
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let r = py
            .detach(|| run(Some(&text), "<dict>", None, &base))
            .map_err(Failure::into_err)?;
        return result_dict(py, &r);
    }
    let path: PathBuf = scenario.extract().map_err(|_| {
        ScenarioError::new_err(
            "scenario: expected a path to a TOML file or a dict (simulate_toml reads TOML text)",
        )
    })?;
    if !path.exists() && scenario.extract::<String>().is_ok_and(|s| s.contains('\n')) {
        return Err(ScenarioError::new_err(
            "scenario: this string is not a file; simulate_toml(text) reads TOML text",
        ));
    }
    let file = path.display().to_string();
    let base = base_dir
        .or_else(|| path.parent().map(Path::to_path_buf))
        .unwrap_or_default();
    let r = py
        .detach(|| run(None, &file, Some(&path), &base))
        .map_err(Failure::into_err)?;
    result_dict(py, &r)
}

/// Runs a scenario given as TOML text (`name` labels it in errors; relative paths resolve
/// against `base_dir`, default the current folder). See `simulate`.
#[pyfunction]
#[pyo3(signature = (text, base_dir = None, name = "<string>"))]
pub fn simulate_toml<'py>(
    py: Python<'py>,
    text: &str,
    base_dir: Option<PathBuf>,
    name: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
    let r = py
        .detach(|| run(Some(text), name, None, &base))
        .map_err(Failure::into_err)?;
    result_dict(py, &r)
}

/// The log as arrays, the summary as a dict.
fn result_dict<'py>(py: Python<'py>, r: &Run) -> PyResult<Bound<'py, PyDict>> {
    let log = &r.result.log;
    let d = PyDict::new(py);
    let rows = log.len();
    let scalar = |f: fn(&LogRow) -> f64| -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, log.iter().map(f))
    };
    let matrix = |f: fn(&LogRow) -> &Vec<f64>, cols: usize| -> Bound<'py, PyAny> {
        let arr = array_out(py, &[rows, cols]);
        // SAFETY: `arr` is new and referenced nowhere else.
        let out = unsafe { data_mut(&arr) };
        for (k, row) in log.iter().enumerate() {
            out[k * cols..(k + 1) * cols].copy_from_slice(f(row));
        }
        arr.into_any()
    };
    let n = r.joint_names.len();
    let p = r.theta_names.len();
    d.set_item("t", scalar(|x| x.t))?;
    d.set_item("q", matrix(|x| &x.q, n))?;
    d.set_item("qd", matrix(|x| &x.qd, n))?;
    d.set_item("q_r", matrix(|x| &x.q_r, n))?;
    d.set_item("tau", matrix(|x| &x.tau, n))?;
    d.set_item("u", matrix(|x| &x.u, n))?;
    d.set_item("V", scalar(|x| x.v))?;
    d.set_item("V_X", scalar(|x| x.v_x))?;
    d.set_item("J", scalar(|x| x.j))?;
    d.set_item("J_eq52", scalar(|x| x.j_eq52))?;
    d.set_item("J_star", scalar(|x| x.j_star))?;
    d.set_item("L", scalar(|x| x.l))?;
    d.set_item("L_star", scalar(|x| x.l_star))?;
    d.set_item("dVdt", scalar(|x| x.dv_dt))?;
    d.set_item("dVXdt", scalar(|x| x.dvx_dt))?;
    d.set_item("thetahat", matrix(|x| &x.thetahat, p))?;
    let summary = serde_json::to_value(&r.result.summary)
        .map_err(|e| ScenarioError::new_err(e.to_string()))?;
    d.set_item("summary", json_to_py(py, &summary)?)?;
    d.set_item("name", &r.name)?;
    d.set_item("joint_names", PyList::new(py, &r.joint_names)?)?;
    d.set_item("theta_names", PyList::new(py, &r.theta_names)?)?;
    d.set_item(
        "design",
        PyDesign {
            design: r.design.clone(),
        },
    )?;
    Ok(d)
}

/// A JSON value as the Python object `json.loads` would give.
fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => b.into_bound_py_any(py)?,
        J::Number(x) => match (x.as_u64(), x.as_i64(), x.as_f64()) {
            (Some(u), _, _) => u.into_bound_py_any(py)?,
            (None, Some(i), _) => i.into_bound_py_any(py)?,
            (_, _, f) => f.unwrap_or(f64::NAN).into_bound_py_any(py)?,
        },
        J::String(s) => s.into_bound_py_any(py)?,
        J::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        J::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}
