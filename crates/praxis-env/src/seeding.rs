//! Seed derivation: SplitMix64 (Steele, Lea and Flood 2014), so every random stream of an
//! environment or learner follows from one run seed.

/// SplitMix64's increment, ⌊2⁶⁴/φ⌋.
pub const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function: a bijective mix of 64 bits.
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// One SplitMix64 step from state `x`.
pub fn splitmix64(x: u64) -> u64 {
    mix64(x.wrapping_add(GOLDEN_GAMMA))
}

/// The seed of stream `salt` at step `index` of a run seeded `seed` (e.g. an update's
/// environment resets, its minibatch order): distinct `(index, salt)` give unrelated
/// seeds, and the same triple always the same one.
pub fn derive_seed(seed: u64, index: u64, salt: u64) -> u64 {
    mix64(
        seed.wrapping_add(index.wrapping_mul(GOLDEN_GAMMA))
            .wrapping_add(salt.wrapping_mul(0xD1B5_4A32_D192_ED03)),
    )
}
