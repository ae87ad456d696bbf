//! The off-policy learners — SAC, TD3 and TQC — with a replay buffer and Hindsight
//! Experience Replay, on any [`praxis_env::Env`] through the vector env (HER on any
//! [`praxis_env::GoalEnv`]). Each update rule reads top to bottom in its own file:
//!
//! - [`OffPolicyConfig`]: every hyperparameter of the three (the CLI's flags and
//!   `config.txt`), [`OffPolicyPreset`]: the smoke tests and RL Zoo's Panda recipes;
//! - `sac.rs`, `td3.rs`, `tqc.rs`: one gradient step each, in Stable-Baselines3's order;
//! - [`train`]: collection, the replay buffer, the updates, evaluation, records,
//!   checkpoints (the replay buffer included) and exact resume;
//! - [`OffPolicyPolicy`]: the trained actor with its normaliser, saved and evaluated;
//! - [`Normalizer`]: `VecNormalize`'s running observation and reward normalisation;
//! - [`ComparedRun`], [`write_comparison`]: runs side by side against all env steps and
//!   training seconds (`praxis rl compare`);
//! - `guide.rs`: System 2 guiding the agent (`system2`): a PSO over a failed episode's
//!   actions whose solved reruns are replayed from a buffer of their own.

pub use self::comparison::{ComparedRound, ComparedRun, first_at, write_comparison};
pub use self::config::{Algo, OffPolicyConfig, OffPolicyPreset};
pub use self::networks::{Networks, Optimisers};
pub use self::normalizer::{Normalizer, RunningMeanStd};
pub use self::policy::{OffPolicyPolicy, POLICY_FILE};
pub use self::records::{OffPolicyEpisode, RoundMetrics};
pub use self::steps::{Losses, Minibatch, Scratch};
pub use self::train::{Evaluation, OffPolicyReport, evaluate, gradient_step, train, train_with};

mod checkpoint;
mod comparison;
mod config;
mod guide;
mod networks;
mod normalizer;
mod policy;
mod records;
mod sac;
mod steps;
mod td3;
mod tqc;
mod train;

/// Errors of the off-policy learners.
#[derive(Debug, thiserror::Error)]
pub enum OffPolicyError {
    /// A bad hyperparameter, named.
    #[error("invalid {key}: {why}")]
    Config {
        /// The setting.
        key: &'static str,
        /// What is wrong.
        why: String,
    },
    /// A saved policy or checkpoint that cannot be used.
    #[error("{path}: {why}")]
    BadPolicy {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong.
        why: String,
    },
    /// The environment failed.
    #[error(transparent)]
    Env(#[from] praxis_env::EnvError),
    /// Network errors.
    #[error(transparent)]
    Nn(#[from] praxis_nn::NnError),
    /// Report errors.
    #[error(transparent)]
    Report(#[from] praxis_report::ReportError),
    /// System 2's search.
    #[error(transparent)]
    Optim(#[from] praxis_optim::OptimError),
    /// The replay buffer.
    #[error(transparent)]
    Replay(#[from] crate::replay::ReplayError),
    /// A checkpoint folder that cannot be written or verified.
    #[error(transparent)]
    Checkpoint(#[from] crate::checkpoint_dir::CheckpointError),
    /// Writing a recording failed.
    #[error("recording: {0}")]
    Io(#[from] std::io::Error),
    /// The run was stopped (`TrainControl::stop`) after writing its checkpoint.
    #[error("interrupted: the run in {out} continues with --resume")]
    Interrupted {
        /// The run folder.
        out: std::path::PathBuf,
    },
}
