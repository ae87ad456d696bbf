use super::forward_env;
use crate::{BoxSpace, Env, EnvError, Info, ResetOptions, Step};

/// Truncates episodes after `max_episode_steps` steps (`truncated = true`), as Gymnasium
/// 1.x's `TimeLimit` (which, like this one, adds no info key).
#[derive(Debug)]
pub struct TimeLimit<E> {
    env: E,
    max_episode_steps: usize,
    elapsed: usize,
}

impl<E: Env> TimeLimit<E> {
    /// Wrap `env`.
    pub fn new(env: E, max_episode_steps: usize) -> Self {
        TimeLimit {
            env,
            max_episode_steps,
            elapsed: 0,
        }
    }
    /// The limit.
    pub fn max_episode_steps(&self) -> usize {
        self.max_episode_steps
    }
    /// The wrapped env.
    pub fn inner(&self) -> &E {
        &self.env
    }
}

impl<E: Env> Env for TimeLimit<E> {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        self.elapsed = 0;
        self.env.reset(seed, options)
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let mut s = self.env.step(action)?;
        self.elapsed += 1;
        if self.elapsed >= self.max_episode_steps && !s.terminated {
            s.truncated = true;
        }
        Ok(s)
    }
    fn observation_space(&self) -> &BoxSpace {
        self.env.observation_space()
    }
    forward_env!();
}
