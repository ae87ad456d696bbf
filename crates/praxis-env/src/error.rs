//! Errors of environments.

/// Everything that can go wrong creating or running an environment.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// No environment is registered under this id.
    #[error("unknown environment '{id}' (registered: {known})")]
    UnknownEnv {
        /// The id asked for.
        id: String,
        /// The registered ids, comma separated.
        known: String,
    },
    /// A configuration key the environment does not know.
    #[error("{env}: unknown config key '{key}' (known: {known})")]
    UnknownConfigKey {
        /// The environment id.
        env: String,
        /// The key.
        key: String,
        /// The keys it knows.
        known: String,
    },
    /// A configuration value that does not parse or is out of range.
    #[error("{env}: config {key} = '{value}': {why}")]
    BadConfigValue {
        /// The environment id.
        env: String,
        /// The key.
        key: String,
        /// The value given.
        value: String,
        /// What is wrong.
        why: String,
    },
    /// An action of the wrong length.
    #[error("action has {got} values, the action space has {expected}")]
    ActionShape {
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// An action with a NaN or infinite entry.
    #[error("action[{index}] is not finite: {value}")]
    ActionNotFinite {
        /// The entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Goals of the wrong length for `compute_reward`.
    #[error("{what}: expected {expected} values, got {got}")]
    GoalShape {
        /// `achieved_goal` or `desired_goal`.
        what: &'static str,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A NaN or infinite goal value.
    #[error("{what}[{index}] is not finite: {value}")]
    GoalNotFinite {
        /// `achieved_goal` or `desired_goal`.
        what: &'static str,
        /// The entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// An observation a scripted expert cannot read: the wrong length, or not finite.
    #[error("the {task} expert reads a flat observation of {expected} finite values: {why}")]
    ExpertObservation {
        /// The task (`PickAndPlace`, …).
        task: &'static str,
        /// Values expected.
        expected: usize,
        /// What is wrong.
        why: String,
    },
    /// A goal-conditioned call on an env that is not goal-conditioned.
    #[error("{env} is not goal-conditioned (no achieved_goal / desired_goal)")]
    NotGoalConditioned {
        /// The env's id.
        env: String,
    },
    /// A reset option the env does not take, or out of its range.
    #[error("{env}: reset option `{option}`: {why}")]
    BadResetOption {
        /// The env's id.
        env: String,
        /// The option.
        option: &'static str,
        /// What is wrong.
        why: String,
    },
    /// A vector env reset with a seed list of the wrong length.
    #[error("{got} seeds for {expected} environments")]
    SeedCount {
        /// Environments.
        expected: usize,
        /// Seeds given.
        got: usize,
    },
    /// `step` called before `reset`, or after the episode ended without a reset.
    #[error("step() called {when}; call reset() first")]
    NeedsReset {
        /// `before reset()` or `after the episode ended`.
        when: &'static str,
    },
    /// A thread pool could not be built.
    #[error("cannot start worker threads: {0}")]
    Threads(String),
    /// A pool of no threads was asked for.
    #[error("threads must be at least 1")]
    NoThreads,
    /// The render mode is not supported.
    #[error("render mode '{mode}' is not supported by {env} (supported: {supported})")]
    RenderMode {
        /// The mode asked for.
        mode: String,
        /// The environment id.
        env: String,
        /// Supported modes.
        supported: String,
    },
    /// An error of the simulation.
    #[error(transparent)]
    Sim(#[from] praxis_sim::SimError),
    /// An error of the robot model (boxed: it is large and rare).
    #[error(transparent)]
    Model(Box<praxis_robot::ModelError>),
    /// A joint name or vector rejected by the robot model.
    #[error(transparent)]
    Lookup(#[from] praxis_robot::LookupError),
    /// A wrapper's own work failed (e.g. a viewer's recording could not be written).
    #[error("{wrapper}: {why}")]
    Wrapper {
        /// The wrapper, e.g. `RerunRecorder`.
        wrapper: &'static str,
        /// What went wrong.
        why: String,
    },
}

impl From<praxis_robot::ModelError> for EnvError {
    fn from(e: praxis_robot::ModelError) -> Self {
        EnvError::Model(Box::new(e))
    }
}
