//! # praxis-sim
//!
//! praxis's physics, on two backends under one joint control law ([`JointController`]:
//! praxis computes every joint torque itself, so the applied torque τ and the work
//! Σ τ·ω·Δt (thesis Eq 3.9) are exact):
//!
//! - on rapier3d: a [`World`] (gravity, timestep, substeps), a [`Scene`] (world + ground
//!   plane at z = 0 + bodies + robots), robots inserted from a
//!   [`praxis_robot::RobotModel`] as one reduced-coordinate multibody with a fixed base
//!   ([`SimRobot`]), and [`SceneSnapshot`] to save and restore a scene for fast resets;
//! - on the robot's joint coordinates alone: [`ArticulatedRobot`] (CRBA mass matrix, RNEA
//!   bias, semi-implicit Euler or RK4), driven by the joint controller or by PyBullet's
//!   position motors ([`VelocityMotors`]), with a compliant [`GroundContact`], motors and
//!   contacts solved together by Bullet's projected Gauss–Seidel (`articulated/`: the
//!   robot, its contact rows, the solver and the Cholesky kernels in files of their own).
//!
//! - objects on the table ([`ObjectWorld`], `objects/`): free rigid bodies and fixed ones,
//!   contacts from parry3d's narrow phase solved by Bullet's projected Gauss–Seidel.
//!
//! [`physics_throughput`] measures both (`praxis bench physics`).
#![warn(missing_docs)]

pub use self::articulated::{ArticulatedRobot, GroundContact, Integrator, VelocityMotors};
pub use self::body::{Body, BodyBuilder, BodyHandle, BodyKind, air_drag_constant};
pub use self::error::SimError;
pub use self::joint_controller::{ControlMode, Coupling, JointController};
pub use self::objects::{
    ContactPoint, Material, Object, ObjectBuilder, ObjectHandle, ObjectSet, ObjectShape,
    ObjectWorld, ObjectWorldSettings, WorldRobot,
};
pub use self::scene::Scene;
pub use self::scene_snapshot::SceneSnapshot;
pub use self::sim_robot::{RobotHandle, RobotState, SimRobot, SimRobotBuilder};
pub use self::throughput::{PhysicsThroughput, physics_throughput};
pub use self::world::{World, WorldBuilder};

mod articulated;
mod body;
mod error;
mod joint_controller;
mod objects;
mod scene;
mod scene_snapshot;
mod sim_robot;
mod throughput;
mod world;
