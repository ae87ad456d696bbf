//! `PointReach-v0`: a point in the plane that moves towards a goal. The trivial, fast
//! environment for smoke-testing learners (microseconds per step, solvable in seconds).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::env::check_action;
use crate::{BoxSpace, Env, EnvError, Info, Metadata, RenderMode, ResetOptions, Step};

/// A point at `p ∈ [−1, 1]²` moved by actions `a ∈ [−1, 1]²` (`p += 0.1·a`); the goal `g`
/// is drawn uniformly in the square. Observation `(p, g)`, reward `−|p − g|`, terminated
/// when `|p − g| < 0.05`.
#[derive(Debug, Clone)]
pub struct PointReach {
    action_space: BoxSpace,
    observation_space: BoxSpace,
    rng: ChaCha8Rng,
    p: [f64; 2],
    g: [f64; 2],
    ready: bool,
}

impl Default for PointReach {
    fn default() -> Self {
        PointReach::new()
    }
}

impl PointReach {
    /// A new environment (reset before stepping).
    pub fn new() -> PointReach {
        PointReach {
            action_space: BoxSpace::uniform(2, -1.0, 1.0),
            observation_space: BoxSpace::uniform(4, -1.0, 1.0),
            rng: ChaCha8Rng::seed_from_u64(0),
            p: [0.0; 2],
            g: [0.0; 2],
            ready: false,
        }
    }

    fn obs(&self) -> Vec<f64> {
        vec![self.p[0], self.p[1], self.g[0], self.g[1]]
    }

    fn distance(&self) -> f64 {
        ((self.p[0] - self.g[0]).powi(2) + (self.p[1] - self.g[1]).powi(2)).sqrt()
    }
}

impl Env for PointReach {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        if let Some(s) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(s);
        }
        self.p = [
            self.rng.random_range(-1.0..1.0),
            self.rng.random_range(-1.0..1.0),
        ];
        self.g = match options.target {
            Some(t) => [t[0].clamp(-1.0, 1.0), t[1].clamp(-1.0, 1.0)],
            None => [
                self.rng.random_range(-1.0..1.0),
                self.rng.random_range(-1.0..1.0),
            ],
        };
        self.ready = true;
        let mut info = Info::new();
        info.number("distance", self.distance());
        Ok((self.obs(), info))
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        check_action(&self.action_space, action)?;
        if !self.ready {
            return Err(EnvError::NeedsReset {
                when: "before reset()",
            });
        }
        for (p, a) in self.p.iter_mut().zip(action) {
            *p = (*p + 0.1 * a.clamp(-1.0, 1.0)).clamp(-1.0, 1.0);
        }
        let d = self.distance();
        let terminated = d < super::SUCCESS_DISTANCE;
        if terminated {
            self.ready = false;
        }
        let mut info = Info::new();
        info.number("distance", d)
            .number("reward_distance", -d)
            .flag("is_success", terminated);
        Ok(Step {
            obs: self.obs(),
            reward: -d,
            terminated,
            truncated: false,
            info,
        })
    }

    fn action_space(&self) -> &BoxSpace {
        &self.action_space
    }
    fn action_space_mut(&mut self) -> &mut BoxSpace {
        &mut self.action_space
    }
    fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }
    fn reward_range(&self) -> (f64, f64) {
        (-(8.0f64).sqrt(), 0.0)
    }
    fn metadata(&self) -> Metadata {
        Metadata {
            render_modes: vec![RenderMode::None],
            render_fps: 10.0,
        }
    }
    fn id(&self) -> &str {
        "PointReach-v0"
    }
}
