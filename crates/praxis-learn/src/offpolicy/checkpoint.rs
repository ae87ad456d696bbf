//! Checkpoints that resume exactly: every network (actor, critics, targets), every Adam
//! state, log α, the normaliser, the counters and the replay buffer — and the policy, so
//! that a checkpoint can be evaluated. Each round's random draws derive from the seed and
//! the round's checkpoint segment, and the envs start new episodes at every checkpoint, so
//! nothing else is needed. Written and verified as a [`crate::checkpoint_dir`].

use std::path::Path;

use praxis_nn::{Adam, Mlp};
use serde::{Deserialize, Serialize};

use super::networks::{Networks, Optimisers};
use super::{Normalizer, OffPolicyConfig, OffPolicyError, OffPolicyPolicy};
use crate::checkpoint_dir::{self, adam_bytes, load_adam};
use crate::replay::ReplayBuffer;

/// The counters and small state of a checkpoint (`state.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub(super) struct State {
    /// Rounds done.
    pub rounds: usize,
    /// Environment steps done.
    pub timesteps: u64,
    /// Gradient steps done.
    pub gradient_steps: u64,
    /// log α (stored as f64: an f32 exactly).
    pub log_ent_coef: f64,
    /// The normaliser.
    pub normalizer: Normalizer,
    /// System 2's env steps (its searches' reruns).
    pub system2_timesteps: u64,
    /// System 2's searches.
    pub system2_searches: u64,
    /// Searches that found a solved rerun.
    pub system2_solved: u64,
}

impl State {
    /// Every env step so far: the agent's and System 2's.
    pub fn all_timesteps(&self) -> u64 {
        self.timesteps + self.system2_timesteps
    }
}

/// Everything a run resumes from.
pub(super) struct Learner {
    pub nets: Networks,
    pub opt: Optimisers,
    pub buffer: ReplayBuffer,
    /// System 2's solved episodes (with `system2`).
    pub demos: Option<ReplayBuffer>,
    pub state: State,
}

/// Write a checkpoint as `dir`; `policy` is the actor as [`OffPolicyPolicy`] saves it.
pub(super) fn save(
    dir: &Path,
    l: &Learner,
    policy: &OffPolicyPolicy,
) -> Result<(), OffPolicyError> {
    checkpoint_dir::commit(dir, l.state.rounds, |fresh| {
        let nets = &l.nets;
        nets.actor.save(&fresh.join("actor"))?;
        if let Some(t) = &nets.actor_target {
            t.save(&fresh.join("actor_target"))?;
        }
        for (i, (c, t)) in nets.critics.iter().zip(&nets.critic_targets).enumerate() {
            c.save(&fresh.join(format!("critic_{i}")))?;
            t.save(&fresh.join(format!("critic_target_{i}")))?;
        }
        let write =
            |name: String, a: &Adam| praxis_report::write_atomic(&fresh.join(name), &adam_bytes(a));
        write("adam_actor.bin".into(), &l.opt.actor)?;
        write("adam_ent_coef.bin".into(), &l.opt.ent_coef)?;
        for (i, a) in l.opt.critics.iter().enumerate() {
            write(format!("adam_critic_{i}.bin"), a)?;
        }
        praxis_report::write_atomic(
            &fresh.join("replay.safetensors"),
            &l.buffer.to_safetensors()?,
        )?;
        if let Some(d) = &l.demos {
            praxis_report::write_atomic(&fresh.join("system2.safetensors"), &d.to_safetensors()?)?;
        }
        let state = State {
            log_ent_coef: nets.log_ent_coef as f64,
            ..l.state.clone()
        };
        checkpoint_dir::write_state(fresh, "state.toml", &state)?;
        policy.save(&fresh.join("policy"))?;
        Ok::<(), OffPolicyError>(())
    })
}

/// Read and verify the checkpoint `dir` of a run of `config` whose envs have `obs_dim`
/// observations and `act_dim` actions; a checkpoint of another shape is refused.
pub(super) fn load(
    dir: &Path,
    config: &OffPolicyConfig,
    obs_dim: usize,
    act_dim: usize,
) -> Result<Learner, OffPolicyError> {
    let dir = &checkpoint_dir::resolve(dir);
    let rounds = checkpoint_dir::verify(dir)?;
    let mut nets = Networks::new(config, obs_dim, act_dim);
    let mut opt = nets.optimisers(config.learning_rate);
    let read = |name: &str, like: &Mlp| -> Result<Mlp, OffPolicyError> {
        let net = Mlp::load(&dir.join(name))?;
        if net.sizes() != like.sizes() || net.activations() != like.activations() {
            return Err(OffPolicyError::BadPolicy {
                path: dir.join(name),
                why: format!(
                    "a network of sizes {:?}, this run's is {:?}",
                    net.sizes(),
                    like.sizes()
                ),
            });
        }
        Ok(net)
    };
    nets.actor = read("actor", &nets.actor)?;
    if let Some(t) = nets.actor_target.as_mut() {
        *t = read("actor_target", t)?;
    }
    for i in 0..nets.critics.len() {
        nets.critics[i] = read(&format!("critic_{i}"), &nets.critics[i])?;
        nets.critic_targets[i] = read(&format!("critic_target_{i}"), &nets.critic_targets[i])?;
    }
    load_adam(&dir.join("adam_actor.bin"), &mut opt.actor)?;
    load_adam(&dir.join("adam_ent_coef.bin"), &mut opt.ent_coef)?;
    for (i, a) in opt.critics.iter_mut().enumerate() {
        load_adam(&dir.join(format!("adam_critic_{i}.bin")), a)?;
    }
    let state: State = checkpoint_dir::read_state(dir, "state.toml")?;
    if state.rounds != rounds {
        return Err(OffPolicyError::BadPolicy {
            path: dir.join("state.toml"),
            why: format!(
                "says {} rounds, the manifest {rounds}; cannot resume from this checkpoint",
                state.rounds
            ),
        });
    }
    nets.log_ent_coef = state.log_ent_coef as f32;
    let bytes = checkpoint_dir::read(&dir.join("replay.safetensors"))?;
    let buffer = ReplayBuffer::from_safetensors(
        &bytes,
        config.buffer_size,
        config.num_envs,
        obs_dim,
        act_dim,
    )?;
    let demos = match config.system2 {
        true => Some(ReplayBuffer::from_safetensors(
            &checkpoint_dir::read(&dir.join("system2.safetensors"))?,
            config.system2_buffer,
            1,
            obs_dim,
            act_dim,
        )?),
        false => None,
    };
    Ok(Learner {
        nets,
        opt,
        buffer,
        demos,
        state,
    })
}
