//! The task-space loss of one network output row: the squared distance between where FK
//! puts the end effector for the commanded joints and the target, plus a pull towards the
//! rest pose and a penalty beyond the joint limits, with its gradient through FK's
//! Jacobian. Supervised IK's `task-space` loss and cognition learning's System 1 (when it
//! trains in task space) use it; both read the robot model to do so.

use praxis_robot::{Frame, Jacobian, KinematicTree};

use super::IkController;

/// Weight of the penalty on outputs beyond the joint limits (per normalised unit squared).
const LIMIT_WEIGHT: f64 = 1.0;

/// The loss of `controller`'s outputs in task space.
pub(crate) struct TaskSpaceLoss<'a> {
    pub(crate) controller: &'a IkController,
    pub(crate) kinematics: &'a KinematicTree,
    /// The full rest pose (disabled joints stay there).
    pub(crate) rest: Vec<f64>,
    /// Weight of the squared normalised offset of each enabled joint from rest.
    pub(crate) rest_weight: f64,
}

/// Buffers of [`TaskSpaceLoss::row`], made once per shard.
pub(crate) struct TaskSpaceScratch {
    frames: Vec<Frame>,
    jac: Jacobian,
    q: Vec<f64>,
    dq: Vec<f64>,
    d_limit: Vec<f64>,
}

impl<'a> TaskSpaceLoss<'a> {
    /// The loss of `controller` with `rest_weight`.
    pub(crate) fn new(
        controller: &'a IkController,
        kinematics: &'a KinematicTree,
        rest_weight: f64,
    ) -> TaskSpaceLoss<'a> {
        TaskSpaceLoss {
            controller,
            kinematics,
            rest: controller.model().rest_pose().to_vec(),
            rest_weight,
        }
    }

    /// Buffers for [`TaskSpaceLoss::row`].
    pub(crate) fn scratch(&self) -> TaskSpaceScratch {
        let n = self.controller.mask().count();
        TaskSpaceScratch {
            frames: self.kinematics.frames_buffer(),
            jac: Jacobian::zeros(self.controller.model().dof()),
            q: self.rest.clone(),
            dq: vec![0.0; n],
            d_limit: vec![0.0; n],
        }
    }

    /// The loss of one output row `y` (one value per enabled joint) for `target`, its
    /// gradient with respect to `y` written into `g`. A pose FK cannot evaluate gives
    /// zero loss and gradient.
    pub(crate) fn row(
        &self,
        target: [f64; 3],
        y: &[f32],
        g: &mut [f32],
        s: &mut TaskSpaceScratch,
    ) -> f64 {
        let model = self.controller.model();
        let idx = self.controller.mask().indices();
        let mut sum = 0.0;
        // Unclamped during training (the gradient never vanishes at a limit); leaving
        // [−1, 1] costs LIMIT_WEIGHT · excess².
        for (k, &i) in idx.iter().enumerate() {
            let yk = y[k] as f64;
            let (v, d) = self.controller.decode_unclamped(k, yk);
            s.q[i] = v;
            s.dq[k] = d;
            let excess = (yk.abs() - 1.0).max(0.0);
            sum += LIMIT_WEIGHT * excess * excess;
            s.d_limit[k] = 2.0 * LIMIT_WEIGHT * excess * yk.signum();
        }
        let origin = nalgebra::Point3::origin();
        let Ok(tip) = self.kinematics.jacobian(
            &s.q,
            model.end_effector(),
            &origin,
            &mut s.frames,
            &mut s.jac,
        ) else {
            g.iter_mut().for_each(|v| *v = 0.0);
            return 0.0;
        };
        let e = tip.translation - nalgebra::Vector3::new(target[0], target[1], target[2]);
        sum += e.norm_squared();
        for (k, &i) in idx.iter().enumerate() {
            let (lo, hi) = model.sampling_range(i);
            let half = 0.5 * (hi - lo);
            let off = (s.q[i] - self.rest[i]) / half;
            sum += self.rest_weight * off * off;
            let dl_dq = 2.0 * e.dot(&s.jac.linear(i)) + 2.0 * self.rest_weight * off / half;
            g[k] = (dl_dq * s.dq[k] + s.d_limit[k]) as f32;
        }
        sum
    }
}
