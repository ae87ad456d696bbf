//! [`GoalEnv`]: the goal-conditioned contract of gymnasium-robotics' `GoalEnv`, which
//! Hindsight Experience Replay needs: observations made of `observation`,
//! `achieved_goal` and `desired_goal`, and the reward, termination and truncation as
//! functions of an achieved and a desired goal, so that a transition can be scored again
//! for another goal.

use crate::{DictSpace, EnvError, Info, ResetOptions};

/// Names of the three parts of a goal-conditioned observation, in the order an env's flat
/// observation holds them.
pub const GOAL_KEYS: [&str; 3] = ["observation", "achieved_goal", "desired_goal"];

/// The goal-conditioned side of an env (see the module documentation). Its flat
/// observation ([`crate::Env::reset`], [`crate::Env::step`]) is `observation`,
/// `achieved_goal` and `desired_goal` end to end, as [`GoalEnv::observation_dict`] lays
/// out.
pub trait GoalEnv {
    /// The Dict observation space: [`GOAL_KEYS`] in order.
    fn observation_dict(&self) -> &DictSpace;
    /// The reward of reaching `achieved` when `desired` was the goal (the env's own
    /// reward, whatever its other inputs).
    fn compute_reward(&self, achieved: &[f64], desired: &[f64], info: &Info) -> f64;
    /// Whether reaching `achieved` ends the episode when `desired` is the goal.
    fn compute_terminated(&self, achieved: &[f64], desired: &[f64], info: &Info) -> bool;
    /// Whether the episode is cut short for these goals (time limits are a wrapper's:
    /// `false` by default).
    fn compute_truncated(&self, _achieved: &[f64], _desired: &[f64], _info: &Info) -> bool {
        false
    }

    /// The reset options that start an episode as the one whose first observation (the
    /// flat one `reset` returned) is `first` started: its goal, and its objects where the
    /// observation shows them, so that a search can run that episode again in the
    /// resettable simulator (System 2 guiding an off-policy learner). `None` (the
    /// default): the observation does not determine the start.
    fn start_options(&self, first: &[f64]) -> Option<ResetOptions> {
        let _ = first;
        None
    }

    /// [`GoalEnv::compute_reward`] for many goal pairs: `achieved` and `desired` hold one
    /// goal per row (k × goal length), `out` one reward per row.
    fn compute_rewards(
        &self,
        achieved: &[f64],
        desired: &[f64],
        out: &mut [f64],
    ) -> Result<(), EnvError> {
        let g = goal_rows(self.observation_dict(), achieved, desired, out.len())?;
        let info = Info::new();
        for (i, r) in out.iter_mut().enumerate() {
            let rows = i * g..(i + 1) * g;
            *r = self.compute_reward(&achieved[rows.clone()], &desired[rows], &info);
        }
        Ok(())
    }
}

/// The goal length, after checking that `achieved` and `desired` hold `rows` goals each.
pub fn goal_rows(
    space: &DictSpace,
    achieved: &[f64],
    desired: &[f64],
    rows: usize,
) -> Result<usize, EnvError> {
    let g = space.get("achieved_goal").map_or(0, |s| s.dim());
    for (what, x) in [("achieved_goal", achieved), ("desired_goal", desired)] {
        if x.len() != rows * g {
            return Err(EnvError::GoalShape {
                what,
                expected: rows * g,
                got: x.len(),
            });
        }
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(EnvError::GoalNotFinite { what, index, value });
        }
    }
    Ok(g)
}
