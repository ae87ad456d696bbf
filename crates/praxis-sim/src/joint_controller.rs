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

/// A model-based (computed-torque) joint controller:
///
/// ```text
/// v* = clamp(position_gain · (q* − q), ±v_max)      (position mode)
/// v* = clamp(target, ±v_max)                         (velocity mode)
/// a* = bandwidth · (v* − q̇)
/// (each gain k applied as (1 − e^(−k·Δt))/Δt: exact per update, at most 1/Δt)
/// τ  = clamp(M(q) a* + C(q, q̇) q̇ + g(q), ±effort)
/// ```
///
/// `M(q) a* + C(q, q̇) q̇ + g(q)` is one recursive Newton–Euler pass of the robot model
/// (without `g` when gravity compensation is off). Using the full mass matrix, not its
/// diagonal, gives every motion of the arm the same velocity-loop bandwidth: with
/// independent per-joint loops, nearly parallel joints (the Panda's 1 and 3 in its
/// neutral pose) form a light null-space mode whose loop gain is far above the step's
/// stability limit, and the two joints chatter at their effort limits against each other.
/// The velocity and effort limits are the URDF's.
///
/// [`Coupling::Independent`] instead runs one servo loop per joint,
/// `τᵢ = gᵢ(q) + Mᵢᵢ(rest) · bandwidth · (v*ᵢ − q̇ᵢ)` with the gains as given — the hobby
/// servos of a small humanoid such as the pitcher.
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
    /// Computed torque over the whole arm, or independent per-joint servo loops.
    pub coupling: Coupling,
}

/// How the joints' loops are coupled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coupling {
    /// One model-based loop over all joints (M(q), Coriolis, gravity; exact discretisation).
    #[default]
    ComputedTorque,
    /// A servo per joint: its own gain on the rest pose's diagonal inertia, gravity
    /// feed-forward, the gains applied as given.
    Independent,
}

impl Default for JointController {
    fn default() -> Self {
        JointController {
            mode: ControlMode::Position,
            position_gain: 20.0,
            bandwidth: 60.0,
            gravity_compensation: true,
            coupling: Coupling::ComputedTorque,
        }
    }
}

impl JointController {
    /// The commanded joint acceleration a* of one joint in position or velocity mode
    /// (`None` in torque mode, where the target is the torque itself), for a controller
    /// update every `dt` seconds.
    ///
    /// Each gain k is applied as (1 − e^(−k·dt))/dt, the exact discretisation of its
    /// first-order loop: the error shrinks by e^(−k·dt) per update as in continuous time,
    /// so the response hardly depends on the timestep, and a coarse timestep stays stable
    /// (the plain discrete loop `e ← (1 − k·dt)·e` overshoots for k·dt > 1 and diverges
    /// for k·dt > 2).
    pub fn acceleration(
        &self,
        target: f64,
        q: f64,
        qd: f64,
        max_velocity: f64,
        dt: f64,
    ) -> Option<f64> {
        // The exact discretisation of a first-order loop: per update the error shrinks by
        // e^(−gain·dt), as in continuous time, whatever dt (and never overshoots). A servo
        // (independent coupling) applies its gains as given.
        let discrete = |gain: f64| match self.coupling {
            Coupling::ComputedTorque => -(-gain * dt).exp_m1() / dt,
            Coupling::Independent => gain,
        };
        let v = match self.mode {
            ControlMode::Torque => return None,
            ControlMode::Position => discrete(self.position_gain) * (target - q),
            ControlMode::Velocity => target,
        }
        .clamp(-max_velocity, max_velocity);
        Some(discrete(self.bandwidth) * (v - qd))
    }
}

impl JointController {
    /// The joint torques of the control law — the one law every backend applies — from
    /// each joint's commanded acceleration a*ᵢ ([`JointController::acceleration`]; `None`
    /// in torque mode, where the target is the torque), its held torque hᵢ and its
    /// inertial torque mᵢ:
    ///
    /// - [`Coupling::ComputedTorque`]: h the bias (Coriolis and gravity terms, or without
    ///   gravity unless `gravity_compensation`), m = (M(q) a*)ᵢ; τ = h + s·m with the
    ///   largest s ≤ 1 that keeps every joint within its effort limit, so the commanded
    ///   acceleration keeps its direction in joint space (clamping joints one by one would
    ///   leave the others' coupling torques computed for accelerations the clamped joint
    ///   cannot reach, and drive them away);
    /// - [`Coupling::Independent`]: h = gᵢ(q) with `gravity_compensation` (else 0),
    ///   m = Mᵢᵢ(rest)·a*ᵢ; τ = h + m.
    ///
    /// Every torque is then clamped to its joint's effort limit.
    pub fn torques(
        &self,
        accel: &[Option<f64>],
        targets: &[f64],
        held: &[f64],
        inertial: &[f64],
        max_effort: &[f64],
        tau: &mut [f64],
    ) {
        let scale = match self.coupling {
            Coupling::ComputedTorque => effort_scale(
                (0..accel.len())
                    .filter(|&i| accel[i].is_some())
                    .map(|i| (inertial[i], held[i], max_effort[i])),
            ),
            Coupling::Independent => 1.0,
        };
        for i in 0..tau.len() {
            let t = match accel[i] {
                Some(_) => held[i] + scale * inertial[i],
                None => targets[i],
            };
            tau[i] = t.clamp(-max_effort[i], max_effort[i]);
        }
    }
}

/// The largest s ≤ 1 for which τ = bias + s·(M a*) keeps every joint within its effort
/// limit, from each joint's (inertial torque M a*, bias torque, limit): the computed-torque
/// law scales the whole commanded acceleration, so it keeps its direction in joint space.
/// A joint whose bias alone exceeds its limit does not constrain s (it saturates anyway).
fn effort_scale(joints: impl Iterator<Item = (f64, f64, f64)>) -> f64 {
    joints.fold(1.0f64, |scale, (m, h, limit)| {
        if h.abs() < limit && m != 0.0 {
            let room = if m > 0.0 { limit - h } else { -limit - h };
            scale.min(room / m)
        } else {
            scale
        }
    })
}
