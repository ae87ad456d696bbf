//! praxis's training loops from Python, for drivers such as Ray Tune (`praxis.ray`): each
//! runs the learner's own Rust loop into a run folder (the CLI's layout, with its
//! checkpoints), calls a Python callback with every update's metrics, stops cleanly when
//! the callback raises, and resumes from the folder's checkpoint. Configs travel as JSON
//! objects of the learner's config struct (the keys of its `config.txt`), laid over the
//! defaults or a preset; an unknown key is a `ValueError` naming it.
//!
//! The black-box evolution strategy also runs with its generations evaluated elsewhere:
//! [`crate::es::PyEsReplica`] is what a worker holds, and `train(..., workers=obj)` drives
//! any Python object with `start`, `evaluate` and `tell` (Ray actors in `praxis.ray.es`).

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use praxis_learn::TrainControl;
use praxis_learn::blackbox::{self, BlackboxConfig};
use praxis_learn::ik::{Accuracy, IkLearnError};
use praxis_learn::{benchmark, ik, offpolicy, pitch, ppo};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::{PraxisError, guard, model_err, value_err};

/// The learners `train` runs.
pub const LEARNERS: [&str; 8] = [
    "ppo",
    "sac",
    "td3",
    "tqc",
    "ik",
    "blackbox",
    "pitch",
    "benchmark",
];

/// Learners with presets.
const WITH_PRESETS: [&str; 4] = ["ppo", "sac", "td3", "tqc"];

/// `base` with the JSON object `overrides` laid over it, as the learner's config type.
fn merged<T: serde::Serialize + serde::de::DeserializeOwned>(
    learner: &str,
    base: T,
    overrides: &serde_json::Map<String, serde_json::Value>,
) -> PyResult<T> {
    let mut value = serde_json::to_value(base).map_err(|e| PraxisError::new_err(e.to_string()))?;
    if let serde_json::Value::Object(map) = &mut value {
        for (k, v) in overrides {
            map.insert(k.clone(), v.clone());
        }
    }
    serde_json::from_value(value).map_err(|e| value_err(format!("config of {learner}: {e}")))
}

/// A serde value as a Python object; `null` (how serde_json writes NaN) becomes NaN.
fn to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as V;
    Ok(match v {
        V::Null => f64::NAN.into_pyobject(py)?.into_any(),
        V::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        V::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        V::String(s) => s.into_pyobject(py)?.into_any(),
        V::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        V::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

fn serialized<T: serde::Serialize>(x: &T) -> PyResult<serde_json::Value> {
    serde_json::to_value(x).map_err(|e| PraxisError::new_err(e.to_string()))
}

fn accuracy_json(a: &Accuracy) -> serde_json::Value {
    serde_json::json!({
        "targets": a.targets,
        "mean_error": a.mean_error,
        "median_error": a.median_error,
        "p95_error": a.p95_error,
        "crash_rate": a.crash_rate,
        "mse": a.mse,
    })
}

/// The callback's side of a run: calls it with the GIL, keeps the first exception it
/// raises and asks the loop to stop.
pub(crate) struct Callback<'a> {
    f: Option<Py<PyAny>>,
    stop: &'a AtomicBool,
    error: &'a Mutex<Option<PyErr>>,
}

impl Callback<'_> {
    fn call(&self, metrics: serde_json::Value) {
        if self.stop.load(Ordering::SeqCst) {
            return;
        }
        let outcome = Python::attach(|py| -> PyResult<()> {
            if let Some(f) = &self.f {
                f.call1(py, (to_py(py, &metrics)?,))?;
            }
            Ok(())
        });
        if let Err(e) = outcome {
            self.fail(e);
        }
    }

    pub(crate) fn fail(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(e);
        }
        self.stop.store(true, Ordering::SeqCst);
    }
}

/// Run `work` (a learner's loop) on a thread of its own while this thread — Python's main
/// thread, the only one where Python sees signals — checks them every 20 ms with the GIL
/// released in between: a Ctrl-C (or any signal handler's exception) is kept and asks the
/// loop to stop, which then writes its checkpoint and returns; `train` raises the
/// exception once it has.
fn watched<T: Send>(py: Python<'_>, callback: &Callback<'_>, work: impl FnOnce() -> T + Send) -> T {
    std::thread::scope(|s| {
        let handle = s.spawn(work);
        while !handle.is_finished() {
            py.detach(|| std::thread::sleep(std::time::Duration::from_millis(20)));
            if let Err(e) = py.check_signals() {
                callback.fail(e);
            }
        }
        handle
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
    })
}

/// The config of the run in `out` that `train(..., resume=True)` continues: its
/// `config.txt` with the keys given laid over it (`merge`); a key that changes it (but for
/// `may_change`) is a `ValueError` naming it, as the CLI refuses the flag.
fn resume_config<T>(
    out: &std::path::Path,
    may_change: &[&str],
    merge: impl FnOnce(T) -> PyResult<T>,
) -> PyResult<T>
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + Clone,
{
    praxis_report::resume_config::<T, ResumeError>(out, may_change, |stored| {
        merge(stored).map_err(ResumeError::Py)
    })
    .map_err(|e| match e {
        ResumeError::Py(e) => e,
        ResumeError::Report(e) => value_err(format!("resume: {e}")),
    })
}

/// A learner's config from `overrides`: over `fresh` for a new run; resuming, over the
/// run's own `config.txt` through [`resume_config`] (a key that changes it, but for
/// `may_change`, is refused). `label` lays what is not a key over the result (PPO's preset).
fn learner_config<T>(
    learner: &str,
    out: &std::path::Path,
    resume: bool,
    may_change: &[&str],
    fresh: impl FnOnce() -> PyResult<T>,
    overrides: &serde_json::Map<String, serde_json::Value>,
    label: impl FnOnce(T) -> PyResult<T>,
) -> PyResult<T>
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + Clone,
{
    if resume {
        resume_config(out, may_change, |stored| {
            label(merged(learner, stored, overrides)?)
        })
    } else {
        merged(learner, fresh()?, overrides)
    }
}

/// An error of [`resume_config`]: the merge's, or the run folder's.
enum ResumeError {
    Py(PyErr),
    Report(praxis_report::ReportError),
}

impl From<praxis_report::ReportError> for ResumeError {
    fn from(e: praxis_report::ReportError) -> Self {
        ResumeError::Report(e)
    }
}

pub(crate) fn learn_err(e: IkLearnError) -> PyErr {
    match e {
        IkLearnError::Config { .. } | IkLearnError::Lookup(_) => value_err(e.to_string()),
        other => PraxisError::new_err(other.to_string()),
    }
}

/// Run learner `learner` (`ppo`, `ik`, `blackbox`, `pitch` or `benchmark`) into the run
/// folder `out`, as the CLI's `rl train`, `ik train`, `blackbox train`, `pitch train` and
/// `benchmark` do. `config` is a JSON object over the defaults (for `ppo`, over `preset`;
/// for `ik`, also `data`, the dataset, and optionally `robot`). `on_progress(metrics)`
/// sees every update (PPO), epoch (IK), generation (black-box), stage (pitching) or cell
/// (benchmark); if it raises, the run writes its checkpoint and stops, and the exception
/// propagates. With `resume`, the run in `out` continues from its checkpoint. `workers`
/// (black-box ES only) evaluates the generations. Returns the run's final figures.
#[pyfunction]
#[pyo3(signature = (learner, config="{}", out=None, resume=false, on_progress=None, preset=None, workers=None))]
#[allow(clippy::too_many_arguments)]
pub fn train<'py>(
    py: Python<'py>,
    learner: &str,
    config: &str,
    out: Option<PathBuf>,
    resume: bool,
    on_progress: Option<Py<PyAny>>,
    preset: Option<&str>,
    workers: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let out = out.ok_or_else(|| value_err("out: the run folder is required"))?;
        let overrides: serde_json::Map<String, serde_json::Value> =
            match serde_json::from_str(config) {
                Ok(serde_json::Value::Object(m)) => m,
                Ok(_) => return Err(value_err("config: must be a JSON object")),
                Err(e) => return Err(value_err(format!("config: not JSON ({e})"))),
            };
        if preset.is_some() && !WITH_PRESETS.contains(&learner) {
            return Err(value_err(format!(
                "preset: only ppo, sac, td3 and tqc have presets, not {learner}"
            )));
        }
        if workers.is_some() && learner != "blackbox" {
            return Err(value_err(format!(
                "workers: only blackbox runs on workers, not {learner}"
            )));
        }
        if resume && !out.join("config.txt").exists() {
            return Err(value_err(format!(
                "resume: {} holds no run to resume",
                out.display()
            )));
        }
        let mode = praxis_learn::RunMode::resume_if(resume);
        let stop = AtomicBool::new(false);
        let error = Mutex::new(None);
        let callback = Callback {
            f: on_progress,
            stop: &stop,
            error: &error,
        };
        let control = TrainControl::new(mode, Some(&stop));
        let result: PyResult<serde_json::Value> = match learner {
            "ppo" => {
                // Resuming, a preset other than the run's own is a change, refused as such.
                let cfg = learner_config(
                    "ppo",
                    &out,
                    resume,
                    &["total_timesteps"],
                    || ppo_base(preset),
                    &overrides,
                    |mut c: ppo::PpoConfig| {
                        if let Some(p) = preset {
                            c.preset = ppo_base(Some(p))?.preset;
                        }
                        Ok(c)
                    },
                )?;
                cfg.check().map_err(|e| value_err(e.to_string()))?;
                watched(py, &callback, || {
                    ppo::train_with(&cfg, &out, control, |m| match serialized(m) {
                        Ok(v) => callback.call(v),
                        Err(e) => callback.fail(e),
                    })
                })
                .map_err(|e| PraxisError::new_err(e.to_string()))
                .and_then(|r| {
                    let mut v = serialized(&r.rows.last().cloned())?;
                    if let serde_json::Value::Object(m) = &mut v {
                        m.insert("updates".into(), r.updates.into());
                    }
                    Ok(v)
                })
            }
            "sac" | "td3" | "tqc" => {
                let algo = offpolicy::Algo::parse(learner).unwrap_or_default();
                let cfg = learner_config(
                    learner,
                    &out,
                    resume,
                    &["total_timesteps"],
                    || offpolicy_base(algo, preset),
                    &overrides,
                    |mut c: offpolicy::OffPolicyConfig| {
                        if let Some(p) = preset {
                            c.preset = offpolicy_base(algo, Some(p))?.preset;
                        }
                        if c.algo != algo {
                            return Err(value_err(format!(
                                "resume: the run in {} is {}, not {learner}",
                                out.display(),
                                c.algo.as_str()
                            )));
                        }
                        Ok(c)
                    },
                )?;
                cfg.check().map_err(|e| value_err(e.to_string()))?;
                watched(py, &callback, || {
                    offpolicy::train_with(&cfg, &out, control, |m| match serialized(m) {
                        Ok(v) => callback.call(v),
                        Err(e) => callback.fail(e),
                    })
                })
                .map_err(|e| match e {
                    offpolicy::OffPolicyError::Config { .. } => value_err(e.to_string()),
                    other => PraxisError::new_err(other.to_string()),
                })
                .and_then(|r| {
                    let mut v = serialized(&r.rows.last().cloned())?;
                    if let serde_json::Value::Object(m) = &mut v {
                        m.insert("gradient_steps".into(), r.gradient_steps.into());
                    }
                    Ok(v)
                })
            }
            "ik" => {
                let mut overrides = overrides.clone();
                let data_path: Option<PathBuf> = match overrides.remove("data") {
                    Some(serde_json::Value::String(s)) => Some(s.into()),
                    None if resume => None,
                    _ => {
                        return Err(value_err(
                            "config of ik: `data` (the dataset's path) is required",
                        ));
                    }
                };
                let robot = match overrides.remove("robot") {
                    None => None,
                    Some(serde_json::Value::String(s)) => Some(s),
                    Some(_) => return Err(value_err("config of ik: `robot` must be a string")),
                };
                let (cfg, data_path) = if resume {
                    let run: ik::supervised::SupervisedRun =
                        resume_config(&out, &[], |mut run: ik::supervised::SupervisedRun| {
                            run.training = merged("ik", run.training, &overrides)?;
                            Ok(run)
                        })?;
                    if let Some(d) = &data_path
                        && d != &run.dataset
                    {
                        return Err(value_err(format!(
                            "data: the run in {} trained on {}, not {}",
                            out.display(),
                            run.dataset.display(),
                            d.display()
                        )));
                    }
                    (run.training, run.dataset)
                } else {
                    let cfg: ik::supervised::SupervisedConfig =
                        merged("ik", Default::default(), &overrides)?;
                    (cfg, data_path.unwrap_or_default())
                };
                let data = praxis_data::Dataset::read(&data_path)
                    .map_err(|e| value_err(format!("data: {e}")))?;
                let model = crate::robot::robot_loader()
                    .load(robot.as_deref().unwrap_or(&data.meta.robot))
                    .map_err(model_err)?;
                watched(py, &callback, || {
                    ik::supervised::train_with(
                        &cfg,
                        &model,
                        &data,
                        (&data_path, &out),
                        control,
                        |epoch, train, test| {
                            callback.call(serde_json::json!({
                                "epoch": epoch, "train_loss": train, "test_loss": test
                            }))
                        },
                    )
                })
                .map_err(learn_err)
                .map(|r| {
                    serde_json::json!({
                        "num_params": r.num_params,
                        "epochs": r.epochs,
                        "train_loss": r.train_loss,
                        "test_loss": r.test_loss,
                        "seconds": r.seconds,
                        "accuracy": accuracy_json(&r.accuracy),
                    })
                })
            }
            "blackbox" => {
                let cfg: BlackboxConfig = learner_config(
                    "blackbox",
                    &out,
                    resume,
                    &[],
                    || Ok(Default::default()),
                    &overrides,
                    Ok,
                )?;
                cfg.check().map_err(learn_err)?;
                let loader = crate::robot::robot_loader();
                let on_generation = |g: usize, evaluations: usize, loss: f64| {
                    callback.call(serde_json::json!({
                        "generation": g, "evaluations": evaluations, "loss_mean": loss
                    }))
                };
                let report = match workers {
                    None => watched(py, &callback, || {
                        blackbox::train_with(&cfg, &loader, &out, control, on_generation)
                    }),
                    Some(obj) => {
                        let mut w = crate::es::PyWorkers {
                            obj,
                            callback: &callback,
                        };
                        watched(py, &callback, || {
                            blackbox::train_distributed(
                                &cfg,
                                &loader,
                                &out,
                                control,
                                &mut w,
                                on_generation,
                            )
                        })
                    }
                };
                report.map_err(learn_err).map(|r| {
                    serde_json::json!({
                        "num_params": r.num_params,
                        "generations": r.generations,
                        "evaluations": r.evaluations,
                        "seconds": r.seconds,
                        "trained": accuracy_json(&r.trained),
                        "random": accuracy_json(&r.random),
                    })
                })
            }
            "pitch" => {
                let cfg: pitch::PitchConfig = learner_config(
                    "pitch",
                    &out,
                    resume,
                    &[],
                    || {
                        // The defaults of the pitcher the overrides name.
                        let named: pitch::PitchConfig =
                            merged("pitch", pitch::PitchConfig::default(), &overrides)?;
                        Ok(pitch::PitchConfig::defaults_for(named.pitcher))
                    },
                    &overrides,
                    Ok,
                )?;
                let mut progress = |stage: &str, count: u64| {
                    callback.call(serde_json::json!({"stage": stage, "count": count}))
                };
                watched(py, &callback, || {
                    pitch::run_experiment_with(&cfg, &out, control, &mut progress)
                })
                .map_err(|e| match e {
                    pitch::PitchError::Config { .. } => value_err(e.to_string()),
                    other => PraxisError::new_err(other.to_string()),
                })
                .map(|s| {
                    serde_json::json!({
                        "final_hits": s.final_hits,
                        "training_pitches": s.training_pitches,
                        "completed": s.completed,
                        "grid_hits": s.grid_hits,
                        "random_hits": s.random_hits,
                        "random_total": s.random_total,
                    })
                })
            }
            "benchmark" => {
                let cfg: benchmark::BenchmarkConfig = learner_config(
                    "benchmark",
                    &out,
                    resume,
                    &[],
                    || Ok(Default::default()),
                    &overrides,
                    Ok,
                )?;
                let model = praxis_robot::bundled::panda();
                cfg.check_with(&model).map_err(learn_err)?;
                let mut progress = |cell: usize, cells: usize, name: &str| {
                    callback.call(serde_json::json!({"cell": cell, "cells": cells, "name": name}))
                };
                watched(py, &callback, || {
                    benchmark::run(&cfg, &model, &out, control, &mut progress)
                })
                .map_err(|e| PraxisError::new_err(e.to_string()))
                .and_then(|rows| Ok(serde_json::json!({ "cells": serialized(&rows)? })))
            }
            other => {
                return Err(value_err(format!(
                    "learner: unknown `{other}` (one of {})",
                    LEARNERS.join(", ")
                )));
            }
        };
        // The callback's exception (or a signal) stopped the run: raise it.
        if let Some(e) = error.lock().ok().and_then(|mut e| e.take()) {
            return Err(e);
        }
        to_py(py, &result?)
    })
}

/// Evaluate the policy (PPO's or an off-policy learner's) of run folder `run` as
/// `praxis rl eval` does: `episodes`
/// deterministic episodes of the run's env, reset with seeds `seed, seed + 1, …`.
#[pyfunction]
#[pyo3(signature = (run, episodes=100, seed=1_000_000))]
pub fn evaluate_policy<'py>(
    py: Python<'py>,
    run: PathBuf,
    episodes: usize,
    seed: u64,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        if offpolicy::OffPolicyPolicy::is_at(&run) {
            let policy = offpolicy::OffPolicyPolicy::load(&run)
                .map_err(|e| value_err(format!("{}: {e}", run.display())))?;
            let mut env =
                praxis_env::make(&policy.env, &policy.env_config).map_err(crate::env_err)?;
            let r = py
                .detach(|| {
                    offpolicy::evaluate(&policy, env.as_mut(), episodes.max(1), seed, |_| Ok(()))
                })
                .map_err(|e| PraxisError::new_err(e.to_string()))?;
            return to_py(
                py,
                &serde_json::json!({
                    "episodes": episodes.max(1),
                    "success_rate": r.success_rate,
                    "mean_return": r.mean_return,
                    "mean_length": r.mean_length,
                }),
            );
        }
        let (config, ac) = ppo::ActorCritic::load_run(&run)
            .map_err(|e| value_err(format!("{}: {e}", run.display())))?;
        let mut env = praxis_env::make(&config.env, &config.env_config).map_err(crate::env_err)?;
        let r = py
            .detach(|| ppo::evaluate(&ac, env.as_mut(), episodes.max(1), seed, |_| Ok(())))
            .map_err(|e| PraxisError::new_err(e.to_string()))?;
        to_py(
            py,
            &serde_json::json!({
                "episodes": episodes.max(1),
                "success_rate": r.success_rate,
                "mean_distance": r.mean_distance,
                "mean_energy": r.mean_energy,
                "mean_return": r.mean_return,
            }),
        )
    })
}

/// A series of `error_bar_plot`: its label and its `(x, y, error)` points.
type LabelledPoints = (String, Vec<(f64, f64, f64)>);

/// Draw lines with error bars (SVG or PNG by the extension) with praxis's plotting:
/// `series` is a list of `(label, [(x, y, error), …])`.
#[pyfunction]
#[pyo3(signature = (path, title, x_label, y_label, series, log_y=false))]
pub fn error_bar_plot(
    path: PathBuf,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<LabelledPoints>,
    log_y: bool,
) -> PyResult<()> {
    guard(|| {
        let series: Vec<praxis_report::ErrorSeries> = series
            .into_iter()
            .map(|(label, points)| praxis_report::ErrorSeries {
                label,
                points,
                bar_every: 1,
            })
            .collect();
        praxis_report::error_bar_plot(&path, title, x_label, y_label, &series, log_y)
            .map_err(|e| PraxisError::new_err(e.to_string()))
    })
}

/// The defaults of learner `learner`'s config (for `ppo`, `sac`, `td3` and `tqc` those of
/// `preset`; for `pitch` those of the pitcher `preset` names), as `train`'s `config` takes
/// them.
#[pyfunction]
#[pyo3(signature = (learner, preset=None))]
pub fn default_config<'py>(
    py: Python<'py>,
    learner: &str,
    preset: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        if preset.is_some() && !WITH_PRESETS.contains(&learner) && learner != "pitch" {
            return Err(value_err(format!(
                "preset: only ppo, sac, td3, tqc and pitch (a pitcher) have presets, not {learner}"
            )));
        }
        let v = match learner {
            "ppo" => serialized(&ppo_base(preset)?)?,
            "sac" | "td3" | "tqc" => serialized(&offpolicy_base(
                offpolicy::Algo::parse(learner).unwrap_or_default(),
                preset,
            )?)?,
            "ik" => serialized(&ik::supervised::SupervisedConfig::default())?,
            "blackbox" => serialized(&BlackboxConfig::default())?,
            "pitch" => {
                let pitcher = match preset {
                    None => Default::default(),
                    Some(p) => p
                        .parse()
                        .map_err(|e: String| value_err(format!("preset: {e}")))?,
                };
                serialized(&pitch::PitchConfig::defaults_for(pitcher))?
            }
            "benchmark" => serialized(&benchmark::BenchmarkConfig::default())?,
            other => {
                return Err(value_err(format!(
                    "learner: unknown `{other}` (one of {})",
                    LEARNERS.join(", ")
                )));
            }
        };
        to_py(py, &v)
    })
}

/// PPO's defaults, or preset `preset`'s.
fn ppo_base(preset: Option<&str>) -> PyResult<ppo::PpoConfig> {
    match preset {
        None => Ok(ppo::PpoConfig::default()),
        Some(p) => ppo::Preset::parse(p).map(|p| p.config()).ok_or_else(|| {
            value_err(format!(
                "preset: unknown `{p}` (one of {})",
                ppo::Preset::ALL.map(|p| p.as_str()).join(", ")
            ))
        }),
    }
}

/// An off-policy learner's defaults: its `point` preset, or preset `preset`'s.
fn offpolicy_base(
    algo: offpolicy::Algo,
    preset: Option<&str>,
) -> PyResult<offpolicy::OffPolicyConfig> {
    let p = preset.unwrap_or("point");
    offpolicy::OffPolicyPreset::parse(p)
        .map(|p| p.config(algo))
        .ok_or_else(|| {
            value_err(format!(
                "preset: unknown `{p}` for {} (one of {})",
                algo.as_str(),
                offpolicy::OffPolicyPreset::ALL
                    .map(|p| p.as_str())
                    .join(", ")
            ))
        })
}
