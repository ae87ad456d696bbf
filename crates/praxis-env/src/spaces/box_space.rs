use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A box in ℝⁿ, `low ≤ x ≤ high` per coordinate (bounds may be infinite), that owns a seeded
/// sampler (Gymnasium's `Box`).
#[derive(Debug, Clone)]
pub struct BoxSpace {
    low: Vec<f64>,
    high: Vec<f64>,
    rng: ChaCha8Rng,
}

impl PartialEq for BoxSpace {
    fn eq(&self, other: &Self) -> bool {
        self.low == other.low && self.high == other.high
    }
}

impl BoxSpace {
    /// A box with these bounds (`low[i] ≤ high[i]`; the sampler seeded with 0).
    ///
    /// # Panics
    /// When the bounds differ in length, are NaN, or `low > high` — spaces are built by
    /// environment code from validated limits, never from user input.
    pub fn new(low: Vec<f64>, high: Vec<f64>) -> BoxSpace {
        assert_eq!(low.len(), high.len(), "box bounds of different length");
        assert!(
            low.iter().zip(&high).all(|(l, h)| l <= h),
            "box bounds must satisfy low <= high"
        );
        BoxSpace {
            low,
            high,
            rng: ChaCha8Rng::seed_from_u64(0),
        }
    }

    /// The same bound on every coordinate.
    pub fn uniform(dim: usize, low: f64, high: f64) -> BoxSpace {
        BoxSpace::new(vec![low; dim], vec![high; dim])
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// Lower bounds.
    pub fn low(&self) -> &[f64] {
        &self.low
    }

    /// Upper bounds.
    pub fn high(&self) -> &[f64] {
        &self.high
    }

    /// Whether every coordinate has finite bounds on both sides.
    pub fn is_bounded(&self) -> bool {
        self.low.iter().chain(&self.high).all(|v| v.is_finite())
    }

    /// Re-seed the sampler.
    pub fn seed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    /// A random element: uniform on bounded coordinates; like Gymnasium, standard normal on
    /// unbounded ones and shifted exponential on half-bounded ones.
    pub fn sample(&mut self) -> Vec<f64> {
        (0..self.dim())
            .map(|i| {
                let (lo, hi) = (self.low[i], self.high[i]);
                match (lo.is_finite(), hi.is_finite()) {
                    (true, true) if lo == hi => lo,
                    (true, true) => self.rng.random_range(lo..=hi),
                    (false, false) => {
                        // Box–Muller.
                        let u1: f64 = self.rng.random_range(f64::EPSILON..1.0);
                        let u2: f64 = self.rng.random();
                        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
                    }
                    (true, false) => lo - self.rng.random_range(f64::EPSILON..1.0f64).ln(),
                    (false, true) => hi + self.rng.random_range(f64::EPSILON..1.0f64).ln(),
                }
            })
            .collect()
    }

    /// Whether `x` has the right length, is finite and lies within the bounds.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.low.iter().zip(&self.high))
                .all(|(v, (l, h))| !v.is_nan() && v >= l && v <= h)
    }

    /// `x` clamped into the box.
    pub fn clip(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.low.iter().zip(&self.high))
            .map(|(v, (l, h))| v.clamp(*l, *h))
            .collect()
    }
}
