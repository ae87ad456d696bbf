//! The pieces the three update rules share: a minibatch ready for the networks, the
//! critics' forward and gradient steps (one critic per rayon task: the result does not
//! depend on the thread count), the entropy coefficient's step, and the squashed-Gaussian
//! actor's step through the critics.

use praxis_nn::{Mlp, ShardedWorkspace};
use rayon::prelude::*;

use super::networks::{Networks, Optimisers, SquashedSample, critic_input};

/// Rows per shard of every network pass over a minibatch: the shards run on the rayon
/// pool, so a minibatch of a few hundred rows uses every core; fixed, so the numbers never
/// depend on the thread count.
pub const SHARD_ROWS: usize = 128;

/// A forward pass of `net` over `rows` rows in shards of [`SHARD_ROWS`].
pub fn forward<'w>(net: &Mlp, x: &[f32], rows: usize, ws: &'w mut ShardedWorkspace) -> &'w [f32] {
    net.forward_sharded(x, rows, SHARD_ROWS, ws)
}

/// A forward pass of one of `n` critics, which run side by side: shards `n` times as
/// large, so that the critics and their shards together make about as many tasks as one
/// network's shards (more would only add the pool's overhead).
fn forward_critic<'w>(
    net: &Mlp,
    n: usize,
    x: &[f32],
    rows: usize,
    ws: &'w mut ShardedWorkspace,
) -> &'w [f32] {
    net.forward_sharded(x, rows, SHARD_ROWS * n.max(1), ws)
}

/// The workspaces of a learner's passes, kept across gradient steps (no allocation once
/// warm): the actor's at s and at s', and per critic those of its own step, of its
/// target and of the actor's step through it.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    /// The actor at s.
    pub actor: ShardedWorkspace,
    /// The actor (or TD3's target actor) at s'.
    pub actor_next: ShardedWorkspace,
    /// Per critic: its own step.
    pub critics: Vec<ShardedWorkspace>,
    /// Per critic: its target at s'.
    pub targets: Vec<ShardedWorkspace>,
    /// Per critic: the actor's step through it.
    pub critics_pi: Vec<ShardedWorkspace>,
}

impl Scratch {
    /// Room for `n` critics.
    pub fn fit(&mut self, n: usize) {
        for v in [&mut self.critics, &mut self.targets, &mut self.critics_pi] {
            v.resize_with(n, ShardedWorkspace::default);
        }
    }
}

/// A minibatch as the networks read it: normalised observations, actions in [−1, 1],
/// rewards (normalised with `normalize`), and 1 − terminated.
#[derive(Debug, Clone, Default)]
pub struct Minibatch {
    /// Rows.
    pub rows: usize,
    /// Observations, `rows × obs_dim`.
    pub obs: Vec<f32>,
    /// Actions, `rows × act_dim`.
    pub actions: Vec<f32>,
    /// Rewards.
    pub rewards: Vec<f32>,
    /// Next observations.
    pub next_obs: Vec<f32>,
    /// 0 where the transition ended the episode in a terminal state, else 1.
    pub not_done: Vec<f32>,
}

/// Mean losses of one gradient step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Losses {
    /// The critics' loss.
    pub critic: f64,
    /// The actor's loss (NaN on a TD3 step without an actor update).
    pub actor: f64,
    /// The entropy coefficient α used.
    pub ent_coef: f64,
}

/// Every critic's outputs for input rows `x` (`rows × (obs + act)`), one critic per task.
pub fn forward_all(
    critics: &[Mlp],
    x: &[f32],
    rows: usize,
    wss: &mut [ShardedWorkspace],
) -> Vec<Vec<f32>> {
    let n = critics.len();
    critics
        .par_iter()
        .zip(wss.par_iter_mut())
        .map(|(c, ws)| forward_critic(c, n, x, rows, ws).to_vec())
        .collect()
}

/// One Adam step of every critic on input rows `x`: `grad(i, outputs, d_outputs)` returns
/// critic `i`'s part of the loss and writes its gradient with respect to the outputs.
/// Returns the summed loss.
pub fn critic_steps(
    critics: &mut [Mlp],
    optimisers: &mut [praxis_nn::Adam],
    x: &[f32],
    rows: usize,
    wss: &mut [ShardedWorkspace],
    grad: impl Fn(usize, &[f32], &mut [f32]) -> f64 + Sync,
) -> f64 {
    let n = critics.len();
    let losses: Vec<f64> = critics
        .par_iter_mut()
        .zip(optimisers.par_iter_mut())
        .zip(wss.par_iter_mut())
        .enumerate()
        .map(|(i, ((c, adam), ws))| {
            let q = forward_critic(c, n, x, rows, ws).to_vec();
            let mut d = vec![0.0f32; q.len()];
            let loss = grad(i, &q, &mut d);
            let mut g = vec![0.0f32; c.num_params()];
            c.backward_sharded(ws, &d, Some(&mut g), None);
            adam.step(c.params_mut(), &g);
            loss
        })
        .collect();
    losses.iter().sum()
}

/// α for this step, and with a learned α one Adam step on log α of
/// `−mean(log α · (log π + target entropy))` (SB3: the α of this step's losses is the one
/// before its own update). Returns (α, the α loss).
pub fn entropy_step(
    nets: &mut Networks,
    opt: &mut Optimisers,
    log_prob: &[f32],
    target_entropy: f64,
    fixed: Option<f64>,
) -> (f32, f64) {
    if let Some(a) = fixed {
        return (a as f32, 0.0);
    }
    let alpha = nets.log_ent_coef.exp();
    let n = log_prob.len().max(1) as f64;
    let mean = log_prob.iter().map(|&l| l as f64).sum::<f64>() / n + target_entropy;
    let mut p = [nets.log_ent_coef];
    opt.ent_coef.step(&mut p, &[-mean as f32]);
    let loss = -(nets.log_ent_coef as f64) * mean;
    nets.log_ent_coef = p[0];
    (alpha, loss)
}

/// The squashed-Gaussian actor's step: `mean(α log π(ã|s) + q_loss(Q(s, ã)))` through the
/// (already updated) critics, where `q_grad(outputs, d_outputs)` gives the Q part's loss
/// and its gradient with respect to every critic's outputs. `actor_ws` holds the actor's
/// forward pass that drew `pi`, `wss` the critics' workspaces of this step. Returns the actor loss.
pub fn gaussian_actor_step(
    nets: &mut Networks,
    opt: &mut Optimisers,
    obs: &[f32],
    (actor_ws, wss): (&mut ShardedWorkspace, &mut [ShardedWorkspace]),
    pi: &SquashedSample,
    alpha: f32,
    q_grad: impl Fn(&[Vec<f32>], &mut [Vec<f32>]) -> f64,
) -> f64 {
    let (od, ad) = (nets.obs_dim(), nets.act_dim);
    let rows = pi.log_prob.len();
    let x = critic_input(obs, &pi.actions, od, ad);
    let n = nets.critics.len();
    let qs: Vec<Vec<f32>> = nets
        .critics
        .par_iter()
        .zip(wss.par_iter_mut())
        .map(|(c, ws)| forward_critic(c, n, &x, rows, ws).to_vec())
        .collect();
    let mut dq: Vec<Vec<f32>> = qs.iter().map(|q| vec![0.0; q.len()]).collect();
    let q_loss = q_grad(&qs, &mut dq);
    // ∂(Q part)/∂ã: each critic's input gradient, the action columns summed.
    let grads_in: Vec<Vec<f32>> = nets
        .critics
        .par_iter()
        .zip(wss.par_iter_mut())
        .zip(dq.par_iter())
        .map(|((c, ws), d)| {
            let mut g = vec![0.0f32; x.len()];
            c.backward_sharded(ws, d, None, Some(&mut g));
            g
        })
        .collect();
    let mut d_actions = vec![0.0f32; rows * ad];
    for g in &grads_in {
        for b in 0..rows {
            for j in 0..ad {
                d_actions[b * ad + j] += g[b * (od + ad) + od + j];
            }
        }
    }
    let c = alpha / rows as f32;
    let d_log_prob = vec![c; rows];
    let d_out = pi.backward(&d_log_prob, &d_actions);
    let mut g = vec![0.0f32; nets.actor.num_params()];
    nets.actor
        .backward_sharded(actor_ws, &d_out, Some(&mut g), None);
    opt.actor.step(nets.actor.params_mut(), &g);
    let entropy_part = pi.log_prob.iter().map(|&l| l as f64).sum::<f64>() * alpha as f64;
    entropy_part / rows as f64 + q_loss
}
