//! Forward kinematics and Jacobians, compiled from a [`crate::RobotModel`] for speed.

pub use self::frame::Frame;
pub use self::jacobian::Jacobian;
pub use self::kinematic_tree::KinematicTree;

mod frame;
mod jacobian;
mod kinematic_tree;
mod sincos;
