//! How a long training run is driven from outside: resumed, and stopped at a signal.

use std::sync::atomic::{AtomicBool, Ordering};

/// How a training run is driven: continued from its checkpoint, and stopped at a flag.
/// Used by the learners whose runs are interruptible (`ik::supervised::train_with`,
/// `blackbox::train_with`, `ik::morphology_with`, `pitch::run_experiment_with`).
#[derive(Debug, Default, Clone, Copy)]
pub struct TrainControl<'a> {
    /// Continue the run in its folder from its `checkpoint/`: the same steps follow, bit for
    /// bit, as in an uninterrupted run of the same config (unless a wall-clock budget ends
    /// it).
    pub resume: bool,
    /// Checked at every safe point (an epoch, a checkpoint interval, a stage): once set,
    /// the run writes its checkpoint, marks its folder interrupted and returns its
    /// learner's `Interrupted` error.
    pub stop: Option<&'a AtomicBool>,
}

impl TrainControl<'_> {
    /// Whether a stop has been asked for.
    pub fn stopping(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::SeqCst))
    }
}
