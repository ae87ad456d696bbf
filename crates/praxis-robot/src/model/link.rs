use super::{CollisionShape, Inertial};
use crate::JointId;

/// A rigid link of the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The URDF name.
    pub name: String,
    /// The joint whose child this link is (`None` for the root).
    pub parent_joint: Option<JointId>,
    /// Mass properties (`None` when the URDF gives none or a zero mass).
    pub inertial: Option<Inertial>,
    /// Collision geometry, in the link frame.
    pub collisions: Vec<CollisionShape>,
}
