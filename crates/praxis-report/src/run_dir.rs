//! A run folder: resolved config, metrics, plots and models of one run — the skeleton every
//! learner starts, resumes and replaces its run through.
//!
//! A run owns only what it wrote. Besides `config.txt` and `status.txt`, its folder holds
//! `files.txt`, the manifest of the files and folders the run made there (every name
//! handed out by [`RunDir::file`] is added before the caller can write it), so that
//! `--overwrite` removes exactly those and refuses a folder holding anything else.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::{ReportError, write_atomic};

/// The file that says whether a run finished: `running` while it works (and after a kill),
/// `interrupted` after Ctrl-C or SIGTERM, `complete` after it finished.
pub const STATUS_FILE: &str = "status.txt";
/// The run's resolved config (TOML, see [`crate::config_codec`]).
pub const CONFIG_FILE: &str = "config.txt";
/// The manifest of what the run wrote into its folder: one top-level name per line.
pub const MANIFEST_FILE: &str = "files.txt";

/// The files of the skeleton itself.
const SKELETON: [&str; 3] = [CONFIG_FILE, STATUS_FILE, MANIFEST_FILE];
/// The suffixes of the transient siblings a run's writes make (`write_atomic`'s `.tmp`, a
/// checkpoint's `.new`/`.old`, a dataset's `.partial`): they belong to the name they
/// extend.
const TRANSIENT: [&str; 4] = ["tmp", "new", "old", "partial"];

/// How a run starts in its folder.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub enum RunMode {
    /// A new run: the folder is created, or must hold no run yet.
    #[default]
    New,
    /// A new run replacing the one in the folder: only the files that run wrote are
    /// removed, and a folder holding anything else is refused.
    Overwrite,
    /// Continue the run in the folder (its `config.txt` is kept).
    Resume,
}

impl RunMode {
    /// `Resume` when `resume`, else `New`.
    pub fn resume_if(resume: bool) -> RunMode {
        if resume {
            RunMode::Resume
        } else {
            RunMode::New
        }
    }

    /// Whether the run continues one already in its folder.
    pub fn is_resume(self) -> bool {
        self == RunMode::Resume
    }
}

/// A run folder: `config.txt` (the resolved config, TOML), `status.txt`, `files.txt`, and
/// the run's metrics, plots and models.
#[derive(Debug, Clone)]
pub struct RunDir {
    path: PathBuf,
    /// The names of the manifest (shared by the clones of one run).
    owned: Arc<Mutex<BTreeSet<String>>>,
}

impl RunDir {
    /// Open the run folder `path` as `mode` says; `status.txt` then says `running` until
    /// [`RunDir::mark_complete`]. Call it once the run's arguments are all checked: from
    /// here on the folder holds a run (a corrected rerun needs `--overwrite` or
    /// `--resume`).
    pub fn open(path: &Path, mode: RunMode) -> Result<RunDir, ReportError> {
        let owned = match mode {
            RunMode::Resume => {
                check_start(path, mode)?;
                read_manifest(path)?
            }
            // `remove_run` refuses a folder holding files its run did not write, as
            // `check_start` does.
            RunMode::Overwrite => {
                remove_run(path)?;
                BTreeSet::new()
            }
            RunMode::New => {
                check_start(path, mode)?;
                BTreeSet::new()
            }
        };
        std::fs::create_dir_all(path).map_err(|source| ReportError::Io {
            path: path.to_owned(),
            source,
        })?;
        let run = RunDir {
            path: path.to_owned(),
            owned: Arc::new(Mutex::new(owned)),
        };
        run.write_manifest()?;
        run.set_status("running")?;
        Ok(run)
    }

    /// Open a finished run to read or redraw it; refuses one whose `status.txt` is missing
    /// or says it did not finish.
    pub fn open_complete(path: &Path) -> Result<RunDir, ReportError> {
        let status = path.join(STATUS_FILE);
        let text = std::fs::read_to_string(&status).map_err(|source| ReportError::Io {
            path: status.clone(),
            source,
        })?;
        if text.trim() != "complete" {
            return Err(ReportError::Incomplete {
                path: path.to_owned(),
                status: text.trim().to_owned(),
            });
        }
        Ok(RunDir {
            path: path.to_owned(),
            owned: Arc::new(Mutex::new(read_manifest(path)?)),
        })
    }

    /// Record that the run finished (`status.txt`: `complete`).
    pub fn mark_complete(&self) -> Result<(), ReportError> {
        self.write_manifest()?;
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
        write_atomic(
            &self.path.join(STATUS_FILE),
            format!("{status}\n").as_bytes(),
        )
    }

    fn write_manifest(&self) -> Result<(), ReportError> {
        let text: String = match self.owned.lock() {
            Ok(owned) => owned.iter().map(|n| format!("{n}\n")).collect(),
            Err(_) => String::new(),
        };
        write_atomic(&self.path.join(MANIFEST_FILE), text.as_bytes())
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A file (or folder) of the run: `name` may be a relative path, whose first component
    /// is added to the manifest (`files.txt`) before the path is handed out, so
    /// `--overwrite` knows it as the run's. A manifest that cannot be written now is
    /// written again by the next [`RunDir::write_config`] or [`RunDir::mark_complete`],
    /// which report the error.
    pub fn file(&self, name: &str) -> PathBuf {
        let top = Path::new(name)
            .components()
            .next()
            .map(|c| c.as_os_str().to_string_lossy().into_owned());
        if let Some(top) = top
            && !SKELETON.contains(&top.as_str())
            && self.owned.lock().is_ok_and(|mut o| o.insert(top))
        {
            let _ = self.write_manifest();
        }
        self.path.join(name)
    }

    /// Write the resolved config (`config.txt`, TOML; see [`crate::config_codec`]).
    pub fn write_config<T: Serialize>(&self, config: &T) -> Result<(), ReportError> {
        self.write_manifest()?;
        let text = crate::config_codec::to_text(config)?;
        write_atomic(&self.path.join(CONFIG_FILE), text.as_bytes())
    }

    /// The run's `config.txt` as `T`.
    pub fn read_config<T: Serialize + DeserializeOwned + Default>(&self) -> Result<T, ReportError> {
        crate::config_codec::read_file(&self.path.join(CONFIG_FILE))
    }

    /// Write typed records (see [`crate::write_records`]) atomically.
    pub fn write_records<T: Serialize + DeserializeOwned>(
        &self,
        name: &str,
        rows: &[T],
    ) -> Result<(), ReportError> {
        crate::write_records(&self.file(name), rows)
    }
}

/// Whether a folder holds a praxis run (its `config.txt`, `status.txt` or `files.txt`).
pub fn holds_run(path: &Path) -> bool {
    SKELETON.iter().any(|f| path.join(f).exists())
}

/// Check, writing nothing, that a run can start in `path` as `mode` says: `New` refuses a
/// folder holding a run; `Overwrite` refuses one holding files its run did not write
/// (naming them); `Resume` needs the run's `config.txt`. The CLI calls it before any
/// work; [`RunDir::open`] calls it again.
pub fn check_start(path: &Path, mode: RunMode) -> Result<(), ReportError> {
    match mode {
        RunMode::New if holds_run(path) => Err(ReportError::RunExists {
            path: path.to_owned(),
        }),
        RunMode::New => Ok(()),
        RunMode::Overwrite if holds_run(path) => refuse_foreign(path),
        RunMode::Overwrite => Ok(()),
        RunMode::Resume if !path.join(CONFIG_FILE).is_file() => Err(ReportError::Io {
            path: path.join(CONFIG_FILE),
            source: std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "no run to resume here (no config.txt)",
            ),
        }),
        RunMode::Resume => Ok(()),
    }
}

/// Delete the run in `path`, if any, so that a new one can start there: exactly the files
/// and folders of its manifest and its skeleton; the folder itself stays. A folder that
/// holds anything else is refused, naming what (nothing is removed then).
pub fn remove_run(path: &Path) -> Result<(), ReportError> {
    if !holds_run(path) {
        return Ok(());
    }
    refuse_foreign(path)?;
    for entry in entries(path)? {
        let full = path.join(&entry);
        let removed = if full.is_dir() && !full.is_symlink() {
            std::fs::remove_dir_all(&full)
        } else {
            std::fs::remove_file(&full)
        };
        removed.map_err(|source| ReportError::Io { path: full, source })?;
    }
    Ok(())
}

/// Refuse the folder of the run in `path` if it also holds entries the run did not write,
/// naming them.
fn refuse_foreign(path: &Path) -> Result<(), ReportError> {
    let foreign = foreign_entries(path, &read_manifest(path)?)?;
    if foreign.is_empty() {
        Ok(())
    } else {
        Err(ReportError::ForeignFiles {
            path: path.to_owned(),
            names: foreign,
        })
    }
}

/// The names of `path`'s entries, sorted.
fn entries(path: &Path) -> Result<Vec<String>, ReportError> {
    let io = |source| ReportError::Io {
        path: path.to_owned(),
        source,
    };
    let mut names = Vec::new();
    for entry in std::fs::read_dir(path).map_err(io)? {
        names.push(
            entry
                .map_err(io)?
                .file_name()
                .to_string_lossy()
                .into_owned(),
        );
    }
    names.sort();
    Ok(names)
}

/// Whether the entry `name` is the run's: a skeleton file, a manifest name, or a
/// transient sibling of one (`NAME.tmp`, `NAME.new`, …).
fn is_owned(name: &str, owned: &BTreeSet<String>) -> bool {
    let base = |n: &str| SKELETON.contains(&n) || owned.contains(n);
    base(name)
        || TRANSIENT.iter().any(|s| {
            name.strip_suffix(s)
                .and_then(|n| n.strip_suffix('.'))
                .is_some_and(base)
        })
}

/// The entries of `path` that its run did not write.
fn foreign_entries(path: &Path, owned: &BTreeSet<String>) -> Result<Vec<String>, ReportError> {
    Ok(entries(path)?
        .into_iter()
        .filter(|n| !is_owned(n, owned))
        .collect())
}

/// The names of the manifest in `path` (none when it has no `files.txt`).
fn read_manifest(path: &Path) -> Result<BTreeSet<String>, ReportError> {
    let file = path.join(MANIFEST_FILE);
    match std::fs::read_to_string(&file) {
        Ok(text) => Ok(text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .map(str::to_owned)
            .collect()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(BTreeSet::new()),
        Err(source) => Err(ReportError::Io { path: file, source }),
    }
}

/// A setting a resume was given that differs from the run's `config.txt`.
#[derive(Debug, Clone, PartialEq)]
pub struct ChangedSetting {
    /// The config key (dotted for nested tables: `budgets.samples`).
    pub key: String,
    /// Its value in the run's `config.txt` (TOML).
    pub stored: String,
    /// The value given.
    pub given: String,
}

impl std::fmt::Display for ChangedSetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` ({} in config.txt, {} given)",
            self.key, self.stored, self.given
        )
    }
}

/// The settings of `given` that differ from `stored`, but for the keys of `may_change`
/// (top-level keys; a nested key is named by its table's).
pub fn changed_settings<T: Serialize>(
    stored: &T,
    given: &T,
    may_change: &[&str],
) -> Result<Vec<ChangedSetting>, ReportError> {
    let table = |c: &T| -> Result<toml::Table, ReportError> {
        toml::Table::try_from(c).map_err(|e| ReportError::BadConfig {
            file: "config".into(),
            line: None,
            why: e.to_string(),
        })
    };
    let (a, b) = (table(stored)?, table(given)?);
    let mut out = Vec::new();
    diff_tables("", &a, &b, may_change, &mut out);
    Ok(out)
}

fn diff_tables(
    prefix: &str,
    a: &toml::Table,
    b: &toml::Table,
    may_change: &[&str],
    out: &mut Vec<ChangedSetting>,
) {
    let keys: BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    for key in keys {
        if prefix.is_empty() && may_change.contains(&key.as_str()) {
            continue;
        }
        let name = format!("{prefix}{key}");
        match (a.get(key), b.get(key)) {
            (Some(toml::Value::Table(x)), Some(toml::Value::Table(y))) => {
                diff_tables(&format!("{name}."), x, y, may_change, out)
            }
            (x, y) if x != y => out.push(ChangedSetting {
                key: name,
                stored: x.map_or("nothing".into(), ToString::to_string),
                given: y.map_or("nothing".into(), ToString::to_string),
            }),
            _ => {}
        }
    }
}

/// The config of the run in `path` to resume it with: its `config.txt` read as `T`, with
/// `apply` laying the settings given for the resume over it; any of them that changes the
/// run's config (but for the keys of `may_change`) is refused, naming it. How the CLI's
/// `--resume` and Python's `train(..., resume=True)` read the run they continue.
pub fn resume_config<T, E>(
    path: &Path,
    may_change: &[&str],
    apply: impl FnOnce(T) -> Result<T, E>,
) -> Result<T, E>
where
    T: Serialize + DeserializeOwned + Default + Clone,
    E: From<ReportError>,
{
    check_start(path, RunMode::Resume)?;
    let stored: T = crate::config_codec::read_file(&path.join(CONFIG_FILE))?;
    let given = apply(stored.clone())?;
    let changed = changed_settings(&stored, &given, may_change)?;
    if !changed.is_empty() {
        return Err(ReportError::ChangedOnResume {
            path: path.to_owned(),
            changed,
        }
        .into());
    }
    Ok(given)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("praxis-rundir-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn overwrite_removes_only_what_the_run_wrote() {
        let dir = scratch("overwrite");
        let run = RunDir::open(&dir, RunMode::New).unwrap();
        run.write_config(&toml::toml! { seed = 1 }).unwrap();
        std::fs::write(run.file("metrics.csv"), "a\n1\n").unwrap();
        std::fs::create_dir_all(run.file("model/inner")).unwrap();
        std::fs::write(run.file("model/inner/w.bin"), "w").unwrap();
        std::fs::create_dir_all(dir.join("checkpoint.new")).unwrap();
        let _ = run.file("checkpoint");
        run.mark_complete().unwrap();
        assert!(matches!(
            RunDir::open(&dir, RunMode::New),
            Err(ReportError::RunExists { .. })
        ));
        // A file the run did not write: --overwrite refuses, naming it, and removes nothing.
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        std::fs::create_dir_all(dir.join("data")).unwrap();
        let err = RunDir::open(&dir, RunMode::Overwrite).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("notes.txt") && text.contains("data"),
            "{text}"
        );
        assert!(dir.join("metrics.csv").is_file() && dir.join("model/inner/w.bin").is_file());
        assert!(matches!(
            remove_run(&dir),
            Err(ReportError::ForeignFiles { .. })
        ));
        std::fs::remove_file(dir.join("notes.txt")).unwrap();
        std::fs::remove_dir(dir.join("data")).unwrap();
        let again = RunDir::open(&dir, RunMode::Overwrite).unwrap();
        assert!(!dir.join("metrics.csv").exists() && !dir.join("model").exists());
        assert!(!dir.join("checkpoint.new").exists());
        assert_eq!(entries(&dir).unwrap(), ["files.txt", "status.txt"]);
        drop(again);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_folder_of_other_files_is_never_emptied() {
        // The working directory case: files and folders, no run.
        let dir = scratch("cwd");
        std::fs::create_dir_all(dir.join("src")).unwrap();
        std::fs::write(dir.join("src/main.rs"), "fn main() {}").unwrap();
        std::fs::write(dir.join("dataset.h5"), "data").unwrap();
        // A run started there, then replaced: the user's files survive both.
        let run = RunDir::open(&dir, RunMode::Overwrite).unwrap();
        run.write_config(&toml::toml! { seed = 1 }).unwrap();
        std::fs::write(run.file("metrics.csv"), "x").unwrap();
        let err = RunDir::open(&dir, RunMode::Overwrite)
            .unwrap_err()
            .to_string();
        assert!(err.contains("dataset.h5") && err.contains("src"), "{err}");
        assert!(dir.join("src/main.rs").is_file() && dir.join("dataset.h5").is_file());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_resume_keeps_the_manifest_and_refuses_changed_settings() {
        #[derive(Debug, Clone, Default, PartialEq, Serialize, serde::Deserialize)]
        struct Inner {
            samples: u64,
        }
        #[derive(Debug, Clone, Default, PartialEq, Serialize, serde::Deserialize)]
        struct Config {
            seed: u64,
            steps: u64,
            budgets: Inner,
        }
        let dir = scratch("resume");
        let c = Config {
            seed: 1,
            steps: 10,
            budgets: Inner { samples: 5 },
        };
        let run = RunDir::open(&dir, RunMode::New).unwrap();
        run.write_config(&c).unwrap();
        let _ = run.file("metrics.csv");
        drop(run);
        let run = RunDir::open(&dir, RunMode::Resume).unwrap();
        assert!(run.owned.lock().unwrap().contains("metrics.csv"));
        let same: Config =
            resume_config::<_, ReportError>(&dir, &["steps"], |s: Config| Ok(s)).unwrap();
        assert_eq!(same, c);
        // `steps` may change; `seed` and `budgets.samples` may not, and are named.
        let longer: Config = resume_config::<_, ReportError>(&dir, &["steps"], |mut s: Config| {
            s.steps = 20;
            Ok(s)
        })
        .unwrap();
        assert_eq!(longer.steps, 20);
        let err = resume_config::<_, ReportError>(&dir, &["steps"], |mut s: Config| {
            s.seed = 2;
            s.budgets.samples = 9;
            Ok(s)
        })
        .unwrap_err();
        let ReportError::ChangedOnResume { changed, .. } = &err else {
            panic!("{err}");
        };
        let keys: Vec<&str> = changed.iter().map(|c| c.key.as_str()).collect();
        assert_eq!(keys, ["budgets.samples", "seed"]);
        assert_eq!(
            (changed[1].stored.as_str(), changed[1].given.as_str()),
            ("1", "2")
        );
        assert!(matches!(
            RunDir::open(&scratch("none"), RunMode::Resume),
            Err(ReportError::Io { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
