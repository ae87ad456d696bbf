//! `PandaReach-v0`: panda-gym's PandaReachDense-v3 on praxis's physics, step for step, so
//! that PPO can be compared with Stable-Baselines3 on the same task and a policy moves
//! between the two.
//!
//! As panda-gym, in its world frame (the robot's base at (−0.6, 0, 0)): the goal is drawn
//! uniformly in the box x, y ∈ ±0.15, z ∈ [0, 0.3]; the action a ∈ [−1, 1]³ sets the
//! end-effector target to its current position + 0.05·a with z kept ≥ 0; the joint targets
//! are PyBullet's pose IK of that target with the gripper pointing down ([`DampedPoseIk`]),
//! the fingers' targets 0 (gripper blocked); PyBullet's position motors (k_p = 0.1, forces
//! 87, 87, 87, 87, 12, 120, 120, 170, 170) drive the arm for 20 physics steps of 2 ms
//! ([`ArticulatedRobot`] with the Panda's mass properties as PyBullet computes them,
//! [`bundled::panda_gym`]). The reward is −d, success is d < 5 cm (`info["is_success"]`)
//! and, as in panda-gym v3, ends the episode (`terminated`; config
//! `terminate_on_success=false` keeps going so a policy must hold the goal); the registry's
//! time limit is 50 steps; the observation is (end-effector position, its velocity, the
//! goal), in the world frame. The arm starts at rest in panda-gym's neutral pose
//! (0, 0.41, 0, −1.85, 0, 2.26, 0.79) with the gripper closed.
//!
//! Config `physics=rapier` runs the same IK on rapier with praxis's computed-torque
//! controller instead (by default 2 × 0.02 s per step): faster, not panda-gym's motion.

use praxis_robot::{DampedPoseIk, DofMask, Frame, Jacobian, KinematicTree, RobotModel, bundled};
use praxis_sim::{
    ArticulatedRobot, ControlMode, JointController, RobotHandle, Scene, SceneSnapshot,
    SimRobotBuilder, VelocityMotors, WorldBuilder,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Physics;
use super::SUCCESS_DISTANCE;
use super::panda_gym::arm::{
    REACH_MOTOR_FORCES, arm_view, ee_action_targets, ee_state, panda_gym_arm,
};
use crate::config_value::field;
use crate::env::check_action;
use crate::render::{Camera, Primitive, TARGET_COLOR, View, render};
use crate::{BoxSpace, Env, EnvError, Info, Metadata, RenderMode, ResetOptions, RgbImage, Step};

/// panda-gym's neutral pose: the seven arm joints, the fingers closed
/// (`robots/panda.py`: `neutral_joint_values`).
pub const REACH_NEUTRAL: [f64; 9] = [0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79, 0.0, 0.0];
/// Where panda-gym places the robot's base in its world frame (m).
pub const REACH_BASE: [f64; 3] = [-0.6, 0.0, 0.0];
/// Centre of the goal box (m, world frame).
pub const REACH_GOAL_CENTRE: [f64; 3] = [0.0, 0.0, 0.15];
/// Half extents of the goal box (m).
pub const REACH_GOAL_HALF: [f64; 3] = [0.15, 0.15, 0.15];
/// End-effector displacement per unit action (m).
pub const REACH_ACTION_SCALE: f64 = 0.05;

/// The physics and controller settings of [`PandaReach`]; the task itself (goal box,
/// action scale) is panda-gym's.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PandaReachConfig {
    /// The joints IK moves (key `dof`, names or aliases; `None` or `all`: the seven arm
    /// joints, as panda-gym). The others stay at the neutral pose.
    #[serde(deserialize_with = "field::dof")]
    pub dof: Option<Vec<String>>,
    /// Key `physics`: `articulated` (default) or `rapier`.
    pub physics: Physics,
    /// Physics timestep (s) (key `timestep`; default 0.002 articulated, 0.02 rapier).
    #[serde(deserialize_with = "field::positive_opt")]
    pub timestep: Option<f64>,
    /// Controller updates (rapier steps) per timestep (key `substeps`; rapier only).
    #[serde(deserialize_with = "field::count")]
    pub substeps: usize,
    /// Physics timesteps per env step (key `frame_skip`; default 20 articulated, 2 rapier);
    /// timestep × frame_skip is the simulated time of one env step (0.04 s by default).
    #[serde(deserialize_with = "field::count_opt")]
    pub frame_skip: Option<usize>,
    /// Position-loop gain of the rapier joint controller (1/s) (key `position_gain`).
    #[serde(deserialize_with = "field::positive")]
    pub position_gain: f64,
    /// Velocity-loop bandwidth of the rapier joint controller (rad/s) (key `bandwidth`).
    #[serde(deserialize_with = "field::positive")]
    pub bandwidth: f64,
    /// End the episode when the goal is reached, as panda-gym v3 does (key
    /// `terminate_on_success`, `true` or `false`).
    pub terminate_on_success: bool,
    /// `none` or `rgb_array` (key `render_mode`).
    pub render_mode: RenderMode,
    /// Rendered image size (keys `width`, `height`).
    #[serde(deserialize_with = "field::image_size")]
    pub width: usize,
    /// Rendered image height.
    #[serde(deserialize_with = "field::image_size")]
    pub height: usize,
}

impl Default for PandaReachConfig {
    fn default() -> Self {
        PandaReachConfig {
            dof: None,
            physics: Physics::Articulated,
            timestep: None,
            substeps: 1,
            frame_skip: None,
            // With rapier: a unit action moves the end effector 2.5-2.7 cm in the 0.04 s and
            // a zero action stops it within one step.
            position_gain: 18.0,
            bandwidth: 100.0,
            terminate_on_success: true,
            render_mode: RenderMode::None,
            width: 320,
            height: 240,
        }
    }
}

/// The arm's physics: PyBullet's motors on joint coordinates, or rapier.
enum Arm {
    Articulated {
        arm: Box<ArticulatedRobot>,
        motors: VelocityMotors,
    },
    Rapier {
        scene: Box<Scene>,
        robot: RobotHandle,
        start: Box<SceneSnapshot>,
    },
}

/// The reach task; see the module documentation.
pub struct PandaReach {
    model: RobotModel,
    /// The joints IK moves.
    mask: DofMask,
    arm: Arm,
    ik: DampedPoseIk,
    kinematics: KinematicTree,
    frames: Vec<Frame>,
    jacobian: Jacobian,
    action_space: BoxSpace,
    observation_space: BoxSpace,
    rng: ChaCha8Rng,
    goal: [f64; 3],
    ee: [f64; 3],
    ee_velocity: [f64; 3],
    /// Neutral pose: the targets of the joints IK does not move.
    neutral: Vec<f64>,
    ready: bool,
    timestep: f64,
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
    /// The task with panda-gym's settings.
    pub fn new() -> Result<PandaReach, EnvError> {
        PandaReach::with_config(PandaReachConfig::default())
    }

    /// The task with the given physics and controller settings.
    pub fn with_config(config: PandaReachConfig) -> Result<PandaReach, EnvError> {
        let mut model = match config.physics {
            Physics::Articulated => bundled::panda_gym(),
            Physics::Rapier => bundled::panda(),
        };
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
        let rest = REACH_NEUTRAL.to_vec();
        model.set_rest_pose(&rest)?;
        let (timestep, frame_skip) = match config.physics {
            Physics::Articulated => (
                config.timestep.unwrap_or(0.002),
                config.frame_skip.unwrap_or(20),
            ),
            Physics::Rapier => (
                config.timestep.unwrap_or(0.02),
                config.frame_skip.unwrap_or(2),
            ),
        };
        let arm = match config.physics {
            Physics::Articulated => Arm::Articulated {
                arm: Box::new(panda_gym_arm(&model, timestep)?),
                motors: VelocityMotors::bullet(REACH_MOTOR_FORCES.to_vec()),
            },
            Physics::Rapier => {
                let world = WorldBuilder::new()
                    .timestep(timestep)
                    .substeps(config.substeps)
                    .build()?;
                let mut scene = Scene::new(world);
                let robot = scene.add_robot(
                    SimRobotBuilder::new(&model)
                        .controller(JointController {
                            mode: ControlMode::Position,
                            position_gain: config.position_gain,
                            bandwidth: config.bandwidth,
                            ..Default::default()
                        })
                        .initial(rest.clone()),
                )?;
                Arm::Rapier {
                    start: Box::new(scene.snapshot()),
                    scene: Box::new(scene),
                    robot,
                }
            }
        };
        let kinematics = KinematicTree::new(&model);
        let lo: Vec<f64> = (0..3)
            .map(|k| REACH_GOAL_CENTRE[k] - REACH_GOAL_HALF[k])
            .collect();
        let hi: Vec<f64> = (0..3)
            .map(|k| REACH_GOAL_CENTRE[k] + REACH_GOAL_HALF[k])
            .collect();
        // As panda-gym: ±10 for the end effector's position and velocity.
        let mut obs_low = vec![-10.0; 6];
        let mut obs_high = vec![10.0; 6];
        obs_low.extend(&lo);
        obs_high.extend(&hi);
        let mut env = PandaReach {
            ik: DampedPoseIk::new(&model, model.end_effector()),
            mask,
            frames: kinematics.frames_buffer(),
            jacobian: Jacobian::zeros(model.dof()),
            kinematics,
            model,
            arm,
            action_space: BoxSpace::uniform(3, -1.0, 1.0),
            observation_space: BoxSpace::new(obs_low, obs_high),
            rng: ChaCha8Rng::seed_from_u64(0),
            goal: REACH_GOAL_CENTRE,
            ee: [0.0; 3],
            ee_velocity: [0.0; 3],
            neutral: rest,
            ready: false,
            timestep,
            frame_skip,
            terminate_on_success: config.terminate_on_success,
            render_mode: config.render_mode,
            camera: Camera {
                // Beside and above the goal box, looking at it (the robot's base frame).
                eye: [1.25, -0.85, 0.65],
                target: [0.45, 0.0, 0.2],
                width: config.width,
                height: config.height,
                ..Camera::default()
            },
        };
        env.read_state()?;
        Ok(env)
    }

    /// Joint positions of the arm.
    /// What the env shows, in the robot's base frame (the view's origin is the base in
    /// panda-gym's world): the arm, the goal as a sphere of the success distance, the end
    /// effector.
    fn current_view(&mut self) -> Result<View<'_>, EnvError> {
        let q = self.positions()?;
        self.kinematics.forward(&q, &mut self.frames)?;
        let goal = [0, 1, 2].map(|k| self.goal[k] - REACH_BASE[k]);
        let mut view = arm_view(&self.model, &self.frames, q, self.ee);
        view.push(
            "goal",
            Primitive::at(
                praxis_robot::Geometry::Sphere {
                    radius: SUCCESS_DISTANCE,
                },
                goal,
                TARGET_COLOR,
            ),
        );
        Ok(view)
    }

    fn positions(&self) -> Result<Vec<f64>, EnvError> {
        Ok(match &self.arm {
            Arm::Articulated { arm, .. } => arm.positions().to_vec(),
            Arm::Rapier { scene, robot, .. } => scene.robot(*robot)?.full_positions(),
        })
    }

    /// End-effector position and velocity, in the world frame.
    fn read_state(&mut self) -> Result<(), EnvError> {
        let ee = self.model.end_effector();
        let (p, v) = match &self.arm {
            Arm::Articulated { arm, .. } => ee_state(
                &self.kinematics,
                &mut self.frames,
                &mut self.jacobian,
                arm,
                ee,
            )?,
            Arm::Rapier { scene, robot, .. } => scene
                .robot(*robot)?
                .link_point_state(scene.world(), ee, [0.0; 3])
                .unwrap_or(([0.0; 3], [0.0; 3])),
        };
        self.ee = [0, 1, 2].map(|k| p[k] + REACH_BASE[k]);
        self.ee_velocity = v;
        Ok(())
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

    /// The joint targets for a clipped action: PyBullet's pose IK of the displaced end
    /// effector (only the enabled joints move), the fingers closed.
    fn joint_targets(&mut self, a: &[f64]) -> Result<Vec<f64>, EnvError> {
        let q = self.positions()?;
        let ik = ee_action_targets(&mut self.ik, &q, self.ee, a, &self.mask)?;
        Ok((0..q.len())
            .map(|i| {
                if i >= 7 {
                    0.0
                } else if self.mask.is_enabled(i) {
                    ik[i]
                } else {
                    self.neutral[i]
                }
            })
            .collect())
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
        match &mut self.arm {
            Arm::Articulated { arm, .. } => {
                // At rest in the neutral pose.
                let zero = vec![0.0; self.neutral.len()];
                arm.set_state(&self.neutral, &zero)?;
            }
            Arm::Rapier { scene, start, .. } => scene.restore(start),
        }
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
        self.read_state()?;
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
        let targets = self.joint_targets(&a)?;
        let mut energy = 0.0;
        match &mut self.arm {
            Arm::Articulated { arm, motors, .. } => {
                for _ in 0..self.frame_skip {
                    energy += arm.step(&targets, motors)?;
                }
            }
            Arm::Rapier { scene, robot, .. } => {
                scene.robot_mut(*robot)?.set_targets(&targets)?;
                for _ in 0..self.frame_skip {
                    scene.step()?;
                    energy += scene.robot(*robot)?.state().step_energy_abs;
                }
            }
        }
        self.read_state()?;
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
            render_fps: 1.0 / (self.timestep * self.frame_skip as f64),
        }
    }
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        if self.render_mode == RenderMode::None {
            return Ok(None);
        }
        let camera = self.camera;
        Ok(Some(render(&camera, &self.current_view()?.primitives())))
    }
    fn view(&mut self) -> Result<Option<View<'_>>, EnvError> {
        self.current_view().map(Some)
    }
    fn id(&self) -> &str {
        "PandaReach-v0"
    }
}
