//! Running normalisation of observations and rewards, as Stable-Baselines3's
//! `VecNormalize` with its defaults (what RL Zoo's `normalize: true` wraps an env in):
//! per-entry running mean and variance of the observations (Chan et al.'s parallel update,
//! prior count 1e-4), observations normalised as `clip((o − μ) / √(σ² + 1e-8), ±10)`;
//! rewards divided by the running standard deviation of the discounted return (with the
//! learner's γ, as RL Zoo passes its `gamma` to `VecNormalize`) and clipped to ±10.
//! The replay buffer keeps raw values; each minibatch is normalised with the statistics of
//! the moment, as SB3 does for off-policy learners.

/// Running mean and variance of a vector (Welford/Chan's parallel combination).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, Default)]
pub struct RunningMeanStd {
    /// Per-entry mean.
    pub mean: Vec<f64>,
    /// Per-entry (population) variance.
    pub var: Vec<f64>,
    /// Samples seen (starts at 1e-4, as SB3's).
    pub count: f64,
}

impl RunningMeanStd {
    /// Statistics of `dim` entries, mean 0 and variance 1 with a prior count of 1e-4.
    pub fn new(dim: usize) -> RunningMeanStd {
        RunningMeanStd {
            mean: vec![0.0; dim],
            var: vec![1.0; dim],
            count: 1e-4,
        }
    }

    /// Fold in a batch of rows (`rows × dim`, row-major).
    pub fn update(&mut self, batch: &[f64]) {
        let dim = self.mean.len().max(1);
        let n = (batch.len() / dim) as f64;
        if n == 0.0 {
            return;
        }
        for j in 0..self.mean.len() {
            let col = batch.iter().skip(j).step_by(dim);
            let m = col.clone().sum::<f64>() / n;
            let v = col.map(|x| (x - m) * (x - m)).sum::<f64>() / n;
            let delta = m - self.mean[j];
            let total = self.count + n;
            self.mean[j] += delta * n / total;
            let m2 = self.var[j] * self.count + v * n + delta * delta * self.count * n / total;
            self.var[j] = m2 / total;
        }
        self.count += n;
    }
}

/// The clip of normalised observations and rewards (`VecNormalize`'s `clip_obs`, `clip_reward`).
pub const CLIP: f64 = 10.0;
/// The variance epsilon (`VecNormalize`'s `epsilon`).
pub const EPSILON: f64 = 1e-8;

/// One observation entry normalised: `clip((x − mean) / √(var + ε), ±CLIP)`.
pub fn standardize(x: f64, mean: f64, var: f64) -> f64 {
    ((x - mean) / (var + EPSILON).sqrt()).clamp(-CLIP, CLIP)
}

/// Observation and reward normalisation of a run (see the module documentation).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, Default)]
pub struct Normalizer {
    /// Observation statistics.
    pub obs: RunningMeanStd,
    /// Discounted-return statistics.
    pub ret: RunningMeanStd,
    /// Per env: the running discounted return.
    pub returns: Vec<f64>,
    /// The discount of the returns.
    pub gamma: f64,
}

impl Normalizer {
    /// Fresh statistics for `n_envs` envs of `obs_dim` observations, returns discounted
    /// by `gamma`.
    pub fn new(obs_dim: usize, n_envs: usize, gamma: f64) -> Normalizer {
        Normalizer {
            obs: RunningMeanStd::new(obs_dim),
            ret: RunningMeanStd::new(1),
            returns: vec![0.0; n_envs],
            gamma,
        }
    }

    /// After a vector step: fold in the new observations, and the rewards into each env's
    /// discounted return (reset where the episode ended).
    pub fn observe_step(&mut self, obs: &[f64], rewards: &[f64], done: &[bool]) {
        self.obs.update(obs);
        for (r, &x) in self.returns.iter_mut().zip(rewards) {
            *r = *r * self.gamma + x;
        }
        let returns = self.returns.clone();
        self.ret.update(&returns);
        for (r, &d) in self.returns.iter_mut().zip(done) {
            if d {
                *r = 0.0;
            }
        }
    }

    /// Normalise observation rows in place (`rows × obs_dim`).
    pub fn normalize_obs(&self, x: &mut [f32]) {
        let d = self.obs.mean.len().max(1);
        for row in x.chunks_exact_mut(d) {
            for ((v, m), s) in row.iter_mut().zip(&self.obs.mean).zip(&self.obs.var) {
                *v = standardize(*v as f64, *m, *s) as f32;
            }
        }
    }

    /// Normalise rewards in place.
    pub fn normalize_rewards(&self, r: &mut [f32]) {
        let s = (self.ret.var[0] + EPSILON).sqrt();
        r.iter_mut()
            .for_each(|v| *v = (*v as f64 / s).clamp(-CLIP, CLIP) as f32);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_statistics_equal_the_batch_statistics() {
        let data: Vec<f64> = (0..300)
            .map(|i| ((i * 37 % 101) as f64) * 0.1 - 3.0)
            .collect();
        let mut rms = RunningMeanStd::new(3);
        for chunk in data.chunks(3 * 7) {
            rms.update(chunk);
        }
        for j in 0..3 {
            let col: Vec<f64> = data.iter().skip(j).step_by(3).copied().collect();
            let m = col.iter().sum::<f64>() / col.len() as f64;
            let v = col.iter().map(|x| (x - m).powi(2)).sum::<f64>() / col.len() as f64;
            assert!((rms.mean[j] - m).abs() < 1e-5, "mean {j}");
            assert!((rms.var[j] - v).abs() < 1e-4 * v.max(1.0), "var {j}");
        }
        assert!((rms.count - 100.0).abs() < 1e-3);
    }

    #[test]
    fn observations_are_standardised_and_clipped() {
        let mut n = Normalizer::new(1, 1, 0.99);
        n.obs.mean = vec![2.0];
        n.obs.var = vec![4.0];
        let mut x = [4.0f32, 2.0, 1000.0];
        n.normalize_obs(&mut x);
        assert!((x[0] - 1.0).abs() < 1e-6 && x[1] == 0.0 && x[2] == 10.0);
    }
}
