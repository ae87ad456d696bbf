//! Algorithm 3.2's evolution strategy with each generation evaluated by workers that hold
//! their own copy of the search (Salimans et al. 2017): per generation only the noise
//! seeds, the learning rate and the training-target stream's position go out, and only the
//! candidates' costs come back. Every worker rebuilds its slice of the population from the
//! seeds and applies every generation's costs to its copy, so all copies stay equal to the
//! driver's, and the run equals the single-process `train` of the same config bit for bit.
//!
//! [`EsWorkers`] is the transport (`praxis.ray` implements it on Ray actors);
//! [`EsReplica`] is what a worker holds; [`LocalWorkers`] runs replicas in this process.

use std::ops::Range;

use praxis_optim::EvolutionStrategy;
use praxis_robot::RobotModel;

use super::{BlackboxConfig, BlackboxError, IkObjective, OptimizerKind};
use crate::ik::{IkController, TargetStream};

/// One generation, as it travels to the workers.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EsGeneration {
    /// The generation (from 0).
    pub generation: usize,
    /// One noise seed per antithetic pair (`EvolutionStrategy::draw_seeds`).
    pub seeds: Vec<u64>,
    /// Adam's learning rate for this generation's step (the cosine schedule's value).
    pub learning_rate: f64,
    /// The training-target stream's ChaCha8 word position at the generation's start: the
    /// episode every candidate is scored on.
    pub targets_word_pos: u128,
}

/// Workers that evaluate an ES run's generations beside the driver (the transport).
pub trait EsWorkers {
    /// (Re)start every worker with the run's config, its robot (a worker in another
    /// process loads `config.robot` itself) and the strategy's state (postcard bytes of the
    /// `EvolutionStrategy`: the centre and Adam's moments, sent once).
    fn start(
        &mut self,
        config: &BlackboxConfig,
        model: &RobotModel,
        state: &[u8],
    ) -> Result<(), BlackboxError>;
    /// The costs of the generation's `2 × pairs` candidates, in `ask`'s order.
    fn evaluate(&mut self, generation: &EsGeneration) -> Result<Vec<f64>, BlackboxError>;
    /// Every worker applies the generation's costs to its copy.
    fn tell(&mut self, generation: &EsGeneration, costs: &[f64]) -> Result<(), BlackboxError>;
}

/// What a worker holds: the objective (robot, network shape, crash penalty), the target
/// stream and its copy of the strategy.
pub struct EsReplica {
    es: EvolutionStrategy,
    objective: IkObjective,
    targets: TargetStream,
    targets_per_episode: usize,
    /// The noise of the pairs this copy last evaluated (generation, first pair, noise):
    /// `tell` regenerates only the others'.
    evaluated: Option<(usize, usize, Vec<Vec<f64>>)>,
}

impl std::fmt::Debug for EsReplica {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EsReplica")
            .field("dim", &self.es.center().len())
            .finish()
    }
}

impl EsReplica {
    /// A worker's copy for `config` (an ES run) on `model` (the robot `config.robot`
    /// names), the strategy restored from `state`.
    pub fn new(
        config: &BlackboxConfig,
        model: &RobotModel,
        state: &[u8],
    ) -> Result<EsReplica, BlackboxError> {
        config.check()?;
        require_es(config)?;
        let controller = IkController::new(model, &config.dof, &config.hidden, config.seed)?;
        let es: EvolutionStrategy = postcard::from_bytes(state)
            .map_err(|e| BlackboxError::Workers(format!("not an ES state ({e})")))?;
        if es.center().len() != controller.net.num_params() {
            return Err(BlackboxError::Workers(format!(
                "an ES state over {} parameters, the network has {}",
                es.center().len(),
                controller.net.num_params()
            )));
        }
        let targets = TargetStream::new(model, controller.mask().clone(), episode_seed(config))?;
        Ok(EsReplica {
            es,
            objective: IkObjective::new(controller, config.crash_penalty)?,
            targets,
            targets_per_episode: config.targets_per_episode,
            evaluated: None,
        })
    }

    /// The costs of the candidates of pairs `pairs` (two per pair, `θ + σε` first).
    pub fn evaluate(
        &mut self,
        generation: &EsGeneration,
        pairs: Range<usize>,
    ) -> Result<Vec<f64>, BlackboxError> {
        let seeds = generation.seeds.get(pairs.clone()).ok_or_else(|| {
            BlackboxError::Workers(format!(
                "pairs {pairs:?} of a generation of {}",
                generation.seeds.len()
            ))
        })?;
        self.targets.set_word_pos(generation.targets_word_pos);
        self.objective
            .set_targets(self.targets.take(self.targets_per_episode)?);
        let eps = self.es.noise(seeds);
        let candidates = self.es.candidates_from_noise(&eps);
        self.evaluated = Some((generation.generation, pairs.start, eps));
        Ok(praxis_optim::Objective::evaluate_population(
            &self.objective,
            &candidates,
        ))
    }

    /// Apply the whole generation's costs (the driver's `tell`).
    pub fn tell(&mut self, generation: &EsGeneration, costs: &[f64]) -> Result<(), BlackboxError> {
        self.es.set_learning_rate(generation.learning_rate);
        let seeds = &generation.seeds;
        let eps = match self.evaluated.take() {
            Some((g, start, mine))
                if g == generation.generation && start + mine.len() <= seeds.len() =>
            {
                let end = start + mine.len();
                let mut eps = self.es.noise(&seeds[..start]);
                eps.extend(mine);
                eps.extend(self.es.noise(&seeds[end..]));
                eps
            }
            _ => self.es.noise(seeds),
        };
        self.es
            .tell_noise(eps, costs)
            .map_err(|e| BlackboxError::Workers(e.to_string()))
    }

    /// The copy's search centre (equal to the driver's after every `tell`).
    pub fn center(&self) -> &[f64] {
        self.es.center()
    }
}

/// The pairs of worker `k` of `workers` when `pairs` are split as evenly as possible (the
/// first `pairs % workers` get one more).
pub fn worker_pairs(pairs: usize, workers: usize, k: usize) -> Range<usize> {
    let w = workers.max(1);
    let (base, extra) = (pairs / w, pairs % w);
    let start = k * base + k.min(extra);
    start..start + base + usize::from(k < extra)
}

/// Replicas in this process, the pairs split evenly between them: the reference the Ray
/// workers are tested against, and a test of the protocol without a cluster.
#[derive(Debug, Default)]
pub struct LocalWorkers {
    count: usize,
    replicas: Vec<EsReplica>,
}

impl LocalWorkers {
    /// `count` in-process workers.
    pub fn new(count: usize) -> LocalWorkers {
        LocalWorkers {
            count: count.max(1),
            replicas: Vec::new(),
        }
    }
}

impl EsWorkers for LocalWorkers {
    fn start(
        &mut self,
        config: &BlackboxConfig,
        model: &RobotModel,
        state: &[u8],
    ) -> Result<(), BlackboxError> {
        self.replicas = (0..self.count)
            .map(|_| EsReplica::new(config, model, state))
            .collect::<Result<_, _>>()?;
        Ok(())
    }
    fn evaluate(&mut self, generation: &EsGeneration) -> Result<Vec<f64>, BlackboxError> {
        let n = self.replicas.len();
        let mut costs = Vec::with_capacity(2 * generation.seeds.len());
        for (k, r) in self.replicas.iter_mut().enumerate() {
            costs.extend(r.evaluate(generation, worker_pairs(generation.seeds.len(), n, k))?);
        }
        Ok(costs)
    }
    fn tell(&mut self, generation: &EsGeneration, costs: &[f64]) -> Result<(), BlackboxError> {
        self.replicas
            .iter_mut()
            .try_for_each(|r| r.tell(generation, costs))
    }
}

/// Distributed runs use the evolution strategy: any other optimiser is refused, naming it.
pub(super) fn require_es(config: &BlackboxConfig) -> Result<(), BlackboxError> {
    if config.optimizer == OptimizerKind::Es {
        return Ok(());
    }
    Err(BlackboxError::Config {
        field: "optimizer",
        why: format!(
            "distributed runs use the evolution strategy (es), not {}",
            config.optimizer.as_str()
        ),
    })
}

/// The seed of a run's training-target stream (the driver's and every worker's).
pub(super) fn episode_seed(config: &BlackboxConfig) -> u64 {
    config.seed ^ 0x005E_ED0F_E915_0DE5
}

#[cfg(test)]
mod tests {
    use super::worker_pairs;

    #[test]
    fn pairs_split_evenly_and_cover_the_generation() {
        for (pairs, workers) in [(25, 2), (25, 3), (4, 4), (3, 5), (60, 1)] {
            let parts: Vec<_> = (0..workers)
                .map(|k| worker_pairs(pairs, workers, k))
                .collect();
            assert_eq!(parts[0].start, 0);
            assert_eq!(parts[workers - 1].end, pairs);
            for w in parts.windows(2) {
                assert_eq!(w[0].end, w[1].start);
                assert!(w[0].len() >= w[1].len() && w[0].len() <= w[1].len() + 1);
            }
        }
    }
}
