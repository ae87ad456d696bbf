//! The pitching game of seed 000: a humanoid pitches a tennis ball at a 3×3 target square.
//!
//! The paper's four motor parameters map onto the bundled pitcher
//! (`praxis_robot::bundled::pitcher`) as follows:
//!
//! | paper      | pitcher joint      | meaning                                                    | default range   |
//! |------------|--------------------|------------------------------------------------------------|-----------------|
//! | velocity   | `pitcher_shoulder` | swing speed of the shoulder (velocity loop)                | 4–16 rad/s      |
//! | angle 1    | `pitcher_waist`    | waist turning angle w, held during the swing (+ = left)    | ±30°            |
//! | angle 2    | `pitcher_shoulder` | shoulder angle at release (0 = arm straight up, + = forward) | −60°…+40°     |
//! | angle 3    | `pitcher_elbow`    | elbow angle held during the swing (− = forearm trailing)   | −80°…0°         |
//!
//! A pitch: the robot stands with the waist and elbow at angles 1 and 3 and the arm wound
//! up behind its head (shoulder −120°); the shoulder swings forward at the commanded
//! velocity; when it passes angle 2 the hand opens and the ball flies under gravity and
//! quadratic air drag (rapier; `F = −½ρC_dA|v|v`). The ball's crossing of the square's
//! plane is read by two 320 × 240 cameras ([`SquareCameras`]) and normalised to square
//! coordinates ([`TargetSquare`]). Actuator noise (seeded) perturbs every executed
//! parameter; [`PitchWorld::pitches`] counts every pitch. The grip is kinematic: the ball
//! rides on the hand's ball seat (its 58 g are not felt by the arm) and is released at the
//! interpolated instant the shoulder passes angle 2, with the seat's velocity.

pub use self::fitness::{K1, K2, fitness, in_centre_column, waist_agrees};
pub use self::motor_params::{MotorParams, MotorRanges};
pub use self::pitch_env::{PitchEnv, PitchEnvConfig};
pub use self::pitch_world::{NoiseState, PitchOutcome, PitchWorld, PitchWorldConfig, Pitcher};
pub use self::square_cameras::{CameraReading, SquareCameras};
pub use self::target_square::TargetSquare;

mod ball_flight;
mod fitness;
mod motor_params;
mod panda_pitcher;
mod pitch_env;
mod pitch_world;
mod square_cameras;
mod target_square;
