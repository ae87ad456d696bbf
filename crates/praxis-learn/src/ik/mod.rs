//! Inverse kinematics by a network (thesis §3.1–3.2): the controller every IK learner
//! trains — a target (x, y, z) → a 3 → 256 → 128 → n MLP → joint values — and how it is
//! scored on held-out reachable targets.
//!
//! - [`IkController`]: input normalisation, the network, the [`OutputMap`] to joint values;
//!   saved as safetensors + `config.json` + `controller.txt`.
//! - [`supervised`]: §3.1, regression on a generated dataset (plain or efficient), and the
//!   task-space loss through differentiable FK that removes the one-to-many ambiguity.
//! - [`evaluate`] / [`Accuracy`]: error through FK and the collision check (mean, median,
//!   95th percentile, MSE of Eq 3.1, crash rate); [`numeric_ik`] scores the numeric IK
//!   solver on the same targets.
//!
//! - [`cognition`]: seed 000's cognition learning on the arm (System 1 this network,
//!   System 2 the PSO over the joints, every reach counted).
//!
//! The black-box learner ([`crate::blackbox`]) trains the same controller.

pub use self::accuracy::{Accuracy, PoseErrors, evaluate};
pub use self::controller::{IkController, OutputMap, TARGET_HIGH, TARGET_LOW};
pub use self::numeric::{NumericIkReport, numeric_ik};
pub use self::targets::{TargetStream, sample_targets};

mod accuracy;
pub mod cognition;
mod controller;
mod numeric;
pub mod supervised;
mod targets;
mod task_space;
pub mod throughput;

/// Errors of the IK learners.
#[derive(Debug, thiserror::Error)]
pub enum IkLearnError {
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
    /// A dataset does not fit the robot or the learner.
    #[error("{path}: {why}")]
    BadDataset {
        /// The dataset file.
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
    /// A checkpoint folder that cannot be written or verified.
    #[error(transparent)]
    Checkpoint(#[from] crate::checkpoint_dir::CheckpointError),
    /// The workers of a distributed evolution strategy failed (`blackbox::EsWorkers`).
    #[error("distributed ES workers: {0}")]
    Workers(String),
    /// Training stopped at a signal after writing its checkpoint (resume it).
    #[error("{out}: interrupted; its checkpoint is saved")]
    Interrupted {
        /// The run folder.
        out: std::path::PathBuf,
    },
    /// Dataset errors.
    #[error(transparent)]
    Data(#[from] praxis_data::DataError),
}

impl From<praxis_robot::ModelError> for IkLearnError {
    fn from(e: praxis_robot::ModelError) -> Self {
        IkLearnError::Model(Box::new(e))
    }
}
