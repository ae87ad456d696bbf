//! [`PandaTask`]: panda-gym's `RobotTaskEnv` for Reach, Push and Slide — the Panda (its
//! base at (−0.6, 0, 0), gripper blocked), the task's table and object in one
//! [`ObjectWorld`], goal-conditioned observations and rewards — registered as
//! `Panda{Reach,Push,Slide}{,Joints}{,Dense}-v3`.
//!
//! One step as panda-gym's: the action (end-effector displacement 0.05·a with the target's
//! z kept ≥ 0 and PyBullet's pose IK with the gripper down, or joint displacements
//! 0.05·a of the seven arm joints), the fingers' targets 0, then 20 physics steps of 2 ms
//! of PyBullet's motors with the robot, the object and the table solved together. The
//! observation's `observation` is the end effector's position and velocity (as PyBullet
//! reports them), then for Push and Slide the object's position, orientation (PyBullet's
//! Euler angles), linear and angular velocity; `achieved_goal` is the end effector's
//! (Reach) or the object's position; `desired_goal` the goal. The reward is −[d > 0.05]
//! (sparse) or −d (dense); success (`info["is_success"]`) is d < 0.05 and terminates the
//! episode; the registry's time limit is 50 steps. An object pushed off the table falls
//! onto panda-gym's floor 0.4 m below and the episode goes on, as in panda-gym.

use nalgebra::{UnitQuaternion, Vector3};
use praxis_robot::{DampedPoseIk, DofMask, Frame, Jacobian, KinematicTree, RobotModel, bundled};
use praxis_sim::{
    Material, ObjectBuilder, ObjectHandle, ObjectWorld, ObjectWorldSettings, VelocityMotors,
    WorldRobot,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::arm::{
    FINGER_CONTACT, REACH_MOTOR_FORCES, ee_action_targets, ee_state, panda_gym_arm_on,
};
use super::task::TaskKind;
use crate::config_value::field;
use crate::env::check_action;
use crate::render::{Camera, Primitive, render};
use crate::tasks::panda_reach::{REACH_ACTION_SCALE, REACH_BASE, REACH_NEUTRAL};
use crate::{
    BoxSpace, DictSpace, Env, EnvError, GoalEnv, Info, Metadata, RenderMode, ResetOptions,
    RgbImage, Step,
};

/// How the agent moves the arm (the ids' `Joints` suffix).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// End-effector displacements through IK (3 actions).
    EndEffector,
    /// Joint displacements of the seven arm joints (7 actions).
    Joints,
}

/// The reward (the ids' `Dense` suffix).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RewardType {
    /// −1 until the goal is within the threshold, then 0.
    Sparse,
    /// −d.
    Dense,
}

/// The settings of the panda-gym tasks (the task, control and reward come with the id).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PandaTaskConfig {
    /// Success distance (m; key `distance_threshold`, panda-gym's 0.05).
    #[serde(deserialize_with = "field::positive")]
    pub distance_threshold: f64,
    /// `none` or `rgb_array` (key `render_mode`).
    pub render_mode: RenderMode,
    /// Rendered image width (key `width`).
    #[serde(deserialize_with = "field::image_size")]
    pub width: usize,
    /// Rendered image height (key `height`).
    #[serde(deserialize_with = "field::image_size")]
    pub height: usize,
}

impl Default for PandaTaskConfig {
    fn default() -> Self {
        PandaTaskConfig {
            distance_threshold: 0.05,
            render_mode: RenderMode::None,
            width: 480,
            height: 320,
        }
    }
}

/// Physics timestep and physics steps per env step (panda-gym: 1/500 s, 20).
const TIMESTEP: f64 = 0.002;
const FRAME_SKIP: usize = 20;
/// The bounds of every observation entry (panda-gym: ±10).
const OBS_BOUND: f64 = 10.0;

/// One panda-gym task; see the module documentation.
pub struct PandaTask {
    id: String,
    kind: TaskKind,
    control: Control,
    reward: RewardType,
    threshold: f64,
    model: RobotModel,
    mask: DofMask,
    ik: DampedPoseIk,
    kinematics: KinematicTree,
    frames: Vec<Frame>,
    jacobian: Jacobian,
    world: ObjectWorld,
    object: Option<ObjectHandle>,
    motors: VelocityMotors,
    neutral: Vec<f64>,
    action_space: BoxSpace,
    observation_space: BoxSpace,
    dict: DictSpace,
    rng: ChaCha8Rng,
    goal: [f64; 3],
    ee: [f64; 3],
    ee_velocity: [f64; 3],
    ready: bool,
    render_mode: RenderMode,
    camera: Camera,
}

impl std::fmt::Debug for PandaTask {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PandaTask")
            .field("id", &self.id)
            .field("goal", &self.goal)
            .finish_non_exhaustive()
    }
}

/// The id of a task, control and reward: panda-gym's `Panda{task}{Joints}{Dense}-v3`.
pub fn task_id(kind: TaskKind, control: Control, reward: RewardType) -> String {
    format!(
        "Panda{}{}{}-v3",
        kind.name(),
        if control == Control::Joints {
            "Joints"
        } else {
            ""
        },
        if reward == RewardType::Dense {
            "Dense"
        } else {
            ""
        },
    )
}

impl PandaTask {
    /// The task with these settings.
    pub fn new(
        kind: TaskKind,
        control: Control,
        reward: RewardType,
        config: PandaTaskConfig,
    ) -> Result<PandaTask, EnvError> {
        let mut model = bundled::panda_gym();
        let mut neutral = model.rest_pose().to_vec();
        neutral[..7].copy_from_slice(&REACH_NEUTRAL);
        neutral[7] = 0.0;
        neutral[8] = 0.0;
        model.set_rest_pose(&neutral)?;
        let mut arm = panda_gym_arm_on(&model, TIMESTEP, &kind.table_top(), REACH_BASE)?;
        arm.set_state(&neutral, &vec![0.0; neutral.len()])?;
        // panda-gym's fingers: lateral friction 1.0, spinning friction 0.001
        // (`Panda.__init__`), and the URDF's contact stiffness and damping.
        let (stiffness, damping, _) = FINGER_CONTACT;
        let finger = Material {
            lateral_friction: 1.0,
            spinning_friction: 0.001,
            ..Material::default()
        };
        let mut robot = WorldRobot::new(arm, &model, Vector3::from(REACH_BASE))?;
        for name in ["panda_leftfinger", "panda_rightfinger"] {
            robot = robot
                .link_material(name, finger)?
                .link_compliance(name, stiffness, damping)?;
        }
        let mut world = ObjectWorld::new(ObjectWorldSettings::default())?;
        // `create_plane(z_offset=-0.4)`: a 6 × 6 m box 2 cm thick, its top at z = −0.4.
        world.insert(
            ObjectBuilder::cuboid(Vector3::new(3.0, 3.0, 0.01))
                .name("plane")
                .translation(0.0, 0.0, -0.41)
                .build()?,
        );
        let (half, centre) = kind.table();
        world.insert(
            ObjectBuilder::cuboid(half)
                .name("table")
                .translation(centre.x, centre.y, centre.z)
                .build()?,
        );
        let object = match kind.object() {
            Some(b) => {
                let (lo, _) = kind.object_range().unwrap_or(([0.0; 3], [0.0; 3]));
                let o = b.name("object").translation(0.0, 0.0, lo[2]).build()?;
                Some(world.insert(o))
            }
            None => None,
        };
        world.set_robot(robot)?;
        let n_act = match control {
            Control::EndEffector => 3,
            Control::Joints => 7,
        };
        let n_obs = if object.is_some() { 18 } else { 6 };
        let bounded = |n| BoxSpace::uniform(n, -OBS_BOUND, OBS_BOUND);
        let dict = DictSpace::new(vec![
            ("observation".into(), bounded(n_obs)),
            ("achieved_goal".into(), bounded(3)),
            ("desired_goal".into(), bounded(3)),
        ]);
        let kinematics = KinematicTree::new(&model);
        let mut env = PandaTask {
            id: task_id(kind, control, reward),
            kind,
            control,
            reward,
            threshold: config.distance_threshold,
            mask: DofMask::from_names(&model, &bundled::PANDA_ARM)?,
            ik: DampedPoseIk::new(&model, model.end_effector()),
            frames: kinematics.frames_buffer(),
            jacobian: Jacobian::zeros(model.dof()),
            kinematics,
            model,
            world,
            object,
            motors: VelocityMotors::bullet(REACH_MOTOR_FORCES.to_vec()),
            neutral,
            action_space: BoxSpace::uniform(n_act, -1.0, 1.0),
            observation_space: dict.flat(),
            dict,
            rng: ChaCha8Rng::seed_from_u64(0),
            goal: [0.0; 3],
            ee: [0.0; 3],
            ee_velocity: [0.0; 3],
            ready: false,
            render_mode: config.render_mode,
            camera: Camera {
                // From the front right and above, looking at the table's middle (the
                // robot's base frame: the world's origin is at x = 0.6).
                eye: [1.4, 0.75, 0.7],
                target: [0.45, 0.0, 0.12],
                width: config.width,
                height: config.height,
                ..Camera::default()
            },
        };
        env.read_state()?;
        Ok(env)
    }

    /// The end effector's position and velocity, in the world frame.
    fn read_state(&mut self) -> Result<(), EnvError> {
        let ee = self.model.end_effector();
        let Some(robot) = self.world.robot() else {
            return Ok(());
        };
        let (p, v) = ee_state(
            &self.kinematics,
            &mut self.frames,
            &mut self.jacobian,
            robot.arm(),
            ee,
        )?;
        self.ee = [0, 1, 2].map(|k| p[k] + REACH_BASE[k]);
        self.ee_velocity = v;
        Ok(())
    }

    fn positions(&self) -> Vec<f64> {
        self.world
            .robot()
            .map_or_else(|| self.neutral.clone(), |r| r.arm().positions().to_vec())
    }

    /// The achieved goal: the end effector (Reach) or the object's centre.
    fn achieved(&self) -> Result<[f64; 3], EnvError> {
        match self.object {
            None => Ok(self.ee),
            Some(h) => {
                let p = self.world.object(h)?.position();
                Ok([p.x, p.y, p.z])
            }
        }
    }

    fn obs(&self) -> Result<Vec<f64>, EnvError> {
        let mut o = self.ee.to_vec();
        o.extend(self.ee_velocity);
        if let Some(h) = self.object {
            let b = self.world.object(h)?;
            let (roll, pitch, yaw) = b.pose().rotation.euler_angles();
            o.extend(b.position().iter());
            o.extend([roll, pitch, yaw]);
            o.extend(b.linear_velocity().iter());
            o.extend(b.angular_velocity().iter());
        }
        o.extend(self.achieved()?);
        o.extend(self.goal);
        Ok(o)
    }

    fn info(&self, achieved: &[f64; 3], energy: f64) -> Info {
        let d = distance(achieved, &self.goal);
        let mut info = Info::new();
        info.number("distance", d)
            .number("energy", energy)
            .flag("is_success", d < self.threshold);
        info
    }

    /// A goal or object position from the options, checked against its range, or drawn
    /// uniformly in it.
    fn place(
        &mut self,
        option: &'static str,
        given: Option<[f64; 3]>,
        (lo, hi): ([f64; 3], [f64; 3]),
    ) -> Result<[f64; 3], EnvError> {
        match given {
            Some(p) => {
                let inside = (0..3)
                    .all(|k| p[k].is_finite() && p[k] >= lo[k] - 1e-9 && p[k] <= hi[k] + 1e-9);
                if !inside {
                    return Err(EnvError::BadResetOption {
                        env: self.id.clone(),
                        option,
                        why: format!("{p:?} is outside the range {lo:?} to {hi:?}"),
                    });
                }
                Ok(p)
            }
            None => Ok([0, 1, 2].map(|k| {
                if hi[k] > lo[k] {
                    self.rng.random_range(lo[k]..hi[k])
                } else {
                    lo[k]
                }
            })),
        }
    }

    /// The joint targets of a clipped action; the fingers' targets 0 (gripper blocked).
    fn joint_targets(&mut self, a: &[f64]) -> Result<Vec<f64>, EnvError> {
        let q = self.positions();
        let mut target = match self.control {
            Control::EndEffector => ee_action_targets(&mut self.ik, &q, self.ee, a, &self.mask)?,
            Control::Joints => {
                let mut t = q.clone();
                for (k, x) in a.iter().enumerate() {
                    t[k] += REACH_ACTION_SCALE * x;
                }
                t
            }
        };
        target[7] = 0.0;
        target[8] = 0.0;
        Ok(target)
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

impl GoalEnv for PandaTask {
    fn observation_dict(&self) -> &DictSpace {
        &self.dict
    }
    fn compute_reward(&self, achieved: &[f64], desired: &[f64], _info: &Info) -> f64 {
        let d = distance(achieved, desired);
        match self.reward {
            RewardType::Sparse => -f64::from(u8::from(d > self.threshold)),
            // A float32, as panda-gym's `-d.astype(np.float32)`.
            RewardType::Dense => -f64::from(d as f32),
        }
    }
    fn compute_terminated(&self, achieved: &[f64], desired: &[f64], _info: &Info) -> bool {
        distance(achieved, desired) < self.threshold
    }
}

impl Env for PandaTask {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        if options.initial_joints.is_some() || options.initial_velocities.is_some() {
            return Err(EnvError::BadResetOption {
                env: self.id.clone(),
                option: "initial_joints",
                why: "the panda-gym tasks start from the neutral pose (options: target, object)"
                    .into(),
            });
        }
        if options.object.is_some() && self.object.is_none() {
            return Err(EnvError::BadResetOption {
                env: self.id.clone(),
                option: "object",
                why: "this task has no object".into(),
            });
        }
        if let Some(s) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(s);
        }
        // As panda-gym: the robot to its neutral pose, then the goal, then the object.
        let zero = vec![0.0; self.neutral.len()];
        if let Some(r) = self.world.robot_mut() {
            r.arm_mut().set_state(&self.neutral, &zero)?;
        }
        self.goal = self.place("target", options.target, self.kind.goal_range())?;
        if let (Some(h), Some(range)) = (self.object, self.kind.object_range()) {
            let p = self.place("object", options.object, range)?;
            self.world
                .set_pose(h, Vector3::from(p), UnitQuaternion::identity())?;
        }
        self.read_state()?;
        self.ready = true;
        let achieved = self.achieved()?;
        Ok((self.obs()?, self.info(&achieved, 0.0)))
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
        for _ in 0..FRAME_SKIP {
            energy += self.world.step_robot(&targets, &self.motors)?;
        }
        self.read_state()?;
        let achieved = self.achieved()?;
        let info = self.info(&achieved, energy);
        let terminated = self.compute_terminated(&achieved, &self.goal, &info);
        // The reward of the goals as observed (float32, the observation's dtype): what
        // `compute_reward` gives for this step's observation, exactly, as HER and SB3's
        // checker expect of a goal env.
        let observed = |g: &[f64]| g.iter().map(|&x| f64::from(x as f32)).collect::<Vec<_>>();
        let reward = self.compute_reward(&observed(&achieved), &observed(&self.goal), &info);
        self.ready = !terminated;
        Ok(Step {
            obs: self.obs()?,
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
        match self.reward {
            RewardType::Sparse => (-1.0, 0.0),
            RewardType::Dense => (f64::NEG_INFINITY, 0.0),
        }
    }
    fn metadata(&self) -> Metadata {
        Metadata {
            render_modes: vec![RenderMode::None, RenderMode::RgbArray],
            render_fps: 1.0 / (TIMESTEP * FRAME_SKIP as f64),
        }
    }
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        if self.render_mode == RenderMode::None {
            return Ok(None);
        }
        let q = self.positions();
        self.kinematics.forward(&q, &mut self.frames)?;
        // Drawn in the robot's base frame: the arm, the object, the goal as a marker.
        let base = Vector3::from(REACH_BASE);
        let goal = [0, 1, 2].map(|k| self.goal[k] - REACH_BASE[k]);
        let mut scene = Primitive::robot_scene(&self.model, &self.frames, None);
        if let Some(h) = self.object {
            let o = self.world.object(h)?;
            scene.push(Primitive::object(o, -base, OBJECT_COLOR));
            scene.push(Primitive::ghost(o.shape(), goal, GOAL_COLOR));
        } else {
            scene.push(Primitive::ghost(
                praxis_sim::ObjectShape::Sphere { radius: 0.02 },
                goal,
                GOAL_COLOR,
            ));
        }
        Ok(Some(render(&self.camera, &scene)))
    }
    fn id(&self) -> &str {
        &self.id
    }
    fn goal(&self) -> Option<&dyn GoalEnv> {
        Some(self)
    }
}

/// panda-gym's colours: the object green (0.1, 0.9, 0.1), its goal the same, translucent
/// (alpha 0.3 in panda-gym; 0.45 here, to stay visible on the checkered floor).
const OBJECT_COLOR: [f32; 4] = [0.1, 0.9, 0.1, 1.0];
const GOAL_COLOR: [f32; 4] = [0.1, 0.9, 0.1, 0.45];
