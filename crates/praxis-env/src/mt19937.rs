//! Target sampling with the Mersenne Twister, as the thesis does (§2.4), bit-compatible with
//! Python's `random` module: `PythonRandom::new(seed)` gives the same `random()` and
//! `uniform(a, b)` sequence as `random.seed(seed)` in CPython.

use rand_mt::Mt;

/// An MT19937 stream seeded like CPython's `random.seed(int)`.
#[derive(Debug, Clone)]
pub struct PythonRandom {
    mt: Mt,
}

impl PythonRandom {
    /// Seed as `random.seed(seed)` (init_by_array over the seed's 32-bit words).
    pub fn new(seed: u64) -> PythonRandom {
        let key: Vec<u32> = if seed >> 32 == 0 {
            vec![seed as u32]
        } else {
            vec![seed as u32, (seed >> 32) as u32]
        };
        PythonRandom {
            mt: Mt::new_with_key(key),
        }
    }

    /// A float in [0, 1) with 53 random bits (`random.random()`).
    pub fn random(&mut self) -> f64 {
        let a = (self.mt.next_u32() >> 5) as f64;
        let b = (self.mt.next_u32() >> 6) as f64;
        (a * 67_108_864.0 + b) * (1.0 / 9_007_199_254_740_992.0)
    }

    /// `a + (b − a) · random()` (`random.uniform(a, b)`).
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.random()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_cpython_random() {
        // python3 -c "import random; random.seed(42); print([random.random() for _ in range(3)])"
        let mut r = PythonRandom::new(42);
        assert_eq!(r.random(), 0.6394267984578837);
        assert_eq!(r.random(), 0.025010755222666936);
        assert_eq!(r.random(), 0.27502931836911926);
        // random.seed(2**40 + 5): a two-word key.
        let mut r = PythonRandom::new((1u64 << 40) + 5);
        assert_eq!(r.random(), 0.5043802970418443);
        assert_eq!(r.random(), 0.2686044399723282);
        // random.seed(0); random.uniform(-0.5, 0.5)
        assert_eq!(PythonRandom::new(0).uniform(-0.5, 0.5), 0.3444218515250481);
    }
}
