//! Python bindings of the workspace, importable as `sea_impedance`: the impedance controller
//! ([`controller`]), its adaptive network ([`network`]), the paper's two-link arm
//! ([`arm`]) and the closed-loop scenarios ([`scenario`]), with NumPy arrays in and out.
//!
//! Every error is raised as `sea_impedance.Error` (a `ValueError`) carrying the Rust message
//! ([`error`]). The stubs `sea_impedance.pyi` beside this crate document the Python API.

use pyo3::prelude::*;

pub mod arm;
pub mod arrays;
pub mod controller;
pub mod error;
pub mod network;
pub mod scenario;
pub mod spec;

/// The `sea_impedance` module.
#[pymodule]
fn sea_impedance(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<error::Error>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<network::Network>()?;
    m.add_class::<arm::Arm>()?;
    m.add_class::<scenario::Scenario>()?;
    Ok(())
}
