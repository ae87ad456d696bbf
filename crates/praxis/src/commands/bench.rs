//! `praxis bench …`: in-process throughput measurements that peer scripts compare against
//! (`scripts/bench_fk_pybullet.sh` runs PyBullet's loop beside this one).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::{Args, Subcommand};
use nalgebra::Point3;
use praxis_robot::{
    CollisionChecker, DofMask, IkError, IkSolverBuilder, IkTarget, Jacobian, KinematicTree, bundled,
};
use rand::{Rng, SeedableRng};

/// Benchmark subcommands.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// FK, Jacobian, IK and collision-check throughput on the bundled Panda, on one thread.
    Kinematics(KinematicsArgs),
    /// Supervised IK: dataset samples/s, the MLP's epoch time, Algorithm 3.1 on 10⁶ samples.
    Ik(IkBenchArgs),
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
    }
}

fn kinematics(a: &KinematicsArgs) -> Result<()> {
    let model = bundled::panda();
    let kin = KinematicTree::new(&model);
    let ee = model.end_effector();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(a.seed);
    let all = DofMask::all(&model);
    let n = a.samples.max(1);
    let mut qs = vec![0.0; n * model.dof()];
    for row in qs.chunks_exact_mut(model.dof()) {
        row.copy_from_slice(model.rest_pose());
        all.sample(&model, &mut rng, row);
    }
    let mut frames = kin.frames_buffer();
    let mut sink = 0.0;

    let t = Instant::now();
    for row in qs.chunks_exact(model.dof()) {
        sink += kin.forward_link(row, ee, &mut frames)?.translation.z;
    }
    let fk_s = t.elapsed().as_secs_f64();

    let mut jac = Jacobian::zeros(model.dof());
    let t = Instant::now();
    for row in qs.chunks_exact(model.dof()) {
        sink += kin
            .jacobian(row, ee, &Point3::origin(), &mut frames, &mut jac)?
            .translation
            .x;
    }
    let jac_s = t.elapsed().as_secs_f64();

    let checker = CollisionChecker::new(&model)?;
    let mut scratch = checker.scratch();
    let mut colliding = 0usize;
    let t = Instant::now();
    for row in qs.chunks_exact(model.dof()) {
        colliding += usize::from(checker.check_with(row, &mut scratch)?.is_some());
    }
    let col_s = t.elapsed().as_secs_f64();

    let arm = bundled::PANDA_ARM;
    let mut solver = IkSolverBuilder::new(&model)
        .dof_mask(DofMask::from_names(&model, &arm)?)
        .seed(a.seed)
        .build();
    let m = a.ik_samples.clamp(1, n);
    let targets: Vec<_> = qs
        .chunks_exact(model.dof())
        .take(m)
        .map(|row| {
            kin.forward_link(row, ee, &mut frames)
                .map(|f| f.translation)
        })
        .collect::<Result<_, _>>()?;
    let mut solved = 0usize;
    let t = Instant::now();
    for target in &targets {
        match solver.solve(&IkTarget::Position(*target)) {
            Ok(_) => solved += 1,
            Err(IkError::NotConverged { .. }) => {}
            Err(e) => return Err(e.into()),
        }
    }
    let ik_s = t.elapsed().as_secs_f64();

    // Full pose (position and orientation of the grasp frame), all 9 DoF as TRAC-IK's benchmark.
    let poses: Vec<_> = qs
        .chunks_exact(model.dof())
        .take(m)
        .map(|row| {
            kin.forward_link(row, ee, &mut frames)
                .map(|f| f.to_isometry())
        })
        .collect::<Result<_, _>>()?;
    let mut pose_solver = IkSolverBuilder::new(&model).seed(a.seed).build();
    let mut pose_solved = 0usize;
    let t = Instant::now();
    for pose in &poses {
        match pose_solver.solve(&IkTarget::Pose(*pose)) {
            Ok(_) => pose_solved += 1,
            Err(IkError::NotConverged { .. }) => {}
            Err(e) => return Err(e.into()),
        }
    }
    let ik_pose_s = t.elapsed().as_secs_f64();
    std::hint::black_box(sink);

    let fk_per_s = n as f64 / fk_s;
    let figures = [
        ("fk_samples_per_s", fk_per_s),
        ("fk_ns_per_sample", 1e9 * fk_s / n as f64),
        ("jacobian_ns", 1e9 * jac_s / n as f64),
        ("collision_check_ns", 1e9 * col_s / n as f64),
        ("collision_fraction", colliding as f64 / n as f64),
        ("ik_ms_per_solve", 1e3 * ik_s / m as f64),
        ("ik_success_rate", solved as f64 / m as f64),
        ("ik_pose_ms_per_solve", 1e3 * ik_pose_s / m as f64),
        ("ik_pose_success_rate", pose_solved as f64 / m as f64),
    ];
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "praxis bench kinematics: bundled Panda, one thread, {n} random poses, {m} IK solves, seed {}",
        a.seed
    )?;
    for (k, v) in figures {
        writeln!(out, "  {k:<22} {v:.6}")?;
    }
    if let Some(path) = &a.out {
        let mut all = vec![
            ("samples", n as f64),
            ("ik_samples", m as f64),
            ("seed", a.seed as f64),
        ];
        all.extend(figures);
        super::write_json_figures(path, &all)?;
    }
    Ok(())
}

fn ik(a: &IkBenchArgs) -> Result<()> {
    use praxis_data::{Dataset, GeneratorBuilder, efficient};
    use praxis_nn::{Activation, Adam, Mlp};
    let model = bundled::panda();
    let arm = bundled::PANDA_ARM;
    let dir = std::env::temp_dir().join(format!("praxis-bench-ik-{}", std::process::id()));
    let path = dir.join("bench.h5");
    let mut figures: Vec<(String, f64)> = Vec::new();
    let mut o = std::io::stdout().lock();
    let threads = rayon::current_num_threads();
    for workers in [1, threads] {
        let g = GeneratorBuilder::new(&model)
            .dof(&arm)
            .samples(a.samples)
            .workers(workers)
            .build()?;
        let r = g.run(&path, |_| {})?;
        writeln!(
            o,
            "dataset, 7 DoF, FK + collision check + HDF5, {workers} worker(s): {:.0} samples/s ({:.2} % pruned)",
            r.samples_per_second(),
            100.0 * r.pruned_fraction()
        )?;
        figures.push((
            format!("dataset_samples_per_s_{workers}_workers"),
            r.samples_per_second(),
        ));
    }
    // Algorithm 3.1 on the dataset; its cost does not depend on where the energies come
    // from, so they are the squared joint distance from rest here (10⁶ dynamic moves would
    // take hours).
    let mut data = Dataset::read(&path)?;
    let rest = &model.rest_pose()[..7];
    data.energy = Some(
        (0..data.len())
            .map(|i| {
                data.joint_row(i)
                    .iter()
                    .zip(rest)
                    .map(|(q, r)| (q - r).powi(2))
                    .sum()
            })
            .collect(),
    );
    for eps in [0.1, 0.02] {
        let (_, r) = efficient(&data, eps, 0)?;
        writeln!(
            o,
            "efficient dataset (Algorithm 3.1) on {} samples, eps = {eps} m: {:.3} s, kept {:.2} %",
            r.input,
            r.seconds,
            100.0 * r.kept_fraction()
        )?;
        figures.push((format!("efficient_seconds_eps_{eps}"), r.seconds));
    }
    let _ = std::fs::remove_dir_all(&dir);
    // One epoch of the thesis network: MSE, Adam, data-parallel over the rayon pool.
    let n = a.epoch_samples.max(1);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let x: Vec<f32> = (0..3 * n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let y: Vec<f32> = (0..7 * n).map(|_| rng.random_range(-1.0..1.0)).collect();
    // The shard size of praxis-learn's supervised trainer.
    let shard = 256;
    for &batch in &a.batches {
        let mut net = Mlp::new(
            &[3, 256, 128, 7],
            Activation::Sigmoid,
            Activation::Identity,
            0,
        );
        let mut adam = Adam::new(net.num_params(), 0.01);
        let mut grads = vec![0.0f32; net.num_params()];
        let mut best = f64::INFINITY;
        for _ in 0..a.epochs.max(1) {
            let t = Instant::now();
            for start in (0..n).step_by(batch.max(1)) {
                let rows = batch.min(n - start);
                let xb = &x[3 * start..3 * (start + rows)];
                let yb = &y[7 * start..7 * (start + rows)];
                net.loss_and_gradient(xb, rows, shard, &mut grads, |first, out, g| {
                    let mut l = 0.0;
                    for (j, (o, gi)) in out.iter().zip(g.iter_mut()).enumerate() {
                        let d = o - yb[7 * first + j];
                        l += (d * d) as f64;
                        *gi = 2.0 * d / (7 * rows) as f32;
                    }
                    l
                });
                adam.step(net.params_mut(), &grads);
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        writeln!(
            o,
            "epoch of 3-256-128-7 (sigmoid, MSE, Adam), {n} samples, batch {batch}, {threads} threads: {:.3} s",
            best
        )?;
        figures.push((format!("epoch_seconds_batch_{batch}"), best));
    }
    if let Some(out) = &a.out {
        let refs: Vec<(&str, f64)> = figures.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        super::write_json_figures(out, &refs)?;
    }
    Ok(())
}
