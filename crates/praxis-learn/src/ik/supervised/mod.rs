//! Supervised IK (thesis §3.1.4.3–3.1.5): a 3 → 256 → 128 → n MLP (sigmoid hidden, linear
//! output) trained with Adam on a generated dataset, the learning rate divided by ten
//! whenever the training loss stagnates.
//!
//! Two losses, chosen by [`SupervisedConfig::loss`]:
//! - [`LossKind::Joint`], the thesis's: MSE between the network's output and the dataset's
//!   joint values (both normalised to [−1, 1] over the joint limits). With overlapping
//!   DoFs one target has many joint solutions and their gradients cancel (§3.1.4.2).
//! - [`LossKind::TaskSpace`], praxis's: `|FK(net(x)) − x|² + λ·|q − q_rest|²_norm`, the
//!   gradient flowing through FK's Jacobian. The network may pick any solution, so the
//!   one-to-many ambiguity is gone; the small rest-pose term (λ = `rest_weight`) makes it
//!   pick a consistent one.
//!
//! One epoch is a shuffled pass over the training split in batches of `batch` samples.
//! The pieces: `config` (the settings), `split` (the seeded train/test split), `loss`
//! (both losses and their gradients), `trainer` (Adam, the schedule, one epoch, the
//! checkpoint) and `report` (the figures and the held-out accuracy); [`train_with`] is the
//! loop over them.

mod config;
mod loss;
mod report;
mod split;
mod trainer;

use std::path::Path;
use std::time::Instant;

use praxis_data::Dataset;
use praxis_report::RunDir;
use praxis_robot::{DofMask, KinematicTree, RobotModel};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use self::config::{LossKind, Schedule, SupervisedConfig, SupervisedRun};
use self::loss::LossFn;
use self::split::{Split, input_box};
use self::trainer::Trainer;
use super::{Accuracy, IkController, IkLearnError, OutputMap, PoseErrors};
pub use crate::TrainControl;

/// What a supervised run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct SupervisedReport {
    /// Network parameters.
    pub num_params: usize,
    /// Training / test samples.
    pub train_samples: usize,
    /// See `train_samples`.
    pub test_samples: usize,
    /// Epochs run.
    pub epochs: usize,
    /// Final training and test loss.
    pub train_loss: f64,
    /// See `train_loss`.
    pub test_loss: f64,
    /// Wall time of training (s).
    pub seconds: f64,
    /// Accuracy on held-out reachable targets.
    pub accuracy: Accuracy,
    /// Inference time per target (µs), batched.
    pub us_per_query: f64,
    /// Every epoch's metrics (as in `metrics.csv`).
    pub curve: Vec<EpochMetrics>,
    /// What ended the training.
    pub ended_by: EndedBy,
}

/// What ended a supervised run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndedBy {
    /// All its epochs ran.
    Epochs,
    /// The learning rate fell below `min_learning_rate`.
    MinLearningRate,
    /// The time budget `budget_seconds` ran out.
    BudgetSeconds,
}

impl EndedBy {
    /// The name written to `accuracy.txt` (the config key that ended the run).
    pub fn as_str(self) -> &'static str {
        match self {
            EndedBy::Epochs => "epochs",
            EndedBy::MinLearningRate => "min_learning_rate",
            EndedBy::BudgetSeconds => "budget_seconds",
        }
    }

    /// In words, for the command's output.
    pub fn describe(self) -> &'static str {
        match self {
            EndedBy::Epochs => "all of them",
            EndedBy::MinLearningRate => {
                "ended early: the learning rate fell below min_learning_rate"
            }
            EndedBy::BudgetSeconds => "ended early: the time budget budget_seconds ran out",
        }
    }
}

/// Check that `data` was generated for `model` and return its DoF mask.
pub fn dataset_mask(
    model: &RobotModel,
    data: &Dataset,
    path: &Path,
) -> Result<DofMask, IkLearnError> {
    if data.meta.robot != model.name() {
        return Err(IkLearnError::BadDataset {
            path: path.to_owned(),
            why: format!(
                "generated for robot '{}', not '{}'",
                data.meta.robot,
                model.name()
            ),
        });
    }
    if data.meta.end_effector != model.link(model.end_effector()).name {
        return Err(IkLearnError::BadDataset {
            path: path.to_owned(),
            why: format!(
                "positions are of link '{}', the model's end effector is '{}'",
                data.meta.end_effector,
                model.link(model.end_effector()).name
            ),
        });
    }
    if data.len() < 2 {
        return Err(IkLearnError::BadDataset {
            path: path.to_owned(),
            why: format!(
                "{} samples: need at least 2 for a train/test split",
                data.len()
            ),
        });
    }
    Ok(DofMask::from_names(model, &data.meta.dof_names)?)
}

/// Train on `data` (read from `data_path`, named in errors) and write the run folder `out`:
/// `config.txt`, `metrics.csv` (per epoch: seconds, learning rate, train and test loss, test
/// position error), `loss.png` (as Fig 3.9/3.10), `error.png`, `accuracy.txt` and `model/`.
/// `on_epoch(epoch, train_loss, test_loss)` reports progress.
pub fn train(
    config: &SupervisedConfig,
    model: &RobotModel,
    data: &Dataset,
    data_path: &Path,
    out: &Path,
    on_epoch: impl FnMut(usize, f64, f64),
) -> Result<SupervisedReport, IkLearnError> {
    train_with(
        config,
        model,
        data,
        (data_path, out),
        TrainControl::default(),
        on_epoch,
    )
}

/// Epochs between checkpoints of a supervised run.
pub const CHECKPOINT_EPOCHS: usize = 20;

/// [`train`] with a [`TrainControl`]; `paths` are the dataset's (named in errors) and the
/// run folder. Resuming, the run continues from its latest checkpoint (one stopped before
/// its first starts anew) to the uninterrupted run's network, bit for bit; once `stop` is
/// set, it checkpoints after the current epoch and returns [`IkLearnError::Interrupted`].
pub fn train_with(
    config: &SupervisedConfig,
    model: &RobotModel,
    data: &Dataset,
    paths: (&Path, &Path),
    control: TrainControl<'_>,
    mut on_epoch: impl FnMut(usize, f64, f64),
) -> Result<SupervisedReport, IkLearnError> {
    let (data_path, out) = paths;
    config.check()?;
    dataset_mask(model, data, data_path)?;
    // 1. The controller: inputs normalised over the dataset's bounding box, outputs linear
    //    for either loss (the thesis's map; cognition learning's System 1 maps by tanh).
    let (low, high) = input_box(data);
    let mut controller = IkController::with_activation(
        model,
        &data.meta.dof_names,
        &config.hidden,
        config.activation,
        config.seed,
    )?
    .with_input_box(low, high)
    .with_output(OutputMap::Linear);
    let run = RunDir::open(out, control.mode)?;
    run.write_config(&SupervisedRun {
        dataset: data_path.to_owned(),
        dof: data.meta.dof_names.clone(),
        training: config.clone(),
    })?;

    // 2. The seeded split; the same stream then shuffles every epoch.
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let split = Split::new(&controller, data, config.test_fraction, &mut rng);
    let kinematics = KinematicTree::new(model);
    let mut loss = LossFn::new(&controller, config, &kinematics);
    let errors = PoseErrors::new(&controller)?;

    // 3. Adam with the plateau rule (or the cosine schedule), from the checkpoint on resume.
    let mut t = Trainer::new(
        config,
        controller.net.clone(),
        rng,
        split.train.targets.len(),
    );
    let (checkpoint, metrics) = (run.file("checkpoint"), run.file("metrics.csv"));
    let mut start = Instant::now();
    if control.resuming()
        && let Some(seconds) = t.restore(&checkpoint, &metrics)?
    {
        // A checkpoint after the warm-up was taken with the configured loss.
        if t.epoch > config.warmup_epochs {
            loss.kind = config.loss;
        }
        start = Instant::now()
            .checked_sub(std::time::Duration::from_secs_f64(seconds))
            .unwrap_or(start);
    }
    while t.epoch < config.epochs {
        if t.epoch == config.warmup_epochs && loss.kind != config.loss {
            loss.kind = config.loss;
            t.restart_plateau();
        }
        let (train_loss, test_loss) = t.run_epoch(&loss, &split, config.batch);
        let probe = errors.of_params(&controller, t.net.params(), split.error_probe());
        t.rows.push(EpochMetrics {
            epoch: t.epoch,
            seconds: start.elapsed().as_secs_f64(),
            learning_rate: t.lr,
            train_loss,
            test_loss,
            test_mean_error_mm: Accuracy::from_errors(&probe).mean_error * 1e3,
        });
        on_epoch(t.epoch, train_loss, test_loss);
        t.epoch += 1;
        if !train_loss.is_finite() {
            return Err(IkLearnError::Config {
                field: "learning_rate",
                why: format!(
                    "training diverged at epoch {} (loss {train_loss}); lower it",
                    t.epoch
                ),
            });
        }
        t.schedule(config);
        let stopping = control.stopping();
        if t.epoch.is_multiple_of(CHECKPOINT_EPOCHS) || stopping {
            run.write_records("metrics.csv", &t.rows)?;
            t.save(&checkpoint, start.elapsed().as_secs_f64())?;
            if stopping {
                RunDir::mark_interrupted(out)?;
                return Err(IkLearnError::Interrupted {
                    out: out.to_owned(),
                });
            }
        }
        let over_budget = config
            .budget_seconds
            .is_some_and(|b| start.elapsed().as_secs_f64() >= b);
        if t.lr < config.min_learning_rate || over_budget {
            break;
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let ended_by = if t.epoch >= config.epochs {
        EndedBy::Epochs
    } else if t.lr < config.min_learning_rate {
        EndedBy::MinLearningRate
    } else {
        EndedBy::BudgetSeconds
    };

    // 4. Save, plot, evaluate on held-out reachable targets.
    controller.net = t.net;
    controller.save(&run.file("model"))?;
    let trained = report::Trained {
        rows: t.rows,
        epochs: t.epoch,
        train_loss: t.train_loss,
        test_loss: t.test_loss,
        seconds,
        train_samples: split.train.targets.len(),
        test_samples: split.test_len,
        ended_by,
    };
    let report = report::write(&run, config, data, &controller, trained)?;
    run.mark_complete()?;
    Ok(report)
}

/// Accuracy of the controller's own weights on `targets`, and the batched inference time
/// per target (µs): the network forward pass and the denormalisation, not FK.
pub fn evaluate_timed(
    controller: &IkController,
    targets: &[[f64; 3]],
) -> Result<(Accuracy, f64), IkLearnError> {
    let mut ws = praxis_nn::Workspace::default();
    let mut qs = Vec::with_capacity(targets.len());
    let start = Instant::now();
    controller.joints_with(controller.net.params(), targets, &mut ws, &mut qs);
    let us = 1e6 * start.elapsed().as_secs_f64() / targets.len().max(1) as f64;
    let e = PoseErrors::new(controller)?.of_poses(controller, &qs, targets);
    Ok((Accuracy::from_errors(&e), us))
}

/// One row of a supervised run's `metrics.csv`: one per epoch.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EpochMetrics {
    /// The epoch (from 0).
    pub epoch: usize,
    /// Wall time after it (s).
    pub seconds: f64,
    /// Adam's learning rate during it.
    pub learning_rate: f64,
    /// Mean training loss.
    pub train_loss: f64,
    /// Loss on the test split.
    pub test_loss: f64,
    /// Mean position error of the test samples' commanded poses (mm).
    pub test_mean_error_mm: f64,
}
