//! Demonstrations as robomimic reads them: [`DemoWriter`] writes an HDF5 file in
//! robomimic's dataset layout (its docs, "Dataset Structure"), and [`record_demos`] fills
//! one from any env and policy (`praxis env record --policy expert`):
//!
//! ```text
//! /data                       attributes total (samples in all demos), env_args (JSON:
//!                             env_name, env_type = 2 (robomimic's GYM_TYPE), env_kwargs)
//! /data/demo_<i>              attribute num_samples
//!     obs/<key>    float64 (n, k)   the observation before each action, per key
//!                                   (observation, achieved_goal, desired_goal for a
//!                                   goal env; observation for a flat one)
//!     next_obs/<key> float64 (n, k) the observation after it
//!     actions      float64 (n, a)
//!     rewards      float64 (n,)
//!     dones        int64 (n,)       1 where the episode ended (terminated or truncated)
//!     successes    int64 (n,)       info["is_success"] after each step (praxis's addition)
//! ```
//!
//! The file is written as `NAME.partial` and renamed when complete, so a file with the
//! requested name is always whole; an existing file is never overwritten.

use std::path::{Path, PathBuf};

use praxis_env::{Env, ResetOptions};
use rust_hdf5::H5File;

use crate::hdf5_io::{create_parent, hdf5_write_err};
use crate::{DataError, partial_path};

/// One demonstration: per step the observation parts, the action, the reward and the end.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Demo {
    /// Per observation key: its width and the rows before each action, end to end.
    pub obs: Vec<(String, usize, Vec<f64>)>,
    /// The same keys after each action.
    pub next_obs: Vec<(String, usize, Vec<f64>)>,
    /// Action width and rows.
    pub actions: (usize, Vec<f64>),
    /// Rewards.
    pub rewards: Vec<f64>,
    /// 1 where the episode ended.
    pub dones: Vec<i64>,
    /// `info["is_success"]` after each step (0 where the env reports none).
    pub successes: Vec<i64>,
}

impl Demo {
    /// Steps in it.
    pub fn len(&self) -> usize {
        self.rewards.len()
    }
    /// Whether it has no steps.
    pub fn is_empty(&self) -> bool {
        self.rewards.is_empty()
    }
}

/// Writes demonstrations into a new robomimic-layout HDF5 file; see the module docs.
pub struct DemoWriter {
    file: Option<H5File>,
    tmp: PathBuf,
    path: PathBuf,
    demos: usize,
    total: u64,
}

impl std::fmt::Debug for DemoWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DemoWriter")
            .field("path", &self.path)
            .field("demos", &self.demos)
            .finish()
    }
}

impl DemoWriter {
    /// Start `path`; an existing file there is an error (never overwritten).
    pub fn create(path: &Path) -> Result<DemoWriter, DataError> {
        if path.exists() {
            return Err(DataError::Config {
                field: "out",
                why: format!(
                    "{} exists; demonstrations are never written over (choose another name)",
                    path.display()
                ),
            });
        }
        create_parent(path)?;
        let tmp = partial_path(path);
        let file = H5File::create(&tmp).map_err(hdf5_write_err(&tmp))?;
        file.create_group("data").map_err(hdf5_write_err(&tmp))?;
        Ok(DemoWriter {
            file: Some(file),
            tmp,
            path: path.to_owned(),
            demos: 0,
            total: 0,
        })
    }

    /// Demonstrations written so far.
    pub fn demos(&self) -> usize {
        self.demos
    }

    /// Append `demo` as `data/demo_<i>`.
    pub fn write(&mut self, demo: &Demo) -> Result<(), DataError> {
        let err = hdf5_write_err(&self.tmp);
        let Some(file) = &self.file else {
            return Err(DataError::Worker);
        };
        let n = demo.len();
        let shape = |name: &str, width: usize, len: usize| -> Result<(), DataError> {
            if len != n * width {
                return Err(DataError::Shape {
                    path: self.tmp.clone(),
                    name: name.to_owned(),
                    expected: format!("{n} × {width}"),
                    found: vec![len],
                });
            }
            Ok(())
        };
        let g = file
            .root_group()
            .group("data")
            .and_then(|d| d.create_group(&format!("demo_{}", self.demos)))
            .map_err(&err)?;
        for (group, parts) in [("obs", &demo.obs), ("next_obs", &demo.next_obs)] {
            let sub = g.create_group(group).map_err(&err)?;
            for (key, width, rows) in parts {
                shape(key, *width, rows.len())?;
                let ds = sub
                    .new_dataset::<f64>()
                    .shape([n, *width])
                    .create(key)
                    .map_err(&err)?;
                ds.write_raw(rows).map_err(&err)?;
            }
        }
        let (width, actions) = &demo.actions;
        shape("actions", *width, actions.len())?;
        g.new_dataset::<f64>()
            .shape([n, *width])
            .create("actions")
            .and_then(|d| d.write_raw(actions))
            .map_err(&err)?;
        g.new_dataset::<f64>()
            .shape([n])
            .create("rewards")
            .and_then(|d| d.write_raw(&demo.rewards))
            .map_err(&err)?;
        for (name, v) in [("dones", &demo.dones), ("successes", &demo.successes)] {
            shape(name, 1, v.len())?;
            g.new_dataset::<i64>()
                .shape([n])
                .create(name)
                .and_then(|d| d.write_raw(v))
                .map_err(&err)?;
        }
        g.set_attr_numeric("num_samples", &(n as u64))
            .map_err(&err)?;
        self.demos += 1;
        self.total += n as u64;
        Ok(())
    }

    /// Write `data`'s attributes (`total`, and `env_args`: a JSON text), close the file and
    /// rename it into place; its path.
    pub fn finish(mut self, env_args: &str) -> Result<PathBuf, DataError> {
        let err = hdf5_write_err(&self.tmp);
        let Some(file) = self.file.take() else {
            return Err(DataError::Worker);
        };
        let data = file.root_group().group("data").map_err(&err)?;
        data.set_attr_numeric("total", &self.total).map_err(&err)?;
        data.set_attr_string("env_args", env_args).map_err(&err)?;
        drop(data);
        file.close().map_err(&err)?;
        std::fs::rename(&self.tmp, &self.path).map_err(|source| DataError::Io {
            path: self.path.clone(),
            source,
        })?;
        Ok(self.path.clone())
    }
}

impl Drop for DemoWriter {
    fn drop(&mut self) {
        // Not finished (an error, Ctrl-C unwinding): no partial file is left behind.
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// What [`record_demos`] recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoReport {
    /// Episodes written.
    pub episodes: usize,
    /// Steps in all of them.
    pub samples: u64,
    /// Episodes that ended with `info["is_success"]`.
    pub successes: usize,
}

/// Record `episodes` episodes of `env` (the first reset seeded with `seed`, the others
/// continuing its stream) driven by `policy` (observation → action; `reset` is called at
/// each episode's start) into `writer`; `on_episode` is told each episode's number, length
/// and success. Episodes end on termination or truncation (an env without a time limit is
/// cut at `max_steps`).
pub fn record_demos(
    env: &mut dyn Env,
    policy: &mut dyn DemoPolicy,
    episodes: usize,
    seed: u64,
    max_steps: usize,
    writer: &mut DemoWriter,
    on_episode: &mut dyn FnMut(usize, usize, bool),
) -> Result<DemoReport, DataError> {
    let keys: Vec<(String, std::ops::Range<usize>)> = match env.goal() {
        Some(g) => {
            let d = g.observation_dict();
            d.entries()
                .iter()
                .filter_map(|(k, _)| d.range(k).map(|r| (k.clone(), r)))
                .collect()
        }
        None => vec![("observation".into(), 0..env.observation_space().dim())],
    };
    let act_dim = env.action_space().dim();
    let mut report = DemoReport {
        episodes: 0,
        samples: 0,
        successes: 0,
    };
    for ep in 0..episodes {
        let (mut obs, _) = env.reset((ep == 0).then_some(seed), &ResetOptions::default())?;
        policy.reset();
        let mut demo = Demo {
            obs: keys
                .iter()
                .map(|(k, r)| (k.clone(), r.len(), Vec::new()))
                .collect(),
            next_obs: keys
                .iter()
                .map(|(k, r)| (k.clone(), r.len(), Vec::new()))
                .collect(),
            actions: (act_dim, Vec::new()),
            ..Demo::default()
        };
        let mut success = false;
        for t in 0..max_steps {
            let action = policy.act(&obs)?;
            let step = env.step(&action)?;
            success = step.info.get_flag("is_success") == Some(true);
            let done = step.terminated || step.truncated || t + 1 == max_steps;
            for ((part, next), (_, r)) in demo.obs.iter_mut().zip(&mut demo.next_obs).zip(&keys) {
                part.2.extend_from_slice(&obs[r.clone()]);
                next.2.extend_from_slice(&step.obs[r.clone()]);
            }
            demo.actions.1.extend_from_slice(&action);
            demo.rewards.push(step.reward);
            demo.dones.push(i64::from(done));
            demo.successes.push(i64::from(success));
            obs = step.obs;
            if done {
                break;
            }
        }
        writer.write(&demo)?;
        report.episodes += 1;
        report.samples += demo.len() as u64;
        report.successes += usize::from(success);
        on_episode(ep, demo.len(), success);
    }
    Ok(report)
}

/// A policy [`record_demos`] drives an env with.
pub trait DemoPolicy {
    /// An episode starts.
    fn reset(&mut self) {}
    /// The action for an observation.
    fn act(&mut self, obs: &[f64]) -> Result<Vec<f64>, praxis_env::EnvError>;
}

impl DemoPolicy for praxis_env::tasks::panda_gym::Expert {
    fn reset(&mut self) {
        praxis_env::tasks::panda_gym::Expert::reset(self);
    }
    fn act(&mut self, obs: &[f64]) -> Result<Vec<f64>, praxis_env::EnvError> {
        praxis_env::tasks::panda_gym::Expert::act(self, obs)
    }
}
