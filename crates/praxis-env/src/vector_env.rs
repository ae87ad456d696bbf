//! Many environments stepped in parallel (Gymnasium's vector API, next-step or same-step
//! autoreset).

use rayon::prelude::*;

use crate::{Env, EnvError, Info, ResetOptions, Step};

/// The results of [`VectorEnv::step`], one entry per environment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VectorStep {
    /// Observations, `num_envs × obs_dim` row-major.
    pub obs: Vec<f64>,
    /// Rewards.
    pub rewards: Vec<f64>,
    /// Terminated flags.
    pub terminated: Vec<bool>,
    /// Truncated flags.
    pub truncated: Vec<bool>,
    /// Infos.
    pub infos: Vec<Info>,
    /// Same-step autoreset only: the last observation of each episode that ended in this
    /// step (`obs` then holds the first observation of the next episode).
    pub final_obs: Vec<Option<Vec<f64>>>,
    /// Same-step autoreset only: the `reset` info of each environment that was reset in this
    /// step (`infos` holds the ending step's info).
    pub reset_infos: Vec<Option<Info>>,
}

/// When a [`VectorEnv`] resets an environment whose episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AutoresetMode {
    /// Gymnasium's default: the *next* step resets it (its action is ignored; reward 0, not
    /// terminated, `info["autoreset"]`).
    #[default]
    NextStep,
    /// Reset within the ending step, as Stable-Baselines3's vector envs do: every step is a
    /// transition; the final observation is in [`VectorStep::final_obs`] and the info is the
    /// ending step's.
    SameStep,
}

/// N environments of one kind, stepped in parallel with rayon.
///
/// Autoreset is Gymnasium's *next-step* mode by default: the step after an episode ended
/// resets that environment (its action is ignored; reward 0, not terminated, and
/// `info["autoreset"]`); [`AutoresetMode::SameStep`] resets within the ending step.
/// Environment `i` is seeded with `seed + i`, so results are identical for any number of
/// threads.
pub struct VectorEnv {
    envs: Vec<Box<dyn Env>>,
    needs_reset: Vec<bool>,
    mode: AutoresetMode,
    obs_dim: usize,
    act_dim: usize,
}

impl std::fmt::Debug for VectorEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VectorEnv")
            .field("num_envs", &self.envs.len())
            .finish()
    }
}

impl VectorEnv {
    /// Build `n` environments with `make_env(i)`.
    pub fn new(
        n: usize,
        mut make_env: impl FnMut(usize) -> Result<Box<dyn Env>, EnvError>,
    ) -> Result<VectorEnv, EnvError> {
        let envs = (0..n).map(&mut make_env).collect::<Result<Vec<_>, _>>()?;
        let obs_dim = envs.first().map_or(0, |e| e.observation_space().dim());
        let act_dim = envs.first().map_or(0, |e| e.action_space().dim());
        Ok(VectorEnv {
            needs_reset: vec![false; envs.len()],
            mode: AutoresetMode::NextStep,
            envs,
            obs_dim,
            act_dim,
        })
    }

    /// Choose the autoreset mode (default [`AutoresetMode::NextStep`]).
    pub fn with_autoreset(mut self, mode: AutoresetMode) -> Self {
        self.mode = mode;
        self
    }

    /// The autoreset mode.
    pub fn autoreset(&self) -> AutoresetMode {
        self.mode
    }

    /// Number of environments.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// Observation length of one environment.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Action length of one environment.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// The environments.
    pub fn envs(&self) -> &[Box<dyn Env>] {
        &self.envs
    }

    /// The environments, to step them directly (a learner that runs each environment's own
    /// loop on a worker thread; it then owns their autoreset).
    pub fn envs_mut(&mut self) -> &mut [Box<dyn Env>] {
        &mut self.envs
    }

    /// Reset all; environment `i` gets seed `seed + i` (or continues its stream).
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(Vec<f64>, Vec<Info>), EnvError> {
        let seeds: Vec<Option<u64>> = (0..self.envs.len())
            .map(|i| seed.map(|s| s.wrapping_add(i as u64)))
            .collect();
        self.reset_each(&seeds)
    }

    /// Reset all; environment `i` gets `seeds[i]` (`None`: it continues its stream).
    pub fn reset_each(&mut self, seeds: &[Option<u64>]) -> Result<(Vec<f64>, Vec<Info>), EnvError> {
        if seeds.len() != self.envs.len() {
            return Err(EnvError::SeedCount {
                expected: self.envs.len(),
                got: seeds.len(),
            });
        }
        let results: Vec<_> = self
            .envs
            .par_iter_mut()
            .zip(seeds)
            .map(|(e, &seed)| e.reset(seed, &ResetOptions::default()))
            .collect::<Result<_, _>>()?;
        self.needs_reset.iter_mut().for_each(|r| *r = false);
        let mut obs = Vec::with_capacity(self.envs.len() * self.obs_dim);
        let mut infos = Vec::with_capacity(self.envs.len());
        for (o, i) in results {
            obs.extend(o);
            infos.push(i);
        }
        Ok((obs, infos))
    }

    /// Step all with `actions` (`num_envs × act_dim` row-major).
    pub fn step(&mut self, actions: &[f64]) -> Result<VectorStep, EnvError> {
        let mut out = VectorStep::default();
        self.step_into(actions, &mut out)?;
        Ok(out)
    }

    /// [`VectorEnv::step`] into `out`, whose buffers are cleared and reused.
    pub fn step_into(&mut self, actions: &[f64], out: &mut VectorStep) -> Result<(), EnvError> {
        if actions.len() != self.envs.len() * self.act_dim {
            return Err(EnvError::ActionShape {
                expected: self.envs.len() * self.act_dim,
                got: actions.len(),
            });
        }
        let act_dim = self.act_dim.max(1);
        let same_step = self.mode == AutoresetMode::SameStep;
        type Result1 = (Step, Option<(Vec<f64>, Info)>);
        // One contiguous block of environments per worker thread: the workers meet once
        // per call (each env's result depends only on its own state, so the blocking does
        // not change any number).
        let block = self
            .envs
            .len()
            .div_ceil(rayon::current_num_threads().max(1))
            .max(1);
        let step_one =
            |e: &mut Box<dyn Env>, reset: bool, a: &[f64]| -> Result<Result1, EnvError> {
                if reset {
                    let (obs, mut info) = e.reset(None, &ResetOptions::default())?;
                    info.flag("autoreset", true);
                    Ok((
                        Step {
                            obs,
                            reward: 0.0,
                            terminated: false,
                            truncated: false,
                            info,
                        },
                        None,
                    ))
                } else {
                    let mut s = e.step(a)?;
                    if same_step && (s.terminated || s.truncated) {
                        let (obs, reset_info) = e.reset(None, &ResetOptions::default())?;
                        let last = std::mem::replace(&mut s.obs, obs);
                        return Ok((s, Some((last, reset_info))));
                    }
                    Ok((s, None))
                }
            };
        let results: Vec<Result1> = self
            .envs
            .par_chunks_mut(block)
            .zip(self.needs_reset.par_chunks(block))
            .zip(actions.par_chunks(act_dim * block))
            .flat_map_iter(|((envs, resets), acts)| {
                envs.iter_mut()
                    .zip(resets)
                    .zip(acts.chunks(act_dim))
                    .map(|((e, &reset), a)| step_one(e, reset, a))
            })
            .collect::<Result<_, EnvError>>()?;
        out.obs.clear();
        out.rewards.clear();
        out.terminated.clear();
        out.truncated.clear();
        out.infos.clear();
        out.final_obs.clear();
        out.reset_infos.clear();
        for (i, (s, last)) in results.into_iter().enumerate() {
            self.needs_reset[i] = !same_step && (s.terminated || s.truncated);
            let (last_obs, reset_info) = last.unzip();
            out.final_obs.push(last_obs);
            out.reset_infos.push(reset_info);
            out.obs.extend(s.obs);
            out.rewards.push(s.reward);
            out.terminated.push(s.terminated);
            out.truncated.push(s.truncated);
            out.infos.push(s.info);
        }
        Ok(())
    }
}
