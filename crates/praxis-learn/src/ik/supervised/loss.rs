//! The two losses of supervised IK and their gradients with respect to the network's
//! outputs: the thesis's joint MSE and praxis's task-space loss through FK's Jacobian.

use praxis_robot::KinematicTree;

use super::{LossKind, SupervisedConfig};
use crate::ik::IkController;
use crate::ik::task_space::TaskSpaceLoss;

/// Loss and gradient of one shard of network outputs.
pub(super) struct LossFn<'a> {
    pub(super) controller: &'a IkController,
    pub(super) kind: LossKind,
    pub(super) rest_weight: f64,
    pub(super) kinematics: &'a KinematicTree,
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
                let loss = TaskSpaceLoss::new(self.controller, self.kinematics, self.rest_weight);
                let mut scratch = loss.scratch();
                let mut sum = 0.0;
                for (r, (row, grow)) in y.chunks_exact(n).zip(g.chunks_exact_mut(n)).enumerate() {
                    sum += loss.row(targets[first + r], row, grow, &mut scratch);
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
