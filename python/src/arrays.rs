//! NumPy arrays in and out: fixed shapes read into stack vectors (a float64 array without
//! conversion; rust-numpy's borrow check of it makes one small allocation), results written
//! into new arrays or into a caller's `out=` array.

use nalgebra::{SMatrix, SVector};
use numpy::ndarray::{ArrayView, Dimension};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLikeDyn, PyArrayMethods, ToPyArray};
use pyo3::prelude::*;

use crate::error::{Error, to_py};

/// An array-like argument: a float64 array of the expected dimension is read in place,
/// anything else (a list, an integer array) converted by NumPy first.
pub type ArrayArg<'py> = Bound<'py, PyAny>;

/// The `R × C` matrix in `a` (row-major as NumPy sees it), which must have shape `shape`
/// (`[R]` for a vector, `[R, C]` for a matrix); `name` names the argument in the error.
pub fn matrix<const R: usize, const C: usize>(
    name: &str,
    shape: &[usize],
    a: &ArrayArg<'_>,
) -> PyResult<SMatrix<f64, R, C>> {
    // The fast path, a float64 array of the right dimension: no conversion, static shapes.
    match shape.len() {
        1 => {
            if let Ok(a) = a.cast::<PyArray1<f64>>() {
                return fill(name, shape, a.try_readonly().map_err(to_py)?.as_array());
            }
        }
        2 => {
            if let Ok(a) = a.cast::<PyArray2<f64>>() {
                return fill(name, shape, a.try_readonly().map_err(to_py)?.as_array());
            }
        }
        _ => {}
    }
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = a.extract()?;
    fill(name, shape, a.as_array())
}

/// The `R × C` matrix in `view`, which must have shape `shape`.
fn fill<const R: usize, const C: usize, D: Dimension>(
    name: &str,
    shape: &[usize],
    view: ArrayView<'_, f64, D>,
) -> PyResult<SMatrix<f64, R, C>> {
    if view.shape() != shape {
        return Err(Error::new_err(format!(
            "`{name}` must have shape {shape:?}, got {:?}",
            view.shape()
        )));
    }
    let mut m = SMatrix::<f64, R, C>::zeros();
    for (k, v) in view.iter().enumerate() {
        // Row-major entry k of the array is (k / C, k % C).
        if let Some(slot) = m.get_mut((k / C, k % C)) {
            *slot = *v;
        }
    }
    Ok(m)
}

/// The length-`N` vector in `a`.
pub fn vector<const N: usize>(name: &str, a: &ArrayArg<'_>) -> PyResult<SVector<f64, N>> {
    matrix::<N, 1>(name, &[N], a)
}

/// `v` in `out` (a float64 array of shape `(N,)`, returned), or in a new array.
pub fn write_vector<'py, const N: usize>(
    py: Python<'py>,
    v: &SVector<f64, N>,
    out: Option<Bound<'py, PyArray1<f64>>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let Some(out) = out else {
        return Ok(PyArray1::from_slice(py, v.as_slice()));
    };
    {
        let mut w = out.try_readwrite().map_err(to_py)?;
        let mut view = w.as_array_mut();
        if view.len() != N {
            return Err(Error::new_err(format!(
                "`out` must have shape ({N},), got {:?}",
                view.shape()
            )));
        }
        for (o, x) in view.iter_mut().zip(v.iter()) {
            *o = *x;
        }
    }
    Ok(out)
}

/// A new array of the matrix `m` (shape `(R, C)`).
pub fn new_matrix<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyAny> {
    m.to_pyarray(py).into_any()
}
