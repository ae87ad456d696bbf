//! `Info` maps as Python dicts: one env's, and many envs' merged as Gymnasium's vector envs
//! merge them (an array per key with a `_key` mask).

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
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

/// One key's values over the envs of a vector env.
enum Column {
    Numbers(Vec<f64>),
    Flags(Vec<bool>),
    Vectors(Vec<Option<Vec<f64>>>),
    Objects(Vec<Option<InfoValue>>),
}

/// Many envs' infos merged as Gymnasium's `VectorEnv._add_info` merges them: per key an
/// array over the `n` envs (numbers `float64`, flags `bool`, vectors `(n, len)` — an
/// object array when lengths differ — texts and mixed types object arrays) and a `_key`
/// mask of the envs that have it. `infos` holds `(env index, info)` pairs. Each column is
/// built in Rust and becomes one array.
pub fn merge_infos<'py, 'a>(
    py: Python<'py>,
    infos: impl IntoIterator<Item = (usize, &'a Info)>,
    n: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let mut columns: std::collections::BTreeMap<&'a str, (Column, Vec<bool>)> =
        std::collections::BTreeMap::new();
    for (i, info) in infos {
        for (k, v) in &info.0 {
            let (col, mask) = columns.entry(k.as_str()).or_insert_with(|| {
                let col = match v {
                    InfoValue::Number(_) => Column::Numbers(vec![0.0; n]),
                    InfoValue::Flag(_) => Column::Flags(vec![false; n]),
                    InfoValue::Vector(_) => Column::Vectors(vec![None; n]),
                    InfoValue::Text(_) => Column::Objects(vec![None; n]),
                };
                (col, vec![false; n])
            });
            mask[i] = true;
            match (col, v) {
                (Column::Numbers(c), InfoValue::Number(x)) => c[i] = *x,
                (Column::Flags(c), InfoValue::Flag(b)) => c[i] = *b,
                (Column::Vectors(c), InfoValue::Vector(x)) => c[i] = Some(x.clone()),
                (Column::Objects(c), v) => c[i] = Some(v.clone()),
                (col, v) => {
                    // The same key with different types in different envs: objects.
                    let mut objects: Vec<Option<InfoValue>> = match col {
                        Column::Numbers(c) => {
                            c.iter().map(|x| Some(InfoValue::Number(*x))).collect()
                        }
                        Column::Flags(c) => c.iter().map(|b| Some(InfoValue::Flag(*b))).collect(),
                        Column::Vectors(c) => {
                            c.iter().map(|x| x.clone().map(InfoValue::Vector)).collect()
                        }
                        Column::Objects(c) => c.clone(),
                    };
                    for (o, m) in objects.iter_mut().zip(mask.iter()) {
                        if !m {
                            *o = None;
                        }
                    }
                    objects[i] = Some(v.clone());
                    *col = Column::Objects(objects);
                }
            }
        }
    }
    let d = PyDict::new(py);
    let objects = |values: Vec<Option<InfoValue>>| -> PyResult<Bound<'py, PyAny>> {
        let a = py
            .import("numpy")?
            .call_method1("full", (n, py.None(), "object"))?;
        for (i, v) in values.iter().enumerate() {
            if let Some(v) = v {
                a.set_item(i, value(py, v)?)?;
            }
        }
        Ok(a)
    };
    for (k, (col, mask)) in columns {
        let array = match col {
            Column::Numbers(c) => PyArray1::from_vec(py, c).into_any(),
            Column::Flags(c) => PyArray1::from_vec(py, c).into_any(),
            Column::Vectors(c) => {
                let len = c.iter().flatten().map(Vec::len).next().unwrap_or(0);
                if c.iter().flatten().all(|x| x.len() == len) {
                    let mut flat = vec![0.0; n * len];
                    for (i, x) in c.iter().enumerate() {
                        if let Some(x) = x {
                            flat[i * len..(i + 1) * len].copy_from_slice(x);
                        }
                    }
                    PyArray1::from_vec(py, flat).reshape([n, len])?.into_any()
                } else {
                    objects(c.into_iter().map(|x| x.map(InfoValue::Vector)).collect())?
                }
            }
            Column::Objects(c) => objects(c)?,
        };
        d.set_item(k, array)?;
        d.set_item(format!("_{k}"), PyArray1::from_vec(py, mask))?;
    }
    Ok(d)
}

/// Copy `src` into a preallocated 1-D array.
pub fn fill<T: numpy::Element + Copy>(dst: &Bound<'_, PyArray1<T>>, src: &[T]) -> PyResult<()> {
    let mut w = dst.readwrite();
    w.as_slice_mut()
        .map_err(|e| crate::PraxisError::new_err(e.to_string()))?
        .copy_from_slice(src);
    Ok(())
}

/// `n × 3` targets as points, checked for shape and finiteness.
pub fn targets(targets: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 3]>> {
    if targets.shape()[1] != 3 {
        return Err(crate::value_err(format!(
            "targets have {} columns, expected 3 (x, y, z)",
            targets.shape()[1]
        )));
    }
    let s = targets
        .as_slice()
        .map_err(|e| crate::value_err(e.to_string()))?;
    if s.iter().any(|v| !v.is_finite()) {
        return Err(crate::value_err("targets must be finite"));
    }
    Ok(s.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// An env's settings from Python: a dict (keyword arguments) or a list of `(key, value)`
/// pairs, each value a bool, an integer, a float, a string, or a list, tuple or NumPy
/// array of them — handed to Rust typed (no text round trip).
pub fn settings(config: &Bound<'_, PyAny>) -> PyResult<praxis_env::Settings> {
    let items: Vec<(String, Bound<'_, PyAny>)> = match config.cast::<PyDict>() {
        Ok(d) => d
            .iter()
            .map(|(k, v)| Ok((k.str()?.to_string(), v)))
            .collect::<PyResult<_>>()?,
        Err(_) => config
            .try_iter()?
            .map(|item| item?.extract::<(String, Bound<'_, PyAny>)>())
            .collect::<PyResult<_>>()?,
    };
    items
        .into_iter()
        .map(|(k, v)| {
            let value = setting(&v).ok_or_else(|| {
                crate::value_err(format!(
                    "config {k}={}: expected a number, a boolean, a string or a list of them, got {}",
                    v.repr().map(|r| r.to_string()).unwrap_or_default(),
                    v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
                ))
            })?;
            Ok((k, value))
        })
        .collect()
}

/// One setting's value, if it is of a kind a config takes.
fn setting(v: &Bound<'_, PyAny>) -> Option<praxis_env::ConfigValue> {
    use praxis_env::ConfigValue as C;
    let type_name = v.get_type().name().ok()?.to_string();
    if v.is_instance_of::<pyo3::types::PyBool>() || type_name == "bool_" {
        return v.is_truthy().ok().map(C::Bool);
    }
    if v.is_instance_of::<pyo3::types::PyString>() {
        return v.extract::<String>().ok().map(C::Text);
    }
    if v.is_instance_of::<pyo3::types::PyList>()
        || v.is_instance_of::<pyo3::types::PyTuple>()
        || type_name == "ndarray"
    {
        let items: Option<Vec<C>> = v
            .try_iter()
            .ok()?
            .map(|x| x.ok().and_then(|x| setting(&x)))
            .collect();
        return items.map(C::List);
    }
    // Integers (Python's and NumPy's) by `__index__`, then real numbers by `__float__`.
    if let Ok(i) = v.extract::<i64>() {
        return Some(C::Int(i));
    }
    v.extract::<f64>().ok().map(C::Float)
}
