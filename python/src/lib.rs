//! Python bindings of the workspace, importable as `sea_impedance`: the impedance controller
//! ([`controller`]), its adaptive network ([`network`]), the paper's two-link arm
//! ([`arm`]), the closed-loop scenarios ([`scenario`]) and sweeps of them ([`sweep`]), with
//! NumPy arrays in and out. The extension is `sea_impedance._native`, re-exported by the
//! package `sea_impedance` (`sea_impedance/__init__.py`), whose module `sea_impedance.sweep`
//! runs sweeps locally or on Dask.
//!
//! Every error is raised as `sea_impedance.Error` (a `ValueError`) carrying the Rust message
//! ([`error`]). The stubs `sea_impedance/_native.pyi` beside this crate document the Python
//! API. With the `count-allocations` feature the extension counts its Rust heap allocations
//! (module `alloc_count`, `sea_impedance._native._rust_allocations()`), for the tests.

use pyo3::prelude::*;

#[cfg(feature = "count-allocations")]
pub mod alloc_count;
pub mod arm;
pub mod arrays;
pub mod controller;
pub mod error;
pub mod network;
pub mod scenario;
pub mod spec;
pub mod sweep;

/// The extension module `sea_impedance._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<error::Error>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<network::Network>()?;
    m.add_class::<arm::Arm>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<sweep::SweepPlan>()?;
    #[cfg(feature = "count-allocations")]
    m.add_function(wrap_pyfunction!(alloc_count::_rust_allocations, m)?)?;
    Ok(())
}
