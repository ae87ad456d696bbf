//! The pitching game of seed 000: cognition learning with a DBN System 1 and an
//! inertia-weight PSO System 2, on the simulated pitcher of
//! [`praxis_env::tasks::pitch`].
//!
//! * [`train`] — the cognition loop (Fig 1, 2, 7) on the training boards;
//! * [`test_targets`] — System 1 alone on the nine boards, finer grids or any targets;
//! * [`baselines`] — the comparisons beyond the paper;
//! * [`run_experiment`] — all of it, with the learning curves of Fig 11, the PSO curves of
//!   Fig 12, the hit map of Fig 13, CSVs and a Markdown summary in a run folder.

use std::path::PathBuf;

pub use self::cognition::{Practice, Training, train};
pub use self::config::PitchConfig;
pub use self::evaluation::{
    HitRule, PitchObserver, TestPitch, TestResult, board_targets, grid_targets, random_targets,
    read_targets, test_policy, test_policy_observed, test_targets,
};
pub use self::experiment::{ExperimentSummary, run_experiment, run_experiment_with};
pub use self::figures::{redraw, write_test};
pub use self::pitch_record::{PitchRecord, Stage};
pub use self::system1::{Experience, NetworkKind, System1};
pub use self::system2::{System2Episode, accepted, remember, system2};

pub mod baselines;
mod cognition;
mod config;
mod evaluation;
mod experiment;
mod figures;
mod pitch_record;
pub mod records;
mod stages;
mod system1;
mod system2;

/// Errors of the pitching experiment.
#[derive(Debug, thiserror::Error)]
pub enum PitchError {
    /// A configuration value out of range.
    #[error("invalid config {key} = '{value}': {why}")]
    Config {
        /// The key.
        key: &'static str,
        /// The value.
        value: String,
        /// What is wrong.
        why: String,
    },
    /// A saved model that cannot be loaded.
    #[error("{path}: {why}")]
    BadModel {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// A targets file that cannot be read.
    #[error("{path}:{line}: {why}")]
    BadTargets {
        /// The file.
        path: PathBuf,
        /// The line (1-based; 0 for the whole file).
        line: usize,
        /// What is wrong.
        why: String,
    },
    /// An error of the pitching world.
    #[error(transparent)]
    Env(#[from] praxis_env::EnvError),
    /// An error of the optimiser.
    #[error(transparent)]
    Optim(#[from] praxis_optim::OptimError),
    /// An error of the network.
    #[error(transparent)]
    Nn(#[from] praxis_nn::NnError),
    /// An error writing the report.
    #[error(transparent)]
    Report(#[from] praxis_report::ReportError),
    /// An error of the PPO comparison.
    #[error(transparent)]
    Ppo(#[from] Box<crate::ppo::PpoError>),
    /// An error of the SAC comparison.
    #[error(transparent)]
    OffPolicy(#[from] Box<crate::offpolicy::OffPolicyError>),
    /// A checkpoint that cannot be written or resumed from.
    #[error(transparent)]
    Checkpoint(#[from] crate::checkpoint_dir::CheckpointError),
    /// The experiment stopped at a flag after its checkpoint (resume it).
    #[error("{out}: interrupted; its checkpoint is saved")]
    Interrupted {
        /// The run folder.
        out: PathBuf,
    },
}

impl From<crate::ppo::PpoError> for PitchError {
    fn from(e: crate::ppo::PpoError) -> PitchError {
        PitchError::Ppo(Box::new(e))
    }
}

impl From<crate::offpolicy::OffPolicyError> for PitchError {
    fn from(e: crate::offpolicy::OffPolicyError) -> PitchError {
        PitchError::OffPolicy(Box::new(e))
    }
}
