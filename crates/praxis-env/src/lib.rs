//! # praxis-env
//!
//! The Gymnasium environment contract in Rust ([`Env`], [`Step`], [`BoxSpace`] with its
//! own seeded sampler, [`Info`] with reward terms by name), wrappers (time limit, action
//! clipping, episode statistics, observation normalisation), a registry of versioned ids
//! ([`make`]), a parallel [`VectorEnv`] with the on-policy [`VectorEnv::rollout`],
//! [`replay`] (an env driven by given actions), throughput measurements, and
//! the goal-conditioned contract ([`GoalEnv`], [`DictSpace`]), and the tasks:
//! `PandaEnv-v0`, `PandaTargetEnv-v0` (thesis §2.3, with reset-based simulation §2.5),
//! `PandaReach-v0` (panda-gym's PandaReachDense-v3, flat observations), panda-gym's
//! goal-conditioned Reach, Push and Slide in their four variants
//! ([`tasks::panda_gym`]: `PandaPush-v3` …), the smoke-test `PointReach-v0`, and the
//! pitching world of seed 000 ([`tasks::pitch`]).
//!
//! ```
//! use praxis_env::{make, Env, ResetOptions};
//! let mut env = make("PointReach-v0", &[]).unwrap();
//! let (obs, _) = env.reset(Some(0), &ResetOptions::default()).unwrap();
//! assert_eq!(obs.len(), 4);
//! let step = env.step(&[1.0, 0.0]).unwrap();
//! assert!(step.reward <= 0.0);
//! ```
#![warn(missing_docs)]

pub use self::config_value::{ConfigValue, Settings, read_config, text_settings};
pub use self::env::{Env, Metadata, RenderMode, ResetOptions, Step, check_action};
pub use self::error::EnvError;
pub use self::goal_env::{GOAL_KEYS, GoalEnv, goal_rows};
pub use self::image::RgbImage;
pub use self::info::{Info, InfoValue};
pub use self::mt19937::PythonRandom;
pub use self::registry::{
    EntryPoint, EnvSpec, REGISTRY, make, make_unwrapped, make_with, parse_pairs, spec,
};
pub use self::replay::{Transition, TransitionKind, replay};
pub use self::rollout::{EpisodeEnd, Rollout, RolloutPolicy};
pub use self::schedule::Schedule;
pub use self::spaces::{BoxSpace, DictSpace};
pub use self::vector_env::{AutoresetMode, VectorEnv, VectorStep};

mod config_value;
mod env;
mod error;
mod goal_env;
mod image;
mod info;
mod mt19937;
mod registry;
pub mod render;
mod replay;
mod rollout;
mod schedule;
pub mod seeding;
pub mod spaces;
pub mod tasks;
pub mod throughput;
mod vector_env;
pub mod wrappers;
