//! The environments praxis registers.

pub use self::panda::{
    PandaConfig, PandaEnv, Reward, RewardKind, SimMode, TargetMode, workspace_box,
};
pub use self::panda_gym::{Control, PandaTask, PandaTaskConfig, RewardType, TaskKind};
pub use self::panda_reach::{PandaReach, PandaReachConfig};
pub use self::point_reach::PointReach;

/// Distance to the target at which a reach task counts as solved (m): panda-gym's 5 cm.
/// The reach tasks report it as `info["is_success"]`.
pub const SUCCESS_DISTANCE: f64 = 0.05;

/// The backend that steps a Panda's dynamics (key `physics`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Physics {
    /// praxis's joint-space dynamics (`praxis_sim::ArticulatedRobot`): the default, and with
    /// PyBullet's motors panda-gym's motion.
    Articulated,
    /// rapier's multibody under praxis's joint controller.
    Rapier,
}

mod panda;
pub mod panda_gym;
mod panda_reach;
pub mod pitch;
mod point_reach;
