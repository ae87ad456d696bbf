//! A trained off-policy actor as a policy: its network, the observation normaliser it was
//! trained with and the env's action bounds, saved as `weights.safetensors` +
//! `config.json` (praxis-nn's format) and [`POLICY_FILE`], so that `rl eval`, the Python
//! package and the benchmark act with it without the run's config.

use std::path::{Path, PathBuf};

use praxis_nn::{Mlp, Workspace};
use serde::{Deserialize, Serialize};

use super::normalizer::standardize;
use super::{Algo, OffPolicyError};

/// The file beside the actor's weights that makes a folder an off-policy policy.
pub const POLICY_FILE: &str = "offpolicy.toml";

/// What [`POLICY_FILE`] holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
struct PolicyMeta {
    format: String,
    algo: String,
    env: String,
    #[serde(with = "praxis_report::config_codec::pairs")]
    env_config: Vec<(String, String)>,
    act_low: Vec<f64>,
    act_high: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    obs_mean: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    obs_var: Option<Vec<f64>>,
}

/// A deterministic off-policy policy (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct OffPolicyPolicy {
    /// The learner that trained it.
    pub algo: Algo,
    /// The actor network.
    pub actor: Mlp,
    /// The env it was trained on.
    pub env: String,
    /// Its config pairs.
    pub env_config: Vec<(String, String)>,
    /// The action space's bounds (actions in [−1, 1] are mapped onto them).
    pub act_low: Vec<f64>,
    /// Upper bounds.
    pub act_high: Vec<f64>,
    /// Observation mean and variance of the normaliser (`None`: raw observations).
    pub obs_stats: Option<(Vec<f64>, Vec<f64>)>,
}

impl OffPolicyPolicy {
    /// Observation length.
    pub fn obs_dim(&self) -> usize {
        self.actor.input_dim()
    }

    /// Action length.
    pub fn act_dim(&self) -> usize {
        self.act_low.len()
    }

    /// Observation rows as the actor reads them (normalised when trained so).
    pub fn encode(&self, obs: &[f64]) -> Vec<f32> {
        match &self.obs_stats {
            None => obs.iter().map(|&x| x as f32).collect(),
            Some((mean, var)) => {
                let d = mean.len().max(1);
                obs.chunks(d)
                    .flat_map(|row| {
                        row.iter()
                            .zip(mean)
                            .zip(var)
                            .map(|((&x, &m), &v)| standardize(x, m, v) as f32)
                    })
                    .collect()
            }
        }
    }

    /// Actions in [−1, 1] to the env's bounds: `low + (a + 1)/2 · (high − low)`.
    pub fn unscale(&self, a: &[f32]) -> Vec<f64> {
        let d = self.act_dim().max(1);
        a.chunks(d)
            .flat_map(|row| {
                row.iter()
                    .zip(&self.act_low)
                    .zip(&self.act_high)
                    .map(|((&a, l), h)| l + (a as f64 + 1.0) * 0.5 * (h - l))
            })
            .collect()
    }

    /// The deterministic actions of observation rows (`rows × obs_dim`), in the env's units.
    pub fn act(&self, obs: &[f64], ws: &mut Workspace) -> Vec<f64> {
        let rows = obs.len() / self.obs_dim().max(1);
        let x = self.encode(obs);
        let out = self.actor.forward(&x, rows, ws);
        let d = self.act_dim();
        let a: Vec<f32> = match self.algo {
            Algo::Td3 => out.to_vec(),
            Algo::Sac | Algo::Tqc => out
                .chunks_exact(2 * d)
                .flat_map(|r| r[..d].iter().map(|m| m.tanh()))
                .collect(),
        };
        self.unscale(&a)
    }

    /// Save into `dir` (created).
    pub fn save(&self, dir: &Path) -> Result<(), OffPolicyError> {
        self.actor.save(dir)?;
        let (obs_mean, obs_var) = self.obs_stats.clone().unzip();
        let meta = PolicyMeta {
            format: "praxis-offpolicy-v1".into(),
            algo: self.algo.as_str().into(),
            env: self.env.clone(),
            env_config: self.env_config.clone(),
            act_low: self.act_low.clone(),
            act_high: self.act_high.clone(),
            obs_mean,
            obs_var,
        };
        crate::checkpoint_dir::write_state(dir, POLICY_FILE, &meta)?;
        Ok(())
    }

    /// Load a policy folder, or the policy of a run folder (`RUN/policy`) or of its
    /// checkpoint (`RUN/checkpoint/policy`).
    pub fn load(path: &Path) -> Result<OffPolicyPolicy, OffPolicyError> {
        let dir = Self::locate(path)?;
        let meta: PolicyMeta = crate::checkpoint_dir::read_state(&dir, POLICY_FILE)?;
        let bad = |why: String| OffPolicyError::BadPolicy {
            path: dir.join(POLICY_FILE),
            why,
        };
        let algo =
            Algo::parse(&meta.algo).ok_or_else(|| bad(format!("unknown algo '{}'", meta.algo)))?;
        let actor = Mlp::load(&dir)?;
        let act_dim = meta.act_low.len();
        let out = if algo == Algo::Td3 {
            act_dim
        } else {
            2 * act_dim
        };
        if meta.act_high.len() != act_dim || actor.output_dim() != out {
            return Err(bad(format!(
                "{act_dim} action bounds do not fit an actor of {} outputs",
                actor.output_dim()
            )));
        }
        let obs_stats = match (meta.obs_mean, meta.obs_var) {
            (Some(m), Some(v)) if m.len() == actor.input_dim() && v.len() == m.len() => {
                Some((m, v))
            }
            (None, None) => None,
            _ => {
                return Err(bad(
                    "observation statistics do not fit the actor's input".into()
                ));
            }
        };
        Ok(OffPolicyPolicy {
            algo,
            actor,
            env: meta.env,
            env_config: meta.env_config,
            act_low: meta.act_low,
            act_high: meta.act_high,
            obs_stats,
        })
    }

    /// Whether `path` holds an off-policy policy (itself, `policy/` or `checkpoint/policy`).
    pub fn is_at(path: &Path) -> bool {
        Self::locate(path).is_ok()
    }

    fn locate(path: &Path) -> Result<PathBuf, OffPolicyError> {
        for dir in [
            path.to_owned(),
            path.join("policy"),
            crate::checkpoint_dir::resolve(&path.join("checkpoint")).join("policy"),
        ] {
            if dir.join(POLICY_FILE).is_file() {
                return Ok(dir);
            }
        }
        Err(OffPolicyError::BadPolicy {
            path: path.to_owned(),
            why: format!(
                "no off-policy policy here (no {POLICY_FILE} in it, in policy/ or in checkpoint/policy/)"
            ),
        })
    }
}
