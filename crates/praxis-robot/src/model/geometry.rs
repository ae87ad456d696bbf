use nalgebra::{Isometry3, Point3, Vector3};

/// A collision primitive in its own frame (URDF conventions: cylinders and capsules
/// along their local z axis, boxes centred on the origin).
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box with the given half extents.
    Box {
        /// Half extents along x, y, z (m).
        half_extents: Vector3<f64>,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Full length (m).
        length: f64,
    },
    /// A capsule along z: a segment of `length` swept by a sphere of `radius`.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the inner segment (m), as urdf-rs/Gazebo define it.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// The convex hull of a mesh file's vertices (scale already applied).
    ConvexHull {
        /// The hull's input vertices.
        points: Vec<Point3<f64>>,
    },
}

/// One collision element of a link: a geometry placed in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionShape {
    /// Pose of the geometry in the link frame.
    pub origin: Isometry3<f64>,
    /// The geometry.
    pub geometry: Geometry,
}
