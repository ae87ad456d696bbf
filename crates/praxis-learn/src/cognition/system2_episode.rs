//! System 2: one inertia-weight PSO episode for one target (seed 000 §III.E, Fig 7); every
//! particle evaluation is a simulated attempt.

use praxis_optim::{Bounds, Optimizer, Pso, PsoConfig};

use super::{Attempts, Who};

/// System 2's settings (the paper's: 3 particles, C1 = C2 = 2, ω decaying by 0.95).
#[derive(Debug, Clone, PartialEq)]
pub struct System2Config {
    /// The swarm (its `start` and `seed` are each episode's own).
    pub swarm: PsoConfig,
    /// Most iterations of an episode.
    pub iterations: usize,
    /// An episode also stops after this many iterations without a better fitness.
    pub stall: usize,
}

/// What one System 2 episode did.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// Best fitness after each iteration.
    pub best_fitness: Vec<f64>,
    /// Mean fitness of each iteration's particles.
    pub mean_fitness: Vec<f64>,
    /// The first accepted command, if any (it joined System 1's data).
    pub solution: Option<Vec<f64>>,
    /// The best command seen.
    pub best: Vec<f64>,
    /// Attempts executed.
    pub attempts: u64,
}

/// Run System 2 for `target` from `start` (System 1's proposal), the swarm drawn uniformly
/// within `start ± spread` in `[0, 1]ⁿ`. The first accepted attempt joins the task's data
/// ([`Attempts::remember`]) and ends the episode; so do `stall` iterations without a better
/// fitness, or `iterations`.
pub fn system2_episode<T: Attempts + ?Sized>(
    task: &mut T,
    config: &System2Config,
    target: T::Target,
    start: &[f64],
    spread: &[f64],
    seed: u64,
) -> Result<Episode, T::Error> {
    let n = start.len();
    let mut pso = Pso::new(
        Bounds::uniform(n, 0.0, 1.0)?,
        PsoConfig {
            start: Some((start.to_vec(), spread.to_vec())),
            seed,
            ..config.swarm.clone()
        },
    )?;
    let mut ep = Episode {
        best_fitness: Vec::new(),
        mean_fitness: Vec::new(),
        solution: None,
        best: start.to_vec(),
        attempts: 0,
    };
    let mut best_f = f64::NEG_INFINITY;
    let mut stall = 0;
    for _ in 0..config.iterations {
        let xs = pso.ask();
        let mut costs = Vec::with_capacity(xs.len());
        let mut sum = 0.0;
        for x in &xs {
            let (a, outcome) = task.attempt(target, x, Who::System2)?;
            ep.attempts += 1;
            if a.accepted && ep.solution.is_none() {
                task.remember(x, &outcome);
                ep.solution = Some(x.clone());
            }
            if a.fitness > best_f + 1e-9 {
                best_f = a.fitness;
                ep.best.clone_from(x);
                stall = 0;
            }
            sum += a.fitness;
            costs.push(-a.fitness);
        }
        pso.tell(&costs)?;
        ep.best_fitness.push(best_f);
        ep.mean_fitness.push(sum / xs.len() as f64);
        if ep.solution.is_some() {
            break;
        }
        stall += 1;
        if stall > config.stall {
            break;
        }
    }
    Ok(ep)
}
