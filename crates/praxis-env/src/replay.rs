//! Driving an environment with given actions and recording every state it passes through.

use crate::{Env, EnvError, Info, ResetOptions};

/// What produced a [`Transition`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TransitionKind {
    /// `reset` (the first one seeded, later ones continuing the stream).
    Reset,
    /// `step` with the action of this row.
    Step,
}

/// One `reset` or `step` of a replay.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// Reset or step.
    pub kind: TransitionKind,
    /// Index of the action applied (steps), or of the next action (resets).
    pub action_index: usize,
    /// The observation returned.
    pub obs: Vec<f64>,
    /// The reward (0 for resets).
    pub reward: f64,
    /// Terminated flag (false for resets).
    pub terminated: bool,
    /// Truncated flag (false for resets).
    pub truncated: bool,
    /// The info returned.
    pub info: Info,
}

/// Reset `env` with `seed`, then apply `actions` in order; an episode that ends is reset
/// (unseeded, continuing the stream) before the next action. Returns every reset and step.
pub fn replay(
    env: &mut dyn Env,
    seed: Option<u64>,
    actions: &[Vec<f64>],
) -> Result<Vec<Transition>, EnvError> {
    let mut out = Vec::with_capacity(actions.len() + 1);
    let reset = |env: &mut dyn Env, seed, index| -> Result<Transition, EnvError> {
        let (obs, info) = env.reset(seed, &ResetOptions::default())?;
        Ok(Transition {
            kind: TransitionKind::Reset,
            action_index: index,
            obs,
            reward: 0.0,
            terminated: false,
            truncated: false,
            info,
        })
    };
    out.push(reset(env, seed, 0)?);
    for (i, a) in actions.iter().enumerate() {
        let s = env.step(a)?;
        let done = s.terminated || s.truncated;
        out.push(Transition {
            kind: TransitionKind::Step,
            action_index: i,
            obs: s.obs,
            reward: s.reward,
            terminated: s.terminated,
            truncated: s.truncated,
            info: s.info,
        });
        if done && i + 1 < actions.len() {
            out.push(reset(env, None, i + 1)?);
        }
    }
    Ok(out)
}
