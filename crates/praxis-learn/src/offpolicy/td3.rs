//! TD3's gradient step (Fujimoto et al. 2018, "Addressing Function Approximation Error in
//! Actor-Critic Methods"), in the order of Stable-Baselines3's `TD3.train`:
//!
//! 1. the target `y = r + γ(1 − d) min_i Q̄_i(s', clip(μ̄(s') + clip(ε, ±c), ±1))`,
//!    ε ~ N(0, σ̃²) (target policy smoothing);
//! 2. each critic one Adam step on `Σ_i mean (Q_i(s, a) − y)²`;
//! 3. every `policy_delay`-th step: the actor one Adam step on `−mean Q_1(s, μ(s))`, then
//!    the critic and actor targets by Polyak averaging.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use super::OffPolicyConfig;
use super::networks::{Networks, Optimisers, critic_input, polyak};
use super::steps::{Losses, Minibatch, Scratch, critic_steps, forward, forward_all};

/// One TD3 gradient step on `mb`; `n_updates` is the count of steps including this one.
pub fn update(
    nets: &mut Networks,
    opt: &mut Optimisers,
    mb: &Minibatch,
    config: &OffPolicyConfig,
    n_updates: u64,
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
    let gamma = config.gamma as f32;
    let clip = config.target_noise_clip as f32;
    // 1. Smoothed target actions and the clipped double-Q target.
    let Some(actor_target) = nets.actor_target.as_ref() else {
        unreachable!("TD3 networks have a target actor");
    };
    let sigma = config.target_policy_noise as f32;
    let mut next_a = forward(actor_target, &mb.next_obs, b, next_ws).to_vec();
    for a in &mut next_a {
        let e: f32 = StandardNormal.sample(rng);
        *a = (*a + (sigma * e).clamp(-clip, clip)).clamp(-1.0, 1.0);
    }
    let next_q = forward_all(
        &nets.critic_targets,
        &critic_input(&mb.next_obs, &next_a, od, ad),
        b,
        target_ws,
    );
    let y: Vec<f32> = (0..b)
        .map(|k| {
            let min_q = next_q.iter().map(|q| q[k]).fold(f32::INFINITY, f32::min);
            mb.rewards[k] + gamma * mb.not_done[k] * min_q
        })
        .collect();
    // 2. Critics: Σ_i mean (Q_i − y)².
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
                loss += (e * e) as f64 / b as f64;
                d[k] = 2.0 * e / b as f32;
            }
            loss
        },
    );
    // 3. Delayed actor and target updates.
    let mut actor = f64::NAN;
    if n_updates.is_multiple_of(config.policy_delay as u64) {
        let a = forward(&nets.actor, &mb.obs, b, actor_ws).to_vec();
        let xa = critic_input(&mb.obs, &a, od, ad);
        let cws = &mut pi_ws[0];
        let q = forward(&nets.critics[0], &xa, b, cws).to_vec();
        actor = -q.iter().map(|&v| v as f64).sum::<f64>() / b as f64;
        let dq = vec![-1.0 / b as f32; b];
        let mut gx = vec![0.0f32; xa.len()];
        nets.critics[0].backward_sharded(cws, &dq, None, Some(&mut gx));
        let d_a: Vec<f32> = (0..b)
            .flat_map(|k| gx[k * (od + ad) + od..(k + 1) * (od + ad)].to_vec())
            .collect();
        let mut g = vec![0.0f32; nets.actor.num_params()];
        nets.actor
            .backward_sharded(actor_ws, &d_a, Some(&mut g), None);
        opt.actor.step(nets.actor.params_mut(), &g);
        let tau = config.tau as f32;
        for (c, t) in nets.critics.iter().zip(nets.critic_targets.iter_mut()) {
            polyak(c, t, tau);
        }
        if let Some(t) = nets.actor_target.as_mut() {
            polyak(&nets.actor, t, tau);
        }
    }
    Losses {
        critic,
        actor,
        ent_coef: f64::NAN,
    }
}
