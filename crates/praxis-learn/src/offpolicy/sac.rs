//! SAC's gradient step (Haarnoja et al. 2018, "Soft Actor-Critic Algorithms and
//! Applications": the learned entropy coefficient), in the order of Stable-Baselines3's
//! `SAC.train`:
//!
//! 1. ã ~ π(·|s) by the reparameterisation trick; with a learned α, one step on log α of
//!    `−log α · (log π(ã|s) + H̄)` (H̄ = −dim A), α of this step taken before it;
//! 2. the target `y = r + γ(1 − d)(min_i Q̄_i(s', a') − α log π(a'|s'))`, a' ~ π(·|s');
//! 3. each critic one Adam step on `½ Σ_i mean (Q_i(s, a) − y)²`;
//! 4. the actor one Adam step on `mean(α log π(ã|s) − min_i Q_i(s, ã))` through the
//!    updated critics;
//! 5. the targets `Q̄ ← τ Q + (1 − τ) Q̄`.

use rand::Rng;

use super::OffPolicyConfig;
use super::networks::{Networks, Optimisers, SquashedSample, critic_input, polyak};
use super::steps::{
    Losses, Minibatch, Scratch, critic_steps, entropy_step, forward, forward_all,
    gaussian_actor_step,
};

/// One SAC gradient step on `mb`.
pub fn update(
    nets: &mut Networks,
    opt: &mut Optimisers,
    mb: &Minibatch,
    config: &OffPolicyConfig,
    scratch: &mut Scratch,
    rng: &mut impl Rng,
) -> Losses {
    scratch.fit(nets.critics.len());
    let Scratch {
        actor: actor_ws,
        actor_next: next_ws,
        critics: critic_ws,
        targets: target_ws,
        critics_pi: pi_ws,
    } = scratch;
    let (b, od, ad) = (mb.rows, nets.obs_dim(), nets.act_dim);
    let target_entropy = config.target_entropy_for(ad);
    let gamma = config.gamma as f32;
    // 1. π(·|s) and α.
    let pi = SquashedSample::draw(forward(&nets.actor, &mb.obs, b, actor_ws), ad, rng);
    let (alpha, _) = entropy_step(nets, opt, &pi.log_prob, target_entropy, config.ent_coef);
    // 2. The soft target from the target critics.
    let next_out = forward(&nets.actor, &mb.next_obs, b, next_ws);
    let next = SquashedSample::draw(next_out, ad, rng);
    let next_x = critic_input(&mb.next_obs, &next.actions, od, ad);
    let next_q = forward_all(&nets.critic_targets, &next_x, b, target_ws);
    let y: Vec<f32> = (0..b)
        .map(|k| {
            let min_q = next_q.iter().map(|q| q[k]).fold(f32::INFINITY, f32::min);
            mb.rewards[k] + gamma * mb.not_done[k] * (min_q - alpha * next.log_prob[k])
        })
        .collect();
    // 3. Critics: ½ Σ_i mean (Q_i − y)².
    let x = critic_input(&mb.obs, &mb.actions, od, ad);
    let critic = critic_steps(
        &mut nets.critics,
        &mut opt.critics,
        &x,
        b,
        critic_ws,
        |_, q, d| {
            let mut loss = 0.0;
            for k in 0..b {
                let e = q[k] - y[k];
                loss += 0.5 * (e * e) as f64 / b as f64;
                d[k] = e / b as f32;
            }
            loss
        },
    );
    // 4. Actor through the updated critics: the minimum critic per row takes the gradient.
    let actor = gaussian_actor_step(
        nets,
        opt,
        &mb.obs,
        (actor_ws, pi_ws),
        &pi,
        alpha,
        |qs, dq| {
            let mut loss = 0.0;
            for k in 0..b {
                let (i, q) = qs
                    .iter()
                    .enumerate()
                    .map(|(i, q)| (i, q[k]))
                    .fold((0, f32::INFINITY), |m, c| if c.1 < m.1 { c } else { m });
                loss -= q as f64 / b as f64;
                dq[i][k] = -1.0 / b as f32;
            }
            loss
        },
    );
    // 5. Targets.
    for (c, t) in nets.critics.iter().zip(nets.critic_targets.iter_mut()) {
        polyak(c, t, config.tau as f32);
    }
    Losses {
        critic,
        actor,
        ent_coef: alpha as f64,
    }
}
