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

use praxis_nn::{Activation, Adam};
use praxis_report::{RunDir, RunMode, Series, line_plot};
use praxis_robot::{
    CollisionChecker, IkError, IkSolverBuilder, IkTarget, KinematicTree, RobotModel,
};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::{Accuracy, IkController, IkLearnError, OutputMap, TargetStream, evaluate};
use crate::cognition::{Attempt, Attempts, CognitionTask, Episode, System2Config, Who, learn};

/// Every setting of a cognition learning run on the arm; the CLI's flags and the saved
/// `config.txt`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct ReachCognitionConfig {
    /// Enabled joints (names or aliases); the others stay at the rest pose.
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub dof: Vec<String>,
    /// System 1's hidden layer sizes (ReLU; tanh output inside the joint limits).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub hidden: Vec<usize>,
    /// Training targets (reachable, seeded).
    #[arg(long)]
    pub targets: usize,
    /// Held-out reachable targets System 1 is scored on (another seed).
    #[arg(long)]
    pub eval_targets: usize,
    /// A reach is accepted within this distance of its target, collision-free (m).
    #[arg(long)]
    pub accept_distance: f64,
    /// System 2: `pso` (seed 000's inertia-weight swarm, every particle a simulated reach)
    /// or `numeric` (damped-least-squares IK from System 1's proposal, one reach per
    /// episode: the deliberate solver with the robot's Jacobian, to compare).
    #[arg(long, value_enum)]
    pub system2: System2Kind,
    /// System 2's swarm size.
    #[arg(long)]
    pub particles: usize,
    /// Cognitive coefficient C1 (seed 000: 2).
    #[arg(long)]
    pub c1: f64,
    /// Social coefficient C2 (seed 000: 2).
    #[arg(long)]
    pub c2: f64,
    /// Initial inertia weight ω₀.
    #[arg(long)]
    pub inertia: f64,
    /// Inertia decay per iteration (seed 000 Eq 8: 0.95).
    #[arg(long)]
    pub inertia_decay: f64,
    /// Velocity clamp (fraction of each joint's range).
    #[arg(long)]
    pub max_velocity: f64,
    /// Half-width of the box around System 1's proposal the swarm starts in (fraction of
    /// each joint's range).
    #[arg(long)]
    pub spread: f64,
    /// Growth of `spread` after each System 2 episode that failed on the same target.
    #[arg(long)]
    pub spread_growth: f64,
    /// Most PSO iterations of one System 2 episode.
    #[arg(long)]
    pub pso_iterations: usize,
    /// An episode also stops after this many iterations without a better fitness.
    #[arg(long)]
    pub pso_stall: usize,
    /// Most rounds (each visits every unfinished training target once).
    #[arg(long)]
    pub max_rounds: usize,
    /// Epochs of each retrain of System 1 (warm-started, over all its data).
    #[arg(long)]
    pub retrain_epochs: usize,
    /// Epochs of the final fit of System 1, and of the random-data baseline.
    #[arg(long)]
    pub final_epochs: usize,
    /// Adam learning rate of System 1's training.
    #[arg(long)]
    pub learning_rate: f64,
    /// Minibatch size of System 1's training.
    #[arg(long)]
    pub batch: usize,
    /// Fitness penalty of a colliding reach (m).
    #[arg(long)]
    pub crash_penalty: f64,
    /// The held-out accuracy level reported: the reaches spent before System 1 alone first
    /// had a mean error at most this (m).
    #[arg(long)]
    pub target_error: f64,
    /// Also train the same network on a random reachable dataset of as many samples as
    /// reaches were spent, for `final_epochs`, and report it beside (the baseline of
    /// seed 000's comparison). `praxis benchmark` turns it off: its supervised learners are
    /// the comparison there, and the baseline's training is not cognition learning's cost.
    #[arg(long, action = clap::ArgAction::Set)]
    pub random_baseline: bool,
    /// Seed of everything.
    #[arg(long)]
    pub seed: u64,
}

impl Default for ReachCognitionConfig {
    fn default() -> Self {
        ReachCognitionConfig {
            dof: vec!["SHOULDER".into(), "ELBOW".into()],
            hidden: vec![64, 64],
            targets: 50,
            eval_targets: 500,
            accept_distance: 0.01,
            system2: System2Kind::Pso,
            particles: 10,
            c1: 2.0,
            c2: 2.0,
            inertia: 0.9,
            inertia_decay: 0.95,
            max_velocity: 0.1,
            spread: 0.05,
            spread_growth: 2.0,
            pso_iterations: 60,
            pso_stall: 15,
            max_rounds: 20,
            retrain_epochs: 100,
            final_epochs: 1000,
            learning_rate: 3e-3,
            batch: 32,
            crash_penalty: 1.0,
            target_error: 0.02,
            random_baseline: true,
            seed: 0,
        }
    }
}

impl ReachCognitionConfig {
    /// Check every value; the error names the first bad field.
    pub fn check(&self) -> Result<(), IkLearnError> {
        let bad = |field: &'static str, why: &str| {
            Err(IkLearnError::Config {
                field,
                why: why.into(),
            })
        };
        praxis_report::config_codec::check_at_least_one(&[
            ("targets", self.targets),
            ("eval_targets", self.eval_targets),
            ("particles", self.particles),
            ("pso_iterations", self.pso_iterations),
            ("max_rounds", self.max_rounds),
            ("batch", self.batch),
        ])
        .or_else(|p| bad(p.field, p.why))?;
        praxis_report::config_codec::check_positive(&[
            ("accept_distance", self.accept_distance),
            ("target_error", self.target_error),
            ("inertia_decay", self.inertia_decay),
            ("max_velocity", self.max_velocity),
            ("spread", self.spread),
            ("spread_growth", self.spread_growth),
            ("learning_rate", self.learning_rate),
        ])
        .or_else(|p| bad(p.field, p.why))?;
        praxis_report::config_codec::check_non_negative(&[
            ("c1", self.c1),
            ("c2", self.c2),
            ("inertia", self.inertia),
            ("crash_penalty", self.crash_penalty),
        ])
        .or_else(|p| bad(p.field, p.why))?;
        if self.hidden.is_empty() || self.hidden.contains(&0) {
            return bad("hidden", "needs at least one positive layer size");
        }
        if let Some(why) = praxis_report::config_codec::integer_problem(self.seed) {
            return bad("seed", why);
        }
        Ok(())
    }

    fn system2(&self) -> System2Config {
        System2Config {
            swarm: praxis_optim::PsoConfig {
                particles: self.particles,
                c1: self.c1,
                c2: self.c2,
                inertia: self.inertia,
                inertia_decay: self.inertia_decay,
                max_velocity: self.max_velocity,
                start: None,
                seed: 0,
            },
            iterations: self.pso_iterations,
            stall: self.pso_stall,
        }
    }
}

/// Which System 2 corrects System 1's missed reaches.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum System2Kind {
    /// The inertia-weight PSO of seed 000 (each particle a simulated reach).
    #[default]
    Pso,
    /// Numeric IK (damped least squares with restarts) from System 1's proposal: one
    /// simulated reach per episode, its iterations on the kinematic model.
    Numeric,
}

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
}

/// The arm as cognition learning's task.
struct ReachTask<'a> {
    config: &'a ReachCognitionConfig,
    controller: IkController,
    kinematics: KinematicTree,
    checker: CollisionChecker,
    scratch: praxis_robot::CollisionScratch,
    /// (low, high) of each enabled joint: commands are `[0, 1]` over these.
    ranges: Vec<(f64, f64)>,
    data: Vec<ReachSample>,
    reaches: u64,
    held_out: &'a [[f64; 3]],
    curve: Vec<CognitionPoint>,
}

/// Where a reach went.
struct Reached {
    position: [f64; 3],
    joints: Vec<f64>,
}

impl ReachTask<'_> {
    fn joints_of(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(&self.ranges)
            .map(|(v, (lo, hi))| lo + v.clamp(0.0, 1.0) * (hi - lo))
            .collect()
    }

    fn score(&mut self) -> Result<(), IkLearnError> {
        let acc = evaluate(
            &self.controller,
            self.controller.net.params(),
            self.held_out,
        )?;
        self.curve.push(CognitionPoint {
            retrain: self.curve.len() as u64,
            reaches: self.reaches,
            samples: self.data.len(),
            mean_error_mm: 1e3 * acc.mean_error,
            success: success_rate(&self.controller, self.held_out, self.config.accept_distance)?,
        });
        Ok(())
    }
}

impl ReachTask<'_> {
    /// Numeric IK as System 2: solve from System 1's proposal on the kinematic model, then
    /// execute the solution once (the episode's one simulated reach).
    fn numeric_episode(
        &mut self,
        target: [f64; 3],
        start: &[f64],
        seed: u64,
    ) -> Result<Episode, IkLearnError> {
        let model = self.controller.model();
        let mask = self.controller.mask().clone();
        let mut q0 = model.rest_pose().to_vec();
        mask.expand(&self.joints_of(start), model.rest_pose(), &mut q0)?;
        let mut solver = IkSolverBuilder::new(model)
            .dof_mask(mask.clone())
            .seed(seed)
            .build();
        let goal = IkTarget::Position(nalgebra::Vector3::new(target[0], target[1], target[2]));
        let q = match solver.solve_from(&goal, &q0) {
            Ok(s) => s.q,
            Err(IkError::NotConverged { best, .. }) => best,
            Err(IkError::TargetNotFinite) => {
                return Err(IkLearnError::Config {
                    field: "targets",
                    why: "a target is not finite".into(),
                });
            }
            Err(IkError::Lookup(e)) => return Err(e.into()),
        };
        let x: Vec<f64> = mask
            .indices()
            .iter()
            .zip(&self.ranges)
            .map(|(&i, (lo, hi))| ((q[i] - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect();
        let (a, outcome) = self.attempt(target, &x, Who::System2)?;
        if a.accepted {
            self.remember(&x, &outcome);
        }
        Ok(Episode {
            best_fitness: vec![a.fitness],
            mean_fitness: vec![a.fitness],
            solution: a.accepted.then(|| x.clone()),
            best: x,
            attempts: 1,
        })
    }
}

impl Attempts for ReachTask<'_> {
    type Target = [f64; 3];
    type Outcome = Reached;
    type Error = IkLearnError;

    fn attempt(
        &mut self,
        target: [f64; 3],
        x: &[f64],
        _: Who,
    ) -> Result<(Attempt, Reached), IkLearnError> {
        self.reaches += 1;
        let joints = self.joints_of(x);
        let model = self.controller.model();
        let mut q = model.rest_pose().to_vec();
        self.controller
            .mask()
            .expand(&joints, model.rest_pose(), &mut q)?;
        let mut frames = self.kinematics.frames_buffer();
        let p = self
            .kinematics
            .forward_link(&q, model.end_effector(), &mut frames)?
            .translation;
        let position = [p.x, p.y, p.z];
        let d = ((p.x - target[0]).powi(2) + (p.y - target[1]).powi(2) + (p.z - target[2]).powi(2))
            .sqrt();
        let crashed = !matches!(self.checker.check_with(&q, &mut self.scratch), Ok(None));
        let fitness = -(d + if crashed {
            self.config.crash_penalty
        } else {
            0.0
        });
        let accepted = !crashed && d <= self.config.accept_distance;
        Ok((Attempt { fitness, accepted }, Reached { position, joints }))
    }

    /// The correction joins the data labelled with where the hand went; an earlier sample
    /// that reached within `accept_distance` of it is replaced (the newest posture wins, as
    /// in the pitching game).
    fn remember(&mut self, _: &[f64], r: &Reached) {
        let near = |s: &ReachSample| {
            let d2: f64 = (0..3).map(|k| (s.reached[k] - r.position[k]).powi(2)).sum();
            d2.sqrt() <= self.config.accept_distance
        };
        self.data.retain(|s| !near(s));
        self.data.push(ReachSample {
            reached: r.position,
            joints: r.joints.clone(),
        });
    }
}

impl CognitionTask for ReachTask<'_> {
    fn propose(&mut self, target: [f64; 3]) -> Vec<f64> {
        let q = self.controller.solve(target);
        self.controller
            .mask()
            .indices()
            .iter()
            .zip(&self.ranges)
            .map(|(&i, (lo, hi))| ((q[i] - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect()
    }

    fn spread(&self, _: usize, _: [f64; 3], _: &Reached, failures: u32) -> Vec<f64> {
        let s = (self.config.spread * self.config.spread_growth.powi(failures as i32)).min(0.5);
        vec![s; self.ranges.len()]
    }

    fn own_system2(
        &mut self,
        target: [f64; 3],
        start: &[f64],
        seed: u64,
    ) -> Option<Result<Episode, IkLearnError>> {
        if self.config.system2 != System2Kind::Numeric {
            return None;
        }
        Some(self.numeric_episode(target, start, seed))
    }

    fn retrain(&mut self, retrains: u64) -> Result<(), IkLearnError> {
        fit(
            &mut self.controller,
            &self.data,
            self.config.retrain_epochs,
            self.config,
            self.config.seed.wrapping_add(retrains),
        )?;
        self.score()
    }

    fn attempts(&self) -> u64 {
        self.reaches
    }
}

/// Fit `controller`'s network (from its current weights) to `data` with the thesis's joint
/// loss (MSE of normalised joints), Adam, seeded minibatches.
pub fn fit(
    controller: &mut IkController,
    data: &[ReachSample],
    epochs: usize,
    config: &ReachCognitionConfig,
    seed: u64,
) -> Result<(), IkLearnError> {
    if data.is_empty() || epochs == 0 {
        return Ok(());
    }
    let n = controller.mask().count();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for s in data {
        controller.encode(&s.reached, &mut x);
        controller.label(&s.joints, &mut y);
    }
    let mut net = controller.net.clone();
    let mut adam = Adam::new(net.num_params(), config.learning_rate as f32);
    let mut grads = vec![0.0f32; net.num_params()];
    let mut order: Vec<usize> = (0..data.len()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut bx, mut by) = (Vec::new(), Vec::new());
    for _ in 0..epochs {
        order.shuffle(&mut rng);
        for chunk in order.chunks(config.batch) {
            bx.clear();
            by.clear();
            for &i in chunk {
                bx.extend_from_slice(&x[3 * i..3 * i + 3]);
                by.extend_from_slice(&y[n * i..n * i + n]);
            }
            net.loss_and_gradient(&bx, chunk.len(), 256, &mut grads, |first, out, g| {
                let labels = &by[first * n..first * n + out.len()];
                let mut sum = 0.0;
                for ((gi, &o), &l) in g.iter_mut().zip(out).zip(labels) {
                    let d = o - l;
                    sum += (d * d) as f64;
                    *gi = 2.0 * d / n as f32;
                }
                sum / n as f64
            });
            let scale = 1.0 / chunk.len() as f32;
            grads.iter_mut().for_each(|g| *g *= scale);
            adam.step(net.params_mut(), &grads);
        }
    }
    controller.net.set_params(net.params())?;
    Ok(())
}

/// The held-out success rate: reached within `accept` and collision-free.
fn success_rate(
    controller: &IkController,
    targets: &[[f64; 3]],
    accept: f64,
) -> Result<f64, IkLearnError> {
    let errors =
        super::PoseErrors::new(controller)?.of_params(controller, controller.net.params(), targets);
    let ok = errors.iter().filter(|(d, c)| !c && *d <= accept).count();
    Ok(ok as f64 / targets.len().max(1) as f64)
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
        curve: Vec::new(),
    };
    task.score()?;
    let learned = learn(
        &mut task,
        &targets,
        &config.system2(),
        config.max_rounds,
        config.seed,
        progress,
    )?;
    // The final fit: System 1 consolidates its data for as many epochs as the baseline.
    fit(
        &mut task.controller,
        &task.data,
        config.final_epochs,
        config,
        config.seed ^ 0xF1_0A1,
    )?;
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
            "reaches = {}\nsystem2_episodes = {}\nrounds = {}\ncompleted = {}\nsamples = {}\nseconds = {:.3}\n\
             reaches before System 1 alone's held-out mean error was within {:.0} mm: {}\n\
             cognition learning (System 1 alone): {} ; success {:.3}\n\
             random dataset of {} samples: {}\n\
             untrained network: {}\n",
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
    fit(
        &mut baseline,
        &random,
        config.final_epochs,
        config,
        config.seed ^ 0xF1_0A1,
    )?;
    let accuracy = evaluate(&baseline, baseline.net.params(), held_out)?;
    let success = success_rate(&baseline, held_out, config.accept_distance)?;
    baseline.save(&run.file("random_data_model"))?;
    Ok((accuracy, success))
}
