//! Physics steps per second of a robot on each backend — the joint-space
//! [`ArticulatedRobot`] (semi-implicit Euler and RK4) and rapier ([`Scene`]) — under the
//! same computed-torque position control, for `praxis bench physics` and
//! `scripts/bench_physics.sh`.

use std::time::Instant;

use praxis_robot::RobotModel;

use crate::{
    ArticulatedRobot, Integrator, JointController, Scene, SimError, SimRobotBuilder, WorldBuilder,
};

/// Steps per second of one robot at one timestep on each backend.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PhysicsThroughput {
    /// The physics timestep (s).
    pub timestep: f64,
    /// Steps timed per backend.
    pub steps: usize,
    /// `ArticulatedRobot`, semi-implicit Euler.
    pub articulated_steps_per_s: f64,
    /// `ArticulatedRobot`, RK4.
    pub articulated_rk4_steps_per_s: f64,
    /// rapier's multibody (`Scene` with the ground).
    pub rapier_steps_per_s: f64,
}

/// Position targets that keep the arm moving: a slow sinusoid about the rest pose.
fn targets(model: &RobotModel, k: usize, timestep: f64) -> Vec<f64> {
    let t = k as f64 * timestep;
    model
        .rest_pose()
        .iter()
        .enumerate()
        .map(|(i, &q)| {
            let (lo, hi) = model.sampling_range(i);
            (q + 0.3 * (1.5 * t + i as f64).sin() * (hi - lo) / 2.0).clamp(lo, hi)
        })
        .collect()
}

/// Time `steps` physics steps of `model` at `timestep` on each backend (one thread).
pub fn physics_throughput(
    model: &RobotModel,
    timestep: f64,
    steps: usize,
) -> Result<PhysicsThroughput, SimError> {
    let steps = steps.max(1);
    let plan: Vec<Vec<f64>> = (0..steps).map(|k| targets(model, k, timestep)).collect();
    let controller = JointController::default();
    let gravity = nalgebra::Vector3::new(0.0, 0.0, -9.81);
    let articulated = |integrator| -> Result<f64, SimError> {
        let mut arm = ArticulatedRobot::new(model, timestep, gravity)?;
        arm.set_integrator(integrator);
        let start = Instant::now();
        for t in &plan {
            arm.step_controlled(t, &controller)?;
        }
        Ok(steps as f64 / start.elapsed().as_secs_f64())
    };
    let euler = articulated(Integrator::SemiImplicitEuler)?;
    let rk4 = articulated(Integrator::RungeKutta4)?;
    let world = WorldBuilder::new().timestep(timestep).build()?;
    let mut scene = Scene::new(world);
    let robot = scene.add_robot(SimRobotBuilder::new(model).controller(controller))?;
    let start = Instant::now();
    for t in &plan {
        scene.robot_mut(robot)?.set_targets(t)?;
        scene.step()?;
    }
    let rapier = steps as f64 / start.elapsed().as_secs_f64();
    Ok(PhysicsThroughput {
        timestep,
        steps,
        articulated_steps_per_s: euler,
        articulated_rk4_steps_per_s: rk4,
        rapier_steps_per_s: rapier,
    })
}
