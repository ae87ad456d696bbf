//! The settings of `PandaEnv-v0` and `PandaTargetEnv-v0` (`PandaConfig`, read from the
//! env's key/value pairs with `deny_unknown_fields`) and their option types.

use praxis_sim::ControlMode;

use super::super::Physics;
use crate::config_value::field;
use crate::render::Camera;
use crate::{EnvError, RenderMode};

/// How a step is computed (key `sim`: `dynamic` or `reset-based`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SimMode {
    /// Physics: the controller tracks the action for `frame_skip` world steps.
    Dynamic,
    /// Reset-based simulation (thesis §2.5): the joints are set to the position action
    /// directly and the final state is computed by FK and the collision check, without
    /// stepping (position control only). τ reports the holding (gravity) torques.
    #[serde(alias = "reset_based", alias = "rbs")]
    ResetBased,
}

/// Where targets come from (key `targets`: `box` or `reachable`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetMode {
    /// Uniform in the box of Eq 2.4: −0.5 ≤ x, y < 0.5, 0 ≤ z < 0.5 (another robot's
    /// workspace box, see [`PandaEnv`](super::PandaEnv)).
    Box,
    /// FK of a random joint vector of the enabled DoFs within limits, kept when it lies in
    /// the box and the pose is collision-free (every target can be reached).
    Reachable,
}

/// The reward (thesis §3.3.2); `W` is the energy spent in the step, Σ|τ·ω·Δt| (J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reward {
    /// Eq 3.16: `z_gripper − clip(log10 W, 0, w_max)/w_max · k`.
    Lift {
        /// W_max.
        w_max: f64,
        /// k.
        k: f64,
    },
    /// Eq 3.18: `1 − |target − gripper| − clip(log10 W, 0, w_max)/w_max · k`.
    DistanceEnergy {
        /// W_max.
        w_max: f64,
        /// k.
        k: f64,
    },
    /// Eq 3.19: `1 − |target − gripper|`.
    Distance,
}

/// Which reward (key `reward`; the thesis's equation numbers are accepted too).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RewardKind {
    /// Eq 3.16.
    #[serde(alias = "3.16")]
    Lift,
    /// Eq 3.18.
    #[serde(alias = "3.18")]
    DistanceEnergy,
    /// Eq 3.19.
    #[serde(alias = "3.19")]
    Distance,
}

/// Joint targets the Panda envs take: `position` or `velocity`.
fn position_or_velocity<'de, D: serde::Deserializer<'de>>(d: D) -> Result<ControlMode, D::Error> {
    #[derive(serde::Deserialize)]
    #[serde(rename_all = "lowercase")]
    enum Control {
        Position,
        Velocity,
    }
    Ok(match <Control as serde::Deserialize>::deserialize(d)? {
        Control::Position => ControlMode::Position,
        Control::Velocity => ControlMode::Velocity,
    })
}

/// The configuration of the Panda environments: its keys are the fields, read from
/// `key=value` pairs or Python's keyword arguments by [`crate::read_config`].
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PandaConfig {
    /// The robot (key `robot`): a bundled name (`panda`, the default) or a URDF file. Any
    /// serial arm works: its joints, limits, collision shapes and dynamics come from the
    /// URDF, and its targets from its own workspace (see `targets`).
    pub robot: Option<String>,
    /// The link whose origin reaches for the target (key `ee_link`; default the robot's
    /// end effector: the bundled Panda's grasp point, a URDF's deepest link).
    pub ee_link: Option<String>,
    /// Folders holding ROS packages for a URDF's `package://` meshes, `:`-separated (key
    /// `package_path`; the URDF's own folder and those above it are searched first).
    pub package_path: Option<String>,
    /// Enabled joints (names or aliases); `None` (`all`): every movable joint (the Panda's
    /// nine).
    #[serde(deserialize_with = "field::dof")]
    pub dof: Option<Vec<String>>,
    /// `position` or `velocity` targets (key `control`).
    #[serde(deserialize_with = "position_or_velocity")]
    pub control: ControlMode,
    /// `dynamic` or `reset-based` (key `sim`).
    pub sim: SimMode,
    /// The dynamic simulation's backend (key `physics`): `articulated` (default: praxis's
    /// joint-space dynamics, allocation-free, several times faster) or `rapier` (rapier's
    /// multibody under the same controller). The scene holds only the robot, the floor and
    /// the target, so both give the same observations, rewards, termination and info.
    pub physics: Physics,
    /// `box` or `reachable` (key `targets`); `None`: box with all DoFs, reachable otherwise.
    pub targets: Option<TargetMode>,
    /// `lift` (3.16), `distance-energy` (3.18) or `distance` (3.19) (key `reward`);
    /// `None`: lift without a target, distance with one.
    pub reward: Option<RewardKind>,
    /// W_max of the energy penalty (key `w_max`; default 1).
    #[serde(deserialize_with = "field::positive_opt")]
    pub w_max: Option<f64>,
    /// k of the energy penalty (key `k`; default 1).
    #[serde(deserialize_with = "field::positive_opt")]
    pub k: Option<f64>,
    /// Physics timestep (s) (key `timestep`).
    #[serde(deserialize_with = "field::positive")]
    pub timestep: f64,
    /// Controller updates (rapier steps) per timestep (key `substeps`).
    #[serde(deserialize_with = "field::count")]
    pub substeps: usize,
    /// Rapier solver iterations per rapier step (key `solver_iterations`).
    #[serde(deserialize_with = "field::count")]
    pub solver_iterations: usize,
    /// Physics timesteps per env step (key `frame_skip`).
    #[serde(deserialize_with = "field::count")]
    pub frame_skip: usize,
    /// `none` or `rgb_array` (key `render_mode`).
    pub render_mode: RenderMode,
    /// Rendered image size (keys `width`, `height`).
    #[serde(deserialize_with = "field::image_size")]
    pub width: usize,
    /// Rendered image height.
    #[serde(deserialize_with = "field::image_size")]
    pub height: usize,
    /// Camera position (key `camera_eye=x,y,z`).
    #[serde(deserialize_with = "field::point")]
    pub camera_eye: [f64; 3],
    /// Point the camera looks at (key `camera_target=x,y,z`).
    #[serde(deserialize_with = "field::point")]
    pub camera_target: [f64; 3],
    /// Whether the task has a target (set by the registry: PandaTargetEnv).
    #[serde(skip)]
    pub with_target: bool,
    /// Append the gripper position and, with a target, target − gripper to the observation
    /// (key `observe_gripper`, `true` or `false`; default false: the thesis's Eq 2.3/2.5).
    pub observe_gripper: bool,
    /// Actions in [−1, 1] per joint, mapped linearly onto the joint range (position
    /// control) or ±the velocity limit (velocity control) (key `normalize_action`, `true` or
    /// `false`; default false: the thesis's actions in radians and rad/s). Actions outside
    /// [−1, 1] are clipped first.
    pub normalize_action: bool,
}

impl Default for PandaConfig {
    fn default() -> Self {
        PandaConfig {
            robot: None,
            ee_link: None,
            package_path: None,
            dof: None,
            control: ControlMode::Position,
            sim: SimMode::Dynamic,
            physics: Physics::Articulated,
            targets: None,
            reward: None,
            w_max: None,
            k: None,
            timestep: 1.0 / 240.0,
            substeps: 1,
            solver_iterations: 1,
            frame_skip: 10,
            render_mode: RenderMode::None,
            width: 320,
            height: 240,
            camera_eye: Camera::default().eye,
            camera_target: Camera::default().target,
            with_target: true,
            observe_gripper: false,
            normalize_action: false,
        }
    }
}

impl PandaConfig {
    /// The reward the config asks for (its kind, with the energy penalty's W_max and k).
    pub fn resolved_reward(&self, env: &str) -> Result<Reward, EnvError> {
        let kind = self.reward.unwrap_or(if self.with_target {
            RewardKind::Distance
        } else {
            RewardKind::Lift
        });
        let (w_max, k) = (self.w_max.unwrap_or(1.0), self.k.unwrap_or(1.0));
        Ok(match kind {
            RewardKind::Lift => Reward::Lift { w_max, k },
            RewardKind::DistanceEnergy => Reward::DistanceEnergy { w_max, k },
            RewardKind::Distance if self.w_max.is_some() || self.k.is_some() => {
                return Err(EnvError::BadConfigValue {
                    env: env.to_owned(),
                    key: if self.w_max.is_some() { "w_max" } else { "k" }.into(),
                    value: self.w_max.or(self.k).unwrap_or_default().to_string(),
                    why: "the distance reward (3.19) has no energy penalty".into(),
                });
            }
            RewardKind::Distance => Reward::Distance,
        })
    }
}
