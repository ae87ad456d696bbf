//! Black-box optimisation of the IK network's weights (thesis §3.2, Algorithm 3.2).
//!
//! An episode is `targets_per_episode` reachable targets; every member of a generation is
//! scored on the same episode (common random numbers). A member's loss is the mean, over
//! the episode, of the distance between target and gripper, or `crash_penalty` when the
//! commanded pose hits the floor or the arm itself.

pub use self::config::{BlackboxConfig, OptimizerKind};
pub use self::controller::IkController;
pub use self::evaluation::{Accuracy, evaluate};
pub use self::objective::IkObjective;
pub use self::train::{TrainReport, sample_targets, train};

mod config;
mod controller;
mod evaluation;
mod objective;
mod train;

/// Errors of black-box training and evaluation.
#[derive(Debug, thiserror::Error)]
pub enum BlackboxError {
    /// A bad configuration value.
    #[error("invalid {field}: {why}")]
    Config {
        /// The field.
        field: &'static str,
        /// What is wrong.
        why: String,
    },
    /// No reachable target could be found for the enabled joints.
    #[error("no collision-free reachable target found for DoF {dof}")]
    NoTargets {
        /// The enabled joints.
        dof: String,
    },
    /// A saved controller is malformed.
    #[error("{path}: {why}")]
    BadModel {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong.
        why: String,
    },
    /// Robot model errors.
    #[error(transparent)]
    Model(Box<praxis_robot::ModelError>),
    /// Joint look-ups.
    #[error(transparent)]
    Lookup(#[from] praxis_robot::LookupError),
    /// Network errors.
    #[error(transparent)]
    Nn(#[from] praxis_nn::NnError),
    /// Optimiser errors.
    #[error(transparent)]
    Optim(#[from] praxis_optim::OptimError),
    /// Report errors.
    #[error(transparent)]
    Report(#[from] praxis_report::ReportError),
}

impl From<praxis_robot::ModelError> for BlackboxError {
    fn from(e: praxis_robot::ModelError) -> Self {
        BlackboxError::Model(Box::new(e))
    }
}
