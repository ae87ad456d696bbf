//! The black-box learner's loop (thesis Algorithm 3.2): the IK network's weights are the
//! search space of a gradient-free optimiser (ES, DE or PSO) that sees the arm only through
//! [`IkObjective`] — a reach per target, scored by FK and the collision check — one
//! generation per episode of fresh targets; a fixed validation set gives the learning
//! curve; checkpoints every [`CHECKPOINT_GENERATIONS`] generations resume bit for bit. The
//! robot is the config's (`robot`: bundled or a URDF file).

use std::path::Path;
use std::time::Instant;

use praxis_report::{RunDir, Series, line_plot};
use praxis_robot::RobotLoader;

use super::distributed::EsWorkers;
use super::progress::Progress;
use super::search::Search;
use super::{BlackboxConfig, BlackboxError, IkObjective};
use crate::TrainControl;
use crate::ik::{Accuracy, IkController, TargetStream, evaluate, sample_targets};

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
/// The robot is `config.robot`, loaded by `loader` (a bundled robot or a URDF file).
pub fn train(
    config: &BlackboxConfig,
    loader: &RobotLoader,
    out: &Path,
    on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    train_with(config, loader, out, TrainControl::default(), on_generation)
}

/// Generations between checkpoints of a black-box run.
pub const CHECKPOINT_GENERATIONS: usize = 200;

/// [`train`] with a [`TrainControl`]: resuming, the run in `out` continues from its
/// `checkpoint/` (written every [`CHECKPOINT_GENERATIONS`] generations and when stopped)
/// with the same generations, bit for bit, as an uninterrupted run of the same config
/// (unless a wall-clock budget ends it); once `stop` is set, the run writes its checkpoint
/// after the current generation and returns [`BlackboxError::Interrupted`].
pub fn train_with(
    config: &BlackboxConfig,
    loader: &RobotLoader,
    out: &Path,
    control: TrainControl<'_>,
    on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    run_loop(config, loader, out, control, None, on_generation)
}

/// [`train_with`] for an ES run whose generations `workers` evaluate (each holding a copy
/// of the search, see [`super::distributed`]): the run folder, checkpoints and results
/// are those of [`train_with`] for the same config, bit for bit.
pub fn train_distributed(
    config: &BlackboxConfig,
    loader: &RobotLoader,
    out: &Path,
    control: TrainControl<'_>,
    workers: &mut dyn EsWorkers,
    on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    super::distributed::require_es(config)?;
    run_loop(config, loader, out, control, Some(workers), on_generation)
}

fn run_loop(
    config: &BlackboxConfig,
    loader: &RobotLoader,
    out: &Path,
    control: TrainControl<'_>,
    mut workers: Option<&mut dyn EsWorkers>,
    mut on_generation: impl FnMut(usize, usize, f64),
) -> Result<TrainReport, BlackboxError> {
    config.check()?;
    let model = loader.load(&config.robot)?;
    let mut controller = IkController::new(&model, &config.dof, &config.hidden, config.seed)?;
    // The folder is made only once the configuration has been accepted.
    let run = RunDir::open(out, control.mode)?;
    run.write_config(config)?;
    let init: Vec<f64> = controller.net.params().iter().map(|&v| v as f64).collect();
    let objective = IkObjective::new(controller.clone(), config.crash_penalty)?;
    let mut p = Progress::new(Search::new(config, init)?);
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
    let checkpoint = run.file("checkpoint");
    let mut start = Instant::now();
    // A resume continues from the checkpoint; one stopped before its first starts anew.
    if control.resuming()
        && let Some(seconds) = p.restore(&run, &checkpoint, config, &mut episodes)?
    {
        start = Instant::now()
            .checked_sub(std::time::Duration::from_secs_f64(seconds))
            .unwrap_or(start);
    }
    if let Some(w) = workers.as_deref_mut() {
        p.search.start(w, config, &model)?;
    }
    let budget_used = |start: Instant| {
        config
            .budget_seconds
            .map_or(0.0, |b| start.elapsed().as_secs_f64() / b)
    };
    while p.generation < config.episodes && budget_used(start) < 1.0 {
        // Every member of the generation is scored on the same fresh episode.
        let targets_word_pos = episodes.word_pos();
        objective.set_targets(episodes.take(config.targets_per_episode)?);
        let progress = (p.generation as f64 / config.episodes as f64).max(budget_used(start));
        p.search.schedule(config, progress.min(1.0));
        let costs = p.search.generation(
            workers.as_deref_mut(),
            &objective,
            p.generation,
            targets_word_pos,
        )?;
        p.record(&costs, start.elapsed().as_secs_f64());
        on_generation(
            p.generation,
            p.evaluations,
            p.rows[p.rows.len() - 1].loss_mean,
        );
        if p.generation.is_multiple_of(validate_every) {
            let loss = objective.loss(&p.search.answer(), &validation);
            p.validate(loss, start.elapsed().as_secs_f64());
        }
        p.generation += 1;
        let stopping = control.stopping();
        if p.generation.is_multiple_of(CHECKPOINT_GENERATIONS) || stopping {
            p.save(&run, &checkpoint, &episodes, start.elapsed().as_secs_f64())?;
            if stopping {
                RunDir::mark_interrupted(out)?;
                return Err(BlackboxError::Interrupted {
                    out: out.to_owned(),
                });
            }
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    // The answer against the random network it started from, on held-out targets.
    let final_params = p.search.answer();
    let held_out = sample_targets(
        &controller,
        config.eval_targets.max(1),
        config.seed.wrapping_add(crate::salts::HELD_OUT_TARGETS),
    )?;
    let random = evaluate(&controller, controller.net.params(), &held_out)?;
    let trained = evaluate(&controller, &final_params, &held_out)?;
    controller.net.set_params(&final_params)?;
    controller.save(&run.file("model"))?;
    let report = TrainReport {
        num_params: final_params.len(),
        generations: p.generation,
        evaluations: p.evaluations,
        seconds,
        trained,
        random,
    };
    write_outputs(&run, config, &p, &report)?;
    run.mark_complete()?;
    Ok(report)
}

/// Write `metrics.csv`, `validation.csv`, the learning curves against evaluations and
/// wall time, and `accuracy.txt` into `run`.
fn write_outputs(
    run: &RunDir,
    config: &BlackboxConfig,
    p: &Progress,
    report: &TrainReport,
) -> Result<(), BlackboxError> {
    run.write_records("metrics.csv", &p.rows)?;
    run.write_records("validation.csv", &p.validation)?;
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
                points: p
                    .rows
                    .iter()
                    .map(|r| (x(r.evaluations, r.seconds), r.loss_best))
                    .collect(),
            },
            Series {
                label: "validation loss of the current answer (200 targets)".into(),
                points: p
                    .validation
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
    Ok(())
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
