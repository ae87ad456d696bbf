//! # praxis-learn
//!
//! The learners of praxis: [`blackbox`], the thesis's Algorithm 3.2 — the IK network's
//! weights adjusted by a gradient-free optimiser that only sees the simulated arm
//! (reset-based: FK and the collision check) as a black box; and [`dbn`], the pitching
//! paper's System 1 (RBMs by contrastive divergence, stacked, fine-tuned) with its ANN
//! baseline.
#![warn(missing_docs)]

pub mod blackbox;
pub mod dbn;
pub mod ik;
pub mod pitch;
pub mod ppo;
