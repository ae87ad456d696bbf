use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

use crate::optimizer::check_costs;
use crate::{OptimError, Optimizer};

/// Configuration of the evolution strategy.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EsConfig {
    /// Antithetic pairs per generation (population = 2 × pairs).
    pub pairs: usize,
    /// Perturbation scale σ.
    pub sigma: f64,
    /// Adam learning rate on the search gradient.
    pub learning_rate: f64,
    /// L2 weight decay added to the gradient.
    pub weight_decay: f64,
    /// Seed.
    pub seed: u64,
}

impl Default for EsConfig {
    fn default() -> Self {
        EsConfig {
            pairs: 25,
            sigma: 0.05,
            learning_rate: 0.02,
            weight_decay: 0.0,
            seed: 0,
        }
    }
}

/// An OpenAI-style evolution strategy (Salimans et al. 2017) for very high dimensions:
/// candidates `θ ± σ εₖ` (antithetic), costs turned into centred ranks in [−0.5, 0.5],
/// search gradient `ĝ = Σₖ (r⁺ₖ − r⁻ₖ) εₖ / (2 n σ)`, and an Adam step on θ. Memory is
/// O(dim · pairs); no covariance matrix.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct EvolutionStrategy {
    config: EsConfig,
    theta: Vec<f64>,
    /// The last `ask`'s noise, used by the `tell` that follows it (not kept in a saved
    /// state: the next `ask` draws it anew).
    #[serde(skip)]
    eps: Vec<Vec<f64>>,
    m: Vec<f64>,
    v: Vec<f64>,
    t: i32,
    rng: ChaCha8Rng,
    best: Vec<f64>,
    best_cost: f64,
    asked: usize,
}

impl EvolutionStrategy {
    /// Start the search at `theta`.
    pub fn new(theta: Vec<f64>, config: EsConfig) -> Result<EvolutionStrategy, OptimError> {
        if config.pairs == 0 {
            return Err(OptimError::InvalidConfig {
                field: "pairs",
                value: 0.0,
                why: "need at least one antithetic pair",
            });
        }
        for (field, v) in [
            ("sigma", config.sigma),
            ("learning_rate", config.learning_rate),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(OptimError::InvalidConfig {
                    field,
                    value: v,
                    why: "must be a positive number",
                });
            }
        }
        let d = theta.len();
        Ok(EvolutionStrategy {
            rng: ChaCha8Rng::seed_from_u64(config.seed),
            best: theta.clone(),
            theta,
            eps: Vec::new(),
            m: vec![0.0; d],
            v: vec![0.0; d],
            t: 0,
            best_cost: f64::INFINITY,
            asked: 0,
            config,
        })
    }

    /// Change the Adam learning rate (for schedules).
    pub fn set_learning_rate(&mut self, lr: f64) {
        if lr.is_finite() && lr > 0.0 {
            self.config.learning_rate = lr;
        }
    }

    /// Adam's current learning rate.
    pub fn learning_rate(&self) -> f64 {
        self.config.learning_rate
    }

    /// The current search centre θ.
    pub fn center(&self) -> &[f64] {
        &self.theta
    }

    /// The next generation's noise seeds, one per antithetic pair (what `ask` draws first).
    /// With [`EvolutionStrategy::candidates`] and [`EvolutionStrategy::tell_seeds`] a
    /// generation is split across processes that each hold a copy of the strategy: only
    /// these seeds, the learning rate and the costs need to travel (Salimans et al.), and
    /// the result equals `ask`/`tell`'s bit for bit.
    pub fn draw_seeds(&mut self) -> Vec<u64> {
        (0..self.config.pairs).map(|_| self.rng.random()).collect()
    }

    /// The candidates `θ + σε, θ − σε` of the pairs with the given noise seeds, in `ask`'s
    /// order (two per seed).
    pub fn candidates(&self, seeds: &[u64]) -> Vec<Vec<f64>> {
        self.perturb(&self.noise(seeds))
    }

    /// The noise ε of each seed's pair (what `candidates` perturbs θ by).
    pub fn noise(&self, seeds: &[u64]) -> Vec<Vec<f64>> {
        noise(seeds, self.theta.len())
    }

    /// The candidates of pairs whose noise is given ([`EvolutionStrategy::noise`]).
    pub fn candidates_from_noise(&self, eps: &[Vec<f64>]) -> Vec<Vec<f64>> {
        self.perturb(eps)
    }

    /// `tell` for a generation drawn by [`EvolutionStrategy::draw_seeds`]: `costs` holds two
    /// per seed, in [`EvolutionStrategy::candidates`]' order.
    pub fn tell_seeds(&mut self, seeds: &[u64], costs: &[f64]) -> Result<(), OptimError> {
        let eps = self.noise(seeds);
        self.tell_noise(eps, costs)
    }

    /// [`EvolutionStrategy::tell_seeds`] with the generation's noise already drawn (one
    /// vector per pair, in order): a worker reuses the noise of the pairs it evaluated.
    pub fn tell_noise(&mut self, eps: Vec<Vec<f64>>, costs: &[f64]) -> Result<(), OptimError> {
        if eps.len() != self.config.pairs || eps.iter().any(|e| e.len() != self.theta.len()) {
            return Err(OptimError::InvalidConfig {
                field: "seeds",
                value: eps.len() as f64,
                why: "need one noise seed (vector of the centre's length) per antithetic pair",
            });
        }
        self.eps = eps;
        self.asked = 2 * self.eps.len();
        self.tell(costs)
    }

    fn perturb(&self, eps: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let s = self.config.sigma;
        let theta = &self.theta;
        eps.par_iter()
            .flat_map_iter(|e| {
                [
                    theta
                        .iter()
                        .zip(e)
                        .map(|(t, e)| t + s * e)
                        .collect::<Vec<f64>>(),
                    theta
                        .iter()
                        .zip(e)
                        .map(|(t, e)| t - s * e)
                        .collect::<Vec<f64>>(),
                ]
            })
            .collect()
    }
}

/// The noise of each pair: one seeded stream per pair, drawn in parallel (the same noise
/// for any thread count).
fn noise(seeds: &[u64], d: usize) -> Vec<Vec<f64>> {
    seeds
        .par_iter()
        .map(|&s| {
            let mut rng = ChaCha8Rng::seed_from_u64(s);
            (0..d)
                .map(|_| rng.sample::<f64, _>(StandardNormal))
                .collect()
        })
        .collect()
}

impl Optimizer for EvolutionStrategy {
    fn name(&self) -> &'static str {
        "es"
    }
    fn dim(&self) -> usize {
        self.theta.len()
    }
    fn ask(&mut self) -> Vec<Vec<f64>> {
        let seeds = self.draw_seeds();
        self.eps = noise(&seeds, self.theta.len());
        let out = self.perturb(&self.eps);
        self.asked = out.len();
        out
    }
    fn tell(&mut self, costs: &[f64]) -> Result<(), OptimError> {
        check_costs(costs, self.asked)?;
        // Track the best evaluated candidate.
        for (k, &c) in costs.iter().enumerate() {
            if c < self.best_cost {
                self.best_cost = c;
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                let e = &self.eps[k / 2];
                self.best = self
                    .theta
                    .iter()
                    .zip(e)
                    .map(|(t, e)| t + sign * self.config.sigma * e)
                    .collect();
            }
        }
        // Centred ranks: the lowest cost gets −0.5, the highest +0.5.
        let n = costs.len();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| costs[a].total_cmp(&costs[b]));
        let mut rank = vec![0.0; n];
        for (r, &i) in order.iter().enumerate() {
            rank[i] = if n > 1 {
                r as f64 / (n - 1) as f64 - 0.5
            } else {
                0.0
            };
        }
        let mut g = vec![0.0; self.theta.len()];
        for (k, e) in self.eps.iter().enumerate() {
            let w = rank[2 * k] - rank[2 * k + 1];
            for (gi, ei) in g.iter_mut().zip(e) {
                *gi += w * ei;
            }
        }
        let scale = 1.0 / (n as f64 * self.config.sigma);
        self.t += 1;
        let (b1, b2, eps): (f64, f64, f64) = (0.9, 0.999, 1e-8);
        let (c1, c2) = (1.0 - b1.powi(self.t), 1.0 - b2.powi(self.t));
        let (lr, wd) = (self.config.learning_rate, self.config.weight_decay);
        let moments = self.m.iter_mut().zip(self.v.iter_mut());
        for ((theta, (m, v)), g) in self.theta.iter_mut().zip(moments).zip(&g) {
            let gi = g * scale + wd * *theta;
            *m = b1 * *m + (1.0 - b1) * gi;
            *v = b2 * *v + (1.0 - b2) * gi * gi;
            *theta -= lr * (*m / c1) / ((*v / c2).sqrt() + eps);
        }
        Ok(())
    }
    fn best(&self) -> (&[f64], f64) {
        (&self.best, self.best_cost)
    }
    fn solution(&self) -> &[f64] {
        &self.theta
    }
}
