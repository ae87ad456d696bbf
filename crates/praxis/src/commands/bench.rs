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
    /// Gradient steps/s of SAC, TD3 or TQC on random minibatches of given shapes (no env,
    /// no sampling): the NN core's cost of one update, which `scripts/bench_her_sb3.sh`
    /// sets beside PyTorch's.
    Offpolicy(OffPolicyBenchArgs),
}

/// Arguments of `bench offpolicy`.
#[derive(Debug, Args)]
pub struct OffPolicyBenchArgs {
    /// The learner: sac, td3 or tqc.
    #[arg(long, default_value = "tqc")]
    pub algo: String,
    /// Observation length (PandaPush-v3's flat observation: 25).
    #[arg(long, default_value_t = 25)]
    pub obs_dim: usize,
    /// Action length.
    #[arg(long, default_value_t = 4)]
    pub act_dim: usize,
    /// Hidden layers of the actor and of each critic.
    #[arg(long, value_delimiter = ',', num_args = 1.., default_value = "512,512,512")]
    pub hidden: Vec<usize>,
    /// Critics.
    #[arg(long, default_value_t = 2)]
    pub n_critics: usize,
    /// Minibatch sizes, each timed.
    #[arg(long, value_delimiter = ',', num_args = 1.., default_value = "256,2048")]
    pub batch_size: Vec<usize>,
    /// Gradient steps timed per batch size (after 2 untimed).
    #[arg(long, default_value_t = 20)]
    pub updates: usize,
    /// Also write the figures as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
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
        BenchCommand::Offpolicy(a) => offpolicy(&a),
    }
}

fn offpolicy(a: &OffPolicyBenchArgs) -> Result<()> {
    use praxis_learn::offpolicy::{
        Algo, Minibatch, Networks, OffPolicyConfig, Scratch, gradient_step,
    };
    use rand::{Rng, SeedableRng};
    if let Some(out) = &a.out {
        super::check_writable(out)?;
    }
    let algo = Algo::parse(&a.algo).ok_or_else(|| {
        anyhow::anyhow!("--algo: unknown '{}' (expected sac, td3 or tqc)", a.algo)
    })?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "praxis bench offpolicy: {} gradient steps, obs {} act {}, hidden {:?}, {} critics, {} threads",
        algo.as_str().to_uppercase(),
        a.obs_dim,
        a.act_dim,
        a.hidden,
        a.n_critics,
        rayon::current_num_threads()
    )?;
    let mut rows = Vec::new();
    for &batch in &a.batch_size {
        let config = OffPolicyConfig {
            algo,
            hidden: a.hidden.clone(),
            n_critics: a.n_critics,
            batch_size: batch,
            ..OffPolicyConfig::default()
        };
        config.check()?;
        let mut nets = Networks::new(&config, a.obs_dim, a.act_dim);
        let mut opt = nets.optimisers(config.learning_rate);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut draw = |n: usize, lo: f32, hi: f32| -> Vec<f32> {
            (0..n).map(|_| rng.random_range(lo..hi)).collect()
        };
        let mb = Minibatch {
            rows: batch,
            obs: draw(batch * a.obs_dim, -1.0, 1.0),
            actions: draw(batch * a.act_dim, -1.0, 1.0),
            rewards: draw(batch, -1.0, 0.0),
            next_obs: draw(batch * a.obs_dim, -1.0, 1.0),
            not_done: vec![1.0; batch],
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        // On a rayon worker, as training runs (a pass's shards then reach the other workers
        // through their deques, not the global injector).
        let mut scratch = Scratch::default();
        let timed = rayon::scope(|_| {
            let mut timed = std::time::Duration::ZERO;
            for k in 0..a.updates + 2 {
                let t = std::time::Instant::now();
                gradient_step(
                    &mut nets,
                    &mut opt,
                    &mb,
                    &config,
                    k as u64 + 1,
                    &mut scratch,
                    &mut rng,
                );
                if k >= 2 {
                    timed += t.elapsed();
                }
            }
            timed
        });
        let per = timed.as_secs_f64() / a.updates.max(1) as f64;
        writeln!(
            out,
            "  batch {batch:>5}: {:>9.2} ms per gradient step ({:.1} steps/s)",
            per * 1e3,
            1.0 / per
        )?;
        rows.push(serde_json::json!({"batch_size": batch, "seconds_per_update": per}));
    }
    if let Some(path) = &a.out {
        let doc = serde_json::json!({
            "algo": algo.as_str(), "obs_dim": a.obs_dim, "act_dim": a.act_dim,
            "hidden": a.hidden, "n_critics": a.n_critics, "rows": rows,
        });
        praxis_report::write_atomic(path, serde_json::to_string_pretty(&doc)?.as_bytes())?;
    }
    Ok(())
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
