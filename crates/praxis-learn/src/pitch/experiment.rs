//! The whole experiment of seed 000 in one run folder: training, the final and finer tests,
//! Fig 11 (ANN vs DBN learning curves), Fig 12 (PSO fitness), Fig 13 (hit map), the
//! comparisons, CSVs and a Markdown summary.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use praxis_env::tasks::pitch::PitchWorld;
use praxis_report::{
    BoxGroup, ErrorSeries, HitMap, HitMark, RunDir, Series, box_plot, error_bar_plot, hit_map,
    line_plot, read_records,
};

use super::baselines::{self, BaselineResult};
use super::records::{BaselineRow, CurvePoint, PitchRow, PsoIteration, RunMetrics, TrainingSample};
use crate::{TrainControl, checkpoint_dir};

use super::{
    HitRule, NetworkKind, PitchConfig, PitchError, System1, TestResult, board_targets,
    grid_targets, random_targets, test_targets, train,
};

/// The headline numbers of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentSummary {
    /// The run folder.
    pub run_dir: PathBuf,
    /// Final test hits (of 9).
    pub final_hits: usize,
    /// Pitches spent in training.
    pub training_pitches: u64,
    /// Whether System 1 alone hit every training target within the acceptance distance.
    pub completed: bool,
    /// 5 × 5 grid hits (of 25).
    pub grid_hits: usize,
    /// Random-point hits.
    pub random_hits: usize,
    /// Random points tested.
    pub random_total: usize,
    /// The comparisons.
    pub baselines: Vec<BaselineResult>,
}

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
fn draw_hit_map(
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

fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len().max(1) as f64;
    let m = xs.iter().sum::<f64>() / n;
    let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n;
    (m, v.sqrt())
}

/// Run everything into `dir`; `progress(stage, pitches)` is told what is going on.
pub fn run_experiment(
    cfg: &PitchConfig,
    dir: &Path,
    progress: &mut dyn FnMut(&str, u64),
) -> Result<ExperimentSummary, PitchError> {
    run_experiment_with(cfg, dir, TrainControl::default(), progress)
}

/// The stages finished so far, as `checkpoint/` holds them (`stages.bin`, postcard, and
/// the trained System 1 in `system1/`): training, the tests, the learning curves, then
/// each comparison. A resumed run takes these and runs the rest.
#[derive(Default, serde::Serialize, serde::Deserialize)]
struct Stages {
    training: Option<TrainingStage>,
    tests: Option<[TestResult; 3]>,
    /// Per network (ANN, DBN), per run, the RMSE after each epoch.
    curves: Option<[Vec<Vec<f64>>; 2]>,
    baselines: Vec<BaselineResult>,
    #[serde(skip)]
    system1: Option<System1>,
}

/// What the cognition loop produced, but System 1 (saved as a model), and the world's
/// noise state after it (the tests continue it).
#[derive(serde::Serialize, serde::Deserialize)]
struct TrainingStage {
    data: Vec<super::Experience>,
    log: Vec<super::PitchRecord>,
    episodes: Vec<(u8, super::System2Episode)>,
    pitches: u64,
    rounds: usize,
    completed: bool,
    world: praxis_env::tasks::pitch::NoiseState,
}

impl Stages {
    /// How many stages are done: the checkpoint's step.
    fn done(&self) -> usize {
        usize::from(self.training.is_some())
            + usize::from(self.tests.is_some())
            + usize::from(self.curves.is_some())
            + self.baselines.len()
    }

    /// The stages of the checkpoint; none before the first one.
    fn load(checkpoint: &Path) -> Result<Stages, PitchError> {
        let Some((dir, step)) = checkpoint_dir::latest(checkpoint)? else {
            return Ok(Stages::default());
        };
        let path = dir.join("stages.bin");
        let mut stages: Stages =
            postcard::from_bytes(&checkpoint_dir::read(&path)?).map_err(|e| {
                checkpoint_dir::CheckpointError {
                    path: path.clone(),
                    why: format!("not the stages of a pitching run ({e})"),
                }
            })?;
        if stages.done() != step {
            return Err(checkpoint_dir::CheckpointError {
                path,
                why: format!("{} stages against the manifest's {step}", stages.done()),
            }
            .into());
        }
        if stages.training.is_some() {
            stages.system1 = Some(System1::load(&dir.join("system1"))?.0);
        }
        Ok(stages)
    }

    fn commit(&self, cfg: &PitchConfig, checkpoint: &Path) -> Result<(), PitchError> {
        checkpoint_dir::commit(checkpoint, self.done(), |fresh| {
            let bytes = postcard::to_stdvec(self).map_err(|e| checkpoint_dir::CheckpointError {
                path: fresh.join("stages.bin"),
                why: e.to_string(),
            })?;
            praxis_report::write_atomic(&fresh.join("stages.bin"), &bytes)?;
            if let Some(s1) = &self.system1 {
                s1.save(cfg, &fresh.join("system1"))?;
            }
            Ok::<(), PitchError>(())
        })
    }
}

/// [`run_experiment`] with a [`TrainControl`]: a checkpoint after every stage (training,
/// tests, learning curves, each comparison); resuming, the run in `dir` continues
/// after its last finished stage and ends with the uninterrupted run's results; once
/// `stop` is set, the run returns [`PitchError::Interrupted`] after the current stage.
pub fn run_experiment_with(
    cfg: &PitchConfig,
    dir: &Path,
    control: TrainControl<'_>,
    progress: &mut dyn FnMut(&str, u64),
) -> Result<ExperimentSummary, PitchError> {
    cfg.validate()?;
    let run = RunDir::open(dir, control.mode)?;
    run.write_config(cfg)?;
    let checkpoint = run.file("checkpoint");
    let mut stages = if control.resuming() {
        Stages::load(&checkpoint)?
    } else {
        Stages::default()
    };
    // After each stage: the checkpoint, then a stop if one was asked for.
    let finish_stage = |stages: &Stages| -> Result<(), PitchError> {
        stages.commit(cfg, &checkpoint)?;
        if control.stopping() {
            RunDir::mark_interrupted(dir)?;
            return Err(PitchError::Interrupted {
                out: dir.to_owned(),
            });
        }
        Ok(())
    };
    let mut world = PitchWorld::new(cfg.world())?;

    // Training: the cognition loop.
    let training = match (&stages.training, &stages.system1) {
        (Some(t), Some(s1)) => {
            world.set_noise_state(t.world.clone());
            super::Training {
                system1: s1.clone(),
                data: t.data.clone(),
                log: t.log.clone(),
                episodes: t.episodes.clone(),
                pitches: t.pitches,
                rounds: t.rounds,
                completed: t.completed,
            }
        }
        _ => {
            let t = train(cfg, &mut world, &mut |n| progress("training", n))?;
            stages.training = Some(TrainingStage {
                data: t.data.clone(),
                log: t.log.clone(),
                episodes: t.episodes.clone(),
                pitches: t.pitches,
                rounds: t.rounds,
                completed: t.completed,
                world: world.noise_state(),
            });
            stages.system1 = Some(t.system1.clone());
            finish_stage(&stages)?;
            t
        }
    };
    training.system1.save(cfg, &run.file("model"))?;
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

    // Fig 12: PSO fitness per iteration, every System 2 episode.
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
    draw_fig12(&run, &rows)?;

    // Final and finer tests: System 1 alone.
    progress("testing", world.pitches());
    let [final_test, grid, random] = match stages.tests.clone() {
        Some(t) => t,
        None => {
            let s1 = &training.system1;
            let final_test =
                test_targets("final", s1, &mut world, &board_targets(), HitRule::Board)?;
            let grid = test_targets(
                "grid",
                s1,
                &mut world,
                &grid_targets(5),
                HitRule::Radius(cfg.hit_radius),
            )?;
            let random = test_targets(
                "random",
                s1,
                &mut world,
                &random_targets(cfg.random_points, cfg.seed ^ 0xF00D),
                HitRule::Radius(cfg.hit_radius),
            )?;
            stages.tests = Some([final_test.clone(), grid.clone(), random.clone()]);
            finish_stage(&stages)?;
            [final_test, grid, random]
        }
    };
    write_test(&run, TESTS[0].0, TESTS[0].1, &final_test)?;
    write_test(&run, TESTS[1].0, TESTS[1].1, &grid)?;
    write_test(&run, TESTS[2].0, TESTS[2].1, &random)?;

    // Fig 11: ANN vs DBN on the experience System 1 was trained with.
    progress("learning curves", world.pitches());
    let checkpoints: Vec<usize> = [200, 500, 1000, 1500]
        .into_iter()
        .filter(|&c| c <= cfg.curve_epochs)
        .collect();
    let curves = match stages.curves.clone() {
        Some(c) => c,
        None => {
            let mut curves = [Vec::new(), Vec::new()];
            for r in 0..cfg.curve_runs {
                for (k, kind) in [NetworkKind::Ann, NetworkKind::Dbn].into_iter().enumerate() {
                    let seed = cfg.seed.wrapping_add(1000 + r as u64);
                    let (_, curve) =
                        System1::fit(cfg, kind, &training.data, cfg.curve_epochs, seed);
                    curves[k].push(curve);
                }
            }
            stages.curves = Some(curves.clone());
            finish_stage(&stages)?;
            curves
        }
    };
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
    if !training.data.is_empty() && cfg.curve_runs > 0 {
        run.write_records("learning_curves.csv", &curve_rows)?;
        draw_fig11(&run, &curve_rows)?;
        let groups: Vec<BoxGroup> = checkpoints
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
    }

    // Beyond the paper: the same world and seed for every method.
    let mut results = Vec::new();
    if cfg.baselines {
        type Method = fn(&PitchConfig, &mut PitchWorld) -> Result<BaselineResult, PitchError>;
        let methods: [(&str, Method); 3] = [
            ("PSO alone", baselines::pso_alone),
            ("System 1 on random pitches", baselines::random_system1),
            ("ballistics + residual", baselines::ballistic_residual),
        ];
        for (k, (name, method)) in methods.into_iter().enumerate() {
            if k < stages.baselines.len() {
                continue;
            }
            progress(name, 0);
            let mut w = PitchWorld::new(cfg.world())?;
            stages.baselines.push(method(cfg, &mut w)?);
            finish_stage(&stages)?;
        }
        if cfg.ppo_pitches > 0 && stages.baselines.len() == methods.len() {
            progress("PPO on Pitch-v0", 0);
            let mut w = PitchWorld::new(cfg.world())?;
            // A PPO run cut short by the interruption starts again.
            let ppo_dir = run.file("ppo_pitch");
            if ppo_dir.exists() {
                std::fs::remove_dir_all(&ppo_dir).map_err(|e| praxis_report::ReportError::Io {
                    path: ppo_dir.clone(),
                    source: e,
                })?;
            }
            stages
                .baselines
                .push(baselines::ppo_pitch(cfg, &mut w, &ppo_dir)?);
            finish_stage(&stages)?;
        }
        results = stages.baselines.clone();
        let rows: Vec<BaselineRow> = results
            .iter()
            .map(|r| BaselineRow {
                method: r.name.to_string(),
                pitches: r.pitches,
                hits: r.hits,
                reached: r.reached,
            })
            .collect();
        run.write_records("baselines.csv", &rows)?;
    }

    let summary = ExperimentSummary {
        run_dir: dir.to_owned(),
        final_hits: final_test.hits(),
        training_pitches: training.pitches,
        completed: training.completed,
        grid_hits: grid.hits(),
        random_hits: random.hits(),
        random_total: random.len(),
        baselines: results,
    };
    let md = summary_markdown(
        cfg,
        &training,
        &final_test,
        &grid,
        &random,
        &curve_rows,
        &checkpoints,
        &summary,
    );
    praxis_report::write_atomic(&run.file("summary.md"), md.as_bytes())?;
    run.write_records(
        "metrics.csv",
        &[RunMetrics {
            final_hits: summary.final_hits,
            training_pitches: summary.training_pitches,
            completed: summary.completed,
            grid_hits: summary.grid_hits,
            random_hits: summary.random_hits,
            random_total: summary.random_total,
            final_mean_distance: final_test.mean_distance(),
            grid_mean_distance: grid.mean_distance(),
            random_mean_distance: random.mean_distance(),
        }],
    )?;
    run.mark_complete()?;
    Ok(summary)
}

#[allow(clippy::too_many_arguments)]
fn summary_markdown(
    cfg: &PitchConfig,
    training: &super::Training,
    final_test: &TestResult,
    grid: &TestResult,
    random: &TestResult,
    curve_rows: &[CurvePoint],
    checkpoints: &[usize],
    s: &ExperimentSummary,
) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Pitching game (seed 000): cognition learning, seed {}\n",
        cfg.seed
    );
    let _ = writeln!(
        md,
        "Trained on boards {:?}; System 1 alone {} every training board within d ≤ {} after {} rounds and **{} pitches** ({} System 2 episodes, {} accepted pitches in System 1's data).\n",
        cfg.training_targets,
        if training.completed {
            "hit"
        } else {
            "did not yet hit"
        },
        cfg.accept_distance,
        training.rounds,
        training.pitches,
        training.episodes.len(),
        training.data.len()
    );
    let _ = writeln!(md, "## Tests (System 1 alone, one pitch per target)\n");
    let _ = writeln!(
        md,
        "| test | hits | mean d | max d | within {} |",
        cfg.accept_distance
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for (r, rule) in [
        (final_test, "on the target's board".to_string()),
        (grid, format!("d ≤ {}", cfg.hit_radius)),
        (random, format!("d ≤ {}", cfg.hit_radius)),
    ] {
        let _ = writeln!(
            md,
            "| {} ({rule}) | {}/{} | {:.4} | {:.4} | {} |",
            r.name,
            r.hits(),
            r.len(),
            r.mean_distance(),
            r.max_distance(),
            r.within(cfg.accept_distance)
        );
    }
    let _ = writeln!(
        md,
        "\nFinal test: `final test: hits {}/9` (paper: 9/9). Hit map: `final_test.png` (Fig 13).\n",
        s.final_hits
    );
    if !curve_rows.is_empty() && !training.data.is_empty() {
        let _ = writeln!(
            md,
            "## Fig 11: ANN vs DBN ({} runs, {} epochs)\n",
            cfg.curve_runs, cfg.curve_epochs
        );
        let _ = writeln!(
            md,
            "| epoch | ANN RMSE (mean ± sd) | DBN RMSE (mean ± sd) |"
        );
        let _ = writeln!(md, "|---|---|---|");
        for &c in checkpoints {
            let r = &curve_rows[c - 1];
            let _ = writeln!(
                md,
                "| {c} | {:.4} ± {:.4} | {:.4} ± {:.4} |",
                r.ann_rmse_mean, r.ann_rmse_sd, r.dbn_rmse_mean, r.dbn_rmse_sd
            );
        }
        let _ = writeln!(md);
    }
    if !s.baselines.is_empty() {
        let _ = writeln!(
            md,
            "## Beyond the paper: pitches to 9/9 on the same world and seed\n"
        );
        let _ = writeln!(md, "| method | pitches | last nine-board test | how |");
        let _ = writeln!(md, "|---|---|---|---|");
        let _ = writeln!(
            md,
            "| cognition learning (DBN + PSO) | {} | {}/9 | training to the paper's criterion, then the final test |",
            s.training_pitches + 9,
            s.final_hits
        );
        for b in &s.baselines {
            let _ = writeln!(
                md,
                "| {} | {} | {}/9{} | {} |",
                b.name,
                b.pitches,
                b.hits,
                if b.reached { "" } else { " (budget spent)" },
                b.note
            );
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(
        md,
        "Files: `config.txt`, `model/`, `training_pitches.csv`, `training_data.csv`, `pso_fitness.csv`, `final_test.csv`, `grid_test.csv`, `random_test.csv`, `learning_curves.csv`, `baselines.csv`, `metrics.csv`, `fig11a_learning_curves.png`, `fig11b_ann.png`, `fig11c_dbn.png`, `fig11_boxplots.png`, `fig12_pso_fitness.png`, `final_test.png`, `grid_test.png`, `random_test.png`."
    );
    md
}

/// The tests a run writes: file name and hit-map title.
const TESTS: [(&str, &str); 3] = [
    ("final_test", "Final test (Fig 13)"),
    ("grid_test", "5 x 5 grid"),
    ("random_test", "Random points"),
];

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
