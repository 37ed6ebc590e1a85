//! NumPy arrays in and out: fixed shapes read into stack vectors, results written into new
//! arrays or into a caller's `out=` array.
//!
//! A float64 array of the expected dimension (the fast path) is read in place, through its
//! data pointer, shape and byte strides (any layout: a transposed, sliced, reversed or
//! unaligned view reads correctly), without rust-numpy's dynamic borrow check, which
//! allocates on every borrow. An `out=` array is checked to be writeable (NumPy's WRITEABLE
//! flag) and of shape `(N,)`, then written the same way. The fast path allocates nothing on
//! the Rust side: `Controller.step` on float64 arrays with `out=` makes no Rust allocation
//! (python/tests/test_allocations.py counts them, in a build with the `count-allocations`
//! feature). Anything else (a list, an integer or a big-endian array) is converted by NumPy
//! into a new float64 array first, and that path allocates.
//!
//! Reading and writing without the borrow check is sound here because the GIL is held
//! throughout (`Python<'py>`, the extension is not free-threaded), no Python code runs while an
//! array is read or written, no code of this crate keeps a view of an array across a release
//! of the GIL (`py.detach`), and every input is copied into a stack matrix before anything is
//! written, so an `out` that aliases an input (or overlaps itself) is harmless: the reads are
//! done, and the writes go through raw pointers, never through Rust references.

use nalgebra::{SMatrix, SVector};
use numpy::ndarray::{ArrayView, Dimension};
use numpy::npyffi::{self, NPY_ARRAY_WRITEABLE};
use numpy::{
    AllowTypeChange, PyArray, PyArray1, PyArray2, PyArrayLikeDyn, PyArrayMethods,
    PyUntypedArrayMethods, ToPyArray,
};
use pyo3::prelude::*;

use crate::error::Error;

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
    // The fast path, a float64 array of the right dimension: read in place, no allocation.
    match shape.len() {
        1 => {
            if let Ok(a) = a.cast::<PyArray1<f64>>() {
                return read_in_place(name, shape, a);
            }
        }
        2 => {
            if let Ok(a) = a.cast::<PyArray2<f64>>() {
                return read_in_place(name, shape, a);
            }
        }
        _ => {}
    }
    // Anything else: converted by NumPy (a new array, and rust-numpy's borrow of it, allocate).
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = a.extract()?;
    fill(name, shape, a.as_array())
}

/// The `R × C` matrix in the float64 array `a` (1-D for a vector, `C == 1`, or 2-D), which
/// must have shape `shape`, read through its data pointer and byte strides without
/// rust-numpy's borrow check (the module documentation says why that is sound).
fn read_in_place<const R: usize, const C: usize, D: Dimension>(
    name: &str,
    shape: &[usize],
    a: &Bound<'_, PyArray<f64, D>>,
) -> PyResult<SMatrix<f64, R, C>> {
    let got = a.shape();
    if got != shape {
        return Err(shape_error(name, shape, got));
    }
    let strides = a.strides();
    let base = a.data().cast::<u8>().cast_const();
    let row_stride = strides.first().copied().unwrap_or(0);
    let column_stride = strides.get(1).copied().unwrap_or(0);
    let mut m = SMatrix::<f64, R, C>::zeros();
    for i in 0..R {
        for j in 0..C {
            // Entry (i, j) is at `i` row strides and `j` column strides (bytes, either sign,
            // not necessarily multiples of 8) from the data pointer; a vector has `C == 1`.
            let offset = i as isize * row_stride + j as isize * column_stride;
            // SAFETY: the GIL is held and no Python code runs while we read, so nothing
            // writes or frees the array's memory meanwhile; the shape is `shape` (checked
            // above), so `i < shape[0]` and `j < shape[1]` (or `j == 0`) address an element
            // of the array, which NumPy keeps inside its buffer; the element is a float64
            // (the cast checked the dtype), read unaligned (a view may be unaligned) and by
            // value, copied into this stack matrix before anything is written, so an `out`
            // aliasing the input is harmless.
            m[(i, j)] = unsafe { base.offset(offset).cast::<f64>().read_unaligned() };
        }
    }
    Ok(m)
}

/// The error of an array of shape `got` where `shape` was expected.
fn shape_error(name: &str, shape: &[usize], got: &[usize]) -> PyErr {
    Error::new_err(format!("`{name}` must have shape {shape:?}, got {got:?}"))
}

/// The `R × C` matrix in `view`, which must have shape `shape`.
fn fill<const R: usize, const C: usize, D: Dimension>(
    name: &str,
    shape: &[usize],
    view: ArrayView<'_, f64, D>,
) -> PyResult<SMatrix<f64, R, C>> {
    if view.shape() != shape {
        return Err(shape_error(name, shape, view.shape()));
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

/// An error unless `out` is writeable (NumPy's WRITEABLE flag) and of shape `(N,)`: what
/// [`write_vector`] checks, for a caller to check before it changes anything.
pub fn check_out<const N: usize>(out: &Bound<'_, PyArray1<f64>>) -> PyResult<()> {
    // SAFETY: `out` is a live NumPy array (the cast to `PyArray1` checked it), whose object
    // fields NumPy's C API lets us read while the GIL is held.
    let flags = unsafe { (*npyffi::_PyArray_GET_ITEM_DATA(out.as_array_ptr())).flags };
    if flags & NPY_ARRAY_WRITEABLE == 0 {
        return Err(Error::new_err(format!(
            "`out` is not writeable (its WRITEABLE flag is unset): pass a writeable float64 \
             array of shape ({N},)"
        )));
    }
    if out.shape() != [N] {
        return Err(Error::new_err(format!(
            "`out` must have shape ({N},), got {:?}",
            out.shape()
        )));
    }
    Ok(())
}

/// `v` in `out` (a writeable float64 array of shape `(N,)`, returned), or in a new array.
/// Writing into `out` allocates nothing: its WRITEABLE flag and shape are checked here, and
/// it is written through its data pointer and stride, without rust-numpy's borrow check.
pub fn write_vector<'py, const N: usize>(
    py: Python<'py>,
    v: &SVector<f64, N>,
    out: Option<Bound<'py, PyArray1<f64>>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let Some(out) = out else {
        return Ok(PyArray1::from_slice(py, v.as_slice()));
    };
    check_out::<N>(&out)?;
    let stride = out.strides().first().copied().unwrap_or(0);
    let base = out.data().cast::<u8>();
    for (k, x) in v.iter().enumerate() {
        // SAFETY: the GIL is held and no Python code runs while we write; `out` is writeable
        // (checked above) and of shape (N,), so element `k < N` lies `k` strides (bytes,
        // either sign) from the data pointer, inside the array's buffer; it is written
        // unaligned and through a raw pointer, after every input was copied into stack
        // matrices, so an `out` that aliases an input or overlaps itself (a zero stride) is
        // harmless.
        unsafe {
            base.offset(k as isize * stride)
                .cast::<f64>()
                .write_unaligned(*x)
        };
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
