//! The actor-critic: a Gaussian policy (actor MLP for the mean, state-independent log
//! standard deviations) and a separate critic MLP, both tanh.

use std::path::Path;

use praxis_nn::{Activation, Mlp, Workspace};

use super::{PpoConfig, PpoError};

/// Actor, log std and critic.
#[derive(Debug, Clone, PartialEq)]
pub struct ActorCritic {
    /// obs → action mean.
    pub actor: Mlp,
    /// obs → value.
    pub critic: Mlp,
    /// Log standard deviation per action dimension.
    pub log_std: Vec<f64>,
    /// Observation bounds the networks' inputs are scaled from to [−1, 1] (empty: raw
    /// observations; unbounded dimensions stay raw).
    pub obs_bounds: Vec<(f64, f64)>,
}

impl ActorCritic {
    /// A fresh actor-critic, initialised as Stable-Baselines3 and CleanRL do: orthogonal
    /// weights with gain √2 in the hidden layers, 0.01 in the policy head (the first
    /// actions have near-zero mean) and 1 in the value head; zero biases; seeded.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        hidden: &[usize],
        log_std_init: f64,
        seed: u64,
    ) -> ActorCritic {
        let sizes = |out: usize| {
            let mut s = vec![obs_dim];
            s.extend_from_slice(hidden);
            s.push(out);
            s
        };
        let gains = |head: f32| {
            let mut g = vec![std::f32::consts::SQRT_2; hidden.len()];
            g.push(head);
            g
        };
        let mut actor = Mlp::new(
            &sizes(act_dim),
            Activation::Tanh,
            Activation::Identity,
            seed,
        );
        actor.init_orthogonal(&gains(0.01), seed);
        let mut critic = Mlp::new(
            &sizes(1),
            Activation::Tanh,
            Activation::Identity,
            seed.wrapping_add(1),
        );
        critic.init_orthogonal(&gains(1.0), seed.wrapping_add(1));
        ActorCritic {
            actor,
            critic,
            log_std: vec![log_std_init; act_dim],
            obs_bounds: Vec::new(),
        }
    }

    /// Scale observations from `low..high` to [−1, 1] before the networks.
    pub fn with_obs_bounds(mut self, low: &[f64], high: &[f64]) -> Self {
        self.obs_bounds = low.iter().copied().zip(high.iter().copied()).collect();
        self
    }

    /// The networks' input for a batch of observations (row-major).
    pub fn encode(&self, obs: &[f64]) -> Vec<f32> {
        let d = self.obs_dim().max(1);
        obs.iter()
            .enumerate()
            .map(|(i, &o)| match self.obs_bounds.get(i % d) {
                Some(&(lo, hi)) if lo.is_finite() && hi.is_finite() && hi > lo => {
                    ((o - 0.5 * (lo + hi)) / (0.5 * (hi - lo))) as f32
                }
                _ => o as f32,
            })
            .collect()
    }

    /// Observation length.
    pub fn obs_dim(&self) -> usize {
        self.actor.input_dim()
    }

    /// Action length.
    pub fn act_dim(&self) -> usize {
        self.actor.output_dim()
    }

    /// Action means of a batch of observations (row-major).
    pub fn means(&self, obs: &[f32], ws: &mut Workspace) -> Vec<f64> {
        let n = obs.len() / self.obs_dim().max(1);
        self.actor
            .forward(obs, n, ws)
            .iter()
            .map(|&v| v as f64)
            .collect()
    }

    /// Values of a batch of observations.
    pub fn values(&self, obs: &[f32], ws: &mut Workspace) -> Vec<f64> {
        let n = obs.len() / self.obs_dim().max(1);
        self.critic
            .forward(obs, n, ws)
            .iter()
            .map(|&v| v as f64)
            .collect()
    }

    /// Save to `dir/actor`, `dir/critic` and `dir/log_std.txt`.
    pub fn save(&self, dir: &Path) -> Result<(), PpoError> {
        self.actor.save(&dir.join("actor"))?;
        self.critic.save(&dir.join("critic"))?;
        let text: Vec<String> = self.log_std.iter().map(|v| format!("{v:e}")).collect();
        praxis_report::write_atomic(
            &dir.join("log_std.txt"),
            (text.join("\n") + "\n").as_bytes(),
        )?;
        let bounds: Vec<String> = self
            .obs_bounds
            .iter()
            .map(|(l, h)| format!("{l:e} {h:e}"))
            .collect();
        praxis_report::write_atomic(
            &dir.join("obs_bounds.txt"),
            (bounds.join("\n") + "\n").as_bytes(),
        )?;
        Ok(())
    }

    /// Load a trained policy and its run's config from a run folder (its `policy/`) or from a
    /// policy folder inside a run (`policy/` or `checkpoint/`, whose parent holds
    /// `config.txt`). A run folder without `policy/` (still training, or stopped early) is
    /// an error that points at its checkpoint.
    pub fn load_run(path: &Path) -> Result<(PpoConfig, ActorCritic), PpoError> {
        if !path.exists() {
            return Err(PpoError::BadPolicy {
                path: path.to_owned(),
                why: "no such file or folder".into(),
            });
        }
        let (run, policy_dir) = if path.join("policy").is_dir() {
            (path.to_owned(), path.join("policy"))
        } else if path.join("config.txt").is_file() {
            return Err(PpoError::BadPolicy {
                path: path.to_owned(),
                why: format!(
                    "a run folder without policy/ (a run still training, or stopped before its \
                     end); evaluate its checkpoint, {}",
                    path.join("checkpoint").display()
                ),
            });
        } else {
            (
                path.parent().map(Path::to_path_buf).unwrap_or_default(),
                path.to_owned(),
            )
        };
        let config_path = run.join("config.txt");
        let meta_path = policy_dir.join(POLICY_META);
        let config = if config_path.is_file() {
            PpoConfig::read(&config_path)?
        } else if meta_path.is_file() {
            // A policy folder on its own: its env comes from policy.toml.
            let meta: PolicyMeta = praxis_report::config_codec::read_file(&meta_path)?;
            PpoConfig {
                env: meta.env,
                env_config: meta.env_config,
                ..PpoConfig::default()
            }
        } else {
            return Err(PpoError::BadPolicy {
                path: run,
                why: "not a PPO run folder (no config.txt) nor a policy folder (no policy.toml)"
                    .into(),
            });
        };
        Ok((config, ActorCritic::load(&policy_dir)?))
    }

    /// Load what [`ActorCritic::save`] wrote.
    pub fn load(dir: &Path) -> Result<ActorCritic, PpoError> {
        let actor = Mlp::load(&dir.join("actor"))?;
        let critic = Mlp::load(&dir.join("critic"))?;
        let path = dir.join("log_std.txt");
        let bad = |why: String| PpoError::BadPolicy {
            path: path.clone(),
            why,
        };
        let text = std::fs::read_to_string(&path).map_err(|e| bad(e.to_string()))?;
        let log_std = text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                l.trim()
                    .parse::<f64>()
                    .map_err(|e| bad(format!("'{l}': {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if log_std.len() != actor.output_dim()
            || critic.output_dim() != 1
            || critic.input_dim() != actor.input_dim()
        {
            return Err(bad(format!(
                "{} log stds for an actor {:?} and a critic {:?}",
                log_std.len(),
                actor.sizes(),
                critic.sizes()
            )));
        }
        if log_std.iter().any(|v| !v.is_finite()) {
            return Err(bad("a log std is not finite".into()));
        }
        let bounds_path = dir.join("obs_bounds.txt");
        let obs_bounds = match std::fs::read_to_string(&bounds_path) {
            Err(_) => Vec::new(),
            Ok(text) => text
                .lines()
                .filter(|l| !l.trim().is_empty())
                .map(|l| {
                    let v: Vec<f64> = l
                        .split_whitespace()
                        .filter_map(|x| x.parse().ok())
                        .collect();
                    match v[..] {
                        [lo, hi] => Ok((lo, hi)),
                        _ => Err(PpoError::BadPolicy {
                            path: bounds_path.clone(),
                            why: format!("expected 'low high', got '{l}'"),
                        }),
                    }
                })
                .collect::<Result<Vec<_>, _>>()?,
        };
        Ok(ActorCritic {
            actor,
            critic,
            log_std,
            obs_bounds,
        })
    }
}

/// The file of a policy folder that makes it stand alone.
pub const POLICY_META: &str = "policy.toml";

/// `policy.toml`: what a saved policy needs beside its weights to be run anywhere — its
/// env and the spaces. The recipe: `x = (obs − mid) / half` per observation element where
/// `obs_low` and `obs_high` are finite (`mid`, `half` their centre and half range; the
/// element as it is otherwise), the actor MLP (`actor/`: tanh hidden layers, linear output)
/// gives the mean action, clipped to `action_low..action_high`; σ = exp(`log_std.txt`).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PolicyMeta {
    /// The environment id.
    pub env: String,
    /// Its config pairs.
    #[serde(with = "praxis_report::config_codec::pairs")]
    pub env_config: Vec<(String, String)>,
    /// The bounds the observation is scaled by (equal infinite bounds: not scaled).
    pub obs_low: Vec<f64>,
    /// See `obs_low`.
    pub obs_high: Vec<f64>,
    /// The action space's low bounds (the mean action is clipped to them).
    pub action_low: Vec<f64>,
    /// The action space's high bounds.
    pub action_high: Vec<f64>,
}

impl ActorCritic {
    /// Write `policy.toml` into the policy folder `dir` for the env `env` (`env_config`),
    /// with the action space's bounds.
    pub fn save_meta(
        &self,
        dir: &Path,
        env: &str,
        env_config: &[(String, String)],
        action_low: &[f64],
        action_high: &[f64],
    ) -> Result<(), PpoError> {
        let (obs_low, obs_high) = if self.obs_bounds.is_empty() {
            (
                vec![f64::NEG_INFINITY; self.obs_dim()],
                vec![f64::INFINITY; self.obs_dim()],
            )
        } else {
            self.obs_bounds.iter().copied().unzip()
        };
        let meta = PolicyMeta {
            env: env.to_owned(),
            env_config: env_config.to_vec(),
            obs_low,
            obs_high,
            action_low: action_low.to_vec(),
            action_high: action_high.to_vec(),
        };
        let text = praxis_report::config_codec::to_text(&meta)?;
        praxis_report::write_atomic(&dir.join(POLICY_META), text.as_bytes())?;
        Ok(())
    }
}
