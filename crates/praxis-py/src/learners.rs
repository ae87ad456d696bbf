//! Datasets and trained models from Python: `generate_dataset` writes the HDF5 file the CLI
//! writes; IK controllers and PPO policies load from their run folders and run on NumPy.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use praxis_data::{EnergyConfig, GeneratorBuilder};
use praxis_learn::ik::IkController;
use praxis_learn::ppo::ActorCritic;
use praxis_nn::Workspace;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{PraxisError, guard, model_err, value_err};

fn data_err(e: praxis_data::DataError) -> PyErr {
    match e {
        praxis_data::DataError::Config { .. } | praxis_data::DataError::Lookup(_) => {
            value_err(e.to_string())
        }
        other => PraxisError::new_err(other.to_string()),
    }
}

/// Generate an IK dataset into `path` (HDF5: `cartesian`, `joints`, optionally `energy`),
/// exactly as `praxis dataset generate` with the same arguments. Refuses to overwrite an
/// existing file unless `overwrite=True`. Returns the report as a dict.
#[pyfunction]
#[pyo3(signature = (path, samples=1_000_000, dof=None, robot="panda", seed=0, workers=None, chunk=None, energy=false, overwrite=false))]
#[allow(clippy::too_many_arguments)]
pub fn generate_dataset<'py>(
    py: Python<'py>,
    path: PathBuf,
    samples: u64,
    dof: Option<Vec<String>>,
    robot: &str,
    seed: u64,
    workers: Option<usize>,
    chunk: Option<usize>,
    energy: bool,
    overwrite: bool,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        if path.exists() && !overwrite {
            return Err(pyo3::exceptions::PyFileExistsError::new_err(format!(
                "{} exists; pass overwrite=True to replace it",
                path.display()
            )));
        }
        let model = crate::robot::robot_loader()
            .load(robot)
            .map_err(model_err)?;
        let dof = dof.unwrap_or_else(|| vec!["SHOULDER".into(), "ELBOW".into()]);
        let mut b = GeneratorBuilder::new(&model)
            .dof(&dof)
            .samples(samples)
            .seed(seed)
            .energy(energy.then(EnergyConfig::default));
        if let Some(w) = workers {
            b = b.workers(w);
        }
        if let Some(c) = chunk {
            b = b.chunk(c);
        }
        let generator = b.build().map_err(data_err)?;
        let report = py
            .detach(|| generator.run(&path, |_| {}))
            .map_err(data_err)?;
        let d = PyDict::new(py);
        d.set_item("drawn", report.drawn)?;
        d.set_item("kept", report.kept)?;
        d.set_item("pruned_floor", report.pruned_floor)?;
        d.set_item("pruned_self_collision", report.pruned_self_collision)?;
        d.set_item("unsettled", report.unsettled)?;
        d.set_item("seconds", report.seconds)?;
        d.set_item("path", path)?;
        Ok(d)
    })
}

/// A trained IK controller (`praxis ik train` or `praxis blackbox train`):
/// `praxis.load_ik_controller(run_dir)`.
#[pyclass(name = "IkController", module = "praxis._praxis", frozen)]
pub struct PyIkController {
    controller: IkController,
}

#[pymethods]
impl PyIkController {
    /// Load from a run folder or its `model/` folder.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        guard(|| {
            let controller = IkController::load_run(&path, &crate::robot::robot_loader()).map_err(
                |e| match e {
                    praxis_learn::ik::IkLearnError::Model(m) => model_err(*m),
                    other => PraxisError::new_err(other.to_string()),
                },
            )?;
            Ok(PyIkController { controller })
        })
    }

    /// The joints the controller drives.
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.controller.dof_names().to_vec()
    }

    /// The robot's name.
    #[getter]
    fn robot(&self) -> String {
        self.controller.model().name().to_owned()
    }

    /// Full joint vectors (`n × dof` of the robot) for `n × 3` targets.
    fn solve<'py>(
        &self,
        py: Python<'py>,
        targets: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let t = crate::convert::targets(&targets)?;
            let d = self.controller.model().dof();
            let q: Vec<f64> = py
                .detach(|| self.controller.solve_batch(&t))
                .into_iter()
                .flatten()
                .collect();
            PyArray1::from_vec(py, q).reshape([t.len(), d])
        })
    }
}

/// A trained PPO policy (`praxis rl train`): `praxis.load_policy(run_dir)`.
#[pyclass(name = "Policy", module = "praxis._praxis", frozen)]
pub struct PyPolicy {
    ac: ActorCritic,
    env: String,
    env_config: Vec<(String, String)>,
    act_low: Vec<f64>,
    act_high: Vec<f64>,
}

#[pymethods]
impl PyPolicy {
    /// Load from a run folder (its `policy/`) or a policy folder inside a run
    /// (`policy/`, `checkpoint/`).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        guard(|| {
            let (config, ac) =
                ActorCritic::load_run(&path).map_err(|e| PraxisError::new_err(e.to_string()))?;
            let env = praxis_env::make(&config.env, &config.env_config).map_err(crate::env_err)?;
            if env.observation_space().dim() != ac.obs_dim()
                || env.action_space().dim() != ac.act_dim()
            {
                return Err(PraxisError::new_err(format!(
                    "{}: the policy maps {} observations to {} actions; {} has {} and {}",
                    path.display(),
                    ac.obs_dim(),
                    ac.act_dim(),
                    config.env,
                    env.observation_space().dim(),
                    env.action_space().dim()
                )));
            }
            Ok(PyPolicy {
                act_low: env.action_space().low().to_vec(),
                act_high: env.action_space().high().to_vec(),
                ac,
                env: config.env,
                env_config: config.env_config,
            })
        })
    }

    /// The env id the policy was trained on.
    #[getter]
    fn env_id(&self) -> &str {
        &self.env
    }

    /// The env's config pairs from the run's `config.txt`.
    #[getter]
    fn env_config(&self) -> Vec<(String, String)> {
        self.env_config.clone()
    }

    /// Observation length.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.ac.obs_dim()
    }

    /// Action length.
    #[getter]
    fn act_dim(&self) -> usize {
        self.ac.act_dim()
    }

    /// Deterministic actions (the Gaussian's means, clipped to the env's action space, as
    /// `praxis rl eval`) for `n × obs_dim` observations.
    fn act<'py>(
        &self,
        py: Python<'py>,
        obs: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let shape = obs.shape();
            if shape[1] != self.ac.obs_dim() {
                return Err(value_err(format!(
                    "observations have {} columns, the policy takes {}",
                    shape[1],
                    self.ac.obs_dim()
                )));
            }
            let o = obs.as_slice().map_err(|e| value_err(e.to_string()))?;
            let x = self.ac.encode(o);
            let mut means = self.ac.means(&x, &mut Workspace::default());
            let d = self.ac.act_dim();
            for row in means.chunks_mut(d.max(1)) {
                for (k, v) in row.iter_mut().enumerate() {
                    *v = v.clamp(self.act_low[k], self.act_high[k]);
                }
            }
            PyArray1::from_vec(py, means).reshape([shape[0], d])
        })
    }
}
