//! The off-policy learners' hyperparameters (one struct for SAC, TD3 and TQC: the CLI's
//! flags, the library's config and the run's `config.txt`) and their presets, with where
//! each number comes from.

/// Which off-policy learner.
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
pub enum Algo {
    /// Soft actor-critic (Haarnoja et al. 2018), learned entropy coefficient.
    #[default]
    Sac,
    /// Twin delayed DDPG (Fujimoto et al. 2018).
    Td3,
    /// Truncated quantile critics (Kuznetsov et al. 2020).
    Tqc,
}

impl Algo {
    /// Every learner.
    pub const ALL: [Algo; 3] = [Algo::Sac, Algo::Td3, Algo::Tqc];

    /// The CLI spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Algo::Sac => "sac",
            Algo::Td3 => "td3",
            Algo::Tqc => "tqc",
        }
    }

    /// Parse a CLI spelling.
    pub fn parse(s: &str) -> Option<Algo> {
        Algo::ALL.into_iter().find(|a| a.as_str() == s)
    }
}

/// Every hyperparameter of an off-policy run. Defaults are Stable-Baselines3's SAC
/// (v2.x: `learning_rate` 3e-4, `buffer_size` 1e6, `learning_starts` 100, `batch_size`
/// 256, `tau` 0.005, `gamma` 0.99, `train_freq` 1, `gradient_steps` 1, `ent_coef`
/// "auto", `net_arch` [256, 256]), TD3's noise settings (`policy_delay` 2,
/// `target_policy_noise` 0.2, `target_noise_clip` 0.5; exploration σ 0.1 as CleanRL's
/// `td3_continuous_action.py`) and sb3-contrib's TQC (`n_quantiles` 25,
/// `top_quantiles_to_drop_per_net` 2, `n_critics` 2).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct OffPolicyConfig {
    /// The learner (`--algo`).
    #[arg(skip)]
    pub algo: Algo,
    /// Environment id (`praxis env list`).
    #[arg(long)]
    pub env: String,
    /// Environment config pairs (`key=value`).
    #[arg(skip)]
    #[serde(with = "praxis_report::config_codec::pairs")]
    pub env_config: Vec<(String, String)>,
    /// Parallel environments (each vector step adds one transition per env).
    #[arg(long)]
    pub num_envs: usize,
    /// Total environment steps (over all envs).
    #[arg(long)]
    pub total_timesteps: u64,
    /// Replay buffer capacity in transitions (allocated in full at the start).
    #[arg(long)]
    pub buffer_size: usize,
    /// Environment steps of uniformly random actions before learning starts.
    #[arg(long)]
    pub learning_starts: u64,
    /// Minibatch size of a gradient step.
    #[arg(long)]
    pub batch_size: usize,
    /// Discount γ.
    #[arg(long)]
    pub gamma: f64,
    /// Polyak coefficient τ of the target networks (target ← τ·net + (1 − τ)·target).
    #[arg(long)]
    pub tau: f64,
    /// Adam's learning rate (actor, critics and entropy coefficient).
    #[arg(long)]
    pub learning_rate: f64,
    /// Vector-env steps between training phases.
    #[arg(long)]
    pub train_freq: usize,
    /// Gradient steps per training phase (−1: as many as transitions collected).
    #[arg(long, allow_negative_numbers = true)]
    pub gradient_steps: i64,
    /// Hidden layers of the actor and of each critic (ReLU).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub hidden: Vec<usize>,
    /// Hindsight Experience Replay (future strategy) over a goal-conditioned env.
    #[arg(long, num_args = 0..=1, default_missing_value = "true", action = clap::ArgAction::Set)]
    pub her: bool,
    /// HER's relabelled goals per real one (`n_sampled_goal`, k: k/(k + 1) relabelled).
    #[arg(long)]
    pub n_sampled_goal: usize,
    /// Running normalisation of observations and rewards, as Stable-Baselines3's
    /// `VecNormalize` (RL Zoo's `normalize: true`): the buffer keeps raw values, each
    /// minibatch is normalised with the statistics of the moment.
    #[arg(long, action = clap::ArgAction::Set)]
    pub normalize: bool,
    /// A fixed entropy coefficient α (SAC, TQC); `None`: learned ("auto").
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ent_coef: Option<f64>,
    /// Initial α when learned (SB3's "auto": 1.0).
    #[arg(long)]
    pub ent_coef_init: f64,
    /// The learned α's target entropy; `None`: −(action dimensions).
    #[arg(long, allow_negative_numbers = true)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_entropy: Option<f64>,
    /// Critics (Q networks; TQC: quantile networks). SAC and TD3 take the minimum of them.
    #[arg(long)]
    pub n_critics: usize,
    /// TD3: critic updates per actor and target update.
    #[arg(long)]
    pub policy_delay: usize,
    /// TD3: σ of the target policy smoothing noise.
    #[arg(long)]
    pub target_policy_noise: f64,
    /// TD3: the smoothing noise is clipped to ± this.
    #[arg(long)]
    pub target_noise_clip: f64,
    /// TD3: σ of the Gaussian exploration noise added to the actor's action.
    #[arg(long)]
    pub exploration_noise: f64,
    /// TQC: quantiles per critic.
    #[arg(long)]
    pub n_quantiles: usize,
    /// TQC: the top quantiles dropped per critic from the target.
    #[arg(long)]
    pub top_quantiles_to_drop_per_net: usize,
    /// A metrics row every this many environment steps (and an evaluation, with
    /// `eval_episodes` > 0).
    #[arg(long)]
    pub eval_freq: u64,
    /// Episodes of the deterministic policy per evaluation (0: none).
    #[arg(long)]
    pub eval_episodes: usize,
    /// A checkpoint (networks, optimisers, normaliser and the replay buffer) every this
    /// many environment steps; a multiple of `eval_freq`. The environments start new
    /// episodes at each checkpoint (the running ones end as truncated), so a resumed run
    /// is the uninterrupted one exactly.
    #[arg(long)]
    pub checkpoint_freq: u64,
    /// System 2 guiding the agent (seed 000 §I–II, docs/rl.md): a failed training episode
    /// is run again by an inertia-weight PSO over perturbations of its actions in the
    /// resettable simulator, and a solved one joins a demonstration buffer that every
    /// minibatch draws from. Its env steps count in `total_timesteps`. Needs a
    /// goal-conditioned env.
    #[arg(long, num_args = 0..=1, default_missing_value = "true", action = clap::ArgAction::Set)]
    pub system2: bool,
    /// System 2 searches only while its env steps are at most this share of all env steps.
    #[arg(long)]
    pub system2_share: f64,
    /// Particles of System 2's swarm.
    #[arg(long)]
    pub system2_particles: usize,
    /// Most PSO iterations of a search.
    #[arg(long)]
    pub system2_iterations: usize,
    /// A search also stops after this many iterations without a better fitness.
    #[arg(long)]
    pub system2_stall: usize,
    /// Knots of the action perturbation over the episode (linearly interpolated between).
    #[arg(long)]
    pub system2_knots: usize,
    /// Largest perturbation of a normalised action (the actions stay in [−1, 1]).
    #[arg(long)]
    pub system2_amplitude: f64,
    /// Half-width of the swarm's start around the unperturbed episode, in [0, 1]
    /// coordinates (0.5: the whole range).
    #[arg(long)]
    pub system2_spread: f64,
    /// Weight of the hand's closest approach to the object in System 2's fitness (task
    /// knowledge: the observation starts with the end effector; 0: goal distance alone).
    #[arg(long)]
    pub system2_reach_weight: f64,
    /// Share of each minibatch drawn from System 2's episodes once it holds one.
    #[arg(long)]
    pub system2_batch_fraction: f64,
    /// Capacity of System 2's demonstration buffer (transitions; the oldest go first).
    #[arg(long)]
    pub system2_buffer: usize,
    /// Relabel System 2's episodes with HER as the agent's (false: replay them with the
    /// goal they reached, the desired one; on PandaPush-v3 that learned worse, docs/rl.md).
    #[arg(long, num_args = 0..=1, default_missing_value = "true", action = clap::ArgAction::Set)]
    pub system2_her: bool,
    /// Seed of everything.
    #[arg(long)]
    pub seed: u64,
    /// The preset the config started from, if any: the run's label. Not a hyperparameter.
    #[arg(skip)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
}

impl Default for OffPolicyConfig {
    fn default() -> Self {
        OffPolicyConfig {
            algo: Algo::Sac,
            env: "PointReach-v0".into(),
            env_config: Vec::new(),
            num_envs: 1,
            total_timesteps: 20_000,
            buffer_size: 1_000_000,
            learning_starts: 100,
            batch_size: 256,
            gamma: 0.99,
            tau: 0.005,
            learning_rate: 3e-4,
            train_freq: 1,
            gradient_steps: 1,
            hidden: vec![256, 256],
            her: false,
            n_sampled_goal: 4,
            normalize: false,
            ent_coef: None,
            ent_coef_init: 1.0,
            target_entropy: None,
            n_critics: 2,
            policy_delay: 2,
            target_policy_noise: 0.2,
            target_noise_clip: 0.5,
            exploration_noise: 0.1,
            n_quantiles: 25,
            top_quantiles_to_drop_per_net: 2,
            eval_freq: 2_000,
            eval_episodes: 0,
            checkpoint_freq: 10_000,
            system2: false,
            system2_share: 0.5,
            system2_particles: 8,
            system2_iterations: 6,
            system2_stall: 2,
            system2_knots: 5,
            system2_amplitude: 1.0,
            system2_spread: 0.25,
            system2_reach_weight: 0.5,
            system2_batch_fraction: 0.25,
            system2_buffer: 100_000,
            system2_her: true,
            seed: 0,
            preset: None,
        }
    }
}

/// A preset: the smoke tests and RL Baselines3 Zoo's recipes for the Panda tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OffPolicyPreset {
    /// `PointReach-v0`, the fast smoke test (learns in seconds).
    Point,
    /// `PointGoal-v0` with HER: the goal-conditioned smoke test.
    PointGoal,
    /// `PandaReach-v3` (sparse) with HER: RL Zoo's `hyperparams/tqc.yml` PandaReach recipe.
    Reach,
    /// `PandaPush-v3` (sparse) with HER: RL Zoo's `her-defaults` (FetchPush) recipe.
    Push,
    /// `PandaPush-v3` (sparse) with HER, sized for a 2-core CPU (docs/rl.md).
    PushCpu,
}

impl OffPolicyPreset {
    /// Every preset.
    pub const ALL: [OffPolicyPreset; 5] = [
        OffPolicyPreset::Point,
        OffPolicyPreset::PointGoal,
        OffPolicyPreset::Reach,
        OffPolicyPreset::Push,
        OffPolicyPreset::PushCpu,
    ];

    /// The CLI spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            OffPolicyPreset::Point => "point",
            OffPolicyPreset::PointGoal => "point-goal",
            OffPolicyPreset::Reach => "reach",
            OffPolicyPreset::Push => "push",
            OffPolicyPreset::PushCpu => "push-cpu",
        }
    }

    /// Parse a CLI spelling.
    pub fn parse(s: &str) -> Option<OffPolicyPreset> {
        OffPolicyPreset::ALL.into_iter().find(|p| p.as_str() == s)
    }

    /// The preset's config for learner `algo`.
    pub fn config(self, algo: Algo) -> OffPolicyConfig {
        let base = OffPolicyConfig {
            algo,
            preset: Some(self.as_str().to_owned()),
            ..OffPolicyConfig::default()
        };
        match self {
            // Small nets, a short buffer and an early start: SAC, TD3 and TQC each reach
            // every goal of the deterministic evaluation by about 7 000 steps (the CI smoke tests).
            OffPolicyPreset::Point => OffPolicyConfig {
                total_timesteps: 8_000,
                buffer_size: 20_000,
                learning_starts: 500,
                learning_rate: 1e-3,
                hidden: vec![64, 64],
                eval_freq: 1_000,
                eval_episodes: 10,
                ..base
            },
            OffPolicyPreset::PointGoal => OffPolicyConfig {
                env: "PointGoal-v0".into(),
                her: true,
                gamma: 0.95,
                ..OffPolicyPreset::Point.config(algo)
            }
            .labelled(self),
            // RL Zoo `hyperparams/tqc.yml`, PandaReach-v1 (the zoo's v3 ids take the v1
            // entries): n_timesteps 20000, buffer_size 1e6, ent_coef auto, batch_size 256,
            // gamma 0.95, learning_rate 1e-3, learning_starts 1000, normalize True, HER
            // future with n_sampled_goal 4, net_arch [64, 64], n_critics 1.
            OffPolicyPreset::Reach => OffPolicyConfig {
                env: "PandaReach-v3".into(),
                total_timesteps: 20_000,
                buffer_size: 1_000_000,
                batch_size: 256,
                gamma: 0.95,
                learning_rate: 1e-3,
                learning_starts: 1_000,
                normalize: true,
                her: true,
                n_sampled_goal: 4,
                hidden: vec![64, 64],
                n_critics: 1,
                eval_freq: 1_000,
                eval_episodes: 100,
                ..base
            },
            // RL Zoo `hyperparams/tqc.yml`, `her-defaults` (FetchPush-v1, which PandaPush
            // takes): n_timesteps 1e6, buffer_size 1e6, batch_size 2048, gamma 0.95,
            // learning_rate 1e-3, tau 0.05, HER future with n_sampled_goal 4, net_arch
            // [512, 512, 512], n_critics 2. Sized for a GPU: ~40 GFLOP per update.
            OffPolicyPreset::Push => OffPolicyConfig {
                env: "PandaPush-v3".into(),
                total_timesteps: 1_000_000,
                buffer_size: 1_000_000,
                batch_size: 2048,
                gamma: 0.95,
                learning_rate: 1e-3,
                tau: 0.05,
                her: true,
                n_sampled_goal: 4,
                hidden: vec![512, 512, 512],
                n_critics: 2,
                eval_freq: 10_000,
                eval_episodes: 100,
                checkpoint_freq: 50_000,
                ..base
            },
            // The zoo's Push recipe sized for 2 cores (docs/rl.md, "Push on a CPU"): its
            // [512]×3 nets and batch 2048 cost 256 ms per gradient step here (51 h for 1 M
            // steps); [256]×3 and batch 256 cost 10.5 ms. Four envs with one gradient step
            // per vector step (an update-to-data ratio of 0.25, as the HER paper's 0.4 is of
            // that order), observations normalised as the HER paper's, learning after 1000
            // steps; the zoo's γ 0.95, τ 0.05, lr 1e-3, HER future k = 4 and 2 critics.
            OffPolicyPreset::PushCpu => OffPolicyConfig {
                num_envs: 4,
                total_timesteps: 200_000,
                hidden: vec![256, 256, 256],
                batch_size: 256,
                learning_starts: 1_000,
                normalize: true,
                eval_freq: 20_000,
                eval_episodes: 50,
                checkpoint_freq: 100_000,
                ..OffPolicyPreset::Push.config(algo)
            }
            .labelled(self),
        }
    }
}

impl OffPolicyConfig {
    fn labelled(mut self, p: OffPolicyPreset) -> OffPolicyConfig {
        self.preset = Some(p.as_str().to_owned());
        self
    }

    /// Read a run's `config.txt` (TOML).
    pub fn read(path: &std::path::Path) -> Result<OffPolicyConfig, super::OffPolicyError> {
        Ok(praxis_report::config_codec::read_file(path)?)
    }

    /// The learned α's target entropy for `act_dim` action dimensions.
    pub fn target_entropy_for(&self, act_dim: usize) -> f64 {
        self.target_entropy.unwrap_or(-(act_dim as f64))
    }

    /// Gradient steps of one training phase.
    pub fn gradient_steps_per_phase(&self) -> usize {
        if self.gradient_steps < 0 {
            self.train_freq * self.num_envs
        } else {
            self.gradient_steps as usize
        }
    }

    /// Check the values; an error names the setting.
    pub fn check(&self) -> Result<(), super::OffPolicyError> {
        let bad = |key: &'static str, why: String| Err(super::OffPolicyError::Config { key, why });
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if self.num_envs == 0 {
            return bad("num_envs", "must be positive".into());
        }
        if self.total_timesteps == 0 {
            return bad("total_timesteps", "must be positive".into());
        }
        if self.batch_size == 0 {
            return bad("batch_size", "must be positive".into());
        }
        if self.buffer_size < self.batch_size {
            return bad(
                "buffer_size",
                format!(
                    "{} is smaller than batch_size {}",
                    self.buffer_size, self.batch_size
                ),
            );
        }
        if self.buffer_size < self.num_envs {
            return bad(
                "buffer_size",
                format!(
                    "{} cannot hold one step of {} envs",
                    self.buffer_size, self.num_envs
                ),
            );
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return bad("gamma", format!("{} is not in [0, 1]", self.gamma));
        }
        if !(self.tau > 0.0 && self.tau <= 1.0) {
            return bad("tau", format!("{} is not in (0, 1]", self.tau));
        }
        if !positive(self.learning_rate) {
            return bad(
                "learning_rate",
                format!("{} is not positive", self.learning_rate),
            );
        }
        if self.train_freq == 0 {
            return bad("train_freq", "must be positive".into());
        }
        if self.gradient_steps == 0 || self.gradient_steps < -1 {
            return bad(
                "gradient_steps",
                format!("{} is neither positive nor −1", self.gradient_steps),
            );
        }
        if self.hidden.is_empty() || self.hidden.contains(&0) {
            return bad("hidden", "needs at least one positive layer size".into());
        }
        if self.her && self.n_sampled_goal == 0 {
            return bad(
                "n_sampled_goal",
                "HER needs at least one relabelled goal".into(),
            );
        }
        if let Some(a) = self.ent_coef
            && !(a.is_finite() && a >= 0.0)
        {
            return bad("ent_coef", format!("{a} is not a non-negative number"));
        }
        if !positive(self.ent_coef_init) {
            return bad(
                "ent_coef_init",
                format!("{} is not positive", self.ent_coef_init),
            );
        }
        if let Some(h) = self.target_entropy
            && !h.is_finite()
        {
            return bad("target_entropy", "must be finite".into());
        }
        if self.n_critics == 0 {
            return bad("n_critics", "needs at least one critic".into());
        }
        if self.policy_delay == 0 {
            return bad("policy_delay", "must be positive".into());
        }
        for (key, v) in [
            ("target_policy_noise", self.target_policy_noise),
            ("target_noise_clip", self.target_noise_clip),
            ("exploration_noise", self.exploration_noise),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(key, format!("{v} is not a non-negative number"));
            }
        }
        if self.algo == Algo::Tqc {
            if self.n_quantiles == 0 {
                return bad("n_quantiles", "must be positive".into());
            }
            if self.top_quantiles_to_drop_per_net >= self.n_quantiles {
                return bad(
                    "top_quantiles_to_drop_per_net",
                    format!(
                        "{} leaves none of the {} quantiles",
                        self.top_quantiles_to_drop_per_net, self.n_quantiles
                    ),
                );
            }
        }
        if self.eval_freq == 0 {
            return bad("eval_freq", "must be positive".into());
        }
        if self.checkpoint_freq == 0 || !self.checkpoint_freq.is_multiple_of(self.eval_freq) {
            return bad(
                "checkpoint_freq",
                format!(
                    "{} is not a positive multiple of eval_freq {}",
                    self.checkpoint_freq, self.eval_freq
                ),
            );
        }
        if self.system2 {
            for (key, v, lo, hi) in [
                ("system2_share", self.system2_share, 0.0, 1.0),
                (
                    "system2_batch_fraction",
                    self.system2_batch_fraction,
                    0.0,
                    1.0,
                ),
                ("system2_spread", self.system2_spread, 0.0, 0.5),
                ("system2_amplitude", self.system2_amplitude, 0.0, 2.0),
            ] {
                if !(v > lo && v <= hi) {
                    return bad(key, format!("{v} is not in ({lo}, {hi}]"));
                }
            }
            if !(self.system2_reach_weight.is_finite() && self.system2_reach_weight >= 0.0) {
                return bad(
                    "system2_reach_weight",
                    format!("{} is not a non-negative number", self.system2_reach_weight),
                );
            }
            for (key, v) in [
                ("system2_particles", self.system2_particles),
                ("system2_iterations", self.system2_iterations),
                ("system2_knots", self.system2_knots),
                ("system2_buffer", self.system2_buffer),
            ] {
                if v == 0 {
                    return bad(key, "must be positive".into());
                }
            }
        }
        if let Some(why) = praxis_report::config_codec::integer_problem(self.seed) {
            return bad("seed", why.into());
        }
        Ok(())
    }
}
