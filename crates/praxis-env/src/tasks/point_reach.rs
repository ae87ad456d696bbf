//! `PointReach-v0`: a point in the plane that moves towards a goal. The trivial, fast
//! environment for smoke-testing learners (microseconds per step, solvable in seconds);
//! `PointGoal-v0` is its goal-conditioned variant (sparse reward, [`GoalEnv`]), the smoke
//! test of Hindsight Experience Replay.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::env::check_action;
use crate::{
    BoxSpace, DictSpace, Env, EnvError, GoalEnv, Info, Metadata, RenderMode, ResetOptions, Step,
};

/// A point at `p ∈ [−1, 1]²` moved by actions `a ∈ [−1, 1]²` (`p += 0.1·a`); the goal `g`
/// is drawn uniformly in the square. Observation `(p, g)`, reward `−|p − g|`, terminated
/// when `|p − g| < 0.05`. Goal-conditioned ([`PointReach::goal_conditioned`]): observation
/// `p`, achieved goal `p`, desired goal `g`, reward −1 until `|p − g| < 0.05`, then 0.
#[derive(Debug, Clone)]
pub struct PointReach {
    action_space: BoxSpace,
    observation_space: BoxSpace,
    /// The goal-conditioned variant's observation dict.
    dict: Option<DictSpace>,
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
            dict: None,
            rng: ChaCha8Rng::seed_from_u64(0),
            p: [0.0; 2],
            g: [0.0; 2],
            ready: false,
        }
    }

    /// `PointGoal-v0`: the goal-conditioned variant.
    pub fn goal_conditioned() -> PointReach {
        let square = || BoxSpace::uniform(2, -1.0, 1.0);
        let dict = DictSpace::new(vec![
            ("observation".into(), square()),
            ("achieved_goal".into(), square()),
            ("desired_goal".into(), square()),
        ]);
        PointReach {
            observation_space: dict.flat(),
            dict: Some(dict),
            ..PointReach::new()
        }
    }

    fn obs(&self) -> Vec<f64> {
        match self.dict {
            None => vec![self.p[0], self.p[1], self.g[0], self.g[1]],
            Some(_) => vec![
                self.p[0], self.p[1], self.p[0], self.p[1], self.g[0], self.g[1],
            ],
        }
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
        self.p = match options.initial_joints.as_deref() {
            // The point's configuration is its position: a start given as its two
            // coordinates.
            Some(&[x, y]) if [x, y].iter().all(|v| (-1.0..=1.0).contains(v)) => [x, y],
            Some(q) => {
                return Err(EnvError::BadResetOption {
                    env: self.id().into(),
                    option: "initial_joints",
                    why: format!("the point's start is (x, y) in [-1, 1]², got {q:?}"),
                });
            }
            None => [
                self.rng.random_range(-1.0..1.0),
                self.rng.random_range(-1.0..1.0),
            ],
        };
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
        let reward = match self.dict {
            None => -d,
            Some(_) => self.compute_reward(&self.p, &self.g, &info),
        };
        Ok(Step {
            obs: self.obs(),
            reward,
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
        match self.dict {
            None => (-(8.0f64).sqrt(), 0.0),
            Some(_) => (-1.0, 0.0),
        }
    }
    fn metadata(&self) -> Metadata {
        Metadata {
            render_modes: vec![RenderMode::None],
            render_fps: 10.0,
        }
    }
    fn view(&mut self) -> Result<Option<crate::render::View<'_>>, EnvError> {
        use crate::render::{Primitive, TARGET_COLOR, View};
        use praxis_robot::Geometry;
        // In the plane z = 0: the point (the end effector, its trail the path) and the goal
        // as a disc of the success radius.
        let mut view = View {
            end_effector: Some([self.p[0], self.p[1], 0.0]),
            ..View::default()
        };
        view.push(
            "goal",
            Primitive::at(
                Geometry::Cylinder {
                    radius: super::SUCCESS_DISTANCE,
                    length: 0.002,
                },
                [self.g[0], self.g[1], 0.0],
                TARGET_COLOR,
            ),
        );
        view.push(
            "point",
            Primitive::at(
                Geometry::Sphere { radius: 0.02 },
                [self.p[0], self.p[1], 0.0],
                [0.2, 0.4, 0.9, 1.0],
            ),
        );
        Ok(Some(view))
    }
    fn id(&self) -> &str {
        match self.dict {
            None => "PointReach-v0",
            Some(_) => "PointGoal-v0",
        }
    }
    fn goal(&self) -> Option<&dyn GoalEnv> {
        self.dict.as_ref().map(|_| self as &dyn GoalEnv)
    }
}

impl GoalEnv for PointReach {
    fn observation_dict(&self) -> &DictSpace {
        // Only reached through `Env::goal`, which the goal-conditioned variant answers.
        static NONE: std::sync::OnceLock<DictSpace> = std::sync::OnceLock::new();
        self.dict
            .as_ref()
            .unwrap_or_else(|| NONE.get_or_init(|| DictSpace::new(Vec::new())))
    }
    fn compute_reward(&self, achieved: &[f64], desired: &[f64], info: &Info) -> f64 {
        if self.compute_terminated(achieved, desired, info) {
            0.0
        } else {
            -1.0
        }
    }
    fn compute_terminated(&self, achieved: &[f64], desired: &[f64], _info: &Info) -> bool {
        let d = ((achieved[0] - desired[0]).powi(2) + (achieved[1] - desired[1]).powi(2)).sqrt();
        d < super::SUCCESS_DISTANCE
    }
    fn start_options(&self, first: &[f64]) -> Option<ResetOptions> {
        // (p, p, g): the start and the goal.
        let &[x, y, _, _, gx, gy] = first else {
            return None;
        };
        Some(ResetOptions {
            initial_joints: Some(vec![x, y]),
            target: Some([gx, gy, 0.0]),
            ..ResetOptions::default()
        })
    }
}
