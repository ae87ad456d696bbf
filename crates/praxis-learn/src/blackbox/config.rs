/// Which optimiser adjusts the weights.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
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
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct BlackboxConfig {
    /// The robot: a bundled one (`panda`) or a URDF file.
    #[arg(long)]
    pub robot: String,
    /// The optimiser.
    #[arg(long)]
    pub optimizer: OptimizerKind,
    /// Enabled joints (names or aliases); the others stay at the rest pose.
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub dof: Vec<String>,
    /// Hidden layer sizes (thesis: 256, 128; sigmoid).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub hidden: Vec<usize>,
    /// Targets per episode (thesis: 10).
    #[arg(long)]
    pub targets_per_episode: usize,
    /// Episodes (= generations; thesis: 2000).
    #[arg(long)]
    pub episodes: usize,
    /// Wall-clock budget in seconds (stops earlier than `episodes` when set).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub budget_seconds: Option<f64>,
    /// Loss of a target whose commanded pose crashes (m).
    #[arg(long)]
    pub crash_penalty: f64,
    /// Population (DE: default 15 × dims as SciPy; PSO: particles, default 50).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
    /// ES antithetic pairs.
    #[arg(long)]
    pub es_pairs: usize,
    /// ES perturbation scale.
    #[arg(long)]
    pub es_sigma: f64,
    /// ES Adam learning rate (at the start).
    #[arg(long)]
    pub es_learning_rate: f64,
    /// ES learning rate at the end: cosine decay from `es_learning_rate` over the run
    /// (progress = the larger of episodes done and budget spent). Equal to
    /// `es_learning_rate` for a constant rate.
    #[arg(long)]
    pub es_learning_rate_final: f64,
    /// PSO: initial inertia weight ω₀.
    #[arg(long)]
    pub pso_inertia: f64,
    /// PSO: factor applied to ω after every iteration.
    #[arg(long)]
    pub pso_inertia_decay: f64,
    /// PSO: velocity clamp per weight.
    #[arg(long)]
    pub pso_max_velocity: f64,
    /// PSO: particles start within ± this of the initial network's weights.
    #[arg(long)]
    pub pso_start_spread: f64,
    /// DE and PSO search every weight within ± this bound.
    #[arg(long)]
    pub weight_bound: f64,
    /// Held-out targets of the final evaluation.
    #[arg(long)]
    pub eval_targets: usize,
    /// Seed of everything (network init, optimiser, targets).
    #[arg(long)]
    pub seed: u64,
}

impl Default for BlackboxConfig {
    fn default() -> Self {
        BlackboxConfig {
            robot: "panda".into(),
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
    /// Check every value; the error names the first bad field.
    pub fn check(&self) -> Result<(), super::BlackboxError> {
        let bad = |field: &'static str, why: &str| {
            Err(super::BlackboxError::Config {
                field,
                why: why.into(),
            })
        };
        praxis_report::config_codec::check_at_least_one(&[
            ("targets_per_episode", self.targets_per_episode),
            ("episodes", self.episodes),
            ("es_pairs", self.es_pairs),
            ("eval_targets", self.eval_targets),
        ])
        .or_else(|p| bad(p.field, p.why))?;
        if self.population == Some(0) {
            return bad("population", "must be at least 1");
        }
        if let Some(b) = self.budget_seconds
            && !(b.is_finite() && b > 0.0)
        {
            return bad("budget_seconds", "must be a positive number of seconds");
        }
        praxis_report::config_codec::check_positive(&[
            ("es_sigma", self.es_sigma),
            ("es_learning_rate", self.es_learning_rate),
            ("pso_max_velocity", self.pso_max_velocity),
            ("pso_inertia_decay", self.pso_inertia_decay),
            ("weight_bound", self.weight_bound),
        ])
        .or_else(|p| bad(p.field, p.why))?;
        praxis_report::config_codec::check_non_negative(&[
            ("crash_penalty", self.crash_penalty),
            ("es_learning_rate_final", self.es_learning_rate_final),
            ("pso_inertia", self.pso_inertia),
            ("pso_start_spread", self.pso_start_spread),
        ])
        .or_else(|p| bad(p.field, p.why))?;
        if self.hidden.is_empty() || self.hidden.contains(&0) {
            return bad("hidden", "needs at least one positive layer size");
        }
        if let Some(why) = praxis_report::config_codec::integer_problem(self.seed) {
            return bad("seed", why);
        }
        Ok(())
    }
}
