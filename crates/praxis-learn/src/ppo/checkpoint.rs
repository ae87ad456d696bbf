//! Checkpoints that resume exactly: the actor-critic, the three Adam states and the
//! number of updates done (every random draw of an update derives from the seed and the
//! update's index, so nothing else is needed).
//!
//! A checkpoint is written whole into `checkpoint.new/`, its `manifest.txt` (the update
//! count and the SHA-256 of every file) last, then swapped in for `checkpoint/` by two
//! renames; a kill at any point leaves one complete checkpoint (`checkpoint/`, or
//! `checkpoint.new/` between the renames), and [`load`] verifies the manifest, so weights,
//! optimiser states and update count from different saves are refused.

use std::path::{Path, PathBuf};

use praxis_nn::Adam;

use super::{ActorCritic, PpoError};

fn adam_bytes(a: &Adam) -> Vec<u8> {
    let (m, v, t) = a.state();
    let mut out = Vec::with_capacity(16 + 8 * m.len());
    out.extend_from_slice(&t.to_le_bytes());
    out.extend_from_slice(&(m.len() as u64).to_le_bytes());
    for x in m.iter().chain(v) {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out
}

fn adam_from(path: &Path, bytes: &[u8], a: &mut Adam) -> Result<(), PpoError> {
    let bad = |why: &str| PpoError::BadPolicy {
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

/// The manifest of a checkpoint: what [`load`] checks before using one.
const MANIFEST: &str = "manifest.txt";

fn io_error(path: &Path, e: std::io::Error) -> PpoError {
    PpoError::BadPolicy {
        path: path.to_owned(),
        why: e.to_string(),
    }
}

/// The files under `dir` (relative paths, sorted), but the manifest.
fn files_under(dir: &Path) -> Result<Vec<PathBuf>, PpoError> {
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

/// `manifest.txt`: `updates = N`, then one `sha256 path` line per file.
fn manifest_text(dir: &Path, updates: usize) -> Result<String, PpoError> {
    let mut text = format!("updates = {updates}\n");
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

/// Write a checkpoint as `dir` (see the module documentation).
pub fn save(
    dir: &Path,
    ac: &ActorCritic,
    actor: &Adam,
    critic: &Adam,
    log_std: &Adam,
    updates: usize,
) -> Result<(), PpoError> {
    let fresh = sibling(dir, "new");
    if fresh.exists() {
        std::fs::remove_dir_all(&fresh).map_err(|e| io_error(&fresh, e))?;
    }
    ac.save(&fresh)?;
    for (name, a) in [
        ("adam_actor.bin", actor),
        ("adam_critic.bin", critic),
        ("adam_log_std.bin", log_std),
    ] {
        praxis_report::write_atomic(&fresh.join(name), &adam_bytes(a))?;
    }
    praxis_report::write_atomic(
        &fresh.join("updates.txt"),
        format!("{updates}\n").as_bytes(),
    )?;
    let manifest = manifest_text(&fresh, updates)?;
    praxis_report::write_atomic(&fresh.join(MANIFEST), manifest.as_bytes())?;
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

/// The checkpoint to resume from: `dir`, or, when a kill came between [`save`]'s two
/// renames, the complete `dir.new` (then `dir.old`).
fn complete_checkpoint(dir: &Path) -> PathBuf {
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

/// Check `dir` against its manifest: every file present with its hash, nothing else, and
/// the update count the manifest's. Returns the update count.
pub fn verify(dir: &Path) -> Result<usize, PpoError> {
    let path = dir.join(MANIFEST);
    let bad = |why: String| PpoError::BadPolicy {
        path: path.clone(),
        why: format!("{why}; cannot resume from this checkpoint"),
    };
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad(format!("no manifest ({e}): not a complete checkpoint")))?;
    let mut lines = text.lines();
    let updates: usize = lines
        .next()
        .and_then(|l| l.strip_prefix("updates = "))
        .and_then(|n| n.trim().parse().ok())
        .ok_or_else(|| bad("the first line is not `updates = N`".into()))?;
    let mut listed = Vec::new();
    for line in lines {
        let (hash, rel) = line
            .split_once(' ')
            .ok_or_else(|| bad(format!("malformed line '{line}'")))?;
        let file = dir.join(rel);
        let bytes = std::fs::read(&file).map_err(|e| bad(format!("{rel}: {e}")))?;
        if praxis_robot::sha256_hex(&bytes) != hash {
            return Err(bad(format!(
                "{rel} is not the file this checkpoint saved (its SHA-256 differs)"
            )));
        }
        listed.push(PathBuf::from(rel));
    }
    listed.sort();
    let present = files_under(dir)?;
    if let Some(extra) = present.iter().find(|f| !listed.contains(f)) {
        return Err(bad(format!(
            "{} is not part of this checkpoint",
            extra.display()
        )));
    }
    let count = std::fs::read_to_string(dir.join("updates.txt"))
        .ok()
        .and_then(|s| s.trim().parse::<usize>().ok());
    if count != Some(updates) {
        return Err(bad(format!(
            "updates.txt says {count:?}, the manifest {updates}"
        )));
    }
    Ok(updates)
}

/// Read and verify a checkpoint (see [`verify`]); the Adam states are restored into the
/// given optimisers.
pub fn load(
    dir: &Path,
    actor: &mut Adam,
    critic: &mut Adam,
    log_std: &mut Adam,
) -> Result<(ActorCritic, usize), PpoError> {
    let dir = &complete_checkpoint(dir);
    verify(dir)?;
    let ac = ActorCritic::load(dir)?;
    *actor = Adam::new(ac.actor.num_params(), actor.lr).with_eps(actor.eps);
    *critic = Adam::new(ac.critic.num_params(), critic.lr).with_eps(critic.eps);
    *log_std = Adam::new(ac.log_std.len(), log_std.lr).with_eps(log_std.eps);
    for (name, a) in [
        ("adam_actor.bin", actor),
        ("adam_critic.bin", critic),
        ("adam_log_std.bin", log_std),
    ] {
        let path = dir.join(name);
        let bytes = std::fs::read(&path).map_err(|e| PpoError::BadPolicy {
            path: path.clone(),
            why: e.to_string(),
        })?;
        adam_from(&path, &bytes, a)?;
    }
    let path = dir.join("updates.txt");
    let updates = std::fs::read_to_string(&path)
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .ok_or_else(|| PpoError::BadPolicy {
            path,
            why: "no update count".into(),
        })?;
    Ok((ac, updates))
}

/// The rows of `path` (a run's `metrics.csv` or `episodes.csv`) of updates before
/// `updates`, kept when resuming. A missing or malformed file is an error (but for a torn
/// last line of `episodes.csv`, an append cut short by a kill after the checkpoint), and with
/// `one_per_update` (metrics.csv) every update before `updates` must have its row, in
/// order: a run cannot resume with part of its history silently gone.
pub fn read_history<T: serde::de::DeserializeOwned>(
    path: &Path,
    updates: usize,
    one_per_update: bool,
    update_of: impl Fn(&T) -> usize,
) -> Result<Vec<T>, PpoError> {
    let read = if one_per_update {
        praxis_report::read_records::<T>
    } else {
        praxis_report::read_records_torn_tail::<T>
    };
    let rows: Vec<T> = read(path)?
        .into_iter()
        .filter(|r| update_of(r) < updates)
        .collect();
    if one_per_update
        && (rows.len() != updates || rows.iter().enumerate().any(|(k, r)| update_of(r) != k))
    {
        return Err(PpoError::BadPolicy {
            path: path.to_owned(),
            why: format!(
                "the checkpoint is at update {updates} but the file holds {} rows for updates 0..{updates}; cannot resume",
                rows.len()
            ),
        });
    }
    Ok(rows)
}
