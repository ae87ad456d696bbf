//! `praxis env …`: list, run and benchmark environments.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use praxis_env::render::GifRecorder;
use praxis_env::{
    BoxSpace, Env, InfoValue, REGISTRY, ResetOptions, TransitionKind, make, parse_pairs,
};

/// Environment subcommands.
#[derive(Debug, Subcommand)]
pub enum EnvCommand {
    /// List the registered environments.
    List,
    /// Run episodes with a simple policy and report returns (optionally record a GIF).
    Run(RunArgs),
    /// Drive an env with actions from a CSV file and write every state it passes through.
    Replay(ReplayArgs),
    /// Record episodes of a policy as demonstrations in robomimic's HDF5 layout.
    Record(RecordArgs),
    /// Measure physics steps/s, env steps/s (dynamic and reset-based) and vector-env scaling.
    Bench(BenchArgs),
}

/// Arguments of `env replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The environment id (see `praxis env list`).
    pub id: String,
    /// Actions, one row per step, one column per action dimension (a header row is
    /// allowed). An episode that ends is reset (continuing the seed's stream) before the
    /// next row.
    #[arg(long, value_name = "FILE.csv")]
    pub actions: PathBuf,
    /// Seed of the first reset.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Environment config as key=value (repeatable).
    #[arg(long = "config", value_name = "KEY=VALUE")]
    pub config: Vec<String>,
    /// Write the trace here instead of standard output: one row per reset or step with
    /// `kind, action, reward, terminated, truncated, obs_0…`, then every numeric or flag
    /// `info` key as `info.KEY` (empty where a row lacks it).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Show or record the replay in Rerun.
    #[command(flatten)]
    pub viewer: super::view::ViewArgs,
}

/// Arguments of `env record`.
#[derive(Debug, Args)]
pub struct RecordArgs {
    /// The environment id (see `praxis env list`).
    pub id: String,
    /// The policy (`expert` for the panda-gym tasks' scripted experts).
    #[arg(long, value_enum, default_value_t = SimplePolicy::Expert)]
    pub policy: SimplePolicy,
    /// Episodes to record.
    #[arg(long, default_value_t = 10)]
    pub episodes: usize,
    /// Seed of the first reset (the others continue its stream) and of the random policy.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Environment config as key=value (repeatable).
    #[arg(long = "config", value_name = "KEY=VALUE")]
    pub config: Vec<String>,
    /// The HDF5 file to write (`data/demo_<i>/{obs, next_obs, actions, rewards, dones}`,
    /// attributes `total` and `env_args`); an existing file is refused, never overwritten.
    #[arg(long, value_name = "FILE.h5")]
    pub out: PathBuf,
}

/// A policy that needs no learning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SimplePolicy {
    /// Uniform samples of the action space (seeded).
    Random,
    /// All-zero actions.
    Zero,
    /// The middle of the action space (the rest pose's neighbourhood for position control).
    Mid,
    /// The task's scripted expert (the panda-gym tasks: `praxis_env::tasks::panda_gym::Expert`),
    /// acting on the observation alone.
    Expert,
}

/// Arguments of `env run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The environment id (see `praxis env list`).
    #[arg(default_value = "PandaTargetEnv-v0")]
    pub id: String,
    /// The policy.
    #[arg(long, value_enum, default_value_t = SimplePolicy::Random)]
    pub policy: SimplePolicy,
    /// Episodes to run.
    #[arg(long, default_value_t = 3)]
    pub episodes: usize,
    /// Seed of the env and of the random policy.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Environment config as key=value (repeatable), e.g. `--config dof=SHOULDER,ELBOW`.
    #[arg(long = "config", value_name = "KEY=VALUE")]
    pub config: Vec<String>,
    /// Record the episodes as an animated GIF.
    #[arg(long, value_name = "FILE.gif")]
    pub record: Option<PathBuf>,
    /// Take the actions from this CSV instead of a policy (one row per step; an episode
    /// that ends is reset, continuing the seed's stream, before the next row; `--episodes`
    /// is then ignored).
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["policy", "episodes"])]
    pub actions: Option<PathBuf>,
    /// Write every reset and step (observation, action, reward, terminated, truncated,
    /// the numeric and flag info terms) to this CSV, as `env replay` does.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Show or record the episodes in Rerun.
    #[command(flatten)]
    pub viewer: super::view::ViewArgs,
}

/// Arguments of `env bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Env steps per measurement (at least 10).
    #[arg(long, default_value_t = 2000)]
    pub steps: usize,
    /// Also write the figures as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Instead of the standard measurements: env steps/s of each of these ids (comma
    /// separated), random actions, one thread, on their defaults.
    #[arg(long, value_delimiter = ',', value_name = "ID,…")]
    pub ids: Vec<String>,
}

/// Run an env subcommand.
pub fn run(cmd: EnvCommand) -> Result<()> {
    match cmd {
        EnvCommand::List => list(),
        EnvCommand::Run(a) => run_episodes(&a),
        EnvCommand::Replay(a) => replay(&a),
        EnvCommand::Record(a) => record(&a),
        EnvCommand::Bench(a) => bench(&a),
    }
}

/// Read the actions of a replay: one row of `width` values (`act_0`, …) per line, by the
/// header rule of [`praxis_report::read_number_rows`].
fn read_actions(path: &std::path::Path, width: usize) -> Result<Vec<Vec<f64>>> {
    let columns: Vec<String> = (0..width).map(|k| format!("act_{k}")).collect();
    let rows = praxis_report::read_number_rows(path, &columns, |_| false)?;
    Ok(rows.into_iter().map(|r| r.values).collect())
}

fn replay(a: &ReplayArgs) -> Result<()> {
    let config = parse_pairs(&a.config)?;
    let env = make(&a.id, &config)?;
    let (mut env, viewing) = a.viewer.wrap(env, &a.id)?;
    let actions = read_actions(&a.actions, env.action_space().dim())?;
    let trace = praxis_env::replay(env.as_mut(), Some(a.seed), &actions)?;
    write_trace(env.as_ref(), &trace, &actions, a.out.as_deref())?;
    if let Some(v) = viewing {
        v.finish(&mut std::io::stderr().lock())?;
    }
    Ok(())
}

/// Write a replay's trace as CSV (to `out`, or standard output): one row per reset or step
/// with `kind, action, act_0…, reward, terminated, truncated, obs_0…`, then every numeric
/// or flag `info` key as `info.KEY` (empty where a row lacks it).
fn write_trace(
    env: &dyn Env,
    trace: &[praxis_env::Transition],
    actions: &[Vec<f64>],
    out: Option<&std::path::Path>,
) -> Result<()> {
    let mut keys = std::collections::BTreeSet::new();
    for t in trace {
        for (k, v) in &t.info.0 {
            if matches!(v, InfoValue::Number(_) | InfoValue::Flag(_)) {
                keys.insert(k.clone());
            }
        }
    }
    let sink: Box<dyn Write> = match out {
        Some(p) => Box::new(
            std::fs::File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    let act_dim = env.action_space().dim();
    let mut w = csv::Writer::from_writer(sink);
    let mut header = vec!["kind".to_owned(), "action".into()];
    header.extend((0..act_dim).map(|i| format!("act_{i}")));
    header.extend(["reward".into(), "terminated".into(), "truncated".into()]);
    header.extend((0..env.observation_space().dim()).map(|i| format!("obs_{i}")));
    header.extend(keys.iter().map(|k| format!("info.{k}")));
    w.write_record(&header)?;
    for t in trace {
        let step = t.kind == TransitionKind::Step;
        let mut row = vec![
            if step { "step" } else { "reset" }.to_owned(),
            t.action_index.to_string(),
        ];
        row.extend((0..act_dim).map(|k| match actions.get(t.action_index) {
            Some(a) if step => a[k].to_string(),
            _ => String::new(),
        }));
        row.extend([
            t.reward.to_string(),
            t.terminated.to_string(),
            t.truncated.to_string(),
        ]);
        row.extend(t.obs.iter().map(f64::to_string));
        row.extend(keys.iter().map(|k| match t.info.0.get(k) {
            Some(InfoValue::Number(v)) => v.to_string(),
            Some(InfoValue::Flag(b)) => b.to_string(),
            _ => String::new(),
        }));
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

fn list() -> Result<()> {
    let mut out = std::io::stdout().lock();
    let width = REGISTRY.iter().map(|s| s.id.len()).max().unwrap_or(2);
    writeln!(out, "{:<width$} {:>9}  description", "id", "max steps")?;
    for s in REGISTRY {
        let steps = s.max_episode_steps.map_or("-".into(), |n| n.to_string());
        writeln!(out, "{:<width$} {:>9}  {}", s.id, steps, s.description)?;
    }
    Ok(())
}

fn run_episodes(a: &RunArgs) -> Result<()> {
    if let Some(path) = &a.actions {
        return run_actions(a, path);
    }
    let mut config = parse_pairs(&a.config)?;
    if a.record.is_some() && !config.iter().any(|(k, _)| k == "render_mode") {
        config.push(("render_mode".into(), "rgb_array".into()));
    }
    let mut env = make(&a.id, &config)?;
    env.action_space_mut().seed(a.seed);
    let mut recorder = match &a.record {
        Some(path) => {
            let (obs, _) = env.reset(Some(a.seed), &ResetOptions::default())?;
            let _ = obs;
            let Some(img) = env.render()? else {
                bail!("{} cannot render, so it cannot be recorded", a.id);
            };
            let fps = env.metadata().render_fps;
            Some(
                GifRecorder::create(path, img.width, img.height, fps)
                    .with_context(|| format!("cannot create {}", path.display()))?,
            )
        }
        None => None,
    };
    // The viewer's log starts with the episodes (after the GIF's sizing reset above).
    let (mut env, viewing) = a.viewer.wrap(env, &a.id)?;
    let mut out = std::io::stdout().lock();
    let (mut total, mut steps_total) = (0.0, 0usize);
    let mut taken: Vec<Vec<f64>> = Vec::new();
    let start = Instant::now();
    let mut policy = Policy::new(a.policy, &a.id)?;
    for ep in 0..a.episodes {
        let seed = (ep == 0).then_some(a.seed);
        let (mut obs, _) = env.reset(seed, &ResetOptions::default())?;
        // Each episode's first frame is its start, as Gymnasium's RecordVideo records it
        // (a one-step episode, a pitch, is then its start and its throw).
        if let Some(rec) = recorder.as_mut()
            && let Some(img) = env.render()?
        {
            rec.push(&img)?;
        }
        policy.reset();
        let (mut ret, mut len) = (0.0, 0usize);
        loop {
            let action = policy.action(env.action_space_mut(), &obs)?;
            let s = env.step(&action)?;
            obs.clone_from(&s.obs);
            taken.push(action);
            ret += s.reward;
            len += 1;
            if let Some(rec) = recorder.as_mut()
                && let Some(img) = env.render()?
            {
                rec.push(&img)?;
            }
            if s.terminated || s.truncated {
                let why = s
                    .info
                    .get_text("collision")
                    .map(|c| format!("collision {c}"))
                    .or_else(|| s.info.get_text("physics_blow_up").map(str::to_owned))
                    .unwrap_or_else(|| {
                        if s.truncated {
                            "time limit".into()
                        } else {
                            "terminated".into()
                        }
                    });
                let dist = s
                    .info
                    .get_number("distance")
                    .map_or(String::new(), |d| format!(", final distance {d:.4} m"));
                writeln!(
                    out,
                    "episode {ep}: return {ret:.4}, length {len}{dist}, ended by {why}"
                )?;
                break;
            }
        }
        total += ret;
        steps_total += len;
    }
    let secs = start.elapsed().as_secs_f64();
    writeln!(
        out,
        "{} episodes of {}: mean return {:.4}, {} steps, {:.0} steps/s",
        a.episodes,
        a.id,
        total / a.episodes.max(1) as f64,
        steps_total,
        steps_total as f64 / secs.max(1e-9)
    )?;
    if let Some(rec) = recorder {
        let frames = rec.frames();
        let path = rec.finish()?;
        writeln!(out, "recorded {frames} frames to {}", path.display())?;
    }
    if let Some(v) = viewing {
        v.finish(&mut out)?;
    }
    if let Some(path) = &a.trace {
        // The same episodes again from the same seed with the actions taken: the env is
        // deterministic, so this is their trace.
        let mut fresh = make(&a.id, &parse_pairs(&a.config)?)?;
        let trace = praxis_env::replay(fresh.as_mut(), Some(a.seed), &taken)?;
        write_trace(fresh.as_ref(), &trace, &taken, Some(path))?;
        writeln!(
            out,
            "trace of {} steps written to {}",
            taken.len(),
            path.display()
        )?;
    }
    Ok(())
}

/// A [`SimplePolicy`] ready to act (the expert built for its id).
enum Policy {
    Simple(SimplePolicy),
    Expert(Box<praxis_env::tasks::panda_gym::Expert>),
}

impl Policy {
    fn new(kind: SimplePolicy, id: &str) -> Result<Policy> {
        Ok(match kind {
            SimplePolicy::Expert => Policy::Expert(Box::new(
                praxis_env::tasks::panda_gym::Expert::new(id).with_context(|| {
                    format!(
                        "--policy expert: {id} has no scripted expert (the panda-gym tasks have)"
                    )
                })?,
            )),
            other => Policy::Simple(other),
        })
    }
    fn reset(&mut self) {
        if let Policy::Expert(e) = self {
            e.reset();
        }
    }
    /// The action for `obs`; the random policy samples `space` (its own seeded stream).
    fn action(
        &mut self,
        space: &mut BoxSpace,
        obs: &[f64],
    ) -> Result<Vec<f64>, praxis_env::EnvError> {
        Ok(match self {
            Policy::Expert(e) => e.act(obs)?,
            Policy::Simple(SimplePolicy::Random) => space.sample(),
            Policy::Simple(SimplePolicy::Zero) => vec![0.0; space.dim()],
            Policy::Simple(_) => {
                let s = space;
                s.low()
                    .iter()
                    .zip(s.high())
                    .map(|(l, h)| 0.5 * (l + h))
                    .collect()
            }
        })
    }
}

/// A policy with the action space the random policy samples.
struct Recording {
    policy: Policy,
    space: BoxSpace,
}

impl praxis_data::DemoPolicy for Recording {
    fn reset(&mut self) {
        self.policy.reset();
    }
    fn act(&mut self, obs: &[f64]) -> Result<Vec<f64>, praxis_env::EnvError> {
        self.policy.action(&mut self.space, obs)
    }
}

/// `env record`: episodes of the policy as robomimic demonstrations.
fn record(a: &RecordArgs) -> Result<()> {
    let config = parse_pairs(&a.config)?;
    let mut env = make(&a.id, &config)?;
    // The random policy samples a seeded copy of the action space.
    let mut space = env.action_space().clone();
    space.seed(a.seed);
    let mut policy = Recording {
        policy: Policy::new(a.policy, &a.id)?,
        space,
    };
    let max_steps = praxis_env::spec(&a.id)?.max_episode_steps.unwrap_or(1000);
    let mut writer = praxis_data::DemoWriter::create(&a.out)?;
    let mut out = std::io::stdout().lock();
    let report = praxis_data::record_demos(
        env.as_mut(),
        &mut policy,
        a.episodes,
        a.seed,
        max_steps,
        &mut writer,
        &mut |ep, len, success| {
            let _ = writeln!(out, "demo {ep}: {len} steps, success {success}");
        },
    )?;
    let kwargs: serde_json::Map<String, serde_json::Value> = config
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone())))
        .collect();
    let env_args = serde_json::json!({
        "env_name": format!("praxis/{}", a.id),
        "env_type": 2,
        "env_kwargs": kwargs,
        "praxis": {
            "policy": format!("{:?}", a.policy).to_lowercase(),
            "seed": a.seed,
            "version": env!("CARGO_PKG_VERSION"),
        },
    });
    let path = writer.finish(&env_args.to_string())?;
    writeln!(
        std::io::stdout(),
        "{} demonstrations of {} ({} samples, {} successful) written to {}",
        report.episodes,
        a.id,
        report.samples,
        report.successes,
        path.display()
    )?;
    Ok(())
}

/// `env run --actions FILE`: the actions of the file, an episode summary per episode.
fn run_actions(a: &RunArgs, path: &std::path::Path) -> Result<()> {
    if a.record.is_some() {
        bail!("--record records policy episodes; with --actions use --trace");
    }
    let env = make(&a.id, &parse_pairs(&a.config)?)?;
    let (mut env, viewing) = a.viewer.wrap(env, &a.id)?;
    let actions = read_actions(path, env.action_space().dim())?;
    let trace = praxis_env::replay(env.as_mut(), Some(a.seed), &actions)?;
    let mut out = std::io::stdout().lock();
    if let Some(v) = viewing {
        v.finish(&mut out)?;
    }
    let (mut ep, mut ret, mut len) = (0usize, 0.0, 0usize);
    for t in trace.iter().filter(|t| t.kind == TransitionKind::Step) {
        ret += t.reward;
        len += 1;
        if t.terminated || t.truncated {
            let why = if t.truncated {
                "time limit"
            } else {
                "terminated"
            };
            writeln!(
                out,
                "episode {ep}: return {ret:.4}, length {len}, ended by {why}"
            )?;
            (ep, ret, len) = (ep + 1, 0.0, 0);
        }
    }
    if len > 0 {
        writeln!(
            out,
            "episode {ep}: return {ret:.4}, length {len}, not ended (actions ran out)"
        )?;
    }
    writeln!(
        out,
        "{} actions of {} from {}",
        actions.len(),
        a.id,
        path.display()
    )?;
    if let Some(p) = &a.trace {
        write_trace(env.as_ref(), &trace, &actions, Some(p))?;
    }
    Ok(())
}

fn bench(a: &BenchArgs) -> Result<()> {
    if a.steps < 10 {
        bail!(
            "--steps {}: a measurement takes at least 10 env steps",
            a.steps
        );
    }
    if let Some(out) = &a.out {
        super::check_writable(out)?;
    }
    if !a.ids.is_empty() {
        return bench_ids(a);
    }
    let t = praxis_env::throughput::env_throughput(a.steps)?;
    let (n, figures) = (t.steps, t.figures());
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "praxis env bench: bundled Panda, {n} env steps per measurement"
    )?;
    writeln!(
        out,
        "  physics: 1/240 s world steps of the 9-DoF Panda under position control"
    )?;
    writeln!(
        out,
        "  reach: 7 arm DoF, 0.04 s per env step (as panda-gym's PandaReachJoints-v3), random position actions"
    )?;
    writeln!(
        out,
        "  (as 10 × 0.004 s physics steps; as 2 × 0.02 s: reach_env_steps_per_s_0_02; on the joint-space backend: reach_env_steps_per_s_articulated)"
    )?;
    writeln!(
        out,
        "  PandaReach-v0: panda-gym's PandaReachDense-v3 (end-effector actions), its defaults"
    )?;
    for (k, v) in &figures {
        writeln!(out, "  {k:<36} {v:.1}")?;
    }
    if let Some(path) = &a.out {
        super::write_json_figures(path, &figures)?;
    }
    Ok(())
}

/// `env bench --ids`: each env's steps/s under seeded random actions (resets counted).
fn bench_ids(a: &BenchArgs) -> Result<()> {
    // Every id is checked before anything is measured.
    for id in &a.ids {
        praxis_env::spec(id)?;
    }
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "praxis env bench: {} env steps of each, random actions, one thread",
        a.steps
    )?;
    let mut figures: Vec<(&'static str, f64)> = Vec::new();
    for id in &a.ids {
        let mut env = make(id, &[])?;
        let rate = praxis_env::throughput::steps_per_second(env.as_mut(), a.steps, 0)?;
        writeln!(out, "  {id:<28} {rate:.1}")?;
        figures.push((praxis_env::spec(id)?.id, rate));
    }
    if let Some(path) = &a.out {
        super::write_json_figures(path, &figures)?;
    }
    Ok(())
}
