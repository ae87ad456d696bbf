use super::{IkController, IkObjective};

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

/// Evaluate `params` of the controller's network on `targets`.
pub fn evaluate(
    controller: &IkController,
    params: &[f32],
    targets: &[[f64; 3]],
) -> Result<Accuracy, super::BlackboxError> {
    let objective = IkObjective::new(controller.clone(), 1.0)?;
    let e = objective.errors(params, targets);
    let mut d: Vec<f64> = e.iter().map(|x| x.0).collect();
    d.sort_by(f64::total_cmp);
    let n = d.len().max(1);
    let pick = |q: f64| {
        d.get(((q * (n - 1) as f64).round() as usize).min(n - 1))
            .copied()
            .unwrap_or(f64::NAN)
    };
    Ok(Accuracy {
        targets: d.len(),
        mean_error: d.iter().sum::<f64>() / n as f64,
        median_error: pick(0.5),
        p95_error: pick(0.95),
        crash_rate: e.iter().filter(|x| x.1).count() as f64 / n as f64,
    })
}
