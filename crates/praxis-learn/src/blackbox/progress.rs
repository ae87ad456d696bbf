//! How far a black-box run is: the optimiser, the counters and the learning curves, and
//! the checkpoint that holds them (`search.bin`, `state.toml`, with `metrics.csv` and
//! `validation.csv` beside the run).

use std::path::Path;

use praxis_report::RunDir;

use super::search::Search;
use super::train::{GenerationMetrics, ValidationRecord};
use super::{BlackboxConfig, BlackboxError};
use crate::checkpoint_dir;
use crate::ik::TargetStream;

/// The loop's counters at a checkpoint (`state.toml`), beside the optimiser's state.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
struct LoopState {
    generation: usize,
    evaluations: usize,
    seconds: f64,
    /// Position of the training-target stream (ChaCha8 word position, decimal).
    episodes_word_pos: String,
}

/// Everything a generation changes.
pub(super) struct Progress {
    pub(super) search: Search,
    /// Generations done.
    pub(super) generation: usize,
    /// Objective evaluations so far.
    pub(super) evaluations: usize,
    /// One row per generation.
    pub(super) rows: Vec<GenerationMetrics>,
    /// The current answer on the validation targets, every few generations.
    pub(super) validation: Vec<ValidationRecord>,
}

impl Progress {
    /// Generation 0 of `search`.
    pub(super) fn new(search: Search) -> Progress {
        Progress {
            search,
            generation: 0,
            evaluations: 0,
            rows: Vec::new(),
            validation: Vec::new(),
        }
    }

    /// Count a generation's `costs` and add its row, `seconds` into the run.
    pub(super) fn record(&mut self, costs: &[f64], seconds: f64) {
        self.evaluations += costs.len();
        self.rows.push(GenerationMetrics {
            generation: self.generation,
            evaluations: self.evaluations,
            seconds,
            loss_mean: costs.iter().sum::<f64>() / costs.len().max(1) as f64,
            loss_best: costs.iter().copied().fold(f64::INFINITY, f64::min),
        });
    }

    /// Add the current answer's validation loss.
    pub(super) fn validate(&mut self, loss: f64, seconds: f64) {
        self.validation.push(ValidationRecord {
            generation: self.generation,
            evaluations: self.evaluations,
            seconds,
            validation_loss: loss,
        });
    }

    /// Write the curves and commit a checkpoint of generation `self.generation`, the
    /// target stream at `episodes`, `seconds` into the run.
    pub(super) fn save(
        &self,
        run: &RunDir,
        checkpoint: &Path,
        episodes: &TargetStream,
        seconds: f64,
    ) -> Result<(), BlackboxError> {
        run.write_records("metrics.csv", &self.rows)?;
        run.write_records("validation.csv", &self.validation)?;
        let state = LoopState {
            generation: self.generation,
            evaluations: self.evaluations,
            seconds,
            episodes_word_pos: episodes.word_pos().to_string(),
        };
        checkpoint_dir::commit(checkpoint, state.generation, |fresh| {
            let bytes =
                postcard::to_stdvec(&self.search).map_err(|e| checkpoint_dir::CheckpointError {
                    path: fresh.join("search.bin"),
                    why: e.to_string(),
                })?;
            praxis_report::write_atomic(&fresh.join("search.bin"), &bytes)?;
            checkpoint_dir::write_state(fresh, "state.toml", &state)?;
            Ok::<(), BlackboxError>(())
        })
    }

    /// Continue from the latest checkpoint in `checkpoint` (the target stream moved to its
    /// position, the curves read back from the run): `Some(seconds)` into the run, or
    /// `None` when there is none yet (the run starts anew). The optimiser's state must be
    /// `config`'s over `dim` parameters.
    pub(super) fn restore(
        &mut self,
        run: &RunDir,
        checkpoint: &Path,
        config: &BlackboxConfig,
        episodes: &mut TargetStream,
    ) -> Result<Option<f64>, BlackboxError> {
        let Some((dir, step)) = checkpoint_dir::latest(checkpoint)? else {
            return Ok(None);
        };
        let bad = |name: &str, why: String| checkpoint_dir::CheckpointError {
            path: dir.join(name),
            why,
        };
        let state: LoopState = checkpoint_dir::read_state(&dir, "state.toml")?;
        if state.generation != step {
            let why = format!(
                "generation {} against the manifest's {step}",
                state.generation
            );
            return Err(bad("state.toml", why).into());
        }
        let saved: Search =
            postcard::from_bytes(&checkpoint_dir::read(&dir.join("search.bin"))?)
                .map_err(|e| bad("search.bin", format!("not an optimiser state ({e})")))?;
        let (name, dim) = (saved.get_ref().name(), saved.get_ref().dim());
        let want = self.search.get_ref().dim();
        if name != config.optimizer.as_str() || dim != want {
            let why = format!(
                "a {name} state over {dim} parameters, this run is {} over {want}",
                config.optimizer.as_str()
            );
            return Err(bad("search.bin", why).into());
        }
        self.search = saved;
        let pos: u128 = state
            .episodes_word_pos
            .parse()
            .map_err(|_| bad("state.toml", "episodes_word_pos is not a number".into()))?;
        episodes.set_word_pos(pos);
        self.rows = checkpoint_dir::read_history::<_, BlackboxError>(
            &run.file("metrics.csv"),
            step,
            true,
            |r: &GenerationMetrics| r.generation,
        )?;
        self.validation = checkpoint_dir::read_history::<_, BlackboxError>(
            &run.file("validation.csv"),
            step,
            false,
            |r: &ValidationRecord| r.generation,
        )?;
        self.generation = step;
        self.evaluations = state.evaluations;
        Ok(Some(state.seconds))
    }
}
