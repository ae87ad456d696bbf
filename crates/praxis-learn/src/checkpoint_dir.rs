//! Checkpoint folders shared by the learners: written whole into `NAME.new/`, a
//! `manifest.txt` (the learner's step count and the SHA-256 of every file) last, then
//! swapped in for `NAME/` by two renames, so a kill at any point leaves one complete
//! checkpoint (`NAME/`, or `NAME.new/` between the renames); a resume verifies the manifest,
//! so files from different saves are refused.

use std::path::{Path, PathBuf};

use praxis_nn::Adam;
use praxis_report::ReportError;
use serde::de::DeserializeOwned;

/// A checkpoint folder that cannot be written or is not a complete, consistent one.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {why}")]
pub struct CheckpointError {
    /// The file or folder.
    pub path: PathBuf,
    /// What is wrong.
    pub why: String,
}

/// The manifest of a checkpoint: what [`verify`] checks before a resume uses one.
const MANIFEST: &str = "manifest.txt";

fn io_error(path: &Path, e: std::io::Error) -> CheckpointError {
    CheckpointError {
        path: path.to_owned(),
        why: e.to_string(),
    }
}

/// The bytes of a checkpoint's file; a missing or unreadable one is an error naming it.
pub fn read(path: &Path) -> Result<Vec<u8>, CheckpointError> {
    std::fs::read(path).map_err(|e| io_error(path, e))
}

/// The files under `dir` (relative paths, sorted), but the manifest.
fn files_under(dir: &Path) -> Result<Vec<PathBuf>, CheckpointError> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        let entries =
            std::fs::read_dir(dir.join(&rel)).map_err(|e| io_error(&dir.join(&rel), e))?;
        for entry in entries {
            let entry = entry.map_err(|e| io_error(dir, e))?;
            let name = rel.join(entry.file_name());
            if entry.path().is_dir() {
                stack.push(name);
            } else if name != Path::new(MANIFEST) {
                out.push(name);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// `manifest.txt`: `step = N`, then one `sha256 path` line per file.
fn manifest_text(dir: &Path, step: usize) -> Result<String, CheckpointError> {
    let mut text = format!("step = {step}\n");
    for rel in files_under(dir)? {
        let bytes = std::fs::read(dir.join(&rel)).map_err(|e| io_error(&dir.join(&rel), e))?;
        text.push_str(&format!(
            "{} {}\n",
            praxis_robot::sha256_hex(&bytes),
            rel.to_string_lossy()
        ));
    }
    Ok(text)
}

/// Write a checkpoint as `dir`: `write` fills a fresh folder beside it (`dir.new`), the
/// manifest (with `step`, the learner's progress count) is written last, then the fresh
/// folder replaces `dir` by two renames.
pub fn commit<E: From<CheckpointError>>(
    dir: &Path,
    step: usize,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let fresh = sibling(dir, "new");
    if fresh.exists() {
        std::fs::remove_dir_all(&fresh).map_err(|e| io_error(&fresh, e))?;
    }
    std::fs::create_dir_all(&fresh).map_err(|e| io_error(&fresh, e))?;
    write(&fresh)?;
    let manifest = manifest_text(&fresh, step)?;
    praxis_report::write_atomic(&fresh.join(MANIFEST), manifest.as_bytes()).map_err(|e| {
        CheckpointError {
            path: fresh.join(MANIFEST),
            why: e.to_string(),
        }
    })?;
    let old = sibling(dir, "old");
    if old.exists() {
        std::fs::remove_dir_all(&old).map_err(|e| io_error(&old, e))?;
    }
    if dir.exists() {
        std::fs::rename(dir, &old).map_err(|e| io_error(dir, e))?;
    }
    std::fs::rename(&fresh, dir).map_err(|e| io_error(&fresh, e))?;
    if old.exists() {
        std::fs::remove_dir_all(&old).map_err(|e| io_error(&old, e))?;
    }
    Ok(())
}

/// `checkpoint.new` or `checkpoint.old` beside `checkpoint`.
fn sibling(dir: &Path, suffix: &str) -> PathBuf {
    let mut name = dir.file_name().unwrap_or_default().to_owned();
    name.push(format!(".{suffix}"));
    dir.with_file_name(name)
}

/// The checkpoint to resume from: `dir`, or, when a kill came between [`commit`]'s two
/// renames, the complete `dir.new` (then `dir.old`).
pub fn resolve(dir: &Path) -> PathBuf {
    if dir.join(MANIFEST).is_file() {
        return dir.to_owned();
    }
    for suffix in ["new", "old"] {
        let other = sibling(dir, suffix);
        if other.join(MANIFEST).is_file() {
            return other;
        }
    }
    dir.to_owned()
}

/// Whether a checkpoint was committed as `dir` (it, or a kill between [`commit`]'s
/// renames left it as `dir.new` or `dir.old`); [`verify`] says whether it is intact.
pub fn exists(dir: &Path) -> bool {
    resolve(dir).join(MANIFEST).is_file()
}

/// The checkpoint a resume continues from: `None` when none was committed yet (a run
/// stopped or killed before its first checkpoint, which then starts again from its
/// beginning); otherwise the complete one ([`resolve`]) and its step count, verified.
pub fn latest(dir: &Path) -> Result<Option<(PathBuf, usize)>, CheckpointError> {
    if !exists(dir) {
        return Ok(None);
    }
    let dir = resolve(dir);
    let step = verify(&dir)?;
    Ok(Some((dir, step)))
}

/// Write a checkpoint's typed state as `dir/name` (TOML through the config codec).
pub fn write_state<S: serde::Serialize>(
    dir: &Path,
    name: &str,
    state: &S,
) -> Result<(), CheckpointError> {
    let path = dir.join(name);
    let text = praxis_report::config_codec::to_text(state).map_err(|e| CheckpointError {
        path: path.clone(),
        why: e.to_string(),
    })?;
    praxis_report::write_atomic(&path, text.as_bytes()).map_err(|e| CheckpointError {
        path,
        why: e.to_string(),
    })
}

/// Read the typed state [`write_state`] wrote as `dir/name`; a missing or malformed file
/// is an error naming it.
pub fn read_state<S>(dir: &Path, name: &str) -> Result<S, CheckpointError>
where
    S: serde::Serialize + DeserializeOwned + Default,
{
    let path = dir.join(name);
    let bytes = read(&path)?;
    let text = String::from_utf8(bytes).map_err(|e| CheckpointError {
        path: path.clone(),
        why: e.to_string(),
    })?;
    praxis_report::config_codec::from_text(&text, &path.display().to_string()).map_err(|e| {
        CheckpointError {
            path: path.clone(),
            why: e.to_string(),
        }
    })
}

/// Check `dir` against its manifest: every file present with its hash and nothing else.
/// Returns the manifest's step count.
pub fn verify(dir: &Path) -> Result<usize, CheckpointError> {
    let path = dir.join(MANIFEST);
    let bad = |why: String| CheckpointError {
        path: path.clone(),
        why: format!("{why}; cannot resume from this checkpoint"),
    };
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad(format!("no manifest ({e}): not a complete checkpoint")))?;
    let mut lines = text.lines();
    let step: usize = lines
        .next()
        .and_then(|l| l.strip_prefix("step = "))
        .and_then(|n| n.trim().parse().ok())
        .ok_or_else(|| bad("the first line is not `step = N`".into()))?;
    let mut listed = Vec::new();
    for line in lines {
        let (hash, rel) = line
            .split_once(' ')
            .ok_or_else(|| bad(format!("malformed line '{line}'")))?;
        let bytes = std::fs::read(dir.join(rel)).map_err(|e| bad(format!("{rel}: {e}")))?;
        if praxis_robot::sha256_hex(&bytes) != hash {
            return Err(bad(format!(
                "{rel} is not the file this checkpoint saved (its SHA-256 differs)"
            )));
        }
        listed.push(PathBuf::from(rel));
    }
    listed.sort();
    if let Some(extra) = files_under(dir)?.iter().find(|f| !listed.contains(f)) {
        return Err(bad(format!(
            "{} is not part of this checkpoint",
            extra.display()
        )));
    }
    Ok(step)
}

/// An Adam state as bytes (step count, length, m, v; little-endian).
pub fn adam_bytes(a: &Adam) -> Vec<u8> {
    let (m, v, t) = a.state();
    let mut out = Vec::with_capacity(16 + 8 * m.len());
    out.extend_from_slice(&t.to_le_bytes());
    out.extend_from_slice(&(m.len() as u64).to_le_bytes());
    for x in m.iter().chain(v) {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out
}

/// Restore the Adam state [`adam_bytes`] wrote to `path` into `a` (of the same size).
pub fn load_adam(path: &Path, a: &mut Adam) -> Result<(), CheckpointError> {
    let bytes = read(path)?;
    let bad = |why: &str| CheckpointError {
        path: path.to_owned(),
        why: why.into(),
    };
    if bytes.len() < 16 {
        return Err(bad("truncated optimiser state"));
    }
    let t = u64::from_le_bytes(bytes[0..8].try_into().map_err(|_| bad("header"))?);
    let n = u64::from_le_bytes(bytes[8..16].try_into().map_err(|_| bad("header"))?) as usize;
    if bytes.len() != 16 + 8 * n || n != a.state().0.len() {
        return Err(bad("optimiser state of the wrong size"));
    }
    let f = |k: usize| {
        f32::from_le_bytes([
            bytes[16 + 4 * k],
            bytes[17 + 4 * k],
            bytes[18 + 4 * k],
            bytes[19 + 4 * k],
        ])
    };
    let m = (0..n).map(f).collect();
    let v = (n..2 * n).map(f).collect();
    a.set_state(m, v, t);
    Ok(())
}

/// A run's records (`metrics.csv`, `episodes.csv`) of the steps before `steps`, the
/// checkpoint's count, kept when resuming. A missing or malformed file is an error (but for
/// the torn last line of a file grown by appends, `one_per_step` false: an append cut short
/// by a kill after the checkpoint), and with `one_per_step` every step before `steps` must
/// have its row, in order: a run cannot resume with part of its history silently gone.
pub fn read_history<T, E>(
    path: &Path,
    steps: usize,
    one_per_step: bool,
    step_of: impl Fn(&T) -> usize,
) -> Result<Vec<T>, E>
where
    T: DeserializeOwned,
    E: From<ReportError> + From<CheckpointError>,
{
    let read = if one_per_step {
        praxis_report::read_records::<T>
    } else {
        praxis_report::read_records_torn_tail::<T>
    };
    let rows: Vec<T> = read(path)?
        .into_iter()
        .filter(|r| step_of(r) < steps)
        .collect();
    if one_per_step
        && (rows.len() != steps || rows.iter().enumerate().any(|(k, r)| step_of(r) != k))
    {
        return Err(CheckpointError {
            path: path.to_owned(),
            why: format!(
                "the checkpoint is at step {steps} but the file holds {} rows for steps 0..{steps}; cannot resume",
                rows.len()
            ),
        }
        .into());
    }
    Ok(rows)
}
