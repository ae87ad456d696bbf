//! What cognition learning needs of a task.

/// Who issued a command: System 1's proposal or a System 2 particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Who {
    /// System 1's proposal.
    System1,
    /// A System 2 (PSO) particle.
    System2,
}

/// One executed command as cognition learning scores it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attempt {
    /// Fitness (higher is better; System 2 maximises it).
    pub fitness: f64,
    /// Whether the result is accurate and reasonable enough to learn from.
    pub accepted: bool,
}

/// A task's simulated robot: commands are vectors in `[0, 1]ⁿ` (each coordinate a motor
/// parameter or joint over its range).
pub trait Attempts {
    /// A target (a point on the square, a position in space).
    type Target: Copy;
    /// What an attempt produced beyond its score (where the ball landed, where the hand
    /// went), for [`Attempts::remember`] and [`CognitionTask::spread`].
    type Outcome;
    /// The task's error.
    type Error: From<praxis_optim::OptimError>;
    /// Execute `x` for `target` once on the simulated robot (every call is one simulated
    /// attempt: counted and logged by the task).
    fn attempt(
        &mut self,
        target: Self::Target,
        x: &[f64],
        who: Who,
    ) -> Result<(Attempt, Self::Outcome), Self::Error>;
    /// An accepted attempt: `x` and its outcome join System 1's training data.
    fn remember(&mut self, x: &[f64], outcome: &Self::Outcome);
}

/// A task cognition learning can train: [`Attempts`] plus System 1.
pub trait CognitionTask: Attempts {
    /// System 1's command for `target`.
    fn propose(&mut self, target: Self::Target) -> Vec<f64>;
    /// Half-widths (per coordinate) of the box around System 1's proposal that System 2's
    /// swarm starts in, after `failures` unsolved episodes for training target `index`
    /// whose last System 1 attempt gave `outcome`.
    fn spread(
        &self,
        index: usize,
        target: Self::Target,
        outcome: &Self::Outcome,
        failures: u32,
    ) -> Vec<f64>;
    /// A System 2 of the task's own for `target`, started from System 1's proposal
    /// `start` (episode seed `seed`), run instead of the PSO; `None` (the default): the
    /// PSO. The arm's numeric IK is one (`ik::cognition`, `system2 = "numeric"`).
    fn own_system2(
        &mut self,
        target: Self::Target,
        start: &[f64],
        seed: u64,
    ) -> Option<Result<super::Episode, Self::Error>> {
        let _ = (target, start, seed);
        None
    }
    /// Retrain System 1 on its data (the `retrains`-th time, from 1).
    fn retrain(&mut self, retrains: u64) -> Result<(), Self::Error>;
    /// Attempts executed so far (for progress).
    fn attempts(&self) -> u64;
}
