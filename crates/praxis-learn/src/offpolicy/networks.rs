//! The off-policy learners' networks on praxis-nn, as Stable-Baselines3 builds them: an
//! actor `obs → hidden (ReLU) → out` and `n_critics` critics `(obs ⊕ action) → hidden
//! (ReLU) → 1` (TQC: `→ n_quantiles`), each layer initialised as PyTorch's `nn.Linear`;
//! the squashed Gaussian policy of SAC and TQC (mean and log σ from one head, log σ
//! clamped to [−20, 2], a = tanh(u), the tanh correction with ε = 1e-6) and its backward
//! pass by the reparameterisation trick.

use praxis_nn::{Activation, Adam, Mlp};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use super::{Algo, OffPolicyConfig};

/// SB3's `LOG_STD_MIN`.
pub const LOG_STD_MIN: f32 = -20.0;
/// SB3's `LOG_STD_MAX`.
pub const LOG_STD_MAX: f32 = 2.0;
/// The tanh log-probability correction's epsilon (SB3's `TanhBijector`).
const TANH_EPS: f32 = 1e-6;

/// An off-policy learner's networks and its learned entropy coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct Networks {
    /// The learner.
    pub algo: Algo,
    /// The actor: SAC and TQC `obs → (μ, log σ)` (2 × action dimensions), TD3
    /// `obs → tanh(a)`.
    pub actor: Mlp,
    /// TD3's target actor.
    pub actor_target: Option<Mlp>,
    /// The critics: `(obs ⊕ action) → Q` (TQC: quantiles).
    pub critics: Vec<Mlp>,
    /// Their Polyak-averaged targets.
    pub critic_targets: Vec<Mlp>,
    /// log α (SAC, TQC).
    pub log_ent_coef: f32,
    /// Action dimensions.
    pub act_dim: usize,
}

/// The Adam states of [`Networks`].
#[derive(Debug, Clone, PartialEq)]
pub struct Optimisers {
    /// The actor's.
    pub actor: Adam,
    /// One per critic (Adam is elementwise: the same as one over all of them).
    pub critics: Vec<Adam>,
    /// log α's.
    pub ent_coef: Adam,
}

impl Networks {
    /// Fresh networks for `obs_dim` observations and `act_dim` actions, seeded.
    pub fn new(config: &OffPolicyConfig, obs_dim: usize, act_dim: usize) -> Networks {
        let seeded = |sizes: Vec<usize>, output: Activation, k: u64| {
            let mut net = Mlp::new(&sizes, Activation::Relu, output, 0);
            net.init_fan_in_uniform(praxis_env::seeding::derive_seed(
                config.seed,
                k,
                super::train::SALT_INIT,
            ));
            net
        };
        let with_io = |i: usize, o: usize| {
            let mut s = vec![i];
            s.extend(&config.hidden);
            s.push(o);
            s
        };
        let (actor_out, actor_act) = match config.algo {
            Algo::Td3 => (act_dim, Activation::Tanh),
            Algo::Sac | Algo::Tqc => (2 * act_dim, Activation::Identity),
        };
        let actor = seeded(with_io(obs_dim, actor_out), actor_act, 0);
        let q_out = if config.algo == Algo::Tqc {
            config.n_quantiles
        } else {
            1
        };
        let critics: Vec<Mlp> = (0..config.n_critics)
            .map(|i| {
                seeded(
                    with_io(obs_dim + act_dim, q_out),
                    Activation::Identity,
                    1 + i as u64,
                )
            })
            .collect();
        Networks {
            algo: config.algo,
            actor_target: (config.algo == Algo::Td3).then(|| actor.clone()),
            actor,
            critic_targets: critics.clone(),
            critics,
            log_ent_coef: (config.ent_coef_init as f32).ln(),
            act_dim,
        }
    }

    /// Fresh Adam states for these networks (SB3: β 0.9/0.999, ε 1e-8).
    pub fn optimisers(&self, learning_rate: f64) -> Optimisers {
        let lr = learning_rate as f32;
        Optimisers {
            actor: Adam::new(self.actor.num_params(), lr),
            critics: self
                .critics
                .iter()
                .map(|c| Adam::new(c.num_params(), lr))
                .collect(),
            ent_coef: Adam::new(1, lr),
        }
    }

    /// The observation width.
    pub fn obs_dim(&self) -> usize {
        self.actor.input_dim()
    }
}

/// Rows of `obs ⊕ action`, the critics' input.
pub fn critic_input(obs: &[f32], actions: &[f32], obs_dim: usize, act_dim: usize) -> Vec<f32> {
    let rows = obs.len() / obs_dim.max(1);
    let mut x = Vec::with_capacity(rows * (obs_dim + act_dim));
    for b in 0..rows {
        x.extend_from_slice(&obs[b * obs_dim..(b + 1) * obs_dim]);
        x.extend_from_slice(&actions[b * act_dim..(b + 1) * act_dim]);
    }
    x
}

/// `target ← τ·net + (1 − τ)·target`.
pub fn polyak(net: &Mlp, target: &mut Mlp, tau: f32) {
    for (t, p) in target.params_mut().iter_mut().zip(net.params()) {
        *t = *t * (1.0 - tau) + p * tau;
    }
}

/// Squashed Gaussian actions drawn from an actor's output rows (`rows × 2·act_dim`: μ then
/// log σ), with what the backward pass needs.
#[derive(Debug, Clone, Default)]
pub struct SquashedSample {
    /// a = tanh(μ + σ ε), `rows × act_dim`.
    pub actions: Vec<f32>,
    /// log π(a|s) per row.
    pub log_prob: Vec<f32>,
    eps: Vec<f32>,
    std: Vec<f32>,
    /// Whether log σ was inside the clamp (its gradient passes).
    inside: Vec<bool>,
    act_dim: usize,
}

impl SquashedSample {
    /// Draw one action per row (ε ~ N(0, 1) from `rng`, row by row).
    pub fn draw(out: &[f32], act_dim: usize, rng: &mut impl Rng) -> SquashedSample {
        let rows = out.len() / (2 * act_dim).max(1);
        let half_log_2pi = 0.5 * (2.0 * std::f32::consts::PI).ln();
        let mut s = SquashedSample {
            actions: Vec::with_capacity(rows * act_dim),
            log_prob: Vec::with_capacity(rows),
            eps: Vec::with_capacity(rows * act_dim),
            std: Vec::with_capacity(rows * act_dim),
            inside: Vec::with_capacity(rows * act_dim),
            act_dim,
        };
        for row in out.chunks_exact(2 * act_dim) {
            let mut lp = 0.0f32;
            for j in 0..act_dim {
                let raw = row[act_dim + j];
                let ls = raw.clamp(LOG_STD_MIN, LOG_STD_MAX);
                let sd = ls.exp();
                let e: f32 = StandardNormal.sample(rng);
                let a = (row[j] + sd * e).tanh();
                lp += -0.5 * e * e - ls - half_log_2pi - (1.0 - a * a + TANH_EPS).ln();
                s.actions.push(a);
                s.eps.push(e);
                s.std.push(sd);
                s.inside.push((LOG_STD_MIN..=LOG_STD_MAX).contains(&raw));
            }
            s.log_prob.push(lp);
        }
        s
    }

    /// The gradient with respect to the actor's output rows of a loss whose gradient is
    /// `d_log_prob` per row with respect to log π and `d_actions` with respect to a.
    pub fn backward(&self, d_log_prob: &[f32], d_actions: &[f32]) -> Vec<f32> {
        let d = self.act_dim;
        let mut g = vec![0.0f32; self.actions.len() * 2];
        for (b, &c) in d_log_prob.iter().enumerate() {
            for j in 0..d {
                let k = b * d + j;
                let a = self.actions[k];
                let one_minus = 1.0 - a * a;
                // ∂/∂u of a = tanh u and of −log(1 − a² + ε) in log π.
                let du =
                    d_actions[k] * one_minus + c * 2.0 * a * one_minus / (one_minus + TANH_EPS);
                g[b * 2 * d + j] = du;
                // u = μ + σε: ∂u/∂log σ = σε; log π has −log σ directly.
                g[b * 2 * d + d + j] = if self.inside[k] {
                    du * self.std[k] * self.eps[k] - c
                } else {
                    0.0
                };
            }
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// L = Σ_b w_b log π_b + Σ v·a with the same noise: backward against finite differences.
    #[test]
    fn squashed_gaussian_backward_matches_central_differences() {
        let out = vec![0.3f32, -0.7, -0.5, -1.2, 1.1, 0.2, 0.4, -0.1];
        let (w, v) = ([0.7f32, -0.4], [0.3f32, -1.1, 0.5, 0.9]);
        let loss = |o: &[f32]| {
            let s = SquashedSample::draw(o, 2, &mut ChaCha8Rng::seed_from_u64(9));
            let lp: f64 = s.log_prob.iter().zip(&w).map(|(l, w)| (l * w) as f64).sum();
            lp + s
                .actions
                .iter()
                .zip(&v)
                .map(|(a, v)| (a * v) as f64)
                .sum::<f64>()
        };
        let s = SquashedSample::draw(&out, 2, &mut ChaCha8Rng::seed_from_u64(9));
        let g = s.backward(&w, &v);
        for k in 0..out.len() {
            let (mut p, mut m) = (out.clone(), out.clone());
            p[k] += 1e-3;
            m[k] -= 1e-3;
            let fd = (loss(&p) - loss(&m)) / 2e-3;
            assert!(
                (g[k] as f64 - fd).abs() < 2e-2 * (1.0 + fd.abs()),
                "{k}: {} vs {fd}",
                g[k]
            );
        }
    }
}
