//! `Info` maps as Python dicts: one env's, and many envs' merged as Gymnasium's vector envs
//! merge them (an array per key with a `_key` mask).

use numpy::{PyArray1, PyArrayMethods};
use praxis_env::{Info, InfoValue};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// One value as a Python object: `float`, `bool`, `str` or a `float64` array.
fn value<'py>(py: Python<'py>, v: &InfoValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        InfoValue::Number(x) => x.into_pyobject(py)?.into_any(),
        InfoValue::Flag(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        InfoValue::Text(s) => s.into_pyobject(py)?.into_any(),
        InfoValue::Vector(x) => PyArray1::from_slice(py, x).into_any(),
    })
}

/// One env's info as a dict.
pub fn info_dict<'py>(py: Python<'py>, info: &Info) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in &info.0 {
        d.set_item(k, value(py, v)?)?;
    }
    Ok(d)
}

/// Add env `i`'s info to a vector info dict, as Gymnasium's `VectorEnv._add_info`: numbers
/// go into `float64` arrays, flags into `bool` arrays, vectors into `(num_envs, len)`
/// arrays (an object array when lengths differ), texts into object arrays; `_key` marks
/// the envs that have the key.
pub fn add_info<'py>(
    py: Python<'py>,
    infos: &Bound<'py, PyDict>,
    info: &Info,
    i: usize,
    n: usize,
) -> PyResult<()> {
    let np = py.import("numpy")?;
    for (k, v) in &info.0 {
        let array = match infos.get_item(k)? {
            Some(a) => a,
            None => {
                let a = match v {
                    InfoValue::Number(_) => np.call_method1("zeros", (n, "float64"))?,
                    InfoValue::Flag(_) => np.call_method1("zeros", (n, "bool"))?,
                    InfoValue::Vector(x) => np.call_method1("zeros", ((n, x.len()), "float64"))?,
                    InfoValue::Text(_) => np.call_method1("full", (n, py.None(), "object"))?,
                };
                infos.set_item(k, &a)?;
                a
            }
        };
        let fits = match v {
            InfoValue::Vector(x) => {
                let shape: Vec<usize> = array.getattr("shape")?.extract()?;
                shape.len() == 2 && shape[1] == x.len()
            }
            _ => true,
        };
        if fits {
            array.set_item(i, value(py, v)?)?;
        } else {
            // Vectors of different lengths under one key: an object array of arrays.
            let objects = np.call_method1("full", (n, py.None(), "object"))?;
            for j in 0..n {
                let mask = infos.get_item(format!("_{k}"))?;
                let present = match &mask {
                    Some(m) => m.get_item(j)?.is_truthy()?,
                    None => false,
                };
                if present {
                    objects.set_item(j, array.get_item(j)?.call_method0("copy")?)?;
                }
            }
            objects.set_item(i, value(py, v)?)?;
            infos.set_item(k, objects)?;
        }
        let mask_key = format!("_{k}");
        let mask = match infos.get_item(&mask_key)? {
            Some(m) => m,
            None => {
                let m = np.call_method1("zeros", (n, "bool"))?;
                infos.set_item(&mask_key, &m)?;
                m
            }
        };
        mask.set_item(i, true)?;
    }
    Ok(())
}

/// Copy `src` into a preallocated 1-D array.
pub fn fill<T: numpy::Element + Copy>(dst: &Bound<'_, PyArray1<T>>, src: &[T]) -> PyResult<()> {
    let mut w = dst.readwrite();
    w.as_slice_mut()
        .map_err(|e| crate::PraxisError::new_err(e.to_string()))?
        .copy_from_slice(src);
    Ok(())
}
