//! Runs side by side (`praxis rl compare`): the evaluation success of several off-policy
//! runs against **all** their simulated env steps (System 2's reruns included) and against
//! their training seconds, as two figures and one table.

use std::path::Path;

use praxis_report::{Series, line_plot};
use serde::{Deserialize, Serialize};

use super::{OffPolicyConfig, OffPolicyError, RoundMetrics};

/// One run of a comparison: its folder's config and `metrics.csv` rows.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparedRun {
    /// The name it goes by in the figures and the table.
    pub label: String,
    /// Its resolved config (`config.txt`).
    pub config: OffPolicyConfig,
    /// Its rounds (`metrics.csv`; a torn last line of a killed run is dropped).
    pub rows: Vec<RoundMetrics>,
}

impl ComparedRun {
    /// Read the run in `dir`, labelled `label` or, without one, by its learner, env, seed
    /// and whether System 2 guided it. A folder without an off-policy run is an error
    /// naming the file that is missing or does not parse.
    pub fn read(dir: &Path, label: Option<&str>) -> Result<ComparedRun, OffPolicyError> {
        let config = OffPolicyConfig::read(&dir.join("config.txt"))?;
        let rows: Vec<RoundMetrics> =
            praxis_report::read_records_torn_tail(&dir.join("metrics.csv"))?;
        if rows.is_empty() {
            return Err(OffPolicyError::BadPolicy {
                path: dir.join("metrics.csv"),
                why: "the run has no finished round yet".into(),
            });
        }
        let label = label.map(str::to_owned).unwrap_or_else(|| {
            format!(
                "{}{}{} (seed {})",
                config.algo.as_str().to_uppercase(),
                if config.her { " + HER" } else { "" },
                if config.system2 { " + System 2" } else { "" },
                config.seed
            )
        });
        Ok(ComparedRun {
            label,
            config,
            rows,
        })
    }
}

/// One row of `compare.csv`: a round of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComparedRound {
    /// The run's label.
    pub run: String,
    /// The round.
    pub round: usize,
    /// Every simulated env step so far (the agent's and System 2's).
    pub all_timesteps: u64,
    /// The agent's own env steps.
    pub timesteps: u64,
    /// System 2's env steps.
    pub system2_timesteps: u64,
    /// Training seconds (collection, updates and System 2; evaluation excluded).
    pub train_seconds: f64,
    /// Deterministic evaluation's success rate.
    pub eval_success_rate: f64,
    /// Training episodes' success rate in the round.
    pub success_rate: f64,
}

/// The first `all_timesteps` (and training seconds) at which each run's evaluation
/// success reached `level`, `None` where it never did.
pub fn first_at(run: &ComparedRun, level: f64) -> Option<(u64, f64)> {
    run.rows
        .iter()
        .find(|r| r.eval_success_rate >= level)
        .map(|r| (r.env_steps(), r.train_seconds))
}

/// Write `compare_success.png` (evaluation success against all env steps),
/// `compare_success_time.png` (against training seconds) and `compare.csv` into `out`
/// (made if missing; each file written atomically), under `title`.
pub fn write_comparison(
    out: &Path,
    title: &str,
    runs: &[ComparedRun],
) -> Result<(), OffPolicyError> {
    std::fs::create_dir_all(out)?;
    let series = |x: fn(&RoundMetrics) -> f64| -> Vec<Series> {
        runs.iter()
            .map(|run| Series {
                label: run.label.clone(),
                points: run
                    .rows
                    .iter()
                    .filter(|r| r.eval_success_rate.is_finite())
                    .map(|r| (x(r), r.eval_success_rate))
                    .collect(),
            })
            .collect()
    };
    let y = "evaluation success rate (deterministic)";
    line_plot(
        &out.join("compare_success.png"),
        title,
        "env steps, System 2's reruns included",
        y,
        &series(|r| r.env_steps() as f64),
        false,
    )?;
    line_plot(
        &out.join("compare_success_time.png"),
        title,
        "training seconds (collection, updates, System 2; without evaluation)",
        y,
        &series(|r| r.train_seconds),
        false,
    )?;
    let table: Vec<ComparedRound> = runs
        .iter()
        .flat_map(|run| {
            run.rows.iter().map(|r| ComparedRound {
                run: run.label.clone(),
                round: r.round,
                all_timesteps: r.env_steps(),
                timesteps: r.timesteps,
                system2_timesteps: r.system2_timesteps,
                train_seconds: r.train_seconds,
                eval_success_rate: r.eval_success_rate,
                success_rate: r.success_rate,
            })
        })
        .collect();
    praxis_report::write_records(&out.join("compare.csv"), &table)?;
    Ok(())
}
