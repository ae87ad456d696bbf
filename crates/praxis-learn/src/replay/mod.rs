//! The off-policy learners' memory: a [`ReplayBuffer`] over the vector env's steps and
//! Hindsight Experience Replay's relabelling when sampled ([`sample_her`]), over the
//! goal-conditioned contract of `praxis_env::GoalEnv`.

pub use self::her::{GoalLayout, sample_her};
pub use self::replay_buffer::{Batch, ReplayBuffer};

mod her;
mod replay_buffer;

/// What can go wrong with a replay buffer.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// A setting that cannot work, named.
    #[error("replay buffer: {key}: {why}")]
    Config {
        /// The setting.
        key: &'static str,
        /// Why.
        why: String,
    },
    /// A step's arrays of the wrong length.
    #[error("replay buffer: {what}: expected {expected} values, got {got}")]
    Shape {
        /// Which array.
        what: &'static str,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A saved buffer that cannot be read back.
    #[error("replay buffer file: {0}")]
    BadFile(String),
    /// Sampled before a (complete) transition was stored.
    #[error("replay buffer: nothing to sample yet")]
    Empty,
}
