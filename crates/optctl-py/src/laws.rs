//! `optctl.Law`, the base of `optctl.OptimalLaw` (36)/(37) and `optctl.AdaptiveLaw`
//! (48)-(49), for a control loop in Python (a simulator's or a robot's): one call per
//! sample, the state and the reference read in place, the torque returned as a new array;
//! nothing allocated on the Rust side (see [`crate::law_core`]). What both laws do (the
//! torque at a sample, z1 and V of the last call, the design, the model) is the base
//! class's; each subclass adds its constructor and what only it has.

use nalgebra::DMatrix;
use numpy::PyArray1;
use optctl_core::Design;
use optctl_ctrl::{CtrlError, select_model_parameters};
use optctl_dyn::UrdfDynamics;
use pyo3::exceptions::PyTypeError;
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

/// The law a [`PyLaw`] holds: the optimal law (36)/(37) or the adaptive law (48)-(49).
pub(crate) enum LawCore {
    /// `optctl.OptimalLaw`.
    Optimal(OptimalCore),
    /// `optctl.AdaptiveLaw`.
    Adaptive(AdaptiveCore),
}

impl LawCore {
    /// The torque at `x`: tau* of (36)/(37), or tau of (48) with the current thetahat
    /// (left unchanged).
    fn torque(&mut self, x: &Sample<'_>) -> Result<&[f64], CtrlError> {
        match self {
            LawCore::Optimal(c) => c.torque(x),
            LawCore::Adaptive(c) => {
                c.eval(x)?;
                Ok(c.tau())
            }
        }
    }
    /// z1 (12) of the last call.
    fn z1(&self) -> Option<&[f64]> {
        match self {
            LawCore::Optimal(c) => c.z1(),
            LawCore::Adaptive(c) => c.z1(),
        }
    }
    /// V (28) of the last call, on the law's model (with that call's estimates).
    fn lyapunov(&mut self) -> Option<f64> {
        match self {
            LawCore::Optimal(c) => c.lyapunov(),
            LawCore::Adaptive(c) => c.lyapunov(),
        }
    }
    /// The design.
    fn design(&self) -> &Design {
        match self {
            LawCore::Optimal(c) => c.design(),
            LawCore::Adaptive(c) => c.design(),
        }
    }
    /// The adaptive law (a TypeError for an optimal one; an `AdaptiveLaw` holds one).
    pub(crate) fn adaptive(&self) -> PyResult<&AdaptiveCore> {
        match self {
            LawCore::Adaptive(c) => Ok(c),
            LawCore::Optimal(_) => Err(not_adaptive()),
        }
    }
    /// The adaptive law, to change (see [`LawCore::adaptive`]).
    pub(crate) fn adaptive_mut(&mut self) -> PyResult<&mut AdaptiveCore> {
        match self {
            LawCore::Adaptive(c) => Ok(c),
            LawCore::Optimal(_) => Err(not_adaptive()),
        }
    }
}

fn not_adaptive() -> PyErr {
    PyTypeError::new_err("this law is an OptimalLaw, not an AdaptiveLaw")
}

/// A torque law of the paper on the model `model` (the controller's model) with a design of
/// Theorem 1: the base class of `OptimalLaw` and `AdaptiveLaw` (it has no constructor of
/// its own). `torque` evaluates the law at a sample; `z1` (12) and `V` (28) are those of
/// the last call.
#[pyclass(module = "optctl", name = "Law", subclass)]
pub struct PyLaw {
    pub(crate) core: LawCore,
    /// The design (T11, T12, K, ...).
    #[pyo3(get)]
    design: PyDesign,
    /// The controller's model (for an adaptive law with its URDF values; the law's copy
    /// carries thetahat).
    #[pyo3(get)]
    model: Py<PyModel>,
    /// Number of joints n.
    #[pyo3(get)]
    dof: usize,
    scratch: [Vec<f64>; 5],
}

impl PyLaw {
    /// The base of a law on `model` holding `core` with the design `design`.
    fn of(model: Bound<'_, PyModel>, design: PyDesign, core: LawCore) -> Self {
        let n = model.get().model().dof();
        PyLaw {
            core,
            design,
            model: model.unbind(),
            dof: n,
            scratch: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// Reads the sample `objs` and calls `f` with the law and the sample.
    fn sample<'py, R>(
        &mut self,
        objs: [&In<'py>; 5],
        f: impl FnOnce(&mut LawCore, &Sample<'_>) -> PyResult<R>,
    ) -> PyResult<R> {
        let core = &mut self.core;
        with_sample(objs, self.dof, &mut self.scratch, |x| f(core, x))
    }
}

#[pymethods]
#[allow(non_snake_case)]
impl PyLaw {
    /// The torque at the state `(q, qd)` and the reference sample `(q_r, qd_r, qdd_r)`
    /// (arrays of shape `(n,)`): tau* of (36)/(37) for an `OptimalLaw`, tau of (48) with
    /// the current thetahat (left unchanged) for an `AdaptiveLaw`.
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
            c.torque(x).map(|t| vector_out(py, t)).map_err(ctrl_err)
        })
    }

    /// z1 = T11 qd~ + T12 q~ (12) at the last call (None before the first).
    #[getter]
    fn z1<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.core.z1().map(|z| vector_out(py, z))
    }
    /// V = 1/2 z1' M(q) z1 + 1/2 q~' K q~ (28) at the last call, on the law's model (for an
    /// adaptive law with that call's estimates; None before the first call). With the
    /// optimal law applied exactly, dV/dt = -L (33).
    #[getter]
    fn V(&mut self) -> Option<f64> {
        self.core.lyapunov()
    }
}

/// The optimal torque law of Theorem 2: eq (36) for any invertible T11, the simplified
/// eq (37) when T11 = t11 I, on the model `model` (the controller's model) with the design
/// synthesized from `Q`, `R` (and `S`) as `optctl.synthesize` does (each a matrix, a
/// diagonal or a number times I). `torque`, `z1` and `V` are those of `Law`.
#[pyclass(module = "optctl", name = "OptimalLaw", extends = PyLaw)]
pub struct PyOptimalLaw;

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
    ) -> PyResult<PyClassInitializer<Self>> {
        let m = model.get().model();
        let design = design_of(Some(m.dof()), Q, R, S)?;
        let core = OptimalCore::new(m, design).map_err(ctrl_err)?;
        let d = PyDesign::of(core.design());
        Ok(
            PyClassInitializer::from(PyLaw::of(model, d, LawCore::Optimal(core)))
                .add_subclass(PyOptimalLaw),
        )
    }

    fn __repr__(slf: PyRef<'_, Self>) -> String {
        let b = slf.as_super();
        format!(
            "OptimalLaw(dof={}, scalar_t11={:?})",
            b.dof,
            b.core.design().scalar_t11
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
/// The law holds thetahat. `torque` (of `Law`) and `thetahat_dot` leave it as it is
/// (integrate it yourself and set `thetahat`); `step(dt, ...)` returns the torque to hold
/// for the sample and advances thetahat by explicit Euler, `thetahat += dt * thetahat'`,
/// which is what `optctl simulate` does in sampled-data mode (`integrator.control_rate`).
#[pyclass(module = "optctl", name = "AdaptiveLaw", extends = PyLaw)]
pub struct PyAdaptiveLaw;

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
    ) -> PyResult<PyClassInitializer<Self>> {
        let m = model.get().model();
        let names = names_of(unknown)?;
        let p = select_model_parameters(&names, &UrdfDynamics::new(optctl_dyn::Model::clone(m)))
            .map_err(ctrl_err)?
            .len();
        let design = design_of(Some(m.dof()), Q, R, S)?;
        let kt = Weight::extract(k_theta, "k_theta")
            .and_then(|w| w.to_matrix(p, "k_theta"))
            .map_err(synth_err)?;
        let th0 = match thetahat0 {
            None => None,
            Some(obj) => Some(vector_arg(obj, "thetahat0", p)?),
        };
        let core =
            AdaptiveCore::new(m, design, &names, kt, th0.as_deref()).map_err(|e| match e {
                BuildError::Ctrl(c) => ctrl_err(c),
                BuildError::Input(s) => model_err(s),
            })?;
        let d = PyDesign::of(core.design());
        Ok(
            PyClassInitializer::from(PyLaw::of(model, d, LawCore::Adaptive(core)))
                .add_subclass(PyAdaptiveLaw),
        )
    }

    /// thetahat' = -K_theta^-1 psi' z1 of (49) at the state and reference, with the current
    /// thetahat (left unchanged).
    fn thetahat_dot<'py>(
        mut slf: PyRefMut<'py, Self>,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        q_r: &In<'py>,
        qd_r: &In<'py>,
        qdd_r: &In<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        slf.as_super().sample([q, qd, q_r, qd_r, qdd_r], |c, x| {
            let c = c.adaptive_mut()?;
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
        mut slf: PyRefMut<'py, Self>,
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
        slf.as_super().sample([q, qd, q_r, qd_r, qdd_r], |c, x| {
            let c = c.adaptive_mut()?;
            c.step(dt, x).map_err(ctrl_err)?;
            Ok(vector_out(py, c.tau()))
        })
    }

    /// The estimates thetahat of the unknown parameters (settable).
    #[getter]
    fn get_thetahat<'py>(
        slf: PyRef<'py, Self>,
        py: Python<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(vector_out(py, slf.as_super().core.adaptive()?.thetahat()))
    }
    #[setter]
    fn set_thetahat(mut slf: PyRefMut<'_, Self>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let c = slf.as_super().core.adaptive_mut()?;
        let v = vector_arg(value, "thetahat", c.thetahat().len())?;
        c.set_thetahat(&v).map_err(model_err)
    }
    /// Names of the unknown parameters, in thetahat order.
    #[getter]
    fn unknown(slf: PyRef<'_, Self>) -> PyResult<Vec<String>> {
        Ok(slf.as_super().core.adaptive()?.law().unknown_names())
    }
    /// Their indices in the model's parameter vector.
    #[getter]
    fn unknown_indices(slf: PyRef<'_, Self>) -> PyResult<Vec<usize>> {
        Ok(slf
            .as_super()
            .core
            .adaptive()?
            .law()
            .unknown_indices()
            .to_vec())
    }
    /// The adaptation gain K_theta (p x p) of (49).
    #[getter]
    fn k_theta<'py>(
        slf: PyRef<'py, Self>,
        py: Python<'py>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let k: &DMatrix<f64> = slf.as_super().core.adaptive()?.law().ktheta();
        Ok(matrix_out(py, k))
    }
    /// t11 of T11 = t11 I.
    #[getter]
    fn t11(slf: PyRef<'_, Self>) -> f64 {
        slf.as_super().core.design().scalar_t11.unwrap_or(f64::NAN)
    }
    /// V_X (50) at the last call for the true values `theta` of the unknown parameters:
    /// V + 1/2 (thetahat - theta)' K_theta (thetahat - theta) (None before the first call).
    fn V_X(mut slf: PyRefMut<'_, Self>, theta: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
        let c = slf.as_super().core.adaptive_mut()?;
        let v = vector_arg(theta, "theta", c.thetahat().len())?;
        Ok(c.lyapunov_x(&v))
    }

    fn __repr__(slf: PyRef<'_, Self>) -> PyResult<String> {
        let b = slf.as_super();
        Ok(format!(
            "AdaptiveLaw(dof={}, unknown={:?}, t11={})",
            b.dof,
            b.core.adaptive()?.law().unknown_names(),
            b.core.design().scalar_t11.unwrap_or(f64::NAN)
        ))
    }
}
