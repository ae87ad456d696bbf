//! PPO (Schulman et al. 2017) for continuous actions, read top to bottom like CleanRL's
//! single-file PPO. One update:
//!
//! 1. reset the vector env with seeds derived from (seed, update) — episodes restart with
//!    every rollout, so an update depends only on the weights, the optimiser state and its
//!    index, which makes resuming from a checkpoint exact;
//! 2. roll out `n_steps` steps of `num_envs` envs, sampling a ~ N(μ(s), σ) (clipped to the
//!    action space for the env, stored unclipped), recording log π, V(s), rewards and how
//!    each step ended;
//! 3. GAE(λ) per env (terminated: no bootstrap; truncated, including the rollout's end:
//!    bootstrap from V of the final observation; autoreset steps are not transitions);
//! 4. `n_epochs` passes of shuffled minibatches: clipped surrogate + c1 · value loss −
//!    c2 · entropy, gradients through both MLPs, one global gradient-norm clip, Adam;
//!    optional early stop on the approximate KL;
//! 5. metrics row, checkpoint.

use std::path::Path;
use std::time::Instant;

use praxis_env::{AutoresetMode, Env, ResetOptions, VectorEnv, make};
use praxis_nn::{Adam, Workspace, scale, sum_squares};
use praxis_report::{RunDir, Series, line_plot};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

use super::gae::{StepEnd, gae};
use super::loss::{clipped_surrogate, entropy, log_prob};
use super::{ActorCritic, PpoConfig, PpoError};

/// One row of `metrics.csv`.
/// Columns of `episodes.csv`: one row per finished training episode, in the order the
/// vector env finished them (as Stable-Baselines3's Monitor files). `seconds` is the run's
/// wall time at that point of the rollout (interpolated within the rollout).
pub const EPISODES_HEADER: [&str; 8] = [
    "update",
    "timesteps",
    "seconds",
    "env",
    "return",
    "length",
    "success",
    "final_distance",
];

/// Columns of `metrics.csv`, one row per update.
pub const METRICS_HEADER: [&str; 17] = [
    "update",
    "timesteps",
    "seconds",
    "steps_per_second",
    "episodes",
    "mean_return",
    "mean_length",
    "success_rate",
    "mean_final_distance",
    "policy_loss",
    "value_loss",
    "entropy",
    "approx_kl",
    "clip_fraction",
    "explained_variance",
    "std",
    "epochs_run",
];

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct PpoReport {
    /// Updates done (in this call and before a resume).
    pub updates: usize,
    /// Environment steps.
    pub timesteps: u64,
    /// Wall time of this call (s).
    pub seconds: f64,
    /// Mean return of the episodes that ended in the last update.
    pub last_mean_return: f64,
    /// Success rate of the episodes that ended in the last update.
    pub last_success_rate: f64,
    /// Metrics rows (as in `metrics.csv`).
    pub rows: Vec<Vec<f64>>,
}

/// Adam states of the three parameter groups.
struct Optimisers {
    actor: Adam,
    critic: Adam,
    log_std: Adam,
}

/// Episode counts and sums of one rollout.
#[derive(Debug, Clone, Copy, Default)]
struct EpisodeStats {
    finished: usize,
    returns: f64,
    lengths: f64,
    successes: usize,
    final_d: f64,
}

impl EpisodeStats {
    fn add(&mut self, o: &EpisodeStats) {
        self.finished += o.finished;
        self.returns += o.returns;
        self.lengths += o.lengths;
        self.successes += o.successes;
        self.final_d += o.final_d;
    }
}

/// One group's rollout, step-major (`t · k + j` for the group's `j`-th of `k` envs).
struct Lane {
    obs: Vec<f32>,
    act: Vec<f64>,
    logp: Vec<f64>,
    val: Vec<f64>,
    rew: Vec<f64>,
    end: Vec<StepEnd>,
    final_value: Vec<Option<f64>>,
    /// V of each env's observation after the last step (the bootstrap at the cut).
    last_values: Vec<f64>,
    /// Per env, in env order (summed in that order, whatever the grouping).
    stats: Vec<EpisodeStats>,
    /// Finished episodes: (rollout step, env index in the group, return, length, final
    /// distance).
    episodes: Vec<FinishedEpisode>,
}

/// A training episode that ended in a rollout.
#[derive(Debug, Clone, Copy)]
struct FinishedEpisode {
    /// The rollout step it ended at.
    t: usize,
    /// The env (index within its group in a lane, global after the merge).
    env: usize,
    ret: f64,
    len: usize,
    /// `info["distance"]` of its last step (NaN where the task has none).
    distance: f64,
    /// `info["is_success"]` of its last step (false where the task has none).
    success: bool,
}

/// Run `t_max` steps of the group `envs` (global indices from `first`): reset each with
/// `reset_seed + index`, act with the policy's Gaussian (env `j`'s noise from `seeds[j]`),
/// reset an env within the step that ends its episode.
fn run_lane(
    envs: &mut [Box<dyn Env>],
    first: usize,
    reset_seed: u64,
    seeds: &[u64],
    ac: &ActorCritic,
    space: &praxis_env::BoxSpace,
    t_max: usize,
) -> Result<Lane, PpoError> {
    let k = envs.len();
    let (obs_dim, act_dim) = (ac.obs_dim(), ac.act_dim());
    let mut rngs: Vec<ChaCha8Rng> = seeds
        .iter()
        .map(|&s| ChaCha8Rng::seed_from_u64(s))
        .collect();
    let mut obs = Vec::with_capacity(k * obs_dim);
    for (j, env) in envs.iter_mut().enumerate() {
        let seed = reset_seed.wrapping_add((first + j) as u64);
        obs.extend(env.reset(Some(seed), &ResetOptions::default())?.0);
    }
    let mut lane = Lane {
        obs: Vec::with_capacity(t_max * k * obs_dim),
        act: Vec::with_capacity(t_max * k * act_dim),
        logp: Vec::with_capacity(t_max * k),
        val: Vec::with_capacity(t_max * k),
        rew: Vec::with_capacity(t_max * k),
        end: Vec::with_capacity(t_max * k),
        final_value: vec![None; t_max * k],
        last_values: Vec::new(),
        stats: vec![EpisodeStats::default(); k],
        episodes: Vec::new(),
    };
    let mut ws = Workspace::default();
    let mut ep_ret = vec![0.0f64; k];
    let mut ep_len = vec![0usize; k];
    let std: Vec<f64> = ac.log_std.iter().map(|s| s.exp()).collect();
    for t in 0..t_max {
        let o32 = ac.encode(&obs);
        lane.obs.extend_from_slice(&o32);
        let means = ac.means(&o32, &mut ws);
        let values = ac.values(&o32, &mut ws);
        let mut cut: Vec<(usize, Vec<f64>)> = Vec::new();
        for (j, env) in envs.iter_mut().enumerate() {
            let mu = &means[j * act_dim..(j + 1) * act_dim];
            let a: Vec<f64> = mu
                .iter()
                .zip(&std)
                .map(|(m, s)| {
                    let z: f64 = StandardNormal.sample(&mut rngs[j]);
                    m + s * z
                })
                .collect();
            lane.logp.push(log_prob(&a, mu, &ac.log_std));
            lane.val.push(values[j]);
            lane.act.extend_from_slice(&a);
            let step = env.step(&space.clip(&a))?;
            lane.rew.push(step.reward);
            ep_ret[j] += step.reward;
            ep_len[j] += 1;
            lane.end.push(if step.terminated {
                StepEnd::Terminated
            } else if step.truncated || t + 1 == t_max {
                StepEnd::Truncated
            } else {
                StepEnd::Running
            });
            let row = &mut obs[j * obs_dim..(j + 1) * obs_dim];
            if step.terminated || step.truncated {
                let st = &mut lane.stats[j];
                st.finished += 1;
                st.returns += ep_ret[j];
                st.lengths += ep_len[j] as f64;
                let d = step.info.get_number("distance").unwrap_or(f64::NAN);
                let success = step.info.get_flag("is_success").unwrap_or(false);
                st.final_d += d;
                st.successes += usize::from(success);
                lane.episodes.push(FinishedEpisode {
                    t,
                    env: j,
                    ret: ep_ret[j],
                    len: ep_len[j],
                    distance: d,
                    success,
                });
                ep_ret[j] = 0.0;
                ep_len[j] = 0;
                if !step.terminated {
                    cut.push((j, step.obs.clone()));
                }
                let (first_obs, _) = env.reset(None, &ResetOptions::default())?;
                row.copy_from_slice(&first_obs);
            } else {
                row.copy_from_slice(&step.obs);
            }
        }
        if !cut.is_empty() {
            let last: Vec<f64> = cut.iter().flat_map(|(_, o)| o.iter().copied()).collect();
            let v = ac.values(&ac.encode(&last), &mut ws);
            for ((j, _), v) in cut.iter().zip(v) {
                lane.final_value[t * k + j] = Some(v);
            }
        }
    }
    lane.last_values = ac.values(&ac.encode(&obs), &mut ws);
    Ok(lane)
}

/// Updates between checkpoints (and the metrics files written with them).
const CHECKPOINT_EVERY: usize = 10;

/// The random streams of an update, each derived from (run seed, update, salt) so an
/// update depends only on the weights, the Adam state and its index (exact resume).
/// Salt of the minibatch shuffle.
const SALT_MINIBATCHES: u64 = 1;
/// Salt of the environments' reset seeds.
const SALT_RESETS: u64 = 2;
/// Salt of environment `e`'s action noise: `SALT_NOISE + e`.
const SALT_NOISE: u64 = 16;

fn derive(seed: u64, update: usize, salt: u64) -> u64 {
    praxis_env::seeding::derive_seed(seed, update as u64, salt)
}

/// Build the vector env of a config.
pub fn make_envs(config: &PpoConfig) -> Result<VectorEnv, PpoError> {
    // `train` steps the environments itself (`run_lane`, resetting within the step that
    // ends an episode); a caller stepping the vector env gets the same semantics.
    Ok(
        VectorEnv::new(config.num_envs, |_| make(&config.env, &config.env_config))?
            .with_autoreset(AutoresetMode::SameStep),
    )
}

/// Train with PPO into the run folder `out` (`config.txt`, `metrics.csv`, plots,
/// `checkpoint/`, `policy/`). With `resume`, continue from `out/checkpoint`.
/// `on_update(timesteps, metrics_row)` reports progress.
pub fn train(
    config: &PpoConfig,
    out: &Path,
    resume: bool,
    mut on_update: impl FnMut(u64, &[f64]) + Send,
) -> Result<PpoReport, PpoError> {
    // Run the loop on a rayon worker: its joins and parallel env steps then hand work to the
    // other workers through their deques, not through the global injector, which costs a
    // futex wake-up per call (a tenth of the time with 2 threads).
    rayon::scope(|_| train_on_worker(config, out, resume, &mut on_update))
}

fn train_on_worker(
    config: &PpoConfig,
    out: &Path,
    resume: bool,
    on_update: &mut (dyn FnMut(u64, &[f64]) + Send),
) -> Result<PpoReport, PpoError> {
    config.check()?;
    let mut envs = make_envs(config)?;
    let (obs_dim, act_dim) = (envs.obs_dim(), envs.act_dim());
    let action_space = envs.envs()[0].action_space().clone();
    let run = RunDir::create(out)?;
    run.write_config(config)?;

    // Policy, optimisers and progress: fresh, or from the checkpoint.
    let mut ac = ActorCritic::new(
        obs_dim,
        act_dim,
        &config.hidden,
        config.log_std_init,
        config.seed,
    );
    if config.normalize_observation {
        let space = envs.envs()[0].observation_space();
        ac = ac.with_obs_bounds(space.low(), space.high());
    }
    let lr = config.learning_rate as f32;
    let mut opt = Optimisers {
        actor: Adam::new(ac.actor.num_params(), lr),
        critic: Adam::new(ac.critic.num_params(), lr),
        log_std: Adam::new(act_dim, lr),
    };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut episodes: Vec<Vec<f64>> = Vec::new();
    let mut start_update = 0;
    if resume {
        let ck = run.file("checkpoint");
        let (loaded, update) =
            super::checkpoint::load(&ck, &mut opt.actor, &mut opt.critic, &mut opt.log_std)?;
        if loaded.obs_dim() != obs_dim || loaded.act_dim() != act_dim {
            return Err(PpoError::BadPolicy {
                path: ck,
                why: format!(
                    "the checkpoint maps {} → {}, the env {} → {}",
                    loaded.obs_dim(),
                    loaded.act_dim(),
                    obs_dim,
                    act_dim
                ),
            });
        }
        ac = loaded;
        start_update = update;
        rows = super::checkpoint::read_metrics(
            &run.file("metrics.csv"),
            &METRICS_HEADER,
            start_update,
            true,
        )?;
        episodes = super::checkpoint::read_metrics(
            &run.file("episodes.csv"),
            &EPISODES_HEADER,
            start_update,
            false,
        )?;
    }
    for e in [&mut opt.actor, &mut opt.critic, &mut opt.log_std] {
        e.eps = 1e-5;
    }

    let steps_per_update = (config.num_envs * config.n_steps) as u64;
    let updates = config.total_timesteps.div_ceil(steps_per_update) as usize;
    let started = Instant::now();
    // Wall time of the updates before a resume.
    let seconds_before = rows.last().map_or(0.0, |r| r[2]);
    let (n, t_max) = (config.num_envs, config.n_steps);
    for update in start_update..updates {
        let t0 = Instant::now();
        // 1–2. Rollout: the environments run in groups of at most eight, one group per
        // rayon task, each with its own loop (policy on its own observations, every
        // environment its own noise stream, same-step autoreset), so the workers meet once
        // per rollout instead of once per step. A group's rows are computed one by one
        // (praxis-nn's small-batch path), so the grouping, and hence the thread count,
        // does not change any number.
        let rollout_start = seconds_before + started.elapsed().as_secs_f64();
        let mut rng = ChaCha8Rng::seed_from_u64(derive(config.seed, update, SALT_MINIBATCHES));
        let reset_seed = derive(config.seed, update, SALT_RESETS);
        let group = n.div_ceil(rayon::current_num_threads().max(1)).clamp(1, 8);
        let ac_ref = &ac;
        let space = &action_space;
        let lanes: Vec<Lane> = envs
            .envs_mut()
            .par_chunks_mut(group)
            .enumerate()
            .map(|(g, chunk)| {
                let first = g * group;
                let seeds: Vec<u64> = (first..first + chunk.len())
                    .map(|e| derive(config.seed, update, SALT_NOISE + e as u64))
                    .collect();
                run_lane(chunk, first, reset_seed, &seeds, ac_ref, space, t_max)
            })
            .collect::<Result<_, PpoError>>()?;
        let mut buf_obs = vec![0.0f32; t_max * n * obs_dim];
        let mut buf_act = vec![0.0f64; t_max * n * act_dim];
        let mut buf_logp = vec![0.0f64; t_max * n];
        let mut buf_val = vec![0.0f64; t_max * n];
        let mut buf_rew = vec![0.0f64; t_max * n];
        let mut buf_end = vec![StepEnd::Running; t_max * n];
        // V(final observation) of steps whose episode was truncated (the env has already
        // reset, so the next stored observation belongs to the next episode).
        let mut buf_final_value: Vec<Option<f64>> = vec![None; t_max * n];
        let mut last_values = vec![0.0f64; n];
        let mut stats = EpisodeStats::default();
        for (g, lane) in lanes.iter().enumerate() {
            let k = lane.last_values.len();
            for t in 0..t_max {
                for j in 0..k {
                    let (i, l) = (t * n + g * group + j, t * k + j);
                    buf_obs[i * obs_dim..(i + 1) * obs_dim]
                        .copy_from_slice(&lane.obs[l * obs_dim..(l + 1) * obs_dim]);
                    buf_act[i * act_dim..(i + 1) * act_dim]
                        .copy_from_slice(&lane.act[l * act_dim..(l + 1) * act_dim]);
                    buf_logp[i] = lane.logp[l];
                    buf_val[i] = lane.val[l];
                    buf_rew[i] = lane.rew[l];
                    buf_end[i] = lane.end[l];
                    buf_final_value[i] = lane.final_value[l];
                }
            }
            last_values[g * group..g * group + k].copy_from_slice(&lane.last_values);
        }
        for lane in &lanes {
            for s in &lane.stats {
                stats.add(s);
            }
        }
        let rollout_seconds = t0.elapsed().as_secs_f64();
        let mut finished_now: Vec<FinishedEpisode> = lanes
            .iter()
            .enumerate()
            .flat_map(|(g, lane)| {
                lane.episodes.iter().map(move |&e| FinishedEpisode {
                    env: g * group + e.env,
                    ..e
                })
            })
            .collect();
        finished_now.sort_by_key(|e| (e.t, e.env));
        for e in finished_now {
            episodes.push(vec![
                update as f64,
                (update as u64 * steps_per_update + ((e.t + 1) * n) as u64) as f64,
                rollout_start + rollout_seconds * (e.t + 1) as f64 / t_max as f64,
                e.env as f64,
                e.ret,
                e.len as f64,
                f64::from(u8::from(e.success)),
                e.distance,
            ]);
        }
        let EpisodeStats {
            finished,
            returns,
            lengths,
            successes,
            final_d,
        } = stats;

        // 3. Advantages per env.
        let mut adv = vec![0.0f64; t_max * n];
        for e in 0..n {
            let col = |b: &[f64]| (0..t_max).map(|t| b[t * n + e]).collect::<Vec<_>>();
            let (r, v) = (col(&buf_rew), col(&buf_val));
            let ends: Vec<StepEnd> = (0..t_max).map(|t| buf_end[t * n + e]).collect();
            let next: Vec<f64> = (0..t_max)
                .map(|t| {
                    if let Some(v) = buf_final_value[t * n + e] {
                        v
                    } else if t + 1 < t_max {
                        buf_val[(t + 1) * n + e]
                    } else {
                        last_values[e]
                    }
                })
                .collect();
            for (t, a) in gae(&r, &v, &next, &ends, config.gamma, config.gae_lambda)
                .into_iter()
                .enumerate()
            {
                adv[t * n + e] = a;
            }
        }
        let returns_target: Vec<f64> = adv.iter().zip(&buf_val).map(|(a, v)| a + v).collect();
        // Every stored step is a transition (the lanes reset within the ending step).
        let mut valid: Vec<usize> = (0..t_max * n).collect();

        // 4. Optimise.
        let (mut pg_sum, mut v_sum, mut kl_sum, mut clip_sum, mut batches) =
            (0.0, 0.0, 0.0, 0.0, 0usize);
        let mut epochs_run = 0;
        let mut g_actor = vec![0.0f32; ac.actor.num_params()];
        let mut g_critic = vec![0.0f32; ac.critic.num_params()];
        // Activation buffers reused by every minibatch (one per network: they run in parallel).
        let (mut aws, mut cws) = (Workspace::default(), Workspace::default());
        'epochs: for _ in 0..config.n_epochs {
            epochs_run += 1;
            valid.shuffle(&mut rng);
            let mut epoch_kl = 0.0;
            let mut epoch_batches = 0;
            for mb in valid.chunks(config.batch_size) {
                let m = mb.len();
                let mut x = Vec::with_capacity(m * obs_dim);
                for &i in mb {
                    x.extend_from_slice(&buf_obs[i * obs_dim..(i + 1) * obs_dim]);
                }
                let mut a_mb: Vec<f64> = mb.iter().map(|&i| adv[i]).collect();
                if config.normalize_advantage && m > 1 {
                    let mean = a_mb.iter().sum::<f64>() / m as f64;
                    let sd = (a_mb.iter().map(|a| (a - mean).powi(2)).sum::<f64>()
                        / (m - 1) as f64)
                        .sqrt();
                    a_mb.iter_mut().for_each(|a| *a = (*a - mean) / (sd + 1e-8));
                }
                // Actor (forward, per-sample surrogate gradient, backward) and critic
                // (c1 · mean (V − R)²) are independent: one on each core.
                let (actor_part, vl) = rayon::join(
                    || {
                        let means: Vec<f64> = ac
                            .actor
                            .forward(&x, m, &mut aws)
                            .iter()
                            .map(|&v| v as f64)
                            .collect();
                        let mut d_out = vec![0.0f32; m * act_dim];
                        let mut d_log_std = vec![0.0f64; act_dim];
                        let mut d_mu = vec![0.0f64; act_dim];
                        let (mut pg, mut kl, mut clipped) = (0.0, 0.0, 0usize);
                        for (k, &i) in mb.iter().enumerate() {
                            let a = &buf_act[i * act_dim..(i + 1) * act_dim];
                            let mu = &means[k * act_dim..(k + 1) * act_dim];
                            let (l, ratio, was_clipped) = clipped_surrogate(
                                a,
                                mu,
                                &ac.log_std,
                                buf_logp[i],
                                a_mb[k],
                                config.clip_range,
                                &mut d_mu,
                                &mut d_log_std,
                            );
                            pg += l;
                            kl += (ratio - 1.0) - ratio.ln();
                            clipped += usize::from(was_clipped);
                            for j in 0..act_dim {
                                d_out[k * act_dim + j] = (d_mu[j] / m as f64) as f32;
                            }
                        }
                        ac.actor.backward(&mut aws, &d_out, &mut g_actor);
                        (d_log_std, pg, kl, clipped)
                    },
                    || {
                        let v: Vec<f64> = ac
                            .critic
                            .forward(&x, m, &mut cws)
                            .iter()
                            .map(|&v| v as f64)
                            .collect();
                        let mut d_v = vec![0.0f32; m];
                        let mut vl = 0.0;
                        for (k, &i) in mb.iter().enumerate() {
                            let e = v[k] - returns_target[i];
                            // c1 · mean (V − R)², Stable-Baselines3's value loss.
                            vl += e * e;
                            d_v[k] = (2.0 * config.vf_coef * e / m as f64) as f32;
                        }
                        ac.critic.backward(&mut cws, &d_v, &mut g_critic);
                        vl
                    },
                );
                let (d_log_std, pg, kl, clipped) = actor_part;
                // Entropy bonus: −c2 · H, ∂H/∂log σ = 1.
                let mut g_log_std: Vec<f64> = d_log_std
                    .iter()
                    .map(|g| g / m as f64 - config.ent_coef)
                    .collect();
                // One global norm over all three groups.
                let norm = (sum_squares(&g_actor)
                    + sum_squares(&g_critic)
                    + g_log_std.iter().map(|g| g * g).sum::<f64>())
                .sqrt();
                if norm > config.max_grad_norm {
                    let s = config.max_grad_norm / (norm + 1e-6);
                    scale(&mut g_actor, s as f32);
                    scale(&mut g_critic, s as f32);
                    g_log_std.iter_mut().for_each(|g| *g *= s);
                }
                // Adam is memory-bound and short: on this thread (waking a worker costs more).
                opt.actor.step(ac.actor.params_mut(), &g_actor);
                opt.critic.step(ac.critic.params_mut(), &g_critic);
                let mut ls: Vec<f32> = ac.log_std.iter().map(|&v| v as f32).collect();
                let gls: Vec<f32> = g_log_std.iter().map(|&g| g as f32).collect();
                opt.log_std.step(&mut ls, &gls);
                ac.log_std = ls.iter().map(|&v| v as f64).collect();
                pg_sum += pg / m as f64;
                v_sum += vl / m as f64;
                kl_sum += kl / m as f64;
                clip_sum += clipped as f64 / m as f64;
                epoch_kl += kl / m as f64;
                epoch_batches += 1;
                batches += 1;
            }
            if config
                .target_kl
                .is_some_and(|k| epoch_kl / epoch_batches.max(1) as f64 > 1.5 * k)
            {
                break 'epochs;
            }
        }

        // 5. Metrics and checkpoint.
        let nb = batches.max(1) as f64;
        let ev = explained_variance(
            &valid.iter().map(|&i| buf_val[i]).collect::<Vec<_>>(),
            &valid.iter().map(|&i| returns_target[i]).collect::<Vec<_>>(),
        );
        let timesteps = (update as u64 + 1) * steps_per_update;
        let f = finished.max(1) as f64;
        let row = vec![
            update as f64,
            timesteps as f64,
            seconds_before + started.elapsed().as_secs_f64(),
            steps_per_update as f64 / t0.elapsed().as_secs_f64().max(1e-9),
            finished as f64,
            if finished > 0 { returns / f } else { f64::NAN },
            if finished > 0 { lengths / f } else { f64::NAN },
            if finished > 0 {
                successes as f64 / f
            } else {
                f64::NAN
            },
            if finished > 0 { final_d / f } else { f64::NAN },
            pg_sum / nb,
            v_sum / nb,
            entropy(&ac.log_std),
            kl_sum / nb,
            clip_sum / nb,
            ev,
            ac.log_std.iter().map(|s| s.exp()).sum::<f64>() / act_dim.max(1) as f64,
            epochs_run as f64,
        ];
        rows.push(row);
        on_update(timesteps, rows.last().map_or(&[][..], |r| r.as_slice()));
        let last = update + 1 == updates;
        if last || (update + 1) % CHECKPOINT_EVERY == 0 {
            run.write_csv("metrics.csv", &METRICS_HEADER, &rows)?;
            run.write_csv("episodes.csv", &EPISODES_HEADER, &episodes)?;
            super::checkpoint::save(
                &run.file("checkpoint"),
                &ac,
                &opt.actor,
                &opt.critic,
                &opt.log_std,
                update + 1,
            )?;
        }
    }
    ac.save(&run.file("policy"))?;
    run.write_csv("metrics.csv", &METRICS_HEADER, &rows)?;
    run.write_csv("episodes.csv", &EPISODES_HEADER, &episodes)?;
    plot_metrics(&run, &rows, &config.env)?;
    let last = rows.last().cloned().unwrap_or_default();
    Ok(PpoReport {
        updates,
        timesteps: updates as u64 * steps_per_update,
        seconds: started.elapsed().as_secs_f64(),
        last_mean_return: last.get(5).copied().unwrap_or(f64::NAN),
        last_success_rate: last.get(7).copied().unwrap_or(f64::NAN),
        rows,
    })
}

/// 1 − Var(returns − values) / Var(returns).
fn explained_variance(values: &[f64], returns: &[f64]) -> f64 {
    let n = returns.len().max(1) as f64;
    let var = |x: &mut dyn Iterator<Item = f64>| {
        let v: Vec<f64> = x.collect();
        let m = v.iter().sum::<f64>() / n;
        v.iter().map(|a| (a - m).powi(2)).sum::<f64>() / n
    };
    let vr = var(&mut returns.iter().copied());
    if vr == 0.0 {
        return f64::NAN;
    }
    1.0 - var(&mut returns.iter().zip(values).map(|(r, v)| r - v)) / vr
}

fn plot_metrics(run: &RunDir, rows: &[Vec<f64>], env: &str) -> Result<(), PpoError> {
    let series = |col: usize, label: &str| Series {
        label: label.into(),
        points: rows
            .iter()
            .filter(|r| r[col].is_finite())
            .map(|r| (r[1], r[col]))
            .collect(),
    };
    let plots: [(&str, &str, Vec<Series>); 4] = [
        (
            "return.png",
            "mean episode return",
            vec![series(5, "mean return")],
        ),
        (
            "success.png",
            "success rate (final distance < 5 cm)",
            vec![series(7, "success rate")],
        ),
        (
            "losses.png",
            "loss",
            vec![series(9, "policy loss"), series(10, "value loss")],
        ),
        (
            "diagnostics.png",
            "value",
            vec![
                series(12, "approx KL"),
                series(13, "clip fraction"),
                series(14, "explained variance"),
                series(15, "mean std"),
            ],
        ),
    ];
    for (file, y, s) in plots {
        line_plot(
            &run.file(file),
            &format!("PPO on {env}"),
            "timesteps",
            y,
            &s,
            false,
        )?;
    }
    Ok(())
}

/// What [`evaluate`] measured over its episodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Fraction of episodes whose last step reported `info["is_success"]`.
    pub success_rate: f64,
    /// Mean `info["distance"]` at the end of an episode (NaN where the task has none).
    pub mean_distance: f64,
    /// Mean energy per episode (Σ `info["energy"]`, J).
    pub mean_energy: f64,
    /// Mean return.
    pub mean_return: f64,
}

/// Run `episodes` episodes of the deterministic policy (the mean action) on `env`, seeded
/// `seed + k`.
pub fn evaluate(
    ac: &ActorCritic,
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    mut on_frame: impl FnMut(&mut dyn Env) -> Result<(), PpoError>,
) -> Result<Evaluation, PpoError> {
    let mut ws = Workspace::default();
    let (mut ok, mut dist, mut energy, mut ret) = (0usize, 0.0, 0.0, 0.0);
    let space = env.action_space().clone();
    for k in 0..episodes {
        let (mut obs, _) = env.reset(Some(seed.wrapping_add(k as u64)), &Default::default())?;
        on_frame(env)?;
        loop {
            let o32 = ac.encode(&obs);
            let a = space.clip(&ac.means(&o32, &mut ws));
            let s = env.step(&a)?;
            on_frame(env)?;
            ret += s.reward;
            energy += s.info.get_number("energy").unwrap_or(0.0);
            obs = s.obs;
            if s.terminated || s.truncated {
                let d = s.info.get_number("distance").unwrap_or(f64::NAN);
                dist += d;
                ok += usize::from(s.info.get_flag("is_success").unwrap_or(false));
                break;
            }
        }
    }
    let e = episodes.max(1) as f64;
    Ok(Evaluation {
        success_rate: ok as f64 / e,
        mean_distance: dist / e,
        mean_energy: energy / e,
        mean_return: ret / e,
    })
}
