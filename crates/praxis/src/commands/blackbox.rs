//! `praxis blackbox …`: black-box optimisation of the IK network (thesis Algorithm 3.2).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use praxis_learn::blackbox::{self, BlackboxConfig};

use super::overrides::Overrides;

/// Black-box subcommands.
#[derive(Debug, Subcommand)]
pub enum BlackboxCommand {
    /// Train the IK network's weights with a gradient-free optimiser.
    Train(TrainArgs),
    /// Evaluate a trained controller on held-out reachable targets.
    Eval(EvalArgs),
}

/// The episode limit of a run governed by `--budget-seconds` alone (a count no budget
/// reaches; TOML-representable for `config.txt`).
const EPISODES_UNTIL_BUDGET: usize = u32::MAX as usize;

/// Arguments of `blackbox train`: `BlackboxConfig`'s fields and the run folder.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// The hyperparameters.
    #[command(flatten)]
    pub hp: Overrides<BlackboxConfig>,
    /// Run folder (default runs/blackbox-OPTIMIZER-DOF-seedS-TIMESTAMP).
    #[arg(long, required_if_eq("resume", "true"))]
    pub out: Option<PathBuf>,
    /// Continue the run in `--out` from its checkpoint (written every 200 episodes and on
    /// Ctrl-C) with its own config.txt; the result is the uninterrupted run's (unless a
    /// wall-clock budget ends it).
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
    /// Replace a run already in the run folder (by default a folder holding one is refused).
    #[arg(long)]
    pub overwrite: bool,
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
    if a.resume {
        return resume(a);
    }
    let mut config = a.hp.config()?;
    // A wall-clock budget given alone governs the run: the default episode count does not
    // cut it short. With both, the first reached ends it.
    let given = a.hp.given();
    let budget_only =
        given.iter().any(|f| f == "--budget-seconds") && !given.iter().any(|f| f == "--episodes");
    if budget_only {
        config.episodes = EPISODES_UNTIL_BUDGET;
    }
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/blackbox-{}-{}-seed{}-{}",
            config.optimizer.as_str(),
            config.dof.join("_"),
            config.seed,
            praxis_report::timestamp()
        ))
    });
    let mode = super::run_mode(&out, false, a.overwrite)?;
    run_training(&config, &out, mode)
}

/// `blackbox train --resume --out DIR`: the run's own config.txt, no flag that would
/// change it.
fn resume(a: TrainArgs) -> Result<()> {
    let out = a.out.clone().context("--resume needs --out DIR")?;
    let mode = super::run_mode(&out, true, a.overwrite)?;
    let config: BlackboxConfig =
        super::resume_config(&out, &[], &[], |stored| Ok(a.hp.apply(stored)?))?;
    run_training(&config, &out, mode)
}

/// Train (or continue) the run in `out`, stopping cleanly on Ctrl-C, and print its report.
fn run_training(config: &BlackboxConfig, out: &Path, mode: praxis_learn::RunMode) -> Result<()> {
    let budget_only = config.episodes == EPISODES_UNTIL_BUDGET;
    // The bar starts with the first generation: a config or robot the run refuses is
    // reported alone, without a progress line before it.
    let mut bar = None;
    super::watch_run(out, None);
    super::INTERRUPTIBLE.store(true, std::sync::atomic::Ordering::SeqCst);
    let control = praxis_learn::TrainControl::new(mode, Some(&super::STOP));
    let result = blackbox::train_with(
        config,
        super::robot_loader(),
        out,
        control,
        |generation, _, loss| {
            let bar = bar.get_or_insert_with(|| {
                let b = if budget_only {
                    super::spinner()
                } else {
                    super::progress_bar(config.episodes as u64, "episodes")
                };
                // A resumed bar starts where the run stands.
                b.set_position(generation as u64);
                b
            });
            bar.set_message(format!("loss {loss:.4} m"));
            bar.inc(1);
        },
    );
    super::INTERRUPTIBLE.store(false, std::sync::atomic::Ordering::SeqCst);
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if let Err(praxis_learn::ik::IkLearnError::Interrupted { out }) = &result {
        eprintln!(
            "interrupted: checkpoint saved; continue with `praxis blackbox train --resume --out {}`",
            out.display()
        );
    }
    let report = result?;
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
    let stopped_by = match config.budget_seconds {
        Some(b) if report.generations < config.episodes => format!("the wall-clock budget ({b} s)"),
        _ => format!("the episode count ({})", config.episodes),
    };
    writeln!(o, "stopped by {stopped_by}")?;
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
