//! [`ReplayBuffer`]: the off-policy learners' memory of transitions, laid out as
//! Stable-Baselines3's (one row per step of the vector env, one column per env, a ring of
//! `capacity / n_envs` rows), in `f32` (what the networks read), with each transition's
//! episode known once the episode has ended (what HER relabels from).

use rand::Rng;

use super::ReplayError;

/// One sampled minibatch, row-major: `batch × dim` observations and actions, one reward
/// and one `terminated` flag per row (a timeout is not terminal: it bootstraps).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Batch {
    /// Observations.
    pub obs: Vec<f32>,
    /// Actions.
    pub actions: Vec<f32>,
    /// Rewards.
    pub rewards: Vec<f32>,
    /// The observations after the actions (a finished episode's last, not the reset's).
    pub next_obs: Vec<f32>,
    /// 1 where the episode ended in a terminal state (no bootstrap), else 0.
    pub terminated: Vec<f32>,
}

/// Transitions of `n_envs` envs, the oldest overwritten once `capacity` is reached.
#[derive(Debug, Clone)]
pub struct ReplayBuffer {
    rows: usize,
    n_envs: usize,
    obs_dim: usize,
    act_dim: usize,
    obs: Vec<f32>,
    next_obs: Vec<f32>,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    terminated: Vec<bool>,
    /// Per slot: the row its episode started at, and the episode's length once it has
    /// ended (0 while it runs).
    pub(crate) ep_start: Vec<usize>,
    pub(crate) ep_length: Vec<usize>,
    /// Per env: the row its current episode started at.
    current_start: Vec<usize>,
    pos: usize,
    full: bool,
}

impl ReplayBuffer {
    /// Room for `capacity` transitions of `n_envs` envs (`capacity / n_envs` steps each).
    pub fn new(
        capacity: usize,
        n_envs: usize,
        obs_dim: usize,
        act_dim: usize,
    ) -> Result<ReplayBuffer, ReplayError> {
        if n_envs == 0 || capacity < n_envs {
            return Err(ReplayError::Config {
                key: "buffer_size",
                why: format!("{capacity} cannot hold one step of {n_envs} envs"),
            });
        }
        let rows = capacity / n_envs;
        let slots = rows * n_envs;
        Ok(ReplayBuffer {
            rows,
            n_envs,
            obs_dim,
            act_dim,
            obs: vec![0.0; slots * obs_dim],
            next_obs: vec![0.0; slots * obs_dim],
            actions: vec![0.0; slots * act_dim],
            rewards: vec![0.0; slots],
            terminated: vec![false; slots],
            ep_start: vec![0; slots],
            ep_length: vec![0; slots],
            current_start: vec![0; n_envs],
            pos: 0,
            full: false,
        })
    }

    /// Transitions held.
    pub fn len(&self) -> usize {
        if self.full {
            self.rows * self.n_envs
        } else {
            self.pos * self.n_envs
        }
    }
    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Steps (rows) it holds at most.
    pub fn rows(&self) -> usize {
        self.rows
    }
    /// Envs per row.
    pub fn n_envs(&self) -> usize {
        self.n_envs
    }
    /// Observation length.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// One step of the vector env: per env its observation, action, reward, the next
    /// observation (a finished episode's last one) and whether the episode ended in a
    /// terminal state (`terminated`) or was cut (`truncated`), all row-major `n_envs × …`.
    pub fn add(
        &mut self,
        obs: &[f64],
        actions: &[f64],
        rewards: &[f64],
        next_obs: &[f64],
        terminated: &[bool],
        truncated: &[bool],
    ) -> Result<(), ReplayError> {
        let (n, d, a) = (self.n_envs, self.obs_dim, self.act_dim);
        for (what, got, want) in [
            ("obs", obs.len(), n * d),
            ("next_obs", next_obs.len(), n * d),
            ("actions", actions.len(), n * a),
            ("rewards", rewards.len(), n),
            ("terminated", terminated.len(), n),
            ("truncated", truncated.len(), n),
        ] {
            if got != want {
                return Err(ReplayError::Shape {
                    what,
                    expected: want,
                    got,
                });
            }
        }
        let row = self.pos;
        for e in 0..n {
            let slot = row * n + e;
            // Overwriting an old episode removes the whole of it (a part of an episode
            // would relabel from goals that are gone), as SB3's HerReplayBuffer does.
            let old = self.ep_length[slot];
            if old > 0 {
                let (start, rows) = (self.ep_start[slot], self.rows);
                let first = (row + rows - start) % rows;
                for k in first..old {
                    self.ep_length[((start + k) % rows) * n + e] = 0;
                }
            }
            for (dst, src) in [(&mut self.obs, obs), (&mut self.next_obs, next_obs)] {
                for k in 0..d {
                    dst[slot * d + k] = src[e * d + k] as f32;
                }
            }
            for k in 0..a {
                self.actions[slot * a + k] = actions[e * a + k] as f32;
            }
            self.rewards[slot] = rewards[e] as f32;
            self.terminated[slot] = terminated[e];
            self.ep_start[slot] = self.current_start[e];
            self.ep_length[slot] = 0;
            if terminated[e] || truncated[e] {
                // The episode is complete: every one of its transitions learns its length.
                let start = self.current_start[e];
                let length = (row + self.rows - start) % self.rows + 1;
                for k in 0..length {
                    let r = (start + k) % self.rows;
                    self.ep_length[r * n + e] = length;
                }
                self.current_start[e] = (row + 1) % self.rows;
            }
        }
        self.pos = (self.pos + 1) % self.rows;
        if self.pos == 0 {
            self.full = true;
        }
        Ok(())
    }

    /// A uniform sample of `batch` transitions (with replacement, as SB3's).
    pub fn sample(&self, batch: usize, rng: &mut impl Rng) -> Result<Batch, ReplayError> {
        if self.is_empty() {
            return Err(ReplayError::Empty);
        }
        let slots = self.len();
        let picks: Vec<usize> = (0..batch).map(|_| rng.random_range(0..slots)).collect();
        Ok(self.gather(&picks))
    }

    /// The transitions of these slots.
    pub(crate) fn gather(&self, slots: &[usize]) -> Batch {
        let (d, a) = (self.obs_dim, self.act_dim);
        let mut b = Batch::default();
        for &s in slots {
            b.obs.extend_from_slice(&self.obs[s * d..(s + 1) * d]);
            b.next_obs
                .extend_from_slice(&self.next_obs[s * d..(s + 1) * d]);
            b.actions
                .extend_from_slice(&self.actions[s * a..(s + 1) * a]);
            b.rewards.push(self.rewards[s]);
            b.terminated
                .push(if self.terminated[s] { 1.0 } else { 0.0 });
        }
        b
    }

    /// The next observation of slot `s`.
    pub(crate) fn next_obs_of(&self, s: usize) -> &[f32] {
        &self.next_obs[s * self.obs_dim..(s + 1) * self.obs_dim]
    }

    /// Slot of env `e` at row `r`.
    pub(crate) fn slot(&self, row: usize, e: usize) -> usize {
        row * self.n_envs + e
    }
}
