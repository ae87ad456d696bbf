//! # praxis-sim
//!
//! praxis's physics on rapier3d: a [`World`] (gravity, timestep, substeps), a [`Scene`]
//! (world + ground plane at z = 0 + bodies + robots), robots inserted from a
//! [`praxis_robot::RobotModel`] as one reduced-coordinate multibody with a fixed base
//! ([`SimRobot`]), and a [`JointController`] that computes every joint torque itself, so
//! the applied torque τ and the work Σ τ·ω·Δt (thesis Eq 3.9) are exact.
//! [`SceneSnapshot`] saves and restores a scene for fast resets.
#![warn(missing_docs)]

pub use self::articulated::{ArticulatedRobot, GroundContact, Integrator, VelocityMotors};
pub use self::body::{Body, BodyBuilder, BodyHandle, BodyKind, air_drag_constant};
pub use self::error::SimError;
pub use self::joint_controller::{ControlMode, Coupling, JointController};
pub use self::scene::Scene;
pub use self::scene_snapshot::SceneSnapshot;
pub use self::sim_robot::{RobotHandle, RobotState, SimRobot, SimRobotBuilder};
pub use self::throughput::{PhysicsThroughput, physics_throughput};
pub use self::world::{World, WorldBuilder};

mod articulated;
mod body;
mod error;
mod joint_controller;
mod scene;
mod scene_snapshot;
mod sim_robot;
mod throughput;
mod world;
