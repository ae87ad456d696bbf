use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// A rigid transform as rotation matrix and translation: the world pose of a link frame.
///
/// Kept as a plain matrix (not a quaternion) because that is what the FK recursion
/// composes fastest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Rotation from the link frame to the world frame.
    pub rotation: Matrix3<f64>,
    /// Origin of the link frame in world coordinates (m).
    pub translation: Vector3<f64>,
}

impl Default for Frame {
    fn default() -> Self {
        Frame::identity()
    }
}

impl Frame {
    /// The identity transform.
    pub fn identity() -> Frame {
        Frame {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// From an isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Frame {
        Frame {
            rotation: *iso.rotation.to_rotation_matrix().matrix(),
            translation: iso.translation.vector,
        }
    }

    /// As an isometry (the rotation is re-orthonormalised through a quaternion).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.translation), self.quaternion())
    }

    /// The rotation as a unit quaternion.
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.rotation))
    }

    /// Map a point given in this frame to world coordinates.
    pub fn transform_point(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from(self.rotation * p.coords + self.translation)
    }

    /// `self * other`.
    pub fn compose(&self, other: &Frame) -> Frame {
        Frame {
            rotation: self.rotation * other.rotation,
            translation: self.translation + self.rotation * other.translation,
        }
    }
}
