//! Cognition learning on the arm (seed 000 §V: "the automated training of mechanical arms
//! in factories"), on the loop the pitching game uses ([`crate::cognition`]): System 1 is
//! the IK network (target → joints); a reach is one reset-based simulation of a commanded
//! pose (FK of the end effector and the collision check, as the thesis's); a miss (farther
//! than `accept_distance`, or a collision) hands the target to System 2, the inertia-weight
//! PSO over the enabled joints started around System 1's proposal; its accepted correction
//! joins System 1's data, labelled with where the hand went; System 1 is retrained, and
//! rounds repeat until System 1 alone reaches every training target.
//!
//! Every reach is counted. The run reports the held-out accuracy of System 1 after each
//! retrain against the reaches spent so far, and that of the same network trained the same
//! way on a random dataset of as many samples as cognition learning spent reaches.

use std::path::Path;
use std::time::Instant;

use praxis_nn::Activation;
use praxis_report::{RunDir, RunMode, Series, line_plot};
use praxis_robot::{CollisionChecker, KinematicTree, RobotModel};

use super::supervised::LossKind;
use super::{Accuracy, IkController, IkLearnError, OutputMap, TargetStream, evaluate};
use crate::cognition::learn;

mod config;
mod task;

pub use self::config::{ReachCognitionConfig, System2Kind};
pub use self::task::{FitPlan, fit};
use self::task::{ReachTask, success_rate};

/// One training pair of System 1: where the hand went, and the enabled joints' values that
/// took it there.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachSample {
    /// The end effector's position (m).
    pub reached: [f64; 3],
    /// The enabled joints' values (rad or m).
    pub joints: Vec<f64>,
}

/// One row of `curve.csv`: System 1 alone on the held-out targets after a retrain.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CognitionPoint {
    /// Retrains so far (0: the untrained network).
    pub retrain: u64,
    /// Simulated reaches so far.
    pub reaches: u64,
    /// System 1's training samples.
    pub samples: usize,
    /// Mean held-out position error (mm).
    pub mean_error_mm: f64,
    /// Held-out success rate within `accept_distance`, collision-free.
    pub success: f64,
}

/// What a cognition learning run on the arm did.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachCognitionReport {
    /// Simulated reaches (System 1's and System 2's), all of them.
    pub reaches: u64,
    /// System 2 episodes.
    pub episodes: usize,
    /// Rounds run.
    pub rounds: usize,
    /// Whether System 1 alone reached every training target.
    pub completed: bool,
    /// System 1's training samples at the end.
    pub samples: usize,
    /// Wall time of the loop and the final fit (s).
    pub seconds: f64,
    /// System 1 alone on the held-out targets after the final fit.
    pub trained: Accuracy,
    /// Its held-out success rate within `accept_distance`.
    pub trained_success: f64,
    /// The untrained network on the same targets.
    pub untrained: Accuracy,
    /// The same network trained on a random reachable dataset of `reaches` samples (the
    /// same epochs as the final fit), on the same targets, and its held-out success rate
    /// within `accept_distance` (`None`: `random_baseline` was off).
    pub random_data: Option<(Accuracy, f64)>,
    /// System 1 on the held-out targets after each retrain.
    pub curve: Vec<CognitionPoint>,
    /// The reaches spent before System 1 alone first had a held-out mean error within
    /// `target_error` (`None`: it never did).
    pub reaches_to_target: Option<u64>,
    /// `target_error` (m).
    pub target_error: f64,
    /// What of the robot model the run read besides its reaches
    /// ([`ReachCognitionConfig::model_knowledge`]).
    pub model_knowledge: &'static str,
}

/// Run cognition learning on the arm into the run folder `out`: `config.txt`,
/// `curve.csv` (System 1 on the held-out targets after each retrain, against the reaches
/// spent), `error_vs_reaches.svg` (that curve beside the random-data baseline),
/// `accuracy.txt`, `model/` (System 1) and, with `random_baseline`, `random_data_model/`
/// (the baseline).
/// `mode` says how the run takes its folder (new, or replacing the run there: a
/// cognition run is short and has no checkpoint). `progress(reaches)` is told the reaches
/// so far.
pub fn train(
    config: &ReachCognitionConfig,
    model: &RobotModel,
    out: &Path,
    mode: RunMode,
    progress: &mut dyn FnMut(u64),
) -> Result<ReachCognitionReport, IkLearnError> {
    config.check()?;
    let init = IkController::with_activation(
        model,
        &config.dof,
        &config.hidden,
        Activation::Relu,
        config.seed,
    )?
    .with_output(OutputMap::Tanh);
    if mode.is_resume() {
        return Err(IkLearnError::Config {
            field: "resume",
            why: "a cognition run has no checkpoint to resume from; start it again".into(),
        });
    }
    let run = RunDir::open(out, mode)?;
    run.write_config(config)?;
    let mask = init.mask().clone();
    let targets = TargetStream::new(
        model,
        mask.clone(),
        config.seed.wrapping_add(crate::salts::COGNITION_TARGETS),
    )?
    .take(config.targets)?;
    let held_out = TargetStream::new(
        model,
        mask.clone(),
        config.seed.wrapping_add(crate::salts::HELD_OUT_TARGETS),
    )?
    .take(config.eval_targets)?;
    let ranges = mask
        .indices()
        .iter()
        .map(|&i| model.sampling_range(i))
        .collect();
    let start = Instant::now();
    let checker = CollisionChecker::new(model)?;
    let mut task = ReachTask {
        config,
        controller: init.clone(),
        kinematics: KinematicTree::new(model),
        scratch: checker.scratch(),
        checker,
        ranges,
        data: Vec::new(),
        reaches: 0,
        held_out: &held_out,
        targets: &targets,
        curve: Vec::new(),
    };
    task.score()?;
    if config.pretrain_epochs > 0 {
        // System 1 learns the training targets through FK before it executes anything.
        let plan = FitPlan {
            epochs: config.pretrain_epochs,
            targets: &targets,
            seed: config.seed ^ 0x9E_7A1,
        };
        fit(&mut task.controller, &[], plan, config)?;
        task.score()?;
    }
    let learned = learn(
        &mut task,
        &targets,
        &config.system2(),
        config.max_rounds,
        config.seed,
        progress,
    )?;
    // The final fit: System 1 consolidates its data for as many epochs as the baseline.
    let plan = FitPlan {
        epochs: config.final_epochs,
        targets: &targets,
        seed: config.seed ^ 0xF1_0A1,
    };
    fit(&mut task.controller, &task.data, plan, config)?;
    task.score()?;
    let seconds = start.elapsed().as_secs_f64();
    let trained = evaluate(&task.controller, task.controller.net.params(), &held_out)?;
    let trained_success = success_rate(&task.controller, &held_out, config.accept_distance)?;
    let untrained = evaluate(&init, init.net.params(), &held_out)?;

    task.controller.save(&run.file("model"))?;
    let random_data = if config.random_baseline {
        Some(random_baseline(
            config,
            model,
            &init,
            task.reaches,
            &held_out,
            &run,
        )?)
    } else {
        None
    };
    run.write_records("curve.csv", &task.curve)?;
    let mut series = vec![Series {
        label: "cognition learning: System 1 alone after each retrain".into(),
        points: task
            .curve
            .iter()
            .map(|p| (p.reaches.max(1) as f64, p.mean_error_mm.max(1e-3)))
            .collect(),
    }];
    if let Some((random, _)) = &random_data {
        series.push(Series {
            label: "same network, random dataset of as many samples".into(),
            points: vec![(task.reaches.max(1) as f64, 1e3 * random.mean_error)],
        });
    }
    line_plot(
        &run.file("error_vs_reaches.svg"),
        &format!(
            "cognition learning on the arm (DoF {})",
            config.dof.join(",")
        ),
        "simulated reaches",
        "held-out mean error (mm)",
        &series,
        true,
    )?;
    let report = ReachCognitionReport {
        reaches: task.reaches,
        episodes: learned.episodes.len(),
        rounds: learned.rounds,
        completed: learned.completed,
        samples: task.data.len(),
        seconds,
        trained,
        trained_success,
        untrained,
        random_data,
        reaches_to_target: task
            .curve
            .iter()
            .find(|p| p.mean_error_mm <= 1e3 * config.target_error)
            .map(|p| p.reaches),
        target_error: config.target_error,
        model_knowledge: config.model_knowledge(),
        curve: task.curve,
    };
    praxis_report::write_atomic(&run.file("accuracy.txt"), report.text().as_bytes())?;
    run.mark_complete()?;
    Ok(report)
}

impl ReachCognitionReport {
    /// The report as `accuracy.txt` holds it (and the CLI prints it).
    pub fn text(&self) -> String {
        format!(
            "model_knowledge = {}\nreaches = {}\nsystem2_episodes = {}\nrounds = {}\ncompleted = {}\nsamples = {}\nseconds = {:.3}\n\
             reaches before System 1 alone's held-out mean error was within {:.0} mm: {}\n\
             cognition learning (System 1 alone): {} ; success {:.3}\n\
             random dataset of {} samples: {}\n\
             untrained network: {}\n",
            self.model_knowledge,
            self.reaches,
            self.episodes,
            self.rounds,
            self.completed,
            self.samples,
            self.seconds,
            1e3 * self.target_error,
            self.reaches_to_target
                .map_or("not within this run".to_string(), |n| n.to_string()),
            self.trained,
            self.trained_success,
            self.reaches,
            self.random_data.as_ref().map_or(
                "not trained (random_baseline = false)".to_string(),
                |(a, s)| { format!("{a} ; success {s:.3}") }
            ),
            self.untrained
        )
    }
}

/// The same network as System 1, trained on a random reachable dataset of `samples`
/// samples for `final_epochs`, scored on `held_out`; saved as `random_data_model/`.
fn random_baseline(
    config: &ReachCognitionConfig,
    model: &RobotModel,
    init: &IkController,
    samples: u64,
    held_out: &[[f64; 3]],
    run: &RunDir,
) -> Result<(Accuracy, f64), IkLearnError> {
    let mask = init.mask().clone();
    let mut stream = TargetStream::new(model, mask.clone(), config.seed.wrapping_add(555))?;
    let random: Vec<ReachSample> = stream
        .take_reached(samples as usize)?
        .into_iter()
        .map(|(reached, q)| ReachSample {
            reached,
            joints: mask.indices().iter().map(|&i| q[i]).collect(),
        })
        .collect();
    let mut baseline = init.clone();
    // The task-space loss learns from the random samples' positions alone (as supervised
    // IK's task-space loss does); the joint loss from their joint values.
    let positions: Vec<[f64; 3]> = random.iter().map(|s| s.reached).collect();
    let task_space = config.system1_loss == LossKind::TaskSpace;
    let plan = FitPlan {
        epochs: config.final_epochs,
        targets: &positions,
        seed: config.seed ^ 0xF1_0A1,
    };
    fit(
        &mut baseline,
        if task_space { &[] } else { &random },
        plan,
        config,
    )?;
    let accuracy = evaluate(&baseline, baseline.net.params(), held_out)?;
    let success = success_rate(&baseline, held_out, config.accept_distance)?;
    baseline.save(&run.file("random_data_model"))?;
    Ok((accuracy, success))
}
