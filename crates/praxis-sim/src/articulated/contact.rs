//! The ground's contact rows: [`GroundContact`] (a compliant table touched at given
//! points of the links) and, each step, one normal and two friction rows per touching
//! link for the solver (`pgs.rs`).

// The rows index several per-joint vectors by the same joint.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DVector, Point3, Vector3};
use praxis_robot::LinkId;

use super::ArticulatedRobot;
use crate::SimError;

/// A compliant horizontal surface the robot can press on: the half-space below `height`
/// (robot base frame) within the rectangle `x` × `y`, touched at the lowest of each link's
/// candidate points. The normal force is the implicit spring–damper
/// f = k·(penetration after the step) − d·(normal velocity) ≥ 0, friction is Coulomb's
/// on the cone |fₜ| ≤ μ f (the two horizontal axes solved together, as PyBullet's
/// implicit cone friction).
#[derive(Debug, Clone, PartialEq)]
pub struct GroundContact {
    /// Height of the surface (m).
    pub height: f64,
    /// Extent along x (m): (low, high).
    pub x: (f64, f64),
    /// Extent along y (m).
    pub y: (f64, f64),
    /// Candidate contact points, in each link's frame; the lowest one of a link touches.
    pub points: Vec<(LinkId, Vec<Point3<f64>>)>,
    /// Contact stiffness k (N/m).
    pub stiffness: f64,
    /// Contact damping d (N·s/m).
    pub damping: f64,
    /// Friction coefficient μ.
    pub friction: f64,
    /// Gap (m) within which a point above the surface is already a contact: a speculative
    /// one, whose normal force only stops it from closing more than the gap in one step
    /// (Bullet's contact breaking threshold; 0: only touching points are contacts).
    pub speculative: f64,
}

/// One contact row: v' · j = target (with compliance `cfm`); `aj` = A jᵀ is the joint-space
/// response to a unit force, `w` = j·A jᵀ its inverse effective mass and `inv_w` =
/// 1/(`w` + `cfm`) its effective mass (Bullet's `m_jacDiagABInv`).
#[derive(Debug, Clone)]
pub(super) struct Row {
    pub(super) j: DVector<f64>,
    pub(super) aj: DVector<f64>,
    pub(super) w: f64,
    pub(super) inv_w: f64,
    pub(super) target: f64,
    pub(super) cfm: f64,
}

impl Row {
    pub(super) fn new(n: usize) -> Row {
        Row {
            j: DVector::zeros(n),
            aj: DVector::zeros(n),
            w: 0.0,
            inv_w: 0.0,
            target: 0.0,
            cfm: 0.0,
        }
    }
}

impl ArticulatedRobot {
    /// The ground's contact rows for the current state, into `contact_rows`: per touching
    /// link (listed in `touching`), its lowest candidate point's normal row and two
    /// friction rows.
    pub(super) fn find_contacts(&mut self, dt: f64) -> Result<(), SimError> {
        self.touching.clear();
        let Some(g) = &self.ground else {
            return Ok(());
        };
        let kinematics = self.dynamics.kinematics();
        for (entry, (link, candidates)) in g.points.iter().enumerate() {
            // The link frames of the current positions (left by the mass-matrix pass).
            let frame = self.ws.frames()[link.index()];
            let lowest = candidates
                .iter()
                .map(|p| (p, frame.transform_point(p)))
                .min_by(|a, b| a.1.z.total_cmp(&b.1.z));
            let Some((local, world)) = lowest else {
                continue;
            };
            let inside = (g.x.0..=g.x.1).contains(&world.x) && (g.y.0..=g.y.1).contains(&world.y);
            let penetration = g.height - world.z;
            if !inside || penetration <= -g.speculative.max(0.0) {
                continue;
            }
            kinematics.jacobian_at_frames(*link, local, self.ws.frames(), &mut self.jacobian)?;
            // Friction along the world's horizontal axes (PyBullet's frame for a horizontal
            // contact normal).
            // Implicit spring–damper: v_n' + f/(k·Δt + d) = k·penetration/(k·Δt + d); a point
            // still above the surface by a gap h: v_n' + f/(k·Δt + d) = −h/Δt (as Bullet).
            let soft = g.stiffness * dt + g.damping;
            let rows = &mut self.contact_rows[entry];
            for (k, (row, dir)) in rows
                .iter_mut()
                .zip([Vector3::z(), Vector3::x(), Vector3::y()])
                .enumerate()
            {
                for c in 0..self.q.len() {
                    row.j[c] = self.jacobian.linear(c).dot(&dir);
                }
                if k == 0 {
                    row.target = if penetration > 0.0 {
                        g.stiffness * penetration / soft
                    } else {
                        penetration / dt
                    };
                    row.cfm = 1.0 / soft;
                } else {
                    row.target = 0.0;
                    row.cfm = 0.0;
                }
            }
            self.touching.push(entry);
        }
        Ok(())
    }
}
