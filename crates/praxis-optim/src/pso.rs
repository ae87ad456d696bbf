use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::optimizer::check_costs;
use crate::{Bounds, OptimError, Optimizer};

/// Configuration of the inertia-weight particle swarm.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PsoConfig {
    /// Swarm size (the pitching paper uses 3).
    pub particles: usize,
    /// Cognitive coefficient C1 (paper: 2).
    pub c1: f64,
    /// Social coefficient C2 (paper: 2).
    pub c2: f64,
    /// Initial inertia weight ω₀.
    pub inertia: f64,
    /// Inertia decay per iteration, ω_{i+1} = decay · ω_i (paper Eq 8: 0.95).
    pub inertia_decay: f64,
    /// Velocity clamp as a fraction of each coordinate's range.
    pub max_velocity: f64,
    /// Initial swarm: `Some((center, spread))` draws particles uniformly within
    /// `center ± spread` (the paper starts around System 1's output); `None` draws them
    /// uniformly in the bounds.
    pub start: Option<(Vec<f64>, Vec<f64>)>,
    /// Seed.
    pub seed: u64,
}

impl Default for PsoConfig {
    fn default() -> Self {
        PsoConfig {
            particles: 3,
            c1: 2.0,
            c2: 2.0,
            inertia: 0.9,
            inertia_decay: 0.95,
            max_velocity: 0.2,
            start: None,
            seed: 0,
        }
    }
}

/// Inertia-weight PSO (pitching paper §III.B): velocity Eq 7
/// `v ← ω v + C1 r1 (pbest − x) + C2 r2 (gbest − x)`, position Eq 6 `x ← x + v`,
/// inertia Eq 8 `ω ← 0.95 ω`; velocities and positions clamped to the bounds.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Pso {
    config: PsoConfig,
    bounds: Bounds,
    rng: ChaCha8Rng,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    pbest: Vec<Vec<f64>>,
    pbest_cost: Vec<f64>,
    gbest: Vec<f64>,
    gbest_cost: f64,
    inertia: f64,
    started: bool,
}

impl Pso {
    /// A swarm in `bounds`.
    pub fn new(bounds: Bounds, config: PsoConfig) -> Result<Pso, OptimError> {
        if config.particles == 0 {
            return Err(OptimError::InvalidConfig {
                field: "particles",
                value: 0.0,
                why: "need at least one particle",
            });
        }
        for (field, v) in [
            ("c1", config.c1),
            ("c2", config.c2),
            ("inertia", config.inertia),
            ("inertia_decay", config.inertia_decay),
            ("max_velocity", config.max_velocity),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(OptimError::InvalidConfig {
                    field,
                    value: v,
                    why: "must be a finite non-negative number",
                });
            }
        }
        let d = bounds.dim();
        if let Some((c, s)) = &config.start
            && (c.len() != d || s.len() != d)
        {
            return Err(OptimError::WrongDimension {
                expected: d,
                got: c.len().min(s.len()),
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let x: Vec<Vec<f64>> = (0..config.particles)
            .map(|_| {
                let mut p: Vec<f64> = (0..d)
                    .map(|i| match &config.start {
                        Some((c, s)) if s[i] > 0.0 => c[i] + rng.random_range(-s[i]..=s[i]),
                        Some((c, _)) => c[i],
                        None => rng.random_range(bounds.low[i]..=bounds.high[i]),
                    })
                    .collect();
                bounds.clamp(&mut p);
                p
            })
            .collect();
        let v = (0..config.particles)
            .map(|_| {
                (0..d)
                    .map(|i| {
                        let vm = config.max_velocity * bounds.width(i);
                        if vm > 0.0 {
                            rng.random_range(-vm..=vm) * 0.1
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        Ok(Pso {
            pbest: x.clone(),
            pbest_cost: vec![f64::INFINITY; config.particles],
            gbest: x[0].clone(),
            gbest_cost: f64::INFINITY,
            inertia: config.inertia,
            x,
            v,
            rng,
            bounds,
            config,
            started: false,
        })
    }

    /// The current inertia weight.
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// The particles' current positions.
    pub fn positions(&self) -> &[Vec<f64>] {
        &self.x
    }

    fn advance(&mut self) {
        let d = self.bounds.dim();
        for p in 0..self.x.len() {
            for i in 0..d {
                let (r1, r2): (f64, f64) = (self.rng.random(), self.rng.random());
                let vm = self.config.max_velocity * self.bounds.width(i);
                let v = self.inertia * self.v[p][i]
                    + self.config.c1 * r1 * (self.pbest[p][i] - self.x[p][i])
                    + self.config.c2 * r2 * (self.gbest[i] - self.x[p][i]);
                self.v[p][i] = v.clamp(-vm, vm);
                self.x[p][i] += self.v[p][i];
            }
            self.bounds.clamp(&mut self.x[p]);
        }
        self.inertia *= self.config.inertia_decay;
    }
}

impl Optimizer for Pso {
    fn name(&self) -> &'static str {
        "pso"
    }
    fn dim(&self) -> usize {
        self.bounds.dim()
    }
    fn ask(&mut self) -> Vec<Vec<f64>> {
        if self.started {
            self.advance();
        }
        self.started = true;
        self.x.clone()
    }
    fn tell(&mut self, costs: &[f64]) -> Result<(), OptimError> {
        check_costs(costs, self.x.len())?;
        for (p, &c) in costs.iter().enumerate() {
            if c < self.pbest_cost[p] {
                self.pbest_cost[p] = c;
                self.pbest[p].clone_from(&self.x[p]);
            }
            if c < self.gbest_cost {
                self.gbest_cost = c;
                self.gbest.clone_from(&self.x[p]);
            }
        }
        Ok(())
    }
    fn best(&self) -> (&[f64], f64) {
        (&self.gbest, self.gbest_cost)
    }
}
