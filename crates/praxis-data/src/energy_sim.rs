//! The energy of a sample (thesis Eq 3.6–3.10): the work the joint motors do to move the
//! arm from rest to the sample's pose, from a dynamic simulation (rapier) in which praxis
//! applies — and so knows — every joint torque.

use praxis_robot::{DofMask, RobotModel};
use praxis_sim::{
    ControlMode, JointController, RobotHandle, Scene, SceneSnapshot, SimRobotBuilder, WorldBuilder,
};

use crate::DataError;

/// How the move to a pose is simulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyConfig {
    /// Physics timestep (s).
    pub timestep: f64,
    /// Controller updates (rapier substeps) per timestep: at one, the velocity loop of a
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
             under praxis's position controller with gravity compensation (rapier, dt = {:.6} s, {} substeps) \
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
    scene: Scene,
    robot: RobotHandle,
    rest: SceneSnapshot,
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
    /// A scene with `model` on the floor, the joints of `mask` position-controlled.
    pub fn new(
        model: &RobotModel,
        mask: DofMask,
        config: EnergyConfig,
    ) -> Result<EnergySim, DataError> {
        config.check()?;
        let world = WorldBuilder::new()
            .timestep(config.timestep)
            .substeps(config.substeps)
            .build()?;
        let mut scene = Scene::new(world);
        let robot = scene.add_robot(SimRobotBuilder::new(model).dof_mask(mask).controller(
            JointController {
                mode: ControlMode::Position,
                ..Default::default()
            },
        ))?;
        let rest = scene.snapshot();
        Ok(EnergySim {
            scene,
            robot,
            rest,
            config,
        })
    }

    /// The energy (J) of moving from rest to the enabled joints' values `q`, and whether
    /// the move settled within `max_seconds`.
    pub fn energy(&mut self, q: &[f64]) -> Result<(f64, bool), DataError> {
        self.scene.restore(&self.rest);
        self.scene.robot_mut(self.robot)?.set_targets(q)?;
        let steps = (self.config.max_seconds / self.config.timestep).ceil() as usize;
        let mut energy = 0.0;
        for _ in 0..steps {
            self.scene.step()?;
            let s = self.scene.robot(self.robot)?.state();
            energy += s.step_energy_abs;
            let settled =
                s.q.iter()
                    .zip(q)
                    .all(|(a, b)| (a - b).abs() < self.config.position_tolerance)
                    && s.qd
                        .iter()
                        .all(|v| v.abs() < self.config.velocity_tolerance);
            if settled {
                return Ok((energy, true));
            }
        }
        Ok((energy, false))
    }
}
