//! HDF5 files of datasets (pure-Rust `rust-hdf5`, no C library), laid out for h5py:
//!
//! ```text
//! /cartesian   float64 (n, 3)   end-effector position (m)
//! /joints      float64 (n, d)   enabled joints (rad or m); attribute `columns` = "A,B,…"
//! /energy      float64 (n,)     energy from rest (J), only when computed
//! attributes of /: robot, dof_names (string array), end_effector, seed, kind, drawn,
//!                  pruned_floor, pruned_self_collision, energy_definition, epsilon,
//!                  praxis_version, samples, urdf_sha256 (a URDF robot)
//! ```
//!
//! Datasets are chunked along the sample axis and appended to as samples arrive.

use std::path::{Path, PathBuf};

use rust_hdf5::{H5Dataset, H5File};

use crate::{DataError, Dataset, DatasetKind, DatasetMeta};

/// Rows per HDF5 chunk.
const CHUNK_ROWS: usize = 8192;

/// An HDF5 error reading the file at `path` as a [`DataError`].
pub(crate) fn hdf5_err(path: &Path) -> impl Fn(rust_hdf5::Hdf5Error) -> DataError + '_ {
    move |e| DataError::Hdf5 {
        path: path.to_owned(),
        why: e.to_string(),
    }
}

/// An HDF5 error writing the file at `path` as a [`DataError`].
pub(crate) fn hdf5_write_err(path: &Path) -> impl Fn(rust_hdf5::Hdf5Error) -> DataError + '_ {
    move |e| DataError::Hdf5Write {
        path: path.to_owned(),
        why: e.to_string(),
    }
}

/// Appends samples to a new HDF5 dataset file.
///
/// The file is written under `NAME.partial` and renamed to its name by
/// [`DatasetWriter::finish`]; a writer dropped before that (an error, a panic) removes the
/// partial file, and a killed process leaves only the `.partial` name behind, so a file
/// with the requested name is always complete.
pub struct DatasetWriter {
    file: Option<H5File>,
    cartesian: H5Dataset,
    joints: H5Dataset,
    energy: Option<H5Dataset>,
    dof: usize,
    rows: u64,
    tmp: PathBuf,
    path: PathBuf,
}

impl std::fmt::Debug for DatasetWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DatasetWriter")
            .field("path", &self.path)
            .field("rows", &self.rows)
            .finish()
    }
}

/// Create the folder `path` is to be written in, if missing.
pub(crate) fn create_parent(path: &Path) -> Result<(), DataError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| DataError::Io {
            path: dir.to_owned(),
            source,
        })?;
    }
    Ok(())
}

/// The temporary name a dataset is written under before it is complete.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".partial");
    PathBuf::from(tmp)
}

impl DatasetWriter {
    /// Start writing `path` for the joints of `meta` (energy column when `with_energy`).
    pub fn create(
        path: &Path,
        meta: &DatasetMeta,
        with_energy: bool,
    ) -> Result<DatasetWriter, DataError> {
        create_parent(path)?;
        let tmp = partial_path(path);
        let err = hdf5_write_err(&tmp);
        let file = H5File::create(&tmp).map_err(&err)?;
        let dof = meta.dof_names.len();
        let column = |name: &str, width: Option<usize>| {
            let b = file.new_dataset::<f64>();
            match width {
                Some(w) => b
                    .shape([0usize, w])
                    .chunk(&[CHUNK_ROWS, w])
                    .max_shape(&[None, Some(w)])
                    .create(name),
                None => b
                    .shape([0usize])
                    .chunk(&[CHUNK_ROWS])
                    .max_shape(&[None])
                    .create(name),
            }
            .map_err(&err)
        };
        let cartesian = column("cartesian", Some(3))?;
        let joints = column("joints", Some(dof))?;
        let energy = if with_energy {
            Some(column("energy", None)?)
        } else {
            None
        };
        joints
            .new_attr::<rust_hdf5::VarLenUnicode>()
            .shape(())
            .create("columns")
            .and_then(|a| a.write_string(&meta.dof_names.join(",")))
            .map_err(&err)?;
        Ok(DatasetWriter {
            file: Some(file),
            cartesian,
            joints,
            energy,
            dof,
            rows: 0,
            tmp: tmp.clone(),
            path: path.to_owned(),
        })
    }

    /// Samples appended so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Append samples: positions, joint rows (`cartesian.len() × dof` values) and, when the
    /// file has an energy column, one energy per sample.
    pub fn append(
        &mut self,
        cartesian: &[[f64; 3]],
        joints: &[f64],
        energy: Option<&[f64]>,
    ) -> Result<(), DataError> {
        let n = cartesian.len();
        let shape = |name: &str, expected: String, found: usize| DataError::Shape {
            path: self.tmp.clone(),
            name: name.to_owned(),
            expected,
            found: vec![found],
        };
        if joints.len() != n * self.dof {
            return Err(shape("joints", format!("{n} × {}", self.dof), joints.len()));
        }
        match (&self.energy, energy) {
            (Some(_), Some(e)) if e.len() != n => {
                return Err(shape("energy", format!("{n}"), e.len()));
            }
            (Some(_), None) => return Err(shape("energy", format!("{n}"), 0)),
            _ => {}
        }
        if n == 0 {
            return Ok(());
        }
        let err = hdf5_write_err(&self.tmp);
        let flat: Vec<f64> = cartesian.iter().flatten().copied().collect();
        self.cartesian.append(&flat).map_err(&err)?;
        self.joints.append(joints).map_err(&err)?;
        if let (Some(ds), Some(e)) = (&self.energy, energy) {
            ds.append(e).map_err(&err)?;
        }
        self.rows += n as u64;
        Ok(())
    }

    /// Write the attributes of `meta`, close the file and rename it into place.
    pub fn finish(mut self, meta: &DatasetMeta) -> Result<(), DataError> {
        let Some(file) = self.file.take() else {
            return Err(DataError::Worker);
        };
        let err = hdf5_write_err(&self.tmp);
        let names: Vec<&str> = meta.dof_names.iter().map(String::as_str).collect();
        file.set_attr_string("robot", &meta.robot).map_err(&err)?;
        file.set_attr_string_array("dof_names", &names)
            .map_err(&err)?;
        file.set_attr_string("end_effector", &meta.end_effector)
            .map_err(&err)?;
        file.set_attr_numeric("seed", &meta.seed).map_err(&err)?;
        file.set_attr_string("kind", meta.kind.as_str())
            .map_err(&err)?;
        file.set_attr_numeric("samples", &self.rows).map_err(&err)?;
        file.set_attr_numeric("drawn", &meta.drawn).map_err(&err)?;
        file.set_attr_numeric("pruned_floor", &meta.pruned_floor)
            .map_err(&err)?;
        file.set_attr_numeric("pruned_self_collision", &meta.pruned_self_collision)
            .map_err(&err)?;
        if let Some(def) = &meta.energy_definition {
            file.set_attr_string("energy_definition", def)
                .map_err(&err)?;
        }
        if let Some(eps) = meta.epsilon {
            file.set_attr_numeric("epsilon", &eps).map_err(&err)?;
        }
        if let Some(h) = &meta.urdf_sha256 {
            file.set_attr_string("urdf_sha256", h).map_err(&err)?;
        }
        file.set_attr_string("praxis_version", &meta.praxis_version)
            .map_err(&err)?;
        file.close().map_err(&err)?;
        std::fs::rename(&self.tmp, &self.path).map_err(|source| DataError::Io {
            path: self.path.clone(),
            source,
        })
    }
}

impl Drop for DatasetWriter {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            let _ = file.close();
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Read and validate a dataset file.
pub(crate) fn read(path: &Path) -> Result<Dataset, DataError> {
    if !path.exists() {
        return Err(DataError::Io {
            path: path.to_owned(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    let err = hdf5_err(path);
    let file = H5File::open(path).map_err(&err)?;
    let missing = |what: &'static str, name: &str| DataError::Missing {
        path: path.to_owned(),
        what,
        name: name.to_owned(),
    };
    let text = |name: &str| -> Result<String, DataError> {
        file.attr(name)
            .map_err(|_| missing("attribute", name))?
            .read_string()
            .map_err(&err)
    };
    let number = |name: &str| -> Result<u64, DataError> {
        file.attr(name)
            .map_err(|_| missing("attribute", name))?
            .read_numeric::<u64>()
            .map_err(&err)
    };
    let dataset = |name: &str| file.dataset(name).map_err(|_| missing("dataset", name));

    let cart = dataset("cartesian")?;
    let shape = cart.shape();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(DataError::Shape {
            path: path.to_owned(),
            name: "cartesian".into(),
            expected: "(n, 3)".into(),
            found: shape,
        });
    }
    let n = shape[0];
    let joints = dataset("joints")?;
    let columns = joints
        .attr("columns")
        .map_err(|_| missing("attribute", "joints/columns"))?
        .read_string()
        .map_err(&err)?;
    let dof_names: Vec<String> = columns
        .split(',')
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .collect();
    let d = dof_names.len();
    let jshape = joints.shape();
    if jshape != [n, d] {
        return Err(DataError::Shape {
            path: path.to_owned(),
            name: "joints".into(),
            expected: format!("({n}, {d}) for columns {columns}"),
            found: jshape,
        });
    }
    let read = |ds: &H5Dataset, name: &str| -> Result<Vec<f64>, DataError> {
        // float64 as praxis writes it; float32 (h5py's `dtype="f4"`) widened exactly.
        let v = match ds.read_raw::<f64>() {
            Ok(v) => v,
            Err(e64) => match ds.read_raw::<f32>() {
                Ok(v) => v.into_iter().map(f64::from).collect(),
                Err(_) => {
                    return Err(DataError::Hdf5 {
                        path: path.to_owned(),
                        why: format!("dataset '{name}': {e64} (praxis reads float64 or float32)"),
                    });
                }
            },
        };
        let width = ds.shape().get(1).copied().unwrap_or(1).max(1);
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(DataError::NotFinite {
                path: path.to_owned(),
                name: name.to_owned(),
                row: i / width,
            });
        }
        Ok(v)
    };
    let flat = read(&cart, "cartesian")?;
    let cartesian: Vec<[f64; 3]> = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let joint_values = read(&joints, "joints")?;
    let energy = match file.dataset("energy") {
        Ok(ds) => {
            if ds.shape() != [n] {
                return Err(DataError::Shape {
                    path: path.to_owned(),
                    name: "energy".into(),
                    expected: format!("({n},)"),
                    found: ds.shape(),
                });
            }
            Some(read(&ds, "energy")?)
        }
        Err(_) => None,
    };
    let kind_text = text("kind")?;
    let kind = DatasetKind::parse(&kind_text).ok_or_else(|| DataError::Hdf5 {
        path: path.to_owned(),
        why: format!("attribute 'kind' is '{kind_text}', expected plain or efficient"),
    })?;
    let meta = DatasetMeta {
        robot: text("robot")?,
        urdf_sha256: text("urdf_sha256").ok(),
        dof_names,
        end_effector: text("end_effector")?,
        seed: number("seed")?,
        kind,
        drawn: number("drawn")?,
        pruned_floor: number("pruned_floor")?,
        pruned_self_collision: number("pruned_self_collision")?,
        energy_definition: text("energy_definition").ok(),
        epsilon: file
            .attr("epsilon")
            .ok()
            .and_then(|a| a.read_numeric::<f64>().ok()),
        praxis_version: text("praxis_version")?,
    };
    Ok(Dataset {
        meta,
        cartesian,
        joints: joint_values,
        energy,
    })
}
