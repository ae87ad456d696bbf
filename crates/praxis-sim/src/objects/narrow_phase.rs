//! One pair's contact manifold from parry3d's own pieces — its separating-axis tests and
//! support features for boxes, GJK and support features for other convex shapes, its
//! polygon clipping, its ball routines — recomputed from the current poses alone.
//!
//! parry's `contact_manifold_*` entry points keep the last manifold to track contacts
//! across frames (and clone its points to do so); here nothing of an earlier step is
//! used, so a step allocates nothing and a world restored to a state steps exactly as it
//! did from that state.

use parry3d::math::{Pose, Real};
use parry3d::query::epa::EPA;
use parry3d::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use parry3d::query::{
    ContactManifold, DefaultQueryDispatcher, PersistentQueryDispatcher, TrackedContact, sat,
};
use parry3d::shape::{Cuboid, PackedFeatureId, PolygonalFeature, PolygonalFeatureMap, Shape};

/// parry's EPA (the penetration depth when GJK finds the shapes overlapping), kept so
/// that its buffers are reused.
#[derive(Default)]
pub(crate) struct Epa(EPA);

impl Clone for Epa {
    fn clone(&self) -> Self {
        Epa::default()
    }
}

impl std::fmt::Debug for Epa {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Epa")
    }
}

/// The contacts of shapes `g1` and `g2` (pose of 2 in 1's frame `pos12`) within
/// `prediction`, into `manifold` (cleared first). `false` for a pair of shapes it cannot
/// collide (none of praxis's objects).
pub(crate) fn manifold(
    pos12: &Pose,
    g1: &dyn Shape,
    g2: &dyn Shape,
    prediction: Real,
    manifold: &mut ContactManifold<(), ()>,
    epa: &mut Epa,
) -> bool {
    manifold.clear();
    if let (Some(c1), Some(c2)) = (g1.as_cuboid(), g2.as_cuboid()) {
        cuboid_cuboid(pos12, c1, c2, prediction, manifold);
        return true;
    }
    if g1.as_ball().is_some() || g2.as_ball().is_some() {
        // parry's ball routines keep no history and allocate nothing.
        return DefaultQueryDispatcher
            .contact_manifold_convex_convex(pos12, g1, g2, None, None, prediction, manifold)
            .is_ok();
    }
    match (g1.as_polygonal_feature_map(), g2.as_polygonal_feature_map()) {
        (Some((p1, r1)), Some((p2, r2))) => {
            convex_convex(pos12, (p1, r1), (p2, r2), prediction, manifold, epa);
            true
        }
        _ => false,
    }
}

/// Two boxes: the best separating axis among both boxes' face normals and their edge
/// pairs, then the two support features clipped against each other.
fn cuboid_cuboid(
    pos12: &Pose,
    c1: &Cuboid,
    c2: &Cuboid,
    prediction: Real,
    manifold: &mut ContactManifold<(), ()>,
) {
    let pos21 = pos12.inverse();
    let sep1 = sat::cuboid_cuboid_find_local_separating_normal_oneway(c1, c2, pos12);
    if sep1.0 > prediction {
        return;
    }
    let sep2 = sat::cuboid_cuboid_find_local_separating_normal_oneway(c2, c1, &pos21);
    if sep2.0 > prediction {
        return;
    }
    let sep3 = sat::cuboid_cuboid_find_local_separating_edge_twoway(c1, c2, pos12);
    if sep3.0 > prediction {
        return;
    }
    let mut best = sep1;
    if sep2.0 > sep1.0 && sep2.0 > sep3.0 {
        best = (sep2.0, pos12.rotation * -sep2.1);
    } else if sep3.0 > sep1.0 {
        best = sep3;
    }
    let local_n2 = pos21.rotation * -best.1;
    let f1 = c1.support_feature(best.1);
    let f2 = c2.support_feature(local_n2);
    PolygonalFeature::contacts(pos12, &pos21, best.1, local_n2, &f1, &f2, manifold, false);
    manifold.local_n1 = best.1;
    manifold.local_n2 = local_n2;
}

/// Two convex shapes with polygonal features (cylinders, hulls): GJK's closest points
/// (from the centres' direction), the features toward them clipped, and GJK's own
/// point; rounded shapes' radii taken off the distances.
fn convex_convex(
    pos12: &Pose,
    (p1, r1): (&dyn PolygonalFeatureMap, Real),
    (p2, r2): (&dyn PolygonalFeatureMap, Real),
    prediction: Real,
    manifold: &mut ContactManifold<(), ()>,
    epa: &mut Epa,
) {
    let total = prediction + r1 + r2;
    let dir = pos12
        .translation
        .try_normalize()
        .unwrap_or(parry3d::math::Vector::X);
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CsoPoint::from_shapes(pos12, p1, p2, dir));
    let result = match gjk::closest_points(pos12, p1, p2, total, true, &mut simplex) {
        GJKResult::Intersection => match epa.0.closest_points(pos12, p1, p2, &simplex) {
            // EPA can return a zero normal for a shallow overlap of two polytopes (seen
            // with a finger's hull on a box face); the penetration's own direction, from
            // the point on 2 to the point on 1, is the normal then.
            Some((a, b, n)) => match n.try_normalize() {
                Some(n) => GJKResult::ClosestPoints(a, b, n),
                None => match (a - b).try_normalize() {
                    Some(n) => GJKResult::ClosestPoints(a, b, n),
                    None => return,
                },
            },
            None => return,
        },
        other => other,
    };
    let GJKResult::ClosestPoints(a, b_in_1, dir) = result else {
        return;
    };
    // A normal that is still not unit (GJK's closest points coinciding) gives no contact
    // rather than a row without a direction.
    if !dir.is_normalized() {
        return;
    }
    let local_n1 = dir;
    let local_n2 = pos12.rotation.inverse() * -dir;
    let mut f1 = PolygonalFeature::default();
    let mut f2 = PolygonalFeature::default();
    p1.local_support_feature_toward(local_n1, a, &mut f1);
    let b = pos12.inverse_transform_point(b_in_1);
    p2.local_support_feature_toward(local_n2, b, &mut f2);
    PolygonalFeature::contacts(
        pos12,
        &pos12.inverse(),
        local_n1,
        local_n2,
        &f1,
        &f2,
        manifold,
        false,
    );
    let dist = (b_in_1 - a).dot(local_n1);
    manifold.points.push(TrackedContact::new(
        a,
        b,
        PackedFeatureId::UNKNOWN,
        PackedFeatureId::UNKNOWN,
        dist,
    ));
    if r1 != 0.0 || r2 != 0.0 {
        for c in &mut manifold.points {
            c.local_p1 += local_n1 * r1;
            c.local_p2 += local_n2 * r2;
            c.dist -= r1 + r2;
        }
    }
    manifold.local_n1 = local_n1;
    manifold.local_n2 = local_n2;
}
