//! The run records of the off-policy learners: one typed row per `eval_freq` environment
//! steps (`metrics.csv`) and per finished training episode (`episodes.csv`), and the plots
//! drawn from them.

use praxis_report::{RunDir, Series, line_plot};
use serde::{Deserialize, Serialize};

use super::OffPolicyError;

/// One row of `metrics.csv`: one per round of `eval_freq` environment steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoundMetrics {
    /// The round's index (from 0).
    pub round: usize,
    /// Environment steps after it (training only; evaluation steps are not counted).
    pub timesteps: u64,
    /// The run's wall time after it (s), across resumes, evaluation included.
    pub seconds: f64,
    /// The run's training time after it (s), across resumes: collection and updates,
    /// without evaluation (what a comparison of learners times).
    pub train_seconds: f64,
    /// Training environment steps per second in this round (collection and updates).
    pub steps_per_second: f64,
    /// Gradient steps after it.
    pub gradient_steps: u64,
    /// Training episodes that ended in the round.
    pub episodes: usize,
    /// Their mean return (NaN when none ended).
    pub mean_return: f64,
    /// Their success rate (`info["is_success"]` of the last step).
    pub success_rate: f64,
    /// Mean critic loss of the round's gradient steps (NaN before learning starts).
    pub critic_loss: f64,
    /// Mean actor loss of the round's actor updates.
    pub actor_loss: f64,
    /// The entropy coefficient α at the round's end (NaN for TD3).
    pub ent_coef: f64,
    /// Success rate of the deterministic policy over `eval_episodes` (NaN without).
    pub eval_success_rate: f64,
    /// Mean return of those episodes.
    pub eval_mean_return: f64,
    /// System 2's env steps after it (its searches' reruns; 0 without `system2`).
    #[serde(default)]
    pub system2_timesteps: u64,
    /// System 2's searches after it.
    #[serde(default)]
    pub system2_searches: u64,
    /// Those that found a solved rerun (its demonstrations).
    #[serde(default)]
    pub system2_solved: u64,
    /// Every simulated env step after it: the agent's and System 2's (what a comparison of
    /// guided and unguided runs counts).
    #[serde(default)]
    pub all_timesteps: u64,
}

impl RoundMetrics {
    /// Every simulated env step after this round, System 2's included; a row written
    /// before System 2 existed carries only `timesteps` (its `all_timesteps` reads 0).
    pub fn env_steps(&self) -> u64 {
        self.all_timesteps.max(self.timesteps)
    }
}

/// One row of `episodes.csv`: a training episode that ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OffPolicyEpisode {
    /// The round it ended in.
    pub round: usize,
    /// Environment steps of the run when it ended.
    pub timesteps: u64,
    /// The environment.
    pub env: usize,
    /// Its return.
    #[serde(rename = "return")]
    pub episode_return: f64,
    /// Its length.
    pub length: usize,
    /// `info["is_success"]` of its last step.
    pub success: bool,
}

/// Draw `success.png` (against environment steps), `success_time.png` (against training
/// seconds), `return.png` and `losses.png` from the rows.
pub fn plot_metrics(
    run: &RunDir,
    rows: &[RoundMetrics],
    title: &str,
) -> Result<(), OffPolicyError> {
    let series = |label: &str, y: fn(&RoundMetrics) -> f64| Series {
        label: label.into(),
        points: rows
            .iter()
            .filter(|r| y(r).is_finite())
            .map(|r| (r.env_steps() as f64, y(r)))
            .collect(),
    };
    let plots: [(&str, &str, Vec<Series>); 3] = [
        (
            "success.png",
            "success rate (info[\"is_success\"])",
            vec![
                series("training episodes", |r| r.success_rate),
                series("evaluation (deterministic)", |r| r.eval_success_rate),
            ],
        ),
        (
            "return.png",
            "mean episode return",
            vec![
                series("training episodes", |r| r.mean_return),
                series("evaluation (deterministic)", |r| r.eval_mean_return),
            ],
        ),
        (
            "losses.png",
            "loss",
            vec![
                series("critic loss", |r| r.critic_loss),
                series("actor loss", |r| r.actor_loss),
                series("entropy coefficient", |r| r.ent_coef),
            ],
        ),
    ];
    for (file, y, s) in plots {
        line_plot(
            &run.file(file),
            title,
            "env steps (System 2's included)",
            y,
            &s,
            false,
        )?;
    }
    let by_time = |label: &str, y: fn(&RoundMetrics) -> f64| Series {
        label: label.into(),
        points: rows
            .iter()
            .filter(|r| y(r).is_finite())
            .map(|r| (r.train_seconds, y(r)))
            .collect(),
    };
    line_plot(
        &run.file("success_time.png"),
        title,
        "training seconds (collection and updates, without evaluation)",
        "success rate (info[\"is_success\"])",
        &[
            by_time("training episodes", |r| r.success_rate),
            by_time("evaluation (deterministic)", |r| r.eval_success_rate),
        ],
        false,
    )?;
    Ok(())
}
