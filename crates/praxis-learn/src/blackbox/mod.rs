//! Black-box optimisation of the IK network's weights (thesis §3.2, Algorithm 3.2).
//!
//! An episode is `targets_per_episode` reachable targets; every member of a generation is
//! scored on the same episode (common random numbers). A member's loss is the mean, over
//! the episode, of the distance between target and gripper, or `crash_penalty` when the
//! commanded pose hits the floor or the arm itself.

pub use self::config::{BlackboxConfig, OptimizerKind};
pub use self::distributed::{EsGeneration, EsReplica, EsWorkers, LocalWorkers, worker_pairs};
pub use self::objective::IkObjective;
pub use self::train::{
    CHECKPOINT_GENERATIONS, GenerationMetrics, TrainReport, ValidationRecord, train,
    train_distributed, train_with,
};
pub use crate::ik::{Accuracy, IkController, evaluate, sample_targets};

mod config;
pub mod distributed;
mod objective;
mod progress;
mod search;
mod train;

/// Errors of black-box training and evaluation (those of the IK learners).
pub type BlackboxError = crate::ik::IkLearnError;
