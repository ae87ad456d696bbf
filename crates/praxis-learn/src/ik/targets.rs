//! Held-out targets the enabled joints can reach.

use praxis_robot::ReachableSampler;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{IkController, IkLearnError, TARGET_HIGH, TARGET_LOW};

/// Held-out targets: `n` reachable targets from their own seeded stream.
pub fn sample_targets(
    controller: &IkController,
    n: usize,
    seed: u64,
) -> Result<Vec<[f64; 3]>, IkLearnError> {
    let mut sampler = ReachableSampler::new(
        controller.model(),
        controller.mask().clone(),
        TARGET_LOW,
        TARGET_HIGH,
    )?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        match sampler.sample(&mut |lo, hi| rng.random_range(lo..hi))? {
            Some((t, _)) => out.push([t.x, t.y, t.z]),
            None => {
                return Err(IkLearnError::NoTargets {
                    dof: format!("{:?}", controller.mask().indices()),
                });
            }
        }
    }
    Ok(out)
}
