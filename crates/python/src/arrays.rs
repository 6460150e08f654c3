//! Checked numpy input: the shape, dtype and values a call expects, or a
//! clear Python exception naming the argument and what would be valid.

use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;

/// `obj` as a read-only `(rows, cols)` float64 array with finite values.
///
/// # Errors
/// `TypeError` unless `obj` is a numpy array of float64; `ValueError` for
/// another shape or a non-finite value (naming the row and column).
pub fn matrix<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    rows: usize,
    cols: usize,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let want = || format!("a numpy float64 array of shape ({rows}, {cols})");
    let Ok(array) = obj.cast::<PyArray2<f64>>() else {
        let type_name = || {
            obj.get_type()
                .name()
                .map_or_else(|_| "?".to_owned(), |n| n.to_string())
        };
        return Err(match obj.cast::<numpy::PyUntypedArray>() {
            // float64 of another number of dimensions: a shape error.
            Ok(a) if a.dtype().is_equiv_to(&numpy::dtype::<f64>(obj.py())) => {
                PyValueError::new_err(format!(
                    "`{name}` must be {}, got shape {}",
                    want(),
                    shape_text(a.shape())
                ))
            }
            Ok(a) => PyTypeError::new_err(format!(
                "`{name}` must be {}, got an array of dtype {} and shape {} (use numpy.asarray(..., dtype=numpy.float64))",
                want(),
                a.dtype(),
                shape_text(a.shape())
            )),
            Err(_) => PyTypeError::new_err(format!(
                "`{name}` must be {}, got a {} (use numpy.asarray(..., dtype=numpy.float64))",
                want(),
                type_name()
            )),
        });
    };
    let shape = array.shape();
    if shape != [rows, cols] {
        return Err(PyValueError::new_err(format!(
            "`{name}` must be {}, got shape {}",
            want(),
            shape_text(shape)
        )));
    }
    let ro = array
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: cannot read the array ({e})")))?;
    if let Some(((r, c), v)) = ro.as_array().indexed_iter().find(|(_, v)| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "`{name}`[{r}, {c}] is {v}: every value must be finite"
        )));
    }
    Ok(ro)
}

/// `obj` (a sequence of ints or an integer numpy array) as vehicle indices
/// below `len`.
///
/// # Errors
/// `TypeError` for something that is not a sequence of ints; `IndexError`
/// for an index outside `0..len`.
pub fn indices(obj: &Bound<'_, PyAny>, name: &str, len: usize) -> PyResult<Vec<usize>> {
    let raw: Vec<i64> = if let Ok(a) = obj.cast::<PyArray1<i64>>() {
        a.to_vec()
            .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))?
    } else if obj.cast::<numpy::PyUntypedArray>().is_ok() {
        let np = obj.py().import("numpy")?;
        let kind: String = obj.getattr("dtype")?.getattr("kind")?.extract()?;
        if kind != "i" && kind != "u" {
            return Err(PyTypeError::new_err(format!(
                "`{name}` must hold integer vehicle indices, got an array of dtype {}",
                obj.getattr("dtype")?
            )));
        }
        let a = np.call_method1("ascontiguousarray", (obj, "int64"))?;
        let flat = a.call_method0("ravel")?;
        flat.cast::<PyArray1<i64>>()?
            .to_vec()
            .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))?
    } else {
        obj.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "`{name}` must be a sequence of integer vehicle indices, got a {}",
                obj.get_type()
                    .name()
                    .map_or_else(|_| "?".to_owned(), |n| n.to_string())
            ))
        })?
    };
    raw.into_iter()
        .map(|i| {
            usize::try_from(i).ok().filter(|&i| i < len).ok_or_else(|| {
                PyIndexError::new_err(format!(
                    "`{name}`: vehicle {i} is out of range for a batch of {len} (valid: 0 to {})",
                    len - 1
                ))
            })
        })
        .collect()
}

/// A shape as numpy prints it: `(3, 4)`, `(5,)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
