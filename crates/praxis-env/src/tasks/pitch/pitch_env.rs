//! `Pitch-v0` and `PandaPitch-v0`: the pitching world (the humanoid's, the Panda's) as a
//! one-step environment, so any learner of the env contract (PPO, SAC, a Python agent) can
//! be tried on the pitching task.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{K1, PitchOutcome, PitchWorld, PitchWorldConfig, TargetSquare, fitness};
use crate::config_value::field;
use crate::env::check_action;
use crate::render::{Camera, View, render};
use crate::seeding::derive_seed;
use crate::{BoxSpace, Env, EnvError, Info, Metadata, RenderMode, ResetOptions, RgbImage, Step};

/// The settings of [`PitchEnv`]: the world's (square, ball, noise) and where targets come
/// from. Read from its keys (`boards`, `noise_angle_deg`, `noise_velocity`) by
/// [`crate::read_config`].
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(from = "PitchEnvKeys")]
pub struct PitchEnvConfig {
    /// The world. The defaults are the pitching experiment's: actuator noise of 0.1° on
    /// each angle and 0.2 % of the velocity (keys `noise_angle_deg`, `noise_velocity`).
    pub world: PitchWorldConfig,
    /// The boards (1–9) whose centres are the targets, drawn uniformly at each reset (key
    /// `boards`, e.g. `1,3,5,7,9` for the paper's training boards; default all nine).
    pub boards: Vec<u8>,
    /// `none` or `rgb_array` (key `render_mode`).
    pub render_mode: RenderMode,
    /// Rendered image width (key `width`).
    pub width: usize,
    /// Rendered image height (key `height`).
    pub height: usize,
}

impl Default for PitchEnvConfig {
    fn default() -> Self {
        PitchEnvConfig {
            world: PitchWorldConfig {
                noise_angle: NOISE_ANGLE_DEG.to_radians(),
                noise_velocity: 0.002,
                ..PitchWorldConfig::default()
            },
            boards: (1..=9).collect(),
            render_mode: RenderMode::None,
            width: 320,
            height: 240,
        }
    }
}

/// The default actuator noise on each angle (°), the pitching experiment's.
const NOISE_ANGLE_DEG: f64 = 0.1;

/// The keys of [`PitchEnvConfig`] as given.
#[derive(serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
struct PitchEnvKeys {
    #[serde(deserialize_with = "boards")]
    boards: Vec<u8>,
    #[serde(deserialize_with = "field::non_negative")]
    noise_angle_deg: f64,
    #[serde(deserialize_with = "field::non_negative")]
    noise_velocity: f64,
    render_mode: RenderMode,
    #[serde(deserialize_with = "field::image_size")]
    width: usize,
    #[serde(deserialize_with = "field::image_size")]
    height: usize,
}

impl Default for PitchEnvKeys {
    fn default() -> Self {
        let c = PitchEnvConfig::default();
        PitchEnvKeys {
            boards: c.boards,
            noise_angle_deg: NOISE_ANGLE_DEG,
            noise_velocity: c.world.noise_velocity,
            render_mode: c.render_mode,
            width: c.width,
            height: c.height,
        }
    }
}

impl From<PitchEnvKeys> for PitchEnvConfig {
    fn from(k: PitchEnvKeys) -> Self {
        let d = PitchEnvConfig::default();
        PitchEnvConfig {
            world: PitchWorldConfig {
                noise_angle: k.noise_angle_deg.to_radians(),
                noise_velocity: k.noise_velocity,
                ..d.world
            },
            boards: k.boards,
            render_mode: k.render_mode,
            width: k.width,
            height: k.height,
        }
    }
}

/// Board numbers 1–9.
fn boards<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<u8>, D::Error> {
    let v = <Vec<u8> as serde::Deserialize>::deserialize(d)
        .map_err(|_| serde::de::Error::custom("expected board numbers 1-9, comma separated"))?;
    if v.is_empty() || v.iter().any(|b| !(1..=9).contains(b)) {
        return Err(serde::de::Error::custom(
            "expected board numbers 1-9, comma separated",
        ));
    }
    Ok(v)
}

/// The pitching task of seed 000 as an env: each episode is one pitch.
///
/// * Observation: the target in square coordinates (u, v) ∈ [0, 1]² (u left to right, v
///   top to bottom as seen from the robot; a board's centre at 1/6, 1/2 or 5/6).
/// * Action: the paper's four motor parameters (velocity, waist angle w, release angle,
///   elbow angle), each scaled to [−1, 1] over its range.
/// * Reward: Eq 9, `1/(0.1 + d) + 200/(1 + |w|)` (w in revolutions), `d` the distance from
///   the target in square coordinates.
/// * Info: `landing` (u, v), `distance`, `waist_angle` (rad, as the encoder read it),
///   `board` (1–9, 0 off the square), `on_square`, `is_success` (the target's board was
///   hit), `reward_accuracy` and `reward_waist` (Eq 9's terms).
/// * Every step terminates the episode; reset draws the next target.
/// * Rendering (`render_mode = rgb_array`): the pitcher, the nine boards (the target's
///   green, the one hit orange), and after the pitch the ball's flight and where it landed.
pub struct PitchEnv {
    world: PitchWorld,
    boards: Vec<u8>,
    rng: ChaCha8Rng,
    target: [f64; 2],
    ready: bool,
    action_space: BoxSpace,
    observation_space: BoxSpace,
    render_mode: RenderMode,
    camera: Camera,
    /// The last pitch of the episode (for rendering; `None` after a reset).
    last: Option<PitchOutcome>,
}

impl std::fmt::Debug for PitchEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PitchEnv")
            .field("boards", &self.boards)
            .field("target", &self.target)
            .finish_non_exhaustive()
    }
}

impl PitchEnv {
    /// The env on a world.
    pub fn new(config: PitchEnvConfig) -> Result<PitchEnv, EnvError> {
        if config.boards.is_empty() {
            return Err(EnvError::BadConfigValue {
                env: config.world.pitcher.env_id().into(),
                key: "boards".into(),
                value: String::new(),
                why: "name at least one board".into(),
            });
        }
        Ok(PitchEnv {
            world: PitchWorld::new(config.world)?,
            boards: config.boards,
            rng: ChaCha8Rng::seed_from_u64(0),
            target: TargetSquare::board_center(5).unwrap_or([0.5, 0.5]),
            ready: false,
            action_space: BoxSpace::uniform(4, -1.0, 1.0),
            observation_space: BoxSpace::uniform(2, 0.0, 1.0),
            render_mode: config.render_mode,
            camera: Camera {
                // Behind the pitcher's throwing side and above, looking down the throw at
                // the square.
                eye: [-1.5, -2.3, 1.7],
                target: [0.7, -0.15, 0.75],
                fov_y_deg: 50.0,
                width: config.width,
                height: config.height,
            },
            last: None,
        })
    }

    /// Pitches thrown so far (the cost of learning, as the paper counts it).
    pub fn pitches(&self) -> u64 {
        self.world.pitches()
    }

    /// The current target (square coordinates).
    pub fn target(&self) -> [f64; 2] {
        self.target
    }
}

impl Env for PitchEnv {
    fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
    ) -> Result<(Vec<f64>, Info), EnvError> {
        if let Some(s) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(derive_seed(s, 0, 1));
            self.world.reseed(derive_seed(s, 0, 2));
        }
        self.target = match options.target {
            Some([u, v, _]) => [u.clamp(0.0, 1.0), v.clamp(0.0, 1.0)],
            None => {
                let board = self.boards[self.rng.random_range(0..self.boards.len())];
                TargetSquare::board_center(board).unwrap_or([0.5, 0.5])
            }
        };
        self.ready = true;
        self.last = None;
        self.world.rest();
        let mut info = Info::new();
        info.number(
            "target_board",
            f64::from(TargetSquare::board_at(self.target).unwrap_or(0)),
        );
        Ok((self.target.to_vec(), info))
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        check_action(&self.action_space, action)?;
        if !self.ready {
            return Err(EnvError::NeedsReset {
                when: "before reset() or after the episode ended",
            });
        }
        let x: [f64; 4] = std::array::from_fn(|i| 0.5 * (action[i].clamp(-1.0, 1.0) + 1.0));
        let outcome = self.world.pitch_normalized(&x)?;
        let d = outcome.distance_to(self.target);
        let reward = fitness(d, outcome.waist_angle);
        let accuracy = K1 / (0.1 + d);
        let board = outcome.board;
        let mut info = Info::new();
        info.vector("landing", outcome.square.to_vec())
            .number("distance", d)
            .number("waist_angle", outcome.waist_angle)
            .number("board", f64::from(board.unwrap_or(0)))
            .flag("on_square", outcome.on_square)
            .flag(
                "is_success",
                board.is_some() && board == TargetSquare::board_at(self.target),
            )
            .number("reward_accuracy", accuracy)
            .number("reward_waist", reward - accuracy);
        self.ready = false;
        // Kept for the view (the flight and the hit board), whatever the render mode.
        self.last = Some(outcome);
        Ok(Step {
            obs: self.target.to_vec(),
            reward,
            terminated: true,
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
            render_fps: 1.0,
        }
    }
    fn render(&mut self) -> Result<Option<RgbImage>, EnvError> {
        if self.render_mode == RenderMode::None {
            return Ok(None);
        }
        Ok(Some(render(
            &self.camera,
            &self.current_view()?.primitives(),
        )))
    }
    fn view(&mut self) -> Result<Option<View<'_>>, EnvError> {
        self.current_view().map(Some)
    }
    fn id(&self) -> &str {
        self.world.config().pitcher.env_id()
    }
}

impl PitchEnv {
    /// What the env shows: [`PitchWorld::view`] of the target and the last pitch.
    fn current_view(&self) -> Result<View<'_>, EnvError> {
        self.world.view(self.target, self.last.as_ref())
    }
}
