//! `praxis dataset …`: the IK datasets of thesis §3.1.4 (generator, efficient dataset).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, Subcommand};
use praxis_data::{Dataset, EnergyConfig, GeneratorBuilder, efficient};

/// Dataset subcommands.
#[derive(Debug, Subcommand)]
pub enum DatasetCommand {
    /// Generate (joints, gripper position[, energy]) samples in parallel into an HDF5 file.
    Generate(GenerateArgs),
    /// Keep the minimum-energy sample of every ε-cluster (thesis Algorithm 3.1).
    Efficient(EfficientArgs),
    /// Show a dataset file's attributes and sizes.
    Info(InfoArgs),
}

/// Arguments of `dataset generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Bundled robot name or URDF file.
    #[arg(long, default_value = "panda")]
    pub robot: String,
    /// Enabled joints (names or aliases); the others stay at rest.
    #[arg(long, value_delimiter = ',', num_args = 1.., default_value = "SHOULDER,ELBOW")]
    pub dof: Vec<String>,
    /// Joint vectors to draw (pruned ones included).
    #[arg(long, default_value_t = 1_000_000)]
    pub samples: u64,
    /// Producer threads (default: one per core).
    #[arg(long)]
    pub workers: Option<usize>,
    /// Draws per seeded chunk (the file depends on seed and chunk, not on workers;
    /// default 4096, or 64 with --energy).
    #[arg(long)]
    pub chunk: Option<usize>,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Also compute each sample's energy from rest by dynamic simulation (far slower).
    #[arg(long)]
    pub energy: bool,
    /// Output file.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the output file if it exists (by default an existing file is refused).
    #[arg(long)]
    pub overwrite: bool,
}

/// Arguments of `dataset efficient`.
#[derive(Debug, Args)]
pub struct EfficientArgs {
    /// Input dataset (with an energy column).
    pub input: PathBuf,
    /// Cluster radius ε (m).
    #[arg(long, default_value_t = 0.1)]
    pub epsilon: f64,
    /// Seed of the random draws.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output file.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the output file if it exists (by default an existing file is refused).
    #[arg(long)]
    pub overwrite: bool,
}

/// Arguments of `dataset info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The dataset file.
    pub file: PathBuf,
}

/// Run a dataset subcommand.
pub fn run(cmd: DatasetCommand) -> Result<()> {
    match cmd {
        DatasetCommand::Generate(a) => generate(a),
        DatasetCommand::Efficient(a) => efficient_cmd(a),
        DatasetCommand::Info(a) => info(a),
    }
}

fn generate(a: GenerateArgs) -> Result<()> {
    super::check_new_file(&a.out, a.overwrite, &[])?;
    let model = super::robot::load_robot(&a.robot)?;
    let mut builder = GeneratorBuilder::new(&model)
        .dof(&a.dof)
        .samples(a.samples)
        .seed(a.seed)
        .energy(a.energy.then(EnergyConfig::default));
    if let Some(w) = a.workers {
        builder = builder.workers(w);
    }
    if let Some(c) = a.chunk {
        builder = builder.chunk(c);
    }
    let generator = builder.build()?;
    let bar = super::progress_bar(a.samples, "samples");
    super::watch_partial(&a.out);
    super::INTERRUPTIBLE.store(true, std::sync::atomic::Ordering::SeqCst);
    let report = generator.run_until(&a.out, |drawn| bar.set_position(drawn), &super::STOP);
    bar.finish_and_clear();
    let report = report?;
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "{} samples drawn for {} DoF {} in {:.2} s ({:.0} samples/s{})",
        report.drawn,
        model.name(),
        a.dof.join(","),
        report.seconds,
        report.samples_per_second(),
        if a.energy { ", with energy" } else { "" }
    )?;
    writeln!(
        o,
        "pruned {:.2} % ({} below the floor, {} self-collisions); kept {}",
        100.0 * report.pruned_fraction(),
        report.pruned_floor,
        report.pruned_self_collision,
        report.kept
    )?;
    if a.energy && report.unsettled > 0 {
        writeln!(
            o,
            "{} moves had not settled after 4 s (energy up to then)",
            report.unsettled
        )?;
    }
    writeln!(o, "wrote {}", a.out.display())?;
    Ok(())
}

fn efficient_cmd(a: EfficientArgs) -> Result<()> {
    super::check_new_file(&a.out, a.overwrite, &[&a.input])?;
    let data = Dataset::read(&a.input)?;
    if data.energy.is_none() {
        return Err(praxis_data::DataError::NoEnergy { path: a.input }.into());
    }
    // Ctrl-C stops before the output is written (the selection is deterministic: a rerun
    // makes the same file); once writing began, it completes, so neither a partial file
    // nor a file under the final name is left half-written.
    use std::sync::atomic::Ordering;
    super::watch_partial(&a.out);
    super::INTERRUPTIBLE.store(true, Ordering::SeqCst);
    let (out, report) = efficient(&data, a.epsilon, a.seed)?;
    if super::STOP.load(Ordering::SeqCst) {
        return Err(praxis_data::DataError::Interrupted { path: a.out }.into());
    }
    out.write(&a.out)?;
    super::INTERRUPTIBLE.store(false, Ordering::SeqCst);
    if super::STOP.load(Ordering::SeqCst) {
        eprintln!(
            "interrupted while writing: {} was completed first",
            a.out.display()
        );
    }
    writeln!(
        std::io::stdout().lock(),
        "kept {} of {} samples ({:.2} %, ε = {} m, largest cluster {}) in {:.3} s\nwrote {}",
        report.kept,
        report.input,
        100.0 * report.kept_fraction(),
        a.epsilon,
        report.largest_cluster,
        report.seconds,
        a.out.display()
    )?;
    Ok(())
}

fn info(a: InfoArgs) -> Result<()> {
    let d = Dataset::read(&a.file)?;
    let m = &d.meta;
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "{}: {} samples, kind {}",
        a.file.display(),
        d.len(),
        m.kind.as_str()
    )?;
    writeln!(
        o,
        "robot {}, DoF {}, end effector {}",
        m.robot,
        m.dof_names.join(","),
        m.end_effector
    )?;
    writeln!(
        o,
        "seed {}, drawn {}, pruned {} below the floor and {} self-collisions ({:.2} %)",
        m.seed,
        m.drawn,
        m.pruned_floor,
        m.pruned_self_collision,
        100.0 * m.pruned_fraction()
    )?;
    if let Some(e) = &d.energy {
        let mean = e.iter().sum::<f64>() / e.len().max(1) as f64;
        let max = e.iter().copied().fold(0.0, f64::max);
        writeln!(o, "energy: mean {mean:.3} J, max {max:.3} J")?;
    }
    if let Some(eps) = m.epsilon {
        writeln!(o, "efficient dataset, ε = {eps} m")?;
    }
    writeln!(o, "written by praxis {}", m.praxis_version)?;
    Ok(())
}
