//! Versioned environment ids and `make` (Gymnasium's registry).

use crate::config_value::{ConfigValue, read_config, text_settings};
use crate::tasks::panda_gym::parse_task_id;
use crate::tasks::pitch::{PitchEnv, PitchEnvConfig, Pitcher};
use crate::tasks::{
    PandaConfig, PandaEnv, PandaReach, PandaReachConfig, PandaTask, PandaTaskConfig, PointReach,
};
use crate::wrappers::TimeLimit;
use crate::{Env, EnvError, RenderMode};

/// An env's constructor: the env, without its time limit, from its settings.
pub type EntryPoint = fn(&[(String, ConfigValue)]) -> Result<Box<dyn Env>, EnvError>;

/// A registered environment: its id, what it is, its time limit and its constructor.
#[derive(Debug, Clone, Copy)]
pub struct EnvSpec {
    /// The versioned id, e.g. `PandaTargetEnv-v0`.
    pub id: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// The time limit `make` wraps it in (`None`: no limit).
    pub max_episode_steps: Option<usize>,
    /// The render modes it supports (besides none).
    pub render_modes: &'static [RenderMode],
    /// Frames per second of its rendered episodes with the default config (Gymnasium's
    /// `metadata["render_fps"]`; a config that changes the step's duration changes it).
    pub render_fps: f64,
    /// Build the env, without its time limit, from its settings (its config struct's keys,
    /// read by [`read_config`]).
    pub entry_point: EntryPoint,
}

fn panda_env(
    id: &str,
    with_target: bool,
    settings: &[(String, ConfigValue)],
) -> Result<Box<dyn Env>, EnvError> {
    let config = PandaConfig {
        with_target,
        ..read_config(id, settings)?
    };
    Ok(Box::new(PandaEnv::new(id, config)?))
}

fn panda_task(id: &str, settings: &[(String, ConfigValue)]) -> Result<Box<dyn Env>, EnvError> {
    let (kind, control, reward) = parse_task_id(id).ok_or_else(|| EnvError::UnknownEnv {
        id: id.to_owned(),
        known: "the panda-gym task ids".into(),
    })?;
    let config: PandaTaskConfig = read_config(id, settings)?;
    Ok(Box::new(PandaTask::new(kind, control, reward, config)?))
}

/// The spec of one panda-gym task id, with panda-gym's time limit (50; Stack 100).
macro_rules! panda_task_spec {
    ($id:literal, $limit:literal, $what:literal) => {
        EnvSpec {
            id: $id,
            description: $what,
            max_episode_steps: Some($limit),
            render_modes: &[RenderMode::RgbArray],
            render_fps: 25.0,
            entry_point: |s| panda_task($id, s),
        }
    };
}

/// Every registered environment.
pub const REGISTRY: &[EnvSpec] = &[
    EnvSpec {
        id: "PandaEnv-v0",
        description: "Franka Panda on the ground; obs (θ, τ) of the enabled joints; reward lift (Eq 3.16)",
        max_episode_steps: Some(100),
        render_modes: &[RenderMode::RgbArray],
        render_fps: 24.0,
        entry_point: |s| panda_env("PandaEnv-v0", false, s),
    },
    EnvSpec {
        id: "PandaTargetEnv-v0",
        description: "PandaEnv with a target sphere; obs (θ, τ, target); rewards Eq 3.16/3.18/3.19",
        max_episode_steps: Some(100),
        render_modes: &[RenderMode::RgbArray],
        render_fps: 24.0,
        entry_point: |s| panda_env("PandaTargetEnv-v0", true, s),
    },
    EnvSpec {
        id: "PandaReach-v0",
        description: "panda-gym's PandaReachDense-v3 step for step: end-effector moves, reward -d, success at 5 cm",
        max_episode_steps: Some(50),
        render_modes: &[RenderMode::RgbArray],
        render_fps: 25.0,
        entry_point: |s| {
            let config: PandaReachConfig = read_config("PandaReach-v0", s)?;
            Ok(Box::new(PandaReach::with_config(config)?))
        },
    },
    panda_task_spec!(
        "PandaReach-v3",
        50,
        "panda-gym's PandaReach-v3, goal-conditioned: end-effector moves, sparse reward"
    ),
    panda_task_spec!(
        "PandaReachDense-v3",
        50,
        "panda-gym's PandaReachDense-v3, goal-conditioned: end-effector moves, reward -d"
    ),
    panda_task_spec!(
        "PandaReachJoints-v3",
        50,
        "panda-gym's PandaReachJoints-v3, goal-conditioned: joint moves, sparse reward"
    ),
    panda_task_spec!(
        "PandaReachJointsDense-v3",
        50,
        "panda-gym's PandaReachJointsDense-v3, goal-conditioned: joint moves, reward -d"
    ),
    panda_task_spec!(
        "PandaPush-v3",
        50,
        "panda-gym's PandaPush-v3: push the 4 cm cube to the goal; end-effector moves, sparse reward"
    ),
    panda_task_spec!(
        "PandaPushDense-v3",
        50,
        "panda-gym's PandaPushDense-v3: push the cube; end-effector moves, reward -d"
    ),
    panda_task_spec!(
        "PandaPushJoints-v3",
        50,
        "panda-gym's PandaPushJoints-v3: push the cube; joint moves, sparse reward"
    ),
    panda_task_spec!(
        "PandaPushJointsDense-v3",
        50,
        "panda-gym's PandaPushJointsDense-v3: push the cube; joint moves, reward -d"
    ),
    panda_task_spec!(
        "PandaSlide-v3",
        50,
        "panda-gym's PandaSlide-v3: slide the puck to a goal beyond reach; end-effector moves, sparse reward"
    ),
    panda_task_spec!(
        "PandaSlideDense-v3",
        50,
        "panda-gym's PandaSlideDense-v3: slide the puck; end-effector moves, reward -d"
    ),
    panda_task_spec!(
        "PandaSlideJoints-v3",
        50,
        "panda-gym's PandaSlideJoints-v3: slide the puck; joint moves, sparse reward"
    ),
    panda_task_spec!(
        "PandaSlideJointsDense-v3",
        50,
        "panda-gym's PandaSlideJointsDense-v3: slide the puck; joint moves, reward -d"
    ),
    panda_task_spec!(
        "PandaPickAndPlace-v3",
        50,
        "panda-gym's PandaPickAndPlace-v3: pick the 4 cm cube and place it on a goal, in the air 70 % of the time; end-effector moves and the gripper, sparse reward"
    ),
    panda_task_spec!(
        "PandaPickAndPlaceDense-v3",
        50,
        "panda-gym's PandaPickAndPlaceDense-v3: pick the 4 cm cube and place it on a goal, in the air 70 % of the time; end-effector moves and the gripper, reward -d"
    ),
    panda_task_spec!(
        "PandaPickAndPlaceJoints-v3",
        50,
        "panda-gym's PandaPickAndPlaceJoints-v3: pick the 4 cm cube and place it on a goal, in the air 70 % of the time; joint moves and the gripper, sparse reward"
    ),
    panda_task_spec!(
        "PandaPickAndPlaceJointsDense-v3",
        50,
        "panda-gym's PandaPickAndPlaceJointsDense-v3: pick the 4 cm cube and place it on a goal, in the air 70 % of the time; joint moves and the gripper, reward -d"
    ),
    panda_task_spec!(
        "PandaStack-v3",
        100,
        "panda-gym's PandaStack-v3: stack two cubes (2 kg, 1 kg) on two goals; end-effector moves and the gripper, sparse reward"
    ),
    panda_task_spec!(
        "PandaStackDense-v3",
        100,
        "panda-gym's PandaStackDense-v3: stack two cubes (2 kg, 1 kg) on two goals; end-effector moves and the gripper, reward -d"
    ),
    panda_task_spec!(
        "PandaStackJoints-v3",
        100,
        "panda-gym's PandaStackJoints-v3: stack two cubes (2 kg, 1 kg) on two goals; joint moves and the gripper, sparse reward"
    ),
    panda_task_spec!(
        "PandaStackJointsDense-v3",
        100,
        "panda-gym's PandaStackJointsDense-v3: stack two cubes (2 kg, 1 kg) on two goals; joint moves and the gripper, reward -d"
    ),
    panda_task_spec!(
        "PandaFlip-v3",
        50,
        "panda-gym's PandaFlip-v3: turn the cube to a goal orientation; end-effector moves and the gripper, sparse reward"
    ),
    panda_task_spec!(
        "PandaFlipDense-v3",
        50,
        "panda-gym's PandaFlipDense-v3: turn the cube to a goal orientation; end-effector moves and the gripper, reward -d"
    ),
    panda_task_spec!(
        "PandaFlipJoints-v3",
        50,
        "panda-gym's PandaFlipJoints-v3: turn the cube to a goal orientation; joint moves and the gripper, sparse reward"
    ),
    panda_task_spec!(
        "PandaFlipJointsDense-v3",
        50,
        "panda-gym's PandaFlipJointsDense-v3: turn the cube to a goal orientation; joint moves and the gripper, reward -d"
    ),
    EnvSpec {
        id: "Pitch-v0",
        description: "seed 000's pitching world: one pitch per episode; obs the target board, action the 4 motor parameters, reward Eq 9",
        max_episode_steps: None,
        render_modes: &[RenderMode::RgbArray],
        render_fps: 1.0,
        entry_point: |s| {
            let config: PitchEnvConfig = read_config("Pitch-v0", s)?;
            Ok(Box::new(PitchEnv::new(config)?))
        },
    },
    EnvSpec {
        id: "PandaPitch-v0",
        description: "the pitching game played by the Panda: the ball held by friction, one pitch per episode; obs the target board, action the 4 motor parameters, reward Eq 9",
        max_episode_steps: None,
        render_modes: &[RenderMode::RgbArray],
        render_fps: 1.0,
        entry_point: |s| {
            let mut config: PitchEnvConfig = read_config("PandaPitch-v0", s)?;
            config.world = config.world.for_pitcher(Pitcher::Panda);
            Ok(Box::new(PitchEnv::new(config)?))
        },
    },
    EnvSpec {
        id: "PointReach-v0",
        description: "a point moving to a goal in the plane: the fast smoke-test env",
        max_episode_steps: Some(50),
        render_modes: &[],
        render_fps: 10.0,
        entry_point: |s| {
            let NoSettings {} = read_config("PointReach-v0", s)?;
            Ok(Box::new(PointReach::new()))
        },
    },
    EnvSpec {
        id: "PointGoal-v0",
        description: "PointReach goal-conditioned: observation, achieved and desired goal, sparse reward (the HER smoke test)",
        max_episode_steps: Some(50),
        render_modes: &[],
        render_fps: 10.0,
        entry_point: |s| {
            let NoSettings {} = read_config("PointGoal-v0", s)?;
            Ok(Box::new(PointReach::goal_conditioned()))
        },
    },
];

/// The settings of an env that has none.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoSettings {}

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
    make_with(id, &text_settings(config))
}

/// [`make`] from settings (text or typed values, as Python's keyword arguments give them).
pub fn make_with(id: &str, settings: &[(String, ConfigValue)]) -> Result<Box<dyn Env>, EnvError> {
    let spec = spec(id)?;
    let (given, rest): (Vec<_>, Vec<_>) = settings
        .iter()
        .cloned()
        .partition(|(k, _)| k == "max_episode_steps");
    let mut limit = spec.max_episode_steps;
    if !given.is_empty() {
        // Read as every config is (a key given twice is the codec's error, naming both).
        #[derive(serde::Deserialize)]
        struct Limit {
            max_episode_steps: usize,
        }
        let Limit { max_episode_steps } = read_config(id, &given)?;
        limit = (max_episode_steps > 0).then_some(max_episode_steps);
    }
    let env = (spec.entry_point)(&rest).map_err(with_time_limit_key)?;
    Ok(match limit {
        Some(n) => Box::new(TimeLimit::new(env, n)),
        None => env,
    })
}

/// An unknown-key error's known keys with the registry's own, `max_episode_steps`.
fn with_time_limit_key(e: EnvError) -> EnvError {
    match e {
        EnvError::UnknownConfigKey { env, key, known } => EnvError::UnknownConfigKey {
            env,
            key,
            known: if known.is_empty() {
                "max_episode_steps".into()
            } else {
                format!("{known}, max_episode_steps")
            },
        },
        e => e,
    }
}

/// The env `id` from its settings without the registry's time limit (Gymnasium applies
/// its own `TimeLimit`, as `gymnasium.make` does).
pub fn make_unwrapped(
    id: &str,
    settings: &[(String, ConfigValue)],
) -> Result<Box<dyn Env>, EnvError> {
    (spec(id)?.entry_point)(settings)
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
