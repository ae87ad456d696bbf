use std::path::Path;

use praxis_nn::{Activation, Mlp, Workspace};
use praxis_robot::{DofMask, RobotModel};

use super::BlackboxError;

/// The box of thesis Eq 2.4 the targets come from: centre and half extents, used to
/// normalise the network's inputs to [−1, 1].
pub const TARGET_LOW: [f64; 3] = [-0.5, -0.5, 0.0];
/// Upper corner of the target box.
pub const TARGET_HIGH: [f64; 3] = [0.5, 0.5, 0.5];

/// An IK controller: a target (x, y, z) → the network → joint values of the enabled joints.
///
/// Inputs are normalised to [−1, 1] over the box of Eq 2.4; each output `y` becomes the
/// joint value `mid + half · tanh(y)` within the joint's limits.
#[derive(Debug, Clone)]
pub struct IkController {
    /// The network (3 → hidden… → enabled DoFs; sigmoid hidden, linear output).
    pub net: Mlp,
    model: RobotModel,
    mask: DofMask,
    dof_names: Vec<String>,
    mid: Vec<f64>,
    half: Vec<f64>,
}

impl IkController {
    /// A randomly initialised controller for the named joints of `model`.
    pub fn new(
        model: &RobotModel,
        dof: &[String],
        hidden: &[usize],
        seed: u64,
    ) -> Result<IkController, BlackboxError> {
        let mask = DofMask::from_names(model, dof)?;
        if mask.count() == 0 {
            return Err(BlackboxError::Config {
                field: "dof",
                why: "enable at least one joint".into(),
            });
        }
        if hidden.contains(&0) {
            return Err(BlackboxError::Config {
                field: "hidden",
                why: format!("layer sizes must be positive, got {hidden:?}"),
            });
        }
        let mut sizes = vec![3];
        sizes.extend_from_slice(hidden);
        sizes.push(mask.count());
        let net = Mlp::new(&sizes, Activation::Sigmoid, Activation::Identity, seed);
        Ok(Self::with_net(model, mask, dof.to_vec(), net))
    }

    fn with_net(
        model: &RobotModel,
        mask: DofMask,
        dof_names: Vec<String>,
        net: Mlp,
    ) -> IkController {
        let (mid, half) = mask
            .indices()
            .iter()
            .map(|&i| {
                let (lo, hi) = model.sampling_range(i);
                (0.5 * (lo + hi), 0.5 * (hi - lo))
            })
            .unzip();
        IkController {
            net,
            model: model.clone(),
            mask,
            dof_names,
            mid,
            half,
        }
    }

    /// The robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The enabled joints.
    pub fn mask(&self) -> &DofMask {
        &self.mask
    }

    /// Full joint vectors for a batch of targets, computed with `params` (the network's
    /// shape, other values), appended to `out` (one vector per target).
    pub fn joints_with(
        &self,
        params: &[f32],
        targets: &[[f64; 3]],
        ws: &mut Workspace,
        out: &mut Vec<Vec<f64>>,
    ) {
        let x: Vec<f32> = targets
            .iter()
            .flat_map(|t| {
                (0..3).map(move |k| {
                    let c = 0.5 * (TARGET_LOW[k] + TARGET_HIGH[k]);
                    let h = 0.5 * (TARGET_HIGH[k] - TARGET_LOW[k]);
                    ((t[k] - c) / h) as f32
                })
            })
            .collect();
        let y = self.net.forward_with(params, &x, targets.len(), ws);
        let n = self.mask.count();
        for row in y.chunks_exact(n) {
            let mut q = self.model.rest_pose().to_vec();
            for (k, &i) in self.mask.indices().iter().enumerate() {
                q[i] = self.mid[k] + self.half[k] * (row[k] as f64).tanh();
            }
            out.push(q);
        }
    }

    /// The full joint vector the controller commands for one target.
    pub fn solve(&self, target: [f64; 3]) -> Vec<f64> {
        let mut out = Vec::with_capacity(1);
        self.joints_with(
            self.net.params(),
            &[target],
            &mut Workspace::default(),
            &mut out,
        );
        out.pop().unwrap_or_else(|| self.model.rest_pose().to_vec())
    }

    /// Save the network (safetensors + config.json) and `controller.txt` (robot, DoFs).
    pub fn save(&self, dir: &Path) -> Result<(), BlackboxError> {
        self.net.save(dir)?;
        let text = format!(
            "robot = {}\ndof = {}\ninput = box -0.5..0.5, -0.5..0.5, 0..0.5 -> [-1, 1]\noutput = mid + half * tanh(y)\n",
            self.model.name(),
            self.dof_names.join(",")
        );
        praxis_report::write_atomic(&dir.join("controller.txt"), text.as_bytes())?;
        Ok(())
    }

    /// Load a controller saved by [`IkController::save`] for `model`.
    pub fn load(model: &RobotModel, dir: &Path) -> Result<IkController, BlackboxError> {
        let path = dir.join("controller.txt");
        let text = std::fs::read_to_string(&path).map_err(|e| BlackboxError::BadModel {
            path: path.clone(),
            why: e.to_string(),
        })?;
        let dof: Vec<String> = text
            .lines()
            .find_map(|l| l.strip_prefix("dof = "))
            .ok_or_else(|| BlackboxError::BadModel {
                path: path.clone(),
                why: "no 'dof = …' line".into(),
            })?
            .split(',')
            .map(|s| s.trim().to_owned())
            .collect();
        let mask = DofMask::from_names(model, &dof)?;
        let net = Mlp::load(dir)?;
        if net.input_dim() != 3 || net.output_dim() != mask.count() {
            return Err(BlackboxError::BadModel {
                path: dir.join("weights.safetensors"),
                why: format!(
                    "network {:?} does not map 3 inputs to {} joints",
                    net.sizes(),
                    mask.count()
                ),
            });
        }
        Ok(Self::with_net(model, mask, dof, net))
    }
}
