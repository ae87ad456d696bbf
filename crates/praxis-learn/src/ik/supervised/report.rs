//! What a finished supervised run leaves beside its model: `metrics.csv`, the loss and
//! error figures, and the held-out accuracy (`accuracy.txt`).

use praxis_data::Dataset;
use praxis_report::{RunDir, Series, line_plot};

use super::{EpochMetrics, LossKind, SupervisedConfig, SupervisedReport, evaluate_timed};
use crate::ik::{IkController, IkLearnError, sample_targets};

/// The training's figures and counts, before the held-out evaluation.
pub(super) struct Trained {
    pub(super) rows: Vec<EpochMetrics>,
    pub(super) epochs: usize,
    pub(super) train_loss: f64,
    pub(super) test_loss: f64,
    pub(super) seconds: f64,
    pub(super) train_samples: usize,
    pub(super) test_samples: usize,
    pub(super) ended_by: super::EndedBy,
}

/// Write `metrics.csv`, `loss.png` (as Fig 3.9/3.10), `error.png` and `accuracy.txt` (the
/// trained controller on held-out reachable targets) into `run`.
pub(super) fn write(
    run: &RunDir,
    config: &SupervisedConfig,
    data: &Dataset,
    controller: &IkController,
    t: Trained,
) -> Result<SupervisedReport, IkLearnError> {
    let rows = t.rows;
    run.write_records("metrics.csv", &rows)?;
    let curve = |label: &str, y: fn(&EpochMetrics) -> f64| Series {
        label: label.into(),
        points: rows.iter().map(|r| (r.epoch as f64 + 1.0, y(r))).collect(),
    };
    let title = format!(
        "supervised IK, {} loss, DoF {} ({} samples)",
        config.loss.as_str(),
        data.meta.dof_names.join(","),
        data.len()
    );
    let loss_label = match config.loss {
        LossKind::Joint => "MSE of normalised joints",
        LossKind::TaskSpace => "squared position error (m²) + rest term",
    };
    line_plot(
        &run.file("loss.png"),
        &title,
        "epoch",
        loss_label,
        &[
            curve("train", |r| r.train_loss),
            curve("test", |r| r.test_loss),
        ],
        true,
    )?;
    line_plot(
        &run.file("error.png"),
        &title,
        "epoch",
        "mean position error on test samples (mm)",
        &[curve("test", |r| r.test_mean_error_mm)],
        true,
    )?;
    let targets = sample_targets(
        controller,
        config.eval_targets.max(1),
        config.seed.wrapping_add(crate::salts::HELD_OUT_TARGETS),
    )?;
    let (accuracy, us_per_query) = evaluate_timed(controller, &targets)?;
    let report = SupervisedReport {
        num_params: controller.net.num_params(),
        train_samples: t.train_samples,
        test_samples: t.test_samples,
        epochs: t.epochs,
        train_loss: t.train_loss,
        test_loss: t.test_loss,
        seconds: t.seconds,
        accuracy,
        us_per_query,
        curve: rows,
        ended_by: t.ended_by,
    };
    let text = format!(
        "num_params = {}\ntrain_samples = {}\ntest_samples = {}\nepochs = {}\ntrain_loss = {}\ntest_loss = {}\nseconds = {:.3}\nus_per_query = {:.3}\nended_by = {}\nheld-out reachable targets: {}\n",
        report.num_params,
        report.train_samples,
        report.test_samples,
        report.epochs,
        report.train_loss,
        report.test_loss,
        report.seconds,
        report.us_per_query,
        report.ended_by.as_str(),
        report.accuracy
    );
    praxis_report::write_atomic(&run.file("accuracy.txt"), text.as_bytes())?;
    Ok(report)
}
