//! The actor-critic: a Gaussian policy (actor MLP for the mean, state-independent log
//! standard deviations) and a separate critic MLP, both tanh.

use std::path::Path;

use praxis_nn::{Activation, Mlp, Workspace};

use super::PpoError;

/// Actor, log std and critic.
#[derive(Debug, Clone, PartialEq)]
pub struct ActorCritic {
    /// obs → action mean.
    pub actor: Mlp,
    /// obs → value.
    pub critic: Mlp,
    /// Log standard deviation per action dimension.
    pub log_std: Vec<f64>,
}

impl ActorCritic {
    /// A fresh actor-critic (orthogonal-free Glorot init of praxis-nn, seeded).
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
        let mut actor = Mlp::new(
            &sizes(act_dim),
            Activation::Tanh,
            Activation::Identity,
            seed,
        );
        // A small last layer: the first actions are close to zero mean (as CleanRL's 0.01 gain).
        let n = actor.num_params();
        let last = hidden.last().copied().unwrap_or(obs_dim) * act_dim + act_dim;
        for w in &mut actor.params_mut()[n - last..] {
            *w *= 0.01;
        }
        let critic = Mlp::new(
            &sizes(1),
            Activation::Tanh,
            Activation::Identity,
            seed.wrapping_add(1),
        );
        ActorCritic {
            actor,
            critic,
            log_std: vec![log_std_init; act_dim],
        }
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
        Ok(())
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
        Ok(ActorCritic {
            actor,
            critic,
            log_std,
        })
    }
}
