//! [`ReplayBuffer`]: the off-policy learners' memory of transitions, laid out as
//! Stable-Baselines3's (one row per step of the vector env, one column per env, a ring of
//! `capacity / n_envs` rows), in `f32` (what the networks read), with each transition's
//! episode known once the episode has ended (what HER relabels from).

use rand::Rng;
use safetensors::tensor::{Dtype, SafeTensors, TensorView};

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

impl Batch {
    /// Append `other`'s rows (a minibatch drawn from two buffers).
    pub fn append(&mut self, other: Batch) {
        self.obs.extend(other.obs);
        self.actions.extend(other.actions);
        self.rewards.extend(other.rewards);
        self.next_obs.extend(other.next_obs);
        self.terminated.extend(other.terminated);
    }
}

/// Transitions of `n_envs` envs, the oldest overwritten once `capacity` is reached.
#[derive(Debug, Clone, PartialEq)]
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

    /// `batch` slots drawn uniformly (with replacement) among the transitions of complete
    /// episodes: a uniform slot is redrawn while its episode is still running (the running
    /// episodes are at most `n_envs` of many, so this ends fast), and only after 64 misses
    /// in a row is the whole buffer scanned. The draws are those of the uniform
    /// distribution over complete-episode slots either way.
    pub(crate) fn sample_complete(
        &self,
        batch: usize,
        rng: &mut impl Rng,
    ) -> Result<Vec<usize>, ReplayError> {
        let slots = self.len();
        if slots == 0 {
            return Err(ReplayError::Empty);
        }
        let mut picks = Vec::with_capacity(batch);
        let mut valid: Option<Vec<usize>> = None;
        'draws: for _ in 0..batch {
            if valid.is_none() {
                for _ in 0..64 {
                    let s = rng.random_range(0..slots);
                    if self.ep_length[s] > 0 {
                        picks.push(s);
                        continue 'draws;
                    }
                }
                valid = Some((0..slots).filter(|&s| self.ep_length[s] > 0).collect());
            }
            let v = valid.as_deref().unwrap_or_default();
            if v.is_empty() {
                return Err(ReplayError::Empty);
            }
            picks.push(v[rng.random_range(0..v.len())]);
        }
        Ok(picks)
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

    /// The buffer as safetensors bytes (what a checkpoint keeps): the filled rows of
    /// `obs`, `next_obs`, `actions` (F32), `rewards` (F32), `terminated` (U8),
    /// `ep_start`/`ep_length` (U64) and `current_start` (U64, per env), the layout and
    /// position in the header metadata. Readable by `safetensors.numpy.load_file`.
    pub fn to_safetensors(&self) -> Result<Vec<u8>, ReplayError> {
        let filled = if self.full { self.rows } else { self.pos } * self.n_envs;
        let (d, a) = (self.obs_dim, self.act_dim);
        let f32s = |x: &[f32]| x.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>();
        let u64s = |x: &[usize]| {
            x.iter()
                .flat_map(|&v| (v as u64).to_le_bytes())
                .collect::<Vec<u8>>()
        };
        let tensors: Vec<(&str, Dtype, Vec<usize>, Vec<u8>)> = vec![
            (
                "obs",
                Dtype::F32,
                vec![filled, d],
                f32s(&self.obs[..filled * d]),
            ),
            (
                "next_obs",
                Dtype::F32,
                vec![filled, d],
                f32s(&self.next_obs[..filled * d]),
            ),
            (
                "actions",
                Dtype::F32,
                vec![filled, a],
                f32s(&self.actions[..filled * a]),
            ),
            (
                "rewards",
                Dtype::F32,
                vec![filled],
                f32s(&self.rewards[..filled]),
            ),
            (
                "terminated",
                Dtype::U8,
                vec![filled],
                self.terminated[..filled]
                    .iter()
                    .map(|&t| u8::from(t))
                    .collect(),
            ),
            (
                "ep_start",
                Dtype::U64,
                vec![filled],
                u64s(&self.ep_start[..filled]),
            ),
            (
                "ep_length",
                Dtype::U64,
                vec![filled],
                u64s(&self.ep_length[..filled]),
            ),
            (
                "current_start",
                Dtype::U64,
                vec![self.n_envs],
                u64s(&self.current_start),
            ),
        ];
        let bad = |e: safetensors::SafeTensorError| ReplayError::BadFile(e.to_string());
        let views = tensors
            .iter()
            .map(|(n, t, s, b)| TensorView::new(*t, s.clone(), b).map(|v| (n.to_string(), v)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(bad)?;
        let meta: std::collections::HashMap<String, String> = [
            ("format", "praxis-replay-v1".to_owned()),
            ("rows", self.rows.to_string()),
            ("n_envs", self.n_envs.to_string()),
            ("obs_dim", d.to_string()),
            ("act_dim", a.to_string()),
            ("pos", self.pos.to_string()),
            ("full", self.full.to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_owned(), v))
        .collect();
        safetensors::serialize(views, Some(meta)).map_err(bad)
    }

    /// A buffer [`ReplayBuffer::to_safetensors`] wrote, of the given layout (capacity,
    /// envs, observation and action lengths): a file of another layout is refused.
    pub fn from_safetensors(
        bytes: &[u8],
        capacity: usize,
        n_envs: usize,
        obs_dim: usize,
        act_dim: usize,
    ) -> Result<ReplayBuffer, ReplayError> {
        let mut buf = ReplayBuffer::new(capacity, n_envs, obs_dim, act_dim)?;
        let bad = |why: String| ReplayError::BadFile(why);
        let (_, header) = SafeTensors::read_metadata(bytes).map_err(|e| bad(e.to_string()))?;
        let meta = header.metadata().clone().unwrap_or_default();
        let get = |k: &str| -> Result<String, ReplayError> {
            meta.get(k)
                .cloned()
                .ok_or_else(|| bad(format!("header metadata lacks '{k}'")))
        };
        let num = |k: &str| -> Result<usize, ReplayError> {
            get(k)?
                .parse::<usize>()
                .map_err(|_| bad(format!("header '{k}' is not a count")))
        };
        for (k, want) in [
            ("rows", buf.rows),
            ("n_envs", n_envs),
            ("obs_dim", obs_dim),
            ("act_dim", act_dim),
        ] {
            let got = num(k)?;
            if got != want {
                return Err(bad(format!(
                    "saved with {k} {got}, this run's buffer has {want}"
                )));
            }
        }
        buf.pos = num("pos")?;
        buf.full = get("full")? == "true";
        if buf.pos >= buf.rows {
            return Err(bad(format!("position {} past {} rows", buf.pos, buf.rows)));
        }
        let filled = if buf.full { buf.rows } else { buf.pos } * n_envs;
        let tensors = SafeTensors::deserialize(bytes).map_err(|e| bad(e.to_string()))?;
        let raw = |name: &str, dtype: Dtype, len: usize| -> Result<Vec<u8>, ReplayError> {
            let t = tensors
                .tensor(name)
                .map_err(|e| bad(format!("{name}: {e}")))?;
            let width = match dtype {
                Dtype::U8 => 1,
                Dtype::F32 => 4,
                _ => 8,
            };
            if t.dtype() != dtype || t.data().len() != len * width {
                return Err(bad(format!(
                    "{name}: expected {len} values of {dtype:?}, found {:?} {:?}",
                    t.dtype(),
                    t.shape()
                )));
            }
            Ok(t.data().to_vec())
        };
        let f32s = |name: &str, len: usize| -> Result<Vec<f32>, ReplayError> {
            Ok(raw(name, Dtype::F32, len)?
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect())
        };
        let u64s = |name: &str, len: usize| -> Result<Vec<usize>, ReplayError> {
            Ok(raw(name, Dtype::U64, len)?
                .chunks_exact(8)
                .map(|c| {
                    u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]) as usize
                })
                .collect())
        };
        buf.obs[..filled * obs_dim].copy_from_slice(&f32s("obs", filled * obs_dim)?);
        buf.next_obs[..filled * obs_dim].copy_from_slice(&f32s("next_obs", filled * obs_dim)?);
        buf.actions[..filled * act_dim].copy_from_slice(&f32s("actions", filled * act_dim)?);
        buf.rewards[..filled].copy_from_slice(&f32s("rewards", filled)?);
        for (t, &v) in
            buf.terminated[..filled]
                .iter_mut()
                .zip(&raw("terminated", Dtype::U8, filled)?)
        {
            *t = v != 0;
        }
        buf.ep_start[..filled].copy_from_slice(&u64s("ep_start", filled)?);
        buf.ep_length[..filled].copy_from_slice(&u64s("ep_length", filled)?);
        buf.current_start = u64s("current_start", n_envs)?;
        let rows = buf.rows;
        if buf
            .ep_start
            .iter()
            .chain(&buf.current_start)
            .any(|&s| s >= rows)
            || buf.ep_length.iter().any(|&l| l > rows)
        {
            return Err(bad("episode bookkeeping points past the buffer".into()));
        }
        Ok(buf)
    }
}
