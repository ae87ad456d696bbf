//! The robot model: links, joints, geometry and inertia, built from URDF.

pub use self::geometry::{CollisionShape, Geometry};
pub use self::inertial::Inertial;
pub use self::joint::{Joint, JointKind, JointLimits, Mimic};
pub use self::link::Link;
pub use self::model_source::{ModelSource, sha256_hex};
pub use self::robot_model::RobotModel;

mod geometry;
mod inertial;
mod joint;
mod link;
mod model_source;
mod robot_model;
