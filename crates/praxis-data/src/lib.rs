//! # praxis-data
//!
//! The supervised-learning datasets of the thesis (seed 001, §3.1.4): joint vectors of the
//! enabled DoFs drawn uniformly within their limits, the gripper position each reaches
//! (forward kinematics, the thesis's reset-based simulation), and optionally the energy
//! spent moving there from rest (a dynamic simulation with the exact applied torques,
//! Eq 3.6–3.9).
//!
//! - [`Dataset`]: the samples and their [`DatasetMeta`]; read and written as HDF5 files
//!   that h5py opens ([`Dataset::read`], [`Dataset::write`], [`DatasetWriter`] for
//!   chunked appends).
//! - [`Generator`]: the producer–consumer generator of Fig 3.1 — worker threads draw
//!   samples in seeded chunks, one writer appends them in order, so the file is the same
//!   for any worker count.
//! - [`EnergySim`]: the work Σ|τ·ω·Δt| of a move from rest to a pose.
//! - [`efficient`]: Algorithm 3.1, the minimum-energy sample of each ε-cluster.
//! - [`DemoWriter`], [`record_demos`]: demonstrations (a scripted expert's episodes) in
//!   robomimic's HDF5 layout.
#![warn(missing_docs)]

use std::path::PathBuf;

pub use self::dataset::{Dataset, DatasetKind, DatasetMeta};
pub use self::demos::{Demo, DemoPolicy, DemoReport, DemoWriter, record_demos};
pub use self::efficient::{EfficientReport, efficient};
pub use self::energy_sim::{EnergyConfig, EnergySim};
pub use self::generator::{
    DEFAULT_CHUNK, DEFAULT_ENERGY_CHUNK, GenerateReport, Generator, GeneratorBuilder,
};
pub use self::hdf5_io::{DatasetWriter, partial_path};

mod dataset;
mod demos;
mod efficient;
mod energy_sim;
mod generator;
mod hdf5_io;

/// Errors of dataset generation, reading and writing.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A file could not be created, read, renamed or removed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The HDF5 layer refused the file (not HDF5, truncated, unsupported).
    #[error("{path}: not a readable HDF5 dataset: {why}")]
    Hdf5 {
        /// The file.
        path: PathBuf,
        /// What the HDF5 reader reported.
        why: String,
    },
    /// The HDF5 layer could not write the file (a `.partial` name is the file's own until
    /// it is complete).
    #[error("{path}: could not write the HDF5 file: {why}")]
    Hdf5Write {
        /// The file being written.
        path: PathBuf,
        /// What the HDF5 writer reported.
        why: String,
    },
    /// A dataset or attribute the format requires is missing.
    #[error(
        "{path}: missing {what} '{name}' (a praxis dataset has cartesian, joints and the robot/dof_names attributes)"
    )]
    Missing {
        /// The file.
        path: PathBuf,
        /// "dataset" or "attribute".
        what: &'static str,
        /// Its name.
        name: String,
    },
    /// A dataset has the wrong shape.
    #[error("{path}: dataset '{name}' has shape {found:?}, expected {expected}")]
    Shape {
        /// The file.
        path: PathBuf,
        /// The dataset.
        name: String,
        /// What was expected.
        expected: String,
        /// What the file holds.
        found: Vec<usize>,
    },
    /// A value is NaN or infinite.
    #[error("{path}: dataset '{name}' row {row} holds a non-finite value")]
    NotFinite {
        /// The file.
        path: PathBuf,
        /// The dataset.
        name: String,
        /// The first bad row.
        row: usize,
    },
    /// An operation needs the energy column and the dataset has none.
    #[error("{path}: the dataset has no 'energy' column; generate it with --energy")]
    NoEnergy {
        /// The file (or "<memory>").
        path: PathBuf,
    },
    /// The environment a recording drives failed.
    #[error(transparent)]
    Env(#[from] praxis_env::EnvError),
    /// A bad parameter.
    #[error("invalid {field}: {why}")]
    Config {
        /// The parameter.
        field: &'static str,
        /// What is wrong.
        why: String,
    },
    /// The robot model refused a DoF name or could not build its collision shapes.
    #[error(transparent)]
    Model(Box<praxis_robot::ModelError>),
    /// A joint or link look-up failed.
    #[error(transparent)]
    Lookup(#[from] praxis_robot::LookupError),
    /// The energy simulation failed.
    #[error(transparent)]
    Sim(#[from] praxis_sim::SimError),
    /// The run was stopped (Ctrl-C) before it finished; nothing was left behind.
    #[error("{path}: interrupted before it was complete; nothing was written")]
    Interrupted {
        /// The file that was being written.
        path: PathBuf,
    },
    /// A worker thread panicked (a bug; the partial file is left under its temporary name).
    #[error("a dataset worker thread stopped unexpectedly")]
    Worker,
}

impl From<praxis_robot::ModelError> for DataError {
    fn from(e: praxis_robot::ModelError) -> Self {
        DataError::Model(Box::new(e))
    }
}
