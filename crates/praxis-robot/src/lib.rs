//! # praxis-robot
//!
//! Robot models and kinematics for praxis: URDF loading with validation ([`RobotModel`]),
//! the bundled Franka Emika Panda ([`bundled::panda`]), DoF masks ([`DofMask`]), forward
//! kinematics and geometric Jacobians ([`KinematicTree`]), numeric inverse kinematics
//! ([`IkSolver`]) and kinematic collision checks ([`CollisionChecker`]).
//!
//! ```
//! use praxis_robot::{bundled, CollisionChecker, DofMask, IkSolverBuilder, IkTarget, KinematicTree};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let panda = bundled::panda();
//! let fk = KinematicTree::new(&panda);
//! let mut frames = fk.frames_buffer(); // reuse: no allocation per call
//! let tip = fk.forward_link(panda.rest_pose(), panda.end_effector(), &mut frames)?;
//!
//! let mask = DofMask::from_names(&panda, &["SHOULDER", "ELBOW"])?;
//! let mut ik = IkSolverBuilder::new(&panda).dof_mask(mask).seed(0).build();
//! let solution = ik.solve(&IkTarget::Position(tip.translation))?;
//!
//! let checker = CollisionChecker::new(&panda)?;
//! assert!(checker.check(&solution.q)?.is_free());
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]

pub use self::collision::{CollisionChecker, CollisionReport, CollisionScratch, Contact};
pub use self::damped_pose_ik::DampedPoseIk;
pub use self::dof_mask::DofMask;
pub use self::dynamics_workspace::DynamicsWorkspace;
pub use self::error::{LookupError, ModelError, SourceLocation};
pub use self::ids::{JointId, LinkId};
pub use self::ik::{IkError, IkSolution, IkSolver, IkSolverBuilder, IkTarget};
pub use self::inverse_dynamics::InverseDynamics;
pub use self::kinematics::{Frame, Jacobian, KinematicTree};
pub use self::model::{
    CollisionShape, Geometry, Inertial, Joint, JointKind, JointLimits, Link, Mimic, ModelSource,
    RobotModel, sha256_hex,
};
pub use self::reachable_sampler::{ReachableSampler, TARGET_HIGH, TARGET_LOW};
pub use self::robot_loader::{PACKAGE_PATH_VAR, RobotLoader};
pub use self::urdf::UrdfSource;

pub mod bundled;
pub mod collision;
pub mod damped_pose_ik;
mod dof_mask;
mod dynamics_workspace;
mod error;
mod ids;
pub mod ik;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod model;
mod reachable_sampler;
mod robot_loader;
pub mod survey;
pub mod urdf;
