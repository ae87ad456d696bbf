//! Checkpoints that resume exactly: the actor-critic, the three Adam states and the
//! number of updates done (every random draw of an update derives from the seed and the
//! update's index, so nothing else is needed).
//! Written and verified as a [`crate::checkpoint_dir`]; `resume_from` reads one back with
//! the run's records up to it.

use std::path::Path;

use praxis_nn::Adam;
use praxis_report::RunDir;

use super::records::{EpisodeRecord, UpdateMetrics};
use super::{ActorCritic, PpoError};
use crate::checkpoint_dir::{self, adam_bytes, load_adam, read_history};

/// Write a checkpoint as `dir` (written whole beside it and swapped in, see
/// [`crate::checkpoint_dir`]).
pub fn save(
    dir: &Path,
    ac: &ActorCritic,
    actor: &Adam,
    critic: &Adam,
    log_std: &Adam,
    updates: usize,
) -> Result<(), PpoError> {
    checkpoint_dir::commit(dir, updates, |fresh| {
        ac.save(fresh)?;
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
        Ok(())
    })
}

/// Check a checkpoint against its manifest (see [`crate::checkpoint_dir::verify`]) and its
/// `updates.txt` against the manifest's count. Returns the update count.
pub fn verify(dir: &Path) -> Result<usize, PpoError> {
    let updates = checkpoint_dir::verify(dir)?;
    let count = std::fs::read_to_string(dir.join("updates.txt"))
        .ok()
        .and_then(|s| s.trim().parse::<usize>().ok());
    if count != Some(updates) {
        return Err(PpoError::BadPolicy {
            path: dir.join("updates.txt"),
            why: format!(
                "says {count:?}, the manifest {updates}; cannot resume from this checkpoint"
            ),
        });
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
    let dir = &checkpoint_dir::resolve(dir);
    let updates = verify(dir)?;
    let ac = ActorCritic::load(dir)?;
    *actor = Adam::new(ac.actor.num_params(), actor.lr).with_eps(actor.eps);
    *critic = Adam::new(ac.critic.num_params(), critic.lr).with_eps(critic.eps);
    *log_std = Adam::new(ac.log_std.len(), log_std.lr).with_eps(log_std.eps);
    for (name, a) in [
        ("adam_actor.bin", actor),
        ("adam_critic.bin", critic),
        ("adam_log_std.bin", log_std),
    ] {
        load_adam(&dir.join(name), a)?;
    }
    Ok((ac, updates))
}

/// Adam states of the three parameter groups.
pub(super) struct Optimisers {
    pub(super) actor: Adam,
    pub(super) critic: Adam,
    pub(super) log_std: Adam,
}

/// A run's records up to its checkpoint.
#[derive(Default)]
pub(super) struct History {
    /// The update records up to the checkpoint.
    pub(super) rows: Vec<UpdateMetrics>,
    /// Updates done.
    pub(super) updates: usize,
}

/// The checkpoint's weights and Adam states into `ac` and `opt`, and the run's update
/// records up to it; `episodes.csv` is cut back to the episodes before it. A checkpoint of
/// another shape, or records that do not reach it, are refused.
pub(super) fn resume_from(
    run: &RunDir,
    ac: &mut ActorCritic,
    opt: &mut Optimisers,
) -> Result<History, PpoError> {
    let ck = run.file("checkpoint");
    let (loaded, update) = load(&ck, &mut opt.actor, &mut opt.critic, &mut opt.log_std)?;
    if loaded.obs_dim() != ac.obs_dim() || loaded.act_dim() != ac.act_dim() {
        return Err(PpoError::BadPolicy {
            path: ck,
            why: format!(
                "the checkpoint maps {} → {}, the env {} → {}",
                loaded.obs_dim(),
                loaded.act_dim(),
                ac.obs_dim(),
                ac.act_dim()
            ),
        });
    }
    *ac = loaded;
    let rows = read_history::<_, PpoError>(
        &run.file("metrics.csv"),
        update,
        true,
        |r: &UpdateMetrics| r.update,
    )?;
    let episodes = read_history::<_, PpoError>(
        &run.file("episodes.csv"),
        update,
        false,
        |r: &EpisodeRecord| r.update,
    )?;
    run.write_records("episodes.csv", &episodes)?;
    Ok(History {
        rows,
        updates: update,
    })
}
