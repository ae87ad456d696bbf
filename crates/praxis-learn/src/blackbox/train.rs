//! The black-box learner's loop (thesis Algorithm 3.2): the IK network's weights are the
//! search space of a gradient-free optimiser (ES, DE or PSO) that sees the arm only through
//! [`IkObjective`] — a reach per target, scored by FK and the collision check — one
//! generation per episode of fresh targets; a fixed validation set gives the learning
//! curve; checkpoints every [`CHECKPOINT_GENERATIONS`] generations resume bit for bit. The
//! robot is the config's (`robot`: bundled or a URDF file).

use std::path::Path;
use std::time::Instant;

use praxis_optim::{
    Bounds, DeConfig, DifferentialEvolution, EsConfig, EvolutionStrategy, Objective, Optimizer,
    Pso, PsoConfig,
};
use praxis_report::{RunDir, Series, line_plot};
use praxis_robot::bundled;

use super::distributed::{EsGeneration, EsWorkers};
use super::{BlackboxConfig, BlackboxError, IkObjective, OptimizerKind};
use crate::ik::{Accuracy, IkController, TargetStream, evaluate, sample_targets};
use crate::{TrainControl, checkpoint_dir};

/// What a training run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainReport {
    /// Network parameters searched.
    pub num_params: usize,
    /// Generations (episodes) run.
    pub generations: usize,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Wall time (s).
    pub seconds: f64,
    /// Held-out accuracy of the trained controller.
    pub trained: Accuracy,
    /// Held-out accuracy of the randomly initialised network (the baseline).
    pub random: Accuracy,
}

/// Train a controller with Algorithm 3.2 and write the run folder `out`: `config.txt`,
/// `metrics.csv` (generation, evaluations, seconds, mean and best episode loss),
/// `loss_vs_evaluations.svg`, `loss_vs_seconds.svg`, `accuracy.txt` and `model/`.
/// `on_generation(generation, evaluations, mean_loss)` reports progress.
pub fn train(
    config: &BlackboxConfig,
    out: &Path,
    on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    train_with(config, out, TrainControl::default(), on_generation)
}

/// Generations between checkpoints of a black-box run.
pub const CHECKPOINT_GENERATIONS: usize = 200;

/// The loop's state at a checkpoint, beside the optimiser's (`search.bin`).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
struct LoopState {
    generation: usize,
    evaluations: usize,
    seconds: f64,
    /// Position of the training-target stream (ChaCha8 word position, decimal).
    episodes_word_pos: String,
}

/// [`train`] with a [`TrainControl`]: resuming, the run in `out` continues from its
/// `checkpoint/` (written every [`CHECKPOINT_GENERATIONS`] generations and when stopped)
/// with the same generations, bit for bit, as an uninterrupted run of the same config
/// (unless a wall-clock budget ends it); once `stop` is set, the run writes its checkpoint
/// after the current generation and returns [`BlackboxError::Interrupted`].
pub fn train_with(
    config: &BlackboxConfig,
    out: &Path,
    control: TrainControl<'_>,
    on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    run_loop(config, out, control, None, on_generation)
}

/// [`train_with`] for an ES run whose generations `workers` evaluate (each holding a copy
/// of the search, see [`super::distributed`]): the run folder, checkpoints and results
/// are those of [`train_with`] for the same config, bit for bit.
pub fn train_distributed(
    config: &BlackboxConfig,
    out: &Path,
    control: TrainControl<'_>,
    workers: &mut dyn EsWorkers,
    on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    super::distributed::require_es(config)?;
    run_loop(config, out, control, Some(workers), on_generation)
}

fn run_loop(
    config: &BlackboxConfig,
    out: &Path,
    control: TrainControl<'_>,
    mut workers: Option<&mut dyn EsWorkers>,
    mut on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    config.check()?;
    let model = bundled::load(&config.robot)?;
    let mut controller = IkController::new(&model, &config.dof, &config.hidden, config.seed)?;
    // The folder is made only once the configuration has been accepted.
    let run = RunDir::open(out, control.mode)?;
    run.write_config(config)?;
    let init: Vec<f64> = controller.net.params().iter().map(|&v| v as f64).collect();
    let dim = init.len();
    let objective = IkObjective::new(controller.clone(), config.crash_penalty)?;
    let mut search = match config.optimizer {
        OptimizerKind::Es => Search::Es(Box::new(EvolutionStrategy::new(
            init.clone(),
            EsConfig {
                pairs: config.es_pairs,
                sigma: config.es_sigma,
                learning_rate: config.es_learning_rate,
                weight_decay: 0.0,
                seed: config.seed,
            },
        )?)),
        OptimizerKind::De => Search::De(Box::new(DifferentialEvolution::new(
            Bounds::uniform(dim, -config.weight_bound, config.weight_bound)?,
            DeConfig {
                population: config.population,
                seed: config.seed,
                ..Default::default()
            },
        )?)),
        OptimizerKind::Pso => Search::Pso(Box::new(Pso::new(
            Bounds::uniform(dim, -config.weight_bound, config.weight_bound)?,
            PsoConfig {
                particles: config.population.unwrap_or(50),
                start: Some((init.clone(), vec![config.pso_start_spread; dim])),
                inertia: config.pso_inertia,
                inertia_decay: config.pso_inertia_decay,
                max_velocity: config.pso_max_velocity,
                seed: config.seed,
                ..Default::default()
            },
        )?)),
    };
    let mut episodes = TargetStream::new(
        &model,
        controller.mask().clone(),
        super::distributed::episode_seed(config),
    )?;
    // A fixed validation set scores the optimiser's current answer every few generations:
    // the learning curve (episode losses are noisy and, for ES, of perturbed networks).
    let validation = sample_targets(
        &controller,
        200,
        config.seed.wrapping_add(crate::salts::BLACKBOX_VALIDATION),
    )?;
    let validate_every = (config.episodes / 100).clamp(5, 50);
    let mut validation_rows: Vec<ValidationRecord> = Vec::new();
    let mut start = Instant::now();
    let mut rows: Vec<GenerationMetrics> = Vec::new();
    let mut evaluations = 0;
    let mut generation = 0;
    let checkpoint = run.file("checkpoint");
    // A resume continues from the checkpoint; one stopped before its first starts anew.
    let resumed = if control.resuming() {
        checkpoint_dir::latest(&checkpoint)?
    } else {
        None
    };
    if let Some((dir, step)) = resumed {
        let bad = |name: &str, why: String| checkpoint_dir::CheckpointError {
            path: dir.join(name),
            why,
        };
        let state: LoopState = checkpoint_dir::read_state(&dir, "state.toml")?;
        if state.generation != step {
            return Err(bad(
                "state.toml",
                format!(
                    "generation {} against the manifest's {step}",
                    state.generation
                ),
            )
            .into());
        }
        let saved: Search =
            postcard::from_bytes(&checkpoint_dir::read(&dir.join("search.bin"))?)
                .map_err(|e| bad("search.bin", format!("not an optimiser state ({e})")))?;
        if saved.get_ref().name() != config.optimizer.as_str() || saved.get_ref().dim() != dim {
            return Err(bad(
                "search.bin",
                format!(
                    "a {} state over {} parameters, this run is {} over {dim}",
                    saved.get_ref().name(),
                    saved.get_ref().dim(),
                    config.optimizer.as_str()
                ),
            )
            .into());
        }
        search = saved;
        let pos: u128 = state
            .episodes_word_pos
            .parse()
            .map_err(|_| bad("state.toml", "episodes_word_pos is not a number".into()))?;
        episodes.set_word_pos(pos);
        rows = checkpoint_dir::read_history::<_, BlackboxError>(
            &run.file("metrics.csv"),
            step,
            true,
            |r: &GenerationMetrics| r.generation,
        )?;
        validation_rows = checkpoint_dir::read_history::<_, BlackboxError>(
            &run.file("validation.csv"),
            step,
            false,
            |r: &ValidationRecord| r.generation,
        )?;
        generation = step;
        evaluations = state.evaluations;
        start = Instant::now()
            .checked_sub(std::time::Duration::from_secs_f64(state.seconds))
            .unwrap_or(start);
    }
    let save_checkpoint = |search: &Search,
                           state: LoopState,
                           rows: &[GenerationMetrics],
                           validation_rows: &[ValidationRecord]|
     -> Result<(), BlackboxError> {
        run.write_records("metrics.csv", rows)?;
        run.write_records("validation.csv", validation_rows)?;
        checkpoint_dir::commit(&checkpoint, state.generation, |fresh| {
            let bytes =
                postcard::to_stdvec(search).map_err(|e| checkpoint_dir::CheckpointError {
                    path: fresh.join("search.bin"),
                    why: e.to_string(),
                })?;
            praxis_report::write_atomic(&fresh.join("search.bin"), &bytes)?;
            checkpoint_dir::write_state(fresh, "state.toml", &state)?;
            Ok::<(), BlackboxError>(())
        })
    };
    if let (Some(w), Search::Es(e)) = (workers.as_deref_mut(), &search) {
        let state = postcard::to_stdvec(e.as_ref())
            .map_err(|e| BlackboxError::Workers(format!("ES state: {e}")))?;
        w.start(config, &state)?;
    }
    while generation < config.episodes {
        if config
            .budget_seconds
            .is_some_and(|b| start.elapsed().as_secs_f64() >= b)
        {
            break;
        }
        let targets_word_pos = episodes.word_pos();
        objective.set_targets(episodes.take(config.targets_per_episode)?);
        if let Search::Es(e) = &mut search {
            let progress = (generation as f64 / config.episodes as f64)
                .max(
                    config
                        .budget_seconds
                        .map_or(0.0, |b| start.elapsed().as_secs_f64() / b),
                )
                .min(1.0);
            let (a, b) = (config.es_learning_rate, config.es_learning_rate_final);
            e.set_learning_rate(praxis_nn::cosine_decay(a, b, progress));
        }
        let costs = match (workers.as_deref_mut(), &mut search) {
            (Some(w), Search::Es(e)) => {
                let plan = EsGeneration {
                    generation,
                    seeds: e.draw_seeds(),
                    learning_rate: e.learning_rate(),
                    targets_word_pos,
                };
                let costs = w.evaluate(&plan)?;
                // The workers' step first, so a transport that sends it without waiting
                // (Ray) overlaps it with the driver's own.
                w.tell(&plan, &costs)?;
                e.tell_seeds(&plan.seeds, &costs)?;
                costs
            }
            _ => {
                let optimizer = search.get();
                let candidates = optimizer.ask();
                let costs = objective.evaluate_population(&candidates);
                optimizer.tell(&costs)?;
                costs
            }
        };
        evaluations += costs.len();
        let mean = costs.iter().sum::<f64>() / costs.len().max(1) as f64;
        let best = costs.iter().copied().fold(f64::INFINITY, f64::min);
        rows.push(GenerationMetrics {
            generation,
            evaluations,
            seconds: start.elapsed().as_secs_f64(),
            loss_mean: mean,
            loss_best: best,
        });
        on_generation(generation, evaluations, mean);
        if generation % validate_every == 0 {
            let p: Vec<f32> = search.get().solution().iter().map(|&v| v as f32).collect();
            let v = objective.loss(&p, &validation);
            validation_rows.push(ValidationRecord {
                generation,
                evaluations,
                seconds: start.elapsed().as_secs_f64(),
                validation_loss: v,
            });
        }
        generation += 1;
        let stopping = control.stopping();
        if generation % CHECKPOINT_GENERATIONS == 0 || stopping {
            let state = LoopState {
                generation,
                evaluations,
                seconds: start.elapsed().as_secs_f64(),
                episodes_word_pos: episodes.word_pos().to_string(),
            };
            save_checkpoint(&search, state, &rows, &validation_rows)?;
            if stopping {
                RunDir::mark_interrupted(out)?;
                return Err(BlackboxError::Interrupted {
                    out: out.to_owned(),
                });
            }
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    // ES's answer is its search centre; DE's and PSO's the best member.
    let final_params: Vec<f32> = search.get().solution().iter().map(|&v| v as f32).collect();
    let held_out = sample_targets(
        &controller,
        config.eval_targets.max(1),
        config.seed.wrapping_add(crate::salts::HELD_OUT_TARGETS),
    )?;
    let random = evaluate(&controller, controller.net.params(), &held_out)?;
    let trained = evaluate(&controller, &final_params, &held_out)?;
    controller.net.set_params(&final_params)?;
    controller.save(&run.file("model"))?;
    run.write_records("metrics.csv", &rows)?;
    run.write_records("validation.csv", &validation_rows)?;
    let series = |by_seconds: bool| {
        let x = |evaluations: usize, seconds: f64| {
            if by_seconds {
                seconds
            } else {
                evaluations as f64
            }
        };
        vec![
            // The noisy episode curve first, so the validation curve is drawn over it.
            Series {
                label: "episode loss (best member)".into(),
                points: rows
                    .iter()
                    .map(|r| (x(r.evaluations, r.seconds), r.loss_best))
                    .collect(),
            },
            Series {
                label: "validation loss of the current answer (200 targets)".into(),
                points: validation_rows
                    .iter()
                    .map(|r| (x(r.evaluations, r.seconds), r.validation_loss))
                    .collect(),
            },
        ]
    };
    let title = format!(
        "black-box IK ({}, DoF {})",
        config.optimizer.as_str(),
        config.dof.join(",")
    );
    line_plot(
        &run.file("loss_vs_evaluations.svg"),
        &title,
        "evaluations",
        "loss (m)",
        &series(false),
        true,
    )?;
    line_plot(
        &run.file("loss_vs_seconds.svg"),
        &title,
        "wall time (s)",
        "loss (m)",
        &series(true),
        true,
    )?;
    let report = TrainReport {
        num_params: dim,
        generations: generation,
        evaluations,
        seconds,
        trained,
        random,
    };
    let text = format!(
        "num_params = {}\ngenerations = {}\nevaluations = {}\nseconds = {:.3}\ntrained: {}\nrandom weights: {}\n",
        report.num_params,
        report.generations,
        report.evaluations,
        report.seconds,
        report.trained,
        report.random
    );
    praxis_report::write_atomic(&run.file("accuracy.txt"), text.as_bytes())?;
    run.mark_complete()?;
    Ok(report)
}

/// One row of `metrics.csv`: one per generation (= episode).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GenerationMetrics {
    /// The generation (from 0).
    pub generation: usize,
    /// Candidate networks evaluated so far.
    pub evaluations: usize,
    /// Wall time so far (s).
    pub seconds: f64,
    /// Mean episode loss of the generation's candidates (m).
    pub loss_mean: f64,
    /// Best episode loss among them (m).
    pub loss_best: f64,
}

/// One row of `validation.csv`: the current answer scored on the fixed validation targets.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ValidationRecord {
    /// The generation.
    pub generation: usize,
    /// Candidate networks evaluated so far.
    pub evaluations: usize,
    /// Wall time so far (s).
    pub seconds: f64,
    /// Mean loss of the current answer on the validation targets (m).
    pub validation_loss: f64,
}

/// The optimiser of a run, typed: ES for its learning-rate schedule, all three for the
/// checkpoint (`search.bin`, postcard).
#[derive(serde::Serialize, serde::Deserialize)]
enum Search {
    Es(Box<EvolutionStrategy>),
    De(Box<DifferentialEvolution>),
    Pso(Box<Pso>),
}

impl Search {
    fn get(&mut self) -> &mut dyn Optimizer {
        match self {
            Search::Es(e) => e.as_mut(),
            Search::De(o) => o.as_mut(),
            Search::Pso(o) => o.as_mut(),
        }
    }

    fn get_ref(&self) -> &dyn Optimizer {
        match self {
            Search::Es(e) => e.as_ref(),
            Search::De(o) => o.as_ref(),
            Search::Pso(o) => o.as_ref(),
        }
    }
}
