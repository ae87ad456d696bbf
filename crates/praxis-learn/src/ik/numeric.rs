//! The numeric IK baseline: praxis-robot's damped-least-squares solver with random restarts,
//! scored on the same targets and with the same [`Accuracy`] as the learned controllers.

use std::time::Instant;

use nalgebra::Vector3;
use praxis_robot::{IkError, IkSolverBuilder, IkTarget};

use super::{Accuracy, IkController, IkLearnError, PoseErrors};

/// How the numeric solver did.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericIkReport {
    /// Accuracy of its answers (the best pose found when a solve did not converge).
    pub accuracy: Accuracy,
    /// Wall time per target (ms).
    pub ms_per_query: f64,
    /// Targets whose solve did not reach the 0.1 mm tolerance.
    pub not_converged: usize,
    /// The full joint vector found for each target.
    pub poses: Vec<Vec<f64>>,
}

/// Solve every target numerically for the joints `controller` drives (its robot and DoF
/// mask), starting at the rest pose, restarts seeded by `seed`.
pub fn numeric_ik(
    controller: &IkController,
    targets: &[[f64; 3]],
    seed: u64,
) -> Result<NumericIkReport, IkLearnError> {
    let mut solver = IkSolverBuilder::new(controller.model())
        .dof_mask(controller.mask().clone())
        .seed(seed)
        .build();
    let start = Instant::now();
    let mut qs = Vec::with_capacity(targets.len());
    let mut not_converged = 0;
    for t in targets {
        let q = match solver.solve(&IkTarget::Position(Vector3::new(t[0], t[1], t[2]))) {
            Ok(s) => s.q,
            Err(IkError::NotConverged { best, .. }) => {
                not_converged += 1;
                best
            }
            Err(IkError::TargetNotFinite) => {
                return Err(IkLearnError::Config {
                    field: "targets",
                    why: "a target is not finite".into(),
                });
            }
            Err(IkError::Lookup(e)) => return Err(e.into()),
        };
        qs.push(q);
    }
    let ms_per_query = 1e3 * start.elapsed().as_secs_f64() / targets.len().max(1) as f64;
    let e = PoseErrors::new(controller)?.of_poses(controller, &qs, targets);
    Ok(NumericIkReport {
        accuracy: Accuracy::from_errors(&e),
        ms_per_query,
        not_converged,
        poses: qs,
    })
}
