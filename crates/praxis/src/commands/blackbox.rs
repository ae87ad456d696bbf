//! `praxis blackbox …`: black-box optimisation of the IK network (thesis Algorithm 3.2).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, Subcommand, ValueEnum};
use praxis_learn::blackbox::{self, BlackboxConfig, OptimizerKind};

/// Black-box subcommands.
#[derive(Debug, Subcommand)]
pub enum BlackboxCommand {
    /// Train the IK network's weights with a gradient-free optimiser.
    Train(TrainArgs),
    /// Evaluate a trained controller on held-out reachable targets.
    Eval(EvalArgs),
}

/// The optimiser.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OptimizerArg {
    /// Differential evolution (SciPy's defaults, the thesis's setting).
    De,
    /// Inertia-weight particle swarm.
    Pso,
    /// Evolution strategy (antithetic, rank-shaped, Adam).
    Es,
}

/// The defaults of every flag are `BlackboxConfig::default()`'s: one source of truth.
fn defaults() -> BlackboxConfig {
    BlackboxConfig::default()
}

/// Arguments of `blackbox train` (the fields of `BlackboxConfig`).
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// The optimiser.
    #[arg(long, value_enum, default_value_t = OptimizerArg::Es)]
    pub optimizer: OptimizerArg,
    /// Enabled joints (names or aliases).
    #[arg(long, value_delimiter = ',', default_values_t = defaults().dof)]
    pub dof: Vec<String>,
    /// Hidden layer sizes.
    #[arg(long, value_delimiter = ',', default_values_t = defaults().hidden)]
    pub hidden: Vec<usize>,
    /// Targets per episode.
    #[arg(long, default_value_t = defaults().targets_per_episode)]
    pub targets_per_episode: usize,
    /// Episodes (= generations).
    #[arg(long, default_value_t = defaults().episodes)]
    pub episodes: usize,
    /// Wall-clock budget (s); stops earlier than --episodes.
    #[arg(long)]
    pub budget_seconds: Option<f64>,
    /// Loss of a crashing target (m).
    #[arg(long, default_value_t = defaults().crash_penalty)]
    pub crash_penalty: f64,
    /// Population (DE default 15 × parameters, PSO default 50).
    #[arg(long)]
    pub population: Option<usize>,
    /// ES antithetic pairs.
    #[arg(long, default_value_t = defaults().es_pairs)]
    pub es_pairs: usize,
    /// ES perturbation scale σ.
    #[arg(long, default_value_t = defaults().es_sigma)]
    pub es_sigma: f64,
    /// ES Adam learning rate.
    #[arg(long, default_value_t = defaults().es_learning_rate)]
    pub es_learning_rate: f64,
    /// ES learning rate at the end of the run (cosine decay; equal to the start for none).
    #[arg(long, default_value_t = defaults().es_learning_rate_final)]
    pub es_learning_rate_final: f64,
    /// PSO: initial inertia weight.
    #[arg(long, default_value_t = defaults().pso_inertia)]
    pub pso_inertia: f64,
    /// PSO: inertia factor per iteration.
    #[arg(long, default_value_t = defaults().pso_inertia_decay)]
    pub pso_inertia_decay: f64,
    /// PSO: velocity clamp per weight.
    #[arg(long, default_value_t = defaults().pso_max_velocity)]
    pub pso_max_velocity: f64,
    /// PSO: particles start within ± this of the initial weights.
    #[arg(long, default_value_t = defaults().pso_start_spread)]
    pub pso_start_spread: f64,
    /// DE and PSO search each weight within ± this.
    #[arg(long, default_value_t = defaults().weight_bound)]
    pub weight_bound: f64,
    /// Held-out targets of the final evaluation.
    #[arg(long, default_value_t = defaults().eval_targets)]
    pub eval_targets: usize,
    /// Seed.
    #[arg(long, default_value_t = defaults().seed)]
    pub seed: u64,
    /// Run folder (default runs/blackbox-OPTIMIZER-DOF-seedS).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `blackbox eval`: the same model and targets as `ik eval`, and other models
/// to score on those targets.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The model and the targets.
    #[command(flatten)]
    pub held_out: super::ik::HeldOutArgs,
    /// Also score these trained IK models (`praxis ik train` run folders, say) on the
    /// same targets, for a side-by-side comparison.
    #[arg(long, value_name = "MODEL")]
    pub compare: Vec<PathBuf>,
}

/// Run a blackbox subcommand.
pub fn run(cmd: BlackboxCommand) -> Result<()> {
    match cmd {
        BlackboxCommand::Train(a) => train(a),
        BlackboxCommand::Eval(a) => eval(a),
    }
}

fn train(a: TrainArgs) -> Result<()> {
    let config = BlackboxConfig {
        optimizer: match a.optimizer {
            OptimizerArg::De => OptimizerKind::De,
            OptimizerArg::Pso => OptimizerKind::Pso,
            OptimizerArg::Es => OptimizerKind::Es,
        },
        dof: a.dof,
        hidden: a.hidden,
        targets_per_episode: a.targets_per_episode,
        episodes: a.episodes,
        budget_seconds: a.budget_seconds,
        crash_penalty: a.crash_penalty,
        population: a.population,
        es_pairs: a.es_pairs,
        es_sigma: a.es_sigma,
        es_learning_rate: a.es_learning_rate,
        es_learning_rate_final: a.es_learning_rate_final,
        pso_inertia: a.pso_inertia,
        pso_inertia_decay: a.pso_inertia_decay,
        pso_max_velocity: a.pso_max_velocity,
        pso_start_spread: a.pso_start_spread,
        weight_bound: a.weight_bound,
        eval_targets: a.eval_targets,
        seed: a.seed,
    };
    let out = a.out.unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/blackbox-{}-{}-seed{}",
            config.optimizer.as_str(),
            config.dof.join("_"),
            config.seed
        ))
    });
    let bar = super::progress_bar(config.episodes as u64, "episodes");
    let report = blackbox::train(&config, &out, |_, _, loss| {
        bar.set_message(format!("loss {loss:.4} m"));
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "black-box IK, optimizer {}, DoF {}: {} parameters",
        config.optimizer.as_str(),
        config.dof.join(","),
        report.num_params
    )?;
    writeln!(
        o,
        "{} episodes, {} evaluations in {:.1} s",
        report.generations, report.evaluations, report.seconds
    )?;
    writeln!(o, "trained:        {}", report.trained)?;
    writeln!(o, "random weights: {}", report.random)?;
    writeln!(o, "run folder: {}", out.display())?;
    Ok(())
}

fn eval(a: EvalArgs) -> Result<()> {
    let (controller, targets) = a.held_out.load()?;
    let acc = blackbox::evaluate(&controller, controller.net.params(), &targets)?;
    let mut o = std::io::stdout().lock();
    if a.compare.is_empty() {
        writeln!(o, "{acc}")?;
        return Ok(());
    }
    writeln!(o, "{}: {acc}", a.held_out.model.display())?;
    for other in &a.compare {
        let c = super::ik::load(other)?;
        if c.mask() != controller.mask() {
            anyhow::bail!(
                "{} drives other joints than {}: compare models of the same DoF",
                other.display(),
                a.held_out.model.display()
            );
        }
        let acc = blackbox::evaluate(&c, c.net.params(), &targets)?;
        writeln!(o, "{}: {acc}", other.display())?;
    }
    Ok(())
}
