//! The settings of a supervised run: the loss, the learning-rate schedule and every
//! hyperparameter, which are also the CLI's flags and `config.txt`.

use praxis_nn::Activation;

use crate::ik::IkLearnError;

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
    /// Check the settings; the error names the first bad one.
    pub(crate) fn check(&self) -> Result<(), IkLearnError> {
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
