//! The optimiser of a black-box run over the network's weights — ES, DE or PSO, built from
//! the config — and one generation of it, evaluated here or by workers.

use praxis_optim::{
    Bounds, DeConfig, DifferentialEvolution, EsConfig, EvolutionStrategy, Objective, Optimizer,
    Pso, PsoConfig,
};
use praxis_robot::RobotModel;

use super::distributed::{EsGeneration, EsWorkers};
use super::{BlackboxConfig, BlackboxError, IkObjective, OptimizerKind};

/// The optimiser of a run, typed: ES for its learning-rate schedule and its workers, all
/// three for the checkpoint (`search.bin`, postcard).
#[derive(serde::Serialize, serde::Deserialize)]
pub(super) enum Search {
    Es(Box<EvolutionStrategy>),
    De(Box<DifferentialEvolution>),
    Pso(Box<Pso>),
}

impl Search {
    /// The optimiser `config` names, started from the network's weights `init`.
    pub(super) fn new(config: &BlackboxConfig, init: Vec<f64>) -> Result<Search, BlackboxError> {
        let dim = init.len();
        let bounds = || Bounds::uniform(dim, -config.weight_bound, config.weight_bound);
        Ok(match config.optimizer {
            OptimizerKind::Es => Search::Es(Box::new(EvolutionStrategy::new(
                init,
                EsConfig {
                    pairs: config.es_pairs,
                    sigma: config.es_sigma,
                    learning_rate: config.es_learning_rate,
                    weight_decay: 0.0,
                    seed: config.seed,
                },
            )?)),
            OptimizerKind::De => Search::De(Box::new(DifferentialEvolution::new(
                bounds()?,
                DeConfig {
                    population: config.population,
                    seed: config.seed,
                    ..Default::default()
                },
            )?)),
            OptimizerKind::Pso => Search::Pso(Box::new(Pso::new(
                bounds()?,
                PsoConfig {
                    particles: config.population.unwrap_or(50),
                    start: Some((init, vec![config.pso_start_spread; dim])),
                    inertia: config.pso_inertia,
                    inertia_decay: config.pso_inertia_decay,
                    max_velocity: config.pso_max_velocity,
                    seed: config.seed,
                    ..Default::default()
                },
            )?)),
        })
    }

    /// The optimiser, whichever it is.
    pub(super) fn get(&mut self) -> &mut dyn Optimizer {
        match self {
            Search::Es(e) => e.as_mut(),
            Search::De(o) => o.as_mut(),
            Search::Pso(o) => o.as_mut(),
        }
    }

    /// See [`Search::get`].
    pub(super) fn get_ref(&self) -> &dyn Optimizer {
        match self {
            Search::Es(e) => e.as_ref(),
            Search::De(o) => o.as_ref(),
            Search::Pso(o) => o.as_ref(),
        }
    }

    /// The current answer as network weights: ES's search centre, DE's and PSO's best
    /// member.
    pub(super) fn answer(&mut self) -> Vec<f32> {
        self.get().solution().iter().map(|&v| v as f32).collect()
    }

    /// ES's learning rate at `progress` (0…1) of the run: cosine from `es_learning_rate` to
    /// `es_learning_rate_final` (DE and PSO have none).
    pub(super) fn schedule(&mut self, config: &BlackboxConfig, progress: f64) {
        if let Search::Es(e) = self {
            let (a, b) = (config.es_learning_rate, config.es_learning_rate_final);
            e.set_learning_rate(praxis_nn::cosine_decay(a, b, progress));
        }
    }

    /// (Re)start `workers` on the run: ES's state sent once (only ES runs have workers).
    pub(super) fn start(
        &self,
        workers: &mut dyn EsWorkers,
        config: &BlackboxConfig,
        model: &RobotModel,
    ) -> Result<(), BlackboxError> {
        if let Search::Es(e) = self {
            let state = postcard::to_stdvec(e.as_ref())
                .map_err(|e| BlackboxError::Workers(format!("ES state: {e}")))?;
            workers.start(config, model, &state)?;
        }
        Ok(())
    }

    /// One generation on the objective's current episode: ask, evaluate (by `workers` for
    /// an ES run that has them, here otherwise), tell; the costs in `ask`'s order.
    /// `targets_word_pos` is where the episode starts in the target stream (what a worker
    /// draws the same episode from).
    pub(super) fn generation<'w>(
        &mut self,
        workers: Option<&mut (dyn EsWorkers + 'w)>,
        objective: &IkObjective,
        generation: usize,
        targets_word_pos: u128,
    ) -> Result<Vec<f64>, BlackboxError> {
        if let (Some(w), Search::Es(e)) = (workers, &mut *self) {
            let plan = EsGeneration {
                generation,
                seeds: e.draw_seeds(),
                learning_rate: e.learning_rate(),
                targets_word_pos,
            };
            let costs = w.evaluate(&plan)?;
            // The workers' step first, so a transport that sends it without waiting (Ray)
            // overlaps it with the driver's own.
            w.tell(&plan, &costs)?;
            e.tell_seeds(&plan.seeds, &costs)?;
            return Ok(costs);
        }
        let optimizer = self.get();
        let candidates = optimizer.ask();
        let costs = objective.evaluate_population(&candidates);
        optimizer.tell(&costs)?;
        Ok(costs)
    }
}
