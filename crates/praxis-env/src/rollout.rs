//! A rollout of a [`crate::VectorEnv`]: `n_steps` steps of every environment under a
//! policy, indexed by (step, environment), with same-step autoreset — what an on-policy
//! learner (PPO, A2C) collects before each update.

use std::ops::Range;

use crate::Info;

/// What drives a rollout: actions from observations.
///
/// The vector env runs its environments in contiguous blocks, one per worker thread, and
/// asks the policy for a block's actions one step at a time. For results that do not
/// depend on the thread count, row `i` of [`RolloutPolicy::act`]'s output must depend only
/// on row `i` of its input and on environment `envs.start + i`'s own state in the worker
/// (e.g. its noise stream).
pub trait RolloutPolicy: Sync {
    /// The state of one block of environments (noise streams, scratch buffers).
    type Worker: Send;
    /// Numbers stored with each action (e.g. log π(a|s) and V(s)); 0 for none.
    fn extras(&self) -> usize {
        0
    }
    /// The state for environments `envs` (global indices).
    fn worker(&self, envs: Range<usize>) -> Self::Worker;
    /// Actions (`k × act_dim`) and extras (`k × extras`) for the `k` observations
    /// (`k × obs_dim`) of the worker's environments.
    fn act(&self, worker: &mut Self::Worker, obs: &[f64], actions: &mut [f64], extras: &mut [f64]);
}

/// An episode that ended during a rollout.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeEnd {
    /// The rollout step it ended at.
    pub step: usize,
    /// The environment.
    pub env: usize,
    /// The info of its last step (with `episode_return` and `episode_length` when the env
    /// is wrapped in [`crate::wrappers::RecordEpisodeStatistics`]).
    pub info: Info,
}

/// `n_steps × num_envs` transitions, flat and step-major: entry `(t, e)` is at
/// [`Rollout::index`]`(t, e) = t · num_envs + e`.
///
/// Autoreset is same-step: every entry is a transition; where an episode ended
/// (`terminated` or `truncated`), `final_obs` holds its last observation and the next
/// entry of that environment starts the next episode.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rollout {
    /// Environments.
    pub num_envs: usize,
    /// Steps per environment.
    pub n_steps: usize,
    /// Observation length.
    pub obs_dim: usize,
    /// Action length.
    pub act_dim: usize,
    /// Extras per step ([`RolloutPolicy::extras`]).
    pub extras_dim: usize,
    /// The observation each action was chosen from.
    pub obs: Vec<f64>,
    /// The actions as the policy returned them (the env got them clipped to its space).
    pub actions: Vec<f64>,
    /// The policy's extras.
    pub extras: Vec<f64>,
    /// Rewards.
    pub rewards: Vec<f64>,
    /// Terminated flags.
    pub terminated: Vec<bool>,
    /// Truncated flags.
    pub truncated: Vec<bool>,
    /// The last observation of each episode that ended at that entry.
    pub final_obs: Vec<Option<Vec<f64>>>,
    /// Each environment's observation after the last step (`num_envs × obs_dim`).
    pub last_obs: Vec<f64>,
    /// Episodes that ended, ordered by (step, environment).
    pub episodes: Vec<EpisodeEnd>,
}

impl Rollout {
    /// The flat index of step `t` of environment `env`.
    pub fn index(&self, t: usize, env: usize) -> usize {
        t * self.num_envs + env
    }

    /// An empty rollout of this shape, buffers sized for it.
    pub(crate) fn with_shape(
        num_envs: usize,
        n_steps: usize,
        obs_dim: usize,
        act_dim: usize,
        extras_dim: usize,
    ) -> Rollout {
        let n = num_envs * n_steps;
        Rollout {
            num_envs,
            n_steps,
            obs_dim,
            act_dim,
            extras_dim,
            obs: vec![0.0; n * obs_dim],
            actions: vec![0.0; n * act_dim],
            extras: vec![0.0; n * extras_dim],
            rewards: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            final_obs: vec![None; n],
            last_obs: vec![0.0; num_envs * obs_dim],
            episodes: Vec::new(),
        }
    }
}
