//! The Python package `optctl` (module `optctl._optctl`): a thin PyO3 layer over the optctl
//! crates, the implementation of R. Johansson, "Quadratic Optimization of Motion
//! Coordination and Control" (IEEE TAC 1990).
//!
//! - [`model::PyModel`] (`optctl.Model`): a URDF model and the rigid-body terms of eq (1)
//!   and the regressors, for one state or a batch (parallel, the GIL released);
//! - [`design::PyDesign`] (`optctl.synthesize`): T11, T12, K of Theorem 1 / eqs (29)-(32);
//! - [`laws::PyOptimalLaw`], [`laws::PyAdaptiveLaw`]: the laws (36)/(37) and (48)-(49),
//!   subclasses of [`laws::PyLaw`] (`optctl.Law`);
//! - [`simulate`]: scenarios run as `optctl simulate` runs them;
//! - [`errors`]: `ModelError`, `SynthError`, `ScenarioError` (ValueError) and
//!   `SimulationError` (RuntimeError), each carrying the Rust message.
//!
//! Inputs are numpy float64 arrays read in place (C or Fortran order; other dtypes and
//! sequences are converted once, see [`arrays`]); results are new arrays.

#![warn(missing_docs)]

use pyo3::prelude::*;

pub mod arrays;
pub mod batch;
pub mod bench;
pub mod design;
pub mod errors;
pub mod kernels;
pub mod law_core;
pub mod laws;
pub mod model;
pub mod partition;
pub mod simulate;
pub mod toml_value;
pub mod weights;

/// The extension module `optctl._optctl` (re-exported by the package `optctl`). The GIL is
/// declared used: single calls read the caller's arrays in place while holding it.
#[pymodule(gil_used = true)]
fn _optctl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add("SynthError", py.get_type::<errors::SynthError>())?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<partition::PyPartition>()?;
    m.add_class::<design::PyDesign>()?;
    m.add_class::<laws::PyLaw>()?;
    m.add_class::<laws::PyOptimalLaw>()?;
    m.add_class::<laws::PyAdaptiveLaw>()?;
    m.add_function(wrap_pyfunction!(design::synthesize, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate_toml, m)?)?;
    m.add_function(wrap_pyfunction!(batch::set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(batch::get_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_loop_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_law_step_seconds, m)?)?;
    Ok(())
}
