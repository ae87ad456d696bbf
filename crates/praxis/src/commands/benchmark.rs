//! `praxis benchmark`: the thesis's comparison — every learner per DoF set on the same
//! held-out targets (accuracy, resource efficiency, morphology) — in one run folder.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use praxis_learn::benchmark::{self, BenchmarkConfig, BudgetKind, Budgets, Learner};

/// Arguments of `praxis benchmark`.
#[derive(Debug, Args)]
pub struct BenchmarkArgs {
    /// Budgets: `quick` (the default grid in about 15 min on 2 cores) or `paper`.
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
    fn given(&self) -> Vec<&'static str> {
        [
            ("--budget", self.budget.is_some()),
            ("--dof-sets", self.dof_sets.is_some()),
            ("--learners", self.learners.is_some()),
            ("--eval-targets", self.eval_targets.is_some()),
            ("--target-seed", self.target_seed.is_some()),
            (
                "--morphology-threshold",
                self.morphology_threshold.is_some(),
            ),
            ("--seed", self.seed.is_some()),
            ("--set", !self.set.is_empty()),
        ]
        .into_iter()
        .filter_map(|(n, g)| g.then_some(n))
        .collect()
    }

    fn config(&self) -> Result<BenchmarkConfig> {
        let d = BenchmarkConfig::default();
        let budget = self.budget.unwrap_or(d.budget);
        let mut text = String::new();
        for s in &self.set {
            let (k, v) = s
                .split_once('=')
                .with_context(|| format!("--set {s}: expected KEY=VALUE"))?;
            text.push_str(&format!("{} = {}\n", k.trim(), v.trim()));
        }
        let budgets: Budgets =
            praxis_report::config_codec::overlay(&Budgets::of(budget), &text, "--set")?;
        let dof_sets = match &self.dof_sets {
            None => d.dof_sets,
            Some(s) => s
                .split(';')
                .map(|set| {
                    set.split(',')
                        .map(|j| j.trim().to_string())
                        .filter(|j| !j.is_empty())
                        .collect::<Vec<_>>()
                })
                .collect(),
        };
        let config = BenchmarkConfig {
            dof_sets,
            learners: self.learners.clone().unwrap_or(d.learners),
            budget,
            budgets,
            eval_targets: self.eval_targets.unwrap_or(d.eval_targets),
            target_seed: self.target_seed.unwrap_or(d.target_seed),
            morphology_threshold: self.morphology_threshold.unwrap_or(d.morphology_threshold),
            seed: self.seed.unwrap_or(d.seed),
        };
        config.check().map_err(|e| {
            anyhow::anyhow!("{e}").context(match &e {
                praxis_learn::ik::IkLearnError::Config { field, .. } => {
                    format!("--{}", field.replace(['_', '.'], "-"))
                }
                _ => "the benchmark's settings".into(),
            })
        })?;
        Ok(config)
    }
}

/// Run `praxis benchmark`.
pub fn run(a: BenchmarkArgs) -> Result<()> {
    let (config, out) = if a.resume {
        let out = a.out.clone().context("--resume needs --out DIR")?;
        let given = a.given();
        super::refuse_on_resume(&given)?;
        let config: BenchmarkConfig =
            praxis_report::config_codec::read_file(&out.join("config.txt"))?;
        (config, out)
    } else {
        let config = a.config()?;
        let out = a.out.clone().unwrap_or_else(|| {
            PathBuf::from(format!("runs/benchmark-{}", praxis_report::timestamp()))
        });
        super::prepare_run_dir(&out, a.overwrite)?;
        (config, out)
    };
    // A signal ends the run at once: every finished cell is in results.csv already.
    super::watch_run(
        &out,
        Some(format!("praxis benchmark --resume --out {}", out.display())),
    );
    let model = praxis_robot::bundled::panda();
    let bar = super::progress_bar(config.cells().len() as u64, "cells").with_heartbeat();
    let rows = benchmark::run(&config, &model, &out, a.resume, &mut |done, _, cell| {
        // The message first: a plain line printed on the position names the cell starting.
        bar.set_message(cell.to_string());
        bar.set_position(done as u64);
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
