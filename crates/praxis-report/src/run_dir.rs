//! A run folder: resolved config, metrics, plots and models of one run.

use std::path::{Path, PathBuf};

use crate::{ReportError, write_atomic};

/// A run folder: `config.txt` (resolved `key = value` lines), `metrics.csv`, plots, models.
#[derive(Debug, Clone)]
pub struct RunDir {
    path: PathBuf,
}

impl RunDir {
    /// Create (or reuse) the folder.
    pub fn create(path: &Path) -> Result<RunDir, ReportError> {
        std::fs::create_dir_all(path).map_err(|source| ReportError::Io {
            path: path.to_owned(),
            source,
        })?;
        Ok(RunDir {
            path: path.to_owned(),
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A file in the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Write the resolved config as `key = value` lines.
    pub fn write_config(&self, entries: &[(&str, String)]) -> Result<(), ReportError> {
        let text: String = entries
            .iter()
            .map(|(k, v)| format!("{k} = {v}\n"))
            .collect();
        write_atomic(&self.file("config.txt"), text.as_bytes())
    }

    /// Write a CSV table (header + rows) atomically.
    pub fn write_csv(
        &self,
        name: &str,
        header: &[&str],
        rows: &[Vec<f64>],
    ) -> Result<(), ReportError> {
        crate::write_csv(&self.file(name), header, rows)
    }
}
