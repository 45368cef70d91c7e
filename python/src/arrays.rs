//! numpy arrays in: checked for dtype, shape, layout and finite values before any work, so a
//! bad array is a clear exception and never a crash; copied once into Rust while the GIL is
//! held (so no other Python thread can change them mid-computation).

use numpy::{PyArray2, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The rows of an (N, 3) float32 or float64 C-contiguous array, as float64. `what` names the
/// argument in messages.
///
/// # Errors
/// `TypeError` for something that is not a numpy array or has another dtype; `ValueError` for
/// another shape or a non-contiguous array, and (unless `allow_non_finite`) for NaN or
/// infinite values, naming the first bad row.
pub fn points(
    array: &Bound<'_, PyAny>,
    what: &str,
    allow_non_finite: bool,
) -> PyResult<Vec<[f64; 3]>> {
    let untyped = array.cast::<PyUntypedArray>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{what} must be a numpy array of shape (N, 3), float32 or float64, not {} (use \
             numpy.asarray)",
            type_name(array)
        ))
    })?;
    let shape = untyped.shape();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(PyValueError::new_err(format!("{what} must have shape (N, 3), not {shape:?}")));
    }
    if !untyped.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "{what} is not C-contiguous (a slice or a transpose?): pass \
             numpy.ascontiguousarray({what})"
        )));
    }
    let rows: Vec<[f64; 3]> = if let Ok(a) = array.cast::<PyArray2<f64>>() {
        let a = a.try_readonly()?;
        a.as_slice()?.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    } else if let Ok(a) = array.cast::<PyArray2<f32>>() {
        let a = a.try_readonly()?;
        a.as_slice()?.chunks_exact(3).map(|c| [c[0], c[1], c[2]].map(f64::from)).collect()
    } else {
        return Err(PyTypeError::new_err(format!(
            "{what} must be float32 or float64, not {} (use {what}.astype(numpy.float64))",
            untyped.dtype()
        )));
    };
    if rows.is_empty() {
        return Err(PyValueError::new_err(format!(
            "{what} is empty: an object needs at least 4 points"
        )));
    }
    if !allow_non_finite
        && let Some(first) = rows.iter().position(|p| p.iter().any(|c| !c.is_finite()))
    {
        let count = rows.iter().filter(|p| p.iter().any(|c| !c.is_finite())).count();
        return Err(PyValueError::new_err(format!(
            "{what} has {count} rows with NaN or infinite values (the first is row {first}): \
             remove them, or pass drop_non_finite=True to drop them as the file readers do"
        )));
    }
    Ok(rows)
}

/// The rows of an (M, 3) integer array of vertex indices.
///
/// # Errors
/// As [`points`], for a non-integer dtype or a negative or too large index.
pub fn triangles(array: &Bound<'_, PyAny>) -> PyResult<Vec<[u32; 3]>> {
    let untyped = array.cast::<PyUntypedArray>().map_err(|_| {
        PyTypeError::new_err(format!(
            "triangles must be a numpy integer array of shape (M, 3), not {}",
            type_name(array)
        ))
    })?;
    let shape = untyped.shape();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "triangles must have shape (M, 3), not {shape:?}"
        )));
    }
    if !untyped.is_c_contiguous() {
        return Err(PyValueError::new_err(
            "triangles is not C-contiguous: pass numpy.ascontiguousarray(triangles)",
        ));
    }
    let index = |i: i64| {
        u32::try_from(i).map_err(|_| {
            PyValueError::new_err(format!("triangles: index {i} is not a vertex index"))
        })
    };
    let flat: Vec<u32> = if let Ok(a) = array.cast::<PyArray2<i64>>() {
        a.try_readonly()?.as_slice()?.iter().map(|&i| index(i)).collect::<PyResult<_>>()?
    } else if let Ok(a) = array.cast::<PyArray2<i32>>() {
        a.try_readonly()?.as_slice()?.iter().map(|&i| index(i.into())).collect::<PyResult<_>>()?
    } else if let Ok(a) = array.cast::<PyArray2<u32>>() {
        a.try_readonly()?.as_slice()?.to_vec()
    } else if let Ok(a) = array.cast::<PyArray2<u64>>() {
        let to = |i: u64| i64::try_from(i).unwrap_or(i64::MAX);
        a.try_readonly()?.as_slice()?.iter().map(|&i| index(to(i))).collect::<PyResult<_>>()?
    } else {
        return Err(PyTypeError::new_err(format!(
            "triangles must be int32, int64, uint32 or uint64, not {}",
            untyped.dtype()
        )));
    };
    Ok(flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

fn type_name(value: &Bound<'_, PyAny>) -> String {
    value.get_type().name().map_or_else(|_| "that".to_string(), |n| n.to_string())
}
