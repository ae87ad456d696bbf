//! Wrappers: behaviour layered on any [`crate::Env`] instead of written into env code.

pub use self::clip_action::ClipAction;
pub use self::normalize_observation::NormalizeObservation;
pub use self::record_episode_statistics::RecordEpisodeStatistics;
pub use self::time_limit::TimeLimit;

mod clip_action;
mod normalize_observation;
mod record_episode_statistics;
mod time_limit;

/// Forward the parts of [`crate::Env`] a wrapper does not change.
macro_rules! forward_env {
    () => {
        fn action_space(&self) -> &crate::BoxSpace {
            self.env.action_space()
        }
        fn action_space_mut(&mut self) -> &mut crate::BoxSpace {
            self.env.action_space_mut()
        }
        fn reward_range(&self) -> (f64, f64) {
            self.env.reward_range()
        }
        fn metadata(&self) -> crate::Metadata {
            self.env.metadata()
        }
        fn render(&mut self) -> Result<Option<crate::RgbImage>, crate::EnvError> {
            self.env.render()
        }
        fn view(&mut self) -> Result<Option<crate::render::View<'_>>, crate::EnvError> {
            self.env.view()
        }
        fn close(&mut self) {
            self.env.close()
        }
        fn id(&self) -> &str {
            self.env.id()
        }
        fn goal(&self) -> Option<&dyn crate::GoalEnv> {
            self.env.goal()
        }
    };
}
pub(crate) use forward_env;
