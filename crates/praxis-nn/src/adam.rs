/// The Adam optimiser (Kingma & Ba) over a flat parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Adam {
    /// Learning rate.
    pub lr: f32,
    /// First-moment decay.
    pub beta1: f32,
    /// Second-moment decay.
    pub beta2: f32,
    /// Denominator epsilon.
    pub eps: f32,
    m: Vec<f32>,
    v: Vec<f32>,
    t: u64,
}

impl Adam {
    /// The same optimiser with denominator epsilon `eps` (Stable-Baselines3's PPO: 1e-5).
    pub fn with_eps(mut self, eps: f32) -> Adam {
        self.eps = eps;
        self
    }

    /// Adam for `n` parameters with the usual constants (β1 0.9, β2 0.999, ε 1e-8).
    pub fn new(n: usize, lr: f32) -> Adam {
        Adam {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            m: vec![0.0; n],
            v: vec![0.0; n],
            t: 0,
        }
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.t
    }

    /// One descent step: `params −= lr · m̂ / (√v̂ + ε)`.
    pub fn step(&mut self, params: &mut [f32], grads: &[f32]) {
        self.t += 1;
        let b1t = 1.0 - self.beta1.powi(self.t as i32);
        let b2t = 1.0 - self.beta2.powi(self.t as i32);
        // p −= lr·m̂/(√v̂ + ε) with m̂ = m/b1t, v̂ = v/b2t, written as one zipped pass with the
        // bias corrections hoisted (no bounds checks: the loop vectorises).
        let k = [
            self.beta1,
            self.beta2,
            self.eps,
            self.lr / b1t,
            1.0 / b2t.sqrt(),
        ];
        crate::wide::adam(params, grads, &mut self.m, &mut self.v, k);
    }

    /// Moments and step count, for checkpoints.
    pub fn state(&self) -> (&[f32], &[f32], u64) {
        (&self.m, &self.v, self.t)
    }

    /// Restore moments and step count from a checkpoint.
    pub fn set_state(&mut self, m: Vec<f32>, v: Vec<f32>, t: u64) {
        self.m = m;
        self.v = v;
        self.t = t;
    }
}
