use std::sync::RwLock;

use praxis_optim::Objective;

use super::BlackboxError;
use crate::ik::{IkController, PoseErrors};

/// The black-box loss of Algorithm 3.2 over the current episode's targets: for each target
/// the distance from the gripper to it, or `crash_penalty` when the commanded pose hits the
/// floor or the arm; averaged over the episode. Candidates are flat weight vectors.
pub struct IkObjective {
    controller: IkController,
    errors: PoseErrors,
    targets: RwLock<Vec<[f64; 3]>>,
    crash_penalty: f64,
}

impl std::fmt::Debug for IkObjective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IkObjective")
            .field("crash_penalty", &self.crash_penalty)
            .finish()
    }
}

impl IkObjective {
    /// The objective for a controller's network shape.
    pub fn new(controller: IkController, crash_penalty: f64) -> Result<IkObjective, BlackboxError> {
        Ok(IkObjective {
            errors: PoseErrors::new(&controller)?,
            controller,
            targets: RwLock::new(Vec::new()),
            crash_penalty,
        })
    }

    /// Set the episode every following evaluation is scored on.
    pub fn set_targets(&self, targets: Vec<[f64; 3]>) {
        if let Ok(mut t) = self.targets.write() {
            *t = targets;
        }
    }

    /// Per-target (error, crashed) for weights `params` on `targets`.
    pub fn errors(&self, params: &[f32], targets: &[[f64; 3]]) -> Vec<(f64, bool)> {
        self.errors.of_params(&self.controller, params, targets)
    }

    /// The loss of `params` on `targets` (mean of distance or crash penalty).
    pub fn loss(&self, params: &[f32], targets: &[[f64; 3]]) -> f64 {
        let e = self.errors(params, targets);
        e.iter()
            .map(|&(d, crashed)| if crashed { self.crash_penalty } else { d })
            .sum::<f64>()
            / e.len().max(1) as f64
    }
}

impl Objective for IkObjective {
    fn dim(&self) -> usize {
        self.controller.net.num_params()
    }
    fn evaluate(&self, x: &[f64]) -> f64 {
        let params: Vec<f32> = x.iter().map(|&v| v as f32).collect();
        let targets = match self.targets.read() {
            Ok(t) => t.clone(),
            Err(_) => return f64::INFINITY,
        };
        self.loss(&params, &targets)
    }
}
