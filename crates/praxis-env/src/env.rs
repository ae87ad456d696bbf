//! The environment contract (Gymnasium's `Env`, typed).

use crate::{BoxSpace, EnvError, GoalEnv, Info, RgbImage};

/// The result of [`Env::step`].
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The observation after the action.
    pub obs: Vec<f64>,
    /// The reward of the transition.
    pub reward: f64,
    /// The episode ended in a terminal state of the task (collision, goal): do not bootstrap.
    pub terminated: bool,
    /// The episode was cut short from outside the task (time limit): bootstrap from `obs`.
    pub truncated: bool,
    /// Named extras: reward terms, distance, energy, collision, …
    pub info: Info,
}

/// How an environment renders (config key `render_mode`: `none` or `rgb_array`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RenderMode {
    /// No rendering.
    None,
    /// `render()` returns an RGB image.
    RgbArray,
}

impl RenderMode {
    /// The Gymnasium spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            RenderMode::None => "none",
            RenderMode::RgbArray => "rgb_array",
        }
    }
}

/// Static facts about an environment (Gymnasium's `metadata`).
#[derive(Debug, Clone, PartialEq)]
pub struct Metadata {
    /// Render modes supported.
    pub render_modes: Vec<RenderMode>,
    /// Frames per second of rendered episodes (1 / seconds per step).
    pub render_fps: f64,
}

/// Options of [`Env::reset`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ResetOptions {
    /// Place the target here instead of sampling it (tasks with a target).
    pub target: Option<[f64; 3]>,
    /// Start from this full joint vector instead of the rest pose (robot tasks).
    pub initial_joints: Option<Vec<f64>>,
    /// Start with these joint velocities of the enabled joints (robot tasks, dynamic mode).
    pub initial_velocities: Option<Vec<f64>>,
    /// Place the task's object here (its centre, world frame) instead of sampling it
    /// (tasks with an object).
    pub object: Option<[f64; 3]>,
    /// Place the task's second object here (Stack's `object2`).
    pub object2: Option<[f64; 3]>,
    /// The goal orientation, a unit quaternion (x, y, z, w), instead of sampling it (Flip).
    pub goal_quaternion: Option<[f64; 4]>,
}

/// A reinforcement-learning environment with Gymnasium's contract.
///
/// * `reset(Some(seed))` re-seeds the environment's random source; `reset(None)` continues
///   its stream, so a sequence of resets after one seeded reset is reproducible.
/// * `step` returns `terminated` for terminal states of the task and `truncated` for cuts
///   from outside (time limits are a wrapper, [`crate::wrappers::TimeLimit`]).
/// * Algorithms depend only on this trait.
pub trait Env: Send {
    /// Start a new episode.
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError>;
    /// Apply an action.
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError>;
    /// The action space.
    fn action_space(&self) -> &BoxSpace;
    /// The observation space.
    fn observation_space(&self) -> &BoxSpace;
    /// The action space, mutably (to seed its sampler).
    fn action_space_mut(&mut self) -> &mut BoxSpace;
    /// Bounds of the reward.
    fn reward_range(&self) -> (f64, f64) {
        (f64::NEG_INFINITY, f64::INFINITY)
    }
    /// Render modes and fps.
    fn metadata(&self) -> Metadata;
    /// Render the current state (in the mode chosen at creation).
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        Ok(None)
    }
    /// What the env shows now, named (the robot, targets, goals, objects, paths): what the
    /// ray caster draws and a viewer logs. `None` for an env with nothing to show.
    fn view(&mut self) -> Result<Option<crate::render::View<'_>>, EnvError> {
        Ok(None)
    }
    /// Release resources.
    fn close(&mut self) {}
    /// The registered id, e.g. `PandaTargetEnv-v0`.
    fn id(&self) -> &str;
    /// The goal-conditioned side, for envs whose observation is `observation`,
    /// `achieved_goal` and `desired_goal` ([`GoalEnv`]); wrappers pass it through.
    fn goal(&self) -> Option<&dyn GoalEnv> {
        None
    }
}

/// Check an action against a space's shape and finiteness.
pub fn check_action(space: &BoxSpace, action: &[f64]) -> Result<(), EnvError> {
    if action.len() != space.dim() {
        return Err(EnvError::ActionShape {
            expected: space.dim(),
            got: action.len(),
        });
    }
    if let Some((index, &value)) = action.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(EnvError::ActionNotFinite { index, value });
    }
    Ok(())
}

impl Env for Box<dyn Env> {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        (**self).reset(seed, options)
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        (**self).step(action)
    }
    fn action_space(&self) -> &BoxSpace {
        (**self).action_space()
    }
    fn observation_space(&self) -> &BoxSpace {
        (**self).observation_space()
    }
    fn action_space_mut(&mut self) -> &mut BoxSpace {
        (**self).action_space_mut()
    }
    fn reward_range(&self) -> (f64, f64) {
        (**self).reward_range()
    }
    fn metadata(&self) -> Metadata {
        (**self).metadata()
    }
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        (**self).render()
    }
    fn view(&mut self) -> Result<Option<crate::render::View<'_>>, EnvError> {
        (**self).view()
    }
    fn close(&mut self) {
        (**self).close()
    }
    fn id(&self) -> &str {
        (**self).id()
    }
    fn goal(&self) -> Option<&dyn GoalEnv> {
        (**self).goal()
    }
}
