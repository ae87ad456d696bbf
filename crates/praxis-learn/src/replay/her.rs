//! Hindsight Experience Replay (Andrychowicz et al. 2017) with the `future` strategy, as
//! Stable-Baselines3's `HerReplayBuffer`: transitions are relabelled when sampled — a
//! fraction k/(k + 1) of each minibatch gets as its goal the achieved goal of a later step
//! of the same episode (uniform from the transition's own step to the episode's end), and
//! its reward is the env's `compute_reward` of the next achieved goal and that goal. Only
//! complete episodes are sampled.

use std::ops::Range;

use praxis_env::{GoalEnv, Info};
use rand::Rng;

use super::{Batch, ReplayBuffer, ReplayError};

/// Where the goals lie in a flat goal-conditioned observation.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalLayout {
    /// The achieved goal's entries.
    pub achieved: Range<usize>,
    /// The desired goal's entries.
    pub desired: Range<usize>,
}

impl GoalLayout {
    /// The layout of `env`'s observation dict.
    pub fn of(env: &dyn GoalEnv) -> Result<GoalLayout, ReplayError> {
        let d = env.observation_dict();
        match (d.range("achieved_goal"), d.range("desired_goal")) {
            (Some(achieved), Some(desired)) => Ok(GoalLayout { achieved, desired }),
            _ => Err(ReplayError::Config {
                key: "her",
                why: "the env's observation has no achieved_goal / desired_goal".into(),
            }),
        }
    }
}

/// A minibatch of `batch` complete-episode transitions, k/(k + 1) of them relabelled with
/// future achieved goals (`k` = `n_sampled_goal`, SB3's default 4).
pub fn sample_her(
    buffer: &ReplayBuffer,
    goal_env: &dyn GoalEnv,
    layout: &GoalLayout,
    k: usize,
    batch: usize,
    rng: &mut impl Rng,
) -> Result<Batch, ReplayError> {
    let picks = buffer.sample_complete(batch, rng)?;
    let her_ratio = 1.0 - 1.0 / (k as f64 + 1.0);
    let virtual_: Vec<bool> = (0..batch)
        .map(|_| rng.random::<f64>() < her_ratio)
        .collect();
    let mut b = buffer.gather(&picks);
    let d = buffer.obs_dim();
    let (rows, n) = (buffer.rows(), buffer.n_envs());
    let info = Info::new();
    for (i, (&slot, &relabel)) in picks.iter().zip(&virtual_).enumerate() {
        if !relabel {
            continue;
        }
        let (row, env) = (slot / n, slot % n);
        let (start, length) = (buffer.ep_start[slot], buffer.ep_length[slot]);
        let at = (row + rows - start) % rows;
        let future = rng.random_range(at..length);
        let future_slot = buffer.slot((start + future) % rows, env);
        let goal: Vec<f32> = buffer.next_obs_of(future_slot)[layout.achieved.clone()].to_vec();
        for o in [&mut b.obs, &mut b.next_obs] {
            o[i * d + layout.desired.start..i * d + layout.desired.end].copy_from_slice(&goal);
        }
        let achieved: Vec<f64> = b.next_obs
            [i * d + layout.achieved.start..i * d + layout.achieved.end]
            .iter()
            .map(|&x| x as f64)
            .collect();
        let desired: Vec<f64> = goal.iter().map(|&x| x as f64).collect();
        b.rewards[i] = goal_env.compute_reward(&achieved, &desired, &info) as f32;
    }
    Ok(b)
}
