//! `PandaReach-v0`: panda-gym's PandaReachDense-v3 on praxis's physics, so PPO can be
//! compared with Stable-Baselines3 on the same task.
//!
//! As panda-gym: the goal is drawn uniformly in a box 0.6 m in front of the base
//! (x ∈ 0.6 ± 0.15, y ∈ ±0.15, z ∈ [0, 0.3]); the action a ∈ [−1, 1]³ moves the end-effector
//! target by 0.05·a (IK of the 7 arm joints, here praxis's damped-least-squares solver from
//! the current pose) and the position controller runs 0.04 s; the reward is −d, success is
//! d < 5 cm (`info["is_success"]`); episodes never terminate, the registry's time limit is 50
//! steps; the observation is (end-effector position, its velocity, the goal). The arm starts
//! at panda-gym's neutral pose (0, 0.41, 0, −1.85, 0, 2.26, 0.79) with the gripper closed.

use nalgebra::Vector3;
use nalgebra::{Matrix3, Point3};
use praxis_robot::{DofMask, Frame, Jacobian, KinematicTree, RobotModel, bundled};
use praxis_sim::{
    ControlMode, JointController, RobotHandle, Scene, SceneSnapshot, SimRobotBuilder, WorldBuilder,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::env::check_action;
use crate::{BoxSpace, Env, EnvError, Info, Metadata, RenderMode, ResetOptions, Step};

/// panda-gym's neutral pose of the arm joints.
pub const REACH_NEUTRAL: [f64; 7] = [0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79];
/// Centre of the goal box (m, in the base frame).
pub const REACH_GOAL_CENTRE: [f64; 3] = [0.6, 0.0, 0.15];
/// Half extents of the goal box (m).
pub const REACH_GOAL_HALF: [f64; 3] = [0.15, 0.15, 0.15];
/// End-effector displacement per unit action (m).
pub const REACH_ACTION_SCALE: f64 = 0.05;

/// The reach task; see the module documentation.
pub struct PandaReach {
    model: RobotModel,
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
    /// The commanded joint targets (the differential IK integrates on these, so holding
    /// still does not accumulate the controller's tracking error).
    q_cmd: Vec<f64>,
    ready: bool,
    frame_skip: usize,
}

impl std::fmt::Debug for PandaReach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PandaReach")
            .field("goal", &self.goal)
            .finish_non_exhaustive()
    }
}

impl PandaReach {
    /// The task on the bundled Panda: 1/250 s physics steps, 10 per env step (0.04 s).
    pub fn new() -> Result<PandaReach, EnvError> {
        let mut model = bundled::panda();
        let mask = DofMask::from_names(&model, &bundled::PANDA_ARM)?;
        let mut rest = model.rest_pose().to_vec();
        rest[..7].copy_from_slice(&REACH_NEUTRAL);
        rest[7] = 0.0;
        rest[8] = 0.0;
        model.set_rest_pose(&rest)?;
        // Two controller updates per 1/250 s step: the stiff loop oscillates at one.
        let world = WorldBuilder::new()
            .timestep(1.0 / 250.0)
            .substeps(2)
            .build()?;
        let mut scene = Scene::new(world);
        let robot = scene.add_robot(
            SimRobotBuilder::new(&model)
                .dof_mask(mask.clone())
                // Stiffer than the default so the arm follows each IK target within the
                // 0.04 s step, as PyBullet's position motors do in panda-gym.
                .controller(JointController {
                    mode: ControlMode::Position,
                    position_gain: 40.0,
                    bandwidth: 60.0,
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
            frame_skip: 10,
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

    fn info(&self) -> Info {
        let d = self.distance();
        let mut info = Info::new();
        info.number("distance", d)
            .number("reward_distance", -d)
            .flag("is_success", d < 0.05);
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
        Ok((self.obs(), self.info()))
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        check_action(&self.action_space, action)?;
        if !self.ready {
            return Err(EnvError::NeedsReset {
                when: "before reset()",
            });
        }
        let a = self.action_space.clip(action);
        // Differential IK on the commanded pose: Δq = Jᵀ(JJᵀ + λ²I)⁻¹ Δx, the least joint
        // motion that moves the end effector by the commanded displacement (no null-space
        // drift when the action is zero).
        let ee = self.model.end_effector();
        let tip = self.kinematics.jacobian(
            &self.q_cmd,
            ee,
            &Point3::origin(),
            &mut self.frames,
            &mut self.jacobian,
        )?;
        let mut dx = Vector3::new(
            REACH_ACTION_SCALE * a[0],
            REACH_ACTION_SCALE * a[1],
            REACH_ACTION_SCALE * a[2],
        );
        dx.z = dx.z.max(-tip.translation.z);
        let cols: Vec<Vector3<f64>> = (0..7).map(|i| self.jacobian.linear(i)).collect();
        let mut jjt = Matrix3::from_diagonal_element(1e-4);
        for c in &cols {
            jjt += c * c.transpose();
        }
        let y = jjt.try_inverse().map_or(Vector3::zeros(), |inv| inv * dx);
        for (i, c) in cols.iter().enumerate() {
            let (lo, hi) = self.model.sampling_range(i);
            self.q_cmd[i] = (self.q_cmd[i] + c.dot(&y)).clamp(lo, hi);
        }
        let q = self.q_cmd.clone();
        self.scene.robot_mut(self.robot)?.set_targets(&q[..7])?;
        for _ in 0..self.frame_skip {
            self.scene.step()?;
        }
        self.read_state();
        let info = self.info();
        Ok(Step {
            obs: self.obs(),
            reward: -self.distance(),
            terminated: false,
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
            render_modes: vec![RenderMode::None],
            render_fps: 25.0,
        }
    }
    fn id(&self) -> &str {
        "PandaReach-v0"
    }
}
