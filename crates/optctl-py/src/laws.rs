//! `optctl.OptimalLaw` (36)/(37) and `optctl.AdaptiveLaw` (48)-(49) for a control loop in
//! Python (a simulator's or a robot's): one call per sample, the state and the reference
//! read in place, the torque returned as a new array; nothing allocated on the Rust side
//! (see [`crate::law_core`]).

use nalgebra::DMatrix;
use numpy::PyArray1;
use optctl_ctrl::select_parameters;
use pyo3::prelude::*;

use crate::arrays::{Arg, In, vector_arg, vector_out};
use crate::design::{PyDesign, design_of, matrix_out};
use crate::errors::{ctrl_err, model_err, synth_err};
use crate::law_core::{AdaptiveCore, BuildError, OptimalCore, Sample};
use crate::model::PyModel;
use crate::partition::names_of;
use crate::weights::Weight;

const NAMES: [&str; 5] = ["q", "qd", "q_r", "qd_r", "qdd_r"];

/// Reads the five vectors of a sample (length n each) and calls `f` with them.
fn with_sample<'py, R>(
    objs: [&In<'py>; 5],
    n: usize,
    scratch: &mut [Vec<f64>; 5],
    f: impl FnOnce(&Sample<'_>) -> PyResult<R>,
) -> PyResult<R> {
    let arg = |k: usize| Arg::extract(objs[k], NAMES[k]).map_err(model_err);
    let args = [arg(0)?, arg(1)?, arg(2)?, arg(3)?, arg(4)?];
    let [s0, s1, s2, s3, s4] = scratch;
    fn v<'a>(a: &'a Arg<'_>, n: usize, s: &'a mut [f64]) -> PyResult<&'a [f64]> {
        a.vector(n, s).map_err(model_err)
    }
    let x = Sample {
        q: v(&args[0], n, s0)?,
        qd: v(&args[1], n, s1)?,
        q_r: v(&args[2], n, s2)?,
        qd_r: v(&args[3], n, s3)?,
        qdd_r: v(&args[4], n, s4)?,
    };
    f(&x)
}

fn scratch(n: usize) -> [Vec<f64>; 5] {
    std::array::from_fn(|_| vec![0.0; n])
}

/// The optimal torque law of Theorem 2: eq (36) for any invertible T11, the simplified
/// eq (37) when T11 = t11 I, on the model `model` (the controller's model) with the design
/// synthesized from `Q`, `R` (and `S`) as `optctl.synthesize` does (each a matrix, a
/// diagonal or a number times I).
#[pyclass(module = "optctl", name = "OptimalLaw")]
pub struct PyOptimalLaw {
    core: OptimalCore,
    /// The design (T11, T12, K, ...).
    #[pyo3(get)]
    design: PyDesign,
    /// The controller's model.
    #[pyo3(get)]
    model: Py<PyModel>,
    /// Number of joints n.
    #[pyo3(get)]
    dof: usize,
    scratch: [Vec<f64>; 5],
}

#[pymethods]
#[allow(non_snake_case)]
impl PyOptimalLaw {
    #[new]
    #[pyo3(signature = (model, Q, R, S = None))]
    fn new(
        model: Bound<'_, PyModel>,
        Q: &Bound<'_, PyAny>,
        R: &Bound<'_, PyAny>,
        S: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let m = model.get().model().clone();
        let n = m.dof();
        let design = design_of(Some(n), Q, R, S)?;
        let core = OptimalCore::new(&m, design).map_err(ctrl_err)?;
        Ok(PyOptimalLaw {
            design: PyDesign::of(core.design()),
            core,
            model: model.unbind(),
            dof: n,
            scratch: scratch(n),
        })
    }

    /// The torque tau* of (36)/(37) at the state `(q, qd)` and the reference sample
    /// `(q_r, qd_r, qdd_r)` (arrays of shape `(n,)`).
    fn torque<'py>(
        &mut self,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        q_r: &In<'py>,
        qd_r: &In<'py>,
        qdd_r: &In<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let core = &mut self.core;
        with_sample(
            [q, qd, q_r, qd_r, qdd_r],
            self.dof,
            &mut self.scratch,
            |x| core.torque(x).map(|t| vector_out(py, t)).map_err(ctrl_err),
        )
    }

    /// z1 = T11 qd~ + T12 q~ (12) at the last call (None before the first).
    #[getter]
    fn z1<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.core.z1().map(|z| vector_out(py, z))
    }
    /// V = 1/2 z1' M(q) z1 + 1/2 q~' K q~ (28) at the last call, on the law's model (None
    /// before the first call). With the law applied exactly, dV/dt = -L (33).
    #[getter]
    fn V(&mut self) -> Option<f64> {
        self.core.lyapunov()
    }

    fn __repr__(&self) -> String {
        format!(
            "OptimalLaw(dof={}, scalar_t11={:?})",
            self.dof,
            self.core.design().scalar_t11
        )
    }
}

/// The self-optimizing adaptive law of Theorem 3: the torque (48)
/// `tau = (psi thetahat + psi0 + u*) / t11` and the update (49)
/// `thetahat' = -K_theta^-1 psi' z1`, with psi / psi0 the unknown / known columns of the
/// regressor (47) for the parameters `unknown` (names such as `"panda_link7.m"`, or body
/// names for all ten). Needs T11 = t11 I (with S = 0: R = t11^2 Q11^-1, e.g. Q11 = q I and
/// R = r I). `k_theta`: a number, a diagonal or a p x p matrix, symmetric positive definite.
/// `thetahat0`: the initial estimates (the model's values when None).
///
/// The law holds thetahat. `torque` and `thetahat_dot` leave it as it is (integrate it
/// yourself and set `thetahat`); `step(dt, ...)` returns the torque to hold for the sample
/// and advances thetahat by explicit Euler, `thetahat += dt * thetahat'`, which is what
/// `optctl simulate` does in sampled-data mode (`integrator.control_rate`).
#[pyclass(module = "optctl", name = "AdaptiveLaw")]
pub struct PyAdaptiveLaw {
    pub(crate) core: AdaptiveCore,
    /// The design (T11, T12, K, ...).
    #[pyo3(get)]
    design: PyDesign,
    /// The controller's model (with its URDF values; the law's copy carries thetahat).
    #[pyo3(get)]
    model: Py<PyModel>,
    /// Number of joints n.
    #[pyo3(get)]
    dof: usize,
    scratch: [Vec<f64>; 5],
}

impl PyAdaptiveLaw {
    fn sample<'py, R>(
        &mut self,
        objs: [&In<'py>; 5],
        f: impl FnOnce(&mut AdaptiveCore, &Sample<'_>) -> PyResult<R>,
    ) -> PyResult<R> {
        let core = &mut self.core;
        with_sample(objs, self.dof, &mut self.scratch, |x| f(core, x))
    }
}

#[pymethods]
#[allow(non_snake_case)]
impl PyAdaptiveLaw {
    #[new]
    #[pyo3(signature = (model, Q, R, unknown, k_theta, thetahat0 = None, S = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: Bound<'_, PyModel>,
        Q: &Bound<'_, PyAny>,
        R: &Bound<'_, PyAny>,
        unknown: &Bound<'_, PyAny>,
        k_theta: &Bound<'_, PyAny>,
        thetahat0: Option<&Bound<'_, PyAny>>,
        S: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let m = model.get().model().clone();
        let n = m.dof();
        let names = names_of(unknown)?;
        let p = select_parameters(&names, m.param_names(), m.body_names())
            .map_err(ctrl_err)?
            .len();
        let design = design_of(Some(n), Q, R, S)?;
        let kt = Weight::extract(k_theta, "k_theta")
            .and_then(|w| w.to_matrix(p, "k_theta"))
            .map_err(synth_err)?;
        let th0 = match thetahat0 {
            None => None,
            Some(obj) => Some(vector_arg(obj, "thetahat0", p)?),
        };
        let core =
            AdaptiveCore::new(&m, design, &names, kt, th0.as_deref()).map_err(|e| match e {
                BuildError::Ctrl(c) => ctrl_err(c),
                BuildError::Input(s) => model_err(s),
            })?;
        Ok(PyAdaptiveLaw {
            design: PyDesign::of(core.design()),
            core,
            model: model.unbind(),
            dof: n,
            scratch: scratch(n),
        })
    }

    /// The torque (48) at the state `(q, qd)` and the reference `(q_r, qd_r, qdd_r)`, with
    /// the current thetahat (left unchanged).
    fn torque<'py>(
        &mut self,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        q_r: &In<'py>,
        qd_r: &In<'py>,
        qdd_r: &In<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.sample([q, qd, q_r, qd_r, qdd_r], |c, x| {
            c.eval(x).map_err(ctrl_err)?;
            Ok(vector_out(py, c.tau()))
        })
    }

    /// thetahat' = -K_theta^-1 psi' z1 of (49) at the state and reference, with the current
    /// thetahat (left unchanged).
    fn thetahat_dot<'py>(
        &mut self,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        q_r: &In<'py>,
        qd_r: &In<'py>,
        qdd_r: &In<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.sample([q, qd, q_r, qd_r, qdd_r], |c, x| {
            c.eval(x).map_err(ctrl_err)?;
            Ok(vector_out(py, c.thetahat_dot()))
        })
    }

    /// One sample of period `dt` (seconds) in a zero-order-hold loop: returns the torque (48) to
    /// hold until the next sample and advances thetahat by explicit Euler,
    /// `thetahat += dt * thetahat'` of (49), as `optctl simulate` holds both in
    /// sampled-data mode.
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        dt: f64,
        q: &In<'py>,
        qd: &In<'py>,
        q_r: &In<'py>,
        qd_r: &In<'py>,
        qdd_r: &In<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if !(dt >= 0.0 && dt.is_finite()) {
            return Err(model_err(format!(
                "dt = {dt} must be a finite non-negative period"
            )));
        }
        self.sample([q, qd, q_r, qd_r, qdd_r], |c, x| {
            c.step(dt, x).map_err(ctrl_err)?;
            Ok(vector_out(py, c.tau()))
        })
    }

    /// The estimates thetahat of the unknown parameters (settable).
    #[getter]
    fn get_thetahat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.core.thetahat())
    }
    #[setter]
    fn set_thetahat(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = vector_arg(value, "thetahat", self.core.thetahat().len())?;
        self.core.set_thetahat(&v).map_err(model_err)
    }
    /// Names of the unknown parameters, in thetahat order.
    #[getter]
    fn unknown(&self) -> Vec<String> {
        self.core.law().unknown_names()
    }
    /// Their indices in the model's parameter vector.
    #[getter]
    fn unknown_indices(&self) -> Vec<usize> {
        self.core.law().unknown_indices().to_vec()
    }
    /// The adaptation gain K_theta (p x p) of (49).
    #[getter]
    fn k_theta<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let k: &DMatrix<f64> = self.core.law().ktheta();
        matrix_out(py, k)
    }
    /// t11 of T11 = t11 I.
    #[getter]
    fn t11(&self) -> f64 {
        self.core.design().scalar_t11.unwrap_or(f64::NAN)
    }
    /// z1 = T11 qd~ + T12 q~ (12) at the last call (None before the first).
    #[getter]
    fn z1<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.core.z1().map(|z| vector_out(py, z))
    }
    /// V (28) at the last call, on the law's model with that call's estimates (None before
    /// the first call).
    #[getter]
    fn V(&mut self) -> Option<f64> {
        self.core.lyapunov()
    }
    /// V_X (50) at the last call for the true values `theta` of the unknown parameters:
    /// V + 1/2 (thetahat - theta)' K_theta (thetahat - theta) (None before the first call).
    fn V_X(&mut self, theta: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
        let v = vector_arg(theta, "theta", self.core.thetahat().len())?;
        Ok(self.core.lyapunov_x(&v))
    }

    fn __repr__(&self) -> String {
        format!(
            "AdaptiveLaw(dof={}, unknown={:?}, t11={})",
            self.dof,
            self.core.law().unknown_names(),
            self.t11()
        )
    }
}
