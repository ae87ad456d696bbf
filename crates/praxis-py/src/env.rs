//! One environment of the registry, stepped from Python.

use std::sync::Mutex;

use numpy::{PyArray1, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use praxis_env::{Env, RenderMode, ResetOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::call_log::CallLog;
use crate::convert::info_dict;
use crate::goal::{GoalLayout, GoalQuery, compute, layout};
use crate::{env_err, guard, value_err};

/// An entry of the registry as Python sees it: id, description, time limit, render modes
/// and render fps.
type RegistryEntry = (String, String, Option<usize>, Vec<String>, f64);

/// The registry as `(id, description, max_episode_steps, render_modes, render_fps)`
/// tuples: what `import praxis` registers with Gymnasium, without building an env.
#[pyfunction]
pub fn registry() -> Vec<RegistryEntry> {
    praxis_env::REGISTRY
        .iter()
        .map(|s| {
            (
                s.id.to_owned(),
                s.description.to_owned(),
                s.max_episode_steps,
                s.render_modes
                    .iter()
                    .map(|m| m.as_str().to_owned())
                    .collect(),
                s.render_fps,
            )
        })
        .collect()
}

/// Build env `id` from its settings: without a time limit (Gymnasium applies its own
/// `TimeLimit`), or in Rust's when the settings give `max_episode_steps` (the native vector
/// envs, which step in Rust).
pub(crate) fn make_env(
    id: &str,
    settings: &praxis_env::Settings,
) -> Result<Box<dyn Env>, praxis_env::EnvError> {
    if settings.iter().any(|(k, _)| k == "max_episode_steps") {
        praxis_env::make_with(id, settings)
    } else {
        praxis_env::make_unwrapped(id, settings)
    }
}

/// Reset options from a Gymnasium `options` dict (`target`, `object`, `object2`,
/// `goal_quaternion`, `initial_joints`, `initial_velocities`); an unknown key is a `ValueError` naming it.
pub(crate) fn reset_options(options: Option<&Bound<'_, PyDict>>) -> PyResult<ResetOptions> {
    let mut o = ResetOptions::default();
    let Some(d) = options else {
        return Ok(o);
    };
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let numbers = |what: &str| -> PyResult<Vec<f64>> {
            let x: Vec<f64> = v
                .extract()
                .map_err(|_| value_err(format!("options['{what}']: expected a list of numbers")))?;
            if x.iter().any(|e| !e.is_finite()) {
                return Err(value_err(format!(
                    "options['{what}']: values must be finite"
                )));
            }
            Ok(x)
        };
        let point = |what: &str| -> PyResult<Option<[f64; 3]>> {
            let t = numbers(what)?;
            let p = t.try_into().map_err(|_| {
                value_err(format!("options['{what}']: expected 3 numbers (x, y, z)"))
            })?;
            Ok(Some(p))
        };
        match key.as_str() {
            "target" => o.target = point("target")?,
            "object" => o.object = point("object")?,
            "object2" => o.object2 = point("object2")?,
            "initial_joints" => o.initial_joints = Some(numbers("initial_joints")?),
            "initial_velocities" => o.initial_velocities = Some(numbers("initial_velocities")?),
            "goal_quaternion" => {
                let t = numbers("goal_quaternion")?;
                o.goal_quaternion = Some(t.try_into().map_err(|_| {
                    value_err("options['goal_quaternion']: expected 4 numbers (x, y, z, w)")
                })?);
            }
            other => {
                return Err(value_err(format!(
                    "unknown reset option '{other}' (known: target, object, object2, goal_quaternion, initial_joints, initial_velocities)"
                )));
            }
        }
    }
    Ok(o)
}

/// A praxis environment (`praxis._praxis.Env(id, config)`); `praxis.PraxisEnv` is the
/// Gymnasium class around it.
///
/// It pickles and deep-copies as its id, config and the calls since its last seeded reset
/// (see `call_log`): the copy replays them and continues exactly where the original is.
#[pyclass(name = "Env", module = "praxis._praxis")]
pub struct PyEnv {
    env: Mutex<Option<Live>>,
    id: String,
    /// The config as given, for pickling.
    config: Py<PyAny>,
    obs_low: Vec<f64>,
    obs_high: Vec<f64>,
    act_low: Vec<f64>,
    act_high: Vec<f64>,
    render_modes: Vec<String>,
    render_fps: f64,
    goal_layout: GoalLayout,
}

/// An open env and the calls that made its state.
struct Live {
    env: Box<dyn Env>,
    log: CallLog,
}

impl PyEnv {
    fn with_live<T>(&self, f: impl FnOnce(&mut Live) -> PyResult<T>) -> PyResult<T> {
        let mut g = self
            .env
            .lock()
            .map_err(|_| crate::PraxisError::new_err("the environment is poisoned"))?;
        match g.as_mut() {
            Some(live) => f(live),
            None => Err(crate::PraxisError::new_err(format!(
                "{}: the environment is closed",
                self.id
            ))),
        }
    }

    fn with_env<T>(&self, f: impl FnOnce(&mut dyn Env) -> PyResult<T>) -> PyResult<T> {
        self.with_live(|live| f(live.env.as_mut()))
    }

    fn do_reset(
        &self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> PyResult<(Vec<f64>, praxis_env::Info)> {
        self.with_live(|live| {
            let r = live.env.reset(seed, options).map_err(env_err)?;
            live.log.reset(&[seed], options);
            Ok(r)
        })
    }

    fn do_step(&self, action: &[f64]) -> PyResult<praxis_env::Step> {
        self.with_live(|live| {
            let s = live.env.step(action).map_err(env_err)?;
            live.log.step(action);
            Ok(s)
        })
    }
}

#[pymethods]
impl PyEnv {
    /// Create env `id` from its settings: a dict, or `(key, value)` pairs, of typed values.
    #[new]
    fn new(id: &str, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        guard(|| {
            let given = config.clone().unbind();
            let settings = crate::convert::settings(config)?;
            let env = make_env(id, &settings).map_err(env_err)?;
            let meta = env.metadata();
            Ok(PyEnv {
                id: id.to_owned(),
                obs_low: env.observation_space().low().to_vec(),
                obs_high: env.observation_space().high().to_vec(),
                act_low: env.action_space().low().to_vec(),
                act_high: env.action_space().high().to_vec(),
                render_modes: meta
                    .render_modes
                    .iter()
                    .filter(|m| **m != RenderMode::None)
                    .map(|m| m.as_str().to_owned())
                    .collect(),
                render_fps: meta.render_fps,
                goal_layout: layout(env.as_ref()),
                env: Mutex::new(Some(Live {
                    env,
                    log: CallLog::default(),
                })),
                config: given,
            })
        })
    }

    /// The registered id.
    #[getter]
    fn id(&self) -> &str {
        &self.id
    }

    /// `(low, high)` of the observation space.
    #[getter]
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        (
            PyArray1::from_slice(py, &self.obs_low),
            PyArray1::from_slice(py, &self.obs_high),
        )
    }

    /// `(low, high)` of the action space.
    #[getter]
    fn action_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        (
            PyArray1::from_slice(py, &self.act_low),
            PyArray1::from_slice(py, &self.act_high),
        )
    }

    /// `[(key, start, end)]` of `observation`, `achieved_goal` and `desired_goal` in the
    /// flat observation for a goal-conditioned env; `None` otherwise.
    #[getter]
    fn goal_layout(&self) -> GoalLayout {
        self.goal_layout.clone()
    }

    /// The reward of each goal pair (rows of `achieved` and `desired`, `float64`).
    fn compute_reward<'py>(
        &self,
        py: Python<'py>,
        achieved: PyReadonlyArray2<'py, f64>,
        desired: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| self.with_env(|e| compute(py, e, &achieved, &desired, GoalQuery::Reward)))
    }

    /// Whether each goal pair ends the episode.
    fn compute_terminated<'py>(
        &self,
        py: Python<'py>,
        achieved: PyReadonlyArray2<'py, f64>,
        desired: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| self.with_env(|e| compute(py, e, &achieved, &desired, GoalQuery::Terminated)))
    }

    /// Whether each goal pair cuts the episode short (the time limit is Gymnasium's).
    fn compute_truncated<'py>(
        &self,
        py: Python<'py>,
        achieved: PyReadonlyArray2<'py, f64>,
        desired: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| self.with_env(|e| compute(py, e, &achieved, &desired, GoalQuery::Truncated)))
    }

    /// Render modes other than none (`["rgb_array"]` or `[]`).
    #[getter]
    fn render_modes(&self) -> Vec<String> {
        self.render_modes.clone()
    }

    /// Frames per second of rendered episodes.
    #[getter]
    fn render_fps(&self) -> f64 {
        self.render_fps
    }

    /// Start an episode: `seed` re-seeds the env, `None` continues its stream. Returns
    /// `(obs, info)`.
    #[pyo3(signature = (seed=None, options=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            let options = reset_options(options)?;
            let (obs, info) = py.detach(|| self.do_reset(seed, &options))?;
            PyTuple::new(
                py,
                [
                    PyArray1::from_vec(py, obs).into_any(),
                    info_dict(py, &info)?.into_any(),
                ],
            )
        })
    }

    /// Apply an action (`float64`, the action space's length). Returns
    /// `(obs, reward, terminated, truncated, info)`.
    fn step<'py>(
        &self,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            let a = action
                .as_slice()
                .map_err(|e| value_err(e.to_string()))?
                .to_vec();
            let s = py.detach(|| self.do_step(&a))?;
            PyTuple::new(
                py,
                [
                    PyArray1::from_vec(py, s.obs).into_any(),
                    s.reward.into_pyobject(py)?.into_any(),
                    pyo3::types::PyBool::new(py, s.terminated)
                        .to_owned()
                        .into_any(),
                    pyo3::types::PyBool::new(py, s.truncated)
                        .to_owned()
                        .into_any(),
                    info_dict(py, &s.info)?.into_any(),
                ],
            )
        })
    }

    /// The current frame as an `H × W × 3` `uint8` array, or `None` without a render mode.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray3<u8>>>> {
        guard(|| {
            let img = py.detach(|| self.with_env(|e| e.render().map_err(env_err)))?;
            match img {
                None => Ok(None),
                Some(img) => {
                    let flat = PyArray1::from_vec(py, img.data);
                    Ok(Some(flat.reshape([img.height, img.width, 3])?))
                }
            }
        })
    }

    /// What the env shows now (`praxis.wrappers.RerunRecorder` logs it), as a dict (see
    /// `view_dict`); with `meshes`, every shape's triangle mesh too. `None` for an env
    /// with nothing to show.
    #[pyo3(signature = (meshes=false))]
    fn view<'py>(&self, py: Python<'py>, meshes: bool) -> PyResult<Option<Bound<'py, PyDict>>> {
        guard(|| {
            self.with_env(|e| match e.view().map_err(env_err)? {
                None => Ok(None),
                Some(v) => crate::view::view_dict(py, &v, meshes).map(Some),
            })
        })
    }

    /// Free the environment; later calls raise. Closing twice is allowed.
    fn close(&self) -> PyResult<()> {
        let mut g = self
            .env
            .lock()
            .map_err(|_| crate::PraxisError::new_err("the environment is poisoned"))?;
        if let Some(mut live) = g.take() {
            live.env.close();
        }
        Ok(())
    }

    /// Keep at most `limit` action numbers in the replay log (for tests of the limit).
    fn _limit_log(&self, limit: usize) -> PyResult<()> {
        self.with_live(|live| {
            live.log.set_limit(limit);
            Ok(())
        })
    }

    /// Pickling: `(Env, (id, config), state)`, the state the calls since the last seeded
    /// reset (`__setstate__` replays them).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let g = this
            .env
            .lock()
            .map_err(|_| crate::PraxisError::new_err("the environment is poisoned"))?;
        let what = format!("{} (praxis env)", this.id);
        let state = match g.as_ref() {
            Some(live) => live.log.to_py(py, &what, false)?,
            None => CallLog::default().to_py(py, &what, true)?,
        };
        let args = PyTuple::new(
            py,
            [
                this.id.clone().into_pyobject(py)?.into_any(),
                this.config.bind(py).clone(),
            ],
        )?;
        PyTuple::new(
            py,
            [slf.get_type().into_any(), args.into_any(), state.into_any()],
        )
    }

    /// Replay a pickled state (what `__reduce__` wrote) on this freshly built env.
    fn __setstate__(&self, py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<()> {
        guard(|| {
            let closed = CallLog::replay(
                state,
                |seeds, options| match seeds {
                    [seed] => py.detach(|| self.do_reset(*seed, options)).map(|_| ()),
                    _ => Err(value_err(format!(
                        "not a pickled praxis env state: a reset with {} seeds for one env",
                        seeds.len()
                    ))),
                },
                |a| py.detach(|| self.do_step(a)).map(|_| ()),
            )?;
            if closed {
                self.close()?;
            }
            Ok(())
        })
    }

    /// `<praxis._praxis.Env ID>`.
    fn __repr__(&self) -> String {
        format!("<praxis._praxis.Env {}>", self.id)
    }
}
