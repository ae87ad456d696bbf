//! The environments praxis registers.

pub use self::panda::{PandaConfig, PandaEnv, Reward, SimMode, TargetMode};
pub use self::panda_reach::{PANDA_REACH_CONFIG_KEYS, PandaReach, PandaReachConfig};
pub use self::point_reach::PointReach;

/// Distance to the target at which a reach task counts as solved (m): panda-gym's 5 cm.
/// The reach tasks report it as `info["is_success"]`.
pub const SUCCESS_DISTANCE: f64 = 0.05;

mod panda;
mod panda_reach;
pub mod pitch;
mod point_reach;
