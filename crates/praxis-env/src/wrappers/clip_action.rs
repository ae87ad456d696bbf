use super::forward_env;
use crate::{BoxSpace, Env, EnvError, Info, ResetOptions, Step};

/// Clips actions into the action space before passing them on (NaN is still an error).
#[derive(Debug)]
pub struct ClipAction<E> {
    env: E,
}

impl<E: Env> ClipAction<E> {
    /// Wrap `env`.
    pub fn new(env: E) -> Self {
        ClipAction { env }
    }
}

impl<E: Env> Env for ClipAction<E> {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        self.env.reset(seed, options)
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        crate::env::check_action(self.env.action_space(), action)?;
        let clipped = self.env.action_space().clip(action);
        self.env.step(&clipped)
    }
    fn observation_space(&self) -> &BoxSpace {
        self.env.observation_space()
    }
    forward_env!();
}
