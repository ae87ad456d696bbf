use super::forward_env;
use crate::{BoxSpace, Env, EnvError, Info, ResetOptions, Step};

/// Normalises observations by a running mean and variance (Welford, updated on every
/// observation unless frozen), clipped to ±`clip`, as Gymnasium's `NormalizeObservation`.
#[derive(Debug)]
pub struct NormalizeObservation<E> {
    env: E,
    space: BoxSpace,
    mean: Vec<f64>,
    m2: Vec<f64>,
    count: f64,
    clip: f64,
    frozen: bool,
}

impl<E: Env> NormalizeObservation<E> {
    /// Wrap `env`.
    pub fn new(env: E, clip: f64) -> Self {
        let n = env.observation_space().dim();
        NormalizeObservation {
            env,
            space: BoxSpace::uniform(n, -clip, clip),
            mean: vec![0.0; n],
            m2: vec![0.0; n],
            count: 0.0,
            clip,
            frozen: false,
        }
    }
    /// Stop (or resume) updating the statistics, e.g. for evaluation.
    pub fn freeze(&mut self, frozen: bool) {
        self.frozen = frozen;
    }
    /// The running mean and variance.
    pub fn statistics(&self) -> (Vec<f64>, Vec<f64>) {
        let var = self
            .m2
            .iter()
            .map(|m| {
                if self.count > 1.0 {
                    m / self.count
                } else {
                    1.0
                }
            })
            .collect();
        (self.mean.clone(), var)
    }
    fn normalize(&mut self, obs: &[f64]) -> Vec<f64> {
        if !self.frozen {
            self.count += 1.0;
            for (i, &x) in obs.iter().enumerate() {
                let d = x - self.mean[i];
                self.mean[i] += d / self.count;
                self.m2[i] += d * (x - self.mean[i]);
            }
        }
        obs.iter()
            .enumerate()
            .map(|(i, &x)| {
                let var = if self.count > 1.0 {
                    self.m2[i] / self.count
                } else {
                    1.0
                };
                ((x - self.mean[i]) / (var + 1e-8).sqrt()).clamp(-self.clip, self.clip)
            })
            .collect()
    }
}

impl<E: Env> Env for NormalizeObservation<E> {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        let (obs, info) = self.env.reset(seed, options)?;
        Ok((self.normalize(&obs), info))
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let mut s = self.env.step(action)?;
        s.obs = self.normalize(&s.obs);
        Ok(s)
    }
    fn observation_space(&self) -> &BoxSpace {
        &self.space
    }
    forward_env!();
}
