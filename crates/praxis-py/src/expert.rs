//! The scripted experts of the panda-gym tasks from Python (`praxis.experts`): the Rust
//! [`praxis_env::tasks::panda_gym::Expert`] on a flat `float64` observation.

use numpy::{PyArray1, PyReadonlyArray1};
use praxis_env::tasks::panda_gym::Expert;
use pyo3::prelude::*;

use crate::{env_err, guard};

/// A scripted expert of one panda-gym task id (`praxis._praxis.Expert(id)`).
#[pyclass(name = "Expert", module = "praxis._praxis")]
pub struct PyExpert {
    expert: Expert,
}

#[pymethods]
impl PyExpert {
    /// The expert of task id `id` (`PandaPickAndPlace-v3`, …; the ``praxis/`` prefix and
    /// panda-gym's own ids alike). An unknown id is a `ValueError` naming it.
    #[new]
    fn new(id: &str) -> PyResult<Self> {
        guard(|| {
            let id = id.strip_prefix("praxis/").unwrap_or(id);
            Ok(PyExpert {
                expert: Expert::new(id).map_err(env_err)?,
            })
        })
    }

    /// Values of the flat observation it reads (`observation`, `achieved_goal`,
    /// `desired_goal` end to end).
    #[getter]
    fn observation_dim(&self) -> usize {
        self.expert.observation_dim()
    }

    /// Forget the episode.
    fn reset(&mut self) {
        self.expert.reset();
    }

    /// The action (`float64`) for a flat observation; a wrong length or a non-finite value
    /// is a `ValueError`.
    fn act<'py>(
        &mut self,
        py: Python<'py>,
        obs: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let a = self.expert.act(obs.as_slice()?).map_err(env_err)?;
            Ok(PyArray1::from_vec(py, a))
        })
    }
}
