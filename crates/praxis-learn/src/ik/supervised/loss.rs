//! The two losses of supervised IK and their gradients with respect to the network's
//! outputs: the thesis's joint MSE and praxis's task-space loss through FK's Jacobian.

use praxis_robot::{Jacobian, KinematicTree};

use super::{LossKind, SupervisedConfig};
use crate::ik::IkController;

/// Weight of the task-space loss's penalty on outputs beyond the joint limits (per
/// normalised unit squared).
const LIMIT_WEIGHT: f64 = 1.0;

/// Loss and gradient of one shard of network outputs.
pub(super) struct LossFn<'a> {
    pub(super) controller: &'a IkController,
    pub(super) kind: LossKind,
    pub(super) rest_weight: f64,
    pub(super) kinematics: &'a KinematicTree,
    pub(super) rest: Vec<f64>,
}

impl LossFn<'_> {
    /// Summed loss of rows `first..first + y.len()/n` of a batch with dataset positions
    /// `targets` and joint labels `labels`, gradient into `g`.
    pub(super) fn eval(
        &self,
        targets: &[[f64; 3]],
        labels: &[f32],
        first: usize,
        y: &[f32],
        g: &mut [f32],
    ) -> f64 {
        let n = self.controller.mask().count();
        match self.kind {
            LossKind::Joint => {
                let labels = &labels[first * n..first * n + y.len()];
                let mut sum = 0.0;
                for ((gi, &yi), &li) in g.iter_mut().zip(y).zip(labels) {
                    let d = yi - li;
                    sum += (d * d) as f64;
                    *gi = 2.0 * d / n as f32;
                }
                sum / n as f64
            }
            LossKind::TaskSpace => {
                let model = self.controller.model();
                let ee = model.end_effector();
                let origin = nalgebra::Point3::origin();
                let mut frames = self.kinematics.frames_buffer();
                let mut jac = Jacobian::zeros(model.dof());
                let mut q = self.rest.clone();
                let mut dq = vec![0.0; n];
                // ∂(limit penalty)/∂y per enabled joint of the current row.
                let mut d_limit = vec![0.0; n];
                let idx = self.controller.mask().indices();
                let mut sum = 0.0;
                for (r, (row, grow)) in y.chunks_exact(n).zip(g.chunks_exact_mut(n)).enumerate() {
                    // Unclamped during training (the gradient never vanishes at a limit);
                    // leaving [−1, 1] costs LIMIT_WEIGHT · excess².
                    for (k, &i) in idx.iter().enumerate() {
                        let (v, d) = self.controller.decode_unclamped(k, row[k] as f64);
                        q[i] = v;
                        dq[k] = d;
                        let yk = row[k] as f64;
                        let excess = (yk.abs() - 1.0).max(0.0);
                        sum += LIMIT_WEIGHT * excess * excess;
                        d_limit[k] = 2.0 * LIMIT_WEIGHT * excess * yk.signum();
                    }
                    let t = targets[first + r];
                    let Ok(tip) = self
                        .kinematics
                        .jacobian(&q, ee, &origin, &mut frames, &mut jac)
                    else {
                        grow.iter_mut().for_each(|v| *v = 0.0);
                        continue;
                    };
                    let e = tip.translation - nalgebra::Vector3::new(t[0], t[1], t[2]);
                    sum += e.norm_squared();
                    for (k, &i) in idx.iter().enumerate() {
                        let (lo, hi) = model.sampling_range(i);
                        let half = 0.5 * (hi - lo);
                        let off = (q[i] - self.rest[i]) / half;
                        sum += self.rest_weight * off * off;
                        let dl_dq =
                            2.0 * e.dot(&jac.linear(i)) + 2.0 * self.rest_weight * off / half;
                        grow[k] = (dl_dq * dq[k] + d_limit[k]) as f32;
                    }
                }
                sum
            }
        }
    }
}

/// The mean loss of a batch and its summed gradient in `grads`, over shards of 256 rows on
/// the rayon pool (a fixed size, so the result does not depend on the thread count).
/// Smaller shards keep both cores busy at batch 256 but ran 9 % slower on the 512×3
/// network: the GEMMs lose more than the second core gives.
pub(super) fn batch_loss(
    net: &praxis_nn::Mlp,
    f: &LossFn,
    x: &[f32],
    targets: &[[f64; 3]],
    labels: &[f32],
    grads: &mut [f32],
) -> f64 {
    net.loss_and_gradient(x, targets.len(), 256, grads, |first, out, g| {
        f.eval(targets, labels, first, out, g)
    }) / targets.len() as f64
}

impl<'a> LossFn<'a> {
    /// The loss of `config` for `controller`; the joint loss during a warm-up.
    pub(super) fn new(
        controller: &'a IkController,
        config: &SupervisedConfig,
        kinematics: &'a KinematicTree,
    ) -> LossFn<'a> {
        LossFn {
            controller,
            kind: if config.warmup_epochs > 0 {
                LossKind::Joint
            } else {
                config.loss
            },
            rest_weight: config.rest_weight,
            kinematics,
            rest: controller.model().rest_pose().to_vec(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::OutputMap;
    use praxis_robot::bundled;

    /// ∂loss/∂output of both losses against central finite differences.
    #[test]
    fn loss_gradients_match_finite_differences() {
        let model = bundled::panda();
        let dof: Vec<String> = ["SHOULDER_ROT", "SHOULDER", "ELBOW", "WRIST"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let kinematics = KinematicTree::new(&model);
        let targets = [[0.3, -0.2, 0.4], [-0.1, 0.4, 0.2], [0.5, 0.1, 0.1]];
        let labels: Vec<f32> = (0..12).map(|i| ((i as f32) * 0.37).sin() * 0.8).collect();
        let y: Vec<f32> = (0..12).map(|i| ((i as f32) * 0.91).cos() * 0.7).collect();
        for (kind, output) in [
            (LossKind::Joint, OutputMap::Linear),
            (LossKind::TaskSpace, OutputMap::Linear),
        ] {
            let controller = IkController::new(&model, &dof, &[8], 0)
                .unwrap()
                .with_output(output);
            let f = LossFn {
                controller: &controller,
                kind,
                rest_weight: 0.01,
                kinematics: &kinematics,
                rest: model.rest_pose().to_vec(),
            };
            let mut g = vec![0.0f32; 12];
            f.eval(&targets, &labels, 0, &y, &mut g);
            let h = 1e-3f32;
            for i in 0..12 {
                let mut scratch = vec![0.0f32; 12];
                let mut yp = y.clone();
                yp[i] += h;
                let lp = f.eval(&targets, &labels, 0, &yp, &mut scratch);
                yp[i] -= 2.0 * h;
                let lm = f.eval(&targets, &labels, 0, &yp, &mut scratch);
                let fd = (lp - lm) / (2.0 * h as f64);
                assert!(
                    (fd - g[i] as f64).abs() < 2e-3 * (1.0 + fd.abs()),
                    "{kind:?} output {i}: analytic {} vs finite difference {fd}",
                    g[i]
                );
            }
        }
    }
}
