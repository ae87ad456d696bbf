//! A run folder: resolved config, metrics, plots and models of one run.

use std::path::{Path, PathBuf};

use crate::{ReportError, write_atomic};

/// A run folder: `config.txt` (the resolved config, TOML), `metrics.csv`, plots, models.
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

    /// Write the resolved config (`config.txt`, TOML; see [`crate::config_codec`]).
    pub fn write_config<T: serde::Serialize>(&self, config: &T) -> Result<(), ReportError> {
        let text = crate::config_codec::to_text(config)?;
        write_atomic(&self.file("config.txt"), text.as_bytes())
    }

    /// Write typed records (see [`crate::write_records`]) atomically.
    pub fn write_records<T: serde::Serialize + serde::de::DeserializeOwned>(
        &self,
        name: &str,
        rows: &[T],
    ) -> Result<(), ReportError> {
        crate::write_records(&self.file(name), rows)
    }
}

/// `YYYYMMDD-HHMMSS` (UTC) of now: the suffix of default run folder names.
pub fn timestamp() -> String {
    humantime::format_rfc3339_seconds(std::time::SystemTime::now())
        .to_string()
        .chars()
        .filter(char::is_ascii_digit)
        .enumerate()
        .flat_map(|(i, c)| (i == 8).then_some('-').into_iter().chain([c]))
        .collect()
}
