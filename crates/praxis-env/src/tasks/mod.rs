//! The environments praxis registers.

pub use self::panda::{PandaConfig, PandaEnv, Reward, SimMode, TargetMode};
pub use self::point_reach::PointReach;

mod panda;
pub mod pitch;
mod point_reach;
