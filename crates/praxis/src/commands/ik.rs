//! `praxis ik …`: supervised inverse kinematics (thesis §3.1) and its evaluation.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use praxis_data::Dataset;
use praxis_learn::ik::supervised::{self, SupervisedConfig};
use praxis_learn::ik::{IkController, numeric_ik, sample_targets};

use super::overrides::Overrides;

/// IK subcommands.
#[derive(Debug, Subcommand)]
pub enum IkCommand {
    /// Train the IK network on a dataset.
    Train(TrainArgs),
    /// Evaluate a trained network on held-out reachable targets (and the numeric solver).
    Eval(EvalArgs),
    /// The joint values a trained network commands for one target.
    Solve(SolveArgs),
    /// The morphology benchmark (thesis §3.1.5): `praxis benchmark` with the supervised
    /// learners and numeric IK on DoF sets growing one joint at a time (same flags, run
    /// folder and `--resume`).
    Morphology(MorphologyArgs),
    /// Cognition learning on the arm (seed 000 §V): the IK network as System 1, the PSO
    /// over the joints as System 2, every simulated reach counted, beside the same network
    /// trained on a random dataset of as many samples.
    Cognition(CognitionArgs),
}

/// Arguments of `ik cognition`: `ReachCognitionConfig`'s fields and the run folder.
#[derive(Debug, Args)]
pub struct CognitionArgs {
    /// The settings.
    #[command(flatten)]
    pub hp: Overrides<praxis_learn::ik::cognition::ReachCognitionConfig>,
    /// Run folder (default runs/ik-cognition-DOF-seedS-TIMESTAMP).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace a run already in the run folder (by default a folder holding one is refused).
    #[arg(long)]
    pub overwrite: bool,
}

/// Arguments of `ik morphology`: `praxis benchmark`'s, on the morphology grid.
#[derive(Debug, Args)]
pub struct MorphologyArgs {
    /// Largest DoF count (1–7): the DoF sets are the first 1, 2, … of SHOULDER, ELBOW,
    /// SHOULDER_ROT, WRIST, ELBOW_START_ROT, ELBOW_END_ROT, WRIST_ROT [default: 7].
    #[arg(long, conflicts_with = "dof_sets")]
    pub max_dof: Option<usize>,
    /// The benchmark's flags (learners default to supervised-joint, supervised-efficient,
    /// supervised-task and numeric).
    #[command(flatten)]
    pub benchmark: super::benchmark::BenchmarkArgs,
}

/// Arguments of `ik train` (the fields of `SupervisedConfig`).
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Dataset file (from `praxis dataset generate` or `efficient`; with `--resume`, the
    /// run's own).
    #[arg(long, required_unless_present = "resume")]
    pub data: Option<PathBuf>,
    /// Run folder (the network is saved in its model/ folder).
    #[arg(long)]
    pub out: PathBuf,
    /// Continue the run in `--out` from its checkpoint (written every 20 epochs and on
    /// Ctrl-C) with its own config.txt and dataset; the result is the uninterrupted run's.
    #[arg(long)]
    pub resume: bool,
    /// Replace a run already in the run folder (by default a folder holding one is refused).
    #[arg(long)]
    pub overwrite: bool,
    /// Bundled robot or URDF file (default: the dataset's robot).
    #[arg(long)]
    pub robot: Option<String>,
    /// The hyperparameters.
    #[command(flatten)]
    pub hp: Overrides<SupervisedConfig>,
}

/// A trained IK controller and the held-out targets to score it on (shared by `ik eval`
/// and `blackbox eval`: the same seed gives the same targets to both).
#[derive(Debug, Args)]
pub struct HeldOutArgs {
    /// A run folder or its model/ folder.
    #[arg(long)]
    pub model: PathBuf,
    /// Held-out reachable targets.
    #[arg(long, default_value_t = 1000)]
    pub targets: usize,
    /// Seed of the targets.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl HeldOutArgs {
    /// Load the controller and draw the targets.
    pub fn load(&self) -> Result<(IkController, Vec<[f64; 3]>)> {
        let controller = load(&self.model)?;
        let targets = sample_targets(&controller, self.targets.max(1), self.seed)?;
        Ok((controller, targets))
    }
}

/// Arguments of `ik eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The model and the targets.
    #[command(flatten)]
    pub held_out: HeldOutArgs,
    /// Also run the numeric IK solver on the same targets.
    #[arg(long)]
    pub numeric: bool,
}

/// Arguments of `ik solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    /// A run folder or its model/ folder.
    #[arg(long)]
    pub model: PathBuf,
    /// Target x y z (m).
    #[arg(num_args = 3, required = true, allow_hyphen_values = true, value_names = ["X", "Y", "Z"])]
    pub target: Vec<f64>,
}

/// Run an IK subcommand.
pub fn run(cmd: IkCommand) -> Result<()> {
    match cmd {
        IkCommand::Train(a) => train(a),
        IkCommand::Eval(a) => eval(a),
        IkCommand::Solve(a) => solve(a),
        IkCommand::Morphology(a) => morphology(a),
        IkCommand::Cognition(a) => cognition(a),
    }
}

fn train(a: TrainArgs) -> Result<()> {
    let mode = super::run_mode(&a.out, a.resume, a.overwrite)?;
    let (config, data_path) = if a.resume {
        let run: supervised::SupervisedRun = super::resume_config(
            &a.out,
            &[],
            &[("training.", "--")],
            |mut run: supervised::SupervisedRun| {
                run.training = a.hp.apply(run.training)?;
                Ok(run)
            },
        )?;
        if let Some(d) = &a.data
            && d != &run.dataset
        {
            bail!(
                "--data {}: the run in {} trained on {}",
                d.display(),
                a.out.display(),
                run.dataset.display()
            );
        }
        (run.training, run.dataset)
    } else {
        let data = a.data.clone().context("--data is required")?;
        (a.hp.config()?, data)
    };
    super::watch_run(&a.out, None);
    let data = Dataset::read(&data_path)?;
    let model = super::robot::load_robot(a.robot.as_deref().unwrap_or(&data.meta.robot))
        .context("the dataset's robot (pass --robot for a URDF file)")?;
    let bar = super::progress_bar(config.epochs as u64, "epochs");
    super::INTERRUPTIBLE.store(true, std::sync::atomic::Ordering::SeqCst);
    let control = supervised::TrainControl::new(mode, Some(&super::STOP));
    let result = supervised::train_with(
        &config,
        &model,
        &data,
        (&data_path, &a.out),
        control,
        |_, train, test| {
            bar.set_message(format!("train {train:.3e} test {test:.3e}"));
            bar.inc(1);
        },
    );
    super::INTERRUPTIBLE.store(false, std::sync::atomic::Ordering::SeqCst);
    bar.finish_and_clear();
    if let Err(praxis_learn::ik::IkLearnError::Interrupted { out }) = &result {
        eprintln!(
            "interrupted: checkpoint saved; continue with `praxis ik train --resume --out {}`",
            out.display()
        );
    }
    let report = result?;
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "supervised IK, {} loss, DoF {}: {} parameters, {} train / {} test samples",
        config.loss.as_str(),
        data.meta.dof_names.join(","),
        report.num_params,
        report.train_samples,
        report.test_samples
    )?;
    writeln!(
        o,
        "{} epochs in {:.1} s ({}): train loss {:.4e}, test loss {:.4e}",
        report.epochs,
        report.seconds,
        report.ended_by.describe(),
        report.train_loss,
        report.test_loss
    )?;
    writeln!(o, "held-out: {}", report.accuracy)?;
    writeln!(
        o,
        "inference {:.2} µs per target (batched)",
        report.us_per_query
    )?;
    writeln!(o, "run folder: {}", a.out.display())?;
    Ok(())
}

/// Load a trained controller from a run folder or its model/ folder.
pub fn load(p: &Path) -> Result<IkController> {
    Ok(IkController::load_run(p, super::robot_loader())?)
}

fn eval(a: EvalArgs) -> Result<()> {
    let (controller, targets) = a.held_out.load()?;
    let (acc, us) = supervised::evaluate_timed(&controller, &targets)?;
    let mut o = std::io::stdout().lock();
    writeln!(o, "network: {acc}")?;
    writeln!(
        o,
        "network: mean {:.1} mm, median {:.1} mm, p95 {:.1} mm, MSE {:.3e} m², {:.2} µs per target",
        acc.mean_error * 1e3,
        acc.median_error * 1e3,
        acc.p95_error * 1e3,
        acc.mse,
        us
    )?;
    if a.numeric {
        let n = numeric_ik(&controller, &targets, a.held_out.seed)?;
        writeln!(
            o,
            "numeric IK: mean {:.2} mm, median {:.2} mm, p95 {:.2} mm, crash rate {:.3}, {:.3} ms per target, {} not converged",
            n.accuracy.mean_error * 1e3,
            n.accuracy.median_error * 1e3,
            n.accuracy.p95_error * 1e3,
            n.accuracy.crash_rate,
            n.ms_per_query,
            n.not_converged
        )?;
    }
    Ok(())
}

fn solve(a: SolveArgs) -> Result<()> {
    let controller = load(&a.model)?;
    if a.target.iter().any(|v| !v.is_finite()) {
        anyhow::bail!(
            "the target must be three finite numbers, got {:?}",
            a.target
        );
    }
    let t = [a.target[0], a.target[1], a.target[2]];
    let q = controller.solve(t);
    let e = praxis_learn::ik::PoseErrors::new(&controller)?.of_poses(
        &controller,
        std::slice::from_ref(&q),
        &[t],
    );
    let model = controller.model();
    let mut o = std::io::stdout().lock();
    for &i in controller.mask().indices() {
        writeln!(o, "{} = {:.6}", model.actuated_joint(i).name, q[i])?;
    }
    let (d, crashed) = e[0];
    writeln!(
        o,
        "position error {:.2} mm{}",
        d * 1e3,
        if crashed { ", pose collides" } else { "" }
    )?;
    Ok(())
}

/// `ik morphology`: the benchmark on the morphology grid (`BenchmarkConfig::morphology`).
fn morphology(a: MorphologyArgs) -> Result<()> {
    use praxis_learn::benchmark::{BenchmarkConfig, growing_dof_sets};
    let max_dof = a
        .max_dof
        .unwrap_or(praxis_learn::benchmark::DOF_ORDER.len());
    let base = BenchmarkConfig::morphology(max_dof).context("--max-dof")?;
    let mut b = a.benchmark;
    if b.resume
        && let Some(k) = a.max_dof
    {
        // On resume `--max-dof` is the DoF sets it stands for, refused if they change.
        let sets = growing_dof_sets(k).context("--max-dof")?;
        b.dof_sets = Some(
            sets.iter()
                .map(|s| s.join(","))
                .collect::<Vec<_>>()
                .join(";"),
        );
    }
    super::benchmark::run_from(b, base, "ik-morphology")
}

fn cognition(a: CognitionArgs) -> Result<()> {
    let config = a.hp.config()?;
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/ik-cognition-{}-seed{}-{}",
            config.dof.join("_"),
            config.seed,
            praxis_report::timestamp()
        ))
    });
    let mode = super::run_mode(&out, false, a.overwrite)?;
    let model = praxis_robot::bundled::panda();
    let bar = super::spinner();
    let report = praxis_learn::ik::cognition::train(&config, &model, &out, mode, &mut |reaches| {
        bar.set_message(format!("{reaches} reaches"));
        bar.tick();
    })?;
    bar.finish_and_clear();
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "cognition learning on the arm, DoF {}: {} training targets",
        config.dof.join(","),
        config.targets
    )?;
    write!(o, "{}", report.text())?;
    writeln!(o, "run folder: {}", out.display())?;
    Ok(())
}
