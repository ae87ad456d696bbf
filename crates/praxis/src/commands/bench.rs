//! `praxis bench …`: in-process throughput measurements that peer scripts compare against
//! (`scripts/bench_fk_pybullet.sh` runs PyBullet's loop beside this one).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, Subcommand};
use praxis_robot::bundled;

/// Benchmark subcommands.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// FK, Jacobian, IK and collision-check throughput on the bundled Panda, on one thread.
    Kinematics(KinematicsArgs),
    /// Supervised IK: dataset samples/s, the MLP's epoch time, Algorithm 3.1 on 10⁶ samples.
    Ik(IkBenchArgs),
    /// Physics steps/s of the 9-DoF Panda under computed-torque position control: the
    /// joint-space backend (semi-implicit Euler, RK4) and rapier, one thread.
    Physics(PhysicsBenchArgs),
}

/// Arguments of `bench physics`.
#[derive(Debug, Args)]
pub struct PhysicsBenchArgs {
    /// Physics timesteps (s).
    #[arg(long, value_delimiter = ',', num_args = 1.., default_value = "0.001,0.002,0.0041666666666666667")]
    pub dt: Vec<f64>,
    /// Steps timed per backend and timestep.
    #[arg(long, default_value_t = 20_000)]
    pub steps: usize,
    /// Also write the figures as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
}

/// Arguments of `bench ik`.
#[derive(Debug, Args)]
pub struct IkBenchArgs {
    /// Dataset draws (7 arm DoFs, FK + collision check, written to HDF5).
    #[arg(long, default_value_t = 1_000_000)]
    pub samples: u64,
    /// Samples per training epoch of the 3-256-128-7 network.
    #[arg(long, default_value_t = 200_000)]
    pub epoch_samples: usize,
    /// Batch sizes of the epoch measurement.
    #[arg(long, value_delimiter = ',', default_value = "1000,100000")]
    pub batches: Vec<usize>,
    /// Epochs timed per batch size (the best is reported).
    #[arg(long, default_value_t = 3)]
    pub epochs: usize,
    /// Also write the figures as JSON here.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
}

/// Arguments of `bench kinematics`.
#[derive(Debug, Args)]
pub struct KinematicsArgs {
    /// Random joint vectors (uniform within the limits) per measurement.
    #[arg(long, default_value_t = 200_000)]
    pub samples: usize,
    /// IK solves of each kind: position-only with the 7 arm joints, and full pose with all
    /// joints (targets = FK of random in-limit poses).
    #[arg(long, default_value_t = 20_000)]
    pub ik_samples: usize,
    /// Seed of the random poses.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Also write the figures as JSON here.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
}

/// Run a bench subcommand.
pub fn run(cmd: BenchCommand) -> Result<()> {
    match cmd {
        BenchCommand::Kinematics(a) => kinematics(&a),
        BenchCommand::Ik(a) => ik(&a),
        BenchCommand::Physics(a) => physics(&a),
    }
}

fn physics(a: &PhysicsBenchArgs) -> Result<()> {
    if let Some(out) = &a.out {
        super::check_writable(out)?;
    }
    if let Some(bad) = a.dt.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
        anyhow::bail!("--dt {bad}: timesteps must be positive");
    }
    let model = bundled::panda();
    let mut rows = Vec::new();
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "praxis bench physics: bundled Panda (9 DoF), computed-torque position control, one thread, {} steps each",
        a.steps
    )?;
    writeln!(
        out,
        "  {:>10} {:>22} {:>22} {:>16}",
        "dt (s)", "articulated (Euler)", "articulated (RK4)", "rapier"
    )?;
    for &dt in &a.dt {
        let t = praxis_sim::physics_throughput(&model, dt, a.steps)?;
        writeln!(
            out,
            "  {:>10.6} {:>22.0} {:>22.0} {:>16.0}",
            dt, t.articulated_steps_per_s, t.articulated_rk4_steps_per_s, t.rapier_steps_per_s
        )?;
        rows.push(t);
    }
    if let Some(path) = &a.out {
        let text = serde_json::to_string_pretty(&rows)?;
        praxis_report::write_atomic(path, text.as_bytes())?;
    }
    Ok(())
}

fn kinematics(a: &KinematicsArgs) -> Result<()> {
    if let Some(out) = &a.out {
        super::check_writable(out)?;
    }
    let model = bundled::panda();
    let t = praxis_robot::survey::kinematics_throughput(
        &model,
        &bundled::PANDA_ARM,
        a.samples,
        a.ik_samples,
        a.seed,
    )?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "praxis bench kinematics: bundled Panda, one thread, {} random poses, {} IK solves, seed {}",
        t.samples, t.ik_samples, a.seed
    )?;
    let figures = t.figures();
    for (k, v) in &figures[2..] {
        writeln!(out, "  {k:<22} {v:.6}")?;
    }
    if let Some(path) = &a.out {
        let mut all = figures;
        all.push(("seed", a.seed as f64));
        super::write_json_figures(path, &all)?;
    }
    Ok(())
}

fn ik(a: &IkBenchArgs) -> Result<()> {
    if let Some(out) = &a.out {
        super::check_writable(out)?;
    }
    let dir = std::env::temp_dir().join(format!("praxis-bench-ik-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let t = praxis_learn::ik::throughput::ik_throughput(
        &bundled::panda(),
        &bundled::PANDA_ARM,
        &dir,
        a.samples,
        a.epoch_samples,
        &a.batches,
        a.epochs,
    );
    let _ = std::fs::remove_dir_all(&dir);
    let t = t?;
    let mut o = std::io::stdout().lock();
    for d in &t.datasets {
        writeln!(
            o,
            "dataset, 7 DoF, FK + collision check + HDF5, {} worker(s): {:.0} samples/s ({:.2} % pruned)",
            d.workers,
            d.samples_per_second,
            100.0 * d.pruned_fraction
        )?;
    }
    for e in &t.efficient {
        writeln!(
            o,
            "efficient dataset (Algorithm 3.1) on {} samples, eps = {} m: {:.3} s, kept {:.2} %",
            e.input,
            e.epsilon,
            e.seconds,
            100.0 * e.kept_fraction
        )?;
    }
    for e in &t.epochs {
        writeln!(
            o,
            "epoch of 3-256-128-7 (sigmoid, MSE, Adam), {} samples, batch {}, {} threads: {:.3} s",
            e.samples, e.batch, t.threads, e.seconds
        )?;
    }
    if let Some(out) = &a.out {
        let figures = t.figures();
        let refs: Vec<(&str, f64)> = figures.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        super::write_json_figures(out, &refs)?;
    }
    Ok(())
}
