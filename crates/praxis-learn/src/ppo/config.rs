//! PPO's hyperparameters (one struct: the CLI's flags and `config.txt`) and the thesis's
//! trial presets (Table 3.2).

/// Every hyperparameter of a PPO run. Defaults are the thesis's Table 3.1 where it gives
/// one (learning rate, batch, γ, λ, clip, coefficients, gradient norm, initial log std) and
/// Stable-Baselines3's otherwise.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct PpoConfig {
    /// Environment id (`praxis env list`).
    #[arg(long)]
    pub env: String,
    /// Environment config pairs (`key=value`).
    #[arg(skip)]
    #[serde(with = "praxis_report::config_codec::pairs")]
    pub env_config: Vec<(String, String)>,
    /// Parallel environments.
    #[arg(long)]
    pub num_envs: usize,
    /// Steps per environment per rollout (the rollout is `num_envs × n_steps`).
    #[arg(long)]
    pub n_steps: usize,
    /// Total environment steps.
    #[arg(long)]
    pub total_timesteps: u64,
    /// Adam's learning rate (Table 3.1: 3e-4).
    #[arg(long)]
    pub learning_rate: f64,
    /// How the learning rate changes over the run: `constant`, `linear` (to 0 at the
    /// end, as Stable-Baselines3's `linear_schedule`) or `cosine` (to 0).
    #[arg(long)]
    pub lr_schedule: praxis_nn::LrSchedule,
    /// Minibatch size (Table 3.1: 64).
    #[arg(long)]
    pub batch_size: usize,
    /// Passes over a rollout.
    #[arg(long)]
    pub n_epochs: usize,
    /// Discount γ (Table 3.1: 0.95).
    #[arg(long)]
    pub gamma: f64,
    /// GAE λ (Table 3.1: 0.95).
    #[arg(long)]
    pub gae_lambda: f64,
    /// Clip range ε (Table 3.1: 0.2).
    #[arg(long)]
    pub clip_range: f64,
    /// Value-loss coefficient c1 (Table 3.1: 0.5).
    #[arg(long)]
    pub vf_coef: f64,
    /// Entropy coefficient c2 (Table 3.1: 0.0).
    #[arg(long)]
    pub ent_coef: f64,
    /// Global gradient-norm clip (Table 3.1: 0.5).
    #[arg(long)]
    pub max_grad_norm: f64,
    /// Initial log standard deviation of the policy (Table 3.1: 0.0).
    #[arg(long)]
    pub log_std_init: f64,
    /// Stop an update's epochs once the approximate KL exceeds 1.5 × this (`None`: never).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_kl: Option<f64>,
    /// Hidden layers of the actor and of the critic (thesis §3.3.2.1: 128, 256, 256; tanh).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub hidden: Vec<usize>,
    /// Normalise advantages per minibatch.
    #[arg(long, action = clap::ArgAction::Set)]
    pub normalize_advantage: bool,
    /// Scale observations to [−1, 1] by the observation space's static bounds (the Panda's
    /// joint limits, effort limits and target box; torques of tens of N·m would saturate
    /// tanh). Not Gymnasium's `NormalizeObservation` (running statistics).
    #[arg(long, action = clap::ArgAction::Set)]
    pub scale_observation: bool,
    /// Seed of everything.
    #[arg(long)]
    pub seed: u64,
    /// The preset the config started from (`Preset::as_str`), if any: the run's label in
    /// `rl train`'s output, kept by a resume. Not a hyperparameter.
    #[arg(skip)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
}

impl Default for PpoConfig {
    fn default() -> Self {
        PpoConfig {
            env: "PointReach-v0".into(),
            env_config: Vec::new(),
            num_envs: 4,
            n_steps: 256,
            total_timesteps: 100_000,
            learning_rate: 3e-4,
            lr_schedule: praxis_nn::LrSchedule::Constant,
            batch_size: 64,
            n_epochs: 10,
            gamma: 0.95,
            gae_lambda: 0.95,
            clip_range: 0.2,
            vf_coef: 0.5,
            ent_coef: 0.0,
            max_grad_norm: 0.5,
            log_std_init: 0.0,
            target_kl: None,
            hidden: vec![128, 256, 256],
            normalize_advantage: true,
            scale_observation: true,
            seed: 0,
            preset: None,
        }
    }
}

/// A trial preset: the thesis's Table 3.2 rows, and the smoke-test task.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// `PointReach-v0`, the fast smoke test.
    Point,
    /// Trial 62: all arm DoFs, reward Eq 3.16 (lift with energy penalty).
    T62,
    /// Trial 73: SHOULDER, reward Eq 3.18 (distance with energy penalty).
    T73,
    /// Trial 74: SHOULDER, reward Eq 3.19 (distance).
    T74,
    /// Trial 75: SHOULDER, WRIST, ELBOW, reward Eq 3.19.
    T75,
    /// All seven arm DoFs, reward Eq 3.19, the gripper observed, 16 envs, minibatch 512.
    Arm7,
    /// `PandaReach-v0`, panda-gym's PandaReachDense-v3 (the Stable-Baselines3 comparison).
    Reach,
    /// `Pitch-v0`, seed 000's pitching task (one pitch per episode).
    Pitch,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 8] = [
        Preset::Point,
        Preset::T62,
        Preset::T73,
        Preset::T74,
        Preset::T75,
        Preset::Arm7,
        Preset::Reach,
        Preset::Pitch,
    ];

    /// The CLI spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Preset::Point => "point",
            Preset::T62 => "62",
            Preset::T73 => "73",
            Preset::T74 => "74",
            Preset::T75 => "75",
            Preset::Arm7 => "arm7",
            Preset::Reach => "reach",
            Preset::Pitch => "pitch",
        }
    }

    /// Parse a CLI spelling.
    pub fn parse(s: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.as_str() == s)
    }

    /// The preset's config (velocity control and reachable targets as in the thesis).
    pub fn config(self) -> PpoConfig {
        PpoConfig {
            preset: Some(self.as_str().to_owned()),
            ..self.hyperparameters()
        }
    }

    /// The preset's hyperparameters.
    fn hyperparameters(self) -> PpoConfig {
        let arm = praxis_robot::bundled::PANDA_ARM.join(",");
        let panda = |dof: &str, reward: &str, steps: u64| {
            let pairs = [
                ("dof", dof),
                ("control", "velocity"),
                ("reward", reward),
                ("targets", "reachable"),
            ];
            PpoConfig {
                env: "PandaTargetEnv-v0".into(),
                env_config: pairs
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect(),
                total_timesteps: steps,
                ..PpoConfig::default()
            }
        };
        match self {
            Preset::Point => PpoConfig::default(),
            Preset::T62 => panda(&arm, "lift", 1_000_000),
            Preset::T73 => panda("SHOULDER", "distance-energy", 200_000),
            Preset::T74 => panda("SHOULDER", "distance", 200_000),
            Preset::T75 => panda("SHOULDER,WRIST,ELBOW", "distance", 500_000),
            // Beyond the thesis: all seven arm joints. With Table 3.1's 4 envs and minibatch 64
            // the policy plateaus 0.16-0.30 m from the target (with or without the gripper in
            // the observation, velocity or position actions); 16 envs (4096 steps per update),
            // minibatch 512 and the gripper position and target offset observed reach 95 %.
            Preset::Arm7 => {
                let mut c = panda(&arm, "distance", 2_000_000);
                c.env_config
                    .push(("observe_gripper".to_owned(), "true".to_owned()));
                c.num_envs = 16;
                c.batch_size = 512;
                c
            }
            // Raw observations, as Stable-Baselines3 sees them: positions and the goal are
            // all metres of the same scale, and scaling the end effector by the workspace
            // but the goal by its small box made the difference harder to learn (95 % at
            // ~21 k instead of ~13 k timesteps).
            Preset::Reach => PpoConfig {
                env: "PandaReach-v0".into(),
                total_timesteps: 100_000,
                scale_observation: false,
                ..PpoConfig::default()
            },
            // One pitch per episode: 4 envs × 64 steps = 256 pitches per update.
            Preset::Pitch => PpoConfig {
                env: "Pitch-v0".into(),
                n_steps: 64,
                total_timesteps: 20_000,
                ..PpoConfig::default()
            },
        }
    }
}

impl PpoConfig {
    /// Read a run's `config.txt` (TOML).
    pub fn read(path: &std::path::Path) -> Result<PpoConfig, super::PpoError> {
        Ok(praxis_report::config_codec::read_file(path)?)
    }

    /// Check the values.
    pub fn check(&self) -> Result<(), super::PpoError> {
        let bad = |field: &'static str, why: &str| {
            Err(super::PpoError::Config {
                field,
                why: why.into(),
            })
        };
        if self.num_envs == 0 || self.n_steps == 0 || self.batch_size == 0 || self.n_epochs == 0 {
            return bad("num_envs/n_steps/batch_size/n_epochs", "must be positive");
        }
        if self.total_timesteps == 0 {
            return bad("total_timesteps", "must be positive");
        }
        if !(self.learning_rate > 0.0 && self.learning_rate.is_finite()) {
            return bad("learning_rate", "must be positive");
        }
        if !(0.0..=1.0).contains(&self.gamma) || !(0.0..=1.0).contains(&self.gae_lambda) {
            return bad("gamma/gae_lambda", "must lie in [0, 1]");
        }
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.clip_range) || !positive(self.max_grad_norm) {
            return bad("clip_range/max_grad_norm", "must be positive");
        }
        if self.hidden.is_empty() || self.hidden.contains(&0) {
            return bad("hidden", "needs at least one positive layer size");
        }
        if let Some(why) = praxis_report::config_codec::integer_problem(self.seed) {
            return bad("seed", why);
        }
        Ok(())
    }
}
