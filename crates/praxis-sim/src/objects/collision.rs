//! The objects' collision detection: a broad phase by AABB over every pair that can touch
//! (not two fixed objects, not a ghost), then each overlapping pair's contact manifold
//! (`narrow_phase.rs`, from parry3d's pieces), speculative within `margin`.
//!
//! parry computes in f32: each pair's relative pose is formed in f64 first, so the
//! manifold's points are exact to f32 at the objects' own scale (≈ 1e-9 m for a 4 cm
//! cube), then taken back to the world frame in f64.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d::bounding_volume::BoundingVolume;
use parry3d::math::{Pose, Rot3, Vector};
use parry3d::query::ContactManifold;
use parry3d::shape::SharedShape;
use praxis_robot::LinkId;

use super::narrow_phase;
use super::world_robot::WorldRobot;

use super::object::Object;

/// One contact point between objects `a` and `b`: the world points on each surface, the
/// unit normal pointing from `b` into `a` (the direction a positive impulse pushes `a`),
/// and the signed distance (m, negative when they overlap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// The first object's index.
    pub a: usize,
    /// The second object's index.
    pub b: usize,
    /// The point on `a`'s surface (world).
    pub point_a: Vector3<f64>,
    /// The point on `b`'s surface (world).
    pub point_b: Vector3<f64>,
    /// Unit normal from `b` towards `a`.
    pub normal: Vector3<f64>,
    /// Signed distance between the two points along the normal (m).
    pub distance: f64,
    /// Whether it is the first point of its pair (spinning and rolling friction act once
    /// per pair).
    pub first_of_pair: bool,
    /// Where side `a` is a link of the world's robot (then `a` equals `b`, the object): the
    /// link and the point in the link's frame.
    pub robot: Option<(LinkId, Point3<f64>)>,
}

/// Contact points per pair at most that the buffers are sized for up front (parry's
/// polygon clipping gives up to 8 for two boxes).
pub(crate) const MAX_POINTS: usize = 8;

/// The narrow phase's persistent buffers: one manifold per pair of objects (reused, so a
/// step allocates nothing once every pair has met).
#[derive(Debug, Default, Clone)]
pub(crate) struct CollisionScratch {
    manifolds: Vec<ContactManifold<(), ()>>,
    objects: usize,
    epa: narrow_phase::Epa,
    /// One manifold per (link collider, object) pair.
    robot_manifolds: Vec<ContactManifold<(), ()>>,
}

impl CollisionScratch {
    /// Size the robot's buffers for `colliders` × `n` pairs.
    fn size_robot(&mut self, colliders: usize, n: usize) {
        if self.robot_manifolds.len() != colliders * n {
            self.robot_manifolds = (0..colliders * n)
                .map(|_| {
                    let mut m = ContactManifold::new();
                    m.points.reserve(MAX_POINTS);
                    m
                })
                .collect();
        }
    }

    /// Size the buffers for `n` objects (anew when that number changed).
    fn size(&mut self, n: usize) {
        if self.objects != n {
            self.manifolds = (0..n * n)
                .map(|_| {
                    let mut m = ContactManifold::new();
                    m.points.reserve(MAX_POINTS);
                    m
                })
                .collect();
            self.objects = n;
        }
    }
}

/// A world pose as parry's f32 pose.
fn to_pose(p: &Isometry3<f64>) -> Pose {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rot3::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32),
    )
}

fn to_f64(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// The manifold of the shapes `a` and `b` at their world poses within `margin`, when
/// their AABBs (`a`'s loosened by the margin) meet and it has points.
fn pair_manifold<'m>(
    (pa, sa): (&Isometry3<f64>, &SharedShape),
    (pb, sb): (&Isometry3<f64>, &SharedShape),
    margin: f64,
    manifold: &'m mut ContactManifold<(), ()>,
    epa: &mut narrow_phase::Epa,
) -> Option<&'m ContactManifold<(), ()>> {
    let box_a = sa.compute_aabb(&to_pose(pa)).loosened(margin as f32);
    if !box_a.intersects(&sb.compute_aabb(&to_pose(pb))) {
        return None;
    }
    // The relative pose in f64, then to f32.
    let pos12 = to_pose(&(pa.inverse() * pb));
    let known = narrow_phase::manifold(
        &pos12,
        sa.as_ref(),
        sb.as_ref(),
        margin as f32,
        manifold,
        epa,
    );
    (known && !manifold.points.is_empty()).then_some(&*manifold)
}

/// Every contact point of the objects within `margin`, appended to `out` (cleared first),
/// pairs in index order.
pub(crate) fn find_contacts(
    objects: &[Object],
    margin: f64,
    scratch: &mut CollisionScratch,
    out: &mut Vec<ContactPoint>,
) {
    out.clear();
    let n = objects.len();
    scratch.size(n);
    for a in 0..n {
        for b in a + 1..n {
            let (oa, ob) = (&objects[a], &objects[b]);
            // Pairs of which neither moves (fixed or asleep) have no contact to solve.
            if !oa.collides || !ob.collides || !(oa.moves() || ob.moves()) {
                continue;
            }
            let pa = oa.pose * oa.collider_offset;
            let pb = ob.pose * ob.collider_offset;
            let manifold = &mut scratch.manifolds[a * n + b];
            let Some(manifold) = pair_manifold(
                (&pa, &oa.collider),
                (&pb, &ob.collider),
                margin,
                manifold,
                &mut scratch.epa,
            ) else {
                continue;
            };
            // parry's normal is a's outward normal (towards b); ours points into a.
            let normal = -(pa.rotation * to_f64(manifold.local_n1));
            for (k, c) in manifold.points.iter().enumerate() {
                out.push(ContactPoint {
                    a,
                    b,
                    point_a: pa.transform_point(&to_f64(c.local_p1).into()).coords,
                    point_b: pb.transform_point(&to_f64(c.local_p2).into()).coords,
                    normal,
                    distance: c.dist as f64,
                    first_of_pair: k == 0,
                    robot: None,
                });
            }
        }
    }
}

/// The contact points of the robot's links with the objects that move (its contacts with
/// fixed objects are the arm's own ground contact), appended to `out`.
pub(crate) fn find_robot_contacts(
    robot: &WorldRobot,
    objects: &[Object],
    margin: f64,
    scratch: &mut CollisionScratch,
    out: &mut Vec<ContactPoint>,
) {
    let n = objects.len();
    scratch.size_robot(robot.colliders.len(), n);
    let movable = |o: &Object| o.collides && !o.is_fixed();
    if !objects.iter().any(movable) {
        return;
    }
    let frames = robot.arm.link_frames();
    for (k, col) in robot.colliders.iter().enumerate() {
        let f = &frames[col.link.index()];
        // The bounding sphere's centre in the world, from the link's rotation matrix: the
        // link's pose as an isometry (a quaternion) is formed only for a link near an
        // object.
        let centre = robot.base.translation.vector
            + robot.base.rotation * (f.translation + f.rotation * col.sphere.0);
        let mut link_world = None;
        let mut pa = None;
        for (b, ob) in objects.iter().enumerate() {
            if !movable(ob) {
                continue;
            }
            // Spheres first: the link shape's and the object's, apart by more than the margin.
            let reach = col.sphere.1 + ob.shape.bounding_radius() + margin;
            if (centre - ob.position()).norm_squared() > reach * reach {
                continue;
            }
            // The link's frame in the world.
            let link_world = *link_world.get_or_insert_with(|| {
                Isometry3::from_parts(
                    (robot.base.translation.vector + robot.base.rotation * f.translation).into(),
                    robot.base.rotation
                        * nalgebra::UnitQuaternion::from_rotation_matrix(
                            &nalgebra::Rotation3::from_matrix_unchecked(f.rotation),
                        ),
                )
            });
            let pa = *pa.get_or_insert_with(|| link_world * col.local);
            let pb = ob.pose * ob.collider_offset;
            let manifold = &mut scratch.robot_manifolds[k * n + b];
            let Some(manifold) = pair_manifold(
                (&pa, &col.shape),
                (&pb, &ob.collider),
                margin + col.margin,
                manifold,
                &mut scratch.epa,
            ) else {
                continue;
            };
            // The link's surface lies `col.margin` outside its shape, along the outward
            // normal n1 (in the shape's frame).
            let n1 = to_f64(manifold.local_n1);
            let normal = -(pa.rotation * n1);
            for (i, c) in manifold.points.iter().enumerate() {
                let on_shape = to_f64(c.local_p1) + n1 * col.margin;
                let on_link = col.local.transform_point(&on_shape.into());
                out.push(ContactPoint {
                    a: b,
                    b,
                    point_a: link_world.transform_point(&on_link).coords,
                    point_b: pb.transform_point(&to_f64(c.local_p2).into()).coords,
                    normal,
                    distance: c.dist as f64 - col.margin,
                    first_of_pair: i == 0,
                    robot: Some((col.link, on_link)),
                });
            }
        }
    }
}
