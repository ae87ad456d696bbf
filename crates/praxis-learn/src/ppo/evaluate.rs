//! The deterministic policy's success rate, final distance and energy over seeded episodes.

use praxis_env::Env;
use praxis_nn::Workspace;

use super::{ActorCritic, PpoError};

/// What [`evaluate`] measured over its episodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Fraction of episodes whose last step reported `info["is_success"]`.
    pub success_rate: f64,
    /// Mean `info["distance"]` at the end of an episode (NaN where the task has none).
    pub mean_distance: f64,
    /// Mean energy per episode (Σ `info["energy"]`, J).
    pub mean_energy: f64,
    /// Mean return.
    pub mean_return: f64,
}

/// Run `episodes` episodes of the deterministic policy (the mean action) on `env`, seeded
/// `seed + k`.
pub fn evaluate(
    ac: &ActorCritic,
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    on_frame: impl FnMut(&mut dyn Env) -> Result<(), PpoError>,
) -> Result<Evaluation, PpoError> {
    run_episodes(ac, env, episodes, seed, None, on_frame)
}

/// [`evaluate`] with one episode per given target (`ResetOptions::target`), episode `k`
/// seeded `seed + k`: the episodes `praxis benchmark` scores a PPO policy on.
pub fn evaluate_targets(
    ac: &ActorCritic,
    env: &mut dyn Env,
    targets: &[[f64; 3]],
    seed: u64,
    on_frame: impl FnMut(&mut dyn Env) -> Result<(), PpoError>,
) -> Result<Evaluation, PpoError> {
    run_episodes(ac, env, targets.len(), seed, Some(targets), on_frame)
}

fn run_episodes(
    ac: &ActorCritic,
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    targets: Option<&[[f64; 3]]>,
    mut on_frame: impl FnMut(&mut dyn Env) -> Result<(), PpoError>,
) -> Result<Evaluation, PpoError> {
    let mut ws = Workspace::default();
    let (mut ok, mut dist, mut energy, mut ret) = (0usize, 0.0, 0.0, 0.0);
    let space = env.action_space().clone();
    for k in 0..episodes {
        let options = praxis_env::ResetOptions {
            target: targets.map(|t| t[k]),
            ..Default::default()
        };
        let (mut obs, _) = env.reset(Some(seed.wrapping_add(k as u64)), &options)?;
        on_frame(env)?;
        loop {
            let o32 = ac.encode(&obs);
            let a = space.clip(&ac.means(&o32, &mut ws));
            let s = env.step(&a)?;
            on_frame(env)?;
            ret += s.reward;
            energy += s.info.get_number("energy").unwrap_or(0.0);
            obs = s.obs;
            if s.terminated || s.truncated {
                let d = s.info.get_number("distance").unwrap_or(f64::NAN);
                dist += d;
                ok += usize::from(s.info.get_flag("is_success").unwrap_or(false));
                break;
            }
        }
    }
    let e = episodes.max(1) as f64;
    Ok(Evaluation {
        success_rate: ok as f64 / e,
        mean_distance: dist / e,
        mean_energy: energy / e,
        mean_return: ret / e,
    })
}
