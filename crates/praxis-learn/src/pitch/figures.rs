//! The experiment's figures and per-test records: the hit maps (Fig 13), Fig 11 (ANN vs
//! DBN learning curves), Fig 12 (PSO fitness), the training records, and [`redraw`], which
//! draws them again from a run's CSVs.

use std::path::Path;

use praxis_report::{
    BoxGroup, ErrorSeries, HitMap, HitMark, RunDir, Series, box_plot, error_bar_plot, hit_map,
    line_plot, read_records,
};

use super::records::{CurvePoint, PitchRow, PsoIteration, TrainingSample};
use super::{PitchConfig, PitchError, TestResult, Training};

/// The tests a run writes: file name and hit-map title.
pub(super) const TESTS: [(&str, &str); 3] = [
    ("final_test", "Final test (Fig 13)"),
    ("grid_test", "5 x 5 grid"),
    ("random_test", "Random points"),
];

/// Write a test's pitches (`NAME.csv`) and its hit map (`NAME.png`).
pub fn write_test(run: &RunDir, name: &str, title: &str, r: &TestResult) -> Result<(), PitchError> {
    let rows: Vec<PitchRow> = r
        .pitches
        .iter()
        .map(|p| PitchRow::from(&p.record))
        .collect();
    run.write_records(&format!("{name}.csv"), &rows)?;
    let marks = r
        .pitches
        .iter()
        .map(|p| HitMark {
            target: p.target,
            landed: p.landed,
            hit: p.hit,
        })
        .collect();
    draw_hit_map(run, name, title, marks)
}

/// `NAME.png`: the hit map of a test's pitches.
pub(super) fn draw_hit_map(
    run: &RunDir,
    name: &str,
    title: &str,
    marks: Vec<HitMark>,
) -> Result<(), PitchError> {
    let hits = marks.iter().filter(|m| m.hit).count();
    let map = HitMap {
        title: format!("{title}: {hits}/{} hits", marks.len()),
        grid: 3,
        marks,
    };
    hit_map(&run.file(&format!("{name}.png")), &map)?;
    Ok(())
}

/// Fig 12 from the rows of `pso_fitness.csv`: per training target, its last System 2
/// episode (the one that solved it, if any), in board order.
fn draw_fig12(run: &RunDir, rows: &[PsoIteration]) -> Result<(), PitchError> {
    /// One board's latest episode.
    struct Latest {
        board: u8,
        episode: usize,
        solved: bool,
        points: Vec<(f64, f64)>,
    }
    let mut last: Vec<Latest> = Vec::new();
    for r in rows {
        let fresh = Latest {
            board: r.board,
            episode: r.episode,
            solved: false,
            points: Vec::new(),
        };
        let k = match last.iter().position(|l| l.board == fresh.board) {
            Some(k) => {
                if last[k].episode != fresh.episode {
                    // A later episode for the same target replaces the earlier one.
                    last[k] = fresh;
                }
                k
            }
            None => {
                last.push(fresh);
                last.len() - 1
            }
        };
        last[k].solved = r.solved;
        last[k].points.push((r.iteration as f64, r.best_fitness));
    }
    last.sort_by_key(|l| l.board);
    let series: Vec<Series> = last
        .into_iter()
        .map(|l| Series {
            label: format!(
                "target {}{}",
                l.board,
                if l.solved { "" } else { " (unsolved)" }
            ),
            points: l.points,
        })
        .collect();
    line_plot(
        &run.file("fig12_pso_fitness.png"),
        "Fig 12: System 2 (PSO) best fitness, last episode per target",
        "iteration",
        "fitness (Eq 9)",
        &series,
        false,
    )?;
    Ok(())
}

/// Fig 11 (a)–(c) from the rows of `learning_curves.csv`.
fn draw_fig11(run: &RunDir, rows: &[CurvePoint]) -> Result<(), PitchError> {
    let bar_every = (rows.len() / 15).max(1);
    // (epoch, mean, sd) of the ANN (k = 0) or the DBN (k = 1).
    let col = |k: usize| -> Vec<(f64, f64, f64)> {
        rows.iter()
            .map(|r| match k {
                0 => (r.epoch as f64, r.ann_rmse_mean, r.ann_rmse_sd),
                _ => (r.epoch as f64, r.dbn_rmse_mean, r.dbn_rmse_sd),
            })
            .collect()
    };
    let plain = |k: usize, label: &str| Series {
        label: label.into(),
        points: col(k).iter().map(|p| (p.0, p.1)).collect(),
    };
    line_plot(
        &run.file("fig11a_learning_curves.png"),
        "Fig 11(a): mean RMSE",
        "epoch",
        "RMSE",
        &[plain(0, "ANN"), plain(1, "DBN")],
        true,
    )?;
    for (k, file, title, label) in [
        (0, "fig11b_ann.png", "Fig 11(b): ANN, mean ± 1 sd", "ANN"),
        (1, "fig11c_dbn.png", "Fig 11(c): DBN, mean ± 1 sd", "DBN"),
    ] {
        error_bar_plot(
            &run.file(file),
            title,
            "epoch",
            "RMSE",
            &[ErrorSeries {
                label: label.into(),
                points: col(k),
                bar_every,
            }],
            false,
        )?;
    }
    Ok(())
}

pub(super) fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len().max(1) as f64;
    let m = xs.iter().sum::<f64>() / n;
    let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n;
    (m, v.sqrt())
}

/// The training's records: `training_pitches.csv`, `training_data.csv` (System 1's
/// experience), `pso_fitness.csv` and Fig 12 (every System 2 episode's fitness per
/// iteration).
pub(super) fn write_training(run: &RunDir, training: &Training) -> Result<(), PitchError> {
    let rows: Vec<PitchRow> = training.log.iter().map(PitchRow::from).collect();
    run.write_records("training_pitches.csv", &rows)?;
    let rows: Vec<TrainingSample> = training
        .data
        .iter()
        .map(|e| TrainingSample {
            landed_x: e.landed[0],
            landed_y: e.landed[1],
            velocity: e.params[0],
            waist: e.params[1],
            release: e.params[2],
            elbow: e.params[3],
        })
        .collect();
    run.write_records("training_data.csv", &rows)?;
    let mut rows = Vec::new();
    for (e, (board, ep)) in training.episodes.iter().enumerate() {
        for (i, (b, m)) in ep.best_fitness.iter().zip(&ep.mean_fitness).enumerate() {
            rows.push(PsoIteration {
                episode: e,
                board: *board,
                iteration: i + 1,
                best_fitness: *b,
                mean_fitness: *m,
                solved: ep.solution.is_some(),
            });
        }
    }
    run.write_records("pso_fitness.csv", &rows)?;
    draw_fig12(run, &rows)
}

/// The epochs Fig 11's box plots sample (those within `curve_epochs`).
pub(super) fn box_epochs(cfg: &PitchConfig) -> Vec<usize> {
    [200, 500, 1000, 1500]
        .into_iter()
        .filter(|&c| c <= cfg.curve_epochs)
        .collect()
}

/// Fig 11 from the learning curves (per network, ANN then DBN, per run, the RMSE after
/// each epoch): its rows (mean and sd per epoch), and, when there was experience to fit,
/// `learning_curves.csv`, Fig 11 (a)–(c) and the box plots at [`box_epochs`].
pub(super) fn write_curves(
    run: &RunDir,
    cfg: &PitchConfig,
    training: &Training,
    curves: &[Vec<Vec<f64>>; 2],
) -> Result<Vec<CurvePoint>, PitchError> {
    if cfg.curve_runs == 0 {
        // No curves asked for: no rows (a mean over no runs is no figure).
        return Ok(Vec::new());
    }
    let mut curve_rows = Vec::new();
    for e in 0..cfg.curve_epochs {
        let at = |k: usize| -> (f64, f64) {
            let xs: Vec<f64> = curves[k].iter().filter_map(|c| c.get(e).copied()).collect();
            mean_sd(&xs)
        };
        let ((ann_rmse_mean, ann_rmse_sd), (dbn_rmse_mean, dbn_rmse_sd)) = (at(0), at(1));
        curve_rows.push(CurvePoint {
            epoch: e + 1,
            ann_rmse_mean,
            ann_rmse_sd,
            dbn_rmse_mean,
            dbn_rmse_sd,
        });
    }
    if training.data.is_empty() {
        return Ok(curve_rows);
    }
    run.write_records("learning_curves.csv", &curve_rows)?;
    draw_fig11(run, &curve_rows)?;
    let groups: Vec<BoxGroup> = box_epochs(cfg)
        .iter()
        .map(|&c| BoxGroup {
            label: format!("epoch {c}"),
            samples: (0..2)
                .map(|k| {
                    curves[k]
                        .iter()
                        .filter_map(|cv| cv.get(c - 1).copied())
                        .collect()
                })
                .collect(),
        })
        .collect();
    box_plot(
        &run.file("fig11_boxplots.png"),
        "Fig 11: RMSE at checkpoint epochs",
        "",
        "RMSE",
        &["ANN", "DBN"],
        &groups,
    )?;
    Ok(curve_rows)
}

/// Redraw a run's figures from its CSVs (hit maps, Fig 11 a–c, Fig 12) and return its
/// `summary.md`. Files a run did not write (e.g. no learning curves) are skipped.
pub fn redraw(dir: &Path) -> Result<String, PitchError> {
    let summary_path = dir.join("summary.md");
    let summary = std::fs::read_to_string(&summary_path).map_err(|e| PitchError::BadModel {
        path: summary_path.clone(),
        why: format!("{e} (is this a `praxis pitch` run folder?)"),
    })?;
    let run = RunDir::open_complete(dir)?;
    for (name, title) in TESTS {
        let path = run.file(&format!("{name}.csv"));
        if !path.exists() {
            continue;
        }
        let marks: Vec<HitMark> = read_records::<PitchRow>(&path)?
            .iter()
            .map(|r| HitMark {
                target: [r.target_x, r.target_y],
                landed: [r.landed_x, r.landed_y],
                hit: r.accepted,
            })
            .collect();
        draw_hit_map(&run, name, title, marks)?;
    }
    let curves = run.file("learning_curves.csv");
    if curves.exists() {
        draw_fig11(&run, &read_records(&curves)?)?;
    }
    let pso = run.file("pso_fitness.csv");
    if pso.exists() {
        draw_fig12(&run, &read_records(&pso)?)?;
    }
    Ok(summary)
}
