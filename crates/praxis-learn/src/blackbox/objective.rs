use std::sync::RwLock;

use praxis_nn::Workspace;
use praxis_optim::Objective;
use praxis_robot::{CollisionChecker, KinematicTree};

use super::{BlackboxError, IkController};

/// The black-box loss of Algorithm 3.2 over the current episode's targets: for each target
/// the distance from the gripper to it, or `crash_penalty` when the commanded pose hits the
/// floor or the arm; averaged over the episode. Candidates are flat weight vectors.
pub struct IkObjective {
    controller: IkController,
    kinematics: KinematicTree,
    checker: CollisionChecker,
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
        let model = controller.model().clone();
        Ok(IkObjective {
            kinematics: KinematicTree::new(&model),
            checker: CollisionChecker::new(&model)?,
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
        let mut ws = Workspace::default();
        let mut qs = Vec::with_capacity(targets.len());
        self.controller
            .joints_with(params, targets, &mut ws, &mut qs);
        let ee = self.controller.model().end_effector();
        let mut frames = self.kinematics.frames_buffer();
        let mut scratch = self.checker.scratch();
        qs.iter()
            .zip(targets)
            .map(|(q, t)| {
                let p = match self.kinematics.forward_link(q, ee, &mut frames) {
                    Ok(f) => f.translation,
                    Err(_) => return (f64::INFINITY, true),
                };
                let d = ((p.x - t[0]).powi(2) + (p.y - t[1]).powi(2) + (p.z - t[2]).powi(2)).sqrt();
                let crashed = !matches!(self.checker.check_with(q, &mut scratch), Ok(None));
                (d, crashed)
            })
            .collect()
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
