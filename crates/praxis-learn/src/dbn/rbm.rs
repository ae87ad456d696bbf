use rand::Rng;

fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// A restricted Boltzmann machine with `n` visible and `m` hidden units: weights `W`
/// (`n × m`, row-major), visible biases `a`, hidden biases `b`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rbm {
    /// Visible units.
    pub n: usize,
    /// Hidden units.
    pub m: usize,
    /// Weights, `w[i * m + j]` between visible `i` and hidden `j`.
    pub w: Vec<f64>,
    /// Visible biases.
    pub a: Vec<f64>,
    /// Hidden biases.
    pub b: Vec<f64>,
}

// Index loops mirror the equations over W (n × m).
#[allow(clippy::needless_range_loop)]
impl Rbm {
    /// Glorot-uniform weights (±√(6/(n+m))), zero biases: large enough that the hidden
    /// units learn different features from a handful of samples.
    pub fn new(n: usize, m: usize, rng: &mut impl Rng) -> Rbm {
        Rbm {
            n,
            m,
            w: {
                let s = (6.0 / (n + m) as f64).sqrt();
                (0..n * m).map(|_| rng.random_range(-s..s)).collect()
            },
            a: vec![0.0; n],
            b: vec![0.0; m],
        }
    }

    /// Eq 1: `E(v, h) = −Σᵢⱼ vᵢ hⱼ wᵢⱼ − Σᵢ vᵢ aᵢ − Σⱼ hⱼ bⱼ`.
    pub fn energy(&self, v: &[f64], h: &[f64]) -> f64 {
        let mut e = 0.0;
        for i in 0..self.n {
            for j in 0..self.m {
                e -= v[i] * h[j] * self.w[i * self.m + j];
            }
            e -= v[i] * self.a[i];
        }
        e - h.iter().zip(&self.b).map(|(h, b)| h * b).sum::<f64>()
    }

    /// Eq 3: `p(hⱼ = 1 | v) = sigmoid(Σᵢ vᵢ wᵢⱼ + bⱼ)`.
    pub fn hidden_probs(&self, v: &[f64]) -> Vec<f64> {
        (0..self.m)
            .map(|j| {
                sigmoid(
                    (0..self.n)
                        .map(|i| v[i] * self.w[i * self.m + j])
                        .sum::<f64>()
                        + self.b[j],
                )
            })
            .collect()
    }

    /// Eq 4: `p(vᵢ = 1 | h) = sigmoid(Σⱼ hⱼ wᵢⱼ + aᵢ)`.
    pub fn visible_probs(&self, h: &[f64]) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                sigmoid(
                    (0..self.m)
                        .map(|j| h[j] * self.w[i * self.m + j])
                        .sum::<f64>()
                        + self.a[i],
                )
            })
            .collect()
    }

    /// One epoch of CD-k over `data` (one full-batch update): positive phase on the data,
    /// negative phase after `k` Gibbs steps; `W += lr (⟨v h⟩_data − ⟨v h⟩_model)`, likewise
    /// for the biases. Returns the mean squared reconstruction error.
    pub fn contrastive_divergence(
        &mut self,
        data: &[Vec<f64>],
        lr: f64,
        k: usize,
        rng: &mut impl Rng,
    ) -> f64 {
        let (n, m) = (self.n, self.m);
        let mut dw = vec![0.0; n * m];
        let mut da = vec![0.0; n];
        let mut db = vec![0.0; m];
        let mut err = 0.0;
        for v0 in data {
            let h0 = self.hidden_probs(v0);
            let mut vk = v0.clone();
            let mut hk = h0.clone();
            for _ in 0..k.max(1) {
                let hs: Vec<f64> = hk
                    .iter()
                    .map(|&p| if rng.random::<f64>() < p { 1.0 } else { 0.0 })
                    .collect();
                vk = self.visible_probs(&hs);
                hk = self.hidden_probs(&vk);
            }
            for i in 0..n {
                for j in 0..m {
                    dw[i * m + j] += v0[i] * h0[j] - vk[i] * hk[j];
                }
                da[i] += v0[i] - vk[i];
                err += (v0[i] - vk[i]).powi(2);
            }
            for j in 0..m {
                db[j] += h0[j] - hk[j];
            }
        }
        let s = lr / data.len().max(1) as f64;
        self.w.iter_mut().zip(&dw).for_each(|(w, d)| *w += s * d);
        self.a.iter_mut().zip(&da).for_each(|(a, d)| *a += s * d);
        self.b.iter_mut().zip(&db).for_each(|(b, d)| *b += s * d);
        err / (data.len().max(1) * n) as f64
    }

    /// Exact log-likelihood of binary data under the model (enumerates all 2^(n+m)
    /// states; for tests and small machines only, n + m ≤ 20).
    pub fn exact_log_likelihood(&self, data: &[Vec<f64>]) -> Option<f64> {
        if self.n + self.m > 20 {
            return None;
        }
        // Free energy F(v) = −a·v − Σⱼ log(1 + e^{bⱼ + Σᵢ vᵢ wᵢⱼ}); log p(v) = −F(v) − log Z.
        let free = |v: &[f64]| -> f64 {
            let lin: f64 = v.iter().zip(&self.a).map(|(v, a)| v * a).sum();
            let soft: f64 = (0..self.m)
                .map(|j| {
                    let x = self.b[j]
                        + (0..self.n)
                            .map(|i| v[i] * self.w[i * self.m + j])
                            .sum::<f64>();
                    x.max(0.0) + (1.0 + (-x.abs()).exp()).ln()
                })
                .sum();
            -lin - soft
        };
        let all: Vec<f64> = (0..1u32 << self.n)
            .map(|bits| {
                let v: Vec<f64> = (0..self.n).map(|i| ((bits >> i) & 1) as f64).collect();
                -free(&v)
            })
            .collect();
        let mx = all.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let log_z = mx + all.iter().map(|x| (x - mx).exp()).sum::<f64>().ln();
        Some(data.iter().map(|v| -free(v) - log_z).sum::<f64>() / data.len().max(1) as f64)
    }
}
