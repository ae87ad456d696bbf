//! `PandaReach-v0`: panda-gym's PandaReachDense-v3 on praxis's physics, so PPO can be
//! compared with Stable-Baselines3 on the same task.
//!
//! As panda-gym: the goal is drawn uniformly in a box 0.6 m in front of the base
//! (x ∈ 0.6 ± 0.15, y ∈ ±0.15, z ∈ [0, 0.3]); the action a ∈ [−1, 1]³ sets the end-effector
//! target to its current position + 0.05·a (IK of the 7 arm joints, here damped least
//! squares from the measured pose) and the position controller runs 0.04 s (by default two
//! 0.02 s steps of the computed-torque controller); the reward is −d, success is
//! d < 5 cm (`info["is_success"]`) and, as in panda-gym v3, ends the episode (`terminated`;
//! config `terminate_on_success=false` keeps going so a policy must hold the goal); the
//! registry's time limit is 50 steps; the observation is (end-effector position, its velocity, the goal). The arm starts
//! at panda-gym's neutral pose (0, 0.41, 0, −1.85, 0, 2.26, 0.79) with the gripper closed.

use nalgebra::Vector3;
use nalgebra::{Matrix3, Point3};
use praxis_robot::{DofMask, Frame, Jacobian, KinematicTree, RobotModel, bundled};
use praxis_sim::{
    ControlMode, JointController, RobotHandle, Scene, SceneSnapshot, SimRobotBuilder, WorldBuilder,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::SUCCESS_DISTANCE;
use crate::config_value::ConfigValue;
use crate::env::check_action;
use crate::render::{Camera, Primitive, render};
use crate::{BoxSpace, Env, EnvError, Info, Metadata, RenderMode, ResetOptions, RgbImage, Step};

/// panda-gym's neutral pose of the arm joints.
pub const REACH_NEUTRAL: [f64; 7] = [0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79];
/// Centre of the goal box (m, in the base frame).
pub const REACH_GOAL_CENTRE: [f64; 3] = [0.6, 0.0, 0.15];
/// Half extents of the goal box (m).
pub const REACH_GOAL_HALF: [f64; 3] = [0.15, 0.15, 0.15];
/// End-effector displacement per unit action (m).
pub const REACH_ACTION_SCALE: f64 = 0.05;

/// The physics and controller settings of [`PandaReach`]; the task itself (goal box,
/// action scale, 0.04 s per step by default) is panda-gym's.
#[derive(Debug, Clone, PartialEq)]
pub struct PandaReachConfig {
    /// The joints IK moves (key `dof`, names or aliases; `None` or `all`: the seven arm
    /// joints, as panda-gym). The others stay at the neutral pose.
    pub dof: Option<Vec<String>>,
    /// Physics timestep (s) (key `timestep`).
    pub timestep: f64,
    /// Controller updates (rapier steps) per timestep (key `substeps`).
    pub substeps: usize,
    /// Physics timesteps per env step (key `frame_skip`); timestep × frame_skip is the
    /// simulated time of one env step.
    pub frame_skip: usize,
    /// Position-loop gain of the joint controller (1/s) (key `position_gain`).
    pub position_gain: f64,
    /// Velocity-loop bandwidth of the joint controller (rad/s) (key `bandwidth`).
    pub bandwidth: f64,
    /// End the episode when the goal is reached, as panda-gym v3 does (key
    /// `terminate_on_success`, `true` or `false`).
    pub terminate_on_success: bool,
    /// `none` or `rgb_array` (key `render_mode`).
    pub render_mode: RenderMode,
    /// Rendered image size (keys `width`, `height`).
    pub width: usize,
    /// Rendered image height.
    pub height: usize,
}

impl Default for PandaReachConfig {
    fn default() -> Self {
        // 0.04 s per step as two 0.02 s physics steps: with the exactly discretised
        // controller a unit action moves the end effector 24.9 mm, against 22.8 mm with
        // forty 1 ms steps (panda-gym's PyBullet: 26.8 mm), at ten times the speed.
        PandaReachConfig {
            dof: None,
            timestep: 0.02,
            substeps: 1,
            frame_skip: 2,
            // A unit action then moves the end effector 2.5-2.7 cm in the 0.04 s and a zero
            // action stops it within one step, as panda-gym's PyBullet motors do (2.4-2.7 cm).
            position_gain: 18.0,
            bandwidth: 100.0,
            terminate_on_success: true,
            render_mode: RenderMode::None,
            width: 320,
            height: 240,
        }
    }
}

/// Keys [`PandaReachConfig::set`] accepts.
pub const PANDA_REACH_CONFIG_KEYS: &[&str] = &[
    "dof",
    "timestep",
    "substeps",
    "frame_skip",
    "position_gain",
    "bandwidth",
    "terminate_on_success",
    "render_mode",
    "width",
    "height",
];

impl PandaReachConfig {
    /// Set one field from text, e.g. `set("PandaReach-v0", "timestep", "0.004")`.
    pub fn set(&mut self, env: &str, key: &str, value: &str) -> Result<(), EnvError> {
        let v = ConfigValue { env, key, value };
        match key {
            "dof" => {
                self.dof = match value {
                    "all" => None,
                    _ => Some(value.split(',').map(|s| s.trim().to_owned()).collect()),
                }
            }
            "timestep" => self.timestep = v.positive_number()?,
            "substeps" => self.substeps = v.positive_count()?,
            "frame_skip" => self.frame_skip = v.positive_count()?,
            "position_gain" => self.position_gain = v.positive_number()?,
            "bandwidth" => self.bandwidth = v.positive_number()?,
            "terminate_on_success" => self.terminate_on_success = v.boolean()?,
            "render_mode" => self.render_mode = v.render_mode()?,
            "width" => self.width = v.image_size()?,
            "height" => self.height = v.image_size()?,
            _ => {
                return Err(EnvError::UnknownConfigKey {
                    env: env.to_owned(),
                    key: key.to_owned(),
                    known: PANDA_REACH_CONFIG_KEYS.join(", "),
                });
            }
        }
        Ok(())
    }
}

/// Damped least-squares iterations per step for the commanded pose.
const IK_ITERATIONS: usize = 4;
/// End-effector distance at which the commanded pose's IK stops (m).
const IK_TOLERANCE: f64 = 1e-4;

/// The reach task; see the module documentation.
pub struct PandaReach {
    model: RobotModel,
    /// The joints IK moves.
    mask: DofMask,
    scene: Scene,
    robot: RobotHandle,
    start: SceneSnapshot,
    kinematics: KinematicTree,
    frames: Vec<Frame>,
    jacobian: Jacobian,
    action_space: BoxSpace,
    observation_space: BoxSpace,
    rng: ChaCha8Rng,
    goal: [f64; 3],
    ee: [f64; 3],
    ee_velocity: [f64; 3],
    /// The joint targets of the current step (IK from the measured pose).
    q_cmd: Vec<f64>,
    ready: bool,
    frame_skip: usize,
    terminate_on_success: bool,
    render_mode: RenderMode,
    camera: Camera,
}

impl std::fmt::Debug for PandaReach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PandaReach")
            .field("goal", &self.goal)
            .finish_non_exhaustive()
    }
}

impl PandaReach {
    /// The task on the bundled Panda with the default settings (0.02 s physics steps, 2
    /// per env step: 0.04 s, as panda-gym).
    pub fn new() -> Result<PandaReach, EnvError> {
        PandaReach::with_config(PandaReachConfig::default())
    }

    /// The task with the given physics and controller settings.
    pub fn with_config(config: PandaReachConfig) -> Result<PandaReach, EnvError> {
        let mut model = bundled::panda();
        let mask = match &config.dof {
            None => DofMask::from_names(&model, &bundled::PANDA_ARM)?,
            Some(names) => DofMask::from_names(&model, names)?,
        };
        if mask.count() == 0 {
            return Err(EnvError::BadConfigValue {
                env: "PandaReach-v0".into(),
                key: "dof".into(),
                value: String::new(),
                why: "enable at least one joint".into(),
            });
        }
        let mut rest = model.rest_pose().to_vec();
        rest[..7].copy_from_slice(&REACH_NEUTRAL);
        rest[7] = 0.0;
        rest[8] = 0.0;
        model.set_rest_pose(&rest)?;
        let world = WorldBuilder::new()
            .timestep(config.timestep)
            .substeps(config.substeps)
            .build()?;
        let mut scene = Scene::new(world);
        let robot = scene.add_robot(
            SimRobotBuilder::new(&model)
                .dof_mask(mask.clone())
                .controller(JointController {
                    mode: ControlMode::Position,
                    position_gain: config.position_gain,
                    bandwidth: config.bandwidth,
                    ..Default::default()
                })
                .initial(rest.clone()),
        )?;
        let start = scene.snapshot();
        let kinematics = KinematicTree::new(&model);
        let jacobian = Jacobian::zeros(model.dof());
        let lo: Vec<f64> = (0..3)
            .map(|k| REACH_GOAL_CENTRE[k] - REACH_GOAL_HALF[k])
            .collect();
        let hi: Vec<f64> = (0..3)
            .map(|k| REACH_GOAL_CENTRE[k] + REACH_GOAL_HALF[k])
            .collect();
        let mut obs_low = vec![-1.0, -1.0, 0.0, -2.0, -2.0, -2.0];
        let mut obs_high = vec![1.0, 1.0, 1.2, 2.0, 2.0, 2.0];
        obs_low.extend(&lo);
        obs_high.extend(&hi);
        let mut env = PandaReach {
            mask,
            model,
            scene,
            robot,
            start,
            frames: kinematics.frames_buffer(),
            jacobian,
            kinematics,
            action_space: BoxSpace::uniform(3, -1.0, 1.0),
            observation_space: BoxSpace::new(obs_low, obs_high),
            rng: ChaCha8Rng::seed_from_u64(0),
            goal: REACH_GOAL_CENTRE,
            ee: [0.0; 3],
            ee_velocity: [0.0; 3],
            q_cmd: rest,
            ready: false,
            frame_skip: config.frame_skip,
            terminate_on_success: config.terminate_on_success,
            render_mode: config.render_mode,
            camera: Camera {
                // Beside and above the goal box, looking at it.
                eye: [1.25, -0.85, 0.65],
                target: [0.45, 0.0, 0.2],
                width: config.width,
                height: config.height,
                ..Camera::default()
            },
        };
        env.read_state();
        Ok(env)
    }

    fn read_state(&mut self) {
        let ee = self.model.end_effector();
        if let Ok(r) = self.scene.robot(self.robot)
            && let Some((p, v)) = r.link_point_state(self.scene.world(), ee, [0.0; 3])
        {
            self.ee = p;
            self.ee_velocity = v;
        }
    }

    fn distance(&self) -> f64 {
        (0..3)
            .map(|k| (self.ee[k] - self.goal[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    fn obs(&self) -> Vec<f64> {
        let mut o = self.ee.to_vec();
        o.extend(self.ee_velocity);
        o.extend(self.goal);
        o
    }

    /// `energy`: the joint work of the last step, Σ|τ·ω·Δt| over its physics steps (J).
    fn info(&self, energy: f64) -> Info {
        let d = self.distance();
        let mut info = Info::new();
        info.number("distance", d)
            .number("reward_distance", -d)
            .number("energy", energy)
            .flag("is_success", d < SUCCESS_DISTANCE);
        info
    }
}

impl Env for PandaReach {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        if let Some(s) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(s);
        }
        self.scene.restore(&self.start);
        self.goal = match options.target {
            Some(t) => t,
            None => {
                let mut g = [0.0; 3];
                for (k, v) in g.iter_mut().enumerate() {
                    *v = self.rng.random_range(
                        REACH_GOAL_CENTRE[k] - REACH_GOAL_HALF[k]
                            ..REACH_GOAL_CENTRE[k] + REACH_GOAL_HALF[k],
                    );
                }
                g
            }
        };
        self.read_state();
        self.q_cmd = self.scene.robot(self.robot)?.full_positions();
        self.ready = true;
        Ok((self.obs(), self.info(0.0)))
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        check_action(&self.action_space, action)?;
        if !self.ready {
            return Err(EnvError::NeedsReset {
                when: "before reset() or after the episode ended",
            });
        }
        let a = self.action_space.clip(action);
        // As panda-gym: the end-effector goal is the current end-effector position plus the
        // displacement (z kept ≥ 0), and the joint targets are its IK from the measured
        // pose, by a few damped least-squares steps Δq = Jᵀ(JJᵀ + λ²I)⁻¹ e (the least joint
        // motion: no null-space drift when the action is zero).
        let ee = self.model.end_effector();
        self.q_cmd = self.scene.robot(self.robot)?.full_positions();
        let mut goal = None;
        for _ in 0..IK_ITERATIONS {
            let tip = self.kinematics.jacobian(
                &self.q_cmd,
                ee,
                &Point3::origin(),
                &mut self.frames,
                &mut self.jacobian,
            )?;
            let goal = *goal.get_or_insert_with(|| {
                let mut g = tip.translation + REACH_ACTION_SCALE * Vector3::new(a[0], a[1], a[2]);
                g.z = g.z.max(0.0);
                g
            });
            let e = goal - tip.translation;
            if e.norm() < IK_TOLERANCE {
                break;
            }
            let cols: Vec<Vector3<f64>> = self
                .mask
                .indices()
                .iter()
                .map(|&i| self.jacobian.linear(i))
                .collect();
            let mut jjt = Matrix3::from_diagonal_element(1e-4);
            for c in &cols {
                jjt += c * c.transpose();
            }
            let y = jjt.try_inverse().map_or(Vector3::zeros(), |inv| inv * e);
            for (&i, c) in self.mask.indices().iter().zip(&cols) {
                let (lo, hi) = self.model.sampling_range(i);
                self.q_cmd[i] = (self.q_cmd[i] + c.dot(&y)).clamp(lo, hi);
            }
        }
        let q = self.q_cmd.clone();
        self.scene
            .robot_mut(self.robot)?
            .set_targets(&self.mask.reduce(&q))?;
        let mut energy = 0.0;
        for _ in 0..self.frame_skip {
            self.scene.step()?;
            energy += self.scene.robot(self.robot)?.state().step_energy_abs;
        }
        self.read_state();
        let info = self.info(energy);
        let d = self.distance();
        let terminated = self.terminate_on_success && d < SUCCESS_DISTANCE;
        self.ready = !terminated;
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
    fn metadata(&self) -> Metadata {
        Metadata {
            render_modes: vec![RenderMode::None, RenderMode::RgbArray],
            render_fps: 1.0 / (self.scene.world().timestep() * self.frame_skip as f64),
        }
    }
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        if self.render_mode == RenderMode::None {
            return Ok(None);
        }
        let q = self.scene.robot(self.robot)?.full_positions();
        self.kinematics.forward(&q, &mut self.frames)?;
        let scene = Primitive::robot_scene(&self.model, &self.frames, Some(self.goal));
        Ok(Some(render(&self.camera, &scene)))
    }
    fn id(&self) -> &str {
        "PandaReach-v0"
    }
}
