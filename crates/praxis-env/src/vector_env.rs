//! Many environments stepped in parallel (Gymnasium's vector API, next-step or same-step
//! autoreset).

use rayon::prelude::*;

use crate::rollout::{EpisodeEnd, Rollout, RolloutPolicy};
use crate::schedule::Adaptive;
use crate::{Env, EnvError, Info, ResetOptions, Schedule, Step};

/// The results of [`VectorEnv::step`], one entry per environment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VectorStep {
    /// Observations, `num_envs × obs_dim` row-major.
    pub obs: Vec<f64>,
    /// Rewards.
    pub rewards: Vec<f64>,
    /// Terminated flags.
    pub terminated: Vec<bool>,
    /// Truncated flags.
    pub truncated: Vec<bool>,
    /// Infos.
    pub infos: Vec<Info>,
    /// Next-step autoreset only: whether each environment was reset in this step (its
    /// action ignored, reward 0; its info is the reset's). Gymnasium's vector envs report
    /// this in no info key, so neither does praxis.
    pub autoreset: Vec<bool>,
    /// Same-step autoreset only: the last observation of each episode that ended in this
    /// step (`obs` then holds the first observation of the next episode).
    pub final_obs: Vec<Option<Vec<f64>>>,
    /// Same-step autoreset only: the `reset` info of each environment that was reset in this
    /// step (`infos` holds the ending step's info).
    pub reset_infos: Vec<Option<Info>>,
}

/// When a [`VectorEnv`] resets an environment whose episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AutoresetMode {
    /// Gymnasium's default: the *next* step resets it (its action is ignored; reward 0, not
    /// terminated, [`VectorStep::autoreset`]).
    #[default]
    NextStep,
    /// Reset within the ending step, as Stable-Baselines3's vector envs do: every step is a
    /// transition; the final observation is in [`VectorStep::final_obs`] and the info is the
    /// ending step's.
    SameStep,
}

/// N environments of one kind, stepped in parallel with rayon.
///
/// Autoreset is Gymnasium's *next-step* mode by default: the step after an episode ended
/// resets that environment (its action is ignored; reward 0, not terminated, and
/// [`VectorStep::autoreset`]); [`AutoresetMode::SameStep`] resets within the ending step.
/// Environment `i` is seeded with `seed + i`, so results are identical for any number of
/// threads. The environments step on rayon's global pool unless
/// [`VectorEnv::with_threads`] gives them a pool of their own, and by default a step runs
/// on the worker threads or on the calling thread, whichever is faster as the machine is
/// loaded ([`Schedule::Adaptive`]; [`VectorEnv::with_schedule`]).
pub struct VectorEnv {
    envs: Vec<Box<dyn Env>>,
    /// The vector env's own worker threads, where it has them.
    pool: Option<std::sync::Arc<rayon::ThreadPool>>,
    schedule: Schedule,
    adaptive: Adaptive,
    needs_reset: Vec<bool>,
    /// The current observations (`None` before the first reset).
    obs: Option<Vec<f64>>,
    mode: AutoresetMode,
    obs_dim: usize,
    act_dim: usize,
}

impl std::fmt::Debug for VectorEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VectorEnv")
            .field("num_envs", &self.envs.len())
            .finish()
    }
}

impl VectorEnv {
    /// Build `n` environments with `make_env(i)`.
    pub fn new(
        n: usize,
        mut make_env: impl FnMut(usize) -> Result<Box<dyn Env>, EnvError>,
    ) -> Result<VectorEnv, EnvError> {
        let envs = (0..n).map(&mut make_env).collect::<Result<Vec<_>, _>>()?;
        let obs_dim = envs.first().map_or(0, |e| e.observation_space().dim());
        let act_dim = envs.first().map_or(0, |e| e.action_space().dim());
        Ok(VectorEnv {
            needs_reset: vec![false; envs.len()],
            obs: None,
            mode: AutoresetMode::NextStep,
            envs,
            pool: None,
            schedule: Schedule::default(),
            adaptive: Adaptive::default(),
            obs_dim,
            act_dim,
        })
    }

    /// Choose the autoreset mode (default [`AutoresetMode::NextStep`]).
    pub fn with_autoreset(mut self, mode: AutoresetMode) -> Self {
        self.mode = mode;
        self
    }

    /// Step on a pool of `threads` worker threads of its own instead of rayon's global pool
    /// (whose size is the machine's cores, or `RAYON_NUM_THREADS`): fewer threads than
    /// cores leaves cores to a learner beside it (PyTorch's threads, another process); 1
    /// steps every environment on one thread. The results do not depend on it.
    pub fn with_threads(mut self, threads: usize) -> Result<Self, EnvError> {
        if threads == 0 {
            return Err(EnvError::NoThreads);
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("praxis-vector-{i}"))
            .build()
            .map_err(|e| EnvError::Threads(e.to_string()))?;
        self.pool = Some(std::sync::Arc::new(pool));
        Ok(self)
    }

    /// Choose how a step spreads over threads (default [`Schedule::Adaptive`]); the results
    /// do not depend on it. It applies to [`VectorEnv::step`] and [`VectorEnv::step_into`];
    /// [`VectorEnv::rollout`] always runs its blocks on the worker threads (they meet once
    /// per rollout, not once per step).
    pub fn with_schedule(mut self, schedule: Schedule) -> Self {
        self.schedule = schedule;
        self
    }

    /// How a step spreads over threads.
    pub fn schedule(&self) -> Schedule {
        self.schedule
    }

    /// The worker threads it steps on (its own pool's, or the global pool's).
    pub fn threads(&self) -> usize {
        self.pool
            .as_ref()
            .map_or_else(rayon::current_num_threads, |p| p.current_num_threads())
    }

    /// Run `f` on the vector env's own pool where it has one (its parallel loops then use
    /// that pool), on the global pool otherwise.
    fn on_pool<R: Send>(&mut self, f: impl FnOnce(&mut Self) -> R + Send) -> R {
        match self.pool.clone() {
            Some(pool) => pool.install(|| f(self)),
            None => f(self),
        }
    }

    /// The autoreset mode.
    pub fn autoreset(&self) -> AutoresetMode {
        self.mode
    }

    /// Number of environments.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// Observation length of one environment.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Action length of one environment.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// The current observations, `num_envs × obs_dim` (`None` before the first reset).
    pub fn observations(&self) -> Option<&[f64]> {
        self.obs.as_deref()
    }

    /// The environments.
    pub fn envs(&self) -> &[Box<dyn Env>] {
        &self.envs
    }

    /// The environments, to step them directly (a learner that runs each environment's own
    /// loop on a worker thread; it then owns their autoreset).
    pub fn envs_mut(&mut self) -> &mut [Box<dyn Env>] {
        &mut self.envs
    }

    /// Reset all; environment `i` gets seed `seed + i` (or continues its stream).
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(Vec<f64>, Vec<Info>), EnvError> {
        let seeds: Vec<Option<u64>> = (0..self.envs.len())
            .map(|i| seed.map(|s| s.wrapping_add(i as u64)))
            .collect();
        self.reset_each(&seeds)
    }

    /// Reset all; environment `i` gets `seeds[i]` (`None`: it continues its stream).
    pub fn reset_each(&mut self, seeds: &[Option<u64>]) -> Result<(Vec<f64>, Vec<Info>), EnvError> {
        self.on_pool(|v| v.reset_each_here(seeds))
    }

    fn reset_each_here(
        &mut self,
        seeds: &[Option<u64>],
    ) -> Result<(Vec<f64>, Vec<Info>), EnvError> {
        if seeds.len() != self.envs.len() {
            return Err(EnvError::SeedCount {
                expected: self.envs.len(),
                got: seeds.len(),
            });
        }
        let results: Vec<_> = self
            .envs
            .par_iter_mut()
            .zip(seeds)
            .map(|(e, &seed)| e.reset(seed, &ResetOptions::default()))
            .collect::<Result<_, _>>()?;
        self.needs_reset.iter_mut().for_each(|r| *r = false);
        let mut obs = Vec::with_capacity(self.envs.len() * self.obs_dim);
        let mut infos = Vec::with_capacity(self.envs.len());
        for (o, i) in results {
            obs.extend(o);
            infos.push(i);
        }
        self.obs = Some(obs.clone());
        Ok((obs, infos))
    }

    /// Step all with `actions` (`num_envs × act_dim` row-major).
    pub fn step(&mut self, actions: &[f64]) -> Result<VectorStep, EnvError> {
        let mut out = VectorStep::default();
        self.step_into(actions, &mut out)?;
        Ok(out)
    }

    /// [`VectorEnv::step`] into `out`, whose buffers are cleared and reused.
    pub fn step_into(&mut self, actions: &[f64], out: &mut VectorStep) -> Result<(), EnvError> {
        match self.schedule {
            Schedule::Parallel => self.step_on(true, actions, out),
            Schedule::Serial => self.step_on(false, actions, out),
            Schedule::Adaptive => {
                let parallel = self.adaptive.parallel_next();
                let start = std::time::Instant::now();
                let done = self.step_on(parallel, actions, out);
                self.adaptive
                    .record(parallel, start.elapsed().as_secs_f64());
                done
            }
        }
    }

    /// The step on the worker threads (`parallel`: within the vector env's own pool where
    /// it has one) or on the calling thread.
    fn step_on(
        &mut self,
        parallel: bool,
        actions: &[f64],
        out: &mut VectorStep,
    ) -> Result<(), EnvError> {
        if parallel {
            self.on_pool(|v| v.step_into_here(actions, out, true))
        } else {
            self.step_into_here(actions, out, false)
        }
    }

    /// The step on the worker threads (`parallel`) or on the calling thread.
    fn step_into_here(
        &mut self,
        actions: &[f64],
        out: &mut VectorStep,
        parallel: bool,
    ) -> Result<(), EnvError> {
        if actions.len() != self.envs.len() * self.act_dim {
            return Err(EnvError::ActionShape {
                expected: self.envs.len() * self.act_dim,
                got: actions.len(),
            });
        }
        let act_dim = self.act_dim.max(1);
        let same_step = self.mode == AutoresetMode::SameStep;
        type Result1 = (Step, Option<(Vec<f64>, Info)>);
        // One contiguous block of environments per worker thread: the workers meet once
        // per call (each env's result depends only on its own state, so the blocking does
        // not change any number).
        let block = self
            .envs
            .len()
            .div_ceil(rayon::current_num_threads().max(1))
            .max(1);
        let step_one =
            |e: &mut Box<dyn Env>, reset: bool, a: &[f64]| -> Result<Result1, EnvError> {
                if reset {
                    let (obs, info) = e.reset(None, &ResetOptions::default())?;
                    Ok((
                        Step {
                            obs,
                            reward: 0.0,
                            terminated: false,
                            truncated: false,
                            info,
                        },
                        None,
                    ))
                } else {
                    let mut s = e.step(a)?;
                    if same_step && (s.terminated || s.truncated) {
                        let (obs, reset_info) = e.reset(None, &ResetOptions::default())?;
                        let last = std::mem::replace(&mut s.obs, obs);
                        return Ok((s, Some((last, reset_info))));
                    }
                    Ok((s, None))
                }
            };
        let results: Vec<Result1> = if parallel {
            self.envs
                .par_chunks_mut(block)
                .zip(self.needs_reset.par_chunks(block))
                .zip(actions.par_chunks(act_dim * block))
                .flat_map_iter(|((envs, resets), acts)| {
                    envs.iter_mut()
                        .zip(resets)
                        .zip(acts.chunks(act_dim))
                        .map(|((e, &reset), a)| step_one(e, reset, a))
                })
                .collect::<Result<_, EnvError>>()?
        } else {
            self.envs
                .iter_mut()
                .zip(&self.needs_reset)
                .zip(actions.chunks(act_dim))
                .map(|((e, &reset), a)| step_one(e, reset, a))
                .collect::<Result<_, EnvError>>()?
        };
        out.obs.clear();
        out.rewards.clear();
        out.terminated.clear();
        out.truncated.clear();
        out.infos.clear();
        out.autoreset.clear();
        out.final_obs.clear();
        out.reset_infos.clear();
        for (i, (s, last)) in results.into_iter().enumerate() {
            out.autoreset.push(self.needs_reset[i]);
            self.needs_reset[i] = !same_step && (s.terminated || s.truncated);
            let (last_obs, reset_info) = last.unzip();
            out.final_obs.push(last_obs);
            out.reset_infos.push(reset_info);
            out.obs.extend(s.obs);
            out.rewards.push(s.reward);
            out.terminated.push(s.terminated);
            out.truncated.push(s.truncated);
            out.infos.push(s.info);
        }
        self.obs = Some(out.obs.clone());
        Ok(())
    }

    /// Run `n_steps` steps of every environment under `policy`, from the current
    /// observations (after a [`VectorEnv::reset`]), with same-step autoreset whatever the
    /// configured mode. Each block of environments runs its own loop on one worker thread
    /// (the workers meet once per rollout, not once per step); with a policy that keeps
    /// rows independent (see [`RolloutPolicy`]) the result does not depend on the thread
    /// count. Actions are stored as the policy returned them and stepped clipped to the
    /// action space.
    pub fn rollout<P: RolloutPolicy>(
        &mut self,
        n_steps: usize,
        policy: &P,
    ) -> Result<Rollout, EnvError> {
        self.on_pool(|v| v.rollout_here(n_steps, policy))
    }

    fn rollout_here<P: RolloutPolicy>(
        &mut self,
        n_steps: usize,
        policy: &P,
    ) -> Result<Rollout, EnvError> {
        let n = self.envs.len();
        let (od, ad, xd) = (self.obs_dim, self.act_dim, policy.extras());
        let mut obs = self.obs.take().ok_or(EnvError::NeedsReset {
            when: "before reset() (a rollout starts from the current observations)",
        })?;
        // Environments a next-step autoreset left pending start a new episode first.
        for (i, e) in self.envs.iter_mut().enumerate() {
            if std::mem::take(&mut self.needs_reset[i]) {
                let (o, _) = e.reset(None, &ResetOptions::default())?;
                obs[i * od..(i + 1) * od].copy_from_slice(&o);
            }
        }
        // Blocks of at most eight: the policy's small-batch path then computes each row
        // on its own.
        let block = n.div_ceil(rayon::current_num_threads().max(1)).clamp(1, 8);
        let blocks: Vec<Rollout> = self
            .envs
            .par_chunks_mut(block)
            .zip(obs.par_chunks(od.max(1) * block))
            .enumerate()
            .map(|(b, (envs, first_obs))| {
                let first = b * block;
                run_block(envs, first, first_obs, n_steps, policy, (od, ad, xd))
            })
            .collect::<Result<_, EnvError>>()?;
        // Merge the blocks' step-major buffers into (t, env) order.
        let mut out = Rollout::with_shape(n, n_steps, od, ad, xd);
        for (b, part) in blocks.into_iter().enumerate() {
            let k = part.num_envs;
            for t in 0..n_steps {
                for j in 0..k {
                    let (i, l) = (t * n + b * block + j, t * k + j);
                    out.obs[i * od..(i + 1) * od].copy_from_slice(&part.obs[l * od..(l + 1) * od]);
                    out.actions[i * ad..(i + 1) * ad]
                        .copy_from_slice(&part.actions[l * ad..(l + 1) * ad]);
                    out.extras[i * xd..(i + 1) * xd]
                        .copy_from_slice(&part.extras[l * xd..(l + 1) * xd]);
                    out.rewards[i] = part.rewards[l];
                    out.terminated[i] = part.terminated[l];
                    out.truncated[i] = part.truncated[l];
                    out.final_obs[i] = part.final_obs[l].clone();
                }
            }
            let first = b * block;
            out.last_obs[first * od..(first + k) * od].copy_from_slice(&part.last_obs);
            out.episodes.extend(part.episodes.into_iter().map(|mut e| {
                e.env += first;
                e
            }));
        }
        out.episodes.sort_by_key(|e| (e.step, e.env));
        self.obs = Some(out.last_obs.clone());
        Ok(out)
    }
}

/// One block's rollout, step-major within the block (`t · k + j`); `first` is the global
/// index of its first environment.
fn run_block<P: RolloutPolicy>(
    envs: &mut [Box<dyn Env>],
    first: usize,
    first_obs: &[f64],
    n_steps: usize,
    policy: &P,
    (od, ad, xd): (usize, usize, usize),
) -> Result<Rollout, EnvError> {
    let k = envs.len();
    let mut worker = policy.worker(first..first + k);
    let mut part = Rollout::with_shape(k, n_steps, od, ad, xd);
    let mut obs = first_obs.to_vec();
    let mut actions = vec![0.0; k * ad];
    let mut extras = vec![0.0; k * xd];
    for t in 0..n_steps {
        let l = t * k;
        part.obs[l * od..(l + k) * od].copy_from_slice(&obs);
        policy.act(&mut worker, &obs, &mut actions, &mut extras);
        part.actions[l * ad..(l + k) * ad].copy_from_slice(&actions);
        part.extras[l * xd..(l + k) * xd].copy_from_slice(&extras);
        for (j, env) in envs.iter_mut().enumerate() {
            let a = env.action_space().clip(&actions[j * ad..(j + 1) * ad]);
            let step = env.step(&a)?;
            part.rewards[l + j] = step.reward;
            part.terminated[l + j] = step.terminated;
            part.truncated[l + j] = step.truncated;
            let row = &mut obs[j * od..(j + 1) * od];
            if step.terminated || step.truncated {
                part.final_obs[l + j] = Some(step.obs);
                part.episodes.push(EpisodeEnd {
                    step: t,
                    env: j,
                    info: step.info,
                });
                let (next, _) = env.reset(None, &ResetOptions::default())?;
                row.copy_from_slice(&next);
            } else {
                row.copy_from_slice(&step.obs);
            }
        }
    }
    part.last_obs = obs;
    Ok(part)
}
