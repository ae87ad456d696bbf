//! [`RerunRecorder`]: any env, logged to Rerun after every reset and step.

use praxis_env::{BoxSpace, Env, EnvError, GoalEnv, Info, Metadata, ResetOptions, RgbImage, Step};

use crate::{SceneLog, ViewerError};

/// An env wrapper that logs what the env shows ([`Env::view`]), the reward, `info`'s
/// numbers and, in `rgb_array` mode, the rendered frame, after every reset and step, on
/// the `step` timeline (one place per reset and step) and the `episode` timeline. The env's results pass through unchanged.
pub struct RerunRecorder<E: Env> {
    env: E,
    log: SceneLog,
    /// The next reset's or step's place on the `step` timeline.
    tick: i64,
    steps: i64,
    episode: i64,
}

fn wrapper_error(e: ViewerError) -> EnvError {
    EnvError::Wrapper {
        wrapper: "RerunRecorder",
        why: e.to_string(),
    }
}

impl<E: Env> RerunRecorder<E> {
    /// Wrap `env`, logging into `log`. Frames are logged when the env renders them (made
    /// with `render_mode = rgb_array`).
    pub fn new(env: E, log: SceneLog) -> RerunRecorder<E> {
        RerunRecorder {
            env,
            log,
            tick: 0,
            steps: 0,
            episode: -1,
        }
    }

    /// Write out what the stream holds ([`crate::finish`]): a recording's last bytes, or
    /// a viewer's last messages (waiting at most five seconds).
    pub fn finish(&self) -> Result<(), ViewerError> {
        crate::finish(self.log.recording())
    }

    /// The wrapped env.
    pub fn inner(&self) -> &E {
        &self.env
    }

    /// The log (its stream, to flush or to log more).
    pub fn log(&self) -> &SceneLog {
        &self.log
    }

    /// Steps logged so far (resets not counted).
    pub fn steps(&self) -> i64 {
        self.steps
    }

    /// Log the env's view and numbers at the next place of the `step` timeline (every
    /// reset and step has its own).
    fn record(&mut self, reward: Option<f64>, info: &Info) -> Result<(), EnvError> {
        self.log.set_time(self.tick, self.episode.max(0));
        self.tick += 1;
        if let Some(view) = self.env.view()? {
            self.log.log_view(&view).map_err(wrapper_error)?;
        }
        self.log.log_numbers(reward, info).map_err(wrapper_error)?;
        if let Some(image) = self.env.render()? {
            self.log.log_image(&image).map_err(wrapper_error)?;
        }
        Ok(())
    }
}

impl<E: Env> Env for RerunRecorder<E> {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        let (obs, info) = self.env.reset(seed, options)?;
        self.episode += 1;
        self.log.set_time(self.tick, self.episode);
        let text = match seed {
            Some(s) => format!("{}: episode {} (seed {s})", self.env.id(), self.episode),
            None => format!("{}: episode {}", self.env.id(), self.episode),
        };
        self.log.new_episode(&text).map_err(wrapper_error)?;
        self.record(None, &info)?;
        Ok((obs, info))
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let step = self.env.step(action)?;
        self.steps += 1;
        self.record(Some(step.reward), &step.info)?;
        Ok(step)
    }
    fn action_space(&self) -> &BoxSpace {
        self.env.action_space()
    }
    fn observation_space(&self) -> &BoxSpace {
        self.env.observation_space()
    }
    fn action_space_mut(&mut self) -> &mut BoxSpace {
        self.env.action_space_mut()
    }
    fn reward_range(&self) -> (f64, f64) {
        self.env.reward_range()
    }
    fn metadata(&self) -> Metadata {
        self.env.metadata()
    }
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        self.env.render()
    }
    fn view(&mut self) -> Result<Option<praxis_env::render::View<'_>>, EnvError> {
        self.env.view()
    }
    fn close(&mut self) {
        // `close` has no error to return: a caller that must know the recording is whole
        // calls `finish` first (the CLI does); this flush waits at most five seconds.
        let _ = self.finish();
        self.env.close()
    }
    fn id(&self) -> &str {
        self.env.id()
    }
    fn goal(&self) -> Option<&dyn GoalEnv> {
        self.env.goal()
    }
}
