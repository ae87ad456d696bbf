//! [`PandaTask`]: panda-gym's `RobotTaskEnv` for its six tasks — the Panda (its base at
//! (−0.6, 0, 0)), the task's table and objects in one [`ObjectWorld`], goal-conditioned
//! observations and rewards — registered as
//! `Panda{Reach,Push,Slide,PickAndPlace,Stack,Flip}{,Joints}{,Dense}-v3`.
//!
//! One step as panda-gym's: the action (end-effector displacement 0.05·a with the target's
//! z kept ≥ 0 and PyBullet's pose IK with the gripper down, or joint displacements
//! 0.05·a of the seven arm joints; then, where the gripper is free, the fingers' width
//! changed by 0.2·a of the last entry, each finger's target half of it; where it is
//! blocked — Reach, Push, Slide — the fingers' targets 0), then 20 physics steps of 2 ms
//! of PyBullet's motors with the robot, the objects and the table solved together. The
//! observation's `observation` is the end effector's position and velocity (as PyBullet
//! reports them), the fingers' width where the gripper is free, then per object its
//! position, orientation (PyBullet's Euler angles; Flip: the quaternion x, y, z, w), linear
//! and angular velocity; `achieved_goal` is the end effector's (Reach), the object's (the
//! two objects' for Stack) position or Flip's object's quaternion; `desired_goal` the goal.
//! The reward is −[d > threshold] (sparse) or −d (dense), d the goal distance (Flip:
//! 1 − ⟨q, q*⟩²); success (`info["is_success"]`) is d < threshold and terminates the
//! episode; the registry's time limit is 50 steps (Stack 100). An object pushed off the
//! table falls onto panda-gym's floor 0.4 m below and the episode goes on, as in panda-gym.

use nalgebra::{UnitQuaternion, Vector3};
use praxis_robot::{DampedPoseIk, DofMask, Frame, Jacobian, KinematicTree, RobotModel, bundled};
use praxis_sim::{
    Material, ObjectBuilder, ObjectHandle, ObjectWorld, ObjectWorldSettings, VelocityMotors,
    WorldRobot,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::arm::{
    FINGER_CONTACT, REACH_MOTOR_FORCES, ee_action_targets, ee_state, panda_gym_arm_on,
};
use super::task::{GoalKind, TaskKind, uniform};
use crate::config_value::field;
use crate::env::check_action;
use crate::render::{Camera, Primitive, View, render};
use crate::tasks::panda_reach::{REACH_ACTION_SCALE, REACH_BASE, REACH_NEUTRAL};
use crate::{
    BoxSpace, DictSpace, Env, EnvError, GoalEnv, Info, Metadata, RenderMode, ResetOptions,
    RgbImage, Step,
};

/// How the agent moves the arm (the ids' `Joints` suffix).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// End-effector displacements through IK (3 actions, + 1 for a free gripper).
    EndEffector,
    /// Joint displacements of the seven arm joints (7 actions, + 1 for a free gripper).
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
    /// Success threshold (key `distance_threshold`; panda-gym's: 0.05 m, Stack 0.1, Flip
    /// 0.2 of its angle distance); unset, the task's own.
    #[serde(deserialize_with = "field::positive_opt")]
    pub distance_threshold: Option<f64>,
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
            distance_threshold: None,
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
/// The largest change of the fingers' width per step (m; `robots/panda.py`: `action[-1] * 0.2`).
pub const FINGER_ACTION_SCALE: f64 = 0.2;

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
    objects: Vec<ObjectHandle>,
    motors: VelocityMotors,
    neutral: Vec<f64>,
    action_space: BoxSpace,
    observation_space: BoxSpace,
    dict: DictSpace,
    rng: ChaCha8Rng,
    goal: Vec<f64>,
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

/// The task, control and reward of a panda-gym id (`PandaPickAndPlaceJointsDense-v3` …).
pub fn parse_task_id(id: &str) -> Option<(TaskKind, Control, RewardType)> {
    let rest = id.strip_prefix("Panda")?.strip_suffix("-v3")?;
    let (rest, reward) = match rest.strip_suffix("Dense") {
        Some(r) => (r, RewardType::Dense),
        None => (rest, RewardType::Sparse),
    };
    let (rest, control) = match rest.strip_suffix("Joints") {
        Some(r) => (r, Control::Joints),
        None => (rest, Control::EndEffector),
    };
    Some((TaskKind::from_name(rest)?, control, reward))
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
        let neutral = REACH_NEUTRAL.to_vec();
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
        // Placed apart until the first reset places them.
        let mut objects = Vec::new();
        for (i, (name, b)) in kind.objects().into_iter().enumerate() {
            let (lo, _) = kind.object_range(i);
            let o = b
                .name(name)
                .translation(0.5 * i as f64, 0.0, lo[2])
                .build()?;
            objects.push(world.insert(o));
        }
        world.set_robot(robot)?;
        let n_act = usize::from(!kind.gripper_blocked())
            + match control {
                Control::EndEffector => 3,
                Control::Joints => 7,
            };
        let n_obs = kind.observation_dim();
        let bounded = |n| BoxSpace::uniform(n, -OBS_BOUND, OBS_BOUND);
        let goal_dim = kind.goal_kind().dim();
        let dict = DictSpace::new(vec![
            ("observation".into(), bounded(n_obs)),
            ("achieved_goal".into(), bounded(goal_dim)),
            ("desired_goal".into(), bounded(goal_dim)),
        ]);
        let kinematics = KinematicTree::new(&model);
        let mut env = PandaTask {
            id: task_id(kind, control, reward),
            kind,
            control,
            reward,
            threshold: config
                .distance_threshold
                .unwrap_or(kind.distance_threshold()),
            mask: DofMask::from_names(&model, &bundled::PANDA_ARM)?,
            ik: DampedPoseIk::new(&model, model.end_effector()),
            frames: kinematics.frames_buffer(),
            jacobian: Jacobian::zeros(model.dof()),
            kinematics,
            model,
            world,
            objects,
            motors: VelocityMotors::bullet(REACH_MOTOR_FORCES.to_vec()),
            neutral,
            action_space: BoxSpace::uniform(n_act, -1.0, 1.0),
            observation_space: dict.flat(),
            dict,
            rng: ChaCha8Rng::seed_from_u64(0),
            goal: vec![0.0; goal_dim],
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

    /// The task.
    pub fn kind(&self) -> TaskKind {
        self.kind
    }

    /// The world: the robot, the table, the floor and the objects.
    pub fn world(&self) -> &ObjectWorld {
        &self.world
    }

    /// The handles of the task's objects in [`PandaTask::world`] (Stack: `object1`,
    /// `object2`).
    pub fn objects(&self) -> &[ObjectHandle] {
        &self.objects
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

    /// What the env shows, in the robot's base frame (the view's origin is the base in
    /// panda-gym's world): the arm, the table (`table`), the objects (`object/i`), their goals as translucent
    /// markers (`goal/i`; Reach's goal `goal`), the end effector.
    fn current_view(&mut self) -> Result<View<'_>, EnvError> {
        let q = self.positions();
        self.kinematics.forward(&q, &mut self.frames)?;
        // Drawn in the robot's base frame: the arm, the objects, their goals as markers.
        let base = Vector3::from(REACH_BASE);
        let local = |p: &[f64]| [0, 1, 2].map(|k| p[k] - REACH_BASE[k]);
        let mut scene = super::arm::arm_view(&self.model, &self.frames, q, self.ee);
        // The table's top drawn 1 mm above z = 0, where the ray caster's floor is.
        let (half_extents, mut centre) = self.kind.table();
        centre.z += 0.001;
        scene.push(
            "table",
            Primitive::at(
                praxis_robot::Geometry::Box { half_extents },
                local(centre.as_slice()),
                TABLE_COLOR,
            ),
        );
        if self.objects.is_empty() {
            scene.push(
                "goal",
                Primitive::ghost(
                    praxis_sim::ObjectShape::Sphere { radius: 0.02 },
                    local(&self.goal),
                    GOAL_COLOR[0],
                ),
            );
        }
        for (i, &h) in self.objects.iter().enumerate() {
            let o = self.world.object(h)?;
            let colour = i.min(OBJECT_COLOR.len() - 1);
            scene.push(
                format!("object/{i}"),
                Primitive::object(o, -base, OBJECT_COLOR[colour]),
            );
            let mut ghost = if self.kind.goal_kind() == GoalKind::Orientation {
                // Flip's goal: the cube turned to the goal, 4 cm above the table's middle
                // (panda-gym's `target` at (0, 0, 0.06)).
                let g = &self.goal;
                let mut p = Primitive::ghost(
                    o.shape(),
                    local(&[0.0, 0.0, 1.5 * super::task::CUBE]),
                    GOAL_COLOR[colour],
                );
                p.pose.rotation = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    g[3], g[0], g[1], g[2],
                ))
                .to_rotation_matrix()
                .into_inner();
                p
            } else {
                Primitive::ghost(
                    o.shape(),
                    local(&self.goal[3 * i..3 * i + 3]),
                    GOAL_COLOR[colour],
                )
            };
            ghost.color[3] = GOAL_COLOR[colour][3];
            scene.push(format!("goal/{i}"), ghost);
        }
        Ok(scene)
    }

    fn positions(&self) -> Vec<f64> {
        self.world
            .robot()
            .map_or_else(|| self.neutral.clone(), |r| r.arm().positions().to_vec())
    }

    /// The distance between the fingers (m): the sum of the two finger joints.
    fn fingers_width(&self) -> f64 {
        let q = self
            .world
            .robot()
            .map_or(&self.neutral[..], |r| r.arm().positions());
        q[7] + q[8]
    }

    /// The achieved goal: the end effector (Reach), the objects' centres, or Flip's
    /// object's quaternion (x, y, z, w).
    fn achieved(&self) -> Result<Vec<f64>, EnvError> {
        if self.objects.is_empty() {
            return Ok(self.ee.to_vec());
        }
        let mut a = Vec::with_capacity(self.goal.len());
        for &h in &self.objects {
            let o = self.world.object(h)?;
            if self.kind.goal_kind() == GoalKind::Orientation {
                let q = o.pose().rotation;
                a.extend([q.i, q.j, q.k, q.w]);
            } else {
                a.extend(o.position().iter());
            }
        }
        Ok(a)
    }

    fn obs(&self) -> Result<Vec<f64>, EnvError> {
        let mut o = Vec::with_capacity(self.observation_space.dim());
        o.extend(self.ee);
        o.extend(self.ee_velocity);
        if !self.kind.gripper_blocked() {
            o.push(self.fingers_width());
        }
        for &h in &self.objects {
            let b = self.world.object(h)?;
            let r = b.pose().rotation;
            o.extend(b.position().iter());
            if self.kind.quaternion_observation() {
                o.extend([r.i, r.j, r.k, r.w]);
            } else {
                let (roll, pitch, yaw) = r.euler_angles();
                o.extend([roll, pitch, yaw]);
            }
            o.extend(b.linear_velocity().iter());
            o.extend(b.angular_velocity().iter());
        }
        o.extend(self.achieved()?);
        o.extend(&self.goal);
        Ok(o)
    }

    fn info(&self, achieved: &[f64], energy: f64) -> Info {
        let d = self.kind.goal_kind().distance(achieved, &self.goal);
        let mut info = Info::new();
        info.number("distance", d)
            .number("energy", energy)
            .flag("is_success", d < self.threshold);
        info
    }

    fn bad_option(&self, option: &'static str, why: String) -> EnvError {
        EnvError::BadResetOption {
            env: self.id.clone(),
            option,
            why,
        }
    }

    /// A position from the options, checked against its range, or drawn uniformly in it.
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
                    return Err(self.bad_option(
                        option,
                        format!("{p:?} is outside the range {lo:?} to {hi:?}"),
                    ));
                }
                Ok(p)
            }
            None => Ok(uniform(&mut self.rng, lo, hi)),
        }
    }

    /// The goal: from the options (`target`: the goal's point, Stack's bottom one;
    /// `goal_quaternion`: Flip's), checked, or drawn as panda-gym draws it.
    fn reset_goal(&mut self, options: &ResetOptions) -> Result<Vec<f64>, EnvError> {
        let orientation = self.kind.goal_kind() == GoalKind::Orientation;
        if options.target.is_some() && orientation {
            return Err(self.bad_option(
                "target",
                "Flip's goal is an orientation: give goal_quaternion (x, y, z, w)".into(),
            ));
        }
        if options.goal_quaternion.is_some() && !orientation {
            return Err(self.bad_option(
                "goal_quaternion",
                "only Flip's goal is an orientation (the others take target)".into(),
            ));
        }
        if let Some(q) = options.goal_quaternion {
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(q.iter().all(|x| x.is_finite()) && (norm - 1.0).abs() < 1e-6) {
                return Err(self.bad_option(
                    "goal_quaternion",
                    format!("{q:?} is not a unit quaternion (x, y, z, w): its norm is {norm}"),
                ));
            }
            return Ok(q.to_vec());
        }
        match (options.target, self.kind.goal_range()) {
            (Some(t), Some(range)) => {
                let p = self.place("target", Some(t), range)?;
                Ok(self.kind.goal_of_point(p))
            }
            _ => Ok(self.kind.sample_goal(&mut self.rng)),
        }
    }

    /// The joint targets of a clipped action: the arm's from the action, the fingers'
    /// half the width asked for, or 0 where the gripper is blocked.
    fn joint_targets(&mut self, a: &[f64]) -> Result<Vec<f64>, EnvError> {
        let q = self.positions();
        let mut target = match self.control {
            Control::EndEffector => ee_action_targets(&mut self.ik, &q, self.ee, a, &self.mask)?,
            Control::Joints => {
                let mut t = q.clone();
                for (k, x) in a.iter().take(7).enumerate() {
                    t[k] += REACH_ACTION_SCALE * x;
                }
                t
            }
        };
        let half_width = if self.kind.gripper_blocked() {
            0.0
        } else {
            let last = a[a.len() - 1];
            (q[7] + q[8] + FINGER_ACTION_SCALE * last) / 2.0
        };
        target[7] = half_width;
        target[8] = half_width;
        Ok(target)
    }
}

impl GoalEnv for PandaTask {
    fn observation_dict(&self) -> &DictSpace {
        &self.dict
    }
    fn compute_reward(&self, achieved: &[f64], desired: &[f64], _info: &Info) -> f64 {
        let d = self.kind.goal_kind().distance(achieved, desired);
        match self.reward {
            RewardType::Sparse => -f64::from(u8::from(d > self.threshold)),
            // A float32, as panda-gym's `-d.astype(np.float32)`.
            RewardType::Dense => -f64::from(d as f32),
        }
    }
    fn compute_terminated(&self, achieved: &[f64], desired: &[f64], _info: &Info) -> bool {
        self.kind.goal_kind().distance(achieved, desired) < self.threshold
    }
    fn start_options(&self, first: &[f64]) -> Option<ResetOptions> {
        // The robot starts at its neutral pose and the objects at rest, unturned: the goal
        // and the objects' places are the whole start.
        if first.len() != self.observation_space.dim() {
            return None;
        }
        let g = self.goal.len();
        let desired = &first[first.len() - g..];
        let achieved = &first[first.len() - 2 * g..first.len() - g];
        let point = |p: &[f64], (lo, hi): ([f64; 3], [f64; 3])| -> [f64; 3] {
            [0, 1, 2].map(|k| p[k].clamp(lo[k], hi[k]))
        };
        let mut o = ResetOptions::default();
        match self.kind {
            TaskKind::Flip => {
                let q = [desired[0], desired[1], desired[2], desired[3]];
                o.goal_quaternion = Some(q);
                // After the end effector (3), its velocity (3) and the fingers' width (1).
                o.object = Some(point(&first[7..10], self.kind.object_range(0)));
            }
            kind => {
                o.target = kind.goal_range().map(|r| point(desired, r));
                for i in 0..self.objects.len() {
                    let p = Some(point(&achieved[3 * i..3 * i + 3], kind.object_range(i)));
                    if i == 0 {
                        o.object = p;
                    } else {
                        o.object2 = p;
                    }
                }
            }
        }
        Some(o)
    }
}

impl Env for PandaTask {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        if options.initial_joints.is_some() || options.initial_velocities.is_some() {
            return Err(self.bad_option(
                "initial_joints",
                "the panda-gym tasks start from the neutral pose (options: target, object, \
                 object2, goal_quaternion)"
                    .into(),
            ));
        }
        if options.object.is_some() && self.objects.is_empty() {
            return Err(self.bad_option("object", "this task has no object".into()));
        }
        if options.object2.is_some() && self.objects.len() < 2 {
            return Err(self.bad_option(
                "object2",
                "this task has no second object (Stack has)".into(),
            ));
        }
        if let Some(s) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(s);
        }
        // As panda-gym: the robot to its neutral pose, then the goal, then the objects.
        let zero = vec![0.0; self.neutral.len()];
        if let Some(r) = self.world.robot_mut() {
            r.arm_mut().set_state(&self.neutral, &zero)?;
        }
        self.goal = self.reset_goal(options)?;
        for i in 0..self.objects.len() {
            let (given, option) = if i == 0 {
                (options.object, "object")
            } else {
                (options.object2, "object2")
            };
            let p = self.place(option, given, self.kind.object_range(i))?;
            self.world.set_pose(
                self.objects[i],
                Vector3::from(p),
                UnitQuaternion::identity(),
            )?;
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
        let camera = self.camera;
        Ok(Some(render(&camera, &self.current_view()?.primitives())))
    }
    fn view(&mut self) -> Result<Option<View<'_>>, EnvError> {
        self.current_view().map(Some)
    }
    fn id(&self) -> &str {
        &self.id
    }
    fn goal(&self) -> Option<&dyn GoalEnv> {
        Some(self)
    }
}

/// panda-gym's colours: the object green (0.1, 0.9, 0.1); Stack's `object1` blue
/// (0.1, 0.1, 0.9) and `object2` green.
const OBJECT_COLOR: [[f32; 4]; 2] = [[0.1, 0.9, 0.1, 1.0], [0.1, 0.1, 0.9, 1.0]];

/// The table's colour: a light warm grey, unlike the floor, the arm and the objects.
const TABLE_COLOR: [f32; 4] = [0.78, 0.74, 0.68, 1.0];

/// The objects' goals in the objects' colours, translucent (alpha 0.3 in panda-gym; 0.45
/// here, to stay visible on the table).
const GOAL_COLOR: [[f32; 4]; 2] = [[0.1, 0.9, 0.1, 0.45], [0.1, 0.1, 0.9, 0.45]];
