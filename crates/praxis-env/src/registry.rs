//! Versioned environment ids and `make` (Gymnasium's registry).

use crate::tasks::{PandaConfig, PandaEnv, PandaReach, PandaReachConfig, PointReach};
use crate::wrappers::TimeLimit;
use crate::{Env, EnvError};

/// A registered environment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvSpec {
    /// The versioned id, e.g. `PandaTargetEnv-v0`.
    pub id: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// The time limit `make` wraps it in (`None`: no limit).
    pub max_episode_steps: Option<usize>,
}

/// Every registered environment.
pub const REGISTRY: &[EnvSpec] = &[
    EnvSpec {
        id: "PandaEnv-v0",
        description: "Franka Panda on the ground; obs (θ, τ) of the enabled joints; reward lift (Eq 3.16)",
        max_episode_steps: Some(100),
    },
    EnvSpec {
        id: "PandaTargetEnv-v0",
        description: "PandaEnv with a target sphere; obs (θ, τ, target); rewards Eq 3.16/3.18/3.19",
        max_episode_steps: Some(100),
    },
    EnvSpec {
        id: "PandaReach-v0",
        description: "panda-gym's PandaReachDense-v3 step for step: end-effector moves, reward -d, success at 5 cm",
        max_episode_steps: Some(50),
    },
    EnvSpec {
        id: "Pitch-v0",
        description: "seed 000's pitching world: one pitch per episode; obs the target board, action the 4 motor parameters, reward Eq 9",
        max_episode_steps: None,
    },
    EnvSpec {
        id: "PointReach-v0",
        description: "a point moving to a goal in the plane: the fast smoke-test env",
        max_episode_steps: Some(50),
    },
];

/// The spec of an id.
pub fn spec(id: &str) -> Result<&'static EnvSpec, EnvError> {
    REGISTRY
        .iter()
        .find(|s| s.id == id)
        .ok_or_else(|| EnvError::UnknownEnv {
            id: id.to_owned(),
            known: REGISTRY.iter().map(|s| s.id).collect::<Vec<_>>().join(", "),
        })
}

/// Create an environment by id from `key=value` config pairs, wrapped in its time limit
/// (`max_episode_steps=N` overrides it; `0` removes it).
pub fn make(id: &str, config: &[(String, String)]) -> Result<Box<dyn Env>, EnvError> {
    let spec = spec(id)?;
    let mut limit = spec.max_episode_steps;
    let mut rest = Vec::new();
    for (k, v) in config {
        if k == "max_episode_steps" {
            let n: usize = v.parse().map_err(|_| EnvError::BadConfigValue {
                env: id.to_owned(),
                key: k.clone(),
                value: v.clone(),
                why: "expected a non-negative integer".into(),
            })?;
            limit = (n > 0).then_some(n);
        } else {
            rest.push((k.as_str(), v.as_str()));
        }
    }
    let env: Box<dyn Env> = match id {
        "PandaEnv-v0" | "PandaTargetEnv-v0" => {
            let mut c = PandaConfig {
                with_target: id == "PandaTargetEnv-v0",
                ..Default::default()
            };
            if id == "PandaEnv-v0" {
                c.reward = crate::tasks::Reward::Lift { w_max: 1.0, k: 1.0 };
            }
            for (k, v) in rest {
                c.set(id, k, v)?;
            }
            Box::new(PandaEnv::new(id, c)?)
        }
        "PandaReach-v0" => {
            let mut c = PandaReachConfig::default();
            for (k, v) in rest {
                c.set(id, k, v)?;
            }
            Box::new(PandaReach::with_config(c)?)
        }
        "Pitch-v0" => {
            let mut c = crate::tasks::pitch::PitchEnvConfig::default();
            for (k, v) in rest {
                c.set(id, k, v)?;
            }
            Box::new(crate::tasks::pitch::PitchEnv::new(c)?)
        }
        other => {
            if let Some((k, _)) = rest.first() {
                return Err(EnvError::UnknownConfigKey {
                    env: id.to_owned(),
                    key: (*k).to_owned(),
                    known: "max_episode_steps".into(),
                });
            }
            debug_assert_eq!(other, "PointReach-v0");
            Box::new(PointReach::new())
        }
    };
    Ok(match limit {
        Some(n) => Box::new(TimeLimit::new(env, n)),
        None => env,
    })
}

/// Parse `key=value` strings (as the CLI's `--config`) into pairs.
pub fn parse_pairs<S: AsRef<str>>(items: &[S]) -> Result<Vec<(String, String)>, EnvError> {
    items
        .iter()
        .map(|s| {
            let s = s.as_ref();
            s.split_once('=')
                .map(|(k, v)| (k.trim().to_owned(), v.trim().to_owned()))
                .ok_or_else(|| EnvError::BadConfigValue {
                    env: "config".into(),
                    key: s.to_owned(),
                    value: String::new(),
                    why: "expected key=value".into(),
                })
        })
        .collect()
}
