//! The optimiser's side of a supervised run: the network under training, Adam, the
//! learning-rate schedule, the shuffled order — one epoch at a time — and its checkpoint.

use std::path::{Path, PathBuf};

use praxis_nn::{Adam, Mlp};
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::loss::{LossFn, batch_loss};
use super::split::Split;
use super::{EpochMetrics, Schedule, SupervisedConfig};
use crate::checkpoint_dir;
use crate::ik::IkLearnError;

/// The training loop's state at a checkpoint (`state.toml`), beside the network (`net/`),
/// Adam's moments (`adam.bin`) and the shuffled order (`order.bin`).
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

/// Everything that changes from epoch to epoch.
pub(super) struct Trainer {
    pub(super) net: Mlp,
    adam: Adam,
    pub(super) lr: f64,
    /// Training losses since the last plateau decay.
    history: Vec<f64>,
    rng: ChaCha8Rng,
    /// The training samples' order, shuffled in place every epoch.
    perm: Vec<usize>,
    /// Epochs done.
    pub(super) epoch: usize,
    /// Every epoch's metrics so far.
    pub(super) rows: Vec<EpochMetrics>,
    pub(super) train_loss: f64,
    pub(super) test_loss: f64,
    grads: Vec<f32>,
    scratch: Vec<f32>,
    batch: (Vec<f32>, Vec<f32>, Vec<[f64; 3]>),
}

impl Trainer {
    /// Epoch 0 of `net` over `train_len` samples, shuffled by `rng`.
    pub(super) fn new(
        config: &SupervisedConfig,
        net: Mlp,
        rng: ChaCha8Rng,
        train_len: usize,
    ) -> Trainer {
        let p = net.num_params();
        Trainer {
            adam: Adam::new(p, config.learning_rate as f32),
            net,
            lr: config.learning_rate,
            history: Vec::new(),
            rng,
            perm: (0..train_len).collect(),
            epoch: 0,
            rows: Vec::new(),
            train_loss: f64::NAN,
            test_loss: f64::NAN,
            grads: vec![0.0; p],
            scratch: vec![0.0; p],
            batch: Default::default(),
        }
    }

    /// One shuffled pass over the training split in batches of `batch`, one Adam step
    /// each; then the test loss. Sets and returns (train loss, test loss).
    pub(super) fn run_epoch(&mut self, loss: &LossFn, split: &Split, batch: usize) -> (f64, f64) {
        let n = loss.controller.mask().count();
        let train = &split.train;
        self.perm.shuffle(&mut self.rng);
        let (bx, by, bt) = &mut self.batch;
        let mut sum = 0.0;
        for chunk in self.perm.chunks(batch) {
            bx.clear();
            by.clear();
            bt.clear();
            for &i in chunk {
                bx.extend_from_slice(&train.x[3 * i..3 * i + 3]);
                by.extend_from_slice(&train.y[n * i..n * i + n]);
                bt.push(train.targets[i]);
            }
            let l = batch_loss(&self.net, loss, bx, bt, by, &mut self.grads);
            let scale = 1.0 / chunk.len() as f32;
            self.grads.iter_mut().for_each(|g| *g *= scale);
            self.adam.step(self.net.params_mut(), &self.grads);
            sum += l * chunk.len() as f64;
        }
        self.train_loss = sum / train.targets.len() as f64;
        let test = &split.test;
        self.test_loss = batch_loss(
            &self.net,
            loss,
            &test.x,
            &test.targets,
            &test.y,
            &mut self.scratch,
        );
        (self.train_loss, self.test_loss)
    }

    /// The learning rate after epoch `self.epoch` (counted): the cosine schedule's value,
    /// or ×`lr_decay` when the training loss moved less than `plateau_delta` over
    /// `plateau_epochs` epochs.
    pub(super) fn schedule(&mut self, config: &SupervisedConfig) {
        self.history.push(self.train_loss);
        if config.schedule == Schedule::Cosine {
            let progress = self.epoch as f64 / config.epochs as f64;
            let low = 1e-3 * config.learning_rate;
            self.lr = praxis_nn::cosine_decay(config.learning_rate, low, progress);
            self.adam.lr = self.lr as f32;
        } else if self.history.len() > config.plateau_epochs {
            let before = self.history[self.history.len() - 1 - config.plateau_epochs];
            if (before - self.train_loss).abs() < config.plateau_delta {
                self.lr *= config.lr_decay;
                self.adam.lr = self.lr as f32;
                self.history.clear();
                self.history.push(self.train_loss);
            }
        }
    }

    /// The warm-up ended: the plateau rule starts again with the configured loss.
    pub(super) fn restart_plateau(&mut self) {
        self.history.clear();
    }

    /// Commit a checkpoint of epoch `self.epoch` into `checkpoint`, `seconds` of training
    /// behind it.
    pub(super) fn save(&self, checkpoint: &Path, seconds: f64) -> Result<(), IkLearnError> {
        let state = LoopState {
            epoch: self.epoch,
            learning_rate: self.lr,
            history: self.history.clone(),
            rng_word_pos: self.rng.get_word_pos().to_string(),
            seconds,
            train_loss: self.train_loss,
            test_loss: self.test_loss,
        };
        checkpoint_dir::commit(checkpoint, state.epoch, |fresh| {
            self.net.save(&fresh.join("net"))?;
            let order: Vec<u8> = self
                .perm
                .iter()
                .flat_map(|&i| (i as u64).to_le_bytes())
                .collect();
            praxis_report::write_atomic(&fresh.join("order.bin"), &order)?;
            praxis_report::write_atomic(
                &fresh.join("adam.bin"),
                &checkpoint_dir::adam_bytes(&self.adam),
            )?;
            checkpoint_dir::write_state(fresh, "state.toml", &state)?;
            Ok::<(), IkLearnError>(())
        })
    }

    /// Continue from the latest checkpoint in `checkpoint` (the epochs before it read back
    /// from `metrics`): `Some(seconds)` of training behind it, or `None` when there is no
    /// checkpoint yet (the run starts anew). Every file is checked against this run.
    pub(super) fn restore(
        &mut self,
        checkpoint: &Path,
        metrics: &Path,
    ) -> Result<Option<f64>, IkLearnError> {
        let Some((dir, step)) = checkpoint_dir::latest(checkpoint)? else {
            return Ok(None);
        };
        let bad = |path: PathBuf, why: String| checkpoint_dir::CheckpointError { path, why };
        let state: LoopState = checkpoint_dir::read_state(&dir, "state.toml")?;
        if state.epoch != step {
            let why = format!("epoch {} against the manifest's {step}", state.epoch);
            return Err(bad(dir.join("state.toml"), why).into());
        }
        let net = Mlp::load(&dir.join("net"))?;
        if net.num_params() != self.grads.len() {
            let why = "a network of another shape than this run's".into();
            return Err(bad(dir.join("net"), why).into());
        }
        self.net = net;
        checkpoint_dir::load_adam(&dir.join("adam.bin"), &mut self.adam)?;
        let pos: u128 = state.rng_word_pos.parse().map_err(|_| {
            bad(
                dir.join("state.toml"),
                "rng_word_pos is not a number".into(),
            )
        })?;
        self.rng.set_word_pos(pos);
        // The shuffle permutes the previous epoch's order in place, so the order is state too.
        let perm_path = dir.join("order.bin");
        let order: Vec<usize> = checkpoint_dir::read(&perm_path)?
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes(c.try_into().unwrap_or_default()) as usize)
            .collect();
        let mut seen = vec![false; self.perm.len()];
        if order.len() != self.perm.len()
            || order
                .iter()
                .any(|&i| i >= seen.len() || std::mem::replace(&mut seen[i], true))
        {
            let why = format!(
                "not an order of this run's {} training samples",
                self.perm.len()
            );
            return Err(bad(perm_path, why).into());
        }
        self.perm = order;
        self.rows = checkpoint_dir::read_history::<_, IkLearnError>(
            metrics,
            state.epoch,
            true,
            |r: &EpochMetrics| r.epoch,
        )?;
        self.lr = state.learning_rate;
        self.adam.lr = self.lr as f32;
        self.history = state.history;
        self.epoch = state.epoch;
        (self.train_loss, self.test_loss) = (state.train_loss, state.test_loss);
        Ok(Some(state.seconds))
    }
}
