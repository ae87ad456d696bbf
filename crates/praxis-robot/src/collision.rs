//! Kinematic collision checks of a pose: self-collision between link pairs that may not
//! touch, and penetration of the floor plane z = 0 (parry3d shapes, no dynamics).

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::math::{Pose, Vector};
use parry3d::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, SharedShape};

use crate::error::{LookupError, ModelError};
use crate::kinematics::{Frame, KinematicTree};
use crate::model::{Geometry, RobotModel};
use crate::{LinkId, SourceLocation};

/// One collision found in a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    /// Two links that may not touch overlap.
    SelfCollision {
        /// First link (lower id).
        a: LinkId,
        /// Second link.
        b: LinkId,
    },
    /// A link reaches below the floor plane z = 0.
    Floor {
        /// The link.
        link: LinkId,
        /// Its lowest point's height (m, negative).
        lowest_z: f64,
    },
}

impl Contact {
    /// A human-readable description, e.g. `panda_link2 / panda_hand` or `panda_hand below the floor (z = -0.031 m)`.
    pub fn describe(&self, model: &RobotModel) -> String {
        match *self {
            Contact::SelfCollision { a, b } => {
                format!("{} / {}", model.link(a).name, model.link(b).name)
            }
            Contact::Floor { link, lowest_z } => {
                format!(
                    "{} below the floor (z = {lowest_z:.4} m)",
                    model.link(link).name
                )
            }
        }
    }
}

/// All collisions of a pose; empty when the pose is free.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CollisionReport {
    /// Every colliding pair and every link below the floor.
    pub contacts: Vec<Contact>,
}

impl CollisionReport {
    /// Whether the pose is collision-free.
    pub fn is_free(&self) -> bool {
        self.contacts.is_empty()
    }
}

#[derive(Clone)]
struct ShapeEntry {
    link: usize,
    local: Frame,
    shape: SharedShape,
}

/// Reusable buffers for [`CollisionChecker::check_with`], so repeated checks do not allocate.
#[derive(Debug, Clone)]
pub struct CollisionScratch {
    frames: Vec<Frame>,
    poses: Vec<Pose>,
    aabbs: Vec<Aabb>,
}

/// Checks poses of one robot for self-collision and floor penetration.
///
/// Pairs that are adjacent (parent–child) or listed in [`RobotModel::allowed_contacts`]
/// are never checked. Links fixed rigidly to the root (the base standing on the floor)
/// are exempt from the floor check.
#[derive(Clone)]
pub struct CollisionChecker {
    kinematics: KinematicTree,
    shapes: Vec<ShapeEntry>,
    /// Pairs of shape indices to test.
    pairs: Vec<(usize, usize)>,
    /// Shape indices subject to the floor check.
    floor_shapes: Vec<usize>,
}

impl std::fmt::Debug for CollisionChecker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionChecker")
            .field("shapes", &self.shapes.len())
            .field("pairs", &self.pairs.len())
            .field("floor_shapes", &self.floor_shapes.len())
            .finish()
    }
}

impl CollisionChecker {
    /// Build the checker's shapes from the model's collision geometry.
    pub fn new(model: &RobotModel) -> Result<CollisionChecker, ModelError> {
        let mut shapes = Vec::new();
        for (li, link) in model.links().iter().enumerate() {
            for c in &link.collisions {
                let (shape, extra) =
                    parry_shape(&c.geometry).ok_or_else(|| ModelError::BadMesh {
                        at: SourceLocation {
                            source: model.name().to_owned(),
                            element: format!("link '{}'", link.name),
                            line: None,
                        },
                        resolved: Default::default(),
                        why: "the mesh's convex hull is degenerate (flat or empty)".into(),
                    })?;
                let local = Frame::from_isometry(&(c.origin * extra));
                shapes.push(ShapeEntry {
                    link: li,
                    local,
                    shape,
                });
            }
        }
        let mut pairs = Vec::new();
        for i in 0..shapes.len() {
            for j in i + 1..shapes.len() {
                let (a, b) = (shapes[i].link, shapes[j].link);
                if a != b && !model.is_contact_allowed(LinkId(a), LinkId(b)) {
                    pairs.push((i, j));
                }
            }
        }
        let floor_shapes = (0..shapes.len())
            .filter(|&i| !model.is_fixed_to_root(LinkId(shapes[i].link)))
            .collect();
        Ok(CollisionChecker {
            kinematics: KinematicTree::new(model),
            shapes,
            pairs,
            floor_shapes,
        })
    }

    /// Buffers for [`CollisionChecker::check_with`].
    pub fn scratch(&self) -> CollisionScratch {
        CollisionScratch {
            frames: self.kinematics.frames_buffer(),
            poses: vec![Pose::IDENTITY; self.shapes.len()],
            aabbs: vec![Aabb::new_invalid(); self.shapes.len()],
        }
    }

    /// Number of link-shape pairs tested for self-collision.
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }

    /// All collisions of joint vector `q`.
    pub fn check(&self, q: &[f64]) -> Result<CollisionReport, LookupError> {
        let mut scratch = self.scratch();
        let mut report = CollisionReport::default();
        self.run(q, &mut scratch, false, &mut |c| report.contacts.push(c))?;
        Ok(report)
    }

    /// The first collision of `q` found, or `None` when free; no allocation.
    pub fn check_with(
        &self,
        q: &[f64],
        scratch: &mut CollisionScratch,
    ) -> Result<Option<Contact>, LookupError> {
        let mut found = None;
        self.run(q, scratch, true, &mut |c| {
            found.get_or_insert(c);
        })?;
        Ok(found)
    }

    fn run(
        &self,
        q: &[f64],
        s: &mut CollisionScratch,
        first_only: bool,
        out: &mut dyn FnMut(Contact),
    ) -> Result<(), LookupError> {
        self.kinematics.forward(q, &mut s.frames)?;
        for (i, e) in self.shapes.iter().enumerate() {
            let w = s.frames[e.link].compose(&e.local);
            s.poses[i] = to_pose(&w);
            s.aabbs[i] = e.shape.compute_aabb(&s.poses[i]);
        }
        let mut floor_hits: Vec<(usize, f64)> = Vec::new();
        for &i in &self.floor_shapes {
            if s.aabbs[i].mins.z >= 0.0 {
                continue;
            }
            let z = match self.shapes[i].shape.as_support_map() {
                Some(sm) => sm.support_point(&s.poses[i], -Vector::Z).z,
                None => s.aabbs[i].mins.z,
            } as f64;
            if z < 0.0 {
                let link = self.shapes[i].link;
                match floor_hits.iter_mut().find(|(l, _)| *l == link) {
                    Some(h) => h.1 = h.1.min(z),
                    None => floor_hits.push((link, z)),
                }
                if first_only {
                    break;
                }
            }
        }
        let had_floor = !floor_hits.is_empty();
        for (l, z) in floor_hits {
            out(Contact::Floor {
                link: LinkId(l),
                lowest_z: z,
            });
        }
        if first_only && had_floor {
            return Ok(());
        }
        let mut last: Option<(usize, usize)> = None;
        for &(i, j) in &self.pairs {
            let link_pair = (self.shapes[i].link, self.shapes[j].link);
            if last == Some(link_pair) || !s.aabbs[i].intersects(&s.aabbs[j]) {
                continue;
            }
            let hit = parry3d::query::intersection_test(
                &s.poses[i],
                &*self.shapes[i].shape,
                &s.poses[j],
                &*self.shapes[j].shape,
            )
            .map(|r| r.intersecting)
            .unwrap_or(false);
            if hit {
                last = Some(link_pair);
                out(Contact::SelfCollision {
                    a: LinkId(link_pair.0.min(link_pair.1)),
                    b: LinkId(link_pair.0.max(link_pair.1)),
                });
                if first_only {
                    return Ok(());
                }
            }
        }
        Ok(())
    }
}

/// A parry shape for a URDF geometry, plus the local rotation that maps parry's
/// conventions (cylinders along y) onto URDF's (along z); `None` for a degenerate hull.
/// The simulation builds its colliders with this too, so both see the same shapes.
pub fn parry_shape(g: &Geometry) -> Option<(SharedShape, Isometry3<f64>)> {
    let id = Isometry3::identity();
    Some(match g {
        Geometry::Box { half_extents } => (
            SharedShape::new(Cuboid::new(Vector::new(
                half_extents.x as f32,
                half_extents.y as f32,
                half_extents.z as f32,
            ))),
            id,
        ),
        Geometry::Sphere { radius } => (SharedShape::new(Ball::new(*radius as f32)), id),
        Geometry::Capsule { radius, length } => (
            SharedShape::new(Capsule::new_z((*length / 2.0) as f32, *radius as f32)),
            id,
        ),
        Geometry::Cylinder { radius, length } => (
            SharedShape::new(Cylinder::new((*length / 2.0) as f32, *radius as f32)),
            Isometry3::from_parts(
                Default::default(),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
            ),
        ),
        Geometry::ConvexHull { points } => {
            let pts: Vec<Vector> = points
                .iter()
                .map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32))
                .collect();
            (
                SharedShape::new(ConvexPolyhedron::from_convex_hull(&pts)?),
                id,
            )
        }
    })
}

/// A frame as a parry (f32) pose.
pub fn to_pose(f: &Frame) -> Pose {
    let r = &f.rotation;
    let m = parry3d::math::Mat3::from_cols(
        Vector::new(r[(0, 0)] as f32, r[(1, 0)] as f32, r[(2, 0)] as f32),
        Vector::new(r[(0, 1)] as f32, r[(1, 1)] as f32, r[(2, 1)] as f32),
        Vector::new(r[(0, 2)] as f32, r[(1, 2)] as f32, r[(2, 2)] as f32),
    );
    Pose::from_parts(
        Vector::new(
            f.translation.x as f32,
            f.translation.y as f32,
            f.translation.z as f32,
        ),
        parry3d::math::Rot3::from_mat3(&m),
    )
}
