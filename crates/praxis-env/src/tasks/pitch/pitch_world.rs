//! The pitching world: the pitcher (the bundled humanoid in rapier, or the Panda on the
//! joint-space physics: `panda_pitcher.rs`), a tennis ball and the target square.

use praxis_robot::{Frame, Geometry, LinkId, RobotModel, bundled};
use praxis_sim::{
    BodyBuilder, BodyHandle, ControlMode, Coupling, JointController, RobotHandle, Scene,
    SceneSnapshot, SimRobotBuilder, WorldBuilder, air_drag_constant,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::ball_flight::{self, BallFlight};
use super::panda_pitcher::PandaPitcher;
use super::{CameraReading, MotorParams, MotorRanges, SquareCameras, TargetSquare};
use crate::EnvError;
use crate::render::{Path, Primitive, RobotView, TARGET_COLOR, View};

/// Who pitches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Pitcher {
    /// The bundled humanoid pitcher (seed 000's robot): a kinematic grip, rapier's flight
    /// with air drag.
    #[default]
    Humanoid,
    /// panda-gym's Panda on praxis's joint-space physics, the ball held between its
    /// fingers by friction (`panda_pitcher.rs`).
    Panda,
}

impl std::str::FromStr for Pitcher {
    type Err = String;

    /// `humanoid` or `panda`.
    fn from_str(s: &str) -> Result<Pitcher, String> {
        match s {
            "humanoid" => Ok(Pitcher::Humanoid),
            "panda" => Ok(Pitcher::Panda),
            _ => Err(format!("unknown pitcher {s:?}: expected humanoid or panda")),
        }
    }
}

impl Pitcher {
    /// The pitching env of this pitcher: `Pitch-v0` or `PandaPitch-v0`.
    pub fn env_id(self) -> &'static str {
        match self {
            Pitcher::Humanoid => "Pitch-v0",
            Pitcher::Panda => "PandaPitch-v0",
        }
    }

    /// The name used in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Pitcher::Humanoid => "humanoid",
            Pitcher::Panda => "panda",
        }
    }
}

/// Everything that defines the pitching world.
#[derive(Debug, Clone, PartialEq)]
pub struct PitchWorldConfig {
    /// Who pitches (the humanoid by default; [`PitchWorldConfig::panda`] for the Panda).
    pub pitcher: Pitcher,
    /// The target square.
    pub square: TargetSquare,
    /// The cameras that read the hit point.
    pub cameras: SquareCameras,
    /// The motor parameters' ranges.
    pub ranges: MotorRanges,
    /// Ball mass (kg; a tennis ball: 0.058).
    pub ball_mass: f64,
    /// Ball diameter (m; a tennis ball: 0.067).
    pub ball_diameter: f64,
    /// Drag coefficient of the ball (a tennis ball: 0.55).
    pub drag_coefficient: f64,
    /// Air density (kg/m³; 1.204 at 20 °C).
    pub air_density: f64,
    /// Physics timestep (s).
    pub timestep: f64,
    /// Shoulder angle at the start of the swing (rad; the arm behind the head).
    pub windup: f64,
    /// Standard deviation of the actuator noise on each angle (rad).
    pub noise_angle: f64,
    /// Standard deviation of the actuator noise on the velocity, as a fraction of it.
    pub noise_velocity: f64,
    /// Longest flight simulated (s).
    pub max_flight_time: f64,
    /// Seed of the actuator noise.
    pub seed: u64,
}

impl Default for PitchWorldConfig {
    /// A tennis ball, the default square, 1 ms steps, noise of 0.2° and 1 %.
    fn default() -> Self {
        PitchWorldConfig {
            pitcher: Pitcher::Humanoid,
            square: TargetSquare::default(),
            cameras: SquareCameras::default(),
            ranges: MotorRanges::default(),
            ball_mass: 0.058,
            ball_diameter: 0.067,
            drag_coefficient: 0.55,
            air_density: 1.204,
            timestep: 0.001,
            windup: bundled::PITCHER_REST[1],
            noise_angle: 0.2f64.to_radians(),
            noise_velocity: 0.01,
            max_flight_time: 2.0,
            seed: 0,
        }
    }
}

impl PitchWorldConfig {
    /// The Panda's pitching world: the same square (centred on the arm: it swings in its
    /// base's plane), ball and noise, the Panda's motor ranges
    /// ([`MotorRanges::panda`]), its wind-up and panda-gym's 2 ms step. Air drag does not
    /// apply (the object world has none).
    pub fn panda() -> PitchWorldConfig {
        PitchWorldConfig {
            pitcher: Pitcher::Panda,
            square: TargetSquare {
                lateral: 0.0,
                ..TargetSquare::default()
            },
            ranges: MotorRanges::panda(),
            timestep: super::panda_pitcher::TIMESTEP,
            windup: super::panda_pitcher::WINDUP,
            ..PitchWorldConfig::default()
        }
    }

    /// This world's settings for `pitcher`: [`PitchWorldConfig::panda`]'s ranges, wind-up,
    /// step and square centre where the Panda pitches, the rest kept.
    pub fn for_pitcher(self, pitcher: Pitcher) -> PitchWorldConfig {
        match pitcher {
            Pitcher::Humanoid => PitchWorldConfig { pitcher, ..self },
            Pitcher::Panda => {
                let p = PitchWorldConfig::panda();
                PitchWorldConfig {
                    pitcher,
                    square: TargetSquare {
                        lateral: p.square.lateral,
                        ..self.square
                    },
                    ranges: p.ranges,
                    timestep: p.timestep,
                    windup: p.windup,
                    ..self
                }
            }
        }
    }

    /// The largest elbow angle the pitcher's elbow reaches (rad): the humanoid's is 0
    /// (straight), the Panda's `panda_joint4` stops at −0.0698.
    fn elbow_max(&self) -> f64 {
        match self.pitcher {
            Pitcher::Humanoid => 0.0,
            Pitcher::Panda => super::panda_pitcher::ELBOW_MAX,
        }
    }

    /// Check every value; the error names the first bad one.
    pub fn validate(&self) -> Result<(), EnvError> {
        let bad = |key: &str, value: f64, why: &str| EnvError::BadConfigValue {
            env: "pitch world".into(),
            key: key.into(),
            value: value.to_string(),
            why: why.into(),
        };
        for (key, v) in [
            ("ball_mass", self.ball_mass),
            ("ball_diameter", self.ball_diameter),
            ("timestep", self.timestep),
            ("max_flight_time", self.max_flight_time),
            ("air_density", self.air_density + 1.0),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(key, v, "must be a positive number"));
            }
        }
        for (key, v) in [
            ("drag_coefficient", self.drag_coefficient),
            ("noise_angle", self.noise_angle),
            ("noise_velocity", self.noise_velocity),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(key, v, "must be a non-negative number"));
            }
        }
        if self.timestep > 0.01 {
            return Err(bad("timestep", self.timestep, "at most 0.01 s"));
        }
        if !self.square.is_valid() {
            return Err(bad(
                "square",
                self.square.distance,
                "distance, width and height must be positive",
            ));
        }
        if !self.ranges.is_valid() {
            return Err(bad(
                "ranges",
                self.ranges.low[0],
                "every range needs low < high",
            ));
        }
        if self.ranges.low[0] <= 0.0 {
            return Err(bad(
                "velocity range",
                self.ranges.low[0],
                "velocities must be positive",
            ));
        }
        if !self.windup.is_finite() || self.windup >= self.ranges.low[2] {
            return Err(bad(
                "windup",
                self.windup,
                "must lie behind the earliest release angle",
            ));
        }
        Ok(())
    }
}

/// The part of a [`PitchWorld`]'s state that carries from one pitch to the next (opaque;
/// serde for checkpoints).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NoiseState {
    rng: ChaCha8Rng,
    pitches: u64,
}

/// What one pitch did, measured as the paper measures it.
#[derive(Debug, Clone, PartialEq)]
pub struct PitchOutcome {
    /// The parameters asked for.
    pub commanded: MotorParams,
    /// The parameters the motors executed (with actuator noise).
    pub applied: MotorParams,
    /// Waist angle at release, as the encoder reads it (rad).
    pub waist_angle: f64,
    /// Where and how fast the ball left the hand (m, m/s).
    pub release_point: [f64; 3],
    /// Release velocity (m/s).
    pub release_velocity: [f64; 3],
    /// Where the ball crossed the square's plane (m), if it got there.
    pub crossing: Option<[f64; 3]>,
    /// The cameras' reading of the crossing.
    pub reading: Option<CameraReading>,
    /// Where the ball touched the floor first (m), if it fell short.
    pub landing: Option<[f64; 3]>,
    /// The ball's position in square coordinates: the cameras' reading when it reached the
    /// plane; for a ball that fell short, the floor unfolded below the square (its
    /// shortfall added to the bottom edge's height) so that distances stay continuous.
    pub square: [f64; 2],
    /// Whether the ball hit the square.
    pub on_square: bool,
    /// The board it hit (1–9).
    pub board: Option<u8>,
    /// Flight time from release to the plane or the floor (s).
    pub flight_time: f64,
    /// Ball positions from release on, every physics step (m).
    pub trajectory: Vec<[f64; 3]>,
}

impl PitchOutcome {
    /// Distance from `target` (square coordinates), the paper's accuracy error d.
    pub fn distance_to(&self, target: [f64; 2]) -> f64 {
        ((self.square[0] - target[0]).powi(2) + (self.square[1] - target[1]).powi(2)).sqrt()
    }
}

/// The pitching game's world: the pitcher (the bundled humanoid on a fixed pelvis, or the
/// Panda), a tennis ball in its hand, the square, and two cameras. Every
/// [`PitchWorld::pitch`] is one pitch of the real experiment — counted, with seeded
/// actuator noise.
#[derive(Debug)]
pub struct PitchWorld {
    config: PitchWorldConfig,
    body: Body,
    rng: ChaCha8Rng,
    pitches: u64,
}

/// The pitcher's simulation.
#[derive(Debug)]
enum Body {
    Humanoid(Box<Humanoid>),
    Panda(Box<PandaPitcher>),
}

/// The humanoid in rapier: its scene, the ball and the hand's ball seat.
#[derive(Debug)]
struct Humanoid {
    scene: Scene,
    robot: RobotHandle,
    ball: BodyHandle,
    seat: LinkId,
    start: SceneSnapshot,
}

/// Gain of the position loops that hold the waist and elbow (1/s).
const HOLD_GAIN: f64 = 40.0;

impl PitchWorld {
    /// Build the world.
    pub fn new(config: PitchWorldConfig) -> Result<PitchWorld, EnvError> {
        config.validate()?;
        let body = match config.pitcher {
            Pitcher::Humanoid => Body::Humanoid(Box::new(Humanoid::new(&config)?)),
            Pitcher::Panda => Body::Panda(Box::new(PandaPitcher::new(
                config.ball_mass,
                config.ball_diameter,
            )?)),
        };
        Ok(PitchWorld {
            rng: ChaCha8Rng::seed_from_u64(config.seed),
            config,
            body,
            pitches: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PitchWorldConfig {
        &self.config
    }

    /// Pitches thrown so far (each one is a pitch of the real robot: the cost of learning).
    pub fn pitches(&self) -> u64 {
        self.pitches
    }

    /// Re-seed the actuator noise.
    pub fn reseed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    /// The state the next pitches depend on (the actuator noise stream and the pitch
    /// count), to save in a checkpoint; everything else is reset before each pitch.
    pub fn noise_state(&self) -> NoiseState {
        NoiseState {
            rng: self.rng.clone(),
            pitches: self.pitches,
        }
    }

    /// Continue from a state [`PitchWorld::noise_state`] returned.
    pub fn set_noise_state(&mut self, state: NoiseState) {
        self.rng = state.rng;
        self.pitches = state.pitches;
    }

    /// Pitch with parameters in motor units. The motors execute them with actuator noise.
    pub fn pitch(&mut self, params: &MotorParams) -> Result<PitchOutcome, EnvError> {
        for (index, value) in params.to_array().into_iter().enumerate() {
            if !value.is_finite() {
                return Err(EnvError::ActionNotFinite { index, value });
            }
        }
        let n = |rng: &mut ChaCha8Rng| -> f64 { StandardNormal.sample(rng) };
        let (sa, sv) = (self.config.noise_angle, self.config.noise_velocity);
        let (e0, e1, e2, e3) = (
            n(&mut self.rng),
            n(&mut self.rng),
            n(&mut self.rng),
            n(&mut self.rng),
        );
        let r = &self.config.ranges;
        let asked = params.to_array();
        let commanded =
            MotorParams::from_array(std::array::from_fn(|i| asked[i].clamp(r.low[i], r.high[i])));
        let applied = MotorParams {
            velocity: commanded.velocity * (1.0 + sv * e0),
            waist: commanded.waist + sa * e1,
            release: commanded.release + sa * e2,
            elbow: (commanded.elbow + sa * e3).min(self.config.elbow_max()),
        };
        self.pitches += 1;
        self.simulate(commanded, applied)
    }

    /// Pitch with parameters scaled to [0, 1] by the motor ranges.
    pub fn pitch_normalized(&mut self, x: &[f64; 4]) -> Result<PitchOutcome, EnvError> {
        for (index, value) in x.iter().copied().enumerate() {
            if !value.is_finite() {
                return Err(EnvError::ActionNotFinite { index, value });
            }
        }
        let p = self.config.ranges.denormalize(x);
        self.pitch(&p)
    }

    fn simulate(
        &mut self,
        commanded: MotorParams,
        applied: MotorParams,
    ) -> Result<PitchOutcome, EnvError> {
        match &mut self.body {
            Body::Humanoid(h) => h.simulate(&self.config, commanded, applied),
            Body::Panda(p) => panda_pitch(p, &self.config, commanded, applied),
        }
    }

    /// Put the pitcher back at its start (wound up, at rest): what every pitch starts
    /// from anyway, so this changes no pitch; a reset shows it.
    pub fn rest(&mut self) {
        match &mut self.body {
            Body::Humanoid(h) => h.scene.restore(&h.start),
            Body::Panda(p) => p.rest(),
        }
    }

    /// The pitcher's model and its links' world frames now.
    pub fn robot_frames(&self) -> Result<(&RobotModel, Vec<Frame>), EnvError> {
        match &self.body {
            Body::Humanoid(h) => {
                let robot = h.scene.robot(h.robot)?;
                Ok((robot.model(), robot.link_frames(h.scene.world())))
            }
            Body::Panda(p) => p.robot_frames(),
        }
    }

    /// What the pitching world shows for a pitch at `target` (square coordinates): the
    /// pitcher, the nine boards (`board/1`…`board/9`; the target
    /// green, the hit orange), the ball (`ball`: in the hand, or where it landed after the
    /// pitch, larger and red) and the last pitch's flight (`ball_flight`), the hand as the
    /// end effector.
    pub fn view(
        &self,
        target: [f64; 2],
        last: Option<&PitchOutcome>,
    ) -> Result<View<'_>, EnvError> {
        let (model, frames) = self.robot_frames()?;
        let seat = self.seat_position()?;
        let mut view = View {
            end_effector: Some(seat),
            robot: Some(RobotView {
                model,
                frames,
                joints: self.robot_joints()?,
            }),
            ..View::default()
        };
        let square = self.config().square;
        let target = TargetSquare::board_at(target);
        let hit = last.and_then(|o| o.board);
        let gap = 0.008;
        for board in 1..=9u8 {
            let Some(uv) = TargetSquare::board_center(board) else {
                continue;
            };
            let color = if Some(board) == target {
                TARGET_COLOR
            } else if Some(board) == hit {
                HIT_COLOR
            } else if board % 2 == 0 {
                [0.55, 0.6, 0.7, 1.0]
            } else {
                [0.8, 0.82, 0.88, 1.0]
            };
            let half_extents =
                nalgebra::Vector3::new(0.01, square.width / 6.0 - gap, square.height / 6.0 - gap);
            view.push(
                format!("board/{board}"),
                Primitive::at(Geometry::Box { half_extents }, square.to_world(uv), color),
            );
        }
        if self.config.pitcher == Pitcher::Panda {
            let h = super::panda_pitcher::BASE_HEIGHT / 2.0;
            view.push(
                "pedestal",
                Primitive::at(
                    Geometry::Box {
                        half_extents: nalgebra::Vector3::new(0.12, 0.12, h),
                    },
                    [0.0, 0.0, h],
                    [0.45, 0.45, 0.5, 1.0],
                ),
            );
        }
        let radius = self.config().ball_diameter / 2.0;
        let ball = |at: [f64; 3], r: f64, color: [f32; 4]| {
            Primitive::at(Geometry::Sphere { radius: r }, at, color)
        };
        let yellow = [0.85, 0.95, 0.2, 1.0];
        match last {
            None => view.push("ball", ball(seat, radius, yellow)),
            Some(o) => {
                view.paths.push(Path {
                    name: "ball_flight".into(),
                    points: o.trajectory.clone(),
                    radius: radius * 0.5,
                    color: yellow,
                });
                if let Some(last) = o.trajectory.last() {
                    view.push("ball", ball(*last, radius * 1.3, [0.9, 0.15, 0.1, 1.0]));
                }
            }
        }
        Ok(view)
    }

    /// The pitcher's joint vector now (every actuated joint, disabled ones at rest).
    pub fn robot_joints(&self) -> Result<Vec<f64>, EnvError> {
        match &self.body {
            Body::Humanoid(h) => Ok(h.scene.robot(h.robot)?.full_positions()),
            Body::Panda(p) => p.joints(),
        }
    }

    /// Where the ball sits in the hand now (the humanoid's ball seat; the ball's centre
    /// between the Panda's fingers), m.
    pub fn seat_position(&self) -> Result<[f64; 3], EnvError> {
        match &self.body {
            Body::Humanoid(h) => h.seat_position(),
            Body::Panda(p) => p.ball(),
        }
    }
}

impl Humanoid {
    fn new(config: &PitchWorldConfig) -> Result<Humanoid, EnvError> {
        let model: RobotModel = bundled::pitcher();
        let world = WorldBuilder::new()
            .timestep(config.timestep)
            .solver_iterations(2)
            .build()?;
        let mut scene = Scene::new(world);
        // The pitcher's joints are hobby servos: one loop each.
        let controller = JointController {
            mode: ControlMode::Velocity,
            bandwidth: 80.0,
            coupling: Coupling::Independent,
            ..JointController::default()
        };
        let robot = scene.add_robot(
            SimRobotBuilder::new(&model)
                .controller(controller)
                .initial(vec![0.0, config.windup, 0.0]),
        )?;
        let seat = model.link_id("pitcher_ball_seat")?;
        let k = air_drag_constant(
            config.ball_diameter,
            config.drag_coefficient,
            config.air_density,
        );
        let ball = scene.add_body(
            BodyBuilder::new(Geometry::Sphere {
                radius: config.ball_diameter / 2.0,
            })
            .mass(config.ball_mass)
            .quadratic_drag(k)
            .robot_contacts(false)
            .color([0.85, 0.95, 0.2, 1.0])
            .position([0.0, 0.0, 3.0]),
        )?;
        let start = scene.snapshot();
        Ok(Humanoid {
            scene,
            robot,
            ball,
            seat,
            start,
        })
    }

    fn simulate(
        &mut self,
        cfg: &PitchWorldConfig,
        commanded: MotorParams,
        applied: MotorParams,
    ) -> Result<PitchOutcome, EnvError> {
        let dt = cfg.timestep;
        let g = -9.81;
        let radius = cfg.ball_diameter / 2.0;
        self.scene.restore(&self.start);
        self.scene.set_robot_state(
            self.robot,
            &[applied.waist, cfg.windup, applied.elbow],
            &[0.0; 3],
        )?;
        let seat_state = |scene: &Scene, robot: RobotHandle, seat: LinkId| {
            scene
                .robot(robot)
                .ok()
                .and_then(|r| r.link_point_state(scene.world(), seat, [0.0; 3]))
                .unwrap_or(([0.0; 3], [0.0; 3]))
        };
        let (mut p_prev, mut v_prev) = seat_state(&self.scene, self.robot, self.seat);
        self.scene.set_body_state(self.ball, p_prev, v_prev);
        let mut q_prev = [applied.waist, cfg.windup];
        // The swing: until the shoulder passes the release angle (or stalls).
        let max_swing_steps = (3.0 / dt) as usize;
        let mut release = None;
        for _ in 0..max_swing_steps {
            self.servo_step(&applied, applied.velocity)?;
            let q_now = self.joints()?;
            let (p_now, v_now) = seat_state(&self.scene, self.robot, self.seat);
            if q_now[1] >= applied.release {
                // Release between the two steps, at the interpolated instant, then carry the
                // ball ballistically over the rest of the step.
                let a = ((applied.release - q_prev[1]) / (q_now[1] - q_prev[1])).clamp(0.0, 1.0);
                let lerp = |x: [f64; 3], y: [f64; 3]| -> [f64; 3] {
                    std::array::from_fn(|i| x[i] + a * (y[i] - x[i]))
                };
                let (p, v) = (lerp(p_prev, p_now), lerp(v_prev, v_now));
                let tau = (1.0 - a) * dt;
                let mut pb = p;
                let mut vb = v;
                for i in 0..3 {
                    pb[i] += v[i] * tau;
                }
                pb[2] += 0.5 * g * tau * tau;
                vb[2] += g * tau;
                self.scene.set_body_state(self.ball, pb, vb);
                let waist = q_prev[0] + a * (q_now[0] - q_prev[0]);
                release = Some((p, v, waist, tau));
                break;
            }
            self.scene.set_body_state(self.ball, p_now, v_now);
            (p_prev, v_prev, q_prev) = (p_now, v_now, [q_now[0], q_now[1]]);
        }
        let Some((release_point, release_velocity, waist_angle, tau)) = release else {
            // The arm never reached the release angle: the ball drops at the hand.
            return Ok(outcome_without_flight(
                cfg, commanded, applied, p_prev, q_prev[0],
            ));
        };
        // The flight: the arm brakes, the ball flies under gravity and drag.
        let now = self.ball_position();
        let flight = ball_flight::follow(
            vec![release_point, now],
            tau,
            cfg.square.distance,
            radius + 1e-3,
            dt,
            (cfg.max_flight_time / dt) as usize,
            || {
                self.servo_step(&applied, 0.0)?;
                Ok(self.ball_position())
            },
        )?;
        Ok(flight_outcome(
            cfg,
            Flight {
                commanded,
                applied,
                waist_angle,
                release_point,
                release_velocity,
                flight,
            },
        ))
    }

    /// The pitcher's joint angles (waist, shoulder, elbow).
    fn joints(&self) -> Result<[f64; 3], EnvError> {
        let q = &self.scene.robot(self.robot)?.state().q;
        Ok([q[0], q[1], q[2]])
    }

    /// One physics step with the waist and elbow held at `applied`'s angles and the
    /// shoulder driven at `shoulder_velocity`.
    fn servo_step(
        &mut self,
        applied: &MotorParams,
        shoulder_velocity: f64,
    ) -> Result<(), EnvError> {
        let q = self.joints()?;
        let targets = [
            HOLD_GAIN * (applied.waist - q[0]),
            shoulder_velocity,
            HOLD_GAIN * (applied.elbow - q[2]),
        ];
        self.scene.robot_mut(self.robot)?.set_targets(&targets)?;
        self.scene.step()?;
        Ok(())
    }

    fn ball_position(&self) -> [f64; 3] {
        self.scene
            .body(self.ball)
            .map(|b| b.pose.translation.into())
            .unwrap_or([f64::NAN; 3])
    }

    /// Where the ball sits in the hand now (the ball seat's origin, m).
    fn seat_position(&self) -> Result<[f64; 3], EnvError> {
        let robot = self.scene.robot(self.robot)?;
        let frames = robot.link_frames(self.scene.world());
        let seat = frames
            .get(self.seat.index())
            .ok_or(EnvError::BadConfigValue {
                env: "Pitch-v0".into(),
                key: "robot".into(),
                value: "pitcher".into(),
                why: "the pitcher has no ball seat frame".into(),
            })?;
        Ok(seat.translation.into())
    }
}

/// What a pitch's flight did, for [`flight_outcome`].
struct Flight {
    commanded: MotorParams,
    applied: MotorParams,
    waist_angle: f64,
    release_point: [f64; 3],
    release_velocity: [f64; 3],
    flight: BallFlight,
}

/// The outcome of a flight, measured as the paper measures it: the cameras' reading of the
/// crossing, or the floor unfolded below the square for a ball that fell short.
fn flight_outcome(cfg: &PitchWorldConfig, f: Flight) -> PitchOutcome {
    let BallFlight {
        trajectory,
        flight_time,
        crossing,
        landing,
        last,
    } = f.flight;
    let (square, reading) = match (crossing, landing) {
        // A crossing no camera can image (above the top camera) is placed at its true
        // square coordinates, far off the square.
        (Some(c), _) => match cfg.cameras.read(&cfg.square, c) {
            Some(r) => (r.square, Some(r)),
            None => (cfg.square.to_square(c[1], c[2]), None),
        },
        (None, Some(l)) => (unfold(&cfg.square, l), None),
        (None, None) => (unfold(&cfg.square, last), None),
    };
    let on_square = crossing.is_some() && TargetSquare::contains(square);
    PitchOutcome {
        commanded: f.commanded,
        applied: f.applied,
        waist_angle: f.waist_angle,
        release_point: f.release_point,
        release_velocity: f.release_velocity,
        crossing,
        reading,
        landing,
        square,
        on_square,
        board: if on_square {
            TargetSquare::board_at(square)
        } else {
            None
        },
        flight_time,
        trajectory,
    }
}

/// Square coordinates of a point on the floor short of the square: the floor unfolded
/// below the square's plane.
fn unfold(square: &TargetSquare, p: [f64; 3]) -> [f64; 2] {
    let short = (square.distance - p[0]).max(0.0);
    let [u, _] = square.to_square(p[1], 0.0);
    [u, (square.top() + short) / square.height]
}

/// The outcome of a pitch whose ball never left the hand: it drops where the hand is.
fn outcome_without_flight(
    cfg: &PitchWorldConfig,
    commanded: MotorParams,
    applied: MotorParams,
    at: [f64; 3],
    waist: f64,
) -> PitchOutcome {
    let square = unfold(&cfg.square, [at[0], at[1], 0.0]);
    PitchOutcome {
        commanded,
        applied,
        waist_angle: waist,
        release_point: at,
        release_velocity: [0.0; 3],
        crossing: None,
        reading: None,
        landing: Some([at[0], at[1], 0.0]),
        square,
        on_square: false,
        board: None,
        flight_time: 0.0,
        trajectory: vec![at],
    }
}

/// One pitch of the Panda: its throw, measured as the humanoid's.
fn panda_pitch(
    p: &mut PandaPitcher,
    cfg: &PitchWorldConfig,
    commanded: MotorParams,
    applied: MotorParams,
) -> Result<PitchOutcome, EnvError> {
    let pose = p.windup_pose(applied.waist, applied.release, applied.elbow);
    let throw = p.throw(
        pose,
        applied.velocity,
        applied.release,
        cfg.square.distance,
        cfg.max_flight_time,
    )?;
    let Some((release_point, release_velocity, flight)) = throw.release else {
        return Ok(outcome_without_flight(
            cfg,
            commanded,
            applied,
            throw.ball,
            throw.waist,
        ));
    };
    Ok(flight_outcome(
        cfg,
        Flight {
            commanded,
            applied,
            waist_angle: throw.waist,
            release_point,
            release_velocity,
            flight,
        },
    ))
}

/// The colour of the board the ball hit.
const HIT_COLOR: [f32; 4] = [0.95, 0.5, 0.1, 1.0];
