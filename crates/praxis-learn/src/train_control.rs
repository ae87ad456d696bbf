//! How a long training run is driven from outside: started, replaced or resumed in its
//! folder, and stopped at a signal.

use std::sync::atomic::{AtomicBool, Ordering};

pub use praxis_report::RunMode;

/// How a training run is driven: how it takes its folder (new, replacing the run there, or
/// continuing it from its checkpoint), and a flag that stops it. Used by every learner
/// whose runs are interruptible (`ppo::train_with`, `ik::supervised::train_with`,
/// `blackbox::train_with`, `pitch::run_experiment_with`,
/// `benchmark::run`).
#[derive(Debug, Default, Clone, Copy)]
pub struct TrainControl<'a> {
    /// How the run opens its folder ([`RunMode`]). With `Resume`, the run continues from
    /// its `checkpoint/`: the same steps follow, bit for bit, as in an uninterrupted run of
    /// the same config (unless a wall-clock budget ends it); a run stopped before its first
    /// checkpoint starts again from its beginning.
    pub mode: RunMode,
    /// Checked at every safe point (an epoch, a checkpoint interval, a stage): once set,
    /// the run writes its checkpoint, marks its folder interrupted and returns its
    /// learner's `Interrupted` error.
    pub stop: Option<&'a AtomicBool>,
}

impl<'a> TrainControl<'a> {
    /// A run in `mode`, stopped by `stop`.
    pub fn new(mode: RunMode, stop: Option<&'a AtomicBool>) -> Self {
        TrainControl { mode, stop }
    }

    /// Whether the run continues the one in its folder.
    pub fn resuming(&self) -> bool {
        self.mode.is_resume()
    }

    /// Whether a stop has been asked for.
    pub fn stopping(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::SeqCst))
    }
}
