//! Conversions between Python objects and the plain `f64` slices the core takes, and the
//! mapping of core errors onto Python exceptions.
//!
//! Vector inputs are copied into fixed-size stack buffers (a configuration is at most
//! `cfsr_core::MAX_NQ` floats), so no call allocates for its arguments; a contiguous float64 array is
//! read straight from its buffer, anything else goes through numpy's conversion once.
//!
//! Dtype rules (docs/validation.md): arrays and sequences of real numbers — any float or
//! integer dtype, signed or unsigned — are accepted and converted to float64; bool, complex,
//! datetime/timedelta, object, string/bytes and structured dtypes raise `TypeError`; a wrong
//! number of dimensions or entries raises `ValueError` naming the argument.

use cfsr_core::Error;
use numpy::ndarray::{Array2, Array3};
use numpy::npyffi::NPY_TYPES;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayLike1, PyArrayLike2, PyArrayMethods};
use numpy::{PyArrayDescrMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::ffi::c_int;

/// Converts a core error: an unknown name is a `KeyError`, everything else (lengths,
/// non-finite entries, non-unit quaternions, singular inertias) a `ValueError`.
pub fn core_err(e: Error) -> PyErr {
    match e {
        Error::UnknownName { .. } | Error::UnknownFrame { .. } | Error::UnknownBody { .. } => {
            PyKeyError::new_err(e.to_string())
        }
        _ => PyValueError::new_err(e.to_string()),
    }
}

fn wrong_length(what: &str, expected: usize, got: usize) -> PyErr {
    PyValueError::new_err(format!("`{what}` has length {got}, expected {expected}"))
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// numpy dtype kinds of real numbers: floating point, signed and unsigned integer.
const REAL_KINDS: &[u8] = b"fiu";

/// `ob` as a numpy array (sequences converted by `numpy.asarray`), refusing any dtype that is
/// not a real number with a `TypeError` naming the argument and the dtype.
fn real_array<'py>(ob: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    let array = match ob.cast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => {
            let py = ob.py();
            let converted = py.import("numpy")?.call_method1("asarray", (ob,)).map_err(|e| {
                // KeyboardInterrupt and SystemExit (raised by signal handlers) pass unchanged.
                if !e.is_instance_of::<pyo3::exceptions::PyException>(py) {
                    return e;
                }
                let message = format!("`{what}` is not an array of numbers: {e}");
                if e.is_instance_of::<PyTypeError>(py) {
                    PyTypeError::new_err(message)
                } else {
                    PyValueError::new_err(message)
                }
            })?;
            converted
                .cast_into::<PyUntypedArray>()
                .map_err(|_| PyTypeError::new_err(format!("`{what}` is not an array of numbers")))?
        }
    };
    let dtype = array.dtype();
    if !REAL_KINDS.contains(&dtype.kind()) {
        return Err(PyTypeError::new_err(format!(
            "`{what}` must hold real numbers (a float or integer dtype), got dtype {dtype}"
        )));
    }
    Ok(array)
}

/// `ob` as a 1-D float64 array when it is one in native byte order, checked on the array's
/// own type descriptor (no descriptor is looked up or compared, as `cast::<PyArray1<f64>>`
/// does: a fifth of the argument cost of a forward-dynamics call); `None` for anything else.
#[inline]
fn native_f64_vector<'a, 'py>(ob: &'a Bound<'py, PyAny>) -> Option<&'a Bound<'py, PyArray1<f64>>> {
    let arr = ob.cast::<PyUntypedArray>().ok()?;
    if arr.ndim() != 1 {
        return None;
    }
    let dtype = arr.dtype();
    if dtype.num() != NPY_TYPES::NPY_DOUBLE as c_int || dtype.is_native_byteorder() == Some(false) {
        return None;
    }
    // SAFETY: `ob` is a numpy array (checked by the cast above) with one dimension and the
    // float64 type number in native byte order: exactly what `PyArray1<f64>` describes.
    Some(unsafe { ob.cast_unchecked::<PyArray1<f64>>() })
}

/// The entries of `ob`, read in place, when it is an aligned, contiguous 1-D float64 array in
/// native byte order with `expected` entries; `None` for anything else (take `vector`). Only
/// fields of the array object are read: no Python code runs and nothing is raised.
///
/// # Safety
///
/// No Python code may run while the slice lives (Python code could write to the array), and
/// the caller must hold the interpreter (a GIL build, abi3), as every caller here does.
#[inline]
pub unsafe fn contiguous_vector<'a>(ob: &'a Bound<'_, PyAny>, expected: usize) -> Option<&'a [f64]> {
    let arr = native_f64_vector(ob)?;
    // SAFETY: rust-numpy's dynamic borrow tracking is skipped (see `vector`); the caller runs
    // no Python code while the slice lives, and this crate never writes to a caller's array.
    let s = unsafe { arr.as_slice() }.ok()?;
    (s.len() == expected).then_some(s)
}

/// Reads a 1-D float64-convertible argument of length `expected` into `buf` (no allocation)
/// and returns the filled part. Finiteness is left to the core, which names the entry.
#[inline]
pub fn vector<'b>(ob: &Bound<'_, PyAny>, what: &str, expected: usize, buf: &'b mut [f64]) -> PyResult<&'b [f64]> {
    if expected > buf.len() {
        return Err(PyValueError::new_err(format!("`{what}`: {expected} entries exceed the capacity")));
    }
    let out = &mut buf[..expected];
    if let Some(arr) = native_f64_vector(ob) {
        let got = arr.len();
        if got != expected {
            return Err(wrong_length(what, expected, got));
        }
        // SAFETY: rust-numpy's dynamic borrow tracking is skipped for this one read: it costs
        // a hash-map insert and removal per argument (a third of the binding overhead of a
        // forward-dynamics call). The read is sound without it: the interpreter is attached
        // (a GIL build, abi3), no Python code runs between taking the slice and the end of the
        // copy, and this crate never holds a mutable borrow of a caller's array.
        if let Ok(s) = unsafe { arr.as_slice() } {
            out.copy_from_slice(s);
            return Ok(out);
        }
        // Strided: the tracked, safe path.
        let ro = arr.try_readonly().map_err(|e| PyValueError::new_err(format!("`{what}`: {e}")))?;
        for (dst, src) in out.iter_mut().zip(ro.as_array().iter()) {
            *dst = *src;
        }
        return Ok(out);
    }
    let arr = real_array(ob, what)?;
    if arr.ndim() != 1 {
        return Err(PyValueError::new_err(format!(
            "`{what}` must be 1-D with {expected} entries, got an array of shape {}",
            shape_text(arr.shape())
        )));
    }
    let like: PyArrayLike1<'_, f64, AllowTypeChange> = arr.as_any().extract().map_err(|e: PyErr| {
        PyValueError::new_err(format!("`{what}` must be a 1-D array-like of {expected} floats: {e}"))
    })?;
    let got = like.len();
    if got != expected {
        return Err(wrong_length(what, expected, got));
    }
    for (dst, src) in out.iter_mut().zip(like.as_array().iter()) {
        *dst = *src;
    }
    Ok(out)
}

/// A 2-D float64 argument in row-major order: borrowed from the array when it is
/// C-contiguous float64 (zero copy), copied once otherwise.
pub struct Matrix<'py> {
    array: PyArrayLike2<'py, f64, AllowTypeChange>,
    copy: Option<Vec<f64>>,
    /// Number of rows.
    pub rows: usize,
}

impl Matrix<'_> {
    /// Row-major entries (`rows * cols`).
    pub fn as_slice(&self) -> &[f64] {
        match &self.copy {
            Some(v) => v,
            None => self.array.as_slice().unwrap_or(&[]),
        }
    }
}

/// Reads a 2-D float64-convertible argument with `cols` columns (and `rows` rows if given).
pub fn matrix<'py>(ob: &Bound<'py, PyAny>, what: &str, rows: Option<usize>, cols: usize) -> PyResult<Matrix<'py>> {
    let expected = match rows {
        Some(r) => format!("({r}, {cols})"),
        None => format!("(N, {cols})"),
    };
    let bad_shape = |shape: &[usize]| {
        PyValueError::new_err(format!("`{what}` must have shape {expected}, got shape {}", shape_text(shape)))
    };
    let arr = real_array(ob, what)?;
    if arr.ndim() != 2 {
        return Err(bad_shape(arr.shape()));
    }
    let array: PyArrayLike2<'py, f64, AllowTypeChange> = arr.as_any().extract().map_err(|e: PyErr| {
        PyValueError::new_err(format!("`{what}` must be a 2-D array-like of floats with shape {expected}: {e}"))
    })?;
    let shape = array.shape();
    let r = shape[0];
    if shape[1] != cols || rows.is_some_and(|want| want != r) {
        return Err(bad_shape(shape));
    }
    // `as_slice` also accepts Fortran order (memory order): borrow C-contiguous data only,
    // copy anything else in logical (row-major) order.
    let copy = if array.is_c_contiguous() && array.as_slice().is_ok() {
        None
    } else {
        Some(array.as_array().iter().copied().collect())
    };
    Ok(Matrix { array, copy, rows: r })
}

/// A new `(rows, cols)` float64 array with entries `f(i, j)`.
pub fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    f: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows, cols), |(i, j)| f(i, j)).into_pyarray(py)
}

/// A new `(rows, cols)` float64 array taking ownership of the row-major `data`.
pub fn array2_from_vec(py: Python<'_>, rows: usize, cols: usize, data: Vec<f64>) -> Bound<'_, PyArray2<f64>> {
    match Array2::from_shape_vec((rows, cols), data) {
        Ok(a) => a.into_pyarray(py),
        // Unreachable (callers size `data` as rows * cols); an empty array rather than a panic.
        Err(_) => PyArray2::zeros(py, [rows, cols], false),
    }
}

/// A new `(n, m, m)` float64 array taking ownership of the row-major `data`.
pub fn array3_from_vec(py: Python<'_>, n: usize, m: usize, data: Vec<f64>) -> Bound<'_, PyArray3<f64>> {
    match Array3::from_shape_vec((n, m, m), data) {
        Ok(a) => a.into_pyarray(py),
        Err(_) => PyArray3::zeros(py, [n, m, m], false),
    }
}

/// A new 1-D float64 array copied from `s`.
#[inline]
pub fn array1<'py>(py: Python<'py>, s: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, s)
}
