//! The physics world: rapier3d bodies, colliders and multibody joints, gravity and time.

use rapier3d::prelude::*;

use crate::SimError;

/// A rapier3d world with a fixed timestep split into substeps.
///
/// z is up, as in URDF. Each call of [`Scene::step`](crate::Scene::step) advances `timestep` seconds in
/// `substeps` equal rapier steps (robots apply their controllers once per substep).
pub struct World {
    pub(crate) physics: PhysicsWorld,
    pub(crate) timestep: f64,
    pub(crate) substeps: usize,
    pub(crate) time: f64,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("timestep", &self.timestep)
            .field("substeps", &self.substeps)
            .field("time", &self.time)
            .field("bodies", &self.physics.bodies.len())
            .finish()
    }
}

/// Configures a [`World`].
#[derive(Debug, Clone, PartialEq)]
pub struct WorldBuilder {
    gravity: [f64; 3],
    timestep: f64,
    substeps: usize,
    solver_iterations: usize,
}

impl Default for WorldBuilder {
    fn default() -> Self {
        WorldBuilder::new()
    }
}

impl WorldBuilder {
    /// Defaults: gravity (0, 0, −9.81) m/s², timestep 1/240 s (PyBullet's), 1 substep,
    /// 1 solver iteration (rapier's internal TGS substeps, which recompute the multibody's
    /// mass matrix each time: they dominate the cost of a step).
    pub fn new() -> Self {
        WorldBuilder {
            gravity: [0.0, 0.0, -9.81],
            timestep: 1.0 / 240.0,
            substeps: 1,
            solver_iterations: 1,
        }
    }
    /// Gravity (m/s²).
    pub fn gravity(mut self, g: [f64; 3]) -> Self {
        self.gravity = g;
        self
    }
    /// Seconds per [`Scene::step`](crate::Scene::step).
    pub fn timestep(mut self, dt: f64) -> Self {
        self.timestep = dt;
        self
    }
    /// Rapier steps per [`Scene::step`](crate::Scene::step).
    pub fn substeps(mut self, n: usize) -> Self {
        self.substeps = n;
        self
    }
    /// Rapier solver iterations (internal substeps) per rapier step.
    pub fn solver_iterations(mut self, n: usize) -> Self {
        self.solver_iterations = n;
        self
    }
    /// Build the world.
    pub fn build(self) -> Result<World, SimError> {
        if !(self.timestep.is_finite() && self.timestep > 0.0) {
            return Err(SimError::InvalidParameter {
                field: "timestep",
                value: self.timestep,
                why: "must be a positive number of seconds",
            });
        }
        if self.substeps == 0 {
            return Err(SimError::InvalidParameter {
                field: "substeps",
                value: 0.0,
                why: "must be at least 1",
            });
        }
        if let Some(&g) = self.gravity.iter().find(|g| !g.is_finite()) {
            return Err(SimError::InvalidParameter {
                field: "gravity",
                value: g,
                why: "must be finite",
            });
        }
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(
            self.gravity[0] as f32,
            self.gravity[1] as f32,
            self.gravity[2] as f32,
        );
        physics.integration_parameters.dt = (self.timestep / self.substeps as f64) as f32;
        physics.integration_parameters.num_solver_iterations = self.solver_iterations.max(1);
        Ok(World {
            physics,
            timestep: self.timestep,
            substeps: self.substeps,
            time: 0.0,
        })
    }
}

impl World {
    /// Seconds per [`Scene::step`](crate::Scene::step).
    pub fn timestep(&self) -> f64 {
        self.timestep
    }

    /// Rapier steps per [`Scene::step`](crate::Scene::step).
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// Seconds per rapier step.
    pub fn substep_dt(&self) -> f64 {
        self.timestep / self.substeps as f64
    }

    /// Simulated time since creation or the last restore (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Gravity (m/s²).
    pub fn gravity(&self) -> [f64; 3] {
        let g = self.physics.gravity;
        [g.x as f64, g.y as f64, g.z as f64]
    }

    /// Change gravity.
    pub fn set_gravity(&mut self, g: [f64; 3]) {
        self.physics.gravity = Vector::new(g[0] as f32, g[1] as f32, g[2] as f32);
    }

    /// One rapier step of [`World::substep_dt`] seconds, with no controller.
    pub fn substep(&mut self) {
        self.physics.step();
        self.time += self.substep_dt();
    }

    /// Direct access to rapier's sets, for what praxis does not wrap.
    pub fn rapier(&mut self) -> &mut PhysicsWorld {
        &mut self.physics
    }
}
