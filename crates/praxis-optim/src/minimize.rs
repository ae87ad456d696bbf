use std::time::Instant;

use crate::{Objective, OptimError, Optimizer};

/// When [`minimize`] stops (whichever comes first; unset criteria never stop it).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StopCriteria {
    /// Total objective evaluations.
    pub max_evaluations: Option<usize>,
    /// Generations (ask/tell rounds).
    pub max_generations: Option<usize>,
    /// Wall-clock seconds.
    pub max_seconds: Option<f64>,
    /// Stop once the best cost is at or below this.
    pub target_cost: Option<f64>,
    /// Stop when the best cost improved by less than `stall_tolerance` over this many generations.
    pub stall_generations: Option<usize>,
    /// See `stall_generations`.
    pub stall_tolerance: f64,
}

/// One generation, as reported to the progress callback.
#[derive(Debug, Clone, PartialEq)]
pub struct Generation {
    /// Generation index (0-based).
    pub index: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Best cost so far.
    pub best_cost: f64,
    /// Mean cost of this generation.
    pub mean_cost: f64,
    /// Seconds since the start.
    pub seconds: f64,
}

/// The result of [`minimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The best candidate.
    pub best: Vec<f64>,
    /// Its cost.
    pub best_cost: f64,
    /// Evaluations used.
    pub evaluations: usize,
    /// Generations run.
    pub generations: usize,
    /// Why it stopped.
    pub stopped_by: &'static str,
}

/// Run `optimizer` against `objective` until a stop criterion holds, calling `on_generation`
/// after each generation.
pub fn minimize(
    optimizer: &mut dyn Optimizer,
    objective: &dyn Objective,
    stop: &StopCriteria,
    mut on_generation: impl FnMut(&Generation),
) -> Result<Summary, OptimError> {
    if optimizer.dim() != objective.dim() {
        return Err(OptimError::WrongDimension {
            expected: optimizer.dim(),
            got: objective.dim(),
        });
    }
    let start = Instant::now();
    let mut evaluations = 0;
    let mut history: Vec<f64> = Vec::new();
    let mut generation = 0;
    let stopped_by = loop {
        if stop.max_generations.is_some_and(|g| generation >= g) {
            break "max_generations";
        }
        if stop.max_evaluations.is_some_and(|e| evaluations >= e) {
            break "max_evaluations";
        }
        if stop
            .max_seconds
            .is_some_and(|s| start.elapsed().as_secs_f64() >= s)
        {
            break "max_seconds";
        }
        let candidates = optimizer.ask();
        let costs = objective.evaluate_population(&candidates);
        optimizer.tell(&costs)?;
        evaluations += candidates.len();
        let best_cost = optimizer.best().1;
        on_generation(&Generation {
            index: generation,
            evaluations,
            best_cost,
            mean_cost: costs.iter().sum::<f64>() / costs.len().max(1) as f64,
            seconds: start.elapsed().as_secs_f64(),
        });
        generation += 1;
        history.push(best_cost);
        if stop.target_cost.is_some_and(|t| best_cost <= t) {
            break "target_cost";
        }
        if let Some(w) = stop.stall_generations
            && history.len() > w
            && history[history.len() - 1 - w] - best_cost < stop.stall_tolerance
        {
            break "stalled";
        }
    };
    let (best, best_cost) = optimizer.best();
    Ok(Summary {
        best: best.to_vec(),
        best_cost,
        evaluations,
        generations: generation,
        stopped_by,
    })
}
