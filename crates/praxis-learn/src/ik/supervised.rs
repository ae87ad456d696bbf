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

use std::path::Path;
use std::time::Instant;

use praxis_data::Dataset;
use praxis_nn::{Activation, Adam};
use praxis_report::{RunDir, Series, line_plot};
use praxis_robot::{DofMask, Jacobian, KinematicTree, RobotModel};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::{Accuracy, IkController, IkLearnError, OutputMap, PoseErrors, sample_targets};
use crate::checkpoint_dir;

/// What the network is trained to match.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum LossKind {
    /// MSE to the dataset's joint values (thesis).
    Joint,
    /// Squared position error through differentiable FK (praxis).
    TaskSpace,
}

impl LossKind {
    /// The config spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            LossKind::Joint => "joint",
            LossKind::TaskSpace => "task-space",
        }
    }
}

/// How the learning rate evolves.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Schedule {
    /// ×`lr_decay` on every plateau (thesis).
    Plateau,
    /// Cosine decay from `learning_rate` to `learning_rate · 1e-3` over `epochs`.
    Cosine,
}

impl Schedule {
    /// The config spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Schedule::Plateau => "plateau",
            Schedule::Cosine => "cosine",
        }
    }
}

/// Every hyperparameter of a supervised run: the CLI's flags and `config.txt`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct SupervisedConfig {
    /// Hidden layer sizes (thesis: 256, 128).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub hidden: Vec<usize>,
    /// Hidden activation (thesis: sigmoid).
    #[arg(long)]
    pub activation: Activation,
    /// Learning-rate schedule (thesis: plateau).
    #[arg(long)]
    pub schedule: Schedule,
    /// The loss.
    #[arg(long)]
    pub loss: LossKind,
    /// Adam's initial learning rate (thesis: 0.01).
    #[arg(long)]
    pub learning_rate: f64,
    /// Factor applied to the learning rate on a plateau (thesis: 0.1).
    #[arg(long)]
    pub lr_decay: f64,
    /// A plateau: the training loss changed less than `plateau_delta` over this many epochs
    /// (thesis: 1000 of its epochs).
    #[arg(long)]
    pub plateau_epochs: usize,
    /// See `plateau_epochs` (thesis: 1e-4).
    #[arg(long)]
    pub plateau_delta: f64,
    /// Training stops once the learning rate falls below this.
    #[arg(long)]
    pub min_learning_rate: f64,
    /// Epochs (passes over the training split).
    #[arg(long)]
    pub epochs: usize,
    /// Samples per Adam step (thesis: 10⁵).
    #[arg(long)]
    pub batch: usize,
    /// Fraction of the dataset held out as the test split.
    #[arg(long)]
    pub test_fraction: f64,
    /// λ of the task-space loss's rest-pose term (per normalised joint).
    #[arg(long)]
    pub rest_weight: f64,
    /// Task-space loss only: the first epochs use the joint loss (a warm start).
    #[arg(long)]
    pub warmup_epochs: usize,
    /// Held-out reachable targets of the final evaluation.
    #[arg(long)]
    pub eval_targets: usize,
    /// Wall-clock budget (s); training stops at the first epoch past it.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub budget_seconds: Option<f64>,
    /// Seed of the network, the split, the batches and the evaluation targets.
    #[arg(long)]
    pub seed: u64,
}

impl Default for SupervisedConfig {
    fn default() -> Self {
        SupervisedConfig {
            hidden: vec![256, 128],
            activation: Activation::Sigmoid,
            schedule: Schedule::Plateau,
            loss: LossKind::Joint,
            learning_rate: 0.01,
            lr_decay: 0.1,
            plateau_epochs: 10,
            plateau_delta: 1e-4,
            min_learning_rate: 1e-6,
            epochs: 200,
            batch: 1000,
            test_fraction: 0.1,
            rest_weight: 1e-3,
            warmup_epochs: 0,
            eval_targets: 1000,
            budget_seconds: None,
            seed: 0,
        }
    }
}

impl SupervisedConfig {
    fn check(&self) -> Result<(), IkLearnError> {
        let bad = |field, why: &str| {
            Err(IkLearnError::Config {
                field,
                why: why.into(),
            })
        };
        if self.hidden.is_empty() || self.hidden.contains(&0) {
            return bad("hidden", "needs at least one positive layer size");
        }
        if self.activation == Activation::Identity {
            return bad(
                "activation",
                "expected sigmoid, tanh or relu (a hidden layer needs one)",
            );
        }
        if !(self.learning_rate > 0.0 && self.learning_rate.is_finite()) {
            return bad("learning_rate", "must be positive");
        }
        if !(self.lr_decay > 0.0 && self.lr_decay < 1.0) {
            return bad("lr_decay", "must lie in (0, 1)");
        }
        if self.epochs == 0 || self.batch == 0 || self.plateau_epochs == 0 {
            return bad("epochs/batch/plateau_epochs", "must be positive");
        }
        if !(self.test_fraction > 0.0 && self.test_fraction < 1.0) {
            return bad("test_fraction", "must lie in (0, 1)");
        }
        if !(self.rest_weight >= 0.0 && self.rest_weight.is_finite()) {
            return bad("rest_weight", "must be ≥ 0");
        }
        if self.eval_targets == 0 {
            return bad("eval_targets", "must be at least 1");
        }
        if let Some(b) = self.budget_seconds
            && !(b.is_finite() && b > 0.0)
        {
            return bad("budget_seconds", "must be a positive number of seconds");
        }
        for (field, v) in [
            ("plateau_delta", self.plateau_delta),
            ("min_learning_rate", self.min_learning_rate),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, "must be a number ≥ 0");
            }
        }
        Ok(())
    }
}

/// A supervised run's `config.txt`: the dataset, its DoFs and the training settings.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SupervisedRun {
    /// The dataset trained on.
    pub dataset: std::path::PathBuf,
    /// Its enabled joints.
    pub dof: Vec<String>,
    /// The hyperparameters.
    pub training: SupervisedConfig,
}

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
}

/// Weight of the task-space loss's penalty on outputs beyond the joint limits (per
/// normalised unit squared).
const LIMIT_WEIGHT: f64 = 1.0;

/// Loss and gradient of one shard of network outputs.
struct LossFn<'a> {
    controller: &'a IkController,
    kind: LossKind,
    rest_weight: f64,
    kinematics: &'a KinematicTree,
    rest: Vec<f64>,
}

impl LossFn<'_> {
    /// Summed loss of rows `first..first + y.len()/n` of a batch with dataset positions
    /// `targets` and joint labels `labels`, gradient into `g`.
    fn eval(
        &self,
        targets: &[[f64; 3]],
        labels: &[f32],
        first: usize,
        y: &[f32],
        g: &mut [f32],
    ) -> f64 {
        let n = self.controller.mask().count();
        match self.kind {
            LossKind::Joint => {
                let labels = &labels[first * n..first * n + y.len()];
                let mut sum = 0.0;
                for ((gi, &yi), &li) in g.iter_mut().zip(y).zip(labels) {
                    let d = yi - li;
                    sum += (d * d) as f64;
                    *gi = 2.0 * d / n as f32;
                }
                sum / n as f64
            }
            LossKind::TaskSpace => {
                let model = self.controller.model();
                let ee = model.end_effector();
                let origin = nalgebra::Point3::origin();
                let mut frames = self.kinematics.frames_buffer();
                let mut jac = Jacobian::zeros(model.dof());
                let mut q = self.rest.clone();
                let mut dq = vec![0.0; n];
                // ∂(limit penalty)/∂y per enabled joint of the current row.
                let mut d_limit = vec![0.0; n];
                let idx = self.controller.mask().indices();
                let mut sum = 0.0;
                for (r, (row, grow)) in y.chunks_exact(n).zip(g.chunks_exact_mut(n)).enumerate() {
                    // Unclamped during training (the gradient never vanishes at a limit);
                    // leaving [−1, 1] costs LIMIT_WEIGHT · excess².
                    for (k, &i) in idx.iter().enumerate() {
                        let (v, d) = self.controller.decode_unclamped(k, row[k] as f64);
                        q[i] = v;
                        dq[k] = d;
                        let yk = row[k] as f64;
                        let excess = (yk.abs() - 1.0).max(0.0);
                        sum += LIMIT_WEIGHT * excess * excess;
                        d_limit[k] = 2.0 * LIMIT_WEIGHT * excess * yk.signum();
                    }
                    let t = targets[first + r];
                    let Ok(tip) = self
                        .kinematics
                        .jacobian(&q, ee, &origin, &mut frames, &mut jac)
                    else {
                        grow.iter_mut().for_each(|v| *v = 0.0);
                        continue;
                    };
                    let e = tip.translation - nalgebra::Vector3::new(t[0], t[1], t[2]);
                    sum += e.norm_squared();
                    for (k, &i) in idx.iter().enumerate() {
                        let (lo, hi) = model.sampling_range(i);
                        let half = 0.5 * (hi - lo);
                        let off = (q[i] - self.rest[i]) / half;
                        sum += self.rest_weight * off * off;
                        let dl_dq =
                            2.0 * e.dot(&jac.linear(i)) + 2.0 * self.rest_weight * off / half;
                        grow[k] = (dl_dq * dq[k] + d_limit[k]) as f32;
                    }
                }
                sum
            }
        }
    }
}

/// The mean loss of a batch and its summed gradient in `grads`, over shards of 256 rows on
/// the rayon pool (a fixed size, so the result does not depend on the thread count).
/// Smaller shards keep both cores busy at batch 256 but ran 9 % slower on the 512×3
/// network: the GEMMs lose more than the second core gives.
fn batch_loss(
    net: &praxis_nn::Mlp,
    f: &LossFn,
    x: &[f32],
    targets: &[[f64; 3]],
    labels: &[f32],
    grads: &mut [f32],
) -> f64 {
    net.loss_and_gradient(x, targets.len(), 256, grads, |first, out, g| {
        f.eval(targets, labels, first, out, g)
    }) / targets.len() as f64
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

pub use crate::TrainControl;

/// Epochs between checkpoints of a supervised run.
pub const CHECKPOINT_EPOCHS: usize = 20;

/// The training loop's state at a checkpoint, beside the network and Adam's moments.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
struct LoopState {
    epoch: usize,
    learning_rate: f64,
    /// Training losses since the last plateau decay.
    history: Vec<f64>,
    /// Position of the shuffling stream (ChaCha8 word position, decimal).
    rng_word_pos: String,
    seconds: f64,
    train_loss: f64,
    test_loss: f64,
}

/// [`train`] with a [`TrainControl`]; `paths` are the dataset's (named in errors) and the
/// run folder.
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
    let mut low = [f64::INFINITY; 3];
    let mut high = [f64::NEG_INFINITY; 3];
    for c in &data.cartesian {
        for k in 0..3 {
            low[k] = low[k].min(c[k]);
            high[k] = high[k].max(c[k]);
        }
    }
    for k in 0..3 {
        let pad = 0.05 * (high[k] - low[k]).max(0.01);
        low[k] -= pad;
        high[k] += pad;
    }
    let output = OutputMap::Linear;
    let mut controller = IkController::with_activation(
        model,
        &data.meta.dof_names,
        &config.hidden,
        config.activation,
        config.seed,
    )?
    .with_input_box(low, high)
    .with_output(output);
    let n = controller.mask().count();
    let run = RunDir::open(out, control.mode)?;
    run.write_config(&SupervisedRun {
        dataset: data_path.to_owned(),
        dof: data.meta.dof_names.clone(),
        training: config.clone(),
    })?;

    // 2. Train/test split (seeded), inputs and labels precomputed.
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut order: Vec<usize> = (0..data.len()).collect();
    order.shuffle(&mut rng);
    let test_len =
        ((data.len() as f64 * config.test_fraction).round() as usize).clamp(1, data.len() - 1);
    let (test_idx, train_idx) = order.split_at(test_len);
    let encode = |idx: &[usize]| {
        let mut x = Vec::with_capacity(3 * idx.len());
        let mut y = Vec::with_capacity(n * idx.len());
        let mut t = Vec::with_capacity(idx.len());
        for &i in idx {
            controller.encode(&data.cartesian[i], &mut x);
            controller.label(data.joint_row(i), &mut y);
            t.push(data.cartesian[i]);
        }
        (x, y, t)
    };
    let (train_x, train_y, train_t) = encode(train_idx);
    // The test loss and error are measured on (at most) 10 000 test samples.
    let (test_x, test_y, test_t) = encode(&test_idx[..test_idx.len().min(10_000)]);
    let error_probe = &test_t[..test_t.len().min(1000)];

    let kinematics = KinematicTree::new(model);
    let mut loss_fn = LossFn {
        controller: &controller,
        kind: if config.warmup_epochs > 0 {
            LossKind::Joint
        } else {
            config.loss
        },
        rest_weight: config.rest_weight,
        kinematics: &kinematics,
        rest: model.rest_pose().to_vec(),
    };
    // The network is trained as its own value; the controller keeps the maps.
    let mut net = controller.net.clone();

    // 3. Adam with the plateau rule.
    let mut adam = Adam::new(net.num_params(), config.learning_rate as f32);
    let mut lr = config.learning_rate;
    let mut grads = vec![0.0f32; net.num_params()];
    let mut scratch = vec![0.0f32; net.num_params()];
    let mut bx = Vec::new();
    let mut by = Vec::new();
    let mut bt = Vec::new();
    let mut rows: Vec<EpochMetrics> = Vec::new();
    let mut history: Vec<f64> = Vec::new();
    let errors = PoseErrors::new(&controller)?;
    let mut start = Instant::now();
    let mut epoch = 0;
    let (mut train_loss, mut test_loss) = (f64::NAN, f64::NAN);
    let mut perm: Vec<usize> = (0..train_t.len()).collect();
    let checkpoint = run.file("checkpoint");
    // A resume continues from the checkpoint; one stopped before its first starts anew.
    let resumed = if control.resuming() {
        checkpoint_dir::latest(&checkpoint)?
    } else {
        None
    };
    if let Some((dir, step)) = resumed {
        let bad = |why: String| checkpoint_dir::CheckpointError {
            path: dir.join("state.toml"),
            why,
        };
        let state: LoopState = checkpoint_dir::read_state(&dir, "state.toml")?;
        if state.epoch != step {
            return Err(bad(format!(
                "epoch {} against the manifest's {step}",
                state.epoch
            ))
            .into());
        }
        net = praxis_nn::Mlp::load(&dir.join("net"))?;
        if net.num_params() != grads.len() {
            return Err(checkpoint_dir::CheckpointError {
                path: dir.join("net"),
                why: "a network of another shape than this run's".into(),
            }
            .into());
        }
        checkpoint_dir::load_adam(&dir.join("adam.bin"), &mut adam)?;
        let pos: u128 = state
            .rng_word_pos
            .parse()
            .map_err(|_| bad("rng_word_pos is not a number".into()))?;
        rng.set_word_pos(pos);
        // The shuffle permutes the previous epoch's order in place, so the order is state too.
        let perm_path = dir.join("order.bin");
        let order: Vec<usize> = checkpoint_dir::read(&perm_path)?
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes(c.try_into().unwrap_or_default()) as usize)
            .collect();
        let mut seen = vec![false; perm.len()];
        if order.len() != perm.len()
            || order
                .iter()
                .any(|&i| i >= seen.len() || std::mem::replace(&mut seen[i], true))
        {
            return Err(checkpoint_dir::CheckpointError {
                path: perm_path,
                why: format!("not an order of this run's {} training samples", perm.len()),
            }
            .into());
        }
        perm = order;
        rows = checkpoint_dir::read_history::<_, IkLearnError>(
            &run.file("metrics.csv"),
            state.epoch,
            true,
            |r: &EpochMetrics| r.epoch,
        )?;
        // The warm-up's joint loss gives way to the configured one at the start of epoch
        // `warmup_epochs`, so a checkpoint after it was taken with the configured loss.
        if state.epoch > config.warmup_epochs {
            loss_fn.kind = config.loss;
        }
        lr = state.learning_rate;
        adam.lr = lr as f32;
        history = state.history;
        epoch = state.epoch;
        (train_loss, test_loss) = (state.train_loss, state.test_loss);
        start = Instant::now()
            .checked_sub(std::time::Duration::from_secs_f64(state.seconds))
            .unwrap_or(start);
    }
    let save_checkpoint = |net: &praxis_nn::Mlp,
                           adam: &Adam,
                           perm: &[usize],
                           state: LoopState|
     -> Result<(), IkLearnError> {
        checkpoint_dir::commit(&checkpoint, state.epoch, |fresh| {
            net.save(&fresh.join("net"))?;
            let order: Vec<u8> = perm
                .iter()
                .flat_map(|&i| (i as u64).to_le_bytes())
                .collect();
            praxis_report::write_atomic(&fresh.join("order.bin"), &order)?;
            praxis_report::write_atomic(
                &fresh.join("adam.bin"),
                &checkpoint_dir::adam_bytes(adam),
            )?;
            checkpoint_dir::write_state(fresh, "state.toml", &state)?;
            Ok::<(), IkLearnError>(())
        })
    };
    while epoch < config.epochs {
        if epoch == config.warmup_epochs && loss_fn.kind != config.loss {
            loss_fn.kind = config.loss;
            history.clear();
        }
        perm.shuffle(&mut rng);
        let mut sum = 0.0;
        for chunk in perm.chunks(config.batch) {
            bx.clear();
            by.clear();
            bt.clear();
            for &i in chunk {
                bx.extend_from_slice(&train_x[3 * i..3 * i + 3]);
                by.extend_from_slice(&train_y[n * i..n * i + n]);
                bt.push(train_t[i]);
            }
            let l = batch_loss(&net, &loss_fn, &bx, &bt, &by, &mut grads);
            let scale = 1.0 / chunk.len() as f32;
            grads.iter_mut().for_each(|g| *g *= scale);
            adam.step(net.params_mut(), &grads);
            sum += l * chunk.len() as f64;
        }
        train_loss = sum / train_t.len() as f64;
        test_loss = batch_loss(&net, &loss_fn, &test_x, &test_t, &test_y, &mut scratch);
        let probe =
            Accuracy::from_errors(&errors.of_params(&controller, net.params(), error_probe));
        rows.push(EpochMetrics {
            epoch,
            seconds: start.elapsed().as_secs_f64(),
            learning_rate: lr,
            train_loss,
            test_loss,
            test_mean_error_mm: probe.mean_error * 1e3,
        });
        on_epoch(epoch, train_loss, test_loss);
        epoch += 1;
        if !train_loss.is_finite() {
            return Err(IkLearnError::Config {
                field: "learning_rate",
                why: format!("training diverged at epoch {epoch} (loss {train_loss}); lower it"),
            });
        }
        history.push(train_loss);
        if config.schedule == Schedule::Cosine {
            let progress = epoch as f64 / config.epochs as f64;
            let low = 1e-3 * config.learning_rate;
            lr = praxis_nn::cosine_decay(config.learning_rate, low, progress);
            adam.lr = lr as f32;
        } else if history.len() > config.plateau_epochs {
            let before = history[history.len() - 1 - config.plateau_epochs];
            if (before - train_loss).abs() < config.plateau_delta {
                lr *= config.lr_decay;
                adam.lr = lr as f32;
                history.clear();
                history.push(train_loss);
            }
        }
        let stopping = control.stopping();
        if epoch % CHECKPOINT_EPOCHS == 0 || stopping {
            run.write_records("metrics.csv", &rows)?;
            save_checkpoint(
                &net,
                &adam,
                &perm,
                LoopState {
                    epoch,
                    learning_rate: lr,
                    history: history.clone(),
                    rng_word_pos: rng.get_word_pos().to_string(),
                    seconds: start.elapsed().as_secs_f64(),
                    train_loss,
                    test_loss,
                },
            )?;
            if stopping {
                RunDir::mark_interrupted(out)?;
                return Err(IkLearnError::Interrupted {
                    out: out.to_owned(),
                });
            }
        }
        if lr < config.min_learning_rate
            || config
                .budget_seconds
                .is_some_and(|b| start.elapsed().as_secs_f64() >= b)
        {
            break;
        }
    }
    let seconds = start.elapsed().as_secs_f64();

    // 4. Save, plot, evaluate on held-out reachable targets.
    controller.net = net;
    controller.save(&run.file("model"))?;
    run.write_records("metrics.csv", &rows)?;
    let curve = |label: &str, y: fn(&EpochMetrics) -> f64| Series {
        label: label.into(),
        points: rows.iter().map(|r| (r.epoch as f64 + 1.0, y(r))).collect(),
    };
    let title = format!(
        "supervised IK, {} loss, DoF {} ({} samples)",
        config.loss.as_str(),
        data.meta.dof_names.join(","),
        data.len()
    );
    let loss_label = match config.loss {
        LossKind::Joint => "MSE of normalised joints",
        LossKind::TaskSpace => "squared position error (m²) + rest term",
    };
    line_plot(
        &run.file("loss.png"),
        &title,
        "epoch",
        loss_label,
        &[
            curve("train", |r| r.train_loss),
            curve("test", |r| r.test_loss),
        ],
        true,
    )?;
    line_plot(
        &run.file("error.png"),
        &title,
        "epoch",
        "mean position error on test samples (mm)",
        &[curve("test", |r| r.test_mean_error_mm)],
        true,
    )?;
    let targets = sample_targets(
        &controller,
        config.eval_targets.max(1),
        config.seed.wrapping_add(crate::salts::HELD_OUT_TARGETS),
    )?;
    let (accuracy, us_per_query) = evaluate_timed(&controller, &targets)?;
    let report = SupervisedReport {
        num_params: controller.net.num_params(),
        train_samples: train_t.len(),
        test_samples: test_idx.len(),
        epochs: epoch,
        train_loss,
        test_loss,
        seconds,
        accuracy,
        us_per_query,
        curve: rows,
    };
    let text = format!(
        "num_params = {}\ntrain_samples = {}\ntest_samples = {}\nepochs = {}\ntrain_loss = {}\ntest_loss = {}\nseconds = {:.3}\nus_per_query = {:.3}\nheld-out reachable targets: {}\n",
        report.num_params,
        report.train_samples,
        report.test_samples,
        report.epochs,
        report.train_loss,
        report.test_loss,
        report.seconds,
        report.us_per_query,
        report.accuracy
    );
    praxis_report::write_atomic(&run.file("accuracy.txt"), text.as_bytes())?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use praxis_robot::bundled;

    /// ∂loss/∂output of both losses against central finite differences.
    #[test]
    fn loss_gradients_match_finite_differences() {
        let model = bundled::panda();
        let dof: Vec<String> = ["SHOULDER_ROT", "SHOULDER", "ELBOW", "WRIST"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let kinematics = KinematicTree::new(&model);
        let targets = [[0.3, -0.2, 0.4], [-0.1, 0.4, 0.2], [0.5, 0.1, 0.1]];
        let labels: Vec<f32> = (0..12).map(|i| ((i as f32) * 0.37).sin() * 0.8).collect();
        let y: Vec<f32> = (0..12).map(|i| ((i as f32) * 0.91).cos() * 0.7).collect();
        for (kind, output) in [
            (LossKind::Joint, OutputMap::Linear),
            (LossKind::TaskSpace, OutputMap::Linear),
        ] {
            let controller = IkController::new(&model, &dof, &[8], 0)
                .unwrap()
                .with_output(output);
            let f = LossFn {
                controller: &controller,
                kind,
                rest_weight: 0.01,
                kinematics: &kinematics,
                rest: model.rest_pose().to_vec(),
            };
            let mut g = vec![0.0f32; 12];
            f.eval(&targets, &labels, 0, &y, &mut g);
            let h = 1e-3f32;
            for i in 0..12 {
                let mut scratch = vec![0.0f32; 12];
                let mut yp = y.clone();
                yp[i] += h;
                let lp = f.eval(&targets, &labels, 0, &yp, &mut scratch);
                yp[i] -= 2.0 * h;
                let lm = f.eval(&targets, &labels, 0, &yp, &mut scratch);
                let fd = (lp - lm) / (2.0 * h as f64);
                assert!(
                    (fd - g[i] as f64).abs() < 2e-3 * (1.0 + fd.abs()),
                    "{kind:?} output {i}: analytic {} vs finite difference {fd}",
                    g[i]
                );
            }
        }
    }
}
