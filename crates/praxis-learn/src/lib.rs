//! # praxis-learn
//!
//! The learners of praxis:
//!
//! - [`ik`]: the IK controller every IK learner trains (target → joints), supervised IK
//!   (thesis §3.1: joint or task-space loss), evaluation through FK, cognition learning on
//!   the arm;
//! - [`blackbox`]: the thesis's Algorithm 3.2 — the IK network's weights adjusted by a
//!   gradient-free optimiser that only sees the simulated arm (reset-based: FK and the
//!   collision check) as a black box;
//! - [`ppo`]: PPO (thesis §3.3) on any env of the registry, through the env contract only;
//! - [`offpolicy`]: SAC, TD3 and TQC (+ HER) on any env of the registry;
//! - [`replay`]: the off-policy learners' replay buffer and Hindsight Experience Replay;
//! - [`dbn`]: the pitching paper's System 1 (RBMs by contrastive divergence, stacked,
//!   fine-tuned) with its ANN baseline;
//! - [`pitch`]: the pitching paper's cognition loop (System 1 + the PSO as System 2), its
//!   tests, baselines (PPO on `Pitch-v0` among them) and run folder;
//! - [`cognition`]: the cognition loop over any task (System 1 proposes, System 2 corrects
//!   a miss, System 1 is retrained on the accepted corrections), used by the pitching game
//!   and by cognition learning on the arm (`ik::cognition`);
//! - [`benchmark`]: the thesis's comparison — every learner per DoF set on the same
//!   held-out targets, with its report and the thesis's findings checked; its
//!   supervised-only grid on DoF sets growing one joint at a time is the morphology
//!   benchmark of §3.1.5.
//!
//! Shared by all of them: [`TrainControl`] (how a run takes its folder — new, overwrite,
//! resume — and the stop flag), [`checkpoint_dir`] (the one checkpoint format: written
//! whole, verified, resumed from the latest) and [`salts`] (the named seed offsets).
//!
//! Every learner's hyperparameters are one struct deriving serde and `clap::Args`: the
//! library's config, the binary's flags and the run's `config.txt`; its metrics are serde
//! row types (`ppo::UpdateMetrics`, `ik::supervised::EpochMetrics`, …).
#![warn(missing_docs)]

pub mod benchmark;
pub mod blackbox;
pub mod checkpoint_dir;
pub mod cognition;
pub mod dbn;
pub mod ik;
pub mod offpolicy;
pub mod pitch;
pub mod ppo;
pub mod replay;
pub mod salts;
mod train_control;

pub use train_control::{RunMode, TrainControl};
