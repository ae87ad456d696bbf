//! `praxis rl …`: PPO for reaching (thesis §3.3).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use praxis_env::render::GifRecorder;
use praxis_learn::ppo::{self, ActorCritic, PpoConfig, Preset};

/// RL subcommands.
#[derive(Debug, Subcommand)]
pub enum RlCommand {
    /// Train a PPO policy (a preset, with any hyperparameter overridden).
    Train(Box<TrainArgs>),
    /// Evaluate a trained policy: success rate, final distance, energy.
    Eval(EvalArgs),
}

/// Arguments of `rl train`. Every hyperparameter defaults to the preset's value.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Trial preset: point (smoke test), 62, 73, 74, 75 (thesis Table 3.2), arm7, reach
    /// (panda-gym's PandaReachDense-v3).
    #[arg(long, default_value = "point")]
    pub preset: String,
    /// Run folder (default runs/ppo-PRESET-seedS).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the run in --out from its checkpoint (its config.txt is used).
    #[arg(long)]
    pub resume: bool,
    /// Environment config pairs added to the preset's (`key=value`).
    #[arg(long = "env-config", value_name = "KEY=VALUE")]
    pub env_config: Vec<String>,
    /// Total environment steps.
    #[arg(long)]
    pub total_timesteps: Option<u64>,
    /// Parallel environments.
    #[arg(long)]
    pub num_envs: Option<usize>,
    /// Steps per environment per rollout.
    #[arg(long)]
    pub n_steps: Option<usize>,
    /// Adam learning rate (Table 3.1: 3e-4).
    #[arg(long)]
    pub learning_rate: Option<f64>,
    /// Minibatch size (Table 3.1: 64).
    #[arg(long)]
    pub batch_size: Option<usize>,
    /// Epochs per rollout.
    #[arg(long)]
    pub n_epochs: Option<usize>,
    /// Discount (Table 3.1: 0.95).
    #[arg(long)]
    pub gamma: Option<f64>,
    /// GAE λ (Table 3.1: 0.95).
    #[arg(long)]
    pub gae_lambda: Option<f64>,
    /// Clip range (Table 3.1: 0.2).
    #[arg(long)]
    pub clip_range: Option<f64>,
    /// Value coefficient (Table 3.1: 0.5).
    #[arg(long)]
    pub vf_coef: Option<f64>,
    /// Entropy coefficient (Table 3.1: 0.0).
    #[arg(long)]
    pub ent_coef: Option<f64>,
    /// Gradient-norm clip (Table 3.1: 0.5).
    #[arg(long)]
    pub max_grad_norm: Option<f64>,
    /// Initial log std (Table 3.1: 0.0).
    #[arg(long)]
    pub log_std_init: Option<f64>,
    /// Early stop of an update's epochs at 1.5 × this approximate KL.
    #[arg(long)]
    pub target_kl: Option<f64>,
    /// Hidden layers of actor and critic.
    #[arg(long, value_delimiter = ',')]
    pub hidden: Option<Vec<usize>>,
    /// Normalise advantages per minibatch (true or false).
    #[arg(long)]
    pub normalize_advantage: Option<bool>,
    /// Scale observations to [−1, 1] by the observation space's bounds (true or false).
    #[arg(long)]
    pub normalize_observation: Option<bool>,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Arguments of `rl eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// A run folder (or its policy/ or checkpoint/ folder).
    #[arg(long)]
    pub policy: PathBuf,
    /// Episodes.
    #[arg(long, default_value_t = 100)]
    pub episodes: usize,
    /// Seed of the first episode (episode k uses seed + k).
    #[arg(long, default_value_t = 1_000_000)]
    pub seed: u64,
    /// Record the episodes as an animated GIF.
    #[arg(long)]
    pub record: Option<PathBuf>,
}

/// Run an RL subcommand.
pub fn run(cmd: RlCommand) -> Result<()> {
    match cmd {
        RlCommand::Train(a) => train(*a),
        RlCommand::Eval(a) => eval(a),
    }
}

fn read_config(dir: &Path) -> Result<PpoConfig> {
    let path = dir.join("config.txt");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: not a PPO run folder", dir.display()))?;
    Ok(PpoConfig::parse(&text, &path)?)
}

fn train(a: TrainArgs) -> Result<()> {
    let preset = Preset::parse(&a.preset).with_context(|| {
        format!(
            "--preset: unknown '{}' (expected one of {})",
            a.preset,
            Preset::ALL.map(|p| p.as_str()).join(", ")
        )
    })?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("runs/ppo-{}-seed{}", preset.as_str(), a.seed)));
    let mut c = if a.resume {
        read_config(&out)?
    } else {
        preset.config()
    };
    if !a.resume {
        c.seed = a.seed;
    }
    for (k, v) in praxis_env::parse_pairs(&a.env_config)? {
        c.env_config.retain(|(key, _)| *key != k);
        c.env_config.push((k, v));
    }
    macro_rules! set {
        ($($f:ident),*) => { $( if let Some(v) = a.$f.clone() { c.$f = v; } )* };
    }
    set!(
        total_timesteps,
        num_envs,
        n_steps,
        learning_rate,
        batch_size,
        n_epochs,
        gamma,
        gae_lambda,
        clip_range,
        vf_coef,
        ent_coef,
        max_grad_norm,
        log_std_init,
        hidden,
        normalize_advantage,
        normalize_observation
    );
    if a.target_kl.is_some() {
        c.target_kl = a.target_kl;
    }
    let bar = super::progress_bar(c.total_timesteps, "steps");
    let report = ppo::train(&c, &out, a.resume, |t, row| {
        bar.set_position(t);
        bar.set_message(format!(
            "{:.0} SPS, return {:.3}, success {:.2}",
            row[3], row[5], row[7]
        ));
    })?;
    bar.finish_and_clear();
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "PPO on {} ({}): {} timesteps, {} updates in {:.1} s ({:.0} steps/s)",
        c.env,
        preset.as_str(),
        report.timesteps,
        report.updates,
        report.seconds,
        report.rows.last().map_or(0.0, |r| r[1])
            / report.rows.last().map_or(1.0, |r| r[2]).max(1e-9)
    )?;
    writeln!(
        o,
        "last update: mean return {:.4}, success rate {:.2}",
        report.last_mean_return, report.last_success_rate
    )?;
    writeln!(o, "run folder: {}", out.display())?;
    Ok(())
}

fn eval(a: EvalArgs) -> Result<()> {
    if !a.policy.join("policy").is_dir() && a.policy.join("config.txt").is_file() {
        bail!(
            "{}: a run folder without policy/ (a run still training, or stopped before its \
             end); evaluate its checkpoint with --policy {}",
            a.policy.display(),
            a.policy.join("checkpoint").display()
        );
    }
    let (config, ac) = ActorCritic::load_run(&a.policy)?;
    let mut env_config = config.env_config.clone();
    if a.record.is_some() {
        env_config.push(("render_mode".into(), "rgb_array".into()));
    }
    let mut env = praxis_env::make(&config.env, &env_config).with_context(|| {
        if a.record.is_some() {
            format!("{} cannot render, so --record is not available", config.env)
        } else {
            format!("cannot create {}", config.env)
        }
    })?;
    if env.observation_space().dim() != ac.obs_dim() || env.action_space().dim() != ac.act_dim() {
        bail!(
            "the policy maps {} observations to {} actions; {} has {} and {}",
            ac.obs_dim(),
            ac.act_dim(),
            config.env,
            env.observation_space().dim(),
            env.action_space().dim()
        );
    }
    let mut recorder: Option<GifRecorder> = None;
    let record = a.record.clone();
    let result = ppo::evaluate(&ac, env.as_mut(), a.episodes.max(1), a.seed, |e| {
        if let Some(path) = &record
            && let Some(img) = e.render()?
        {
            if recorder.is_none() {
                recorder = Some(GifRecorder::create(
                    path,
                    img.width,
                    img.height,
                    e.metadata().render_fps,
                )?);
            }
            if let Some(r) = recorder.as_mut() {
                r.push(&img)?;
            }
        }
        Ok(())
    })?;
    let mut o = std::io::stdout().lock();
    writeln!(o, "success rate: {:.2}", result.success_rate)?;
    writeln!(o, "mean final distance: {:.4} m", result.mean_distance)?;
    writeln!(o, "mean energy per episode: {:.3} J", result.mean_energy)?;
    writeln!(
        o,
        "mean return: {:.4} ({} episodes of {})",
        result.mean_return,
        a.episodes.max(1),
        config.env
    )?;
    if let Some(r) = recorder {
        let frames = r.frames();
        let path = r.finish()?;
        writeln!(o, "recorded {frames} frames to {}", path.display())?;
    }
    Ok(())
}
