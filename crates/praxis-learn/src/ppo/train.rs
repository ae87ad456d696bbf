//! PPO (Schulman et al. 2017) for continuous actions, read top to bottom like CleanRL's
//! `ppo_continuous_action.py`. PPO knows only the env contract: success comes from
//! `info["is_success"]`, episode statistics from the `RecordEpisodeStatistics` wrapper and
//! the rollout from the vector env. One update:
//!
//! 1. reset the vector env with seeds derived from (seed, update) — episodes restart with
//!    every rollout, so an update depends only on the weights, the optimiser state and its
//!    index, which makes resuming from a checkpoint exact;
//! 2. [`VectorEnv::rollout`] `n_steps` steps, sampling a ~ N(μ(s), σ) with one noise stream
//!    per env and storing log π(a|s) and V(s) with each action;
//! 3. GAE(λ) per env (terminated: no bootstrap; truncated, including the rollout's end:
//!    bootstrap from V of the final observation);
//! 4. `n_epochs` passes of shuffled minibatches: clipped surrogate + c1 · value loss −
//!    c2 · entropy, gradients through both MLPs, one global gradient-norm clip, Adam
//!    (ε = 1e-5, as Stable-Baselines3); optional early stop on the approximate KL;
//! 5. a metrics row ([`UpdateMetrics`]), and a checkpoint every [`CHECKPOINT_EVERY`] updates.

use std::ops::Range;
use std::path::Path;
use std::time::Instant;

use praxis_env::wrappers::RecordEpisodeStatistics;
use praxis_env::{AutoresetMode, Rollout, RolloutPolicy, VectorEnv, make};
use praxis_nn::{Adam, Workspace, scale, sum_squares};
use praxis_report::RunDir;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::checkpoint::{History, Optimisers, resume_from};
use super::gae::{StepEnd, gae};
use super::loss::{clipped_surrogate, entropy, log_prob};
use super::records::{EpisodeRecord, UpdateMetrics, plot_metrics};
use super::{ActorCritic, PpoConfig, PpoError};
use crate::TrainControl;

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct PpoReport {
    /// Updates done (in this call and before a resume).
    pub updates: usize,
    /// Environment steps.
    pub timesteps: u64,
    /// Wall time of this call (s).
    pub seconds: f64,
    /// Every update's metrics (as in `metrics.csv`).
    pub rows: Vec<UpdateMetrics>,
}

impl PpoReport {
    /// The last update's metrics.
    pub fn last(&self) -> Option<&UpdateMetrics> {
        self.rows.last()
    }
}

/// Updates between checkpoints (and the metrics files written with them): a killed run
/// loses at most this many updates.
pub const CHECKPOINT_EVERY: usize = 10;

// The random streams of an update, each derived from (run seed, update, salt) so that an
// update depends only on the weights, the Adam state and its index (exact resume).
/// Salt of the minibatch shuffle.
const SALT_MINIBATCHES: u64 = 1;
/// Salt of the environments' reset seeds.
const SALT_RESETS: u64 = 2;
/// Salt of environment `e`'s action noise: `SALT_NOISE + e`.
const SALT_NOISE: u64 = 16;

fn derive(seed: u64, update: usize, salt: u64) -> u64 {
    praxis_env::seeding::derive_seed(seed, update as u64, salt)
}

/// The vector env of a config: `num_envs` copies of the env, each wrapped in
/// `RecordEpisodeStatistics`, with same-step autoreset.
pub fn make_envs(config: &PpoConfig) -> Result<VectorEnv, PpoError> {
    let env = |_| {
        let e = make(&config.env, &config.env_config)?;
        Ok(Box::new(RecordEpisodeStatistics::new(e)) as Box<dyn praxis_env::Env>)
    };
    Ok(VectorEnv::new(config.num_envs, env)?.with_autoreset(AutoresetMode::SameStep))
}

/// Train with PPO into the run folder `out` (`config.txt`, `metrics.csv`, `episodes.csv`,
/// plots, `checkpoint/`, `policy/`). With `resume`, continue from `out/checkpoint`.
/// `on_update` sees every update's metrics.
pub fn train(
    config: &PpoConfig,
    out: &Path,
    resume: bool,
    on_update: impl FnMut(&UpdateMetrics) + Send,
) -> Result<PpoReport, PpoError> {
    let control = TrainControl::new(crate::RunMode::resume_if(resume), None);
    train_with(config, out, control, on_update)
}

/// [`train`] with a [`TrainControl`]: once `stop` is set, the run writes its checkpoint
/// after the current update and returns [`PpoError::Interrupted`].
pub fn train_with(
    config: &PpoConfig,
    out: &Path,
    control: TrainControl<'_>,
    mut on_update: impl FnMut(&UpdateMetrics) + Send,
) -> Result<PpoReport, PpoError> {
    // Run the loop on a rayon worker: its joins and parallel env steps then hand work to the
    // other workers through their deques, not through the global injector, which costs a
    // futex wake-up per call (a tenth of the time with 2 threads).
    rayon::scope(|_| train_on_worker(config, out, control, &mut on_update))
}

fn train_on_worker(
    config: &PpoConfig,
    out: &Path,
    control: TrainControl<'_>,
    on_update: &mut (dyn FnMut(&UpdateMetrics) + Send),
) -> Result<PpoReport, PpoError> {
    config.check()?;
    let mut envs = make_envs(config)?;
    let (obs_dim, act_dim) = (envs.obs_dim(), envs.act_dim());
    let run = RunDir::open(out, control.mode)?;
    run.write_config(config)?;

    // Policy and optimisers: fresh, or from the checkpoint with the run's history.
    let mut ac = ActorCritic::new(
        obs_dim,
        act_dim,
        &config.hidden,
        config.log_std_init,
        config.seed,
    );
    if config.scale_observation {
        let space = envs.envs()[0].observation_space();
        ac = ac.with_obs_bounds(space.low(), space.high());
    }
    let adam = |n| Adam::new(n, config.learning_rate as f32).with_eps(1e-5);
    let mut opt = Optimisers {
        actor: adam(ac.actor.num_params()),
        critic: adam(ac.critic.num_params()),
        log_std: adam(act_dim),
    };
    // The finished training episodes since the last checkpoint: `episodes.csv` grows by
    // appends at each checkpoint, so memory does not grow with the run's length.
    let mut episodes: Vec<EpisodeRecord> = Vec::new();
    let History {
        mut rows,
        updates: start_update,
    } = if control.resuming() && crate::checkpoint_dir::exists(&run.file("checkpoint")) {
        resume_from(&run, &mut ac, &mut opt)?
    } else {
        // A new run, or one stopped before its first checkpoint: from the beginning.
        run.write_records::<EpisodeRecord>("episodes.csv", &[])?;
        History::default()
    };

    let steps_per_update = (config.num_envs * config.n_steps) as u64;
    let updates = config.total_timesteps.div_ceil(steps_per_update) as usize;
    let started = Instant::now();
    let seconds_before = rows.last().map_or(0.0, |r: &UpdateMetrics| r.seconds);
    for update in start_update..updates {
        let t0 = Instant::now();
        // The schedule's rate at the update's start (a function of its index: exact resume).
        let lr = config
            .lr_schedule
            .rate(config.learning_rate, update as f64 / updates as f64) as f32;
        for adam in [&mut opt.actor, &mut opt.critic, &mut opt.log_std] {
            adam.lr = lr;
        }
        let rollout_start = seconds_before + started.elapsed().as_secs_f64();
        // 1–2. Rollout from freshly seeded episodes.
        envs.reset(Some(derive(config.seed, update, SALT_RESETS)))?;
        let sampler = Sampler {
            ac: &ac,
            seed: config.seed,
            update,
        };
        let rollout = envs.rollout(config.n_steps, &sampler)?;
        let rollout_seconds = t0.elapsed().as_secs_f64();
        for e in &rollout.episodes {
            let at = (e.step + 1) as f64 / config.n_steps as f64;
            episodes.push(EpisodeRecord {
                update,
                timesteps: update as u64 * steps_per_update
                    + ((e.step + 1) * config.num_envs) as u64,
                seconds: rollout_start + rollout_seconds * at,
                env: e.env,
                episode_return: e.info.get_number("episode_return").unwrap_or(f64::NAN),
                length: e.info.get_number("episode_length").unwrap_or(0.0) as usize,
                success: e.info.get_flag("is_success").unwrap_or(false),
                final_distance: e.info.get_number("distance").unwrap_or(f64::NAN),
            });
        }
        // 3. Advantages and returns.
        let batch = Batch::new(&rollout, &ac, config);
        // 4. Optimise.
        let mut rng = ChaCha8Rng::seed_from_u64(derive(config.seed, update, SALT_MINIBATCHES));
        let (mut losses, mut epochs_run) = (Losses::default(), 0);
        let mut order: Vec<usize> = (0..batch.len()).collect();
        let mut ws = (Workspace::default(), Workspace::default());
        for _ in 0..config.n_epochs {
            epochs_run += 1;
            order.shuffle(&mut rng);
            let mut epoch = Losses::default();
            for mb in order.chunks(config.batch_size) {
                let step = minibatch_step(&mut ac, &mut opt, &batch, mb, config, &mut ws);
                epoch.add(&step);
                losses.add(&step);
            }
            if config
                .target_kl
                .is_some_and(|k| epoch.kl / epoch.batches.max(1) as f64 > 1.5 * k)
            {
                break;
            }
        }
        // 5. Metrics and checkpoint.
        let ended = &episodes[episodes.len() - rollout.episodes.len()..];
        let nb = losses.batches.max(1) as f64;
        rows.push(UpdateMetrics {
            update,
            timesteps: (update as u64 + 1) * steps_per_update,
            seconds: seconds_before + started.elapsed().as_secs_f64(),
            steps_per_second: steps_per_update as f64 / t0.elapsed().as_secs_f64().max(1e-9),
            episodes: ended.len(),
            mean_return: per_env_mean(ended, config.num_envs, |e| e.episode_return),
            mean_length: per_env_mean(ended, config.num_envs, |e| e.length as f64),
            success_rate: per_env_mean(ended, config.num_envs, |e| f64::from(u8::from(e.success))),
            mean_final_distance: per_env_mean(ended, config.num_envs, |e| e.final_distance),
            policy_loss: losses.policy / nb,
            value_loss: losses.value / nb,
            entropy: entropy(&ac.log_std),
            approx_kl: losses.kl / nb,
            clip_fraction: losses.clipped / nb,
            explained_variance: explained_variance(&batch.values, &batch.returns),
            std: ac.log_std.iter().map(|s| s.exp()).sum::<f64>() / act_dim.max(1) as f64,
            epochs_run,
        });
        on_update(&rows[rows.len() - 1]);
        let stopping = control.stopping();
        if update + 1 == updates || (update + 1) % CHECKPOINT_EVERY == 0 || stopping {
            // Records first, then the checkpoint: a kill in between leaves records past the
            // checkpoint, which a resume drops.
            run.write_records("metrics.csv", &rows)?;
            praxis_report::append_records(&run.file("episodes.csv"), &episodes)?;
            episodes.clear();
            let ck = run.file("checkpoint");
            super::checkpoint::save(&ck, &ac, &opt.actor, &opt.critic, &opt.log_std, update + 1)?;
            if stopping && update + 1 < updates {
                RunDir::mark_interrupted(out)?;
                return Err(PpoError::Interrupted {
                    out: out.to_owned(),
                });
            }
        }
    }
    ac.save(&run.file("policy"))?;
    let space = envs.envs()[0].action_space();
    ac.save_meta(
        &run.file("policy"),
        &config.env,
        &config.env_config,
        space.low(),
        space.high(),
    )?;
    run.write_records("metrics.csv", &rows)?;
    praxis_report::append_records(&run.file("episodes.csv"), &episodes)?;
    plot_metrics(&run, &rows, &config.env)?;
    run.mark_complete()?;
    Ok(PpoReport {
        updates,
        timesteps: updates as u64 * steps_per_update,
        seconds: started.elapsed().as_secs_f64(),
        rows,
    })
}

/// The rollout's behaviour policy: a ~ N(μ(s), σ), environment `e`'s noise from its own
/// stream (seed, update, `SALT_NOISE + e`); extras: log π(a|s) and V(s).
struct Sampler<'a> {
    ac: &'a ActorCritic,
    seed: u64,
    update: usize,
}

impl RolloutPolicy for Sampler<'_> {
    type Worker = (Vec<ChaCha8Rng>, Workspace);
    fn extras(&self) -> usize {
        2
    }
    fn worker(&self, envs: Range<usize>) -> Self::Worker {
        let salt = |e: usize| SALT_NOISE + e as u64;
        let rngs = envs
            .map(|e| ChaCha8Rng::seed_from_u64(derive(self.seed, self.update, salt(e))))
            .collect();
        (rngs, Workspace::default())
    }
    fn act(
        &self,
        (rngs, ws): &mut Self::Worker,
        obs: &[f64],
        actions: &mut [f64],
        extras: &mut [f64],
    ) {
        let ac = self.ac;
        let o32 = ac.encode(obs);
        let means = ac.means(&o32, ws);
        let values = ac.values(&o32, ws);
        let d = ac.act_dim();
        for (j, rng) in rngs.iter_mut().enumerate() {
            let mu = &means[j * d..(j + 1) * d];
            let a = &mut actions[j * d..(j + 1) * d];
            for ((a, m), ls) in a.iter_mut().zip(mu).zip(&ac.log_std) {
                let z: f64 = StandardNormal.sample(rng);
                *a = m + ls.exp() * z;
            }
            extras[2 * j] = log_prob(a, mu, &ac.log_std);
            extras[2 * j + 1] = values[j];
        }
    }
}

/// A rollout ready for optimisation, flat in (t, env) order.
struct Batch {
    obs: Vec<f32>,
    actions: Vec<f64>,
    logp: Vec<f64>,
    values: Vec<f64>,
    advantages: Vec<f64>,
    returns: Vec<f64>,
    obs_dim: usize,
    act_dim: usize,
}

impl Batch {
    /// GAE per environment; V of a truncated episode's final observation and of the
    /// observations after the rollout bootstrap it (one row at a time: the networks' rows
    /// are then computed exactly as in the rollout).
    fn new(r: &Rollout, ac: &ActorCritic, config: &PpoConfig) -> Batch {
        let (n, t_max) = (r.num_envs, r.n_steps);
        let mut ws = Workspace::default();
        let mut value_of = |o: &[f64]| ac.values(&ac.encode(o), &mut ws)[0];
        let logp: Vec<f64> = r.extras.chunks(2).map(|x| x[0]).collect();
        let values: Vec<f64> = r.extras.chunks(2).map(|x| x[1]).collect();
        let last: Vec<f64> = r
            .last_obs
            .chunks(r.obs_dim.max(1))
            .map(&mut value_of)
            .collect();
        let mut advantages = vec![0.0; t_max * n];
        for e in 0..n {
            let idx: Vec<usize> = (0..t_max).map(|t| r.index(t, e)).collect();
            let ends: Vec<StepEnd> = idx
                .iter()
                .enumerate()
                .map(
                    |(t, &i)| match (r.terminated[i], r.truncated[i] || t + 1 == t_max) {
                        (true, _) => StepEnd::Terminated,
                        (false, true) => StepEnd::Truncated,
                        _ => StepEnd::Running,
                    },
                )
                .collect();
            let next: Vec<f64> = idx
                .iter()
                .enumerate()
                .map(|(t, &i)| match &r.final_obs[i] {
                    Some(o) if !r.terminated[i] => value_of(o),
                    _ if t + 1 < t_max => values[r.index(t + 1, e)],
                    _ => last[e],
                })
                .collect();
            let rew: Vec<f64> = idx.iter().map(|&i| r.rewards[i]).collect();
            let v: Vec<f64> = idx.iter().map(|&i| values[i]).collect();
            let adv = gae(&rew, &v, &next, &ends, config.gamma, config.gae_lambda);
            for (&i, a) in idx.iter().zip(adv) {
                advantages[i] = a;
            }
        }
        let returns = advantages.iter().zip(&values).map(|(a, v)| a + v).collect();
        Batch {
            obs: ac.encode(&r.obs),
            actions: r.actions.clone(),
            logp,
            values,
            advantages,
            returns,
            obs_dim: r.obs_dim,
            act_dim: r.act_dim,
        }
    }

    fn len(&self) -> usize {
        self.values.len()
    }
}

/// Sums of the minibatch losses and statistics.
#[derive(Debug, Clone, Copy, Default)]
struct Losses {
    policy: f64,
    value: f64,
    kl: f64,
    clipped: f64,
    batches: usize,
}

impl Losses {
    fn add(&mut self, o: &Losses) {
        self.policy += o.policy;
        self.value += o.value;
        self.kl += o.kl;
        self.clipped += o.clipped;
        self.batches += o.batches;
    }
}

/// One Adam step on minibatch `mb` of `batch`; returns its (mean) losses.
fn minibatch_step(
    ac: &mut ActorCritic,
    opt: &mut Optimisers,
    batch: &Batch,
    mb: &[usize],
    config: &PpoConfig,
    (aws, cws): &mut (Workspace, Workspace),
) -> Losses {
    let (m, od, ad) = (mb.len(), batch.obs_dim, batch.act_dim);
    let mut x = Vec::with_capacity(m * od);
    for &i in mb {
        x.extend_from_slice(&batch.obs[i * od..(i + 1) * od]);
    }
    let mut adv: Vec<f64> = mb.iter().map(|&i| batch.advantages[i]).collect();
    if config.normalize_advantage && m > 1 {
        let mean = adv.iter().sum::<f64>() / m as f64;
        let sd = (adv.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / (m - 1) as f64).sqrt();
        adv.iter_mut().for_each(|a| *a = (*a - mean) / (sd + 1e-8));
    }
    let mut g_actor = vec![0.0f32; ac.actor.num_params()];
    let mut g_critic = vec![0.0f32; ac.critic.num_params()];
    // Actor (forward, per-sample surrogate gradient, backward) and critic
    // (c1 · mean (V − R)²) are independent: one on each core.
    let ac_ref = &*ac;
    let (actor_part, value_loss) = rayon::join(
        || {
            let means: Vec<f64> = ac_ref
                .actor
                .forward(&x, m, aws)
                .iter()
                .map(|&v| v as f64)
                .collect();
            let mut d_out = vec![0.0f32; m * ad];
            let (mut d_log_std, mut d_mu) = (vec![0.0f64; ad], vec![0.0f64; ad]);
            let (mut pg, mut kl, mut clipped) = (0.0, 0.0, 0usize);
            for (k, &i) in mb.iter().enumerate() {
                let mu = &means[k * ad..(k + 1) * ad];
                let a = &batch.actions[i * ad..(i + 1) * ad];
                let (l, ratio, was_clipped) = clipped_surrogate(
                    a,
                    mu,
                    &ac_ref.log_std,
                    batch.logp[i],
                    adv[k],
                    config.clip_range,
                    &mut d_mu,
                    &mut d_log_std,
                );
                pg += l;
                kl += (ratio - 1.0) - ratio.ln();
                clipped += usize::from(was_clipped);
                for j in 0..ad {
                    d_out[k * ad + j] = (d_mu[j] / m as f64) as f32;
                }
            }
            ac_ref.actor.backward(aws, &d_out, &mut g_actor);
            (d_log_std, pg, kl, clipped)
        },
        || {
            let v = ac_ref.critic.forward(&x, m, cws).to_vec();
            let mut d_v = vec![0.0f32; m];
            let mut vl = 0.0;
            for (k, &i) in mb.iter().enumerate() {
                let e = v[k] as f64 - batch.returns[i];
                vl += e * e;
                d_v[k] = (2.0 * config.vf_coef * e / m as f64) as f32;
            }
            ac_ref.critic.backward(cws, &d_v, &mut g_critic);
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
    Losses {
        policy: pg / m as f64,
        value: value_loss / m as f64,
        kl: kl / m as f64,
        clipped: clipped as f64 / m as f64,
        batches: 1,
    }
}

/// The mean of `f` over episodes, summed per environment first (in time order) and then
/// over environments, so the figure does not depend on how the envs were grouped; NaN
/// when no episode ended.
fn per_env_mean(
    episodes: &[EpisodeRecord],
    num_envs: usize,
    f: impl Fn(&EpisodeRecord) -> f64,
) -> f64 {
    if episodes.is_empty() {
        return f64::NAN;
    }
    let mut sums = vec![0.0; num_envs];
    for e in episodes {
        sums[e.env] += f(e);
    }
    sums.iter().sum::<f64>() / episodes.len() as f64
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
