//! System 2 guiding the off-policy agent (seed 000 §I–II: "a prioritized replay can be an
//! example of System 2 … RL studies might be adopted to build System 2 agents that guide
//! System 1 agents"). The agent being trained is System 1. A training episode that ends
//! unsolved at its time limit is handed to System 2: the paper's inertia-weight PSO
//! ([`system2_episode`], the same search the pitching experiment runs) over perturbations
//! of the episode's own actions, each particle one rerun of the episode in the resettable,
//! deterministic simulator (started again with [`praxis_env::GoalEnv::start_options`]).
//! The first rerun that succeeds joins a demonstration buffer from which every minibatch
//! takes a fixed share (`system2_batch_fraction`): System 2's solutions are replayed with
//! priority over the agent's own transitions.
//!
//! A particle `x ∈ [0, 1]^(knots·act_dim)` is a perturbation `amplitude·(2x − 1)` at
//! `knots` times spread evenly over the episode and linearly interpolated between, added
//! to the normalised actions System 1 took and clipped to [−1, 1]. Its fitness is the
//! rerun's closest approach of the achieved goal to the desired one, minus
//! `system2_reach_weight` times the end effector's closest approach to the first object
//! (named task knowledge: the observation starts with the end effector, and a position
//! goal's first three entries are the first object's place) — the second term steers a
//! search whose object has not moved yet. Every rerun step counts in the run's env steps.

use praxis_env::{Env, ResetOptions};

use super::OffPolicyError;
use crate::cognition::{Attempt, Attempts, System2Config, Who, system2_episode};
use crate::replay::{GoalLayout, ReplayBuffer};

/// One rerun of an episode: its transitions, in the order the replay buffer takes them.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Rollout {
    obs: Vec<f64>,
    actions: Vec<f64>,
    rewards: Vec<f64>,
    next_obs: Vec<f64>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
}

impl Rollout {
    /// Its steps.
    pub fn len(&self) -> usize {
        self.rewards.len()
    }

    /// Append it to `buffer` (one env), step by step.
    pub fn store(&self, buffer: &mut ReplayBuffer) -> Result<(), OffPolicyError> {
        let (d, a) = (
            self.obs.len() / self.len().max(1),
            self.actions.len() / self.len().max(1),
        );
        for t in 0..self.len() {
            buffer.add(
                &self.obs[t * d..(t + 1) * d],
                &self.actions[t * a..(t + 1) * a],
                &self.rewards[t..t + 1],
                &self.next_obs[t * d..(t + 1) * d],
                &self.terminated[t..t + 1],
                &self.truncated[t..t + 1],
            )?;
        }
        Ok(())
    }
}

/// What one search did.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Search {
    /// Env steps of its reruns.
    pub steps: u64,
    /// The solved rerun, if one succeeded.
    pub solved: Option<Rollout>,
}

/// System 2's simulator and settings.
pub(super) struct Guide {
    env: Box<dyn Env>,
    layout: GoalLayout,
    low: Vec<f64>,
    high: Vec<f64>,
    search: System2Config,
    knots: usize,
    amplitude: f64,
    spread: f64,
    reach_weight: f64,
}

impl Guide {
    /// System 2 for `config`'s env (its own instance of it).
    pub fn new(config: &super::OffPolicyConfig) -> Result<Guide, OffPolicyError> {
        let env = praxis_env::make(&config.env, &config.env_config)?;
        let not_goal = || OffPolicyError::Config {
            key: "system2",
            why: format!(
                "{} is not goal-conditioned (System 2 needs its goals to score and restart episodes)",
                config.env
            ),
        };
        let layout = GoalLayout::of(env.goal().ok_or_else(not_goal)?)?;
        let space = env.action_space();
        Ok(Guide {
            low: space.low().to_vec(),
            high: space.high().to_vec(),
            env,
            layout,
            search: System2Config {
                swarm: praxis_optim::PsoConfig {
                    particles: config.system2_particles,
                    ..praxis_optim::PsoConfig::default()
                },
                iterations: config.system2_iterations,
                stall: config.system2_stall,
            },
            knots: config.system2_knots,
            amplitude: config.system2_amplitude,
            spread: config.system2_spread,
            reach_weight: config.system2_reach_weight,
        })
    }

    /// The options that restart the episode whose first observation was `first`, or an
    /// error naming the env when it cannot restart its episodes.
    pub fn restart(&self, first: &[f64]) -> Result<ResetOptions, OffPolicyError> {
        self.env
            .goal()
            .and_then(|g| g.start_options(first))
            .ok_or_else(|| OffPolicyError::Config {
                key: "system2",
                why: format!(
                    "{} cannot start an episode again from its first observation",
                    self.env.id()
                ),
            })
    }

    /// Search for a solved rerun of the episode that started with `first` and took the
    /// normalised `actions` (steps × act_dim); `seed` seeds the swarm and the resets.
    pub fn search(
        &mut self,
        first: &[f64],
        actions: &[f64],
        seed: u64,
    ) -> Result<Search, OffPolicyError> {
        let options = self.restart(first)?;
        let ad = self.low.len();
        let n = self.knots * ad;
        let mut task = EpisodeSearch {
            guide: self,
            options,
            seed,
            first,
            base: actions,
            steps: 0,
            solved: None,
        };
        let (search, spread) = (task.guide.search.clone(), task.guide.spread);
        system2_episode(
            &mut task,
            &search,
            (),
            &vec![0.5; n],
            &vec![spread; n],
            seed,
        )?;
        Ok(Search {
            steps: task.steps,
            solved: task.solved,
        })
    }
}

/// One episode as System 2's task: a particle is a perturbation of its actions.
struct EpisodeSearch<'a> {
    guide: &'a mut Guide,
    options: ResetOptions,
    seed: u64,
    first: &'a [f64],
    base: &'a [f64],
    steps: u64,
    solved: Option<Rollout>,
}

impl Attempts for EpisodeSearch<'_> {
    type Target = ();
    type Outcome = Rollout;
    type Error = OffPolicyError;

    fn attempt(&mut self, _: (), x: &[f64], _: Who) -> Result<(Attempt, Rollout), OffPolicyError> {
        let g = &mut *self.guide;
        let ad = g.low.len();
        let horizon = self.base.len() / ad.max(1);
        let (mut obs, _) = g.env.reset(Some(self.seed), &self.options)?;
        if obs.len() != self.first.len() {
            return Err(OffPolicyError::Config {
                key: "system2",
                why: format!("{} restarted with another observation shape", g.env.id()),
            });
        }
        let (achieved, desired) = (g.layout.achieved.clone(), g.layout.desired.clone());
        // The hand term needs position goals (a quaternion goal has none).
        let hand = if achieved.len() % 3 == 0 { 3 } else { 0 };
        let distance = |o: &[f64], a: std::ops::Range<usize>, b: std::ops::Range<usize>| {
            o[a].iter()
                .zip(&o[b])
                .map(|(p, q)| (p - q).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let mut r = Rollout::default();
        let (mut goal_gap, mut hand_gap) = (f64::INFINITY, f64::INFINITY);
        let mut success = false;
        let mut action = vec![0.0; ad];
        let mut env_action = vec![0.0; ad];
        for t in 0..horizon {
            // The perturbation at this step: between the two knots around it.
            let u = if horizon > 1 && g.knots > 1 {
                t as f64 / (horizon - 1) as f64 * (g.knots - 1) as f64
            } else {
                0.0
            };
            let (k, f) = ((u.floor() as usize).min(g.knots - 1), u - u.floor());
            let k1 = (k + 1).min(g.knots - 1);
            for j in 0..ad {
                let xk = x[k * ad + j] * (1.0 - f) + x[k1 * ad + j] * f;
                action[j] =
                    (self.base[t * ad + j] + g.amplitude * (2.0 * xk - 1.0)).clamp(-1.0, 1.0);
            }
            to_space(&action, &g.low, &g.high, &mut env_action);
            let s = g.env.step(&env_action)?;
            self.steps += 1;
            goal_gap = goal_gap.min(distance(&s.obs, achieved.clone(), desired.clone()));
            if hand > 0 {
                hand_gap = hand_gap.min(distance(
                    &s.obs,
                    0..hand,
                    achieved.start..achieved.start + hand,
                ));
            }
            success |= s.info.get_flag("is_success").unwrap_or(false);
            r.obs.extend_from_slice(&obs);
            r.actions.extend_from_slice(&action);
            r.rewards.push(s.reward);
            r.next_obs.extend_from_slice(&s.obs);
            r.terminated.push(s.terminated);
            r.truncated
                .push(s.truncated || (t + 1 == horizon && !s.terminated));
            obs = s.obs;
            if s.terminated || s.truncated {
                break;
            }
        }
        let hand_term = if hand > 0 {
            g.reach_weight * hand_gap
        } else {
            0.0
        };
        let fitness = -goal_gap - hand_term;
        Ok((
            Attempt {
                fitness,
                accepted: success,
            },
            r,
        ))
    }

    fn remember(&mut self, _: &[f64], outcome: &Rollout) {
        self.solved = Some(outcome.clone());
    }
}

/// Map normalised actions in [−1, 1] onto the box `[low, high]` (the actor's tanh range
/// onto the env's action space).
pub(super) fn to_space(a: &[f64], low: &[f64], high: &[f64], out: &mut [f64]) {
    for (o, ((&a, lo), hi)) in out.iter_mut().zip(a.iter().zip(low).zip(high)) {
        *o = lo + (a + 1.0) * 0.5 * (hi - lo);
    }
}
