//! TQC's gradient step (Kuznetsov et al. 2020, "Controlling Overestimation Bias with
//! Truncated Mixture of Continuous Distributional Quantile Critics"), in the order of
//! sb3-contrib's `TQC.train`: SAC's actor and entropy coefficient over N critics of M
//! quantiles each, whose target drops the top quantiles:
//!
//! 1. ã ~ π(·|s); with a learned α, one step on log α (as SAC);
//! 2. the target atoms: the N·M quantiles of the target critics at (s', a'), a' ~ π(·|s'),
//!    sorted, the top `d·N` dropped (d = `top_quantiles_to_drop_per_net`), each
//!    `r + γ(1 − d)(z − α log π(a'|s'))`;
//! 3. the critics one Adam step on the quantile Huber loss (κ = 1) of every current
//!    quantile m (τ_m = (m + ½)/M) against every target atom, averaged over all of them;
//! 4. the actor one Adam step on `mean(α log π(ã|s) − mean_{i,m} Z_{i,m}(s, ã))`;
//! 5. the targets by Polyak averaging.

use rand::Rng;

use super::OffPolicyConfig;
use super::networks::{Networks, Optimisers, SquashedSample, critic_input, polyak};
use rayon::prelude::*;

use super::steps::{
    Losses, Minibatch, SHARD_ROWS, Scratch, critic_steps, entropy_step, forward, forward_all,
    gaussian_actor_step,
};

/// One TQC gradient step on `mb`.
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
    let (n, m) = (nets.critics.len(), config.n_quantiles);
    let kept = n * m - config.top_quantiles_to_drop_per_net * n;
    let gamma = config.gamma as f32;
    // 1. π(·|s) and α.
    let pi = SquashedSample::draw(forward(&nets.actor, &mb.obs, b, actor_ws), ad, rng);
    let (alpha, _) = entropy_step(nets, opt, &pi.log_prob, target_entropy, config.ent_coef);
    // 2. Truncated target atoms, `b × kept`.
    let next_out = forward(&nets.actor, &mb.next_obs, b, next_ws);
    let next = SquashedSample::draw(next_out, ad, rng);
    let next_z = forward_all(
        &nets.critic_targets,
        &critic_input(&mb.next_obs, &next.actions, od, ad),
        b,
        target_ws,
    );
    let mut target = Vec::with_capacity(b * kept);
    let mut atoms = Vec::with_capacity(n * m);
    for k in 0..b {
        atoms.clear();
        for z in &next_z {
            atoms.extend_from_slice(&z[k * m..(k + 1) * m]);
        }
        atoms.sort_unstable_by(f32::total_cmp);
        let scale = gamma * mb.not_done[k];
        let bonus = alpha * next.log_prob[k];
        target.extend(
            atoms[..kept]
                .iter()
                .map(|z| mb.rewards[k] + scale * (z - bonus)),
        );
    }
    // 3. Quantile Huber loss, mean over (batch, critic, quantile, atom).
    let x = critic_input(&mb.obs, &mb.actions, od, ad);
    let denom = (b * n * m * kept) as f32;
    let critic = critic_steps(
        &mut nets.critics,
        &mut opt.critics,
        &x,
        b,
        critic_ws,
        |_, z, d| {
            // Rows in fixed chunks on the rayon pool (their sums in chunk order).
            let chunks: Vec<f64> = d
                .par_chunks_mut(SHARD_ROWS * m)
                .zip(z.par_chunks(SHARD_ROWS * m))
                .zip(target.par_chunks(SHARD_ROWS * kept))
                .map(|((d, z), target)| {
                    let mut loss = 0.0f64;
                    for (k, atoms) in target.chunks_exact(kept).enumerate() {
                        let grad = &mut d[k * m..(k + 1) * m];
                        loss +=
                            praxis_nn::quantile_huber(&z[k * m..(k + 1) * m], atoms, grad) as f64;
                        grad.iter_mut().for_each(|g| *g /= denom);
                    }
                    loss
                })
                .collect();
            chunks.iter().sum::<f64>() / denom as f64
        },
    );
    // 4. Actor on the mean of all quantiles of the updated critics.
    let actor = gaussian_actor_step(
        nets,
        opt,
        &mb.obs,
        (actor_ws, pi_ws),
        &pi,
        alpha,
        |zs, dz| {
            let each = 1.0 / (b * n * m) as f32;
            let mut loss = 0.0f64;
            for (z, d) in zs.iter().zip(dz.iter_mut()) {
                loss -= z.iter().map(|&v| v as f64).sum::<f64>() * each as f64;
                d.iter_mut().for_each(|g| *g = -each);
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
