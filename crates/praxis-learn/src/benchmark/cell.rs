//! One cell of the benchmark: one learner trained for one DoF set, its commands for the
//! held-out targets executed and metered the same way as every other cell's.

use std::path::Path;
use std::time::Instant;

use praxis_data::{Dataset, EnergyConfig, EnergySim, GeneratorBuilder, efficient};
use praxis_robot::RobotModel;

use super::{BenchmarkConfig, BenchmarkError, Learner, ResourceMeter, Resources};
use crate::RunMode;
use crate::blackbox::{self, BlackboxConfig, OptimizerKind};
use crate::ik::supervised::{self, LossKind, Schedule, SupervisedConfig};
use crate::ik::{Accuracy, IkController, PoseErrors, cognition, numeric_ik, sample_targets};
use crate::ppo::{self, ActorCritic, Preset};

/// One row of `results.csv`: a learner on a DoF set.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CellRow {
    /// The DoF set (joint names as given, comma-separated).
    pub dof: String,
    /// Its size.
    pub dof_count: usize,
    /// The learner.
    pub learner: String,
    /// Held-out targets.
    pub targets: usize,
    /// Eq 3.1: mean squared distance (m²).
    pub mse_m2: f64,
    /// Mean distance (mm).
    pub mean_mm: f64,
    /// Median distance (mm).
    pub median_mm: f64,
    /// 95th percentile distance (mm).
    pub p95_mm: f64,
    /// Fraction within 1 cm, collision-free.
    pub success_1cm: f64,
    /// Fraction within 5 cm, collision-free.
    pub success_5cm: f64,
    /// Fraction of commanded poses that collide.
    pub crash_rate: f64,
    /// Training wall time (s).
    pub train_wall_s: f64,
    /// Training CPU time, every thread (s).
    pub train_cpu_s: f64,
    /// Peak resident memory while training (MB).
    pub peak_rss_mb: f64,
    /// Dataset samples trained on (0 where none).
    pub dataset_samples: u64,
    /// Forward-kinematics evaluations of training (dataset draws, objective poses, reaches).
    pub fk_evaluations: u64,
    /// Simulated env steps of training (PPO).
    pub env_steps: u64,
    /// Simulated reaches of training (cognition learning).
    pub reaches: u64,
    /// Trained parameters (0 for numeric IK).
    pub parameters: usize,
    /// Inference time per target (µs): a batched forward pass, a policy episode, or a solve.
    pub inference_us: f64,
    /// Mean energy of the move from rest to the reached pose (J, Eq 3.9), over the first
    /// `energy_targets` targets, by the energy dataset's dynamic simulation.
    pub energy_j: f64,
    /// Fraction of those moves that settled in time.
    pub energy_settled: f64,
}

/// What training a learner produced, before its poses are scored.
struct Trained {
    poses: Vec<Vec<f64>>,
    resources: Resources,
    dataset_samples: u64,
    fk_evaluations: u64,
    env_steps: u64,
    reaches: u64,
    parameters: usize,
    inference_us: f64,
}

/// Train `learner` for DoF set `d` in `dir` and score it on the held-out targets.
pub fn run_cell(
    config: &BenchmarkConfig,
    model: &RobotModel,
    d: usize,
    learner: Learner,
    dir: &Path,
) -> Result<CellRow, BenchmarkError> {
    let dof = &config.dof_sets[d];
    let probe = IkController::new(model, dof, &[1], 0)?;
    let targets = sample_targets(&probe, config.eval_targets, config.target_seed)?;
    std::fs::create_dir_all(dir).map_err(|e| praxis_report::ReportError::Io {
        path: dir.to_owned(),
        source: e,
    })?;
    // The held-out targets beside the cell's outputs (`rl eval --targets` reads them).
    let rows: Vec<TargetRow> = targets
        .iter()
        .map(|t| TargetRow {
            x: t[0],
            y: t[1],
            z: t[2],
        })
        .collect();
    praxis_report::write_records(&dir.join("targets.csv"), &rows)?;
    let t = train(config, model, dof, learner, dir, &targets)?;
    let errors = PoseErrors::new(&probe)?.of_poses(&probe, &t.poses, &targets);
    let acc = Accuracy::from_errors(&errors);
    let within = |m: f64| {
        errors.iter().filter(|(e, c)| !c && *e <= m).count() as f64 / errors.len().max(1) as f64
    };
    // One energy meter for every learner.
    let mut meter = EnergySim::new(model, probe.mask().clone(), EnergyConfig::default())?;
    let (mut energy, mut settled, mut metered) = (0.0, 0, 0);
    for q in t.poses.iter().take(config.budgets.energy_targets) {
        let reduced = probe.mask().reduce(q);
        let (e, ok) = meter.energy(&reduced)?;
        energy += e;
        settled += usize::from(ok);
        metered += 1;
    }
    Ok(CellRow {
        dof: dof.join(","),
        dof_count: probe.mask().count(),
        learner: learner.as_str().into(),
        targets: targets.len(),
        mse_m2: acc.mse,
        mean_mm: 1e3 * acc.mean_error,
        median_mm: 1e3 * acc.median_error,
        p95_mm: 1e3 * acc.p95_error,
        success_1cm: within(0.01),
        success_5cm: within(0.05),
        crash_rate: acc.crash_rate,
        train_wall_s: t.resources.wall_seconds,
        train_cpu_s: t.resources.cpu_seconds,
        peak_rss_mb: t.resources.peak_rss_mb,
        dataset_samples: t.dataset_samples,
        fk_evaluations: t.fk_evaluations,
        env_steps: t.env_steps,
        reaches: t.reaches,
        parameters: t.parameters,
        inference_us: t.inference_us,
        energy_j: energy / metered.max(1) as f64,
        energy_settled: settled as f64 / metered.max(1) as f64,
    })
}

/// What training consumed, beside its resources.
#[derive(Default)]
struct Consumed {
    dataset_samples: u64,
    fk_evaluations: u64,
    reaches: u64,
}

/// The cell of a learner that trained an IK controller into `run/model`: its poses for
/// `targets` (one batched forward pass, timed per target) and its parameters.
fn controller_cell(
    model: &RobotModel,
    dir: &Path,
    targets: &[[f64; 3]],
    resources: Resources,
    consumed: Consumed,
) -> Result<Trained, BenchmarkError> {
    let c = IkController::load(model, &dir.join("run/model"))?;
    let start = Instant::now();
    let poses = c.solve_batch(targets);
    let us = 1e6 * start.elapsed().as_secs_f64() / targets.len().max(1) as f64;
    Ok(Trained {
        poses,
        resources,
        dataset_samples: consumed.dataset_samples,
        fk_evaluations: consumed.fk_evaluations,
        env_steps: 0,
        reaches: consumed.reaches,
        parameters: c.net.num_params(),
        inference_us: us,
    })
}

/// The thesis's supervised learner (joint loss, sigmoid 256-128, plateau rule): `SupervisedConfig`'s
/// defaults.
fn joint_learner() -> SupervisedConfig {
    SupervisedConfig::default()
}

/// praxis's task-space learner: ReLU 256-128 with a cosine schedule.
fn task_learner() -> SupervisedConfig {
    SupervisedConfig {
        loss: LossKind::TaskSpace,
        activation: praxis_nn::Activation::Relu,
        schedule: Schedule::Cosine,
        learning_rate: 1e-3,
        batch: 256,
        ..SupervisedConfig::default()
    }
}

fn train(
    config: &BenchmarkConfig,
    model: &RobotModel,
    dof: &[String],
    learner: Learner,
    dir: &Path,
    targets: &[[f64; 3]],
) -> Result<Trained, BenchmarkError> {
    let b = &config.budgets;
    let seed = config.seed;
    let plain_dataset = || -> Result<(Dataset, u64), BenchmarkError> {
        let path = dir.join("dataset.h5");
        let r = GeneratorBuilder::new(model)
            .dof(dof)
            .samples(b.samples)
            .seed(seed)
            .build()?
            .run(&path, |_| {})?;
        Ok((Dataset::read(&path)?, r.drawn))
    };
    let supervised_cell = |cfg: SupervisedConfig,
                           data: &Dataset,
                           drawn: u64,
                           meter: ResourceMeter|
     -> Result<Trained, BenchmarkError> {
        let path = dir.join("dataset.h5");
        supervised::train(&cfg, model, data, &path, &dir.join("run"), |_, _, _| {})?;
        let consumed = Consumed {
            dataset_samples: data.len() as u64,
            fk_evaluations: drawn,
            reaches: 0,
        };
        controller_cell(model, dir, targets, meter.stop(), consumed)
    };
    match learner {
        Learner::SupervisedJoint | Learner::SupervisedTask => {
            let meter = ResourceMeter::start();
            let (data, drawn) = plain_dataset()?;
            let base = if learner == Learner::SupervisedJoint {
                joint_learner()
            } else {
                task_learner()
            };
            let cfg = SupervisedConfig {
                epochs: b.epochs,
                seed,
                eval_targets: 1,
                ..base
            };
            supervised_cell(cfg, &data, drawn, meter)
        }
        Learner::SupervisedEfficient => {
            let meter = ResourceMeter::start();
            let energy_path = dir.join("energy.h5");
            let r = GeneratorBuilder::new(model)
                .dof(dof)
                .samples(b.energy_samples)
                .chunk(64)
                .seed(seed.wrapping_add(crate::salts::ENERGY_DATASET))
                .energy(Some(EnergyConfig::default()))
                .build()?
                .run(&energy_path, |_| {})?;
            let (eff, _) = efficient(&Dataset::read(&energy_path)?, b.epsilon, seed)?;
            let path = dir.join("dataset.h5");
            eff.write(&path)?;
            // As many Adam steps as the plain learner (at most 100× the epochs).
            let cfg = joint_learner();
            let steps = |n: u64| (n as usize * 9 / 10).div_ceil(cfg.batch.max(1)).max(1);
            let epochs = (b.epochs * steps(b.samples) / steps(eff.len() as u64))
                .clamp(b.epochs, 100 * b.epochs);
            let cfg = SupervisedConfig {
                epochs,
                seed,
                eval_targets: 1,
                ..cfg
            };
            supervised_cell(cfg, &eff, r.drawn, meter)
        }
        Learner::Es | Learner::De => {
            let cfg = BlackboxConfig {
                optimizer: if learner == Learner::Es {
                    OptimizerKind::Es
                } else {
                    OptimizerKind::De
                },
                dof: dof.to_vec(),
                episodes: if learner == Learner::Es {
                    b.es_episodes
                } else {
                    b.de_episodes
                },
                population: (learner == Learner::De).then_some(b.de_population),
                eval_targets: 1,
                seed,
                ..BlackboxConfig::default()
            };
            let meter = ResourceMeter::start();
            let report = blackbox::train(
                &cfg,
                &praxis_robot::RobotLoader::new(),
                &dir.join("run"),
                |_, _, _| {},
            )?;
            let consumed = Consumed {
                fk_evaluations: (report.evaluations * cfg.targets_per_episode) as u64,
                ..Consumed::default()
            };
            controller_cell(model, dir, targets, meter.stop(), consumed)
        }
        Learner::Cognition | Learner::CognitionNumeric => {
            let task_space = b.cognition_system1_loss == LossKind::TaskSpace;
            let base = if task_space {
                cognition::ReachCognitionConfig::task_space()
            } else {
                cognition::ReachCognitionConfig::default()
            };
            let cfg = cognition::ReachCognitionConfig {
                system2: if learner == Learner::CognitionNumeric {
                    cognition::System2Kind::Numeric
                } else {
                    cognition::System2Kind::Pso
                },
                dof: dof.to_vec(),
                targets: b.cognition_targets,
                max_rounds: b.cognition_rounds,
                final_epochs: b.cognition_final_epochs,
                system1_loss: b.cognition_system1_loss,
                pretrain_epochs: if task_space {
                    b.cognition_pretrain_epochs
                } else {
                    0
                },
                eval_targets: 1,
                random_baseline: false,
                seed,
                ..base
            };
            let meter = ResourceMeter::start();
            let report =
                cognition::train(&cfg, model, &dir.join("run"), RunMode::New, &mut |_| {})?;
            let consumed = Consumed {
                dataset_samples: report.samples as u64,
                fk_evaluations: report.reaches,
                reaches: report.reaches,
            };
            controller_cell(model, dir, targets, meter.stop(), consumed)
        }
        Learner::Numeric => {
            let probe = IkController::new(model, dof, &[1], 0)?;
            let meter = ResourceMeter::start();
            let n = numeric_ik(&probe, targets, seed)?;
            let resources = meter.stop();
            Ok(Trained {
                poses: n.poses,
                resources: Resources {
                    // Nothing is trained: the solve is inference.
                    wall_seconds: 0.0,
                    cpu_seconds: 0.0,
                    peak_rss_mb: resources.peak_rss_mb,
                },
                dataset_samples: 0,
                fk_evaluations: 0,
                env_steps: 0,
                reaches: 0,
                parameters: 0,
                inference_us: 1e3 * n.ms_per_query,
            })
        }
        Learner::Sac => sac_cell(dof, b, seed, dir, targets),
        Learner::Ppo => {
            // Trial 75's settings (the thesis's multi-DoF trial) on this DoF set.
            let mut cfg = Preset::T75.config();
            for (k, v) in &mut cfg.env_config {
                if k == "dof" {
                    *v = dof.join(",");
                }
            }
            cfg.total_timesteps = b.ppo_timesteps;
            cfg.seed = seed;
            let meter = ResourceMeter::start();
            let report = ppo::train(&cfg, &dir.join("run"), false, |_| {}).map_err(Box::new)?;
            let resources = meter.stop();
            let (cfg, ac) = ActorCritic::load_run(&dir.join("run")).map_err(Box::new)?;
            let start = Instant::now();
            let space = praxis_env::make(&cfg.env, &cfg.env_config)?
                .action_space()
                .clone();
            let mut ws = praxis_nn::Workspace::default();
            let act = |obs: &[f64]| space.clip(&ac.means(&ac.encode(obs), &mut ws));
            let poses = final_poses(&cfg.env, &cfg.env_config, act, targets, seed)?;
            let us = 1e6 * start.elapsed().as_secs_f64() / targets.len().max(1) as f64;
            Ok(Trained {
                poses,
                resources,
                dataset_samples: 0,
                fk_evaluations: 0,
                env_steps: report.timesteps,
                reaches: 0,
                parameters: ac.actor.num_params() + ac.critic.num_params(),
                inference_us: us,
            })
        }
    }
}

/// The SAC cell: PPO's env (trial 75's settings on this DoF set) and γ (Table 3.1's
/// 0.95), Stable-Baselines3's SAC otherwise, with running observation normalisation (the
/// observation holds torques of tens of N·m, which PPO scales by the space's bounds).
fn sac_cell(
    dof: &[String],
    b: &super::Budgets,
    seed: u64,
    dir: &Path,
    targets: &[[f64; 3]],
) -> Result<Trained, BenchmarkError> {
    use crate::offpolicy::{Algo, OffPolicyConfig, OffPolicyPolicy};
    let mut env_config = Preset::T75.config().env_config;
    for (k, v) in &mut env_config {
        if k == "dof" {
            *v = dof.join(",");
        }
    }
    let cfg = OffPolicyConfig {
        algo: Algo::Sac,
        env: Preset::T75.config().env,
        env_config,
        total_timesteps: b.sac_timesteps,
        buffer_size: (b.sac_timesteps as usize).max(256),
        gamma: 0.95,
        normalize: true,
        seed,
        ..OffPolicyConfig::default()
    };
    let meter = ResourceMeter::start();
    let report =
        crate::offpolicy::train(&cfg, &dir.join("run"), false, |_| {}).map_err(Box::new)?;
    let resources = meter.stop();
    let policy = OffPolicyPolicy::load(&dir.join("run")).map_err(Box::new)?;
    let start = Instant::now();
    let mut ws = praxis_nn::Workspace::default();
    let act = |obs: &[f64]| policy.act(obs, &mut ws);
    let poses = final_poses(&cfg.env, &cfg.env_config, act, targets, seed)?;
    let us = 1e6 * start.elapsed().as_secs_f64() / targets.len().max(1) as f64;
    Ok(Trained {
        poses,
        resources,
        dataset_samples: 0,
        fk_evaluations: 0,
        env_steps: report.timesteps,
        reaches: 0,
        parameters: policy.actor.num_params(),
        inference_us: us,
    })
}

/// One held-out target (`targets.csv` of a cell).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct TargetRow {
    x: f64,
    y: f64,
    z: f64,
}

/// The final full joint vector of one deterministic episode per target (the env's
/// `info["joints"]` at its last step), `act` the policy.
fn final_poses(
    env_id: &str,
    env_config: &[(String, String)],
    mut act: impl FnMut(&[f64]) -> Vec<f64>,
    targets: &[[f64; 3]],
    seed: u64,
) -> Result<Vec<Vec<f64>>, BenchmarkError> {
    let mut env = praxis_env::make(env_id, env_config)?;
    let mut poses = Vec::with_capacity(targets.len());
    for (k, t) in targets.iter().enumerate() {
        let options = praxis_env::ResetOptions {
            target: Some(*t),
            ..Default::default()
        };
        let (mut obs, _) = env.reset(Some(seed.wrapping_add(k as u64)), &options)?;
        loop {
            let s = env.step(&act(&obs))?;
            obs = s.obs;
            if s.terminated || s.truncated {
                let q = s
                    .info
                    .get_vector("joints")
                    .map(<[f64]>::to_vec)
                    .ok_or_else(|| {
                        BenchmarkError::Ik(crate::ik::IkLearnError::Config {
                            field: "env",
                            why: format!("{env_id} reports no info[\"joints\"]"),
                        })
                    })?;
                poses.push(q);
                break;
            }
        }
    }
    Ok(poses)
}
