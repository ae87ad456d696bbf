//! Many environments stepped in parallel (Gymnasium's vector API, next-step autoreset).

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
}

/// N environments of one kind, stepped in parallel with rayon.
///
/// Autoreset is Gymnasium's *next-step* mode: the step after an episode ended resets that
/// environment (its action is ignored; reward 0, not terminated, and `info["autoreset"]`).
/// Environment `i` is seeded with `seed + i`, so results are identical for any number of
/// threads.
pub struct VectorEnv {
    envs: Vec<Box<dyn Env>>,
    needs_reset: Vec<bool>,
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
            envs,
            obs_dim,
            act_dim,
        })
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

    /// Reset all; environment `i` gets seed `seed + i` (or continues its stream).
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(Vec<f64>, Vec<Info>), EnvError> {
        let results: Vec<_> = self
            .envs
            .par_iter_mut()
            .enumerate()
            .map(|(i, e)| {
                e.reset(
                    seed.map(|s| s.wrapping_add(i as u64)),
                    &ResetOptions::default(),
                )
            })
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
        if actions.len() != self.envs.len() * self.act_dim {
            return Err(EnvError::ActionShape {
                expected: self.envs.len() * self.act_dim,
                got: actions.len(),
            });
        }
        let act_dim = self.act_dim.max(1);
        let results: Vec<Step> = self
            .envs
            .par_iter_mut()
            .zip(self.needs_reset.par_iter())
            .zip(actions.par_chunks(act_dim))
            .map(|((e, &reset), a)| {
                if reset {
                    let (obs, mut info) = e.reset(None, &ResetOptions::default())?;
                    info.flag("autoreset", true);
                    Ok(Step {
                        obs,
                        reward: 0.0,
                        terminated: false,
                        truncated: false,
                        info,
                    })
                } else {
                    e.step(a)
                }
            })
            .collect::<Result<_, EnvError>>()?;
        let mut out = VectorStep::default();
        for (i, s) in results.into_iter().enumerate() {
            self.needs_reset[i] = s.terminated || s.truncated;
            out.obs.extend(s.obs);
            out.rewards.push(s.reward);
            out.terminated.push(s.terminated);
            out.truncated.push(s.truncated);
            out.infos.push(s.info);
        }
        Ok(out)
    }
}
