//! `praxis rl …`: PPO (thesis §3.3) and the off-policy learners (SAC, TD3, TQC, with HER
//! on goal-conditioned envs): one `rl train` whose flags are both configs' fields.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use praxis_env::render::GifRecorder;
use praxis_learn::offpolicy::{self, Algo, OffPolicyConfig, OffPolicyPolicy, OffPolicyPreset};
use praxis_learn::ppo::{self, ActorCritic, PpoConfig, Preset};

use super::overrides::{MergedHeadings, MergedOverrides};

impl MergedHeadings for (PpoConfig, OffPolicyConfig) {
    const HEADINGS: [&'static str; 3] = [
        "Hyperparameters of every learner (default: the preset's)",
        "PPO hyperparameters",
        "SAC, TD3 and TQC hyperparameters",
    ];
    const NAMES: [&'static str; 2] = ["PPO", "SAC, TD3, TQC"];
}

/// RL subcommands.
#[derive(Debug, Subcommand)]
pub enum RlCommand {
    /// Train a policy with PPO, SAC, TD3 or TQC (a preset, any hyperparameter overridden).
    Train(Box<TrainArgs>),
    /// Evaluate a trained policy: success rate, final distance, energy.
    Eval(EvalArgs),
    /// Off-policy runs side by side: evaluation success against all env steps (System 2's
    /// reruns included) and against training seconds, as figures and a table.
    Compare(CompareArgs),
}

/// Arguments of `rl compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Run folders of `praxis rl train --algo sac|td3|tqc` (finished, stopped or running).
    #[arg(required = true, num_args = 1..)]
    pub runs: Vec<PathBuf>,
    /// Folder for compare_success.png, compare_success_time.png and compare.csv.
    #[arg(long)]
    pub out: PathBuf,
    /// A label per run, in order (default: learner, HER, System 2 and seed).
    #[arg(long, value_delimiter = ',')]
    pub labels: Vec<String>,
    /// Title of the figures [default: the first run's env].
    #[arg(long)]
    pub title: Option<String>,
    /// Replace a comparison already in --out.
    #[arg(long)]
    pub overwrite: bool,
}

/// Arguments of `rl train`. Every hyperparameter defaults to the preset's value.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// The learner: ppo, sac, td3 or tqc [default: ppo; a resume keeps the run's own].
    #[arg(long)]
    pub algo: Option<String>,
    /// Preset. PPO: point (smoke test), 62, 73, 74, 75 (thesis Table 3.2), arm7, reach
    /// (panda-gym's PandaReachDense-v3), pitch. SAC/TD3/TQC: point, point-goal (HER), reach
    /// and push (RL Zoo's TQC + HER recipes for PandaReach-v3 and PandaPush-v3), push-cpu (Push
    /// sized for a 2-core CPU)
    /// [default: point; a resume keeps the run's own].
    #[arg(long)]
    pub preset: Option<String>,
    /// Run folder (default runs/ALGO-PRESET-seedS-TIMESTAMP; `--resume` needs it given).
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
    /// The hyperparameters (`PpoConfig`'s and `OffPolicyConfig`'s fields), each over the
    /// preset's value.
    #[command(flatten)]
    pub hp: MergedOverrides<PpoConfig, OffPolicyConfig>,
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
    /// Show or record the episodes in Rerun.
    #[command(flatten)]
    pub viewer: super::view::ViewArgs,
}

/// Run an RL subcommand.
pub fn run(cmd: RlCommand) -> Result<()> {
    match cmd {
        RlCommand::Train(a) => train(*a),
        RlCommand::Eval(a) => eval(a),
        RlCommand::Compare(a) => compare(a),
    }
}

fn compare(a: CompareArgs) -> Result<()> {
    if !a.labels.is_empty() && a.labels.len() != a.runs.len() {
        bail!(
            "--labels: {} labels for {} runs (give one per run, in order)",
            a.labels.len(),
            a.runs.len()
        );
    }
    if a.out.join("compare.csv").exists() && !a.overwrite {
        bail!(
            "{} already holds a comparison (compare.csv); --overwrite replaces it",
            a.out.display()
        );
    }
    let runs = a
        .runs
        .iter()
        .enumerate()
        .map(|(i, dir)| {
            offpolicy::ComparedRun::read(dir, a.labels.get(i).map(String::as_str))
                .with_context(|| format!("run {}", dir.display()))
        })
        .collect::<Result<Vec<_>>>()?;
    let title = a
        .title
        .clone()
        .unwrap_or_else(|| runs[0].config.env.clone());
    offpolicy::write_comparison(&a.out, &title, &runs)?;
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "| run | env steps (System 2's) | training s | last evaluation | first ≥ 0.5: env steps · s | first ≥ 0.9: env steps · s |"
    )?;
    writeln!(o, "|---|---|---|---|---|---|")?;
    for run in &runs {
        let last = run
            .rows
            .last()
            .expect("ComparedRun::read refuses an empty run");
        let at = |level| {
            offpolicy::first_at(run, level)
                .map_or("never".to_owned(), |(n, s)| format!("{n} · {s:.0}"))
        };
        writeln!(
            o,
            "| {} | {} ({}) | {:.0} | {:.2} | {} | {} |",
            run.label,
            last.env_steps(),
            last.system2_timesteps,
            last.train_seconds,
            last.eval_success_rate,
            at(0.5),
            at(0.9)
        )?;
    }
    writeln!(
        o,
        "figures and table: {}",
        a.out.join("compare_success.png").display()
    )?;
    Ok(())
}

/// The learner of `rl train`: `--algo`, else the resumed run's, else PPO.
fn learner_of(a: &TrainArgs) -> Result<Option<Algo>> {
    match a.algo.as_deref() {
        Some("ppo") => Ok(None),
        Some(s) => Algo::parse(s)
            .map(Some)
            .with_context(|| format!("--algo: unknown '{s}' (expected ppo, sac, td3 or tqc)")),
        None => {
            let config = a.out.as_ref().map(|o| o.join("config.txt"));
            match config {
                Some(c) if a.resume && c.is_file() => {
                    Ok(OffPolicyConfig::read(&c).ok().map(|c| c.algo))
                }
                _ => Ok(None),
            }
        }
    }
}

impl TrainArgs {
    /// `--env-config` pairs laid over a config's: a key given replaces the config's.
    fn lay_env_config(&self, pairs: &mut Vec<(String, String)>) -> Result<()> {
        for (k, v) in praxis_env::parse_pairs(&self.env_config)? {
            pairs.retain(|(key, _)| *key != k);
            pairs.push((k, v));
        }
        Ok(())
    }
}

fn train(a: TrainArgs) -> Result<()> {
    if a.resume && a.out.is_none() {
        bail!("--resume needs --out DIR, the run folder to continue");
    }
    let algo = learner_of(&a)?;
    let (learner, foreign) = match algo {
        None => ("ppo", a.hp.foreign::<PpoConfig>()),
        Some(algo) => (algo.as_str(), a.hp.foreign::<OffPolicyConfig>()),
    };
    if !foreign.is_empty() {
        bail!(
            "{} {} not a setting of --algo {learner}",
            foreign.join(", "),
            if foreign.len() == 1 { "is" } else { "are" }
        );
    }
    match algo {
        None => train_ppo(a),
        Some(algo) => train_offpolicy(a, algo),
    }
}

fn train_ppo(a: TrainArgs) -> Result<()> {
    let preset = match &a.preset {
        None => None,
        Some(p) => Some(Preset::parse(p).with_context(|| {
            format!(
                "--preset: unknown '{p}' (expected one of {})",
                Preset::ALL.map(|p| p.as_str()).join(", ")
            )
        })?),
    };
    // The preset with the flags given: the run's config, unless it resumes.
    let base = preset.unwrap_or(Preset::Point);
    let hp = a.hp.first();
    let fresh = hp.apply(base.config())?;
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
        a.lay_env_config(&mut c.env_config)?;
        Ok(c)
    };
    let c = if a.resume {
        // The run's own config and label; only the length of the run may change (a
        // `--preset` other than the run's is a change of its label, refused as such).
        super::resume_config(&out, &["total_timesteps"], &[], |stored: PpoConfig| {
            let mut c = with_pairs(hp.apply(stored)?)?;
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
        // The message first: a plain (non-terminal) line is printed as the position moves.
        bar.set_message(format!(
            "{:.0} SPS, return {:.3}, success {:.2}",
            m.steps_per_second, m.mean_return, m.success_rate
        ));
        bar.set_position(m.timesteps);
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
    // The run's training time across resumes (not this call's: a resumed complete run
    // trains for no time at all).
    let trained = last.map_or(report.seconds, |r| r.seconds);
    writeln!(
        o,
        "PPO on {} ({}): {} timesteps, {} updates in {:.1} s of training ({:.0} steps/s)",
        c.env,
        label,
        report.timesteps,
        report.updates,
        trained,
        report.timesteps as f64 / trained.max(1e-9)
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

fn train_offpolicy(a: TrainArgs, algo: Algo) -> Result<()> {
    let preset = match &a.preset {
        None => None,
        Some(p) => Some(OffPolicyPreset::parse(p).with_context(|| {
            format!(
                "--preset: unknown '{p}' for --algo {} (expected one of {})",
                algo.as_str(),
                OffPolicyPreset::ALL.map(|p| p.as_str()).join(", ")
            )
        })?),
    };
    let base = preset.unwrap_or(OffPolicyPreset::Point);
    let hp = a.hp.second();
    let fresh = hp.apply(base.config(algo))?;
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/{}-{}-seed{}-{}",
            algo.as_str(),
            base.as_str(),
            fresh.seed,
            praxis_report::timestamp()
        ))
    });
    let mode = super::run_mode(&out, a.resume, a.overwrite)?;
    let with_pairs = |mut c: OffPolicyConfig| -> Result<OffPolicyConfig> {
        a.lay_env_config(&mut c.env_config)?;
        Ok(c)
    };
    let c = if a.resume {
        super::resume_config(
            &out,
            &["total_timesteps"],
            &[],
            |stored: OffPolicyConfig| {
                let mut c = with_pairs(hp.apply(stored)?)?;
                c.algo = algo;
                if let Some(p) = preset {
                    c.preset = Some(p.as_str().to_owned());
                }
                Ok(c)
            },
        )?
    } else {
        with_pairs(fresh)?
    };
    c.check()?;
    let resume_line = format!(
        "praxis rl train --algo {} --resume --out {}",
        algo.as_str(),
        out.display()
    );
    super::watch_run(&out, Some(resume_line.clone()));
    let label = c.preset.clone().unwrap_or_else(|| "custom".into());
    let bar = super::progress_bar(c.total_timesteps, "steps");
    super::INTERRUPTIBLE.store(true, std::sync::atomic::Ordering::SeqCst);
    let control = praxis_learn::TrainControl::new(mode, Some(&super::STOP));
    let result = offpolicy::train_with(&c, &out, control, |m| {
        let guided = if c.system2 {
            format!(
                ", System 2 {}/{} solved ({} steps)",
                m.system2_solved, m.system2_searches, m.system2_timesteps
            )
        } else {
            String::new()
        };
        bar.set_message(format!(
            "{:.0} SPS, success {:.2}, eval {:.2}{guided}",
            m.steps_per_second, m.success_rate, m.eval_success_rate
        ));
        // The budget is every env step, System 2's reruns included.
        bar.set_position(m.all_timesteps);
    });
    super::INTERRUPTIBLE.store(false, std::sync::atomic::Ordering::SeqCst);
    bar.finish_and_clear();
    if let Err(offpolicy::OffPolicyError::Interrupted { out }) = &result {
        eprintln!(
            "interrupted: {} is marked interrupted (status.txt); `{resume_line}` continues it from its last checkpoint",
            out.display()
        );
    }
    let report = result?;
    let mut o = std::io::stdout().lock();
    let last = report.rows.last();
    // The run's training time across resumes (not this call's), evaluation excluded.
    let trained = last.map_or(report.seconds, |r| r.train_seconds);
    writeln!(
        o,
        "{} on {} ({}): {} timesteps, {} gradient steps in {:.1} s of training ({:.0} steps/s)",
        algo.as_str().to_uppercase(),
        c.env,
        label,
        report.timesteps,
        report.gradient_steps,
        trained,
        report.timesteps as f64 / trained.max(1e-9)
    )?;
    writeln!(
        o,
        "last round: training success {:.2}, evaluation success {:.2} (mean return {:.3})",
        last.map_or(f64::NAN, |r| r.success_rate),
        last.map_or(f64::NAN, |r| r.eval_success_rate),
        last.map_or(f64::NAN, |r| r.eval_mean_return)
    )?;
    if let Some(r) = last.filter(|_| c.system2) {
        writeln!(
            o,
            "System 2: {} of {} failed episodes solved, {} env steps of reruns ({} env steps in all)",
            r.system2_solved, r.system2_searches, r.system2_timesteps, r.all_timesteps
        )?;
    }
    writeln!(o, "run folder: {}", out.display())?;
    Ok(())
}

/// The hook `evaluate` calls after every reset and step: with `record`, each rendered
/// frame goes into the GIF recorder (created at the first frame's size).
fn frame_hook<'a, E>(
    record: &'a Option<PathBuf>,
    recorder: &'a mut Option<GifRecorder>,
) -> impl FnMut(&mut dyn praxis_env::Env) -> Result<(), E> + 'a
where
    E: From<praxis_env::EnvError> + From<std::io::Error>,
{
    move |e: &mut dyn praxis_env::Env| {
        if let Some(path) = record
            && let Some(img) = e.render()?
        {
            if recorder.is_none() {
                *recorder = Some(GifRecorder::create(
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
    }
}

/// Make the env a policy was trained on (rendering when recording), checked against the
/// policy's observation and action lengths.
fn env_for(
    env: &str,
    env_config: &[(String, String)],
    record: bool,
    dims: (usize, usize),
) -> Result<Box<dyn praxis_env::Env>> {
    let mut pairs = env_config.to_vec();
    if record {
        pairs.push(("render_mode".into(), "rgb_array".into()));
    }
    let e = praxis_env::make(env, &pairs).with_context(|| {
        if record {
            format!("{env} cannot render, so --record is not available")
        } else {
            format!("cannot create {env}")
        }
    })?;
    if (e.observation_space().dim(), e.action_space().dim()) != dims {
        bail!(
            "the policy maps {} observations to {} actions; {env} has {} and {}",
            dims.0,
            dims.1,
            e.observation_space().dim(),
            e.action_space().dim()
        );
    }
    Ok(e)
}

fn eval_offpolicy(a: EvalArgs) -> Result<()> {
    if a.targets.is_some() {
        bail!(
            "--targets scores PPO policies on the benchmark's targets; this is an off-policy policy"
        );
    }
    let policy = OffPolicyPolicy::load(&a.policy)?;
    let env = env_for(
        &policy.env,
        &policy.env_config,
        a.record.is_some(),
        (policy.obs_dim(), policy.act_dim()),
    )?;
    let (mut env, viewing) = a.viewer.wrap(env, &policy.env)?;
    let episodes = a.episodes.unwrap_or(100).max(1);
    let mut recorder: Option<GifRecorder> = None;
    let on_frame = frame_hook(&a.record, &mut recorder);
    let result = offpolicy::evaluate(&policy, env.as_mut(), episodes, a.seed, on_frame)?;
    let mut o = std::io::stdout().lock();
    writeln!(o, "success rate: {:.2}", result.success_rate)?;
    writeln!(o, "mean episode length: {:.1}", result.mean_length)?;
    writeln!(
        o,
        "mean return: {:.4} ({} episodes of {}, {})",
        result.mean_return,
        episodes,
        policy.env,
        policy.algo.as_str().to_uppercase()
    )?;
    if let Some(r) = recorder {
        let frames = r.frames();
        let path = r.finish()?;
        writeln!(o, "recorded {frames} frames to {}", path.display())?;
    }
    if let Some(v) = viewing {
        v.finish(&mut o)?;
    }
    Ok(())
}

fn eval(a: EvalArgs) -> Result<()> {
    if OffPolicyPolicy::is_at(&a.policy) {
        return eval_offpolicy(a);
    }
    if !a.policy.join("policy").is_dir() && a.policy.join("config.txt").is_file() {
        bail!(
            "{}: a run folder without policy/ (a run still training, or stopped before its \
             end); evaluate its checkpoint with --policy {}",
            a.policy.display(),
            a.policy.join("checkpoint").display()
        );
    }
    let (config, ac) = ActorCritic::load_run(&a.policy)?;
    let env = env_for(
        &config.env,
        &config.env_config,
        a.record.is_some(),
        (ac.obs_dim(), ac.act_dim()),
    )?;
    let (mut env, viewing) = a.viewer.wrap(env, &config.env)?;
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
    let on_frame = frame_hook(&record, &mut recorder);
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
    if let Some(v) = viewing {
        v.finish(&mut o)?;
    }
    Ok(())
}
