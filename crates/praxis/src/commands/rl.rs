//! `praxis rl …`: PPO for reaching (thesis §3.3).

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use praxis_env::render::GifRecorder;
use praxis_learn::ppo::{self, ActorCritic, PpoConfig, Preset};

use super::overrides::Overrides;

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
    /// (panda-gym's PandaReachDense-v3) [default: point; a resume keeps the run's own].
    #[arg(long)]
    pub preset: Option<String>,
    /// Run folder (default runs/ppo-PRESET-seedS-TIMESTAMP; `--resume` needs it given).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace a run already in the run folder (by default a folder holding one is refused).
    #[arg(long)]
    pub overwrite: bool,
    /// Continue the run in --out from its checkpoint (its config.txt is used).
    #[arg(long)]
    pub resume: bool,
    /// Environment config pairs added to the preset's (`key=value`).
    #[arg(long = "env-config", value_name = "KEY=VALUE")]
    pub env_config: Vec<String>,
    /// The hyperparameters (`PpoConfig`'s fields), each over the preset's value.
    #[command(flatten, next_help_heading = "Hyperparameters (default: the preset's)")]
    pub hp: Overrides<PpoConfig, false>,
}

/// Arguments of `rl eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// A run folder (or its policy/ or checkpoint/ folder).
    #[arg(long)]
    pub policy: PathBuf,
    /// Episodes [default: 100; with --targets, one per target].
    #[arg(long)]
    pub episodes: Option<usize>,
    /// One episode per target of this file (`x,y,z` rows, a header line allowed): the
    /// episodes `praxis benchmark` scores a PPO cell on (its `cells/*/targets.csv`, with
    /// `--seed` the benchmark's).
    #[arg(long, value_name = "CSV")]
    pub targets: Option<PathBuf>,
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

fn train(a: TrainArgs) -> Result<()> {
    let preset = match &a.preset {
        None => None,
        Some(p) => Some(Preset::parse(p).with_context(|| {
            format!(
                "--preset: unknown '{p}' (expected one of {})",
                Preset::ALL.map(|p| p.as_str()).join(", ")
            )
        })?),
    };
    if a.resume && a.out.is_none() {
        bail!("--resume needs --out DIR, the run folder to continue");
    }
    // The preset with the flags given: the run's config, unless it resumes.
    let base = preset.unwrap_or(Preset::Point);
    let fresh = a.hp.apply(base.config())?;
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/ppo-{}-seed{}-{}",
            base.as_str(),
            fresh.seed,
            praxis_report::timestamp()
        ))
    });
    let mode = super::run_mode(&out, a.resume, a.overwrite)?;
    let with_pairs = |mut c: PpoConfig| -> Result<PpoConfig> {
        for (k, v) in praxis_env::parse_pairs(&a.env_config)? {
            c.env_config.retain(|(key, _)| *key != k);
            c.env_config.push((k, v));
        }
        Ok(c)
    };
    let c = if a.resume {
        // The run's own config and label; only the length of the run may change (a
        // `--preset` other than the run's is a change of its label, refused as such).
        super::resume_config(&out, &["total_timesteps"], &[], |stored: PpoConfig| {
            let mut c = with_pairs(a.hp.apply(stored)?)?;
            if let Some(p) = preset {
                c.preset = Some(p.as_str().to_owned());
            }
            Ok(c)
        })?
    } else {
        with_pairs(fresh)?
    };
    c.check()?;
    super::watch_run(
        &out,
        Some(format!("praxis rl train --resume --out {}", out.display())),
    );
    let label = c.preset.clone().unwrap_or_else(|| "custom".into());
    let bar = super::progress_bar(c.total_timesteps, "steps");
    super::INTERRUPTIBLE.store(true, std::sync::atomic::Ordering::SeqCst);
    let control = praxis_learn::TrainControl::new(mode, Some(&super::STOP));
    let result = ppo::train_with(&c, &out, control, |m| {
        bar.set_position(m.timesteps);
        bar.set_message(format!(
            "{:.0} SPS, return {:.3}, success {:.2}",
            m.steps_per_second, m.mean_return, m.success_rate
        ));
    });
    super::INTERRUPTIBLE.store(false, std::sync::atomic::Ordering::SeqCst);
    bar.finish_and_clear();
    if let Err(ppo::PpoError::Interrupted { out }) = &result {
        eprintln!(
            "interrupted: {} is marked interrupted (status.txt), its checkpoint saved; continue it with `praxis rl train --resume --out {}`",
            out.display(),
            out.display()
        );
    }
    let report = result?;
    let mut o = std::io::stdout().lock();
    let last = report.last();
    writeln!(
        o,
        "PPO on {} ({}): {} timesteps, {} updates in {:.1} s ({:.0} steps/s)",
        c.env,
        label,
        report.timesteps,
        report.updates,
        report.seconds,
        last.map_or(0.0, |r| r.timesteps as f64 / r.seconds.max(1e-9))
    )?;
    writeln!(
        o,
        "last update: mean return {:.4}, success rate {:.2}",
        last.map_or(f64::NAN, |r| r.mean_return),
        last.map_or(f64::NAN, |r| r.success_rate)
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
    let targets = match &a.targets {
        None => None,
        Some(path) => {
            if a.episodes.is_some() {
                bail!("--episodes and --targets: --targets runs one episode per target");
            }
            let columns = ["x", "y", "z"].map(String::from);
            let rows = praxis_report::read_number_rows(path, &columns, |_| false)?;
            if rows.is_empty() {
                bail!("{}: no targets", path.display());
            }
            Some(
                rows.iter()
                    .map(|r| [r.values[0], r.values[1], r.values[2]])
                    .collect::<Vec<[f64; 3]>>(),
            )
        }
    };
    let episodes = targets
        .as_ref()
        .map_or(a.episodes.unwrap_or(100).max(1), Vec::len);
    let on_frame = |e: &mut dyn praxis_env::Env| {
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
    };
    let result = match &targets {
        None => ppo::evaluate(&ac, env.as_mut(), episodes, a.seed, on_frame)?,
        Some(t) => ppo::evaluate_targets(&ac, env.as_mut(), t, a.seed, on_frame)?,
    };
    let mut o = std::io::stdout().lock();
    writeln!(o, "success rate: {:.2}", result.success_rate)?;
    writeln!(o, "mean final distance: {:.4} m", result.mean_distance)?;
    writeln!(o, "mean energy per episode: {:.3} J", result.mean_energy)?;
    writeln!(
        o,
        "mean return: {:.4} ({} episodes of {})",
        result.mean_return, episodes, config.env
    )?;
    if let Some(r) = recorder {
        let frames = r.frames();
        let path = r.finish()?;
        writeln!(o, "recorded {frames} frames to {}", path.display())?;
    }
    Ok(())
}
