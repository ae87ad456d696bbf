//! The settings of cognition learning on the arm (`config.txt`, the CLI's flags).

use super::IkLearnError;
use crate::cognition::System2Config;
use crate::ik::supervised::LossKind;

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
    /// System 1's loss: `joint` (seed 000's: MSE to the joint values of the accepted
    /// reaches) or `task-space` (the squared position error through the robot's FK and its
    /// Jacobian on every training target, plus `anchor_weight` times the joint MSE on the
    /// accepted reaches). `task-space` reads the robot model: the report names it as model
    /// knowledge; every executed command still counts as a reach.
    #[arg(long, value_enum)]
    pub system1_loss: LossKind,
    /// Weight of the joint-space anchor on the accepted reaches in the `task-space` loss.
    #[arg(long)]
    pub anchor_weight: f64,
    /// Weight of the pull towards the rest pose in the `task-space` loss (per normalised
    /// joint offset squared, as supervised IK's `rest_weight`).
    #[arg(long)]
    pub rest_weight: f64,
    /// Epochs of System 1's training on the training targets through FK before the first
    /// reach (`task-space` only; it executes nothing, so it spends no reach).
    #[arg(long)]
    pub pretrain_epochs: usize,
    /// System 2 episodes between retrains of System 1 (1: after every correction, as
    /// seed 000; larger values batch the corrections of a round with thousands of targets).
    /// The corrections still waiting at the end of the loop join System 1 in the final fit.
    #[arg(long)]
    pub retrain_every: usize,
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
            system1_loss: LossKind::Joint,
            anchor_weight: 1.0,
            rest_weight: 1e-3,
            pretrain_epochs: 0,
            retrain_every: 1,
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
    /// The settings that hold on all seven joints (docs/cognition.md, "Seven joints"):
    /// System 1 the supervised task-space learner's network (256-128 ReLU, Adam 1e-3, batch
    /// 256) trained in task space on 10 000 training targets for 1 000 epochs before the
    /// first reach, one round over the targets, corrections batched 100 to a retrain, and
    /// the swarm warm-started tight around System 1's proposal and stopped early.
    pub fn task_space() -> ReachCognitionConfig {
        ReachCognitionConfig {
            hidden: vec![256, 128],
            targets: 10_000,
            system1_loss: LossKind::TaskSpace,
            pretrain_epochs: 1_000,
            retrain_every: 100,
            retrain_epochs: 10,
            final_epochs: 300,
            learning_rate: 1e-3,
            batch: 256,
            max_rounds: 1,
            pso_iterations: 20,
            pso_stall: 5,
            spread: 0.02,
            ..ReachCognitionConfig::default()
        }
    }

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
            ("retrain_every", self.retrain_every),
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
            ("anchor_weight", self.anchor_weight),
            ("rest_weight", self.rest_weight),
        ])
        .or_else(|p| bad(p.field, p.why))?;
        if self.pretrain_epochs > 0 && self.system1_loss != LossKind::TaskSpace {
            return bad(
                "pretrain_epochs",
                "needs system1_loss = task-space (the joint loss has no data before the first reach)",
            );
        }
        if self.hidden.is_empty() || self.hidden.contains(&0) {
            return bad("hidden", "needs at least one positive layer size");
        }
        if let Some(why) = praxis_report::config_codec::integer_problem(self.seed) {
            return bad("seed", why);
        }
        Ok(())
    }

    /// What of the robot model the run reads besides executing reaches (the comparison's
    /// "model knowledge"), in words.
    pub fn model_knowledge(&self) -> &'static str {
        match (self.system1_loss, self.system2) {
            (LossKind::Joint, System2Kind::Pso) => {
                "none (every update comes from executed reaches)"
            }
            (LossKind::Joint, System2Kind::Numeric) => "System 2: the Jacobian (numeric IK)",
            (LossKind::TaskSpace, System2Kind::Pso) => "System 1's loss: FK and its Jacobian",
            (LossKind::TaskSpace, System2Kind::Numeric) => {
                "System 1's loss: FK and its Jacobian; System 2: the Jacobian (numeric IK)"
            }
        }
    }

    pub(super) fn system2(&self) -> System2Config {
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
