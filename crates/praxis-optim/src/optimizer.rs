use crate::OptimError;

/// An ask/tell optimiser: `ask` hands out candidates, `tell` receives their costs in the
/// same order. One `ask` + `tell` is a generation.
pub trait Optimizer {
    /// The optimiser's name (`pso`, `de`, `es`).
    fn name(&self) -> &'static str;
    /// Dimension of the search space.
    fn dim(&self) -> usize;
    /// Candidates to evaluate next.
    fn ask(&mut self) -> Vec<Vec<f64>>;
    /// Their costs.
    fn tell(&mut self, costs: &[f64]) -> Result<(), OptimError>;
    /// The best candidate and cost seen so far (`f64::INFINITY` before the first `tell`).
    fn best(&self) -> (&[f64], f64);
    /// The optimiser's current answer: the best candidate, or for a distribution-based
    /// method (ES) its centre, which is what it converges to.
    fn solution(&self) -> &[f64] {
        self.best().0
    }
}

/// Check a `tell`.
pub(crate) fn check_costs(costs: &[f64], expected: usize) -> Result<(), OptimError> {
    if costs.len() != expected {
        return Err(OptimError::CountMismatch {
            expected,
            got: costs.len(),
        });
    }
    if let Some(index) = costs.iter().position(|c| c.is_nan()) {
        return Err(OptimError::NanCost { index });
    }
    Ok(())
}
