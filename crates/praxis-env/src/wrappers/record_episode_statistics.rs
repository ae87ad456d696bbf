use super::forward_env;
use crate::{BoxSpace, Env, EnvError, Info, ResetOptions, Step};

/// Adds `episode_return`, `episode_length` (and `episode_energy` when the env reports
/// `energy`) to `info` on the step that ends an episode, as Gymnasium's
/// `RecordEpisodeStatistics`.
#[derive(Debug)]
pub struct RecordEpisodeStatistics<E> {
    env: E,
    ret: f64,
    len: usize,
    energy: f64,
}

impl<E: Env> RecordEpisodeStatistics<E> {
    /// Wrap `env`.
    pub fn new(env: E) -> Self {
        RecordEpisodeStatistics {
            env,
            ret: 0.0,
            len: 0,
            energy: 0.0,
        }
    }
}

impl<E: Env> Env for RecordEpisodeStatistics<E> {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        self.ret = 0.0;
        self.len = 0;
        self.energy = 0.0;
        self.env.reset(seed, options)
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let mut s = self.env.step(action)?;
        self.ret += s.reward;
        self.len += 1;
        self.energy += s.info.get_number("energy").unwrap_or(0.0);
        if s.terminated || s.truncated {
            s.info
                .number("episode_return", self.ret)
                .number("episode_length", self.len as f64)
                .number("episode_energy", self.energy);
        }
        Ok(s)
    }
    fn observation_space(&self) -> &BoxSpace {
        self.env.observation_space()
    }
    forward_env!();
}
