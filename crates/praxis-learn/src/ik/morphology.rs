//! The morphology benchmark of thesis §3.1.5: DoF sets growing one joint at a time, each
//! trained three ways on the same robot and scored on the same held-out reachable targets
//! as the numeric IK solver:
//!
//! 1. `plain`: joint loss on the plain dataset D (the thesis's first experiment);
//! 2. `efficient`: joint loss on D_efficient (Algorithm 3.1 over D_energy; the second);
//! 3. `task-space`: praxis's task-space loss on D.
//!
//! The thesis found (1) good while the DoFs do not overlap (SHOULDER, ELBOW) and poor once
//! a rotation is added, and (2) no better.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use praxis_data::{Dataset, EnergyConfig, GeneratorBuilder, efficient};
use praxis_nn::Activation;
use praxis_report::{RunDir, RunMode, Series, line_plot};
use praxis_robot::RobotModel;

use super::supervised::{self, EpochMetrics, LossKind, Schedule, SupervisedConfig};
use super::{IkController, IkLearnError, numeric_ik, sample_targets};
use crate::{TrainControl, checkpoint_dir};

/// The Panda's arm joints in the order the benchmark enables them: the two pitch joints that
/// do not overlap, then the base rotation, then the rest.
pub const DOF_ORDER: [&str; 7] = [
    "SHOULDER",
    "ELBOW",
    "SHOULDER_ROT",
    "WRIST",
    "ELBOW_START_ROT",
    "ELBOW_END_ROT",
    "WRIST_ROT",
];

/// Settings of the benchmark.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MorphologyConfig {
    /// Largest DoF count (1…7).
    pub max_dof: usize,
    /// Draws of each plain dataset.
    pub samples: u64,
    /// Draws of each energy dataset (the efficient dataset's input; far slower).
    pub energy_samples: u64,
    /// ε of Algorithm 3.1 (m).
    pub epsilon: f64,
    /// The joint-loss learner (plain and efficient).
    pub joint: SupervisedConfig,
    /// The task-space learner.
    pub task: SupervisedConfig,
    /// Held-out targets per DoF set.
    pub eval_targets: usize,
    /// Seed.
    pub seed: u64,
}

impl Default for MorphologyConfig {
    fn default() -> Self {
        MorphologyConfig {
            max_dof: 7,
            samples: 100_000,
            energy_samples: 10_000,
            epsilon: 0.02,
            joint: SupervisedConfig {
                epochs: 30,
                ..SupervisedConfig::default()
            },
            task: SupervisedConfig {
                loss: LossKind::TaskSpace,
                activation: Activation::Relu,
                schedule: Schedule::Cosine,
                learning_rate: 1e-3,
                batch: 256,
                epochs: 30,
                ..SupervisedConfig::default()
            },
            eval_targets: 500,
            seed: 0,
        }
    }
}

/// One row of the benchmark (`morphology.csv`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MorphologyRow {
    /// DoF count.
    pub dof: usize,
    /// Method: plain, efficient, task-space, numeric.
    pub method: String,
    /// Training samples (0 for numeric).
    pub samples: usize,
    /// Mean, median, p95 error (mm).
    pub mean_error_mm: f64,
    /// See `mean_error_mm`.
    pub median_error_mm: f64,
    /// See `mean_error_mm`.
    pub p95_error_mm: f64,
    /// Fraction of commanded poses that crash.
    pub crash_rate: f64,
    /// Training time (s) (0 for numeric).
    pub train_seconds: f64,
    /// Inference time per target (µs).
    pub us_per_query: f64,
}

/// Run the benchmark into the folder `out` (datasets, one run folder per DoF set and
/// method, `morphology.csv`, `morphology.png`, `summary.md`, and the train/test loss
/// curves of every DoF count as Fig 3.9 (`fig3_9_plain_losses.png`) and Fig 3.10
/// (`fig3_10_efficient_losses.png`)). `on_step(message)` reports
/// progress.
pub fn morphology(
    config: &MorphologyConfig,
    model: &RobotModel,
    out: &Path,
    on_step: impl FnMut(&str),
) -> Result<Vec<MorphologyRow>, IkLearnError> {
    morphology_with(config, model, out, TrainControl::default(), on_step)
}

/// The cells finished so far (one row each, in order: per DoF count plain, efficient,
/// task-space, numeric) and the loss curves of Fig 3.9 / 3.10: `checkpoint/cells.bin`
/// (postcard), committed after every cell.
#[derive(Default, serde::Serialize, serde::Deserialize)]
struct Progress {
    rows: Vec<MorphologyRow>,
    /// Loss curves per DoF count of the plain and the efficient runs.
    curves: [Vec<(usize, Curve)>; 2],
}

impl Progress {
    /// The progress of the checkpoint; none before the first one.
    fn load(checkpoint: &Path) -> Result<Progress, IkLearnError> {
        let Some((dir, step)) = checkpoint_dir::latest(checkpoint)? else {
            return Ok(Progress::default());
        };
        let path = dir.join("cells.bin");
        let p: Progress = postcard::from_bytes(&checkpoint_dir::read(&path)?).map_err(|e| {
            checkpoint_dir::CheckpointError {
                path: path.clone(),
                why: format!("not the cells of a morphology run ({e})"),
            }
        })?;
        if p.rows.len() != step {
            return Err(checkpoint_dir::CheckpointError {
                path,
                why: format!("{} cells against the manifest's {step}", p.rows.len()),
            }
            .into());
        }
        Ok(p)
    }

    fn commit(&self, checkpoint: &Path) -> Result<(), IkLearnError> {
        checkpoint_dir::commit(checkpoint, self.rows.len(), |fresh| {
            let bytes = postcard::to_stdvec(self).map_err(|e| checkpoint_dir::CheckpointError {
                path: fresh.join("cells.bin"),
                why: e.to_string(),
            })?;
            praxis_report::write_atomic(&fresh.join("cells.bin"), &bytes)?;
            Ok::<(), IkLearnError>(())
        })
    }
}

/// [`morphology`] with a [`TrainControl`]: a checkpoint after every cell (DoF set ×
/// method), and each supervised run checkpoints its own epochs. Resuming, the run in
/// `out` keeps its finished cells and datasets, continues an interrupted training from its
/// checkpoint, and ends with the uninterrupted run's accuracy figures; once `stop` is set,
/// the current training stops at its next epoch with a checkpoint and the benchmark returns
/// [`IkLearnError::Interrupted`].
pub fn morphology_with(
    config: &MorphologyConfig,
    model: &RobotModel,
    out: &Path,
    control: TrainControl<'_>,
    mut on_step: impl FnMut(&str),
) -> Result<Vec<MorphologyRow>, IkLearnError> {
    if config.max_dof == 0 || config.max_dof > DOF_ORDER.len() {
        return Err(IkLearnError::Config {
            field: "max_dof",
            why: format!("must lie in 1..={}", DOF_ORDER.len()),
        });
    }
    let run = RunDir::open(out, control.mode)?;
    run.write_config(config)?;
    let checkpoint = run.file("checkpoint");
    let mut progress = if control.resuming() {
        Progress::load(&checkpoint)?
    } else {
        Progress::default()
    };
    let interrupted = || -> Result<Vec<MorphologyRow>, IkLearnError> {
        RunDir::mark_interrupted(out)?;
        Err(IkLearnError::Interrupted {
            out: out.to_owned(),
        })
    };
    // Dataset generation stops at the same flag.
    let never = AtomicBool::new(false);
    let stop = control.stop.unwrap_or(&never);
    for k in 1..=config.max_dof {
        // This DoF count's cells are rows 4(k−1) … 4k−1.
        let first_cell = 4 * (k - 1);
        if progress.rows.len() >= first_cell + 4 {
            continue;
        }
        let dof: Vec<String> = DOF_ORDER[..k].iter().map(|s| s.to_string()).collect();
        let tag = format!("dof{k}");
        let seed = config.seed.wrapping_add(k as u64);
        on_step(&format!("{k} DoF: datasets"));
        // Datasets are written whole under their final names (a temp file renamed), so one
        // found there on resume is complete and, being seeded, the one this run makes.
        let plain_path = run.file(&format!("datasets/{tag}_plain.h5"));
        if !plain_path.is_file() {
            let made = GeneratorBuilder::new(model)
                .dof(&dof)
                .samples(config.samples)
                .seed(seed)
                .build()?
                .run_until(&plain_path, |_| {}, stop);
            if let Err(praxis_data::DataError::Interrupted { .. }) = made {
                return interrupted();
            }
            made?;
        }
        let plain = Dataset::read(&plain_path)?;
        let eff_path = run.file(&format!("datasets/{tag}_efficient.h5"));
        if !eff_path.is_file() {
            let energy_path = run.file(&format!("datasets/{tag}_energy.h5"));
            if !energy_path.is_file() {
                let made = GeneratorBuilder::new(model)
                    .dof(&dof)
                    .samples(config.energy_samples)
                    .chunk(64)
                    .seed(seed.wrapping_add(crate::salts::ENERGY_DATASET))
                    .energy(Some(EnergyConfig::default()))
                    .build()?
                    .run_until(&energy_path, |_| {}, stop);
                if let Err(praxis_data::DataError::Interrupted { .. }) = made {
                    return interrupted();
                }
                made?;
            }
            let (eff, _) = efficient(&Dataset::read(&energy_path)?, config.epsilon, seed)?;
            eff.write(&eff_path)?;
        }
        let eff = Dataset::read(&eff_path)?;
        if control.stopping() {
            return interrupted();
        }

        let controller = IkController::new(model, &dof, &[1], 0)?;
        let targets = sample_targets(
            &controller,
            config.eval_targets.max(1),
            seed.wrapping_add(crate::salts::MORPHOLOGY_TARGETS),
        )?;
        let methods: [(&'static str, &SupervisedConfig, &Dataset, &Path); 3] = [
            ("plain", &config.joint, &plain, &plain_path),
            ("efficient", &config.joint, &eff, &eff_path),
            ("task-space", &config.task, &plain, &plain_path),
        ];
        for (m, (method, cfg, data, path)) in methods.into_iter().enumerate() {
            if progress.rows.len() > first_cell + m {
                continue;
            }
            on_step(&format!("{k} DoF: {method} ({} samples)", data.len()));
            // Every learner gets the same number of Adam steps as the plain one: a small
            // efficient dataset runs more epochs (at most 100×).
            let steps = |n: usize, batch: usize| n.div_ceil(batch.max(1)).max(1);
            let plain_steps = cfg.epochs * steps(plain.len() * 9 / 10, cfg.batch);
            let epochs = (plain_steps / steps(data.len() * 9 / 10, cfg.batch))
                .clamp(cfg.epochs, 100 * cfg.epochs);
            let cfg = SupervisedConfig {
                seed,
                epochs,
                eval_targets: 1,
                ..cfg.clone()
            };
            let dir = run.file(&format!("{tag}_{method}"));
            // A training cut short continues from its own checkpoint; one that had none
            // yet starts again.
            let mode = if checkpoint_dir::exists(&dir.join("checkpoint")) {
                RunMode::Resume
            } else {
                RunMode::Overwrite
            };
            let cell_control = TrainControl::new(mode, control.stop);
            let report = match supervised::train_with(
                &cfg,
                model,
                data,
                (path, &dir),
                cell_control,
                |_, _, _| {},
            ) {
                Err(IkLearnError::Interrupted { .. }) => return interrupted(),
                r => r?,
            };
            match method {
                "plain" => progress.curves[0].push((k, report.curve.clone())),
                "efficient" => progress.curves[1].push((k, report.curve.clone())),
                _ => {}
            }
            let trained = IkController::load(model, &dir.join("model"))?;
            let (acc, us) = supervised::evaluate_timed(&trained, &targets)?;
            progress.rows.push(MorphologyRow {
                dof: k,
                method: method.into(),
                samples: data.len(),
                mean_error_mm: 1e3 * acc.mean_error,
                median_error_mm: 1e3 * acc.median_error,
                p95_error_mm: 1e3 * acc.p95_error,
                crash_rate: acc.crash_rate,
                train_seconds: report.seconds,
                us_per_query: us,
            });
            progress.commit(&checkpoint)?;
            if control.stopping() {
                return interrupted();
            }
        }
        on_step(&format!("{k} DoF: numeric IK"));
        let n = numeric_ik(&controller, &targets, seed)?;
        progress.rows.push(MorphologyRow {
            dof: k,
            method: "numeric".into(),
            samples: 0,
            mean_error_mm: 1e3 * n.accuracy.mean_error,
            median_error_mm: 1e3 * n.accuracy.median_error,
            p95_error_mm: 1e3 * n.accuracy.p95_error,
            crash_rate: n.accuracy.crash_rate,
            train_seconds: 0.0,
            us_per_query: 1e3 * n.ms_per_query,
        });
        progress.commit(&checkpoint)?;
        write_outputs(&run, &progress.rows)?;
        let curves = &progress.curves;
        for (file, title, c) in [
            (
                "fig3_9_plain_losses.png",
                "joint loss on the plain dataset D (Fig 3.9)",
                &curves[0],
            ),
            (
                "fig3_10_efficient_losses.png",
                "joint loss on D_efficient (Fig 3.10)",
                &curves[1],
            ),
        ] {
            let series: Vec<Series> = c
                .iter()
                .flat_map(|(k, curve)| {
                    let loss = |split: &str, y: fn(&EpochMetrics) -> f64| Series {
                        label: format!("{k} DoF {split}"),
                        points: curve
                            .iter()
                            .map(|r| ((r.epoch + 1) as f64, y(r).max(1e-9)))
                            .collect(),
                    };
                    [
                        loss("train", |r| r.train_loss),
                        loss("test", |r| r.test_loss),
                    ]
                })
                .collect();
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
    run.mark_complete()?;
    Ok(progress.rows)
}

/// A run's per-epoch metrics.
type Curve = Vec<EpochMetrics>;

const METHODS: [&str; 4] = ["plain", "efficient", "task-space", "numeric"];

fn write_outputs(run: &RunDir, rows: &[MorphologyRow]) -> Result<(), IkLearnError> {
    run.write_records("morphology.csv", rows)?;
    let series: Vec<Series> = METHODS
        .iter()
        .map(|m| Series {
            label: (*m).to_owned(),
            points: rows
                .iter()
                .filter(|r| r.method == *m)
                .map(|r| (r.dof as f64, r.mean_error_mm.max(1e-3)))
                .collect(),
        })
        .collect();
    line_plot(
        &run.file("morphology.png"),
        "IK accuracy vs enabled DoFs (held-out reachable targets)",
        "enabled DoFs",
        "mean position error (mm)",
        &series,
        true,
    )?;
    let md = format!("# Morphology benchmark\n\n{}", markdown_table(rows));
    praxis_report::write_atomic(&run.file("summary.md"), md.as_bytes())?;
    Ok(())
}

/// The rows as a Markdown table (errors in mm): `summary.md` and the CLI's output.
pub fn markdown_table(rows: &[MorphologyRow]) -> String {
    let mut md = String::from(
        "| DoF | method | samples | mean (mm) | median (mm) | p95 (mm) | crash rate | train (s) | µs/target |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        md += &format!(
            "| {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.3} | {:.1} | {:.1} |\n",
            r.dof,
            r.method,
            r.samples,
            r.mean_error_mm,
            r.median_error_mm,
            r.p95_error_mm,
            r.crash_rate,
            r.train_seconds,
            r.us_per_query
        );
    }
    md
}
