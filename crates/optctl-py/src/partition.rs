//! `optctl.Partition`: the split of eq (47), `Y theta = psi theta_u + psi0`, for a named
//! set of unknown parameters (`optctl regressor --unknown`).

use nalgebra::DMatrix;
use numpy::{PyArray1, PyArrayMethods};
use optctl_dyn::Model;
use optctl_dyn::regressor::ParamPartition;
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};

use crate::arrays::{Arg, array_out, data_mut, shape_text, vector_arg, vector_out};
use crate::errors::{ctrl_err, model_err};

/// Names from a string or a sequence of strings.
pub fn names_of(obj: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(vec![s.extract::<String>()?]);
    }
    obj.extract::<Vec<String>>()
        .map_err(|_| model_err("unknown: expected a parameter or body name, or a list of them"))
}

/// The unknown parameters theta_u (in the order given) and the known ones with the model's
/// values: `psi` is the columns of a regressor for theta_u, `psi0` the other columns
/// times the known values.
#[pyclass(module = "optctl", name = "Partition", frozen)]
pub struct PyPartition {
    part: ParamPartition,
    unknown_names: Vec<String>,
    n: usize,
}

impl PyPartition {
    /// The partition of `model`'s parameters for `names` (parameter or body names).
    pub fn new(model: &Model<f64>, names: &[String]) -> PyResult<Self> {
        let idx = optctl_ctrl::select_parameters(names, model.param_names(), model.body_names())
            .map_err(ctrl_err)?;
        let part = ParamPartition::new(&model.params(), &idx).map_err(model_err)?;
        Ok(PyPartition {
            unknown_names: idx
                .iter()
                .map(|&i| model.param_names()[i].clone())
                .collect(),
            part,
            n: model.dof(),
        })
    }
}

#[pymethods]
impl PyPartition {
    /// Names of the unknown parameters, in the order of theta_u and of psi's columns.
    #[getter]
    fn unknown(&self) -> Vec<String> {
        self.unknown_names.clone()
    }
    /// Their indices in the model's parameter vector.
    #[getter]
    fn unknown_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.part.unknown().iter().map(|&i| i as i64))
    }
    /// Indices of the known parameters, increasing.
    #[getter]
    fn known_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.part.known().iter().map(|&i| i as i64))
    }
    /// The known values (aligned with `known_indices`).
    #[getter]
    fn known_values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.part.known_values())
    }
    /// Number of parameters p of the full vector.
    #[getter]
    fn num_params(&self) -> usize {
        self.part.num_params()
    }

    /// `(psi, psi0)` from a regressor `Y` of shape `(n, p)` (psi `(n, u)`, psi0 `(n,)`) or
    /// a batch `(N, n, p)` (psi `(N, n, u)`, psi0 `(N, n)`), e.g. of `regressor_paper`.
    fn split<'py>(&self, py: Python<'py>, y: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
        let a = Arg::extract(y, "Y").map_err(model_err)?;
        let (n, p, u) = (self.n, self.part.num_params(), self.part.unknown().len());
        let (count, lead) = match a.shape() {
            [r, c] if (*r, *c) == (n, p) => (1, None),
            [k, r, c] if (*r, *c) == (n, p) => (*k, Some(*k)),
            s => {
                return Err(model_err(format!(
                    "Y has shape {}: expected ({n}, {p}) or (N, {n}, {p})",
                    shape_text(s)
                )));
            }
        };
        let mut psi_dims: Vec<usize> = lead.into_iter().collect();
        psi_dims.extend([n, u]);
        let mut psi0_dims: Vec<usize> = lead.into_iter().collect();
        psi0_dims.push(n);
        let psi = array_out(py, &psi_dims);
        let psi0 = array_out(py, &psi0_dims);
        // SAFETY: both arrays are new and referenced nowhere else.
        let (po, p0o) = unsafe { (data_mut(&psi), data_mut(&psi0)) };
        let (mut ym, mut pm, mut p0) = (DMatrix::zeros(n, p), DMatrix::zeros(n, u), vec![0.0; n]);
        let guard = a
            .array()
            .try_readonly()
            .map_err(|e| model_err(format!("Y: {e}")))?;
        let view = guard.as_array();
        for k in 0..count {
            for i in 0..n {
                for j in 0..p {
                    ym[(i, j)] = if lead.is_some() {
                        view[[k, i, j]]
                    } else {
                        view[[i, j]]
                    };
                }
            }
            self.part.split(&ym, &mut pm, &mut p0);
            for i in 0..n {
                for c in 0..u {
                    po[(k * n + i) * u + c] = pm[(i, c)];
                }
                p0o[k * n + i] = p0[i];
            }
        }
        PyTuple::new(py, [psi.into_any(), psi0.into_any()])
    }

    /// The full parameter vector with `theta_u` at the unknown indices and the known values
    /// elsewhere.
    fn assemble<'py>(
        &self,
        py: Python<'py>,
        theta_u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = vector_arg(theta_u, "theta_u", self.part.unknown().len())?;
        Ok(vector_out(py, &self.part.assemble(&t)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Partition(unknown={:?}, num_params={})",
            self.unknown_names,
            self.part.num_params()
        )
    }
}
