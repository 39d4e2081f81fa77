//! `optctl.synthesize(Q, R, S=None)` and `optctl.Design`: T0 = [[T11, T12], [0, I]] and K
//! of the Hamilton-Jacobi solution V (28), solving eq (22) (eq (32) with the cross weight
//! S) for every Q > 0, R > 0 (Theorem 1 generalized: K is the stabilizing solution of a
//! Riccati equation), the same numbers as `optctl synth`.

use nalgebra::DMatrix;
use numpy::PyArray2;
use optctl_core::Design;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::synth_err;
use crate::weights::Weight;

/// A matrix as a new 2-D array.
pub fn matrix_out<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let (r, c) = m.shape();
    // -0.0 written as 0.0, as the CLI prints it.
    PyArray2::from_owned_array(
        py,
        numpy::ndarray::Array2::from_shape_fn((r, c), |(i, j)| m[(i, j)] + 0.0),
    )
}

/// The weights of a design for `n` joints (`n` from the model; `None`: from `R`, else
/// `Q`): `Q` 2n x 2n, `R` n x n, `S` n x 2n, each a number (times I), a diagonal or a
/// matrix (`S` a matrix).
pub fn design_of(
    n: Option<usize>,
    q: &Bound<'_, PyAny>,
    r: &Bound<'_, PyAny>,
    s: Option<&Bound<'_, PyAny>>,
) -> PyResult<Design> {
    let qw = Weight::extract(q, "Q").map_err(synth_err)?;
    let rw = Weight::extract(r, "R").map_err(synth_err)?;
    let n = match (n, rw.size(), qw.size()) {
        (Some(n), _, _) => n,
        (None, Some(n), _) => n,
        (None, None, Some(m)) if m % 2 == 0 => m / 2,
        (None, None, Some(m)) => {
            return Err(synth_err(format!(
                "Q has {m} rows: it must be 2n x 2n for n joints"
            )));
        }
        (None, None, None) => {
            return Err(synth_err(
                "Q and R are both numbers: give one of them as a matrix or a diagonal so that \
                 the number of joints n is known",
            ));
        }
    };
    let qm = qw.to_matrix(2 * n, "Q").map_err(synth_err)?;
    let rm = rw.to_matrix(n, "R").map_err(synth_err)?;
    let sm = match s {
        None => None,
        Some(s) => match Weight::extract(s, "S").map_err(synth_err)? {
            Weight::Matrix(m) => Some(m),
            _ => return Err(synth_err("S must be a matrix (n x 2n)")),
        },
    };
    optctl_core::synthesize(&qm, &rm, sm.as_ref()).map_err(synth_err)
}

/// Synthesizes the design of Theorem 1 (eqs 22-26), or eqs (29)-(32) with the cross
/// weight `S`, from `Q` (2n x 2n) and `R` (n x n): a matrix, a diagonal or a number each
/// (a number needs the other weight to fix n). Raises `SynthError`.
#[pyfunction]
#[pyo3(name = "synthesize", signature = (Q, R, S = None))]
#[allow(non_snake_case)]
pub fn synthesize(
    Q: &Bound<'_, PyAny>,
    R: &Bound<'_, PyAny>,
    S: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyDesign> {
    Ok(PyDesign {
        design: design_of(None, Q, R, S)?,
    })
}

/// A synthesized design: `T0 = [[T11, T12], [0, I]]` (eq 12), the spring matrix `K` of V
/// (28), the optimal feedback `u* = -gain x~` (eqs 23, 31) and the residual of eq (22) /
/// (32).
#[pyclass(module = "optctl", name = "Design", frozen)]
#[derive(Clone)]
pub struct PyDesign {
    pub(crate) design: Design,
}

impl PyDesign {
    /// A copy of `design` for Python.
    pub fn of(design: &Design) -> Self {
        PyDesign {
            design: design.clone(),
        }
    }
}

#[pymethods]
#[allow(non_snake_case)]
impl PyDesign {
    /// Number of joints n.
    #[getter]
    fn n(&self) -> usize {
        self.design.n
    }
    /// T11 (eqs 12, 25, 32), n x n.
    #[getter]
    fn T11<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.design.t11)
    }
    /// T12 (eqs 12, 25, 32), n x n.
    #[getter]
    fn T12<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.design.t12)
    }
    /// The spring matrix K of V (28), symmetric positive definite.
    #[getter]
    fn K<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.design.k)
    }
    /// T0 = [[T11, T12], [0, I]] of eq (12), 2n x 2n.
    #[getter]
    fn T0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.design.t0())
    }
    /// The feedback gain R^-1 (S + B'T0), n x 2n: u* = -gain x~ (eqs 23, 31).
    #[getter]
    fn gain<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.design.gain)
    }
    /// The state weight Q of eq (16) (symmetrized).
    #[getter]
    fn Q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.design.q)
    }
    /// The control weight R of eq (16) (symmetrized).
    #[getter]
    fn R<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.design.r)
    }
    /// The cross weight S of eq (29), or None.
    #[getter]
    fn S<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.design.s.as_ref().map(|s| matrix_out(py, s))
    }
    /// Frobenius norm of the left side of eq (22) (eq (32) with S): rounding level.
    #[getter]
    fn residual(&self) -> f64 {
        self.design.residual
    }
    /// t11 when T11 = t11 I (which the law (37) and the adaptive law (48) need), else None.
    #[getter]
    fn scalar_t11(&self) -> Option<f64> {
        self.design.scalar_t11
    }
    /// The construction used (`general-care`; `literal-theorem-1` is the CLI's `--literal`).
    #[getter]
    fn method(&self) -> &'static str {
        self.design.method.as_str()
    }

    /// The keys of `optctl synth --json`: `T11`, `T12`, `K` (lists of rows), `residual`,
    /// `scalar_t11`, `method`.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
            (0..m.nrows())
                .map(|i| m.row(i).iter().map(|&x| x + 0.0).collect())
                .collect()
        };
        let d = PyDict::new(py);
        d.set_item("T11", rows(&self.design.t11))?;
        d.set_item("T12", rows(&self.design.t12))?;
        d.set_item("K", rows(&self.design.k))?;
        d.set_item("residual", self.design.residual)?;
        d.set_item("scalar_t11", self.design.scalar_t11)?;
        d.set_item("method", self.design.method.as_str())?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let t11 = self
            .design
            .scalar_t11
            .map_or("None".to_string(), |t| format!("{t}"));
        format!(
            "Design(n={}, method={:?}, scalar_t11={t11}, residual={:.3e})",
            self.design.n,
            self.design.method.as_str(),
            self.design.residual
        )
    }
}
