use rayon::prelude::*;

/// Something to minimise.
///
/// `evaluate_population` evaluates a generation; the default runs [`Objective::evaluate`]
/// in parallel with rayon (order-preserving, so results do not depend on the thread count).
/// Objectives that can batch (e.g. a population of networks on common targets) override it.
pub trait Objective: Sync {
    /// Dimension of the search space.
    fn dim(&self) -> usize;
    /// The cost of one candidate (lower is better; must not be NaN).
    fn evaluate(&self, x: &[f64]) -> f64;
    /// The costs of many candidates.
    fn evaluate_population(&self, xs: &[Vec<f64>]) -> Vec<f64> {
        xs.par_iter().map(|x| self.evaluate(x)).collect()
    }
}
