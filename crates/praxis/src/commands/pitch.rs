//! `praxis pitch …`: the pitching game of seed 000 (cognition learning: DBN System 1,
//! inertia-weight PSO System 2).

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, Subcommand};

use super::overrides::Overrides;
use super::view::ViewArgs;
use praxis_env::tasks::pitch::PitchWorld;
use praxis_learn::pitch::{
    self, HitRule, PitchConfig, System1, TestResult, board_targets, read_targets, test_targets,
};

/// Pitching subcommands; without one, the whole experiment runs on the bundled defaults.
#[derive(Debug, Subcommand)]
pub enum PitchCommand {
    /// Run the experiment (training, tests, Fig 11–13, comparisons) from a config.
    Train(TrainArgs),
    /// The final test of a trained System 1: one pitch at each of the nine boards.
    Test(ModelArgs),
    /// Pitch at any list of targets (CSV `x,y` in square coordinates, optional header row).
    Eval(EvalArgs),
    /// Print a run's summary and redraw its figures from its CSVs.
    Report(ReportArgs),
}

/// The experiment's settings: a config file and `key=value` overrides.
#[derive(Debug, Args, Default)]
pub struct TrainArgs {
    /// A config file (TOML, as a run's `config.txt`);
    /// defaults otherwise.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override one setting, `key=value` (repeatable; keys as in config.txt).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Run folder (default runs/pitch-<timestamp>).
    #[arg(long, required_if_eq("resume", "true"))]
    pub out: Option<PathBuf>,
    /// Continue the run in `--out` after its last finished stage (training, tests,
    /// learning curves, each comparison: a checkpoint after each) with its own config.txt;
    /// the results are the uninterrupted run's.
    #[arg(long, conflicts_with_all = ["overwrite", "config"])]
    pub resume: bool,
    /// Replace a run already in the run folder (by default a folder holding one is refused).
    #[arg(long)]
    pub overwrite: bool,
    /// Show or record the final test's pitches in Rerun (after the run: its System 1 at
    /// the nine boards, as `pitch test` pitches them).
    #[command(flatten)]
    pub viewer: ViewArgs,
    /// Every setting as a flag (`PitchConfig`'s fields), over the config file and `--set`.
    #[command(flatten, next_help_heading = "Settings")]
    pub hp: Overrides<PitchConfig>,
}

/// A trained model.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// A run folder or its model/ folder.
    #[arg(long)]
    pub model: PathBuf,
    /// Seed of the actuator noise of these pitches (default: the training seed + 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Show or record the pitches in Rerun.
    #[command(flatten)]
    pub viewer: ViewArgs,
}

/// Arguments of `pitch eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The model and the noise seed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// CSV of targets: `x,y` per line (square coordinates, [0, 1]²), after an optional
    /// header row (a first row with a cell that is not a number).
    #[arg(long)]
    pub targets: PathBuf,
    /// A pitch hits when it lands within this distance of its target (square units;
    /// default: the model's `hit_radius`).
    #[arg(long)]
    pub hit_radius: Option<f64>,
}

/// Arguments of `pitch report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The run folder.
    pub dir: PathBuf,
}

/// Run a pitch subcommand (`None`: the whole experiment with `args`).
pub fn run(cmd: Option<PitchCommand>, args: TrainArgs) -> Result<()> {
    match cmd {
        None => experiment(args),
        Some(PitchCommand::Train(a)) => experiment(a),
        Some(PitchCommand::Test(a)) => test(a),
        Some(PitchCommand::Eval(a)) => eval(a),
        Some(PitchCommand::Report(a)) => report(a),
    }
}

/// The config from a file, then `--set` overrides, then flags, over the defaults of the
/// pitcher they name (`PitchConfig::defaults_for`): a key set nowhere takes its pitcher's
/// default.
fn resolve(a: &TrainArgs) -> Result<PitchConfig> {
    let text = match &a.config {
        Some(p) => Some((
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?,
            p.display().to_string(),
        )),
        None => None,
    };
    let over = |base: PitchConfig| -> Result<PitchConfig> {
        let base = match &text {
            Some((text, source)) => praxis_report::config_codec::overlay(&base, text, source)?,
            None => base,
        };
        overlay(a, base)
    };
    let pitcher = over(PitchConfig::default())?.pitcher;
    let cfg = over(PitchConfig::defaults_for(pitcher))?;
    cfg.validate()?;
    Ok(cfg)
}

/// `base` with `--set`, then the flags, laid over it.
fn overlay(a: &TrainArgs, base: PitchConfig) -> Result<PitchConfig> {
    let with_set = praxis_report::config_codec::overlay_pairs(&base, &a.set, "--set")?;
    Ok(a.hp.apply(with_set)?)
}

fn experiment(a: TrainArgs) -> Result<()> {
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("runs/pitch-{}", praxis_report::timestamp())));
    let mode = super::run_mode(&out, a.resume, a.overwrite)?;
    let cfg = if a.resume {
        let cfg: PitchConfig = super::resume_config(&out, &[], &[], |stored| overlay(&a, stored))?;
        cfg.validate()?;
        cfg
    } else {
        resolve(&a)?
    };
    // A signal ends the run at once: every finished stage is in its checkpoint already.
    super::watch_run(
        &out,
        Some(format!(
            "praxis pitch train --resume --out {}",
            out.display()
        )),
    );
    // The viewer opened first: a recording that cannot be made fails before the run.
    let mut viewer = a
        .viewer
        .wanted()
        .then(|| PitchViewer::open(&a.viewer))
        .transpose()?;
    let bar = super::spinner();
    let control = praxis_learn::TrainControl::new(mode, None);
    let summary = pitch::run_experiment_with(&cfg, &out, control, &mut |stage, n| {
        bar.set_message(format!("{stage}: {n} pitches"));
        bar.tick();
    })?;
    bar.finish_and_clear();
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "training: {} pitches, every training target hit by System 1: {}",
        summary.training_pitches,
        if summary.completed { "yes" } else { "no" }
    )?;
    writeln!(o, "final test: hits {}/9", summary.final_hits)?;
    writeln!(
        o,
        "5x5 grid: hits {}/25, random points: hits {}/{}",
        summary.grid_hits, summary.random_hits, summary.random_total
    )?;
    for b in &summary.baselines {
        if b.pitches == 0 {
            writeln!(o, "{}: {}", b.name, b.note)?;
            continue;
        }
        writeln!(
            o,
            "{}: {} pitches, last test {}/9{}",
            b.name,
            b.pitches,
            b.hits,
            if b.reached { "" } else { " (budget spent)" }
        )?;
    }
    writeln!(o, "run folder: {}", out.display())?;
    if let Some(v) = viewer.as_mut() {
        let model = ModelArgs {
            model: out.join("model"),
            seed: None,
            viewer: ViewArgs::default(),
        };
        let (s1, _, mut world) = load(&model)?;
        let r = v.test("final", &s1, &mut world, &board_targets(), HitRule::Board)?;
        writeln!(
            o,
            "final test as `pitch test` pitches it: hits {}/9",
            r.hits()
        )?;
    }
    if let Some(v) = viewer {
        v.finish(&mut o)?;
    }
    Ok(())
}

fn load(a: &ModelArgs) -> Result<(System1, PitchConfig, PitchWorld)> {
    let (s1, mut cfg) = System1::load(&a.model)?;
    cfg.seed = a.seed.unwrap_or(cfg.seed.wrapping_add(1));
    let world = PitchWorld::new(cfg.world())?;
    Ok((s1, cfg, world))
}

fn test(a: ModelArgs) -> Result<()> {
    let (s1, _, mut world) = load(&a)?;
    let r = tested(
        &a.viewer,
        "final",
        &s1,
        &mut world,
        &board_targets(),
        HitRule::Board,
    )?;
    let mut o = std::io::stdout().lock();
    for (k, p) in r.pitches.iter().enumerate() {
        writeln!(
            o,
            "board {}: landed ({:.3}, {:.3}), d = {:.4}, {}",
            k + 1,
            p.landed[0],
            p.landed[1],
            p.distance,
            if p.hit { "hit" } else { "miss" }
        )?;
    }
    writeln!(o, "final test: hits {}/9", r.hits())?;
    errors(&mut o, &r)
}

fn eval(a: EvalArgs) -> Result<()> {
    let (s1, cfg, mut world) = load(&a.model)?;
    let radius = a.hit_radius.unwrap_or(cfg.hit_radius);
    if !(radius.is_finite() && radius > 0.0) {
        anyhow::bail!("--hit-radius {radius}: must be a positive number");
    }
    let targets = read_targets(&a.targets)?;
    let r = tested(
        &a.model.viewer,
        "eval",
        &s1,
        &mut world,
        &targets,
        HitRule::Radius(radius),
    )?;
    let mut o = std::io::stdout().lock();
    writeln!(o, "hits: {}/{} (within {radius})", r.hits(), r.len())?;
    errors(&mut o, &r)
}

/// A test of System 1 at `targets`, shown or recorded when `viewer` asks for it.
fn tested(
    viewer: &ViewArgs,
    name: &str,
    s1: &System1,
    world: &mut PitchWorld,
    targets: &[[f64; 2]],
    rule: HitRule,
) -> Result<TestResult> {
    if !viewer.wanted() {
        return Ok(test_targets(name, s1, world, targets, rule)?);
    }
    let mut v = PitchViewer::open(viewer)?;
    let r = v.test(name, s1, world, targets, rule)?;
    v.finish(&mut std::io::stdout().lock())?;
    Ok(r)
}

/// Test pitches logged to Rerun: each pitch an episode of one step (the pitcher after
/// the throw, the boards with the target and the hit, the ball's flight and landing).
struct PitchViewer {
    #[cfg(feature = "viewer")]
    log: praxis_viewer::SceneLog,
    viewing: super::view::Viewing,
    #[cfg(feature = "viewer")]
    pitches: i64,
}

impl PitchViewer {
    #[cfg(feature = "viewer")]
    fn open(viewer: &ViewArgs) -> Result<PitchViewer> {
        let (log, viewing) = viewer.open("Pitch")?;
        Ok(PitchViewer {
            log,
            viewing,
            pitches: 0,
        })
    }

    #[cfg(not(feature = "viewer"))]
    fn open(viewer: &ViewArgs) -> Result<PitchViewer> {
        Err(viewer.refusal())
    }

    fn test(
        &mut self,
        name: &str,
        s1: &System1,
        world: &mut PitchWorld,
        targets: &[[f64; 2]],
        rule: HitRule,
    ) -> Result<TestResult> {
        let policy = |t: [f64; 2]| s1.predict(t);
        let r =
            pitch::test_policy_observed(name, &policy, world, targets, rule, &mut |w, t, o| {
                self.log_pitch(name, w, t, o)
            })?;
        Ok(r)
    }

    #[cfg(feature = "viewer")]
    fn log_pitch(
        &mut self,
        name: &str,
        world: &PitchWorld,
        target: [f64; 2],
        outcome: &praxis_env::tasks::pitch::PitchOutcome,
    ) -> Result<(), pitch::PitchError> {
        let wrap = |e: praxis_viewer::ViewerError| praxis_env::EnvError::Wrapper {
            wrapper: "RerunRecorder",
            why: e.to_string(),
        };
        let k = self.pitches;
        self.log.set_time(k, k);
        self.log
            .new_episode(&format!(
                "{name} pitch {k}: target ({:.3}, {:.3}), landed ({:.3}, {:.3})",
                target[0], target[1], outcome.square[0], outcome.square[1]
            ))
            .map_err(wrap)?;
        let view = world.view(target, Some(outcome))?;
        self.log.log_view(&view).map_err(wrap)?;
        let mut info = praxis_env::Info::new();
        info.number("distance", outcome.distance_to(target))
            .number("board", f64::from(outcome.board.unwrap_or(0)))
            .flag("on_square", outcome.on_square);
        self.log.log_numbers(None, &info).map_err(wrap)?;
        self.pitches += 1;
        Ok(())
    }

    #[cfg(not(feature = "viewer"))]
    fn log_pitch(
        &mut self,
        _: &str,
        _: &PitchWorld,
        _: [f64; 2],
        _: &praxis_env::tasks::pitch::PitchOutcome,
    ) -> Result<(), pitch::PitchError> {
        Ok(())
    }

    fn finish(self, out: &mut impl Write) -> Result<()> {
        self.viewing.finish(out)
    }
}

/// The line with a test's mean and largest error.
fn errors(o: &mut impl Write, r: &TestResult) -> Result<()> {
    writeln!(
        o,
        "mean error: {:.4}, max error: {:.4}",
        r.mean_distance(),
        r.max_distance()
    )?;
    Ok(())
}

fn report(a: ReportArgs) -> Result<()> {
    let text = pitch::redraw(&a.dir)?;
    std::io::stdout().lock().write_all(text.as_bytes())?;
    Ok(())
}
