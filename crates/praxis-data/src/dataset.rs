//! A dataset in memory: samples (cartesian, joints, energy) and what produced them.

use std::path::Path;

use crate::DataError;

/// Which dataset of the thesis a file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DatasetKind {
    /// D (Eq 3.5) or D_energy (Eq 3.10): uniformly drawn joint vectors.
    Plain,
    /// D_efficient: the minimum-energy sample of each ε-cluster (Algorithm 3.1).
    Efficient,
}

impl DatasetKind {
    /// The name stored in the file's `kind` attribute.
    pub fn as_str(self) -> &'static str {
        match self {
            DatasetKind::Plain => "plain",
            DatasetKind::Efficient => "efficient",
        }
    }

    /// Parse a `kind` attribute.
    pub fn parse(s: &str) -> Option<DatasetKind> {
        match s {
            "plain" => Some(DatasetKind::Plain),
            "efficient" => Some(DatasetKind::Efficient),
            _ => None,
        }
    }
}

/// What produced a dataset; stored as attributes of the HDF5 file's root group.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetMeta {
    /// The robot (`robot`): a bundled robot's name, or the URDF file's absolute path.
    pub robot: String,
    /// SHA-256 of the URDF the robot was loaded from (`urdf_sha256`; none when bundled).
    pub urdf_sha256: Option<String>,
    /// The enabled joints, in column order of `joints` (`dof_names`).
    pub dof_names: Vec<String>,
    /// The link whose origin `cartesian` holds (`end_effector`).
    pub end_effector: String,
    /// The generator's seed (`seed`).
    pub seed: u64,
    /// Plain or efficient (`kind`).
    pub kind: DatasetKind,
    /// Joint vectors drawn, pruned ones included (`drawn`).
    pub drawn: u64,
    /// Drawn samples pruned because a link reached below the floor (`pruned_floor`).
    pub pruned_floor: u64,
    /// Drawn samples pruned because two links collided (`pruned_self_collision`).
    pub pruned_self_collision: u64,
    /// How the energy column was computed, when there is one (`energy_definition`).
    pub energy_definition: Option<String>,
    /// Cluster radius of an efficient dataset (m) (`epsilon`).
    pub epsilon: Option<f64>,
    /// The praxis version that wrote the file (`praxis_version`).
    pub praxis_version: String,
}

impl DatasetMeta {
    /// Metadata for a new dataset of `robot` with joints `dof_names`.
    pub fn new(robot: &str, dof_names: &[String], end_effector: &str, seed: u64) -> DatasetMeta {
        DatasetMeta {
            robot: robot.to_owned(),
            urdf_sha256: None,
            dof_names: dof_names.to_vec(),
            end_effector: end_effector.to_owned(),
            seed,
            kind: DatasetKind::Plain,
            drawn: 0,
            pruned_floor: 0,
            pruned_self_collision: 0,
            energy_definition: None,
            epsilon: None,
            praxis_version: env!("CARGO_PKG_VERSION").to_owned(),
        }
    }

    /// Fraction of drawn samples pruned (floor or self-collision).
    pub fn pruned_fraction(&self) -> f64 {
        (self.pruned_floor + self.pruned_self_collision) as f64 / self.drawn.max(1) as f64
    }
}

/// Samples of the forward-kinematics map: the row `i` of `cartesian` is where the
/// end effector is when the enabled joints take row `i` of `joints` (others at rest).
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// What produced the samples.
    pub meta: DatasetMeta,
    /// End-effector positions (m), one per sample.
    pub cartesian: Vec<[f64; 3]>,
    /// Joint values of the enabled joints, row-major `len() × dof()`.
    pub joints: Vec<f64>,
    /// Energy to reach each pose from rest (J), when computed.
    pub energy: Option<Vec<f64>>,
}

impl Dataset {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.cartesian.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.cartesian.is_empty()
    }

    /// Number of joint columns.
    pub fn dof(&self) -> usize {
        self.meta.dof_names.len()
    }

    /// The joint values of sample `i`.
    pub fn joint_row(&self, i: usize) -> &[f64] {
        let d = self.dof();
        &self.joints[i * d..(i + 1) * d]
    }

    /// Check that the columns agree in length.
    pub fn check(&self) -> Result<(), DataError> {
        let n = self.len();
        let bad = |name: &str, expected: String, found: usize| DataError::Shape {
            path: "<memory>".into(),
            name: name.to_owned(),
            expected,
            found: vec![found],
        };
        if self.joints.len() != n * self.dof() {
            return Err(bad(
                "joints",
                format!("{n} × {} values", self.dof()),
                self.joints.len(),
            ));
        }
        if let Some(e) = &self.energy
            && e.len() != n
        {
            return Err(bad("energy", format!("{n} values"), e.len()));
        }
        Ok(())
    }

    /// Write the dataset as an HDF5 file (temporary file renamed into place).
    pub fn write(&self, path: &Path) -> Result<(), DataError> {
        self.check()?;
        let mut w = crate::DatasetWriter::create(path, &self.meta, self.energy.is_some())?;
        const ROWS: usize = 65_536;
        let d = self.dof();
        for start in (0..self.len()).step_by(ROWS) {
            let end = (start + ROWS).min(self.len());
            w.append(
                &self.cartesian[start..end],
                &self.joints[start * d..end * d],
                self.energy.as_ref().map(|e| &e[start..end]),
            )?;
        }
        w.finish(&self.meta)
    }

    /// Read and validate a dataset written by praxis (or anything with the same layout).
    pub fn read(path: &Path) -> Result<Dataset, DataError> {
        crate::hdf5_io::read(path)
    }
}
