//! Proximal policy optimisation for reaching (thesis §3.3): a Gaussian actor and a critic
//! on praxis-nn, trained on any [`praxis_env::Env`] through the vector env.
//!
//! - [`PpoConfig`]: every hyperparameter (Table 3.1 defaults); [`Preset`]: the thesis's
//!   trials of Table 3.2 and the smoke-test task.
//! - [`train`]: the algorithm, top to bottom, with run folder and exact resume.
//! - [`evaluate`]: success rate, final distance and energy of the deterministic policy.
//! - [`gae`] and [`loss`]: the pieces the tests check by hand and by finite differences.

pub use self::config::{PpoConfig, Preset};
pub use self::evaluate::{Evaluation, evaluate, evaluate_targets};
pub use self::policy::{ActorCritic, POLICY_META, PolicyMeta};
pub use self::records::{EpisodeRecord, UpdateMetrics};
pub use self::train::{CHECKPOINT_EVERY, PpoReport, make_envs, train, train_with};

mod checkpoint;
mod config;
mod evaluate;
pub mod gae;
pub mod loss;
mod policy;
mod records;
mod train;

/// Errors of PPO.
#[derive(Debug, thiserror::Error)]
pub enum PpoError {
    /// A bad hyperparameter.
    #[error("invalid {field}: {why}")]
    Config {
        /// The field.
        field: &'static str,
        /// What is wrong.
        why: String,
    },
    /// A saved policy or checkpoint is malformed.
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
