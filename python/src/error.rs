//! `sea_impedance.Error`, and the conversion of the workspace's errors into it.

use pyo3::PyErr;
use pyo3::exceptions::PyValueError;

pyo3::create_exception!(
    sea_impedance,
    Error,
    PyValueError,
    "An error of the Rust library (bad configuration, bad input, a failed step), with its message."
);

/// `sea_impedance.Error` with the message of `e`.
pub fn to_py(e: impl std::fmt::Display) -> PyErr {
    Error::new_err(e.to_string())
}
