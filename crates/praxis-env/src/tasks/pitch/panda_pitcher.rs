//! The pitching game played by the Panda (issue: the paper's experiment transferred to the
//! arm): panda-gym's Panda on praxis's joint-space physics, its base on a 0.8 m pedestal,
//! holds a tennis ball between its fingers — by friction alone, the fingers squeezing it
//! with their motors — and throws it at the 3×3 square 1.40 m in front. (From panda-gym's
//! 0.4 m table top the throws cross the square's plane no higher than 0.64 m: its top row,
//! 0.75–0.95 m, is out of reach of the arm's motor torques.)
//!
//! The paper's four motor parameters map onto the arm as follows:
//!
//! | paper    | Panda                                   | meaning                                                                 | default range |
//! |----------|-----------------------------------------|-------------------------------------------------------------------------|---------------|
//! | velocity | `panda_joint2`, `panda_joint4`, `panda_joint6` | the swing's speed: the shoulder (2) forward, the elbow (4) and wrist (6) folding with it at the same rate, a whip | 2–5 rad/s |
//! | angle 1  | `panda_joint1`                          | waist turning angle, held during the swing (+ = left)                   | ±30°          |
//! | angle 2  | `panda_joint2`                          | shoulder angle at release (0 = upright, + = forward)                   | −1.45…−0.9 rad |
//! | angle 3  | `panda_joint4`                          | elbow angle at the start of the swing                                   | −1.2…−0.2 rad |
//!
//! A pitch: the arm stands wound up (shoulder at [`WINDUP`], leaning back), the elbow at
//! angle 3, the waist at angle 1, the wrist turned so that at release the hand's
//! approach axis points along the ball's velocity (the ball leaves out of the open
//! fingers, not into the palm); the three swing joints turn at the commanded velocity
//! (PyBullet's motors, force-limited, asked each step for that velocity); when the
//! shoulder passes angle 2 the fingers open (their motors drive them to 4 cm each) and the
//! swing joints stop. The ball flies under gravity alone (no air drag: the object world
//! has none) until it crosses the square's plane or falls to the floor.
//!
//! The swing's speed goes beyond the URDF's velocity limits (2.175 rad/s for joints 1–4,
//! 2.61 for 5–7): as in PyBullet, whose motors panda-gym's Panda uses, the motors are
//! limited by force alone, and within the real arm's limits no throw reaches the square
//! (the ball leaves the hand at ≤ 2.5 m/s and lands ≤ 1.3 m out). The real Panda could not
//! play this game; the simulated one plays it with panda-gym's motor forces.

use nalgebra::{UnitQuaternion, Vector3};
use praxis_robot::{Frame, KinematicTree, LinkId, RobotModel, bundled};
use praxis_sim::{
    ArticulatedRobot, Material, ObjectBuilder, ObjectHandle, ObjectWorld, ObjectWorldSettings,
    VelocityMotors, WorldRobot,
};

use super::ball_flight::{self, BallFlight};
use crate::EnvError;
use crate::tasks::panda_gym::arm::{FINGER_CONTACT, REACH_MOTOR_FORCES};

/// Shoulder (`panda_joint2`) angle at the start of the swing (rad: leaning back, near its
/// limit of −1.7628).
pub const WINDUP: f64 = -1.7;
/// The elbow's (`panda_joint4`) upper limit (rad).
pub const ELBOW_MAX: f64 = -0.0698;
/// Height of the robot's base above the floor (m): a pedestal from which the throws reach
/// all nine boards.
pub const BASE_HEIGHT: f64 = 0.8;
/// Physics timestep (s; panda-gym's).
pub const TIMESTEP: f64 = 0.002;
/// The fingers' joint position when they hold the ball (m each: its radius) and when
/// open (their URDF limit).
const FINGER_OPEN: f64 = 0.04;
/// Steps the grip settles for before the swing (s: 0.1).
const SETTLE_STEPS: usize = 50;
/// The joints that swing, and their sense (+1: forward).
const SWING: [(usize, f64); 3] = [(1, 1.0), (3, -1.0), (5, -1.0)];
/// The joints held still in the pitch's plane (3, 5) and the hand's roll (7), which turns
/// the fingers to close sideways (rad).
const HOLD: [(usize, f64); 3] = [(2, 0.0), (4, 0.0), (6, std::f64::consts::FRAC_PI_4)];

/// The Panda, its world and the ball; see the module documentation.
#[derive(Debug, Clone)]
pub(super) struct PandaPitcher {
    world: ObjectWorld,
    start: ObjectWorld,
    ball: ObjectHandle,
    model: RobotModel,
    kinematics: KinematicTree,
    frames: Vec<Frame>,
    grasp: LinkId,
    motors: VelocityMotors,
    radius: f64,
}

/// What a throw did, for the pitch's outcome.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Throw {
    /// The waist angle at release (rad; at the end of the swing if it never released).
    pub waist: f64,
    /// The ball's position and velocity when the fingers began to open (world, m, m/s),
    /// and its flight from there on; `None` if the shoulder never reached the release
    /// angle.
    pub release: Option<([f64; 3], [f64; 3], BallFlight)>,
    /// The ball's centre when the throw ended (world, m).
    pub ball: [f64; 3],
    /// The largest distance of the ball's centre from the grasp point between the grip's
    /// settling and the release (m): how far it slipped in the hand.
    pub slip: f64,
}

impl PandaPitcher {
    /// The arm at its wind-up with a ball of `mass` (kg) and `diameter` (m) in its hand.
    pub(super) fn new(mass: f64, diameter: f64) -> Result<PandaPitcher, EnvError> {
        let model = bundled::panda_gym();
        let base = Vector3::new(0.0, 0.0, BASE_HEIGHT);
        let arm = ArticulatedRobot::new(&model, TIMESTEP, Vector3::new(0.0, 0.0, -9.81))?;
        let (stiffness, damping, _) = FINGER_CONTACT;
        let finger = Material {
            lateral_friction: 1.0,
            spinning_friction: 0.001,
            ..Material::default()
        };
        let mut robot = WorldRobot::new(arm, &model, base)?;
        for name in ["panda_leftfinger", "panda_rightfinger"] {
            robot = robot
                .link_material(name, finger)?
                .link_compliance(name, stiffness, damping)?;
        }
        // No air drag or damping: the flight is ballistic. The ball never rests, so it
        // never sleeps.
        let settings = ObjectWorldSettings {
            linear_damping: 0.0,
            angular_damping: 0.0,
            sleep_steps: 0,
            ..ObjectWorldSettings::default()
        };
        let mut world = ObjectWorld::new(settings)?;
        let radius = diameter / 2.0;
        let ball = world.insert(
            ObjectBuilder::ball(radius)
                .name("ball")
                .mass(mass)
                .translation(0.5, 0.0, 1.0)
                .build()?,
        );
        world.set_robot(robot)?;
        let kinematics = KinematicTree::new(&model);
        let motors = VelocityMotors {
            // Each step asks for the velocity that closes the whole error (PyBullet's
            // motors with positionGain = velocityGain = 1), within the force limits.
            position_gain: 1.0,
            velocity_gain: 1.0,
            max_force: REACH_MOTOR_FORCES.to_vec(),
        };
        let mut pitcher = PandaPitcher {
            start: world.clone(),
            world,
            ball,
            grasp: model.end_effector(),
            frames: kinematics.frames_buffer(),
            kinematics,
            model,
            motors,
            radius,
        };
        // What a reset shows: wound up, the ball in the hand.
        let pose = pitcher.windup_pose(0.0, -1.2, -0.7);
        pitcher.place(&pose)?;
        pitcher.start = pitcher.world.clone();
        Ok(pitcher)
    }

    /// The arm at rest at `pose` with the ball at its grasp point.
    fn place(&mut self, pose: &[f64; 9]) -> Result<(), EnvError> {
        let at = self.grasp_point(pose)?;
        self.world
            .set_pose(self.ball, at, UnitQuaternion::identity())?;
        let robot = self.world.robot_mut().ok_or(no_robot())?;
        robot.arm_mut().set_state(pose, &[0.0; 9])?;
        Ok(())
    }

    /// The pitch's start pose: the wind-up with the waist and elbow at `waist`, `elbow`,
    /// the wrist turned for a clean release at shoulder angle `release`.
    pub(super) fn windup_pose(&mut self, waist: f64, release: f64, elbow: f64) -> [f64; 9] {
        let mut q = [0.0; 9];
        q[0] = waist;
        q[1] = WINDUP;
        q[3] = elbow;
        for (j, v) in HOLD {
            q[j] = v;
        }
        q[7] = self.radius;
        q[8] = self.radius;
        q[5] = self.best_wrist(q, release);
        q
    }

    /// The wrist angle at the wind-up (within its limits) whose hand, at the release pose,
    /// points its approach axis most nearly along the ball's velocity.
    fn best_wrist(&mut self, windup: [f64; 9], release: f64) -> f64 {
        // `panda_joint6` turns down by the swing's angle: start high enough to stay above
        // its lower limit (−0.0175) at the release, below its upper one (3.7525).
        let turn = release - WINDUP;
        let (lo, hi) = ((turn + 0.05).max(0.2), 3.7);
        let mut best = (f64::NEG_INFINITY, lo);
        for k in 0..=68 {
            let q6 = lo + (hi - lo) * k as f64 / 68.0;
            let mut q = windup;
            q[5] = q6;
            for (j, s) in SWING {
                q[j] += s * turn;
            }
            let score = self.alignment(&q);
            if score > best.0 {
                best = (score, q6);
            }
        }
        best.1
    }

    /// cos of the angle between the hand's approach axis and the grasp point's velocity
    /// under a unit-rate swing, at pose `q`.
    fn alignment(&mut self, q: &[f64; 9]) -> f64 {
        let point = |kin: &KinematicTree, frames: &mut Vec<Frame>, q: &[f64; 9], grasp| {
            kin.forward(q, frames)
                .ok()
                .and_then(|_| frames.get(grasp).copied())
        };
        let g = self.grasp.index();
        let Some(f0) = point(&self.kinematics, &mut self.frames, q, g) else {
            return f64::NEG_INFINITY;
        };
        let h = 1e-6;
        let mut qh = *q;
        for (j, s) in SWING {
            qh[j] += s * h;
        }
        let Some(f1) = point(&self.kinematics, &mut self.frames, &qh, g) else {
            return f64::NEG_INFINITY;
        };
        let v = (f1.translation - f0.translation) / h;
        let approach = f0.rotation * Vector3::z();
        approach.dot(&v) / v.norm().max(1e-12)
    }

    /// The ball in the hand at pose `q`: the grasp point (world frame).
    fn grasp_point(&mut self, q: &[f64; 9]) -> Result<Vector3<f64>, EnvError> {
        self.kinematics.forward(q, &mut self.frames)?;
        let f = self.frames[self.grasp.index()];
        Ok(f.translation + Vector3::new(0.0, 0.0, BASE_HEIGHT))
    }

    /// Throw: wind up at `pose`, settle the grip, swing at `velocity`, release when the
    /// shoulder passes `release`, and follow the ball until it crosses `plane_x` or falls
    /// to the floor (at most `max_flight` s).
    pub(super) fn throw(
        &mut self,
        pose: [f64; 9],
        velocity: f64,
        release: f64,
        plane_x: f64,
        max_flight: f64,
    ) -> Result<Throw, EnvError> {
        self.world = self.start.clone();
        self.place(&pose)?;
        // The grip: the fingers squeeze the ball towards closed while the arm holds still.
        let mut targets = pose;
        targets[7] = 0.0;
        targets[8] = 0.0;
        for _ in 0..SETTLE_STEPS {
            self.world.step_robot(&targets, &self.motors)?;
        }
        // The swing.
        let max_swing = (3.0 / TIMESTEP) as usize;
        let mut released = None;
        let mut slip: f64 = 0.0;
        for _ in 0..max_swing {
            let q = self.positions()?;
            let b = Vector3::from(self.ball_position()?);
            slip = slip.max((b - self.grasp_point(&q)?).norm());
            if q[1] >= release {
                released = Some(q[0]);
                break;
            }
            // The shoulder asks for the velocity; the elbow and wrist follow its progress
            // (so the whip keeps its shape however the heavier shoulder lags).
            let next = q[1] + velocity * TIMESTEP;
            for (j, s) in SWING {
                targets[j] = pose[j] + s * (next - WINDUP);
            }
            self.world.step_robot(&targets, &self.motors)?;
        }
        let Some(waist) = released else {
            return Ok(Throw {
                waist: self.positions()?[0],
                release: None,
                ball: self.ball_position()?,
                slip,
            });
        };
        let (at, velocity) = (self.ball_position()?, self.ball_velocity()?);
        // The release: the fingers open, the swing joints stop where they are.
        let q = self.positions()?;
        for (j, _) in SWING {
            targets[j] = q[j];
        }
        targets[7] = FINGER_OPEN;
        targets[8] = FINGER_OPEN;
        let flight = ball_flight::follow(
            vec![at],
            0.0,
            plane_x,
            self.radius,
            TIMESTEP,
            (max_flight / TIMESTEP) as usize,
            || {
                self.world.step_robot(&targets, &self.motors)?;
                self.ball_position()
            },
        )?;
        Ok(Throw {
            waist,
            ball: self.ball_position()?,
            release: Some((at, velocity, flight)),
            slip,
        })
    }

    fn positions(&self) -> Result<[f64; 9], EnvError> {
        let robot = self.world.robot().ok_or(no_robot())?;
        let q = robot.arm().positions();
        Ok(std::array::from_fn(|i| q[i]))
    }

    fn ball_position(&self) -> Result<[f64; 3], EnvError> {
        Ok(self.world.object(self.ball)?.position().into())
    }

    fn ball_velocity(&self) -> Result<[f64; 3], EnvError> {
        Ok(self.world.object(self.ball)?.linear_velocity().into())
    }

    /// The model, and its links' world frames now.
    pub(super) fn robot_frames(&self) -> Result<(&RobotModel, Vec<Frame>), EnvError> {
        let q = self.positions()?;
        let mut frames = self.kinematics.frames_buffer();
        self.kinematics.forward(&q, &mut frames)?;
        let lift = Vector3::new(0.0, 0.0, BASE_HEIGHT);
        let frames = frames
            .iter()
            .map(|f| Frame {
                rotation: f.rotation,
                translation: f.translation + lift,
            })
            .collect();
        Ok((&self.model, frames))
    }

    /// The joint vector now.
    pub(super) fn joints(&self) -> Result<Vec<f64>, EnvError> {
        Ok(self.positions()?.to_vec())
    }

    /// Back at the wind-up, at rest (what every throw starts from anyway).
    pub(super) fn rest(&mut self) {
        self.world = self.start.clone();
    }

    /// The ball's centre now (world, m).
    pub(super) fn ball(&self) -> Result<[f64; 3], EnvError> {
        self.ball_position()
    }
}

fn no_robot() -> EnvError {
    EnvError::Sim(praxis_sim::SimError::InvalidParameter {
        field: "robot",
        value: 0.0,
        why: "the pitching world lost its robot",
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Friction alone holds the ball through the swing (it sinks into the compliant
    /// fingers by their squeeze and moves in them under the swing's loads: mm), and it
    /// leaves the hand once they open.
    #[test]
    fn the_fingers_hold_the_ball_by_friction_until_they_open() {
        let mut p = PandaPitcher::new(0.058, 0.067).unwrap();
        for (velocity, release, elbow) in [(4.5, -1.2, -0.3), (2.0, -1.0, -1.0), (5.0, -0.9, -0.6)]
        {
            let pose = p.windup_pose(0.0, release, elbow);
            let throw = p.throw(pose, velocity, release, 1.4, 2.0).unwrap();
            // Under the swing's loads the ball moves in the compliant grip by mm, no more.
            assert!(
                throw.slip < 0.01,
                "{velocity} {release} {elbow}: slipped {}",
                throw.slip
            );
            let (at, v, flight) = throw.release.unwrap();
            let hand = p.grasp_point(&p.positions().unwrap()).unwrap();
            let last = flight.trajectory.last().unwrap();
            let gone = (Vector3::from(*last) - hand).norm();
            assert!(
                gone > 0.3,
                "the ball stayed at the hand: {at:?} {v:?} → {last:?}"
            );
            assert!(v[0] > 0.5, "thrown forward: {v:?}");
        }
    }
}
