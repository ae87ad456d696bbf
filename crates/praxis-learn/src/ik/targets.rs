//! Reachable targets from a seeded stream: held-out sets and training episodes.

use praxis_robot::{DofMask, ReachableSampler, RobotModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{IkController, IkLearnError, TARGET_HIGH, TARGET_LOW};

/// A reachable target and the full joint vector that reaches it.
pub type Reached = ([f64; 3], Vec<f64>);

/// Targets the enabled joints reach collision-free in the box of Eq 2.4, drawn from their
/// own ChaCha stream.
#[derive(Debug, Clone)]
pub struct TargetStream {
    sampler: ReachableSampler,
    rng: ChaCha8Rng,
    dof: String,
}

impl TargetStream {
    /// A stream for the joints of `mask`, seeded `seed`.
    pub fn new(model: &RobotModel, mask: DofMask, seed: u64) -> Result<TargetStream, IkLearnError> {
        let dof = mask
            .indices()
            .iter()
            .map(|&i| model.actuated_joint(i).name.as_str())
            .collect::<Vec<_>>()
            .join(",");
        Ok(TargetStream {
            sampler: ReachableSampler::new(model, mask, TARGET_LOW, TARGET_HIGH)?,
            rng: ChaCha8Rng::seed_from_u64(seed),
            dof,
        })
    }

    /// The stream's position (ChaCha8 word position), to save in a checkpoint.
    pub fn word_pos(&self) -> u128 {
        self.rng.get_word_pos()
    }

    /// Continue the stream from a position [`TargetStream::word_pos`] returned.
    pub fn set_word_pos(&mut self, pos: u128) {
        self.rng.set_word_pos(pos);
    }

    /// The next `n` targets.
    pub fn take(&mut self, n: usize) -> Result<Vec<[f64; 3]>, IkLearnError> {
        Ok(self.take_reached(n)?.into_iter().map(|(t, _)| t).collect())
    }

    /// The next `n` targets with the full joint vectors that reach them (a random
    /// reachable dataset).
    pub fn take_reached(&mut self, n: usize) -> Result<Vec<Reached>, IkLearnError> {
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let rng = &mut self.rng;
            match self
                .sampler
                .sample(&mut |lo, hi| rng.random_range(lo..hi))?
            {
                Some((t, q)) => out.push(([t.x, t.y, t.z], q)),
                None => {
                    return Err(IkLearnError::NoTargets {
                        dof: self.dof.clone(),
                    });
                }
            }
        }
        Ok(out)
    }
}

/// Held-out targets: `n` reachable targets from their own seeded stream.
pub fn sample_targets(
    controller: &IkController,
    n: usize,
    seed: u64,
) -> Result<Vec<[f64; 3]>, IkLearnError> {
    TargetStream::new(controller.model(), controller.mask().clone(), seed)?.take(n)
}
