//! # praxis-learn
//!
//! The learners of praxis. So far: [`blackbox`], the thesis's Algorithm 3.2 — the IK
//! network's weights adjusted by a gradient-free optimiser that only sees the simulated
//! arm (reset-based: FK and the collision check) as a black box.
#![warn(missing_docs)]

pub mod blackbox;
