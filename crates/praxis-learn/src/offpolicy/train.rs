//! The off-policy training loop, shared by SAC, TD3 and TQC (only the gradient step
//! differs), in the order of Stable-Baselines3's `OffPolicyAlgorithm.learn`:
//!
//! 1. per vector step: actions uniform in [−1, 1] until `learning_starts` environment
//!    steps, then from the policy (SAC/TQC: a sample of π; TD3: μ(s) + N(0, σ²), clipped),
//!    mapped onto the action space; the envs step with same-step autoreset and each
//!    transition enters the replay buffer with its episode's last observation (a timeout
//!    is not terminal: it bootstraps); the normaliser sees the new observations and rewards;
//! 2. every `train_freq` vector steps once past `learning_starts`: `gradient_steps`
//!    minibatches (HER-relabelled with `her`), normalised, each one gradient step;
//! 3. every `eval_freq` environment steps a round ends: an evaluation of the
//!    deterministic policy on its own env (`eval_episodes`) and a metrics row;
//! 4. every `checkpoint_freq` environment steps a segment ends: the running episodes end
//!    as truncated, the records and a checkpoint (the replay buffer included) are
//!    written, and the next segment starts with freshly seeded episodes and its own random
//!    stream (derived from the seed and the segment), so a resumed run is the
//!    uninterrupted one, bit for bit, for a given thread count.
//!
//! With `system2` (guide.rs), an episode that ends unsolved at its time limit once
//! learning has started is searched by System 2 while its steps are within
//! `system2_share` of all steps; a solved rerun joins the demonstration buffer, which
//! supplies `system2_batch_fraction` of every minibatch from then on, and
//! `total_timesteps` counts System 2's steps too (the run ends at the round in which the
//! two together reach it).
//!
//! A stop request ends the run at the next round's end without a new checkpoint: the
//! resume continues from the last one (at most `checkpoint_freq` steps are redone).

use std::path::Path;
use std::time::Instant;

use praxis_env::wrappers::RecordEpisodeStatistics;
use praxis_env::{AutoresetMode, Env, VectorEnv, VectorStep, make};
use praxis_nn::Workspace;
use praxis_report::RunDir;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::checkpoint::{self, Learner, State};
use super::guide::{Guide, to_space};
use super::networks::{Networks, SquashedSample};
use super::records::{OffPolicyEpisode, RoundMetrics, plot_metrics};
use super::steps::{Losses, Minibatch, Scratch};
use super::{Algo, Normalizer, OffPolicyConfig, OffPolicyError, OffPolicyPolicy};
use crate::TrainControl;
use crate::checkpoint_dir::read_history;
use crate::replay::{Batch, GoalLayout, ReplayBuffer, sample_her};

/// Salt of the networks' initialisation (network k: `derive(seed, k, SALT_INIT)`).
pub(super) const SALT_INIT: u64 = 1;
/// Salt of a segment's environment reset seeds.
const SALT_RESETS: u64 = 2;
/// Salt of a segment's random stream (exploration, minibatches, policy noise).
const SALT_TRAIN: u64 = 3;
/// Salt of a round's evaluation episodes.
const SALT_EVAL: u64 = 4;
/// Salt of System 2's searches (search k: `derive(seed, k, SALT_SYSTEM2)`).
const SALT_SYSTEM2: u64 = 5;

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct OffPolicyReport {
    /// Environment steps (training).
    pub timesteps: u64,
    /// Gradient steps.
    pub gradient_steps: u64,
    /// Wall time of this call (s).
    pub seconds: f64,
    /// Every round's metrics (as in `metrics.csv`).
    pub rows: Vec<RoundMetrics>,
}

/// What [`evaluate`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Fraction of episodes whose last step reported `info["is_success"]`.
    pub success_rate: f64,
    /// Mean return.
    pub mean_return: f64,
    /// Mean episode length.
    pub mean_length: f64,
}

/// Train into the run folder `out` (`config.txt`, `metrics.csv`, `episodes.csv`, plots,
/// `checkpoint/`, `policy/`); with `resume`, continue from `out/checkpoint`. `on_round`
/// sees every round's metrics.
pub fn train(
    config: &OffPolicyConfig,
    out: &Path,
    resume: bool,
    on_round: impl FnMut(&RoundMetrics) + Send,
) -> Result<OffPolicyReport, OffPolicyError> {
    let control = TrainControl::new(crate::RunMode::resume_if(resume), None);
    train_with(config, out, control, on_round)
}

/// [`train`] with a [`TrainControl`]: once `stop` is set, the run ends after the current
/// round with [`OffPolicyError::Interrupted`] (resuming from its last checkpoint).
pub fn train_with(
    config: &OffPolicyConfig,
    out: &Path,
    control: TrainControl<'_>,
    mut on_round: impl FnMut(&RoundMetrics) + Send,
) -> Result<OffPolicyReport, OffPolicyError> {
    // On a rayon worker, the critics' parallel steps hand work over through the deques.
    rayon::scope(|_| train_on_worker(config, out, control, &mut on_round))
}

fn derive(seed: u64, index: usize, salt: u64) -> u64 {
    praxis_env::seeding::derive_seed(seed, index as u64, salt)
}

fn make_envs(config: &OffPolicyConfig) -> Result<VectorEnv, OffPolicyError> {
    let env = |_| {
        let e = make(&config.env, &config.env_config)?;
        Ok(Box::new(RecordEpisodeStatistics::new(e)) as Box<dyn Env>)
    };
    Ok(VectorEnv::new(config.num_envs, env)?.with_autoreset(AutoresetMode::SameStep))
}

fn train_on_worker(
    config: &OffPolicyConfig,
    out: &Path,
    control: TrainControl<'_>,
    on_round: &mut (dyn FnMut(&RoundMetrics) + Send),
) -> Result<OffPolicyReport, OffPolicyError> {
    config.check()?;
    let mut envs = make_envs(config)?;
    let (od, ad, n) = (envs.obs_dim(), envs.act_dim(), config.num_envs);
    let layout = if config.her {
        let goal = envs.envs()[0]
            .goal()
            .ok_or_else(|| OffPolicyError::Config {
                key: "her",
                why: format!(
                    "{} is not goal-conditioned (no achieved_goal/desired_goal to relabel)",
                    config.env
                ),
            })?;
        Some(GoalLayout::of(goal)?)
    } else {
        None
    };
    let space = envs.envs()[0].action_space().clone();
    if space
        .low()
        .iter()
        .chain(space.high())
        .any(|b| !b.is_finite())
    {
        return Err(OffPolicyError::Config {
            key: "env",
            why: format!(
                "{}'s action space is unbounded; the actor's tanh needs bounds",
                config.env
            ),
        });
    }
    let mut eval_env = match config.eval_episodes {
        0 => None,
        _ => Some(make(&config.env, &config.env_config)?),
    };
    let mut guide = match config.system2 {
        true => Some(Guide::new(config)?),
        false => None,
    };
    let run = RunDir::open(out, control.mode)?;
    run.write_config(config)?;

    // The learner: fresh, or the checkpoint's with the run's records up to it.
    let (mut l, mut rows) =
        if control.resuming() && crate::checkpoint_dir::exists(&run.file("checkpoint")) {
            let l = checkpoint::load(&run.file("checkpoint"), config, od, ad)?;
            let rounds = l.state.rounds;
            let rows = read_history::<_, OffPolicyError>(
                &run.file("metrics.csv"),
                rounds,
                true,
                |r: &RoundMetrics| r.round,
            )?;
            let episodes = read_history::<_, OffPolicyError>(
                &run.file("episodes.csv"),
                rounds,
                false,
                |r: &OffPolicyEpisode| r.round,
            )?;
            run.write_records("episodes.csv", &episodes)?;
            (l, rows)
        } else {
            run.write_records::<OffPolicyEpisode>("episodes.csv", &[])?;
            let nets = Networks::new(config, od, ad);
            let opt = nets.optimisers(config.learning_rate);
            let learner = Learner {
                buffer: ReplayBuffer::new(config.buffer_size, n, od, ad)?,
                demos: match config.system2 {
                    true => Some(ReplayBuffer::new(config.system2_buffer, 1, od, ad)?),
                    false => None,
                },
                state: State {
                    normalizer: Normalizer::new(od, n, config.gamma),
                    log_ent_coef: nets.log_ent_coef as f64,
                    ..State::default()
                },
                nets,
                opt,
            };
            (learner, Vec::new())
        };

    let steps_per_round = config.eval_freq.div_ceil(n as u64) as usize;
    let total_steps = config.total_timesteps.div_ceil(n as u64) as usize;
    let rounds = total_steps.div_ceil(steps_per_round);
    let rounds_per_segment = (config.checkpoint_freq / config.eval_freq) as usize;
    let started = Instant::now();
    let seconds_before = rows.last().map_or(0.0, |r: &RoundMetrics| r.seconds);
    let mut episodes: Vec<OffPolicyEpisode> = Vec::new();
    let (mut obs, mut rng) = (Vec::new(), ChaCha8Rng::seed_from_u64(0));
    let mut vstep = VectorStep::default();
    let mut ws = Workspace::default();
    let mut scratch = Scratch::default();
    let start_round = l.state.rounds;
    let title = format!(
        "{}{} on {}",
        config.algo.as_str().to_uppercase(),
        if config.system2 {
            " guided by System 2"
        } else {
            ""
        },
        config.env
    );
    // Per env, with System 2: the running episode's first observation and actions.
    let mut first_obs: Vec<Vec<f64>> = vec![Vec::new(); n];
    let mut taken: Vec<Vec<f64>> = vec![Vec::new(); n];
    let spent = |s: &State| config.system2 && s.all_timesteps() >= config.total_timesteps;
    for round in start_round..rounds {
        if spent(&l.state) {
            break;
        }
        let t0 = Instant::now();
        let segment = round / rounds_per_segment;
        let segment_end = ((segment + 1) * rounds_per_segment).min(rounds) * steps_per_round;
        if round % rounds_per_segment == 0 || round == start_round {
            // A new segment: fresh episodes and its own random stream.
            let (o, _) = envs.reset(Some(derive(config.seed, segment, SALT_RESETS)))?;
            obs = o;
            for e in 0..n {
                first_obs[e] = obs[e * od..(e + 1) * od].to_vec();
                taken[e].clear();
            }
            rng = ChaCha8Rng::seed_from_u64(derive(config.seed, segment, SALT_TRAIN));
            let norm = &mut l.state.normalizer;
            norm.returns.iter_mut().for_each(|r| *r = 0.0);
            if config.normalize {
                norm.obs.update(&obs);
            }
        }
        let (mut sum, mut count, mut actor_updates) = (Losses::default(), 0usize, 0usize);
        let timesteps_before = l.state.timesteps;
        let first_episode = episodes.len();
        let round_end = ((round + 1) * steps_per_round).min(total_steps);
        for step in round * steps_per_round..round_end {
            // 1. Act, step, store.
            let actions = explore(&l, config, &obs, &mut rng, &mut ws);
            let mut env_actions = vec![0.0; actions.len()];
            for (a, o) in actions
                .chunks(ad.max(1))
                .zip(env_actions.chunks_mut(ad.max(1)))
            {
                to_space(a, space.low(), space.high(), o);
            }
            envs.step_into(&env_actions, &mut vstep)?;
            let mut next = vstep.obs.clone();
            let mut truncated = vstep.truncated.clone();
            let cut = step + 1 == segment_end;
            for e in 0..n {
                if let Some(last) = &vstep.final_obs[e] {
                    next[e * od..(e + 1) * od].copy_from_slice(last);
                }
                truncated[e] |= cut && !vstep.terminated[e];
                if vstep.terminated[e] || vstep.truncated[e] {
                    let info = &vstep.infos[e];
                    episodes.push(OffPolicyEpisode {
                        round,
                        timesteps: l.state.timesteps + (e + 1) as u64,
                        env: e,
                        episode_return: info.get_number("episode_return").unwrap_or(f64::NAN),
                        length: info.get_number("episode_length").unwrap_or(0.0) as usize,
                        success: info.get_flag("is_success").unwrap_or(false),
                    });
                }
            }
            if let Some(guide) = guide.as_mut() {
                // System 2: the failed episodes (unsolved at their time limit) of System 1.
                for e in 0..n {
                    taken[e].extend_from_slice(&actions[e * ad..(e + 1) * ad]);
                    if !(vstep.terminated[e] || vstep.truncated[e]) {
                        continue;
                    }
                    let s = &mut l.state;
                    let failed = vstep.truncated[e]
                        && !vstep.terminated[e]
                        && !vstep.infos[e].get_flag("is_success").unwrap_or(false);
                    if failed
                        && s.timesteps >= config.learning_starts
                        && (s.system2_timesteps as f64)
                            <= config.system2_share * s.all_timesteps() as f64
                        && !spent(s)
                    {
                        let seed = derive(config.seed, s.system2_searches as usize, SALT_SYSTEM2);
                        let found = guide.search(&first_obs[e], &taken[e], seed)?;
                        s.system2_searches += 1;
                        s.system2_timesteps += found.steps;
                        if let (Some(r), Some(demos)) = (found.solved, l.demos.as_mut()) {
                            s.system2_solved += 1;
                            r.store(demos)?;
                        }
                    }
                    // The next episode started at this step (same-step autoreset).
                    first_obs[e] = vstep.obs[e * od..(e + 1) * od].to_vec();
                    taken[e].clear();
                }
            }
            l.buffer.add(
                &obs,
                &actions,
                &vstep.rewards,
                &next,
                &vstep.terminated,
                &truncated,
            )?;
            if config.normalize {
                let done: Vec<bool> = (0..n)
                    .map(|e| vstep.terminated[e] || vstep.truncated[e])
                    .collect();
                l.state
                    .normalizer
                    .observe_step(&vstep.obs, &vstep.rewards, &done);
            }
            std::mem::swap(&mut obs, &mut vstep.obs);
            l.state.timesteps += n as u64;
            if spent(&l.state) {
                break;
            }
            // 2. Train.
            if (step + 1) % config.train_freq == 0 && l.state.timesteps > config.learning_starts {
                for _ in 0..config.gradient_steps_per_phase() {
                    let goal = envs.envs()[0].goal();
                    // System 2's share of the minibatch, once it has solved an episode.
                    let from_demos = match &l.demos {
                        Some(d) if !d.is_empty() => (config.batch_size as f64
                            * config.system2_batch_fraction)
                            .round() as usize,
                        _ => 0,
                    };
                    let draw = |buffer: &ReplayBuffer, rows: usize, rng: &mut ChaCha8Rng| match (
                        &layout, goal,
                    ) {
                        (Some(layout), Some(g)) => {
                            sample_her(buffer, g, layout, config.n_sampled_goal, rows, rng)
                        }
                        _ => buffer.sample(rows, rng),
                    };
                    let mut raw = draw(&l.buffer, config.batch_size - from_demos, &mut rng)?;
                    if let (Some(demos), true) = (&l.demos, from_demos > 0) {
                        // System 2's episodes: relabelled by HER as the agent's
                        // (`system2_her`), or replayed with the goal they reached.
                        raw.append(if config.system2_her {
                            draw(demos, from_demos, &mut rng)?
                        } else {
                            demos.sample(from_demos, &mut rng)?
                        });
                    }
                    let mb = prepare(raw, config.normalize.then_some(&l.state.normalizer));
                    l.state.gradient_steps += 1;
                    let losses = gradient_step(
                        &mut l.nets,
                        &mut l.opt,
                        &mb,
                        config,
                        l.state.gradient_steps,
                        &mut scratch,
                        &mut rng,
                    );
                    sum.critic += losses.critic;
                    if losses.actor.is_finite() {
                        sum.actor += losses.actor;
                        actor_updates += 1;
                    }
                    count += 1;
                }
            }
        }
        let train_seconds = t0.elapsed().as_secs_f64();
        // 3. Evaluate and record the round.
        let policy = snapshot(&l, config, &space);
        let eval = match eval_env.as_mut() {
            Some(env) => Some(evaluate(
                &policy,
                env.as_mut(),
                config.eval_episodes,
                derive(config.seed, round, SALT_EVAL),
                |_| Ok(()),
            )?),
            None => None,
        };
        let ended = &episodes[first_episode..];
        let mean = |f: &dyn Fn(&OffPolicyEpisode) -> f64| {
            if ended.is_empty() {
                f64::NAN
            } else {
                ended.iter().map(f).sum::<f64>() / ended.len() as f64
            }
        };
        let avg = |x: f64, k: usize| if k == 0 { f64::NAN } else { x / k as f64 };
        rows.push(RoundMetrics {
            round,
            timesteps: l.state.timesteps,
            seconds: seconds_before + started.elapsed().as_secs_f64(),
            train_seconds: rows.last().map_or(0.0, |r: &RoundMetrics| r.train_seconds)
                + train_seconds,
            steps_per_second: (l.state.timesteps - timesteps_before) as f64
                / train_seconds.max(1e-9),
            gradient_steps: l.state.gradient_steps,
            episodes: ended.len(),
            mean_return: mean(&|e| e.episode_return),
            success_rate: mean(&|e| f64::from(u8::from(e.success))),
            critic_loss: avg(sum.critic, count),
            actor_loss: avg(sum.actor, actor_updates),
            ent_coef: match config.algo {
                Algo::Td3 => f64::NAN,
                _ => config
                    .ent_coef
                    .unwrap_or((l.nets.log_ent_coef as f64).exp()),
            },
            eval_success_rate: eval.map_or(f64::NAN, |e| e.success_rate),
            eval_mean_return: eval.map_or(f64::NAN, |e| e.mean_return),
            system2_timesteps: l.state.system2_timesteps,
            system2_searches: l.state.system2_searches,
            system2_solved: l.state.system2_solved,
            all_timesteps: l.state.all_timesteps(),
        });
        on_round(&rows[rows.len() - 1]);
        l.state.rounds = round + 1;
        // 4. Segment end: records, then the checkpoint.
        let last = round + 1 == rounds || spent(&l.state);
        if (round + 1) % rounds_per_segment == 0 || last {
            run.write_records("metrics.csv", &rows)?;
            praxis_report::append_records(&run.file("episodes.csv"), &episodes)?;
            episodes.clear();
            // The figures so far (a long run has current ones), then the checkpoint.
            plot_metrics(&run, &rows, &title)?;
            checkpoint::save(&run.file("checkpoint"), &l, &policy)?;
        }
        if last {
            break;
        }
        if control.stopping() {
            RunDir::mark_interrupted(out)?;
            return Err(OffPolicyError::Interrupted {
                out: out.to_owned(),
            });
        }
    }
    let policy = snapshot(&l, config, &space);
    policy.save(&run.file("policy"))?;
    run.write_records("metrics.csv", &rows)?;
    plot_metrics(&run, &rows, &title)?;
    run.mark_complete()?;
    Ok(OffPolicyReport {
        timesteps: l.state.timesteps,
        gradient_steps: l.state.gradient_steps,
        seconds: started.elapsed().as_secs_f64(),
        rows,
    })
}

/// One gradient step of the config's learner on `mb`; `n_updates` counts the steps
/// including this one (TD3 updates its actor every `policy_delay`-th); `scratch` holds
/// the passes' workspaces from one step to the next.
pub fn gradient_step(
    nets: &mut Networks,
    opt: &mut super::Optimisers,
    mb: &Minibatch,
    config: &OffPolicyConfig,
    n_updates: u64,
    scratch: &mut Scratch,
    rng: &mut impl Rng,
) -> Losses {
    match config.algo {
        Algo::Sac => super::sac::update(nets, opt, mb, config, scratch, rng),
        Algo::Tqc => super::tqc::update(nets, opt, mb, config, scratch, rng),
        Algo::Td3 => super::td3::update(nets, opt, mb, config, n_updates, scratch, rng),
    }
}

/// The behaviour policy's actions in [−1, 1] for the current observations.
fn explore(
    l: &Learner,
    config: &OffPolicyConfig,
    obs: &[f64],
    rng: &mut ChaCha8Rng,
    ws: &mut Workspace,
) -> Vec<f64> {
    let ad = l.nets.act_dim;
    let rows = obs.len() / l.nets.obs_dim().max(1);
    if l.state.timesteps < config.learning_starts {
        return (0..rows * ad)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
    }
    let mut x: Vec<f32> = obs.iter().map(|&v| v as f32).collect();
    if config.normalize {
        l.state.normalizer.normalize_obs(&mut x);
    }
    let out = l.nets.actor.forward(&x, rows, ws);
    match config.algo {
        Algo::Td3 => {
            let sigma = config.exploration_noise;
            out.iter()
                .map(|&a| {
                    let e: f64 = StandardNormal.sample(rng);
                    (a as f64 + sigma * e).clamp(-1.0, 1.0)
                })
                .collect()
        }
        Algo::Sac | Algo::Tqc => SquashedSample::draw(out, ad, rng)
            .actions
            .iter()
            .map(|&a| a as f64)
            .collect(),
    }
}

/// A raw minibatch as the networks read it (normalised with the statistics of the moment).
fn prepare(b: Batch, normalizer: Option<&Normalizer>) -> Minibatch {
    let Batch {
        mut obs,
        actions,
        mut rewards,
        mut next_obs,
        terminated,
    } = b;
    if let Some(n) = normalizer {
        n.normalize_obs(&mut obs);
        n.normalize_obs(&mut next_obs);
        n.normalize_rewards(&mut rewards);
    }
    Minibatch {
        rows: rewards.len(),
        obs,
        actions,
        rewards,
        next_obs,
        not_done: terminated.iter().map(|t| 1.0 - t).collect(),
    }
}

/// The current actor as a policy.
fn snapshot(
    l: &Learner,
    config: &OffPolicyConfig,
    space: &praxis_env::BoxSpace,
) -> OffPolicyPolicy {
    let norm = &l.state.normalizer.obs;
    OffPolicyPolicy {
        algo: config.algo,
        actor: l.nets.actor.clone(),
        env: config.env.clone(),
        env_config: config.env_config.clone(),
        act_low: space.low().to_vec(),
        act_high: space.high().to_vec(),
        obs_stats: config
            .normalize
            .then(|| (norm.mean.clone(), norm.var.clone())),
    }
}

/// Run `episodes` episodes of the deterministic policy on `env`, episode k seeded
/// `seed + k`; `on_frame` sees the env after every reset and step (a recorder's hook).
pub fn evaluate(
    policy: &OffPolicyPolicy,
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    mut on_frame: impl FnMut(&mut dyn Env) -> Result<(), OffPolicyError>,
) -> Result<Evaluation, OffPolicyError> {
    let mut ws = Workspace::default();
    let (mut ok, mut ret, mut len) = (0usize, 0.0, 0usize);
    for k in 0..episodes {
        let (mut obs, _) = env.reset(Some(seed.wrapping_add(k as u64)), &Default::default())?;
        on_frame(env)?;
        loop {
            let a = policy.act(&obs, &mut ws);
            let s = env.step(&a)?;
            on_frame(env)?;
            ret += s.reward;
            len += 1;
            obs = s.obs;
            if s.terminated || s.truncated {
                ok += usize::from(s.info.get_flag("is_success").unwrap_or(false));
                break;
            }
        }
    }
    let e = episodes.max(1) as f64;
    Ok(Evaluation {
        success_rate: ok as f64 / e,
        mean_return: ret / e,
        mean_length: len as f64 / e,
    })
}
