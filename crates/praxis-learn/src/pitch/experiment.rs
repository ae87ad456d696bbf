//! The whole experiment of seed 000 in one run folder: training, the final and finer tests,
//! Fig 11 (ANN vs DBN learning curves), Fig 12 (PSO fitness), Fig 13 (hit map), the
//! comparisons, CSVs and a Markdown summary. The stages and their checkpoint are in
//! `stages`, the figures in `figures`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use praxis_env::tasks::pitch::PitchWorld;
use praxis_report::RunDir;

use super::baselines::BaselineResult;
use super::figures::{TESTS, box_epochs, write_curves, write_test, write_training};
use super::records::{BaselineRow, CurvePoint, RunMetrics};
use super::stages::{StageEnd, Stages};
use super::{PitchConfig, PitchError, TestResult};
use crate::TrainControl;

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

/// Run everything into `dir`; `progress(stage, pitches)` is told what is going on.
pub fn run_experiment(
    cfg: &PitchConfig,
    dir: &Path,
    progress: &mut dyn FnMut(&str, u64),
) -> Result<ExperimentSummary, PitchError> {
    run_experiment_with(cfg, dir, TrainControl::default(), progress)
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
    let end = StageEnd {
        cfg,
        checkpoint: run.file("checkpoint"),
        dir,
        control,
    };
    let mut stages = if control.resuming() {
        Stages::load(&end.checkpoint)?
    } else {
        Stages::default()
    };
    let mut world = PitchWorld::new(cfg.world())?;

    // Training: the cognition loop, then its records and Fig 12.
    let training = stages.training(&end, &mut world, progress)?;
    training.system1.save(cfg, &run.file("model"))?;
    write_training(&run, &training)?;

    // Final and finer tests: System 1 alone, on the same world.
    progress("testing", world.pitches());
    let [final_test, grid, random] = stages.tests(&end, &mut world, &training.system1)?;
    for ((name, title), test) in TESTS.into_iter().zip([&final_test, &grid, &random]) {
        write_test(&run, name, title, test)?;
    }

    // Fig 11: ANN vs DBN on the experience System 1 was trained with.
    progress("learning curves", world.pitches());
    let curves = stages.curves(&end, &training)?;
    let curve_rows = write_curves(&run, cfg, &training, &curves)?;

    // Beyond the paper: the same world and seed for every method.
    let mut results = Vec::new();
    if cfg.baselines {
        results = stages.baselines(
            &end,
            &run.file("ppo_pitch"),
            &run.file("sac_pitch"),
            progress,
        )?;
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
    let tests = [&final_test, &grid, &random];
    let md = summary_markdown(
        cfg,
        &training,
        tests,
        &curve_rows,
        &box_epochs(cfg),
        &summary,
    );
    praxis_report::write_atomic(&run.file("summary.md"), md.as_bytes())?;
    let metrics = RunMetrics {
        final_hits: summary.final_hits,
        training_pitches: summary.training_pitches,
        completed: summary.completed,
        grid_hits: summary.grid_hits,
        random_hits: summary.random_hits,
        random_total: summary.random_total,
        final_mean_distance: final_test.mean_distance(),
        grid_mean_distance: grid.mean_distance(),
        random_mean_distance: random.mean_distance(),
    };
    run.write_records("metrics.csv", &[metrics])?;
    run.mark_complete()?;
    Ok(summary)
}

/// `summary.md`: the headline figures against the paper's, the tests (final, grid,
/// random), Fig 11's checkpoints and the comparisons.
fn summary_markdown(
    cfg: &PitchConfig,
    training: &super::Training,
    [final_test, grid, random]: [&TestResult; 3],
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
    let p = training.practice;
    if p.rounds > 0 {
        let _ = writeln!(
            md,
            "The pitches include practice: {} {} of {} pitches of System 1 at uniform targets; the last hit {}/{} within {} ({} the {} that ends practice).\n",
            p.rounds,
            if p.rounds == 1 { "round" } else { "rounds" },
            cfg.practice_pitches,
            p.last_hits,
            cfg.practice_pitches,
            cfg.hit_radius,
            if p.passed { "meeting" } else { "short of" },
            cfg.practice_hit_rate
        );
    }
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
    } else if cfg.curve_runs == 0 {
        let _ = writeln!(md, "## Fig 11: not run (`curve_runs = 0`)\n");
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
                match (b.reached, b.pitches) {
                    (true, _) => "",
                    (false, 0) => " (not run)",
                    (false, _) => " (budget spent)",
                },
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
