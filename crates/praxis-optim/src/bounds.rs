use crate::OptimError;

/// A box of the search space, `low[i] ≤ x[i] ≤ high[i]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bounds {
    /// Lower bounds.
    pub low: Vec<f64>,
    /// Upper bounds.
    pub high: Vec<f64>,
}

impl Bounds {
    /// A box; every bound finite and `low < high`.
    pub fn new(low: Vec<f64>, high: Vec<f64>) -> Result<Bounds, OptimError> {
        if low.len() != high.len() {
            return Err(OptimError::WrongDimension {
                expected: low.len(),
                got: high.len(),
            });
        }
        for (l, h) in low.iter().zip(&high) {
            if !(l.is_finite() && h.is_finite() && l < h) {
                return Err(OptimError::InvalidConfig {
                    field: "bounds",
                    value: *l,
                    why: "every bound must be finite with low < high",
                });
            }
        }
        Ok(Bounds { low, high })
    }

    /// The same interval on every coordinate.
    pub fn uniform(dim: usize, low: f64, high: f64) -> Result<Bounds, OptimError> {
        Bounds::new(vec![low; dim], vec![high; dim])
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// Clamp in place.
    pub fn clamp(&self, x: &mut [f64]) {
        for ((v, l), h) in x.iter_mut().zip(&self.low).zip(&self.high) {
            *v = v.clamp(*l, *h);
        }
    }

    /// Width of coordinate `i`.
    pub fn width(&self, i: usize) -> f64 {
        self.high[i] - self.low[i]
    }
}
