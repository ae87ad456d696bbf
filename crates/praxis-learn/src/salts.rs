//! The offsets every derived seed of the IK learners adds to the run's seed, named once, so
//! that the same stream means the same thing in every learner (the benchmark's cells and
//! `ik eval` score on the same held-out targets because they share
//! [`HELD_OUT_TARGETS`]). Changing one changes the published figures.

/// The held-out targets a trained IK network is scored on (`ik train`, `blackbox train`,
/// `ik cognition`; `ik eval --seed` draws the same set from the same seed).
pub const HELD_OUT_TARGETS: u64 = 1_000_003;
/// The black-box learner's fixed validation set (its learning curve).
pub const BLACKBOX_VALIDATION: u64 = 7;
/// Cognition learning's training targets.
pub const COGNITION_TARGETS: u64 = 11;
/// The energy dataset beside a plain one (input of the efficient dataset: the benchmark's
/// efficient cells).
pub const ENERGY_DATASET: u64 = 1000;
