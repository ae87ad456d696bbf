//! Every [`Geometry`] as a triangle mesh in its own frame, for viewers that draw meshes
//! (Rerun's `Mesh3D`): parry3d's tessellations, its y-axis cylinders and capsules turned
//! onto URDF's z axis, hulls by parry3d's convex hull.

use parry3d::math::Vector;
use parry3d::shape::{Ball, Capsule, Cuboid, Cylinder};
use praxis_robot::Geometry;

/// A triangle mesh: vertices and counter-clockwise (outward) triangles.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriangleMesh {
    /// Vertex positions (m), in the geometry's frame.
    pub vertices: Vec<[f32; 3]>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// Subdivisions around a round shape.
const AROUND: u32 = 24;
/// Subdivisions from pole to pole of a sphere.
const POLES: u32 = 12;

impl TriangleMesh {
    /// The mesh of a geometry (a hull parry3d cannot build, too few or coincident
    /// points, gives an empty mesh).
    pub fn of(geometry: &Geometry) -> TriangleMesh {
        let (vertices, triangles, y_up) = match geometry {
            Geometry::Box { half_extents } => {
                let h = half_extents.map(|v| v as f32);
                let (v, t) = Cuboid::new(Vector::new(h.x, h.y, h.z)).to_trimesh();
                (v, t, false)
            }
            Geometry::Sphere { radius } => {
                let (v, t) = Ball::new(*radius as f32).to_trimesh(AROUND, POLES);
                (v, t, false)
            }
            Geometry::Cylinder { radius, length } => {
                let (v, t) = Cylinder::new(*length as f32 / 2.0, *radius as f32).to_trimesh(AROUND);
                (v, t, true)
            }
            Geometry::Capsule { radius, length } => {
                let (v, t) =
                    Capsule::new_y(*length as f32 / 2.0, *radius as f32).to_trimesh(AROUND, POLES);
                (v, t, true)
            }
            Geometry::ConvexHull { points } => {
                let pts: Vec<Vector> = points
                    .iter()
                    .map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32))
                    .collect();
                match parry3d::transformation::try_convex_hull(&pts) {
                    Ok((v, t)) if !t.is_empty() => (v, t, false),
                    _ => return TriangleMesh::default(),
                }
            }
        };
        // parry's round shapes stand on y; URDF's on z: a quarter turn about x, y → z.
        let vertices = vertices
            .iter()
            .map(|v| {
                if y_up {
                    [v.x, -v.z, v.y]
                } else {
                    [v.x, v.y, v.z]
                }
            })
            .collect();
        TriangleMesh {
            vertices,
            triangles,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Vector3};

    fn extent(m: &TriangleMesh) -> [f32; 3] {
        let mut hi = [f32::MIN; 3];
        for v in &m.vertices {
            for k in 0..3 {
                hi[k] = hi[k].max(v[k]);
            }
        }
        hi
    }

    #[test]
    fn round_shapes_stand_on_z_and_hulls_close() {
        let cyl = TriangleMesh::of(&Geometry::Cylinder {
            radius: 0.1,
            length: 1.0,
        });
        let hi = extent(&cyl);
        assert!(
            (hi[2] - 0.5).abs() < 1e-6 && (hi[0] - 0.1).abs() < 1e-3,
            "{hi:?}"
        );
        let cap = TriangleMesh::of(&Geometry::Capsule {
            radius: 0.1,
            length: 1.0,
        });
        assert!((extent(&cap)[2] - 0.6).abs() < 1e-5);
        let bx = TriangleMesh::of(&Geometry::Box {
            half_extents: Vector3::new(0.1, 0.2, 0.3),
        });
        assert_eq!((bx.vertices.len(), bx.triangles.len()), (8, 12));
        let pts = [
            [0., 0., 0.],
            [1., 0., 0.],
            [0., 1., 0.],
            [0., 0., 1.],
            [0.1, 0.1, 0.1],
        ]
        .map(|p| Point3::new(p[0], p[1], p[2]))
        .to_vec();
        let hull = TriangleMesh::of(&Geometry::ConvexHull { points: pts });
        // A tetrahedron: the inner point is no vertex of it.
        assert_eq!(hull.triangles.len(), 4);
        let flat = TriangleMesh::of(&Geometry::ConvexHull {
            points: vec![Point3::origin(); 3],
        });
        assert!(flat.triangles.is_empty());
    }
}
