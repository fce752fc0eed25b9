//! Arrays in and out.
//!
//! In: anything `numpy.asarray` takes, of any real dtype (float16/32/64, integers), converted
//! to `float64` by numpy (no copy when it already is); then read into the flat Rust vectors the
//! library crates take. Out: Rust vectors moved into NumPy arrays without a copy (the array's
//! `base` is the Rust allocation), made read-only where they are attributes of an immutable
//! object.

use numpy::ndarray::{Array1, Array2, ArrayD, IxDyn};
use numpy::{
    AllowTypeChange, Element, IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayLikeDyn,
};
use pyo3::prelude::*;
use tetcloud_geom::DVec3;

use crate::error::value;

/// Reads `obj` as a float64 array of any shape.
fn float_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<PyArrayLikeDyn<'py, f64, AllowTypeChange>> {
    obj.extract::<PyArrayLikeDyn<'py, f64, AllowTypeChange>>()
        .map_err(|e| value(format!("{what}: expected an array of real numbers ({e})")))
}

/// `obj` as points: an `(n, 3)` array.
///
/// # Errors
/// `ValueError` naming `what` when `obj` is not an `(n, 3)` array of real numbers.
pub fn points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<DVec3>> {
    let arr = float_array(obj, what)?;
    let a = arr.as_array();
    if a.ndim() != 2 || a.shape()[1] != 3 {
        return Err(value(format!(
            "{what}: expected an array of shape (n, 3), found shape {:?}",
            a.shape()
        )));
    }
    Ok(match a.as_slice() {
        Some(flat) => flat
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect(),
        None => a
            .outer_iter()
            .map(|r| DVec3::new(r[0], r[1], r[2]))
            .collect(),
    })
}

/// `obj` as query points: shape `(..., 3)`; returns the points and the leading shape.
///
/// # Errors
/// `ValueError` when the last axis is not of length 3.
pub fn query_points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<DVec3>, Vec<usize>)> {
    let arr = float_array(obj, what)?;
    let a = arr.as_array();
    if a.ndim() == 0 || a.shape()[a.ndim() - 1] != 3 {
        return Err(value(format!(
            "{what}: expected an array of shape (..., 3), found shape {:?}",
            a.shape()
        )));
    }
    let lead = a.shape()[..a.ndim() - 1].to_vec();
    let flat: Vec<f64> = a.iter().copied().collect();
    let pts = flat
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect();
    Ok((pts, lead))
}

/// `obj` as one value per point: a 1-D array of length `n`, every value finite.
///
/// # Errors
/// `ValueError` when `obj` is not a 1-D array of real numbers of length `n`, or naming the
/// first row whose value is NaN or infinite.
pub fn values(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let arr = float_array(obj, what)?;
    let a = arr.as_array();
    if a.ndim() != 1 {
        return Err(value(format!(
            "{what}: expected a 1-D array of one value per point, found shape {:?}",
            a.shape()
        )));
    }
    if a.len() != n {
        return Err(value(format!(
            "{what}: {} values given for {n} points",
            a.len()
        )));
    }
    let v: Vec<f64> = a.iter().copied().collect();
    if let Some((row, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(value(format!(
            "{what}: the value of row {row} is not finite ({x})"
        )));
    }
    Ok(v)
}

/// `obj` as a list of floats: a number or a 1-D sequence.
///
/// # Errors
/// `ValueError` when `obj` is neither.
pub fn float_list(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let arr = float_array(obj, what)?;
    let a = arr.as_array();
    if a.ndim() > 1 {
        return Err(value(format!(
            "{what}: expected a number or a 1-D sequence of numbers, found shape {:?}",
            a.shape()
        )));
    }
    Ok(a.iter().copied().collect())
}

/// A 3-vector from a sequence of three numbers.
///
/// # Errors
/// `ValueError` naming `what` otherwise.
pub fn vec3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<DVec3> {
    let v = float_list(obj, what)?;
    match v[..] {
        [x, y, z] => Ok(DVec3::new(x, y, z)),
        _ => Err(value(format!(
            "{what}: expected three numbers, found {}",
            v.len()
        ))),
    }
}

/// Moves `data` (row-major, `cols` per row) into a NumPy array without copying it.
///
/// # Errors
/// `ValueError` if `data.len()` is not a multiple of `cols` (a bug).
pub fn matrix<T: Element>(
    py: Python<'_>,
    data: Vec<T>,
    cols: usize,
) -> PyResult<Bound<'_, PyArray2<T>>> {
    let rows = data.len().checked_div(cols).unwrap_or(0);
    Ok(Array2::from_shape_vec((rows, cols), data)
        .map_err(|e| value(format!("internal array shape: {e}")))?
        .into_pyarray(py))
}

/// Moves `data` into a 1-D NumPy array without copying it.
#[must_use]
pub fn vector<T: Element>(py: Python<'_>, data: Vec<T>) -> Bound<'_, PyArray1<T>> {
    Array1::from_vec(data).into_pyarray(py)
}

/// Moves `data` into a NumPy array of shape `shape` without copying it.
///
/// # Errors
/// `ValueError` if the sizes disagree (a bug).
pub fn shaped<'py, T: Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    Ok(ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| value(format!("internal array shape: {e}")))?
        .into_pyarray(py))
}

/// Makes `array` read-only (`flags.writeable = False`) and returns it unbound.
///
/// # Errors
/// If NumPy refuses (it does not for arrays it does not share).
pub fn frozen<T>(array: Bound<'_, T>) -> PyResult<Py<T>> {
    array
        .as_any()
        .getattr("flags")?
        .setattr("writeable", false)?;
    Ok(array.unbind())
}

/// Flattens `[u32; K]` rows into `i32` (NumPy `intc`, as scipy's index arrays), with
/// `u32::MAX` (no neighbour) becoming `-1`.
///
/// # Errors
/// `ValueError` when an index does not fit (more than 2³¹ − 1 items).
pub fn indices<const K: usize>(
    rows: impl ExactSizeIterator<Item = [u32; K]>,
) -> PyResult<Vec<i32>> {
    let mut out = Vec::with_capacity(rows.len() * K);
    for row in rows {
        for v in row {
            out.push(index(v)?);
        }
    }
    Ok(out)
}

/// One index as `i32` (`u32::MAX` → `-1`).
///
/// # Errors
/// `ValueError` when it does not fit.
pub fn index(v: u32) -> PyResult<i32> {
    if v == u32::MAX {
        return Ok(-1);
    }
    i32::try_from(v).map_err(|_| value(format!("index {v} does not fit a 32-bit signed integer")))
}
