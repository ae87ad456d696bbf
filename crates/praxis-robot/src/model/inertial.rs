use nalgebra::{Isometry3, Matrix3};

/// Mass properties of a link, in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Pose of the centre of mass frame in the link frame.
    pub origin: Isometry3<f64>,
    /// Mass (kg).
    pub mass: f64,
    /// Inertia tensor about the centre of mass, in the `origin` frame (kg·m²).
    pub inertia: Matrix3<f64>,
}
