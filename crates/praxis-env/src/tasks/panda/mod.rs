//! `PandaEnv-v0` and `PandaTargetEnv-v0` (thesis §2.3): the bundled Franka Panda on the
//! ground, driven by joint position or velocity targets; with a target sphere to reach.

use nalgebra::Vector3;
use praxis_robot::{
    CollisionChecker, DofMask, Geometry, InverseDynamics, KinematicTree, ReachableSampler,
    RobotLoader, RobotModel, TARGET_HIGH, TARGET_LOW, bundled,
};
use praxis_sim::{
    ArticulatedRobot, BodyBuilder, BodyHandle, BodyKind, ControlMode, JointController, RobotHandle,
    Scene, SceneSnapshot, SimError, SimRobotBuilder, WorldBuilder,
};

use super::Physics;
use crate::env::check_action;
use crate::mt19937::PythonRandom;
use crate::render::{Camera, Primitive, RobotView, TARGET_COLOR, View, render};
use crate::seeding::splitmix64;
use crate::{BoxSpace, Env, EnvError, Info, Metadata, RenderMode, ResetOptions, RgbImage, Step};

mod config;

pub use self::config::{PandaConfig, Reward, RewardKind, SimMode, TargetMode};

/// What computes a step: the reset-based simulation (FK and the collision check), or the
/// dynamics on one of the two [`Physics`] backends.
enum Backend {
    ResetBased,
    Articulated(Box<Articulated>),
    Rapier(Box<Dynamic>),
}

struct Dynamic {
    scene: Scene,
    robot: RobotHandle,
    rest: SceneSnapshot,
    target_body: BodyHandle,
}

/// The joint-space backend: the arm, its controller, and how many of its steps make one
/// physics timestep (the substeps).
struct Articulated {
    arm: Box<ArticulatedRobot>,
    controller: JointController,
    substeps: usize,
}

/// The Panda environments. `PandaEnv-v0` has no target (observation (θ, τ), Eq 2.3);
/// `PandaTargetEnv-v0` adds the target (Eq 2.5). Episodes terminate when the arm hits the
/// floor or itself (`info["collision"]` names the pair) or the physics blows up
/// (`info["physics_blow_up"]`).
///
/// Every episode starts at the rest pose, at rest, as the thesis's envs do: `PandaEnv-v0`'s
/// reset observation is the same for every seed (the seed drives `PandaTargetEnv-v0`'s
/// target, and the action space's own sampling). For a varied start, pass the reset
/// options `initial_joints` (a full joint vector, e.g. drawn within the joint limits) and,
/// in the dynamic simulation, `initial_velocities`.
pub struct PandaEnv {
    id: String,
    config: PandaConfig,
    /// The config's reward, resolved.
    reward: Reward,
    model: RobotModel,
    mask: DofMask,
    target_mode: TargetMode,
    kinematics: KinematicTree,
    frames: Vec<praxis_robot::Frame>,
    checker: CollisionChecker,
    reachable: ReachableSampler,
    /// Where targets lie: Eq 2.4's box for the Panda, the workspace box for another robot.
    target_box: ([f64; 3], [f64; 3]),
    backend: Backend,
    dynamics: InverseDynamics,
    action_space: BoxSpace,
    /// With `normalize_action`: the action range the normalised actions map onto.
    action_range: Option<BoxSpace>,
    observation_space: BoxSpace,
    /// Full joint vector of the current state.
    q: Vec<f64>,
    /// Observed torques of the enabled joints.
    tau: Vec<f64>,
    target: [f64; 3],
    seed: u64,
    episode: u64,
    ready: bool,
}

impl std::fmt::Debug for PandaEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PandaEnv")
            .field("id", &self.id)
            .field("config", &self.config)
            .finish()
    }
}

impl PandaEnv {
    /// Build the environment registered as `id` from a configuration.
    pub fn new(id: &str, config: PandaConfig) -> Result<PandaEnv, EnvError> {
        let bad = |key: &str, value: &str, why: &str| EnvError::BadConfigValue {
            env: id.to_owned(),
            key: key.to_owned(),
            value: value.to_owned(),
            why: why.to_owned(),
        };
        let panda = matches!(config.robot.as_deref(), None | Some("panda"));
        let mut model = match config.robot.as_deref() {
            Some(spec) if !panda => RobotLoader::new()
                .with_path_list(config.package_path.as_deref().map(std::ffi::OsStr::new))
                .load(spec)
                .map_err(|e| bad("robot", spec, &e.to_string()))?,
            _ => bundled::panda(),
        };
        if let Some(link) = &config.ee_link {
            model
                .set_end_effector(link)
                .map_err(|e| bad("ee_link", link, &e.to_string()))?;
        }
        let mask = match &config.dof {
            Some(names) => DofMask::from_names(&model, names)?,
            None => DofMask::all(&model),
        };
        if mask.count() == 0 {
            return Err(bad("dof", "", "enable at least one joint"));
        }
        if config.sim == SimMode::ResetBased && config.control != ControlMode::Position {
            return Err(bad(
                "sim",
                "reset-based",
                "reset-based simulation needs control=position",
            ));
        }
        let reward = config.resolved_reward(id)?;
        if !config.with_target && !matches!(reward, Reward::Lift { .. }) {
            return Err(bad(
                "reward",
                "distance",
                "PandaEnv has no target: use reward=lift",
            ));
        }
        // The Panda's targets lie in Eq 2.4's box; another robot's in its own workspace.
        let (target_low, target_high) = if panda {
            (TARGET_LOW, TARGET_HIGH)
        } else {
            workspace_box(&model, &mask)?
        };
        let target_mode = config
            .targets
            .unwrap_or(if panda && mask.count() == model.dof() {
                TargetMode::Box
            } else {
                TargetMode::Reachable
            });
        let limits: Vec<_> = mask
            .indices()
            .iter()
            .map(|&i| {
                model
                    .actuated_joint(i)
                    .limits
                    .unwrap_or(praxis_robot::JointLimits {
                        lower: -std::f64::consts::PI,
                        upper: std::f64::consts::PI,
                        velocity: 1.0,
                        effort: 1.0,
                    })
            })
            .collect();
        let joint_space = match config.control {
            ControlMode::Velocity => BoxSpace::new(
                limits.iter().map(|l| -l.velocity).collect(),
                limits.iter().map(|l| l.velocity).collect(),
            ),
            _ => BoxSpace::new(
                limits.iter().map(|l| l.lower).collect(),
                limits.iter().map(|l| l.upper).collect(),
            ),
        };
        let (action_space, action_range) = if config.normalize_action {
            (
                BoxSpace::uniform(limits.len(), -1.0, 1.0),
                Some(joint_space),
            )
        } else {
            (joint_space, None)
        };
        let mut low: Vec<f64> = limits.iter().map(|l| l.lower).collect();
        let mut high: Vec<f64> = limits.iter().map(|l| l.upper).collect();
        low.extend(limits.iter().map(|l| -l.effort));
        high.extend(limits.iter().map(|l| l.effort));
        if config.with_target {
            low.extend(target_low);
            high.extend(target_high);
        }
        if config.observe_gripper {
            // The Panda's reach (≈ 1.2 m) around its base, then the target offset; another
            // robot's workspace box grown by as much.
            let reach = if panda {
                1.2
            } else {
                (0..3)
                    .map(|k| target_low[k].abs().max(target_high[k].abs()))
                    .fold(0.0, f64::max)
                    * 1.5
            };
            low.extend([-reach, -reach, -reach / 3.0]);
            high.extend([reach, reach, reach * 4.0 / 3.0]);
            if config.with_target {
                low.extend([-2.0 * reach / 1.2; 3]);
                high.extend([2.0 * reach / 1.2; 3]);
            }
        }
        let observation_space = BoxSpace::new(low, high);
        let backend = match (config.sim, config.physics) {
            (SimMode::ResetBased, _) => Backend::ResetBased,
            (SimMode::Dynamic, Physics::Articulated) => {
                Backend::Articulated(Box::new(Articulated {
                    arm: Box::new(ArticulatedRobot::new(
                        &model,
                        config.timestep / config.substeps as f64,
                        Vector3::new(0.0, 0.0, -9.81),
                    )?),
                    controller: JointController {
                        mode: config.control,
                        ..Default::default()
                    },
                    substeps: config.substeps,
                }))
            }
            (SimMode::Dynamic, Physics::Rapier) => {
                let world = WorldBuilder::new()
                    .timestep(config.timestep)
                    .substeps(config.substeps)
                    .solver_iterations(config.solver_iterations)
                    .build()?;
                let mut scene = Scene::new(world);
                let robot = scene.add_robot(
                    SimRobotBuilder::new(&model)
                        .dof_mask(mask.clone())
                        .controller(JointController {
                            mode: config.control,
                            ..Default::default()
                        }),
                )?;
                let target_body = scene.add_body(
                    BodyBuilder::new(Geometry::Sphere {
                        radius: super::SUCCESS_DISTANCE,
                    })
                    .kind(BodyKind::Visual)
                    .color(crate::render::TARGET_COLOR),
                )?;
                let rest = scene.snapshot();
                Backend::Rapier(Box::new(Dynamic {
                    scene,
                    robot,
                    rest,
                    target_body,
                }))
            }
        };
        let kinematics = KinematicTree::new(&model);
        Ok(PandaEnv {
            id: id.to_owned(),
            reward,
            frames: kinematics.frames_buffer(),
            kinematics,
            checker: CollisionChecker::new(&model)?,
            reachable: ReachableSampler::new(&model, mask.clone(), target_low, target_high)?,
            target_box: (target_low, target_high),
            dynamics: InverseDynamics::new(&model),
            q: model.rest_pose().to_vec(),
            tau: vec![0.0; mask.count()],
            mask,
            target_mode,
            model,
            backend,
            action_space,
            action_range,
            observation_space,
            target: [0.0; 3],
            seed: 0,
            episode: 0,
            ready: false,
            config,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PandaConfig {
        &self.config
    }

    /// The target mode in effect.
    pub fn target_mode(&self) -> TargetMode {
        self.target_mode
    }

    /// The current target.
    pub fn target(&self) -> [f64; 3] {
        self.target
    }

    /// The full joint vector of the current state.
    pub fn joint_positions(&self) -> &[f64] {
        &self.q
    }

    /// The robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The world position of the grasp target (the gripper point).
    pub fn gripper_position(&mut self) -> [f64; 3] {
        let ee = self.model.end_effector();
        match self.kinematics.forward_link(&self.q, ee, &mut self.frames) {
            Ok(f) => [f.translation.x, f.translation.y, f.translation.z],
            Err(_) => [f64::NAN; 3],
        }
    }

    fn sample_target(&mut self, rng: &mut PythonRandom) -> Result<[f64; 3], EnvError> {
        match self.target_mode {
            TargetMode::Box => {
                let (lo, hi) = self.target_box;
                Ok([
                    rng.uniform(lo[0], hi[0]),
                    rng.uniform(lo[1], hi[1]),
                    rng.uniform(lo[2], hi[2]),
                ])
            }
            TargetMode::Reachable => match self
                .reachable
                .sample(&mut |lo, hi| rng.uniform(lo, hi))?
            {
                Some((t, _)) => Ok([t.x, t.y, t.z]),
                None => Err(EnvError::BadConfigValue {
                    env: self.id.clone(),
                    key: "targets".into(),
                    value: "reachable".into(),
                    why: "no collision-free reachable target in the target box after 100000 draws"
                        .into(),
                }),
            },
        }
    }

    /// Reset-based τ: the torques of the enabled joints that hold the current pose.
    fn holding_torques(&self) -> Result<Vec<f64>, EnvError> {
        let g = self
            .dynamics
            .gravity_torques(&self.q, &Vector3::new(0.0, 0.0, -9.81))?;
        Ok(self.mask.reduce(&g))
    }

    fn observation(&mut self) -> Vec<f64> {
        let mut obs: Vec<f64> = self.mask.indices().iter().map(|&i| self.q[i]).collect();
        obs.extend_from_slice(&self.tau);
        if self.config.with_target {
            obs.extend_from_slice(&self.target);
        }
        if self.config.observe_gripper {
            let g = self.gripper_position();
            obs.extend_from_slice(&g);
            if self.config.with_target {
                obs.extend((0..3).map(|k| self.target[k] - g[k]));
            }
        }
        obs
    }

    fn energy_penalty(w: f64, w_max: f64, k: f64) -> f64 {
        let l = if w > 0.0 {
            w.log10()
        } else {
            f64::NEG_INFINITY
        };
        l.clamp(0.0, w_max) / w_max * k
    }
}

impl Env for PandaEnv {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        if let Some(s) = seed {
            self.seed = s;
            self.episode = 0;
        }
        let mut rng = PythonRandom::new(splitmix64(self.seed ^ splitmix64(self.episode)));
        self.episode += 1;
        let initial = match &options.initial_joints {
            Some(q) => {
                self.model.check_joint_vector(q, true)?;
                q.clone()
            }
            None => self.model.rest_pose().to_vec(),
        };
        self.q = initial;
        if self.config.with_target {
            self.target = match options.target {
                Some(t) => t,
                None => self.sample_target(&mut rng)?,
            };
        }
        match &mut self.backend {
            Backend::Articulated(a) => {
                let reduced = options
                    .initial_velocities
                    .clone()
                    .unwrap_or_else(|| vec![0.0; self.mask.count()]);
                let mut velocities = vec![0.0; self.model.dof()];
                self.mask
                    .expand(&reduced, &vec![0.0; self.model.dof()], &mut velocities)?;
                a.arm.set_state(&self.q, &velocities)?;
                a.arm.lock_disabled(&self.mask);
                // No step taken yet: no torque measured, as on rapier after a restore.
                self.tau = vec![0.0; self.mask.count()];
            }
            Backend::Rapier(d) => {
                d.scene.restore(&d.rest);
                let reduced = self.mask.reduce(&self.q);
                let velocities = options
                    .initial_velocities
                    .clone()
                    .unwrap_or_else(|| vec![0.0; reduced.len()]);
                d.scene.set_robot_state(d.robot, &reduced, &velocities)?;
                let mut pose = praxis_robot::Frame::identity();
                pose.translation = Vector3::from(self.target);
                d.scene.set_body_pose(d.target_body, pose);
                self.tau = d.scene.robot(d.robot)?.state().mean_torque.clone();
            }
            Backend::ResetBased => {
                self.tau = self.holding_torques()?;
            }
        }
        self.ready = true;
        let mut info = Info::new();
        if self.config.with_target {
            info.vector("target", self.target.to_vec());
        }
        Ok((self.observation(), info))
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        check_action(&self.action_space, action)?;
        if !self.ready {
            return Err(EnvError::NeedsReset {
                when: "before reset() or after the episode ended",
            });
        }
        match &self.action_range {
            None => self.step_joints(action),
            Some(range) => {
                let joints: Vec<f64> = action
                    .iter()
                    .zip(range.low().iter().zip(range.high()))
                    .map(|(&a, (&lo, &hi))| lo + 0.5 * (a.clamp(-1.0, 1.0) + 1.0) * (hi - lo))
                    .collect();
                self.step_joints(&joints)
            }
        }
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
            render_fps: 1.0 / (self.config.timestep * self.config.frame_skip as f64),
        }
    }
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        if self.config.render_mode == RenderMode::None {
            return Ok(None);
        }
        let camera = self.camera();
        Ok(Some(render(&camera, &self.current_view()?.primitives())))
    }
    fn view(&mut self) -> Result<Option<View<'_>>, EnvError> {
        self.current_view().map(Some)
    }
    fn id(&self) -> &str {
        &self.id
    }
}

impl PandaEnv {
    /// One step with `action` in joint units (targets of the enabled joints).
    fn step_joints(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let mut info = Info::new();
        let mut energy = 0.0;
        let mut blow_up = None;
        match &mut self.backend {
            Backend::Articulated(a) => {
                let mut targets = self.model.rest_pose().to_vec();
                self.mask
                    .expand(action, self.model.rest_pose(), &mut targets)?;
                let mut tau_sum = vec![0.0; self.tau.len()];
                let mut steps = 0;
                'physics: for _ in 0..self.config.frame_skip {
                    for _ in 0..a.substeps {
                        match a.arm.step_controlled(&targets, &a.controller) {
                            Ok(_) => {}
                            Err(e @ SimError::NonFinite { .. }) => {
                                blow_up = Some(e.to_string());
                                break 'physics;
                            }
                            Err(e) => return Err(e.into()),
                        }
                        energy += a.arm.step_energy_abs();
                        for (s, t) in tau_sum.iter_mut().zip(self.mask.reduce(a.arm.torques())) {
                            *s += t;
                        }
                        steps += 1;
                    }
                }
                if blow_up.is_none() {
                    self.q = a.arm.positions().to_vec();
                    self.tau = tau_sum.iter().map(|t| t / steps.max(1) as f64).collect();
                }
            }
            Backend::Rapier(d) => {
                d.scene.robot_mut(d.robot)?.set_targets(action)?;
                let mut tau_sum = vec![0.0; self.tau.len()];
                let mut steps = 0;
                for _ in 0..self.config.frame_skip {
                    match d.scene.step() {
                        Ok(()) => {}
                        Err(e @ SimError::NonFinite { .. }) => {
                            blow_up = Some(e.to_string());
                            break;
                        }
                        Err(e) => return Err(e.into()),
                    }
                    let s = d.scene.robot(d.robot)?.state();
                    energy += s.step_energy_abs;
                    for (a, b) in tau_sum.iter_mut().zip(&s.mean_torque) {
                        *a += b;
                    }
                    steps += 1;
                }
                let r = d.scene.robot(d.robot)?;
                if blow_up.is_none() {
                    self.q = r.full_positions();
                    self.tau = tau_sum.iter().map(|t| t / steps.max(1) as f64).collect();
                }
            }
            Backend::ResetBased => {
                let joint_space = self.action_range.as_ref().unwrap_or(&self.action_space);
                let clipped = joint_space.clip(action);
                self.mask
                    .expand(&clipped, self.model.rest_pose(), &mut self.q)?;
                self.tau = self.holding_torques()?;
            }
        }
        let gripper = self.gripper_position();
        let mut terminated = false;
        if let Some(msg) = blow_up {
            info.text("physics_blow_up", msg);
            terminated = true;
        } else if let Some(c) = self.checker.check(&self.q)?.contacts.first() {
            info.text("collision", c.describe(&self.model));
            terminated = true;
        }
        let distance = if self.config.with_target {
            let d = (0..3)
                .map(|k| (gripper[k] - self.target[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            info.number("distance", d)
                .flag("is_success", d < super::SUCCESS_DISTANCE);
            d
        } else {
            0.0
        };
        info.number("energy", energy);
        info.vector("gripper", gripper.to_vec());
        info.vector("joints", self.q.clone());
        let reward = match self.reward {
            Reward::Lift { w_max, k } => {
                let p = Self::energy_penalty(energy, w_max, k);
                info.number("reward_lift", gripper[2])
                    .number("reward_energy", -p);
                gripper[2] - p
            }
            Reward::DistanceEnergy { w_max, k } => {
                let p = Self::energy_penalty(energy, w_max, k);
                info.number("reward_distance", 1.0 - distance)
                    .number("reward_energy", -p);
                1.0 - distance - p
            }
            Reward::Distance => {
                info.number("reward_distance", 1.0 - distance);
                1.0 - distance
            }
        };
        if terminated {
            self.ready = false;
        }
        Ok(Step {
            obs: self.observation(),
            reward,
            terminated,
            truncated: false,
            info,
        })
    }

    /// The camera of `rgb_array` rendering (config keys `camera_eye`, `camera_target`,
    /// `width`, `height`).
    pub fn camera(&self) -> Camera {
        Camera {
            eye: self.config.camera_eye,
            target: self.config.camera_target,
            width: self.config.width,
            height: self.config.height,
            ..Default::default()
        }
    }

    /// What the env shows: the arm at its joints, the target (a sphere of the success
    /// distance) when the task has one, the end effector.
    fn current_view(&mut self) -> Result<View<'_>, EnvError> {
        self.kinematics.forward(&self.q, &mut self.frames)?;
        let mut view = View {
            end_effector: Some(
                self.frames[self.model.end_effector().index()]
                    .translation
                    .into(),
            ),
            robot: Some(RobotView {
                model: &self.model,
                frames: self.frames.clone(),
                joints: self.q.clone(),
            }),
            ..View::default()
        };
        if self.config.with_target {
            view.push(
                "target",
                Primitive::at(
                    praxis_robot::Geometry::Sphere {
                        radius: super::SUCCESS_DISTANCE,
                    },
                    self.target,
                    TARGET_COLOR,
                ),
            );
        }
        Ok(view)
    }
}

/// A robot's workspace as a box: the extent of its end effector over 4096 joint vectors
/// drawn within the enabled joints' limits (a fixed seed: the box is the robot's, not the
/// run's), above the floor (z ≥ 0). Targets drawn in it that the arm reaches without a
/// collision are the `reachable` targets of an arm other than the Panda.
pub fn workspace_box(model: &RobotModel, mask: &DofMask) -> Result<([f64; 3], [f64; 3]), EnvError> {
    use rand::SeedableRng;
    let kin = KinematicTree::new(model);
    let mut frames = kin.frames_buffer();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed_b0c5);
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let mut q = model.rest_pose().to_vec();
    for _ in 0..4096 {
        mask.sample(model, &mut rng, &mut q);
        let f = kin.forward_link(&q, model.end_effector(), &mut frames)?;
        for k in 0..3 {
            lo[k] = lo[k].min(f.translation[k]);
            hi[k] = hi[k].max(f.translation[k]);
        }
    }
    lo[2] = lo[2].max(0.0);
    // A planar arm's box is flat along an axis: give it 1 cm.
    for k in 0..3 {
        if hi[k] <= lo[k] {
            lo[k] -= 0.005;
            hi[k] = lo[k] + 0.01;
        }
    }
    Ok((lo, hi))
}
