//! Targets a robot can reach: FK of random joint vectors of the enabled DoFs, kept when the
//! end effector lands in a box and the pose is collision-free.

use nalgebra::Vector3;

use crate::collision::CollisionScratch;
use crate::{CollisionChecker, DofMask, Frame, KinematicTree, LookupError, ModelError, RobotModel};

/// Lower corner of the box of thesis Eq 2.4 that targets come from (m):
/// −0.5 ≤ x, y < 0.5, 0 ≤ z < 0.5. The Panda environments draw targets in it and the IK
/// learners normalise their inputs by it.
pub const TARGET_LOW: [f64; 3] = [-0.5, -0.5, 0.0];
/// Upper corner of the box of thesis Eq 2.4 (m).
pub const TARGET_HIGH: [f64; 3] = [0.5, 0.5, 0.5];

/// A sampled target and the full joint vector that reaches it.
pub type ReachedTarget = (Vector3<f64>, Vec<f64>);

/// Samples reachable targets in an axis-aligned box (`low ≤ p < high`).
///
/// The random source is a closure `uniform(lo, hi)`, so callers keep their own generator
/// (the environments use the thesis's Mersenne Twister, learners a ChaCha stream).
#[derive(Debug, Clone)]
pub struct ReachableSampler {
    model: RobotModel,
    mask: DofMask,
    low: [f64; 3],
    high: [f64; 3],
    kinematics: KinematicTree,
    checker: CollisionChecker,
    frames: Vec<Frame>,
    scratch: CollisionScratch,
    q: Vec<f64>,
    /// Draws before giving up on one target.
    pub max_draws: usize,
}

impl ReachableSampler {
    /// A sampler for the enabled joints of `mask` (others at the rest pose).
    pub fn new(
        model: &RobotModel,
        mask: DofMask,
        low: [f64; 3],
        high: [f64; 3],
    ) -> Result<Self, ModelError> {
        let kinematics = KinematicTree::new(model);
        let checker = CollisionChecker::new(model)?;
        Ok(ReachableSampler {
            frames: kinematics.frames_buffer(),
            scratch: checker.scratch(),
            q: model.rest_pose().to_vec(),
            model: model.clone(),
            mask,
            low,
            high,
            kinematics,
            checker,
            max_draws: 100_000,
        })
    }

    /// One target and the full joint vector that reaches it, or `None` after `max_draws`
    /// draws found none.
    pub fn sample(
        &mut self,
        uniform: &mut dyn FnMut(f64, f64) -> f64,
    ) -> Result<Option<ReachedTarget>, LookupError> {
        let ee = self.model.end_effector();
        for _ in 0..self.max_draws {
            for &i in self.mask.indices() {
                let (lo, hi) = self.model.sampling_range(i);
                self.q[i] = uniform(lo, hi);
            }
            let t = self
                .kinematics
                .forward_link(&self.q, ee, &mut self.frames)?
                .translation;
            let inside = (0..3).all(|k| t[k] >= self.low[k] && t[k] < self.high[k]);
            if inside
                && self
                    .checker
                    .check_with(&self.q, &mut self.scratch)?
                    .is_none()
            {
                return Ok(Some((t, self.q.clone())));
            }
        }
        Ok(None)
    }
}
