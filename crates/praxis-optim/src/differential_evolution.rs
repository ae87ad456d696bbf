use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::optimizer::check_costs;
use crate::{Bounds, OptimError, Optimizer};

/// Configuration of differential evolution; the defaults are SciPy's
/// `differential_evolution` defaults (the thesis's setting).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DeConfig {
    /// Population = `popsize × dim` (SciPy: 15), unless `population` is set.
    pub popsize: usize,
    /// A fixed population size instead (for high dimensions).
    pub population: Option<usize>,
    /// Mutation F drawn per generation uniformly in this range (SciPy: dithering (0.5, 1)).
    pub mutation: (f64, f64),
    /// Crossover probability CR (SciPy: 0.7).
    pub recombination: f64,
    /// Seed.
    pub seed: u64,
}

impl Default for DeConfig {
    fn default() -> Self {
        DeConfig {
            popsize: 15,
            population: None,
            mutation: (0.5, 1.0),
            recombination: 0.7,
            seed: 0,
        }
    }
}

/// The best1bin trial vector: `b' = best + F (x_r0 − x_r1)`, then binomial crossover with
/// the target: coordinate `j` comes from `b'` where `crossover[j]` is set, else from the
/// target. (SciPy forces one random coordinate into `crossover`.)
pub fn best1bin_trial(
    best: &[f64],
    x_r0: &[f64],
    x_r1: &[f64],
    target: &[f64],
    f: f64,
    crossover: &[bool],
) -> Vec<f64> {
    (0..target.len())
        .map(|j| {
            if crossover[j] {
                best[j] + f * (x_r0[j] - x_r1[j])
            } else {
                target[j]
            }
        })
        .collect()
}

/// Differential evolution, strategy best1bin with SciPy's defaults: Latin-hypercube
/// initialisation, dithered mutation, binomial crossover, out-of-bounds coordinates
/// redrawn uniformly, greedy one-to-one selection. Updating is *deferred* (a whole
/// generation of trials is evaluated together, as SciPy does with `workers`), so it
/// evaluates in parallel and is deterministic for a seed.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct DifferentialEvolution {
    config: DeConfig,
    bounds: Bounds,
    rng: ChaCha8Rng,
    pop: Vec<Vec<f64>>,
    cost: Vec<f64>,
    best: usize,
    trials: Vec<Vec<f64>>,
    initialised: bool,
}

impl DifferentialEvolution {
    /// A population in `bounds`.
    pub fn new(bounds: Bounds, config: DeConfig) -> Result<DifferentialEvolution, OptimError> {
        let d = bounds.dim();
        let n = config.population.unwrap_or(config.popsize * d).max(5);
        if !(0.0..=1.0).contains(&config.recombination) {
            return Err(OptimError::InvalidConfig {
                field: "recombination",
                value: config.recombination,
                why: "must lie in [0, 1]",
            });
        }
        let (lo, hi) = config.mutation;
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi <= 2.0) {
            return Err(OptimError::InvalidConfig {
                field: "mutation",
                value: lo,
                why: "must be a range within [0, 2]",
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        // Latin hypercube: each coordinate's n strata, shuffled.
        let mut pop = vec![vec![0.0; d]; n];
        #[allow(clippy::needless_range_loop)] // column-wise fill of a row-major population
        for j in 0..d {
            let mut strata: Vec<usize> = (0..n).collect();
            strata.shuffle(&mut rng);
            for (i, s) in strata.into_iter().enumerate() {
                let u = (s as f64 + rng.random::<f64>()) / n as f64;
                pop[i][j] = bounds.low[j] + u * bounds.width(j);
            }
        }
        Ok(DifferentialEvolution {
            cost: vec![f64::INFINITY; n],
            trials: pop.clone(),
            pop,
            best: 0,
            rng,
            bounds,
            config,
            initialised: false,
        })
    }

    /// Population size.
    pub fn population_size(&self) -> usize {
        self.pop.len()
    }

    fn make_trials(&mut self) {
        let n = self.pop.len();
        let d = self.bounds.dim();
        let (lo, hi) = self.config.mutation;
        let f = if hi > lo {
            self.rng.random_range(lo..hi)
        } else {
            lo
        };
        let best = self.pop[self.best].clone();
        let mut trials = Vec::with_capacity(n);
        for i in 0..n {
            let mut r = [0usize; 2];
            let mut k = 0;
            while k < 2 {
                let c = self.rng.random_range(0..n);
                if c != i && !r[..k].contains(&c) {
                    r[k] = c;
                    k += 1;
                }
            }
            let fill = self.rng.random_range(0..d);
            let crossover: Vec<bool> = (0..d)
                .map(|j| j == fill || self.rng.random::<f64>() < self.config.recombination)
                .collect();
            let mut t = best1bin_trial(
                &best,
                &self.pop[r[0]],
                &self.pop[r[1]],
                &self.pop[i],
                f,
                &crossover,
            );
            for (j, v) in t.iter_mut().enumerate() {
                if *v < self.bounds.low[j] || *v > self.bounds.high[j] {
                    *v = self
                        .rng
                        .random_range(self.bounds.low[j]..=self.bounds.high[j]);
                }
            }
            trials.push(t);
        }
        self.trials = trials;
    }
}

impl Optimizer for DifferentialEvolution {
    fn name(&self) -> &'static str {
        "de"
    }
    fn dim(&self) -> usize {
        self.bounds.dim()
    }
    fn ask(&mut self) -> Vec<Vec<f64>> {
        if self.initialised {
            self.make_trials();
        } else {
            self.trials = self.pop.clone();
        }
        self.trials.clone()
    }
    fn tell(&mut self, costs: &[f64]) -> Result<(), OptimError> {
        check_costs(costs, self.trials.len())?;
        for (i, &c) in costs.iter().enumerate() {
            if !self.initialised || c <= self.cost[i] {
                self.cost[i] = c;
                self.pop[i].clone_from(&self.trials[i]);
            }
        }
        self.initialised = true;
        self.best = (0..self.pop.len())
            .min_by(|&a, &b| self.cost[a].total_cmp(&self.cost[b]))
            .unwrap_or(0);
        Ok(())
    }
    fn best(&self) -> (&[f64], f64) {
        (&self.pop[self.best], self.cost[self.best])
    }
}
