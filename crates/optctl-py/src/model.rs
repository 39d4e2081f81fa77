//! `optctl.Model`: an immutable URDF model (shared, `Arc`) with the rigid-body terms of
//! eq (1) `M(q) qdd + C(q, qd) qd + G(q) = tau`, `Mdot` and the regressors, as
//! `optctl dynamics` and `optctl regressor` compute them.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use numpy::PyArray1;
use optctl_dyn::{MimicMode, Model, UrdfOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{In, vector_arg, vector_out};
use crate::batch::evaluate;
use crate::errors::model_err;
use crate::kernels::{Kernel, Workspace};
use crate::partition::PyPartition;

/// A dynamics result: one array, or a batch of them (see [`crate::batch`]).
type Out<'py> = PyResult<Bound<'py, PyAny>>;

/// The URDF reading options. `strict` refuses what a lenient load accepts with a warning
/// (inertias violating the triangle inequality).
pub fn urdf_options(mimic: MimicMode, strict: bool) -> UrdfOptions {
    UrdfOptions::default().mimic(mimic).strict(strict)
}

/// The warnings of a load (`Model::warnings`), one line each.
pub fn model_warnings(model: &Model<f64>) -> Vec<String> {
    model.warnings().iter().map(|w| w.to_string()).collect()
}

/// A rigid-body model loaded from a URDF (fixed base; revolute, continuous, prismatic and
/// fixed joints; mimic joints coupled or independent).
///
/// Every dynamics method takes one state (arrays of shape `(n,)`, result `(...)`) or a
/// batch (every input `(N, n)`, result `(N, ...)`, computed in parallel with the GIL
/// released). float64 arrays are read without copies, other inputs converted.
#[pyclass(module = "optctl", name = "Model", frozen)]
pub struct PyModel {
    pub(crate) model: Arc<Model<f64>>,
    mimic_mode: MimicMode,
    warnings: Vec<String>,
    ws: Mutex<Workspace>,
}

impl PyModel {
    /// Wraps a loaded model.
    pub fn new(model: Model<f64>, mimic_mode: MimicMode, warnings: Vec<String>) -> Self {
        let ws = Mutex::new(Workspace::new(&model));
        PyModel {
            model: Arc::new(model),
            mimic_mode,
            warnings,
            ws,
        }
    }

    /// The model.
    pub fn model(&self) -> &Arc<Model<f64>> {
        &self.model
    }

    fn derived(&self, model: Model<f64>) -> Self {
        PyModel::new(model, self.mimic_mode, self.warnings.clone())
    }

    fn eval<'py>(&self, py: Python<'py>, kernel: Kernel, objs: &[&In<'py>]) -> Out<'py> {
        evaluate(py, &self.model, &self.ws, kernel, objs)
    }
}

fn mimic_mode(mimic: &str) -> PyResult<MimicMode> {
    mimic
        .parse::<MimicMode>()
        .map_err(|e| model_err(format!("mimic: {e}")))
}

fn gravity_of(g: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    let v = vector_arg(g, "gravity", 3)?;
    Ok([v[0], v[1], v[2]])
}

fn load(
    py: Python<'_>,
    source: Source,
    gravity: Option<&Bound<'_, PyAny>>,
    mimic: &str,
    strict: bool,
) -> PyResult<PyModel> {
    let g = match gravity {
        Some(g) => gravity_of(g)?,
        None => [0.0, 0.0, -9.81],
    };
    let mode = mimic_mode(mimic)?;
    let options = urdf_options(mode, strict);
    let model = py
        .detach(|| match source {
            Source::File(path) => Model::from_urdf_file_with(&path, &options),
            Source::Text(xml, name) => Model::from_urdf_str_with(&xml, &name, &options),
        })
        .map_err(model_err)?
        .with_gravity(g);
    let warnings = model_warnings(&model);
    Ok(PyModel::new(model, mode, warnings))
}

enum Source {
    File(PathBuf),
    Text(String, String),
}

#[pymethods]
impl PyModel {
    /// Loads a URDF file.
    ///
    /// `gravity`: the gravity acceleration in the root frame (m/s^2). `mimic`: `"coupled"`
    /// (the coordinates are the independent joints; a `<mimic>` joint follows its joint
    /// and every term is reduced, `M_r = P' M P`) or `"independent"` (every mimic joint a
    /// coordinate of its own). `strict`: refuse what a lenient load accepts with a warning
    /// (see `warnings`). Raises `ModelError` naming the file, element and reason.
    #[staticmethod]
    #[pyo3(signature = (path, gravity = None, mimic = "coupled", strict = false))]
    #[pyo3(text_signature = "(path, gravity=(0.0, 0.0, -9.81), mimic='coupled', strict=False)")]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        gravity: Option<Bound<'_, PyAny>>,
        mimic: &str,
        strict: bool,
    ) -> PyResult<Self> {
        load(py, Source::File(path), gravity.as_ref(), mimic, strict)
    }

    /// Loads a URDF document held in a string (`source` names it in errors).
    #[staticmethod]
    #[pyo3(signature = (xml, gravity = None, mimic = "coupled", strict = false, source = "<string>"))]
    #[pyo3(
        text_signature = "(xml, gravity=(0.0, 0.0, -9.81), mimic='coupled', strict=False, source='<string>')"
    )]
    fn from_urdf_string(
        py: Python<'_>,
        xml: String,
        gravity: Option<Bound<'_, PyAny>>,
        mimic: &str,
        strict: bool,
        source: &str,
    ) -> PyResult<Self> {
        load(
            py,
            Source::Text(xml, source.to_string()),
            gravity.as_ref(),
            mimic,
            strict,
        )
    }

    /// Number of coordinates n (the independent joints of a coupled model).
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }
    /// The URDF `<robot name>`.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }
    /// Where the model came from (the file path, or the string's label).
    #[getter]
    fn source(&self) -> &str {
        self.model.source()
    }
    /// Names of the coordinates, in the order of q.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joint_names().to_vec()
    }
    /// Names of all moving joints, mimic joints included (body order).
    #[getter]
    fn all_joint_names(&self) -> Vec<String> {
        self.model.all_joint_names().to_vec()
    }
    /// Names of the moving bodies (the child link of each moving joint), in model order.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.model.body_names().to_vec()
    }
    /// Names of the inertial parameters: per body `<body>.m`, `.mcx`, `.mcy`, `.mcz`,
    /// `.Ixx`, `.Ixy`, `.Iyy`, `.Ixz`, `.Iyz`, `.Izz`.
    #[getter]
    fn param_names(&self) -> Vec<String> {
        self.model.param_names().to_vec()
    }
    /// Number of inertial parameters p (10 per moving body).
    #[getter]
    fn num_params(&self) -> usize {
        self.model.num_params()
    }
    /// The inertial parameters theta (a new array): per body `[m, m cx, m cy, m cz, Ixx,
    /// Ixy, Iyy, Ixz, Iyz, Izz]` about the body's joint frame origin, in that frame, so
    /// that `Y theta = M qdd + C qd + G`.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, &self.model.params())
    }
    /// The gravity acceleration in the root frame (m/s^2).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = self.model.gravity();
        vector_out(py, &[g.x, g.y, g.z])
    }
    /// The coupled mimic joints, each `{"joint", "follows", "multiplier", "offset"}` with
    /// `q_joint = multiplier * q_follows + offset` (chains flattened; empty when none or
    /// when loaded with `mimic="independent"`).
    #[getter]
    fn mimic<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for m in self.model.mimic_joints() {
            let d = PyDict::new(py);
            d.set_item("joint", &m.joint)?;
            d.set_item("follows", &m.follows)?;
            d.set_item("multiplier", m.multiplier)?;
            d.set_item("offset", m.offset)?;
            list.append(d)?;
        }
        Ok(list)
    }
    /// How `<mimic>` joints were read: `"coupled"` or `"independent"`.
    #[getter]
    fn mimic_mode(&self) -> &'static str {
        self.mimic_mode.as_str()
    }
    /// What the load accepted with a remark, as text (an empty list when nothing).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    /// Joint limits of the coordinates: a dict of arrays `lower`, `upper` (rad or m),
    /// `velocity`, `effort` (infinite where the URDF gives none).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let l = self.model.all_limits();
        let d = PyDict::new(py);
        let col =
            |f: fn(&optctl_dyn::JointLimits) -> f64| -> Vec<f64> { l.iter().map(f).collect() };
        d.set_item("lower", vector_out(py, &col(|x| x.lower)))?;
        d.set_item("upper", vector_out(py, &col(|x| x.upper)))?;
        d.set_item("velocity", vector_out(py, &col(|x| x.velocity)))?;
        d.set_item("effort", vector_out(py, &col(|x| x.effort)))?;
        Ok(d)
    }

    /// A copy with the inertial parameters `theta` (layout of `params`); each body must be
    /// physically consistent, else `ModelError`.
    fn with_params(&self, theta: &Bound<'_, PyAny>) -> PyResult<Self> {
        let t = vector_arg(theta, "theta", self.model.num_params())?;
        let m = self.model.with_params(&t).map_err(model_err)?;
        Ok(self.derived(m))
    }

    /// A copy with the gravity acceleration `g` (root frame).
    fn with_gravity(&self, g: &Bound<'_, PyAny>) -> PyResult<Self> {
        let g = gravity_of(g)?;
        Ok(self.derived(self.model.with_gravity(g)))
    }

    /// Inverse dynamics, eq (1): `tau = M(q) qdd + C(q, qd) qd + G(q)` (RNEA).
    fn rnea<'py>(&self, py: Python<'py>, q: &In<'py>, qd: &In<'py>, qdd: &In<'py>) -> Out<'py> {
        self.eval(py, Kernel::Rnea, &[q, qd, qdd])
    }

    /// The joint-space inertia matrix `M(q)` of eq (1) (CRBA), shape `(n, n)`.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &In<'py>) -> Out<'py> {
        self.eval(py, Kernel::MassMatrix, &[q])
    }

    /// The Christoffel-consistent Coriolis matrix `C(q, qd)` of eq (1): `Mdot - 2C` is
    /// skew-symmetric and `Mdot = C + C'`.
    fn coriolis<'py>(&self, py: Python<'py>, q: &In<'py>, qd: &In<'py>) -> Out<'py> {
        self.eval(py, Kernel::Coriolis, &[q, qd])
    }

    /// The generalized gravity `G(q)` of eq (1).
    fn generalized_gravity<'py>(&self, py: Python<'py>, q: &In<'py>) -> Out<'py> {
        self.eval(py, Kernel::Gravity, &[q])
    }

    /// The time derivative of the inertia matrix along `qd`, `Mdot(q, qd)` (in V (28) and
    /// the control variable u of eq (11)).
    fn mdot<'py>(&self, py: Python<'py>, q: &In<'py>, qd: &In<'py>) -> Out<'py> {
        self.eval(py, Kernel::Mdot, &[q, qd])
    }

    /// Forward dynamics `qdd = M(q)^-1 (tau - C(q, qd) qd - G(q))` (CRBA, RNEA, tree
    /// Cholesky). `ModelError` when `M(q)` is numerically not positive definite.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        tau: &In<'py>,
    ) -> Out<'py> {
        self.eval(py, Kernel::ForwardDynamics, &[q, qd, tau])
    }

    /// The standard regressor `Y(q, qd, qdd)`, shape `(n, p)`: `M qdd + C qd + G = Y theta`.
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        qdd: &In<'py>,
    ) -> Out<'py> {
        self.eval(py, Kernel::Regressor, &[q, qd, qdd])
    }

    /// The Slotine-Li regressor `Y(q, qd, v, a)`: `M a + C(q, qd) v + G = Y theta`.
    fn regressor_slotine_li<'py>(
        &self,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        v: &In<'py>,
        a: &In<'py>,
    ) -> Out<'py> {
        self.eval(py, Kernel::RegressorSlotineLi, &[q, qd, v, a])
    }

    /// The paper's regressor, eq (47): `M a - 1/2 Mdot z + t11 (C qd + G) = Y theta`, with
    /// `a = t11 qdd_r - T12 qd~` and `z = z1 = B'T0 x~`; its unknown columns are psi and
    /// the known ones times their values psi0 (see `partition`).
    fn regressor_paper<'py>(
        &self,
        py: Python<'py>,
        q: &In<'py>,
        qd: &In<'py>,
        a: &In<'py>,
        z: &In<'py>,
        t11: f64,
    ) -> Out<'py> {
        if !t11.is_finite() {
            return Err(model_err(format!("t11 = {t11} is not finite")));
        }
        self.eval(py, Kernel::RegressorPaper { t11 }, &[q, qd, a, z])
    }

    /// The split `Y theta = psi theta_u + psi0` of eq (47) for the unknown parameters
    /// `unknown` (parameter names such as `"panda_link7.m"`, or body names for all ten of
    /// the body), with the model's values for the known ones.
    fn partition(&self, unknown: &Bound<'_, PyAny>) -> PyResult<PyPartition> {
        PyPartition::new(&self.model, &crate::partition::names_of(unknown)?)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, dof={}, num_params={}, mimic={:?}, source={:?})",
            self.model.name(),
            self.model.dof(),
            self.model.num_params(),
            self.mimic_mode.as_str(),
            self.model.source()
        )
    }
}
