//! The energy of a sample (thesis Eq 3.6–3.10): the work the joint motors do to move the
//! arm from rest to the sample's pose, from a dynamic simulation in which praxis applies —
//! and so knows — every joint torque: praxis's joint-space dynamics
//! ([`praxis_sim::ArticulatedRobot`], the same controller as on rapier, the disabled joints
//! welded; no contacts are needed for a move in free space).

use praxis_robot::{DofMask, RobotModel};
use praxis_sim::{ArticulatedRobot, ControlMode, JointController};

use crate::DataError;

/// How the move to a pose is simulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyConfig {
    /// Physics timestep (s).
    pub timestep: f64,
    /// Controller updates (physics substeps) per timestep: at one, the velocity loop of a
    /// stretched arm oscillates (its inertia is far from the rest pose's).
    pub substeps: usize,
    /// The move stops after this long even when it has not settled (s).
    pub max_seconds: f64,
    /// Settled when every enabled joint is within this of its target (rad or m)…
    pub position_tolerance: f64,
    /// …and slower than this (rad/s or m/s).
    pub velocity_tolerance: f64,
}

impl Default for EnergyConfig {
    fn default() -> Self {
        EnergyConfig {
            timestep: 1.0 / 240.0,
            substeps: 4,
            max_seconds: 4.0,
            position_tolerance: 5e-3,
            velocity_tolerance: 1e-2,
        }
    }
}

impl EnergyConfig {
    /// One line describing the computation (the file's `energy_definition` attribute).
    pub fn definition(&self) -> String {
        format!(
            "sum over substeps of |tau*omega*dt| (J) of the enabled joints, moving from the rest pose \
             under praxis's position controller with gravity compensation (joint-space dynamics, dt = {:.6} s, {} substeps) \
             until within {} of the target and slower than {}/s, or {} s",
            self.timestep,
            self.substeps,
            self.position_tolerance,
            self.velocity_tolerance,
            self.max_seconds
        )
    }

    fn check(&self) -> Result<(), DataError> {
        let positive = [
            ("energy timestep", self.timestep),
            ("energy max_seconds", self.max_seconds),
            ("energy position_tolerance", self.position_tolerance),
            ("energy velocity_tolerance", self.velocity_tolerance),
        ];
        if self.substeps == 0 {
            return Err(DataError::Config {
                field: "energy",
                why: "substeps must be at least 1".into(),
            });
        }
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(DataError::Config {
                    field: "energy",
                    why: format!("{field} must be positive, got {v}"),
                });
            }
        }
        Ok(())
    }
}

/// A simulated arm that measures the energy of moves from rest; one per worker thread.
pub struct EnergySim {
    arm: ArticulatedRobot,
    controller: JointController,
    mask: DofMask,
    rest: Vec<f64>,
    config: EnergyConfig,
}

impl std::fmt::Debug for EnergySim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EnergySim")
            .field("config", &self.config)
            .finish()
    }
}

impl EnergySim {
    /// `model` at rest, the joints of `mask` position-controlled (the others welded).
    pub fn new(
        model: &RobotModel,
        mask: DofMask,
        config: EnergyConfig,
    ) -> Result<EnergySim, DataError> {
        config.check()?;
        let arm = ArticulatedRobot::new(
            model,
            config.timestep / config.substeps as f64,
            nalgebra::Vector3::new(0.0, 0.0, -9.81),
        )?;
        Ok(EnergySim {
            arm,
            controller: JointController {
                mode: ControlMode::Position,
                ..Default::default()
            },
            mask,
            rest: model.rest_pose().to_vec(),
            config,
        })
    }

    /// The energy (J) of moving from rest to the enabled joints' values `q`, and whether
    /// the move settled within `max_seconds`.
    pub fn energy(&mut self, q: &[f64]) -> Result<(f64, bool), DataError> {
        let zero = vec![0.0; self.rest.len()];
        self.arm.set_state(&self.rest, &zero)?;
        self.arm.lock_disabled(&self.mask);
        let mut targets = self.rest.clone();
        self.mask.expand(q, &self.rest, &mut targets)?;
        let steps = (self.config.max_seconds / self.config.timestep).ceil() as usize;
        let mut energy = 0.0;
        for _ in 0..steps {
            for _ in 0..self.config.substeps {
                self.arm.step_controlled(&targets, &self.controller)?;
                energy += self.arm.step_energy_abs();
            }
            let (pos, vel) = (self.arm.positions(), self.arm.velocities());
            let settled = self.mask.indices().iter().zip(q).all(|(&i, target)| {
                (pos[i] - target).abs() < self.config.position_tolerance
                    && vel[i].abs() < self.config.velocity_tolerance
            });
            if settled {
                return Ok((energy, true));
            }
        }
        Ok((energy, false))
    }
}
