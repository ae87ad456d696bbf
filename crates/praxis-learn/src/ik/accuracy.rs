use praxis_nn::Workspace;
use praxis_robot::{CollisionChecker, KinematicTree};

use super::{IkController, IkLearnError};

/// Accuracy of a controller on held-out targets.
#[derive(Debug, Clone, PartialEq)]
pub struct Accuracy {
    /// Targets evaluated.
    pub targets: usize,
    /// Mean distance gripper–target (m), crashed poses included.
    pub mean_error: f64,
    /// Median distance (m).
    pub median_error: f64,
    /// 95th-percentile distance (m).
    pub p95_error: f64,
    /// Fraction of commanded poses that hit the floor or the arm.
    pub crash_rate: f64,
    /// Mean squared distance (m², thesis Eq 3.1).
    pub mse: f64,
}

impl std::fmt::Display for Accuracy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "mean error {:.4} m, median {:.4} m, p95 {:.4} m, crash rate {:.3} ({} targets)",
            self.mean_error, self.median_error, self.p95_error, self.crash_rate, self.targets
        )
    }
}

/// Per-target (distance, crashed) of the poses that weights `params` of the controller's
/// network command for `targets`: FK of the end effector and the kinematic collision check
/// (the thesis's reset-based simulation).
pub struct PoseErrors {
    kinematics: KinematicTree,
    checker: CollisionChecker,
}

impl PoseErrors {
    /// The tools for `controller`'s robot.
    pub fn new(controller: &IkController) -> Result<PoseErrors, IkLearnError> {
        Ok(PoseErrors {
            kinematics: KinematicTree::new(controller.model()),
            checker: CollisionChecker::new(controller.model())?,
        })
    }

    /// (distance, crashed) of full joint vectors `qs` against `targets`.
    pub fn of_poses(
        &self,
        controller: &IkController,
        qs: &[Vec<f64>],
        targets: &[[f64; 3]],
    ) -> Vec<(f64, bool)> {
        let ee = controller.model().end_effector();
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

    /// (distance, crashed) for each target with the network weights `params`.
    pub fn of_params(
        &self,
        controller: &IkController,
        params: &[f32],
        targets: &[[f64; 3]],
    ) -> Vec<(f64, bool)> {
        let mut qs = Vec::with_capacity(targets.len());
        controller.joints_with(params, targets, &mut Workspace::default(), &mut qs);
        self.of_poses(controller, &qs, targets)
    }
}

impl std::fmt::Debug for PoseErrors {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PoseErrors").finish_non_exhaustive()
    }
}

/// Evaluate `params` of the controller's network on `targets`.
pub fn evaluate(
    controller: &IkController,
    params: &[f32],
    targets: &[[f64; 3]],
) -> Result<Accuracy, IkLearnError> {
    let e = PoseErrors::new(controller)?.of_params(controller, params, targets);
    Ok(Accuracy::from_errors(&e))
}

impl Accuracy {
    /// Summarise per-target (distance, crashed) pairs.
    pub fn from_errors(e: &[(f64, bool)]) -> Accuracy {
        let mut d: Vec<f64> = e.iter().map(|x| x.0).collect();
        d.sort_by(f64::total_cmp);
        let n = d.len().max(1);
        let pick = |q: f64| {
            d.get(((q * (n - 1) as f64).round() as usize).min(n - 1))
                .copied()
                .unwrap_or(f64::NAN)
        };
        Accuracy {
            targets: d.len(),
            mean_error: d.iter().sum::<f64>() / n as f64,
            median_error: pick(0.5),
            p95_error: pick(0.95),
            crash_rate: e.iter().filter(|x| x.1).count() as f64 / n as f64,
            mse: d.iter().map(|x| x * x).sum::<f64>() / n as f64,
        }
    }
}
