//! The environments praxis registers.

pub use self::panda::{PandaConfig, PandaEnv, Reward, SimMode, TargetMode};
pub use self::panda_reach::PandaReach;
pub use self::point_reach::PointReach;

mod panda;
mod panda_reach;
pub mod pitch;
mod point_reach;
