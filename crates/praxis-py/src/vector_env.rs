//! Many environments stepped together in Rust (rayon, the GIL released), their results
//! written into preallocated NumPy arrays.

use std::sync::Mutex;

use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods,
};
use praxis_env::{AutoresetMode, Schedule, VectorEnv, VectorStep};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::call_log::CallLog;
use crate::convert::{fill, merge_infos};
use crate::env::make_env;
use crate::goal::{GoalLayout, GoalQuery, compute, layout};
use crate::{env_err, guard, value_err};

struct Inner {
    envs: VectorEnv,
    step: VectorStep,
    /// The calls since the last reset that seeded every env (for pickling).
    log: CallLog,
    /// Closed: `step` and `reset` raise, as the single env's do.
    closed: bool,
}

impl Inner {
    /// Reset every env (`seeds[i]` for env `i`) and log it; `(obs, infos)`.
    fn reset(&mut self, seeds: &[Option<u64>]) -> PyResult<(Vec<f64>, Vec<praxis_env::Info>)> {
        let r = self.envs.reset_each(seeds).map_err(env_err)?;
        self.log.reset(seeds, &praxis_env::ResetOptions::default());
        Ok(r)
    }

    /// Step every env into `self.step` and log it.
    fn step(&mut self, actions: &[f64]) -> PyResult<()> {
        self.envs
            .step_into(actions, &mut self.step)
            .map_err(env_err)?;
        self.log.step(actions);
        Ok(())
    }
}

/// `num_envs` copies of one registered env (`praxis._praxis.VectorEnv(id, config,
/// num_envs, same_step)`); `praxis.PraxisVectorEnv` is the Gymnasium class around it.
///
/// `step` and `reset` return the same observation, reward and flag arrays every call,
/// overwritten in place (copy them to keep them); the info dict is new each call. It
/// pickles and deep-copies as the single env does (id, config, the calls since the last
/// fully seeded reset, replayed by the copy).
#[pyclass(name = "VectorEnv", module = "praxis._praxis")]
pub struct PyVectorEnv {
    inner: Mutex<Inner>,
    id: String,
    /// The config as given, for pickling.
    config: Py<PyAny>,
    num_envs: usize,
    /// `(low, high)` of one env's observation space.
    obs_bounds: (Vec<f64>, Vec<f64>),
    /// `(low, high)` of one env's action space.
    act_bounds: (Vec<f64>, Vec<f64>),
    render_fps: f64,
    same_step: bool,
    goal_layout: GoalLayout,
    obs: Py<PyArray2<f64>>,
    rewards: Py<PyArray1<f64>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
}

impl PyVectorEnv {
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, Inner>> {
        self.inner
            .lock()
            .map_err(|_| crate::PraxisError::new_err("the vector environment is poisoned"))
    }

    /// [`lock`](Self::lock), an error once closed.
    fn lock_open(&self) -> PyResult<std::sync::MutexGuard<'_, Inner>> {
        let g = self.lock()?;
        if g.closed {
            return Err(crate::PraxisError::new_err(
                "the vector environment is closed",
            ));
        }
        Ok(g)
    }

    /// `(obs, rewards, terminated, truncated, infos)` over the preallocated arrays.
    fn step_result<'py>(
        &self,
        py: Python<'py>,
        infos: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            [
                self.obs.bind(py).clone().into_any(),
                self.rewards.bind(py).clone().into_any(),
                self.terminated.bind(py).clone().into_any(),
                self.truncated.bind(py).clone().into_any(),
                infos,
            ],
        )
    }

    fn write_obs(&self, py: Python<'_>, obs: &[f64]) -> PyResult<()> {
        let a = self.obs.bind(py);
        let mut w = a.readwrite();
        w.as_slice_mut()
            .map_err(|e| crate::PraxisError::new_err(e.to_string()))?
            .copy_from_slice(obs);
        Ok(())
    }
}

#[pymethods]
impl PyVectorEnv {
    /// `num_envs` envs `id` built from `(key, value)` pairs; `same_step` chooses same-step
    /// autoreset (default next-step). `max_episode_steps` among the pairs sets the time
    /// limit (Rust's `TimeLimit`, applied to each env). `threads`: step on a pool of that
    /// many worker threads of its own (`None`: rayon's global pool). `schedule`:
    /// `"adaptive"` (the default: each step on the worker threads or on the calling thread,
    /// whichever is faster under the machine's load), `"parallel"` or `"serial"`.
    #[new]
    #[pyo3(signature = (id, config, num_envs, same_step=false, threads=None, schedule="adaptive"))]
    fn new(
        py: Python<'_>,
        id: &str,
        config: &Bound<'_, PyAny>,
        num_envs: usize,
        same_step: bool,
        threads: Option<usize>,
        schedule: &str,
    ) -> PyResult<Self> {
        guard(|| {
            if num_envs == 0 {
                return Err(value_err("num_envs must be at least 1"));
            }
            let schedule = Schedule::parse(schedule).ok_or_else(|| {
                let names: Vec<_> = Schedule::ALL
                    .iter()
                    .map(|s| format!("'{}'", s.name()))
                    .collect();
                value_err(format!(
                    "schedule must be one of {}, got {schedule:?}",
                    names.join(", ")
                ))
            })?;
            let given = config.clone().unbind();
            let settings = crate::convert::settings(config)?;
            let envs = VectorEnv::new(num_envs, |_| make_env(id, &settings))
                .map_err(env_err)?
                .with_autoreset(if same_step {
                    AutoresetMode::SameStep
                } else {
                    AutoresetMode::NextStep
                })
                .with_schedule(schedule);
            let envs = match threads {
                Some(t) => envs.with_threads(t).map_err(env_err)?,
                None => envs,
            };
            let bounds = |b: &praxis_env::BoxSpace| (b.low().to_vec(), b.high().to_vec());
            let first = &envs.envs()[0];
            let (obs_bounds, act_bounds) = (
                bounds(first.observation_space()),
                bounds(first.action_space()),
            );
            let render_fps = first.metadata().render_fps;
            let goal_layout = layout(first.as_ref());
            let obs_dim = envs.obs_dim();
            Ok(PyVectorEnv {
                inner: Mutex::new(Inner {
                    envs,
                    step: VectorStep::default(),
                    log: CallLog::default(),
                    closed: false,
                }),
                id: id.to_owned(),
                config: given,
                num_envs,
                obs_bounds,
                act_bounds,
                render_fps,
                same_step,
                goal_layout,
                obs: PyArray2::zeros(py, [num_envs, obs_dim], false).unbind(),
                rewards: PyArray1::zeros(py, num_envs, false).unbind(),
                terminated: PyArray1::from_vec(py, vec![false; num_envs]).unbind(),
                truncated: PyArray1::from_vec(py, vec![false; num_envs]).unbind(),
            })
        })
    }

    /// Number of envs.
    #[getter]
    fn num_envs(&self) -> usize {
        self.num_envs
    }

    /// How a step spreads over threads: `"adaptive"`, `"parallel"` or `"serial"`.
    #[getter]
    fn schedule(&self) -> PyResult<&'static str> {
        Ok(self.lock()?.envs.schedule().name())
    }

    /// The worker threads the envs step on (the vector env's own pool's, or rayon's global
    /// pool's).
    #[getter]
    fn threads(&self) -> PyResult<usize> {
        Ok(self.lock()?.envs.threads())
    }

    /// `(low, high)` of one env's observation space.
    #[getter]
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        (
            PyArray1::from_slice(py, &self.obs_bounds.0),
            PyArray1::from_slice(py, &self.obs_bounds.1),
        )
    }

    /// `(low, high)` of one env's action space.
    #[getter]
    fn action_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        (
            PyArray1::from_slice(py, &self.act_bounds.0),
            PyArray1::from_slice(py, &self.act_bounds.1),
        )
    }

    /// Frames per second of one env's rendered episodes.
    #[getter]
    fn render_fps(&self) -> f64 {
        self.render_fps
    }

    /// `[(key, start, end)]` of the goal-conditioned observation's parts; `None` for an env
    /// that is not goal-conditioned.
    #[getter]
    fn goal_layout(&self) -> GoalLayout {
        self.goal_layout.clone()
    }

    /// The reward of each goal pair (rows of `achieved` and `desired`), as every sub-env
    /// computes it (they are copies of one env).
    fn compute_reward<'py>(
        &self,
        py: Python<'py>,
        achieved: PyReadonlyArray2<'py, f64>,
        desired: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let inner = self.lock()?;
            compute(
                py,
                inner.envs.envs()[0].as_ref(),
                &achieved,
                &desired,
                GoalQuery::Reward,
            )
        })
    }

    /// Whether each goal pair ends the episode.
    fn compute_terminated<'py>(
        &self,
        py: Python<'py>,
        achieved: PyReadonlyArray2<'py, f64>,
        desired: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let inner = self.lock()?;
            let env = inner.envs.envs()[0].as_ref();
            compute(py, env, &achieved, &desired, GoalQuery::Terminated)
        })
    }

    /// Whether autoreset happens within the ending step.
    #[getter]
    fn same_step(&self) -> bool {
        self.same_step
    }

    /// Reset every env; env `i` gets `seeds[i]` (`None`: it continues its stream).
    /// Returns `(obs, infos)`.
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seeds: Vec<Option<u64>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            let (obs, infos) = py.detach(|| self.lock_open()?.reset(&seeds))?;
            self.write_obs(py, &obs)?;
            let d = merge_infos(py, infos.iter().enumerate(), self.num_envs)?;
            fill(self.rewards.bind(py), &vec![0.0; self.num_envs])?;
            fill(self.terminated.bind(py), &vec![false; self.num_envs])?;
            fill(self.truncated.bind(py), &vec![false; self.num_envs])?;
            PyTuple::new(py, [self.obs.bind(py).clone().into_any(), d.into_any()])
        })
    }

    /// Step every env with `actions` (`num_envs × act_dim`, `float64`). Returns
    /// `(obs, rewards, terminated, truncated, infos)`.
    ///
    /// `infos` is Gymnasium's merged dict (an array per key and a `_key` mask); in
    /// same-step mode it holds `final_obs` and `final_info` for the envs that ended (with
    /// `_final_obs`, `_final_info` masks) and the other keys come from their reset. With
    /// `per_env=True` it is instead a list of one dict per env (the step's info; an env
    /// that ended in same-step mode has its last observation under `final_obs`), as
    /// Stable-Baselines3's vector envs report them.
    #[pyo3(signature = (actions, per_env=false))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
        per_env: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            let shape = actions.shape();
            let act_dim = self.act_bounds.0.len();
            if shape != [self.num_envs, act_dim] {
                return Err(value_err(format!(
                    "actions have shape {shape:?}, expected ({}, {})",
                    self.num_envs, act_dim
                )));
            }
            let a = actions
                .as_slice()
                .map_err(|e| value_err(e.to_string()))?
                .to_vec();
            let mut g = self.lock_open()?;
            let inner = &mut *g;
            py.detach(|| inner.step(&a))?;
            let s = &inner.step;
            self.write_obs(py, &s.obs)?;
            fill(self.rewards.bind(py), &s.rewards)?;
            fill(self.terminated.bind(py), &s.terminated)?;
            fill(self.truncated.bind(py), &s.truncated)?;
            let n = self.num_envs;
            if per_env {
                let list = pyo3::types::PyList::empty(py);
                for i in 0..n {
                    let d = crate::convert::info_dict(py, &s.infos[i])?;
                    if let Some(last) = &s.final_obs[i] {
                        d.set_item("final_obs", PyArray1::from_slice(py, last))?;
                    }
                    list.append(d)?;
                }
                return self.step_result(py, list.into_any());
            }
            // Same-step mode: an env that ended contributes its last step's info to
            // `final_info` and its reset's info to the top level, as Gymnasium's SyncVectorEnv.
            let ended: Vec<bool> = s.final_obs.iter().map(Option::is_some).collect();
            let d = merge_infos(
                py,
                (0..n).map(|i| (i, s.reset_infos[i].as_ref().unwrap_or(&s.infos[i]))),
                n,
            )?;
            if ended.iter().any(|e| *e) {
                let final_obs = py
                    .import("numpy")?
                    .call_method1("full", (n, py.None(), "object"))?;
                for (i, last) in s.final_obs.iter().enumerate() {
                    if let Some(last) = last {
                        final_obs.set_item(i, PyArray1::from_slice(py, last))?;
                    }
                }
                let final_info = merge_infos(
                    py,
                    (0..n).filter(|&i| ended[i]).map(|i| (i, &s.infos[i])),
                    n,
                )?;
                d.set_item("final_obs", final_obs)?;
                d.set_item("_final_obs", PyArray1::from_vec(py, ended.clone()))?;
                d.set_item("final_info", final_info)?;
                d.set_item("_final_info", PyArray1::from_vec(py, ended))?;
            }
            self.step_result(py, d.into_any())
        })
    }

    /// The current frame of each env (`H × W × 3` `uint8` arrays), `None` for an env
    /// built without a render mode (the config key `render_mode`). The frames are drawn
    /// one env after another with the GIL released.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Vec<Option<Bound<'py, PyArray3<u8>>>>> {
        guard(|| {
            let frames = py.detach(|| {
                let mut g = self.lock_open()?;
                g.envs
                    .envs_mut()
                    .iter_mut()
                    .map(|e| e.render())
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(env_err)
            })?;
            frames
                .into_iter()
                .map(|img| match img {
                    None => Ok(None),
                    Some(img) => {
                        let flat = PyArray1::from_vec(py, img.data);
                        Ok(Some(flat.reshape([img.height, img.width, 3])?))
                    }
                })
                .collect()
        })
    }

    /// Free the envs; `step` and `reset` raise afterwards. Closing twice is allowed.
    fn close(&self) -> PyResult<()> {
        let mut g = self.lock()?;
        if !g.closed {
            for e in g.envs.envs_mut() {
                e.close();
            }
            g.closed = true;
        }
        Ok(())
    }

    /// Pickling: `(VectorEnv, (id, config, num_envs, same_step), state)`, the state the
    /// calls since the last fully seeded reset (`__setstate__` replays them).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let g = this.lock()?;
        let what = format!("{} × {} (praxis vector env)", this.num_envs, this.id);
        let state = g.log.to_py(py, &what, g.closed)?;
        let args = (
            this.id.clone(),
            this.config.bind(py).clone(),
            this.num_envs,
            this.same_step,
        )
            .into_pyobject(py)?;
        PyTuple::new(
            py,
            [slf.get_type().into_any(), args.into_any(), state.into_any()],
        )
    }

    /// Replay a pickled state (what `__reduce__` wrote) on this freshly built vector env.
    fn __setstate__(&self, py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<()> {
        guard(|| {
            let n = self.num_envs;
            let closed = CallLog::replay(
                state,
                |seeds, _| {
                    if seeds.len() != n {
                        return Err(value_err(format!(
                            "not a pickled praxis env state: a reset with {} seeds for {n} envs",
                            seeds.len()
                        )));
                    }
                    py.detach(|| self.lock_open()?.reset(seeds).map(|_| ()))
                },
                |a| py.detach(|| self.lock_open()?.step(a)),
            )?;
            // The arrays the original last returned.
            let g = self.lock()?;
            if let Some(obs) = g.envs.observations() {
                self.write_obs(py, obs)?;
            }
            let s = &g.step;
            if !s.rewards.is_empty() {
                fill(self.rewards.bind(py), &s.rewards)?;
                fill(self.terminated.bind(py), &s.terminated)?;
                fill(self.truncated.bind(py), &s.truncated)?;
            }
            drop(g);
            if closed {
                self.close()?;
            }
            Ok(())
        })
    }

    /// `<praxis._praxis.VectorEnv N × obs_dim>`.
    fn __repr__(&self) -> String {
        format!(
            "<praxis._praxis.VectorEnv {} envs, obs {}, act {}>",
            self.num_envs,
            self.obs_bounds.0.len(),
            self.act_bounds.0.len()
        )
    }
}
