//! The distributed black-box evolution strategy from Python (`praxis.ray.es`): the
//! driver's side ([`PyWorkers`]: any Python object with `start`, `evaluate` and `tell`
//! as the run's workers) and a worker's side ([`PyEsReplica`], [`worker_pairs`]).

use praxis_learn::blackbox::{self, BlackboxConfig, EsGeneration, EsReplica, EsWorkers};
use praxis_learn::ik::IkLearnError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::training::{Callback, learn_err};
use crate::{guard, model_err, value_err};

/// A Python object with `start(config_json, state)`, `evaluate(generation) -> costs` and
/// `tell(generation, costs)` as the workers of a distributed ES run.
pub(crate) struct PyWorkers<'a> {
    pub(crate) obj: Py<PyAny>,
    pub(crate) callback: &'a Callback<'a>,
}

impl PyWorkers<'_> {
    fn call<T>(
        &self,
        what: &str,
        f: impl FnOnce(Python<'_>, &Bound<'_, PyAny>) -> PyResult<T>,
    ) -> Result<T, IkLearnError> {
        Python::attach(|py| f(py, self.obj.bind(py))).map_err(|e| {
            let msg = format!("{what}: {e}");
            self.callback.fail(e);
            IkLearnError::Workers(msg)
        })
    }
}

fn generation_dict<'py>(py: Python<'py>, g: &EsGeneration) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("generation", g.generation)?;
    d.set_item("seeds", g.seeds.clone())?;
    d.set_item("learning_rate", g.learning_rate)?;
    d.set_item("targets_word_pos", g.targets_word_pos)?;
    Ok(d)
}

fn generation_of(d: &Bound<'_, PyDict>) -> PyResult<EsGeneration> {
    let get = |k: &str| {
        d.get_item(k)?
            .ok_or_else(|| value_err(format!("generation: missing key `{k}`")))
    };
    Ok(EsGeneration {
        generation: get("generation")?.extract()?,
        seeds: get("seeds")?.extract()?,
        learning_rate: get("learning_rate")?.extract()?,
        targets_word_pos: get("targets_word_pos")?.extract()?,
    })
}

impl EsWorkers for PyWorkers<'_> {
    fn start(
        &mut self,
        config: &BlackboxConfig,
        _model: &praxis_robot::RobotModel,
        state: &[u8],
    ) -> Result<(), IkLearnError> {
        let text =
            serde_json::to_string(config).map_err(|e| IkLearnError::Workers(e.to_string()))?;
        self.call("start", |py, o| {
            o.call_method1("start", (text, PyBytes::new(py, state)))?;
            Ok(())
        })
    }
    fn evaluate(&mut self, g: &EsGeneration) -> Result<Vec<f64>, IkLearnError> {
        self.call("evaluate", |py, o| {
            o.call_method1("evaluate", (generation_dict(py, g)?,))?
                .extract()
        })
    }
    fn tell(&mut self, g: &EsGeneration, costs: &[f64]) -> Result<(), IkLearnError> {
        self.call("tell", |py, o| {
            o.call_method1("tell", (generation_dict(py, g)?, costs.to_vec()))?;
            Ok(())
        })
    }
}

/// A worker's copy of a distributed ES run (`praxis.ray.es`): the objective and the
/// strategy, rebuilt from the run's config (JSON) and the strategy's state.
#[pyclass(name = "EsReplica", module = "praxis._praxis")]
pub struct PyEsReplica {
    inner: EsReplica,
}

#[pymethods]
impl PyEsReplica {
    #[new]
    fn new(config: &str, state: &[u8]) -> PyResult<Self> {
        guard(|| {
            let cfg: BlackboxConfig = serde_json::from_str(config)
                .map_err(|e| value_err(format!("config of blackbox: {e}")))?;
            let model = crate::robot::robot_loader()
                .load(&cfg.robot)
                .map_err(model_err)?;
            Ok(PyEsReplica {
                inner: EsReplica::new(&cfg, &model, state).map_err(learn_err)?,
            })
        })
    }

    /// The costs of pairs `start..end` of the generation (two per pair).
    fn evaluate(
        &mut self,
        py: Python<'_>,
        generation: &Bound<'_, PyDict>,
        start: usize,
        end: usize,
    ) -> PyResult<Vec<f64>> {
        guard(|| {
            let g = generation_of(generation)?;
            let inner = &mut self.inner;
            py.detach(|| inner.evaluate(&g, start..end))
                .map_err(learn_err)
        })
    }

    /// Apply the whole generation's costs.
    fn tell(&mut self, generation: &Bound<'_, PyDict>, costs: Vec<f64>) -> PyResult<()> {
        guard(|| {
            let g = generation_of(generation)?;
            self.inner.tell(&g, &costs).map_err(learn_err)
        })
    }

    /// The copy's search centre.
    fn center(&self) -> Vec<f64> {
        self.inner.center().to_vec()
    }
}

/// The pairs `(start, end)` of worker `k` of `workers` for a generation of `pairs`.
#[pyfunction]
pub fn worker_pairs(pairs: usize, workers: usize, k: usize) -> (usize, usize) {
    let r = blackbox::worker_pairs(pairs, workers, k);
    (r.start, r.end)
}
