/// Which optimiser adjusts the weights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OptimizerKind {
    /// Differential evolution, SciPy's defaults (the thesis's setting).
    De,
    /// Inertia-weight PSO.
    Pso,
    /// OpenAI-style evolution strategy.
    Es,
}

impl OptimizerKind {
    /// The CLI spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            OptimizerKind::De => "de",
            OptimizerKind::Pso => "pso",
            OptimizerKind::Es => "es",
        }
    }
}

/// Every hyperparameter of a black-box run; the CLI's flags and the saved `config.txt`.
#[derive(Debug, Clone, PartialEq)]
pub struct BlackboxConfig {
    /// The optimiser.
    pub optimizer: OptimizerKind,
    /// Enabled joints (names or aliases); the others stay at the rest pose.
    pub dof: Vec<String>,
    /// Hidden layer sizes (thesis: 256, 128; sigmoid).
    pub hidden: Vec<usize>,
    /// Targets per episode (thesis: 10).
    pub targets_per_episode: usize,
    /// Episodes (= generations; thesis: 2000).
    pub episodes: usize,
    /// Wall-clock budget in seconds (stops earlier than `episodes` when set).
    pub budget_seconds: Option<f64>,
    /// Loss of a target whose commanded pose crashes (m).
    pub crash_penalty: f64,
    /// Population (DE: default 15 × dims as SciPy; PSO: particles, default 50).
    pub population: Option<usize>,
    /// ES antithetic pairs.
    pub es_pairs: usize,
    /// ES perturbation scale.
    pub es_sigma: f64,
    /// ES Adam learning rate (at the start).
    pub es_learning_rate: f64,
    /// ES learning rate at the end: cosine decay from `es_learning_rate` over the run
    /// (progress = the larger of episodes done and budget spent). Equal to
    /// `es_learning_rate` for a constant rate.
    pub es_learning_rate_final: f64,
    /// PSO: initial inertia weight ω₀.
    pub pso_inertia: f64,
    /// PSO: factor applied to ω after every iteration.
    pub pso_inertia_decay: f64,
    /// PSO: velocity clamp per weight.
    pub pso_max_velocity: f64,
    /// PSO: particles start within ± this of the initial network's weights.
    pub pso_start_spread: f64,
    /// DE and PSO search every weight within ± this bound.
    pub weight_bound: f64,
    /// Held-out targets of the final evaluation.
    pub eval_targets: usize,
    /// Seed of everything (network init, optimiser, targets).
    pub seed: u64,
}

impl Default for BlackboxConfig {
    fn default() -> Self {
        BlackboxConfig {
            optimizer: OptimizerKind::Es,
            dof: vec!["SHOULDER".into(), "ELBOW".into()],
            hidden: vec![256, 128],
            targets_per_episode: 10,
            episodes: 2000,
            budget_seconds: None,
            crash_penalty: 1.0,
            population: None,
            es_pairs: 64,
            es_sigma: 0.01,
            es_learning_rate: 0.005,
            es_learning_rate_final: 0.0005,
            pso_inertia: 0.9,
            pso_inertia_decay: 0.999,
            pso_max_velocity: 0.05,
            pso_start_spread: 0.1,
            weight_bound: 2.0,
            eval_targets: 1000,
            seed: 0,
        }
    }
}

impl BlackboxConfig {
    /// The resolved config as `key = value` entries (for `config.txt`).
    pub fn entries(&self) -> Vec<(&'static str, String)> {
        vec![
            ("optimizer", self.optimizer.as_str().into()),
            ("dof", self.dof.join(",")),
            (
                "hidden",
                self.hidden
                    .iter()
                    .map(|h| h.to_string())
                    .collect::<Vec<_>>()
                    .join(","),
            ),
            ("targets_per_episode", self.targets_per_episode.to_string()),
            ("episodes", self.episodes.to_string()),
            (
                "budget_seconds",
                self.budget_seconds.map_or("none".into(), |s| s.to_string()),
            ),
            ("crash_penalty", self.crash_penalty.to_string()),
            (
                "population",
                self.population.map_or("default".into(), |p| p.to_string()),
            ),
            ("es_pairs", self.es_pairs.to_string()),
            ("es_sigma", self.es_sigma.to_string()),
            ("es_learning_rate", self.es_learning_rate.to_string()),
            (
                "es_learning_rate_final",
                self.es_learning_rate_final.to_string(),
            ),
            ("pso_inertia", self.pso_inertia.to_string()),
            ("pso_inertia_decay", self.pso_inertia_decay.to_string()),
            ("pso_max_velocity", self.pso_max_velocity.to_string()),
            ("pso_start_spread", self.pso_start_spread.to_string()),
            ("weight_bound", self.weight_bound.to_string()),
            ("eval_targets", self.eval_targets.to_string()),
            ("seed", self.seed.to_string()),
        ]
    }
}
