//! The thesis's comparison (Chapter 3) as one experiment: every motor controller, per DoF
//! set, on the same seeded held-out reachable targets, each command executed the same way
//! (FK of the end effector and the collision check; for PPO the episode's final pose),
//! scored on the thesis's three benchmarks:
//!
//! - **accuracy**: MSE (Eq 3.1), mean / median / p95 distance, success within 1 and 5 cm,
//!   crash rate;
//! - **resource efficiency**: training wall time, CPU seconds and peak resident memory
//!   (from the OS), what training consumed (dataset samples, FK evaluations, env steps,
//!   reaches), parameters, inference time per target, and the energy (Eq 3.9) of the move
//!   to each reached pose, measured by one meter for all (the dynamic simulation from rest,
//!   as the energy dataset's);
//! - **morphology**: per learner, the most DoFs it handles within a threshold, DoF sets
//!   enabled one at a time.
//!
//! [`run`] writes `config.txt`, `results.csv` (one row per learner × DoF set), `report.md`
//! (the tables and conclusions generated from the numbers) and the figures; a finished cell
//! is kept, so a killed benchmark resumes with the missing cells only.
//!
//! The thesis's morphology benchmark (§3.1.5: DoF sets growing one joint at a time, the
//! supervised learners beside numeric IK, with the loss curves of Fig 3.9/3.10) is this
//! benchmark on [`BenchmarkConfig::morphology`]'s grid (`praxis ik morphology`).

mod cell;
mod figures;
mod findings;
mod report;
mod resource_meter;

use std::path::Path;

use praxis_report::RunDir;

use crate::TrainControl;
use praxis_robot::RobotModel;

pub use self::cell::{CellRow, run_cell};
pub use self::report::{morphology, report_markdown};
pub use self::resource_meter::{ResourceMeter, Resources};
use crate::ik::IkLearnError;
use crate::ik::supervised::LossKind;

/// Errors of the benchmark: those of the learners it runs, named as they name them.
#[derive(Debug, thiserror::Error)]
pub enum BenchmarkError {
    /// A bad setting, or an error of an IK learner.
    #[error(transparent)]
    Ik(#[from] IkLearnError),
    /// The run was stopped (`TrainControl::stop`) between two cells; every finished cell
    /// is in `results.csv`.
    #[error("interrupted: the finished cells are in {out}; continue with --resume")]
    Interrupted {
        /// The run folder.
        out: std::path::PathBuf,
    },
    /// An error of PPO.
    #[error(transparent)]
    Ppo(#[from] Box<crate::ppo::PpoError>),
    /// SAC's.
    #[error(transparent)]
    OffPolicy(#[from] Box<crate::offpolicy::OffPolicyError>),
    /// An error of an env.
    #[error(transparent)]
    Env(#[from] praxis_env::EnvError),
    /// An error of a dataset.
    #[error(transparent)]
    Data(#[from] praxis_data::DataError),
    /// An error writing the run folder.
    #[error(transparent)]
    Report(#[from] praxis_report::ReportError),
}

/// A learner of the comparison.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Learner {
    /// Supervised MLP, the thesis's joint loss, on a plain dataset (§3.1).
    SupervisedJoint,
    /// The same on the energy-efficient dataset (Algorithm 3.1).
    SupervisedEfficient,
    /// Supervised MLP with praxis's task-space loss on a plain dataset.
    SupervisedTask,
    /// Black-box evolution strategy on the network's weights (Algorithm 3.2).
    Es,
    /// Black-box differential evolution, as the thesis ran it.
    De,
    /// PPO with the trial presets' settings (§3.3).
    Ppo,
    /// SAC (off-policy, Stable-Baselines3's defaults) on the same env as PPO: the
    /// thesis's "higher sample efficiency" line.
    Sac,
    /// Cognition learning (seed 000): System 1 the network, System 2 the PSO.
    Cognition,
    /// Cognition learning with numeric IK as System 2 (one reach per episode; the
    /// deliberate solver with the robot's Jacobian, to compare with the swarm).
    CognitionNumeric,
    /// Numeric IK (damped least squares): the non-learned reference.
    Numeric,
}

impl Learner {
    /// Every learner, in the report's order.
    pub const ALL: [Learner; 10] = [
        Learner::SupervisedJoint,
        Learner::SupervisedEfficient,
        Learner::SupervisedTask,
        Learner::Es,
        Learner::De,
        Learner::Ppo,
        Learner::Sac,
        Learner::Cognition,
        Learner::CognitionNumeric,
        Learner::Numeric,
    ];

    /// The learners of the thesis's morphology benchmark (§3.1.5): the supervised network on
    /// each dataset and loss, beside numeric IK.
    pub const SUPERVISED: [Learner; 4] = [
        Learner::SupervisedJoint,
        Learner::SupervisedEfficient,
        Learner::SupervisedTask,
        Learner::Numeric,
    ];

    /// What the learner reads of the robot model besides what it executes (its simulated
    /// reaches, env steps or dataset draws, all counted): the comparison's "model knowledge".
    pub fn model_knowledge(self, budgets: &Budgets) -> &'static str {
        let task_space = budgets.cognition_system1_loss == LossKind::TaskSpace;
        match self {
            Learner::SupervisedJoint
            | Learner::SupervisedEfficient
            | Learner::Es
            | Learner::De
            | Learner::Ppo
            | Learner::Sac => "none",
            Learner::SupervisedTask => "FK and its Jacobian (the task-space loss)",
            Learner::Cognition if task_space => "FK and its Jacobian (System 1's task-space loss)",
            Learner::Cognition => "none",
            Learner::CognitionNumeric if task_space => {
                "FK and its Jacobian (System 1's task-space loss); the Jacobian (System 2, numeric IK)"
            }
            Learner::CognitionNumeric => "the Jacobian (System 2, numeric IK)",
            Learner::Numeric => "the Jacobian (damped least squares)",
        }
    }

    /// The CLI and CSV spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Learner::SupervisedJoint => "supervised-joint",
            Learner::SupervisedEfficient => "supervised-efficient",
            Learner::SupervisedTask => "supervised-task",
            Learner::Es => "es",
            Learner::De => "de",
            Learner::Ppo => "ppo",
            Learner::Sac => "sac",
            Learner::Cognition => "cognition",
            Learner::CognitionNumeric => "cognition-numeric",
            Learner::Numeric => "numeric",
        }
    }
}

/// The Panda's arm joints in the order the morphology grid enables them
/// ([`BenchmarkConfig::morphology`]): the two pitch joints that do not overlap, then the base
/// rotation, then the rest.
pub const DOF_ORDER: [&str; 7] = [
    "SHOULDER",
    "ELBOW",
    "SHOULDER_ROT",
    "WRIST",
    "ELBOW_START_ROT",
    "ELBOW_END_ROT",
    "WRIST_ROT",
];

/// A named set of training budgets.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum BudgetKind {
    /// The whole default grid at small budgets (the README gives its measured time).
    Quick,
    /// The budgets behind the README's tables (hours).
    Paper,
}

/// Every learner's training budget (written to `config.txt`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Budgets {
    /// Draws of the plain dataset (supervised-joint, supervised-task).
    pub samples: u64,
    /// Draws of the energy dataset (the efficient dataset's input).
    pub energy_samples: u64,
    /// ε of Algorithm 3.1 (m).
    pub epsilon: f64,
    /// Supervised epochs (the efficient learner gets as many Adam steps as the plain one).
    pub epochs: usize,
    /// Episodes of the evolution strategy.
    pub es_episodes: usize,
    /// Episodes of differential evolution.
    pub de_episodes: usize,
    /// Population of differential evolution.
    pub de_population: usize,
    /// PPO timesteps.
    pub ppo_timesteps: u64,
    /// SAC timesteps.
    pub sac_timesteps: u64,
    /// Training targets of cognition learning.
    pub cognition_targets: usize,
    /// Most rounds of cognition learning.
    pub cognition_rounds: usize,
    /// Epochs of cognition learning's final fit.
    pub cognition_final_epochs: usize,
    /// System 1's loss in cognition learning: `task-space` (through FK and its Jacobian,
    /// named as model knowledge in `report.md`; the settings of
    /// `ReachCognitionConfig::task_space`) or `joint` (seed 000's, its default settings).
    pub cognition_system1_loss: LossKind,
    /// Epochs of System 1's training through FK on the training targets before the first
    /// reach (`task-space` only).
    pub cognition_pretrain_epochs: usize,
    /// Reached poses whose move energy is metered per cell.
    pub energy_targets: usize,
}

impl Budgets {
    /// The budgets of `kind`.
    pub fn of(kind: BudgetKind) -> Budgets {
        match kind {
            BudgetKind::Quick => Budgets {
                samples: 100_000,
                energy_samples: 5_000,
                epsilon: 0.02,
                epochs: 30,
                es_episodes: 1_000,
                de_episodes: 300,
                de_population: 30,
                ppo_timesteps: 200_000,
                sac_timesteps: 30_000,
                cognition_targets: 2_000,
                cognition_rounds: 1,
                cognition_final_epochs: 100,
                cognition_system1_loss: LossKind::TaskSpace,
                cognition_pretrain_epochs: 200,
                energy_targets: 20,
            },
            BudgetKind::Paper => Budgets {
                samples: 1_000_000,
                energy_samples: 20_000,
                epsilon: 0.02,
                epochs: 50,
                es_episodes: 20_000,
                de_episodes: 2_000,
                de_population: 60,
                ppo_timesteps: 1_000_000,
                sac_timesteps: 200_000,
                cognition_targets: 10_000,
                cognition_rounds: 1,
                cognition_final_epochs: 300,
                cognition_system1_loss: LossKind::TaskSpace,
                cognition_pretrain_epochs: 1_000,
                energy_targets: 100,
            },
        }
    }
}

impl Default for Budgets {
    fn default() -> Self {
        Budgets::of(BudgetKind::Quick)
    }
}

/// The benchmark's settings (`config.txt`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BenchmarkConfig {
    /// The DoF sets, each a list of joint names or aliases, in the order they grow.
    pub dof_sets: Vec<Vec<String>>,
    /// The learners.
    pub learners: Vec<Learner>,
    /// Which budgets (`budgets` holds their values).
    pub budget: BudgetKind,
    /// Every learner's budget.
    pub budgets: Budgets,
    /// Held-out reachable targets per DoF set.
    pub eval_targets: usize,
    /// Seed of the held-out targets (as `ik eval --seed`, so the figures agree).
    pub target_seed: u64,
    /// A learner handles a DoF set when its mean error is at most this (m).
    pub morphology_threshold: f64,
    /// Seed of every learner.
    pub seed: u64,
}

impl Default for BenchmarkConfig {
    fn default() -> Self {
        let set = |names: &[&str]| names.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        BenchmarkConfig {
            dof_sets: vec![
                set(&["SHOULDER"]),
                set(&["SHOULDER", "ELBOW"]),
                set(&["SHOULDER", "ELBOW", "WRIST"]),
                praxis_robot::bundled::PANDA_ARM
                    .iter()
                    .map(|s| s.to_string())
                    .collect(),
            ],
            learners: Learner::ALL.to_vec(),
            budget: BudgetKind::Quick,
            budgets: Budgets::default(),
            eval_targets: 300,
            target_seed: 1,
            morphology_threshold: 0.02,
            seed: 0,
        }
    }
}

impl BenchmarkConfig {
    /// The thesis's morphology benchmark (§3.1.5): the [`Learner::SUPERVISED`] learners on
    /// the DoF sets of [`DOF_ORDER`] growing one joint at a time up to `max_dof` (1…7), the
    /// other settings the defaults'.
    pub fn morphology(max_dof: usize) -> Result<BenchmarkConfig, IkLearnError> {
        Ok(BenchmarkConfig {
            dof_sets: growing_dof_sets(max_dof)?,
            learners: Learner::SUPERVISED.to_vec(),
            ..BenchmarkConfig::default()
        })
    }

    /// Check the settings; the error names the first bad one.
    pub fn check(&self) -> Result<(), IkLearnError> {
        let bad = |field: &'static str, why: &str| {
            Err(IkLearnError::Config {
                field,
                why: why.into(),
            })
        };
        if self.dof_sets.is_empty() || self.dof_sets.iter().any(|s| s.is_empty()) {
            return bad("dof_sets", "needs at least one non-empty DoF set");
        }
        if self.learners.is_empty() {
            return bad("learners", "needs at least one learner");
        }
        if self.eval_targets == 0 {
            return bad("eval_targets", "must be at least 1");
        }
        if !(self.morphology_threshold.is_finite() && self.morphology_threshold > 0.0) {
            return bad(
                "morphology_threshold",
                "must be a positive number of metres",
            );
        }
        let b = &self.budgets;
        for (field, v) in [
            ("budgets.samples", b.samples as usize),
            ("budgets.energy_samples", b.energy_samples as usize),
            ("budgets.epochs", b.epochs),
            ("budgets.es_episodes", b.es_episodes),
            ("budgets.de_episodes", b.de_episodes),
            ("budgets.de_population", b.de_population),
            ("budgets.ppo_timesteps", b.ppo_timesteps as usize),
            ("budgets.sac_timesteps", b.sac_timesteps as usize),
            ("budgets.cognition_targets", b.cognition_targets),
            ("budgets.cognition_rounds", b.cognition_rounds),
        ] {
            if v == 0 {
                return bad(field, "must be at least 1");
            }
        }
        if !(b.epsilon.is_finite() && b.epsilon > 0.0) {
            return bad("budgets.epsilon", "must be a positive number of metres");
        }
        Ok(())
    }

    /// [`BenchmarkConfig::check`], and every DoF set's joints named by `model` (URDF names
    /// or aliases): the whole grid is checked before its folder is made.
    pub fn check_with(&self, model: &RobotModel) -> Result<(), IkLearnError> {
        self.check()?;
        for set in &self.dof_sets {
            praxis_robot::DofMask::from_names(model, set).map_err(|e| IkLearnError::Config {
                field: "dof_sets",
                why: format!("{}: {e}", set.join(",")),
            })?;
        }
        Ok(())
    }

    /// The grid's cells in order: (DoF set index, learner).
    pub fn cells(&self) -> Vec<(usize, Learner)> {
        (0..self.dof_sets.len())
            .flat_map(|d| self.learners.iter().map(move |&l| (d, l)))
            .collect()
    }
}

/// The DoF sets of the morphology grid: the first 1, 2, …, `max_dof` joints of
/// [`DOF_ORDER`].
pub fn growing_dof_sets(max_dof: usize) -> Result<Vec<Vec<String>>, IkLearnError> {
    if max_dof == 0 || max_dof > DOF_ORDER.len() {
        return Err(IkLearnError::Config {
            field: "max_dof",
            why: format!("{max_dof} is not in 1..={}", DOF_ORDER.len()),
        });
    }
    Ok((1..=max_dof)
        .map(|k| DOF_ORDER[..k].iter().map(|s| s.to_string()).collect())
        .collect())
}

/// Run the benchmark into `out` (see the module documentation); `control.mode` says how it
/// takes the folder. Resuming, the rows already in `results.csv` are kept and only the
/// missing cells run (a cell cut short starts again); once `control.stop` is set, the run
/// stops before its next cell with [`BenchmarkError::Interrupted`].
/// `progress(done, total, cell)` is told before each cell, `done` the cells finished
/// (those a resumed run keeps included).
pub fn run(
    config: &BenchmarkConfig,
    model: &RobotModel,
    out: &Path,
    control: TrainControl<'_>,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Vec<CellRow>, BenchmarkError> {
    config.check_with(model)?;
    let resume = control.resuming();
    let run = RunDir::open(out, control.mode)?;
    run.write_config(config)?;
    let results = run.file("results.csv");
    let mut rows: Vec<CellRow> = if resume && results.is_file() {
        praxis_report::read_records(&results)?
    } else {
        Vec::new()
    };
    let cells = config.cells();
    for &(d, learner) in &cells {
        let dof = config.dof_sets[d].join(",");
        if rows
            .iter()
            .any(|r| r.dof == dof && r.learner == learner.as_str())
        {
            continue;
        }
        if control.stopping() {
            RunDir::mark_interrupted(out)?;
            return Err(BenchmarkError::Interrupted {
                out: out.to_owned(),
            });
        }
        let tag = format!("dof{}-{}", d + 1, learner.as_str());
        progress(rows.len(), cells.len(), &tag);
        let dir = run.file(&format!("cells/{tag}"));
        if dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| praxis_report::ReportError::Io {
                path: dir.clone(),
                source: e,
            })?;
        }
        let row = run_cell(config, model, d, learner, &dir)?;
        rows.push(row);
        // The rows in the grid's order, whatever order they were run in.
        rows.sort_by_key(|r| {
            cells
                .iter()
                .position(|&(d, l)| {
                    config.dof_sets[d].join(",") == r.dof && l.as_str() == r.learner
                })
                .unwrap_or(usize::MAX)
        });
        run.write_records("results.csv", &rows)?;
    }
    progress(cells.len(), cells.len(), "report");
    report::write(config, &run, &rows)?;
    run.mark_complete()?;
    Ok(rows)
}
