//! numpy arrays in and out.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `values` as a new float64 array of `shape` (row-major).
pub(crate) fn array<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let flat = PyArray1::from_vec(py, values);
    Ok(flat.reshape(shape.to_vec())?.into_any())
}

/// `value` as `rows × components.len()` numbers, row-major, for the argument `argument`.
///
/// Anything numpy turns into an array of booleans, integers or floats of exactly that shape is
/// accepted and converted to float64; anything else (other shapes, strings, objects, complex
/// numbers) is a `ValueError` that names the argument and the expected shape. NaN, infinity and
/// limits are the runner's to check.
pub(crate) fn float_rows(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
    argument: &str,
    rows: usize,
    components: &[&str],
) -> PyResult<Vec<f64>> {
    let dim = components.len();
    let expected = || {
        format!(
            "{argument}: expected an array of numbers of shape ({rows}, {dim}), one row [{}] per agent",
            components.join(", ")
        )
    };
    let np = py.import("numpy")?;
    let array = np.call_method1("asarray", (value,)).map_err(|e| {
        PyValueError::new_err(format!("{}; numpy could not read it: {e}", expected()))
    })?;
    let dtype = array.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "b" | "i" | "u" | "f") {
        return Err(PyValueError::new_err(format!(
            "{}, got an array of dtype {}",
            expected(),
            dtype.str()?
        )));
    }
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape != [rows, dim] {
        let shown: Vec<String> = shape.iter().map(usize::to_string).collect();
        return Err(PyValueError::new_err(format!(
            "{}, got shape ({}{})",
            expected(),
            shown.join(", "),
            if shown.len() == 1 { "," } else { "" }
        )));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    let floats = np.call_method("ascontiguousarray", (array,), Some(&kwargs))?;
    let floats: PyReadonlyArrayDyn<'_, f64> = floats.extract()?;
    Ok(floats.as_slice()?.to_vec())
}
