//! Every hyperparameter of the pitching experiment: the CLI's defaults and the saved
//! `config.txt` (`key = value` lines, readable back with [`PitchConfig::parse`]).

use praxis_env::tasks::pitch::{PitchWorldConfig, Pitcher, TargetSquare};

use super::PitchError;

/// The pitching experiment's configuration (defaults: the paper's values where it gives
/// them).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct PitchConfig {
    /// Who pitches: `humanoid` (seed 000's robot, `Pitch-v0`'s world) or `panda` (the
    /// Panda holding the ball by friction, `PandaPitch-v0`'s world: its motor ranges).
    /// Every key set nowhere takes its pitcher's default ([`PitchConfig::defaults_for`]).
    #[arg(long, value_parser = clap::builder::ValueParser::new(parse_pitcher))]
    pub pitcher: Pitcher,
    /// Seed of everything: actuator noise, network initialisation, PSO, random targets.
    #[arg(long)]
    pub seed: u64,
    /// Actuator noise on each angle, standard deviation (degrees).
    #[arg(long)]
    pub noise_angle_deg: f64,
    /// Actuator noise on the velocity, standard deviation as a fraction of it.
    #[arg(long)]
    pub noise_velocity: f64,
    /// Distance of the square from the robot (m; paper: 1.40).
    #[arg(long)]
    pub distance: f64,
    /// Width and height of the square (m).
    #[arg(long)]
    pub square_size: f64,
    /// Height of the square's bottom edge (m).
    #[arg(long)]
    pub square_bottom: f64,
    /// System 1's hidden layers (paper: 3, 3, 3; the Panda's default: 12, 12).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub hidden: Vec<usize>,
    /// RBM pretraining epochs (paper: 100).
    #[arg(long)]
    pub pretrain_epochs: usize,
    /// RBM learning rate (paper: 0.5).
    #[arg(long)]
    pub pretrain_learning_rate: f64,
    /// Gibbs steps of contrastive divergence (paper: 1).
    #[arg(long)]
    pub cd_k: usize,
    /// Back-propagation learning rate (paper: 0.5).
    #[arg(long)]
    pub finetune_learning_rate: f64,
    /// Back-propagation epochs each time System 1 is retrained.
    #[arg(long)]
    pub finetune_epochs: usize,
    /// PSO particles (paper: 3).
    #[arg(long)]
    pub particles: usize,
    /// PSO C1 (paper: 2).
    #[arg(long)]
    pub c1: f64,
    /// PSO C2 (paper: 2).
    #[arg(long)]
    pub c2: f64,
    /// Initial inertia weight ω₀.
    #[arg(long)]
    pub inertia: f64,
    /// Inertia decay per iteration (paper Eq 8: 0.95).
    #[arg(long)]
    pub inertia_decay: f64,
    /// Half-width of the box around System 1's output the swarm starts in (fraction of
    /// each motor range).
    #[arg(long)]
    pub spread: f64,
    /// Growth of the waist's `spread` after each System 2 episode that failed on the same
    /// target (1: none). Eq 9's waist term rewards a straight waist by more than a near miss
    /// gains, so a swarm around a straight waist can settle on a straight miss; a wider
    /// waist vicinity lets the next episode find the turned hit. Only the waist widens: the
    /// other three parameters are redundant for the height, and keeping them near System 1's
    /// output keeps every correction on the same smooth branch System 1 can learn.
    #[arg(long)]
    pub waist_spread_growth: f64,
    /// Velocity clamp (fraction of each motor range).
    #[arg(long)]
    pub max_velocity: f64,
    /// Most PSO iterations of one System 2 episode.
    #[arg(long)]
    pub pso_iterations: usize,
    /// A System 2 episode also stops after this many iterations without a better fitness.
    #[arg(long)]
    pub pso_stall: usize,
    /// Accuracy threshold for accepting a pitch (square units; paper: 0.015).
    #[arg(long)]
    pub accept_distance: f64,
    /// Training boards (paper: 1, 3, 5, 7, 9).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub training_targets: Vec<u8>,
    /// Most training rounds (each visits every unfinished training target once).
    #[arg(long)]
    pub max_rounds: usize,
    /// Hindsight (not in the paper; as HER relabels goals): every System 2 pitch that
    /// lands on the square also joins System 1's data as the parameters for the place it
    /// landed, not only the accepted corrections. System 1's refits then cost about 2.5 M
    /// sample updates (`finetune_epochs` fewer per sample as the data grows). On by
    /// default for the Panda.
    #[arg(long, num_args = 0..=1, default_missing_value = "true", action = clap::ArgAction::Set)]
    pub hindsight: bool,
    /// With `hindsight`, keep only examples on System 1's branch: a pitch (System 1's or
    /// System 2's) that landed at l with parameters p joins the data when every parameter
    /// of p lies within this distance (of its [0, 1] range) of System 1's answer for l
    /// (0: no such test, System 2's pitches only; the Panda's default: 0.1).
    #[arg(long)]
    pub hindsight_branch: f64,
    /// With `hindsight_branch`, after every refit System 1 also pitches at this many
    /// targets drawn uniformly over the square, each answer perturbed by up to `spread`
    /// per parameter; those that land on the square on its branch join its data (0: none;
    /// the Panda's default: 16). Every such pitch counts.
    #[arg(long)]
    pub explore_pitches: usize,
    /// With `hindsight_branch`, practice after training (not in the paper): System 1 alone
    /// pitches at this many targets drawn uniformly over the square; when fewer than
    /// `practice_hit_rate` of them land within `hit_radius`, those that landed on the
    /// square join its data in place of the examples where they landed, it is refitted,
    /// and it practises again, at most `practice_rounds` times (0: no practice; the
    /// Panda's default: 128). Every practice pitch counts as a training pitch.
    #[arg(long)]
    pub practice_pitches: usize,
    /// Most practice rounds (see `practice_pitches`).
    #[arg(long)]
    pub practice_rounds: usize,
    /// The share of a practice round's pitches within `hit_radius` that ends practice.
    #[arg(long)]
    pub practice_hit_rate: f64,
    /// Hit radius for targets that are not board centres (square units).
    #[arg(long)]
    pub hit_radius: f64,
    /// Random points of the finer test.
    #[arg(long)]
    pub random_points: usize,
    /// Runs of the ANN-vs-DBN learning curves (paper: 10).
    #[arg(long)]
    pub curve_runs: usize,
    /// Epochs of the learning curves (paper: 1500).
    #[arg(long)]
    pub curve_epochs: usize,
    /// Whether to run the comparisons beyond the paper.
    #[arg(long, action = clap::ArgAction::Set)]
    pub baselines: bool,
    /// Most training pitches of the PPO comparison (`Pitch-v0`; 0: skip it).
    #[arg(long)]
    pub ppo_pitches: u64,
    /// Most training pitches of the SAC comparison (`Pitch-v0`; 0: skip it).
    #[arg(long)]
    pub sac_pitches: u64,
}

impl Default for PitchConfig {
    fn default() -> Self {
        PitchConfig {
            pitcher: Pitcher::Humanoid,
            seed: 0,
            noise_angle_deg: 0.1,
            noise_velocity: 0.002,
            distance: 1.40,
            square_size: 0.60,
            square_bottom: 0.35,
            hidden: vec![3, 3, 3],
            pretrain_epochs: 100,
            pretrain_learning_rate: 0.5,
            cd_k: 1,
            finetune_learning_rate: 0.5,
            finetune_epochs: 50000,
            particles: 3,
            c1: 2.0,
            c2: 2.0,
            inertia: 0.9,
            inertia_decay: 0.95,
            spread: 0.05,
            waist_spread_growth: 2.0,
            max_velocity: 0.2,
            pso_iterations: 30,
            pso_stall: 8,
            accept_distance: 0.015,
            training_targets: vec![1, 3, 5, 7, 9],
            max_rounds: 30,
            hindsight: false,
            hindsight_branch: 0.0,
            explore_pitches: 0,
            practice_pitches: 0,
            practice_rounds: 20,
            practice_hit_rate: 0.97,
            hit_radius: 0.1,
            random_points: 100,
            curve_runs: 10,
            curve_epochs: 1500,
            baselines: true,
            ppo_pitches: 8192,
            sac_pitches: 8192,
        }
    }
}

/// The `--pitcher` value.
fn parse_pitcher(s: &str) -> Result<Pitcher, String> {
    s.parse()
}

fn join<T: ToString>(v: &[T]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

impl PitchConfig {
    /// The defaults for `pitcher`. The humanoid's are the paper's ([`PitchConfig::default`]).
    /// The Panda's run the same cognition loop with the options that make it learn the
    /// Panda's more curved, redundant map from few examples (docs/pitching.md): hindsight on
    /// System 1's branch (0.1), a 12-12 System 1, 16 exploration pitches per refit, and
    /// practice after training (rounds of 128 pitches until 99 % land within
    /// `hit_radius`, at most 20 rounds).
    pub fn defaults_for(pitcher: Pitcher) -> PitchConfig {
        match pitcher {
            Pitcher::Humanoid => PitchConfig::default(),
            Pitcher::Panda => PitchConfig {
                pitcher,
                hidden: vec![12, 12],
                hindsight: true,
                hindsight_branch: 0.1,
                explore_pitches: 16,
                practice_pitches: 128,
                practice_rounds: 20,
                practice_hit_rate: 0.99,
                ..PitchConfig::default()
            },
        }
    }

    /// The world these settings describe.
    pub fn world(&self) -> PitchWorldConfig {
        let square = TargetSquare {
            distance: self.distance,
            width: self.square_size,
            height: self.square_size,
            bottom: self.square_bottom,
            ..TargetSquare::default()
        };
        PitchWorldConfig {
            square,
            noise_angle: self.noise_angle_deg.to_radians(),
            noise_velocity: self.noise_velocity,
            seed: self.seed,
            ..PitchWorldConfig::default()
        }
        .for_pitcher(self.pitcher)
    }

    /// Check every value; the error names the first bad one.
    pub fn validate(&self) -> Result<(), PitchError> {
        let bad = |key: &'static str, value: String, why: &str| PitchError::Config {
            key,
            value,
            why: why.into(),
        };
        praxis_report::config_codec::check_positive(&[
            ("pretrain_learning_rate", self.pretrain_learning_rate),
            ("finetune_learning_rate", self.finetune_learning_rate),
            ("accept_distance", self.accept_distance),
            ("hit_radius", self.hit_radius),
            ("distance", self.distance),
            ("square_size", self.square_size),
            ("inertia_decay", self.inertia_decay),
            ("max_velocity", self.max_velocity),
            ("waist_spread_growth", self.waist_spread_growth),
        ])
        .map_err(|p| bad(p.field, p.value, p.why))?;
        praxis_report::config_codec::check_non_negative(&[
            ("noise_angle_deg", self.noise_angle_deg),
            ("noise_velocity", self.noise_velocity),
            ("square_bottom", self.square_bottom),
            ("c1", self.c1),
            ("c2", self.c2),
            ("inertia", self.inertia),
            ("spread", self.spread),
            ("hindsight_branch", self.hindsight_branch),
        ])
        .map_err(|p| bad(p.field, p.value, p.why))?;
        praxis_report::config_codec::check_at_least_one(&[
            ("particles", self.particles),
            ("cd_k", self.cd_k),
            ("pso_iterations", self.pso_iterations),
            ("max_rounds", self.max_rounds),
            ("finetune_epochs", self.finetune_epochs),
            ("curve_epochs", self.curve_epochs),
        ])
        .map_err(|p| bad(p.field, p.value, p.why))?;
        if self.hidden.is_empty() || self.hidden.contains(&0) {
            return Err(bad(
                "hidden",
                join(&self.hidden),
                "needs at least one hidden layer, none of zero width",
            ));
        }
        if self.explore_pitches > 0 && !(self.hindsight && self.hindsight_branch > 0.0) {
            return Err(bad(
                "explore_pitches",
                self.explore_pitches.to_string(),
                "needs hindsight = true and hindsight_branch > 0 (its pitches join System 1's data through them)",
            ));
        }
        if self.practice_pitches > 0 && !(self.hindsight && self.hindsight_branch > 0.0) {
            return Err(bad(
                "practice_pitches",
                self.practice_pitches.to_string(),
                "needs hindsight = true and hindsight_branch > 0 (its pitches join System 1's data through them)",
            ));
        }
        if !(self.practice_hit_rate > 0.0 && self.practice_hit_rate <= 1.0) {
            return Err(bad(
                "practice_hit_rate",
                self.practice_hit_rate.to_string(),
                "must lie in (0, 1]",
            ));
        }
        if self.training_targets.is_empty() {
            return Err(bad(
                "training_targets",
                String::new(),
                "the target list is empty",
            ));
        }
        if let Some(b) = self.training_targets.iter().find(|b| !(1..=9).contains(*b)) {
            return Err(bad(
                "training_targets",
                b.to_string(),
                "boards are numbered 1 to 9",
            ));
        }
        self.world().validate().map_err(PitchError::from)?;
        Ok(())
    }

    /// The config as `config.txt` text (TOML).
    pub fn to_text(&self) -> Result<String, PitchError> {
        Ok(praxis_report::config_codec::to_text(self)?)
    }

    /// Read a config (TOML) over the defaults; `source`
    /// names the text in errors. The result is validated.
    pub fn parse(text: &str, source: &str) -> Result<PitchConfig, PitchError> {
        let c: PitchConfig = praxis_report::config_codec::from_text(text, source)?;
        c.validate()?;
        Ok(c)
    }
}
