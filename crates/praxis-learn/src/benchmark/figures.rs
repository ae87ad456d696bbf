//! The benchmark's figures: accuracy and energy per DoF count, the accuracy–CPU Pareto
//! view, and the joint-loss learners' loss curves (Figs 3.9 and 3.10).

use praxis_report::{RunDir, ScatterSeries, Series, line_plot, scatter_plot};

use super::{BenchmarkConfig, CellRow, Learner};
use crate::ik::IkLearnError;
use crate::ik::supervised::EpochMetrics;

/// Draw every figure of the benchmark from its rows (and its cells' metrics) into the run
/// folder.
pub(super) fn write(
    config: &BenchmarkConfig,
    run: &RunDir,
    rows: &[CellRow],
) -> Result<(), IkLearnError> {
    let series = |y: fn(&CellRow) -> f64| -> Vec<Series> {
        per_learner(config, rows, |r| (r.dof_count as f64, y(r)))
            .into_iter()
            .map(|(label, points)| Series { label, points })
            .collect()
    };
    line_plot(
        &run.file("accuracy_vs_dof.svg"),
        "accuracy per learner and DoF count (held-out targets)",
        "enabled DoFs",
        "mean distance (mm)",
        &series(|r| r.mean_mm.max(1e-3)),
        true,
    )?;
    // The Pareto view: a point per cell, tagged with its DoF count; CPU time spans decades.
    let pareto: Vec<ScatterSeries> = per_learner(config, rows, |r| {
        (
            r.train_cpu_s.max(1e-2),
            r.mean_mm.max(1e-3),
            r.dof_count.to_string(),
        )
    })
    .into_iter()
    .map(|(label, points)| ScatterSeries { label, points })
    .collect();
    scatter_plot(
        &run.file("accuracy_vs_cpu.svg"),
        "accuracy against training CPU time (each point a DoF set, tagged with its DoF count)",
        "training CPU s",
        "mean distance (mm)",
        &pareto,
    )?;
    line_plot(
        &run.file("energy_per_reach.svg"),
        "energy of the move to the reached pose (Eq 3.9)",
        "enabled DoFs",
        "energy (J)",
        &series(|r| r.energy_j.max(1e-3)),
        true,
    )?;
    loss_figures(config, run)
}

/// Fig 3.9 and 3.10: the joint-loss learners' train and test loss per epoch, a pair of
/// curves per DoF set, read from their cells' `metrics.csv` (written when those learners
/// are in the grid).
fn loss_figures(config: &BenchmarkConfig, run: &RunDir) -> Result<(), IkLearnError> {
    for (learner, file, title) in [
        (
            Learner::SupervisedJoint,
            "fig3_9_joint_losses.svg",
            "joint loss on the plain dataset D (Fig 3.9)",
        ),
        (
            Learner::SupervisedEfficient,
            "fig3_10_efficient_losses.svg",
            "joint loss on D_efficient (Fig 3.10)",
        ),
    ] {
        let mut series = Vec::new();
        for (d, set) in config.dof_sets.iter().enumerate() {
            let tag = format!("dof{}-{}", d + 1, learner.as_str());
            let metrics = run.path().join(format!("cells/{tag}/run/metrics.csv"));
            if !metrics.is_file() {
                continue;
            }
            let curve: Vec<EpochMetrics> = praxis_report::read_records(&metrics)?;
            let loss = |split: &str, y: fn(&EpochMetrics) -> f64| Series {
                label: format!("{} DoF {split}", set.len()),
                points: curve
                    .iter()
                    .map(|r| ((r.epoch + 1) as f64, y(r).max(1e-9)))
                    .collect(),
            };
            series.push(loss("train", |r| r.train_loss));
            series.push(loss("test", |r| r.test_loss));
        }
        if !series.is_empty() {
            line_plot(
                &run.file(file),
                title,
                "epoch",
                "MSE of normalised joints",
                &series,
                true,
            )?;
        }
    }
    Ok(())
}

/// Each learner's cells as one labelled series of `point(cell)`, in the config's learner
/// order; learners without a cell are left out.
fn per_learner<T>(
    config: &BenchmarkConfig,
    rows: &[CellRow],
    point: impl Fn(&CellRow) -> T,
) -> Vec<(String, Vec<T>)> {
    config
        .learners
        .iter()
        .map(|l| {
            let points: Vec<T> = rows
                .iter()
                .filter(|r| r.learner == l.as_str())
                .map(&point)
                .collect();
            (l.as_str().to_string(), points)
        })
        .filter(|(_, points)| !points.is_empty())
        .collect()
}
