//! `praxis benchmark`: the thesis's comparison — every learner per DoF set on the same
//! held-out targets (accuracy, resource efficiency, morphology) — in one run folder.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use praxis_learn::benchmark::{self, BenchmarkConfig, BudgetKind, Budgets, Learner};

/// Arguments of `praxis benchmark`.
#[derive(Debug, Args)]
pub struct BenchmarkArgs {
    /// Budgets: `quick` (the default grid at small budgets; the README gives its time) or
    /// `paper`.
    #[arg(long, value_enum)]
    pub budget: Option<BudgetKind>,
    /// DoF sets, `;`-separated, each a comma-separated list of joints [default:
    /// SHOULDER;SHOULDER,ELBOW;SHOULDER,ELBOW,WRIST;all seven arm joints].
    #[arg(long, value_name = "SETS")]
    pub dof_sets: Option<String>,
    /// Learners [default: all].
    #[arg(long, value_enum, value_delimiter = ',', num_args = 1..)]
    pub learners: Option<Vec<Learner>>,
    /// Held-out reachable targets per DoF set [default: 300].
    #[arg(long)]
    pub eval_targets: Option<usize>,
    /// Seed of the held-out targets (as `ik eval --seed`) [default: 1].
    #[arg(long)]
    pub target_seed: Option<u64>,
    /// A learner handles a DoF set within this mean error (m) [default: 0.02].
    #[arg(long)]
    pub morphology_threshold: Option<f64>,
    /// Seed of every learner [default: 0].
    #[arg(long)]
    pub seed: Option<u64>,
    /// A budget setting, `KEY=VALUE` (keys as under `[budgets]` in config.txt; repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Run folder (default runs/benchmark-TIMESTAMP).
    #[arg(long, required_if_eq("resume", "true"))]
    pub out: Option<PathBuf>,
    /// Continue the benchmark in `--out` with its own config.txt: finished cells are kept,
    /// only the missing ones run.
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
    /// Replace a run already in the run folder.
    #[arg(long)]
    pub overwrite: bool,
}

impl BenchmarkArgs {
    /// `base` with the settings given laid over it: `--budget` replaces the budgets by
    /// that kind's (then `--set` changes single ones), each other flag its setting.
    fn apply(&self, base: BenchmarkConfig) -> Result<BenchmarkConfig> {
        let mut c = base;
        if let Some(kind) = self.budget {
            c.budget = kind;
            c.budgets = Budgets::of(kind);
        }
        c.budgets = praxis_report::config_codec::overlay_pairs(&c.budgets, &self.set, "--set")?;
        if let Some(s) = &self.dof_sets {
            c.dof_sets = s
                .split(';')
                .map(|set| {
                    set.split(',')
                        .map(|j| j.trim().to_string())
                        .filter(|j| !j.is_empty())
                        .collect::<Vec<_>>()
                })
                .collect();
        }
        c.learners = self.learners.clone().unwrap_or(c.learners);
        c.eval_targets = self.eval_targets.unwrap_or(c.eval_targets);
        c.target_seed = self.target_seed.unwrap_or(c.target_seed);
        c.morphology_threshold = self.morphology_threshold.unwrap_or(c.morphology_threshold);
        c.seed = self.seed.unwrap_or(c.seed);
        Ok(c)
    }
}

/// The benchmark's settings checked against the robot, every error naming its flag.
fn checked(config: BenchmarkConfig, model: &praxis_robot::RobotModel) -> Result<BenchmarkConfig> {
    config.check_with(model).map_err(|e| {
        anyhow::anyhow!("{e}").context(match &e {
            praxis_learn::ik::IkLearnError::Config { field, .. } => {
                format!("--{}", field.replace(['_', '.'], "-"))
            }
            _ => "the benchmark's settings".into(),
        })
    })?;
    Ok(config)
}

/// Run `praxis benchmark`.
pub fn run(a: BenchmarkArgs) -> Result<()> {
    run_from(a, BenchmarkConfig::default(), "benchmark")
}

/// Run the benchmark with the flags laid over `base` (a resume lays them over the run's
/// own config); the run folder defaults to `runs/NAME-TIMESTAMP`.
pub fn run_from(a: BenchmarkArgs, base: BenchmarkConfig, name: &str) -> Result<()> {
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("runs/{name}-{}", praxis_report::timestamp())));
    let mode = super::run_mode(&out, a.resume, a.overwrite)?;
    let model = praxis_robot::bundled::panda();
    let config = if a.resume {
        super::resume_config(&out, &[], &[("budgets.", "--set ")], |stored| {
            a.apply(stored)
        })?
    } else {
        a.apply(base)?
    };
    // Every setting is checked before the folder is made.
    let config = checked(config, &model)?;
    // A signal ends the run at once: every finished cell is in results.csv already.
    super::watch_run(
        &out,
        Some(format!("praxis benchmark --resume --out {}", out.display())),
    );
    let bar = super::progress_bar(config.cells().len() as u64, "cells").with_heartbeat();
    let control = praxis_learn::TrainControl::new(mode, None);
    let rows = benchmark::run(&config, &model, &out, control, &mut |done, total, cell| {
        // The message first: a plain line printed on the position names the cell starting.
        bar.set_message(cell.to_string());
        bar.set_position(done as u64);
        // Off a terminal, a line per cell (cells take minutes): a resumed run starts from
        // the cells it keeps.
        if done < total {
            bar.print_now();
        }
    })?;
    bar.finish_and_clear();
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "{} cells; report: {}",
        rows.len(),
        out.join("report.md").display()
    )?;
    Ok(())
}
