//! Typed indices into a [`crate::RobotModel`].

/// Index of a link in its [`crate::RobotModel`]. Links are stored parents first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LinkId(pub(crate) usize);

/// Index of a joint in its [`crate::RobotModel`]. Joints are stored parents first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JointId(pub(crate) usize);

impl LinkId {
    /// The position of this link in [`crate::RobotModel::links`].
    pub fn index(self) -> usize {
        self.0
    }
}

impl JointId {
    /// The position of this joint in [`crate::RobotModel::joints`].
    pub fn index(self) -> usize {
        self.0
    }
}
