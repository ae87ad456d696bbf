//! The environments praxis registers.

pub use self::panda::{PandaConfig, PandaEnv, Reward, SimMode, TargetMode};
pub use self::point_reach::PointReach;

mod panda;
mod point_reach;
