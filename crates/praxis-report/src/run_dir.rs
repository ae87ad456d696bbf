//! A run folder: resolved config, metrics, plots and models of one run.

use std::path::{Path, PathBuf};

use crate::{ReportError, write_atomic};

/// A run folder: `config.txt` (the resolved config, TOML), `metrics.csv`, plots, models.
#[derive(Debug, Clone)]
pub struct RunDir {
    path: PathBuf,
}

/// The file that says whether a run finished: `running` while it works (and after a kill),
/// `interrupted` after Ctrl-C or SIGTERM, `complete` after it finished.
pub const STATUS_FILE: &str = "status.txt";

impl RunDir {
    /// Start a new run in `path`: the folder is created, or it must hold no run yet (no
    /// `config.txt` or `status.txt`), so that a rerun never mixes its files with an
    /// earlier run's. `status.txt` says `running` until [`RunDir::mark_complete`].
    pub fn create(path: &Path) -> Result<RunDir, ReportError> {
        if holds_run(path) {
            return Err(ReportError::RunExists {
                path: path.to_owned(),
            });
        }
        let run = RunDir::make(path)?;
        run.set_status("running")?;
        Ok(run)
    }

    /// Continue the run in `path` (a resume): the folder must hold one.
    pub fn resume(path: &Path) -> Result<RunDir, ReportError> {
        if !path.join("config.txt").is_file() {
            return Err(ReportError::Io {
                path: path.join("config.txt"),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "no run to resume here (no config.txt)",
                ),
            });
        }
        let run = RunDir::make(path)?;
        run.set_status("running")?;
        Ok(run)
    }

    /// Open a finished run to read or redraw it; refuses one whose `status.txt` says it
    /// did not finish (older runs without the file are taken as finished).
    pub fn open_complete(path: &Path) -> Result<RunDir, ReportError> {
        let status = path.join(STATUS_FILE);
        if let Ok(text) = std::fs::read_to_string(&status)
            && text.trim() != "complete"
        {
            return Err(ReportError::Incomplete {
                path: path.to_owned(),
                status: text.trim().to_owned(),
            });
        }
        Ok(RunDir {
            path: path.to_owned(),
        })
    }

    /// Delete the run in `path`, if any, so that a new one can start there (`--overwrite`).
    /// Only a folder that holds a run is removed; anything else there is an error.
    pub fn remove_run(path: &Path) -> Result<(), ReportError> {
        if !path.exists() {
            return Ok(());
        }
        if !holds_run(path) {
            return Ok(());
        }
        std::fs::remove_dir_all(path).map_err(|source| ReportError::Io {
            path: path.to_owned(),
            source,
        })
    }

    /// Record that the run finished (`status.txt`: `complete`).
    pub fn mark_complete(&self) -> Result<(), ReportError> {
        self.set_status("complete")
    }

    /// Record that the run in `path` was interrupted (`status.txt`: `interrupted`), if it
    /// says `running`; returns whether it did. Called from a signal handler, so it only
    /// reads and writes the one file.
    pub fn mark_interrupted(path: &Path) -> Result<bool, ReportError> {
        let status = path.join(STATUS_FILE);
        match std::fs::read_to_string(&status) {
            Ok(text) if text.trim() == "running" => {
                write_atomic(&status, b"interrupted\n")?;
                Ok(true)
            }
            _ => Ok(false),
        }
    }

    fn set_status(&self, status: &str) -> Result<(), ReportError> {
        write_atomic(&self.file(STATUS_FILE), format!("{status}\n").as_bytes())
    }

    fn make(path: &Path) -> Result<RunDir, ReportError> {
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

/// Whether a folder holds a praxis run (its `config.txt` or `status.txt`).
pub fn holds_run(path: &Path) -> bool {
    path.join("config.txt").exists() || path.join(STATUS_FILE).exists()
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
