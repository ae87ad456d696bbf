//! The supervised-IK pipeline's throughput (`praxis bench ik`): dataset generation,
//! Algorithm 3.1, and one training epoch of the thesis network.

use std::path::Path;
use std::time::Instant;

use praxis_data::{Dataset, GeneratorBuilder, efficient};
use praxis_nn::{Activation, Adam, Mlp};
use praxis_robot::RobotModel;
use rand::{Rng, SeedableRng};

use super::IkLearnError;

/// Dataset generation with some number of workers.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetThroughput {
    /// Worker threads.
    pub workers: usize,
    /// Samples (FK + collision check + HDF5) per second.
    pub samples_per_second: f64,
    /// Fraction of draws pruned as colliding.
    pub pruned_fraction: f64,
}

/// Algorithm 3.1 at one ε.
#[derive(Debug, Clone, PartialEq)]
pub struct EfficientThroughput {
    /// ε (m).
    pub epsilon: f64,
    /// Input samples.
    pub input: usize,
    /// Wall time (s).
    pub seconds: f64,
    /// Fraction of samples kept.
    pub kept_fraction: f64,
}

/// One training epoch at one batch size.
#[derive(Debug, Clone, PartialEq)]
pub struct EpochThroughput {
    /// Samples per Adam step.
    pub batch: usize,
    /// Samples per epoch.
    pub samples: usize,
    /// The best wall time of the timed epochs (s).
    pub seconds: f64,
}

/// What [`ik_throughput`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct IkThroughput {
    /// Dataset generation with 1 worker and with the pool's threads.
    pub datasets: Vec<DatasetThroughput>,
    /// Algorithm 3.1 at ε = 0.1 and 0.02 m.
    pub efficient: Vec<EfficientThroughput>,
    /// An epoch of the 3-256-128-7 network per batch size.
    pub epochs: Vec<EpochThroughput>,
    /// Threads of the rayon pool.
    pub threads: usize,
}

impl IkThroughput {
    /// The figures by name (for JSON).
    pub fn figures(&self) -> Vec<(String, f64)> {
        let mut f = Vec::new();
        for d in &self.datasets {
            let key = format!("dataset_samples_per_s_{}_workers", d.workers);
            f.push((key, d.samples_per_second));
        }
        for e in &self.efficient {
            f.push((format!("efficient_seconds_eps_{}", e.epsilon), e.seconds));
        }
        for e in &self.epochs {
            f.push((format!("epoch_seconds_batch_{}", e.batch), e.seconds));
        }
        f
    }
}

/// Measure the pipeline on `model`'s joints `dof`: `samples` dataset draws (written to a
/// scratch file in `scratch_dir`), Algorithm 3.1 on them, and `epochs` timed epochs of
/// `epoch_samples` random samples per batch size in `batches`.
pub fn ik_throughput(
    model: &RobotModel,
    dof: &[&str],
    scratch_dir: &Path,
    samples: u64,
    epoch_samples: usize,
    batches: &[usize],
    epochs: usize,
) -> Result<IkThroughput, IkLearnError> {
    let path = scratch_dir.join("bench.h5");
    let threads = rayon::current_num_threads();
    let mut datasets = Vec::new();
    for workers in [1, threads] {
        let g = GeneratorBuilder::new(model)
            .dof(dof)
            .samples(samples)
            .workers(workers)
            .build()?;
        let r = g.run(&path, |_| {})?;
        datasets.push(DatasetThroughput {
            workers,
            samples_per_second: r.samples_per_second(),
            pruned_fraction: r.pruned_fraction(),
        });
    }
    // Algorithm 3.1's cost does not depend on where the energies come from, so they are
    // the squared joint distance from rest here (10⁶ dynamic moves would take hours).
    let mut data = Dataset::read(&path)?;
    let rest = &model.rest_pose()[..dof.len().min(model.dof())];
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
    let mut eff = Vec::new();
    for epsilon in [0.1, 0.02] {
        let (_, r) = efficient(&data, epsilon, 0)?;
        eff.push(EfficientThroughput {
            epsilon,
            input: r.input,
            seconds: r.seconds,
            kept_fraction: r.kept_fraction(),
        });
    }
    let _ = std::fs::remove_file(&path);
    // One epoch of the thesis network: MSE, Adam, data-parallel over the rayon pool.
    let n = epoch_samples.max(1);
    let out = dof.len();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let x: Vec<f32> = (0..3 * n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let y: Vec<f32> = (0..out * n).map(|_| rng.random_range(-1.0..1.0)).collect();
    // The shard size of the supervised trainer.
    let shard = 256;
    let mut timed_epochs = Vec::new();
    for &batch in batches {
        let mut net = Mlp::new(
            &[3, 256, 128, out],
            Activation::Sigmoid,
            Activation::Identity,
            0,
        );
        let mut adam = Adam::new(net.num_params(), 0.01);
        let mut grads = vec![0.0f32; net.num_params()];
        let mut best = f64::INFINITY;
        for _ in 0..epochs.max(1) {
            let t = Instant::now();
            for start in (0..n).step_by(batch.max(1)) {
                let rows = batch.min(n - start);
                let xb = &x[3 * start..3 * (start + rows)];
                let yb = &y[out * start..out * (start + rows)];
                net.loss_and_gradient(xb, rows, shard, &mut grads, |first, o, g| {
                    let mut l = 0.0;
                    for (j, (o, gi)) in o.iter().zip(g.iter_mut()).enumerate() {
                        let d = o - yb[out * first + j];
                        l += (d * d) as f64;
                        *gi = 2.0 * d / (out * rows) as f32;
                    }
                    l
                });
                adam.step(net.params_mut(), &grads);
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        timed_epochs.push(EpochThroughput {
            batch,
            samples: n,
            seconds: best,
        });
    }
    Ok(IkThroughput {
        datasets,
        efficient: eff,
        epochs: timed_epochs,
        threads,
    })
}
