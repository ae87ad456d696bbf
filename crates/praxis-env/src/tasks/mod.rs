//! The environments praxis registers.

pub use self::panda::{PandaConfig, PandaEnv, Reward, SimMode, TargetMode};
pub use self::panda_reach::{PANDA_REACH_CONFIG_KEYS, PandaReach, PandaReachConfig};
pub use self::point_reach::PointReach;

mod panda;
mod panda_reach;
pub mod pitch;
mod point_reach;
