//! # praxis-py
//!
//! The native module `praxis._praxis` behind the `praxis` Python package (`python/`):
//! thin PyO3 classes over the praxis libraries. The Python package wraps them in the
//! ecosystem's types (Gymnasium envs and vector envs, an SB3 `VecEnv`); everything here
//! takes and returns NumPy arrays of `float64`.
//!
//! * [`env::PyEnv`] and [`vector_env::PyVectorEnv`]: any registered env, one or many
//!   (stepped on rayon with the GIL released, results written into preallocated arrays).
//! * [`robot::PyRobot`]: joint tables, batched FK, Jacobians, IK and collision checks.
//! * [`learners`]: dataset generation, trained IK controllers and PPO policies.
//! * [`training`]: every learner's training loop with a progress callback and resume
//!   (Ray Tune's trainables).
//! * [`expert`]: the panda-gym tasks' scripted experts (`praxis.experts`).
//! * [`es`]: the distributed evolution strategy's workers and replicas (`praxis.ray.es`).
//!
//! Errors become Python exceptions: bad input `ValueError` (URDF faults `UrdfError`, a
//! subclass naming file and line), everything else `PraxisError`; a Rust panic is caught
//! at the boundary and raised as `PraxisError`, never unwinding into Python.

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

mod call_log;
mod convert;
pub mod env;
pub mod es;
pub mod expert;
mod goal;
pub mod learners;
pub mod robot;
pub mod training;
pub mod vector_env;
mod view;

create_exception!(
    _praxis,
    PraxisError,
    PyException,
    "An error of praxis that is not a bad argument (I/O, a failed simulation, an internal error)."
);
create_exception!(
    _praxis,
    UrdfError,
    PyValueError,
    "A URDF file that cannot be loaded; the message names the file, the line and the element."
);

/// Run `f`, turning a Rust panic into a `PraxisError` instead of letting it unwind into
/// Python.
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(PraxisError::new_err(format!(
                "internal error in praxis (please report it): {what}"
            )))
        }
    }
}

/// An environment error as a Python exception: bad input is `ValueError`.
pub(crate) fn env_err(e: praxis_env::EnvError) -> PyErr {
    use praxis_env::EnvError as E;
    match e {
        E::UnknownEnv { .. }
        | E::UnknownConfigKey { .. }
        | E::BadConfigValue { .. }
        | E::ActionShape { .. }
        | E::ActionNotFinite { .. }
        | E::RenderMode { .. }
        | E::GoalShape { .. }
        | E::GoalNotFinite { .. }
        | E::BadResetOption { .. }
        | E::NotGoalConditioned { .. }
        | E::ExpertObservation { .. }
        | E::NoThreads
        | E::Lookup(_) => PyValueError::new_err(e.to_string()),
        E::Model(m) => model_err(*m),
        other => PraxisError::new_err(other.to_string()),
    }
}

/// A model-loading error: `FileNotFoundError` for a missing file, `UrdfError` otherwise.
pub(crate) fn model_err(e: praxis_robot::ModelError) -> PyErr {
    match e {
        praxis_robot::ModelError::Io { .. } | praxis_robot::ModelError::UnknownRobot { .. } => {
            pyo3::exceptions::PyFileNotFoundError::new_err(e.to_string())
        }
        other => UrdfError::new_err(other.to_string()),
    }
}

/// `ValueError` with this message.
pub(crate) fn value_err(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// The native module.
#[pymodule]
fn _praxis(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("PraxisError", m.py().get_type::<PraxisError>())?;
    m.add("UrdfError", m.py().get_type::<UrdfError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<env::PyEnv>()?;
    m.add_class::<vector_env::PyVectorEnv>()?;
    m.add_class::<robot::PyRobot>()?;
    m.add_class::<learners::PyIkController>()?;
    m.add_class::<learners::PyPolicy>()?;
    m.add_function(wrap_pyfunction!(env::registry, m)?)?;
    m.add_function(wrap_pyfunction!(learners::generate_dataset, m)?)?;
    m.add_class::<es::PyEsReplica>()?;
    m.add_class::<expert::PyExpert>()?;
    m.add_function(wrap_pyfunction!(training::train, m)?)?;
    m.add_function(wrap_pyfunction!(es::worker_pairs, m)?)?;
    m.add_function(wrap_pyfunction!(training::evaluate_policy, m)?)?;
    m.add_function(wrap_pyfunction!(training::default_config, m)?)?;
    m.add_function(wrap_pyfunction!(training::error_bar_plot, m)?)?;
    Ok(())
}
