//! How a robot's enabled joints are driven: praxis computes every joint torque itself
//! (rapier's multibody motors do not report their impulses), so the applied torque τ and
//! the work Σ τ·ω·Δt are known exactly.

/// What the controller's targets mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ControlMode {
    /// Targets are joint positions (rad or m).
    Position,
    /// Targets are joint velocities (rad/s or m/s).
    Velocity,
    /// Targets are joint torques/forces (N·m or N), applied as given (clamped to the effort limit).
    Torque,
}

impl ControlMode {
    /// The name used in configs and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            ControlMode::Position => "position",
            ControlMode::Velocity => "velocity",
            ControlMode::Torque => "torque",
        }
    }
}

/// A joint controller with gravity compensation:
///
/// ```text
/// v* = clamp(position_gain · (q* − q), ±v_max)      (position mode)
/// v* = clamp(target, ±v_max)                         (velocity mode)
/// τ  = clamp(g(q) + M_ii · bandwidth · (v* − q̇), ±effort)
/// ```
///
/// where `g(q)` is the model's gravity torque (RNEA) and `M_ii` the diagonal of the mass
/// matrix at the rest pose, so every joint has the same velocity-loop bandwidth. The
/// velocity and effort limits are the URDF's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointController {
    /// The control mode.
    pub mode: ControlMode,
    /// Position error → velocity command gain (1/s).
    pub position_gain: f64,
    /// Velocity-loop bandwidth (rad/s).
    pub bandwidth: f64,
    /// Whether the model's gravity torques are added (as Franka's torque interface does).
    pub gravity_compensation: bool,
}

impl Default for JointController {
    fn default() -> Self {
        JointController {
            mode: ControlMode::Position,
            position_gain: 20.0,
            bandwidth: 60.0,
            gravity_compensation: true,
        }
    }
}

impl JointController {
    /// The torque for one joint.
    #[allow(clippy::too_many_arguments)]
    pub fn torque(
        &self,
        target: f64,
        q: f64,
        qd: f64,
        gravity: f64,
        inertia: f64,
        max_velocity: f64,
        max_effort: f64,
    ) -> f64 {
        let g = if self.gravity_compensation {
            gravity
        } else {
            0.0
        };
        let tau = match self.mode {
            ControlMode::Torque => target,
            ControlMode::Position | ControlMode::Velocity => {
                let v = match self.mode {
                    ControlMode::Position => self.position_gain * (target - q),
                    _ => target,
                }
                .clamp(-max_velocity, max_velocity);
                g + inertia * self.bandwidth * (v - qd)
            }
        };
        tau.clamp(-max_effort, max_effort)
    }
}
