//! Checkpoints that resume exactly: the actor-critic, the three Adam states and the
//! number of updates done (every random draw of an update derives from the seed and the
//! update's index, so nothing else is needed).
//! Written and verified as a [`crate::checkpoint_dir`].

use std::path::Path;

use crate::checkpoint_dir::{self, adam_bytes, load_adam};

use praxis_nn::Adam;

use super::{ActorCritic, PpoError};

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
