//! The run records of PPO: one typed row per update (`metrics.csv`) and per finished
//! training episode (`episodes.csv`), and the plots drawn from them.

use praxis_report::{RunDir, Series, line_plot};
use serde::{Deserialize, Serialize};

use super::PpoError;

/// One row of `metrics.csv`: one per update.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UpdateMetrics {
    /// The update's index (from 0).
    pub update: usize,
    /// Environment steps after it.
    pub timesteps: u64,
    /// The run's wall time after it (s), across resumes.
    pub seconds: f64,
    /// Environment steps per second of this update (rollout and optimisation).
    pub steps_per_second: f64,
    /// Training episodes that ended in its rollout.
    pub episodes: usize,
    /// Their mean return (NaN when none ended).
    pub mean_return: f64,
    /// Their mean length.
    pub mean_length: f64,
    /// The fraction whose last step reported `info["is_success"]`.
    pub success_rate: f64,
    /// Their mean `info["distance"]` at the end (NaN where the task has none).
    pub mean_final_distance: f64,
    /// Mean clipped-surrogate loss over the minibatches.
    pub policy_loss: f64,
    /// Mean value loss (V − R)² over the minibatches.
    pub value_loss: f64,
    /// The Gaussian's entropy after the update.
    pub entropy: f64,
    /// Mean approximate KL, E[(r − 1) − ln r].
    pub approx_kl: f64,
    /// Mean fraction of samples whose ratio was clipped.
    pub clip_fraction: f64,
    /// 1 − Var(R − V) / Var(R) over the rollout.
    pub explained_variance: f64,
    /// Mean standard deviation of the policy after the update.
    pub std: f64,
    /// Epochs run (fewer than `n_epochs` after a KL early stop).
    pub epochs_run: usize,
}

/// One row of `episodes.csv`: a training episode that ended, in the order the vector env
/// finished them (as Stable-Baselines3's Monitor files).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// The update whose rollout it ended in.
    pub update: usize,
    /// Environment steps of the run when it ended.
    pub timesteps: u64,
    /// The run's wall time then (s; interpolated within the rollout).
    pub seconds: f64,
    /// The environment.
    pub env: usize,
    /// Its return.
    #[serde(rename = "return")]
    pub episode_return: f64,
    /// Its length.
    pub length: usize,
    /// `info["is_success"]` of its last step.
    pub success: bool,
    /// `info["distance"]` of its last step (NaN where the task has none).
    pub final_distance: f64,
}

/// Draw `return.png`, `success.png`, `losses.png` and `diagnostics.png` from the rows.
pub fn plot_metrics(run: &RunDir, rows: &[UpdateMetrics], env: &str) -> Result<(), PpoError> {
    let series = |label: &str, y: fn(&UpdateMetrics) -> f64| Series {
        label: label.into(),
        points: rows
            .iter()
            .filter(|r| y(r).is_finite())
            .map(|r| (r.timesteps as f64, y(r)))
            .collect(),
    };
    let plots: [(&str, &str, Vec<Series>); 4] = [
        (
            "return.png",
            "mean episode return",
            vec![series("mean return", |r| r.mean_return)],
        ),
        (
            "success.png",
            "success rate (info[\"is_success\"])",
            vec![series("success rate", |r| r.success_rate)],
        ),
        (
            "losses.png",
            "loss",
            vec![
                series("policy loss", |r| r.policy_loss),
                series("value loss", |r| r.value_loss),
            ],
        ),
        (
            "diagnostics.png",
            "value",
            vec![
                series("approx KL", |r| r.approx_kl),
                series("clip fraction", |r| r.clip_fraction),
                series("explained variance", |r| r.explained_variance),
                series("mean std", |r| r.std),
            ],
        ),
    ];
    for (file, y, s) in plots {
        line_plot(
            &run.file(file),
            &format!("PPO on {env}"),
            "timesteps",
            y,
            &s,
            false,
        )?;
    }
    Ok(())
}
