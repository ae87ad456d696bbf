//! Objects on the table: free rigid bodies (box, sphere, cylinder; Newton–Euler in f64)
//! and fixed ones, their contacts found by parry3d's narrow phase and solved by Bullet's
//! projected Gauss–Seidel with implicit cone friction and speculative contacts. One file
//! per part: the body ([`Object`], [`ObjectBuilder`]), the set ([`ObjectSet`]), collision
//! (`collision.rs`, the pair's manifold in `narrow_phase.rs`), the contact rows (`contact_rows.rs`), the solver (`solver.rs`) and
//! the step ([`ObjectWorld`]). docs/physics.md describes the model and its sources.

pub use self::collision::ContactPoint;
pub use self::object::{Material, Object, ObjectShape};
pub use self::object_builder::ObjectBuilder;
pub use self::object_set::{ObjectHandle, ObjectSet};
pub use self::object_world::{ObjectWorld, ObjectWorldSettings};
pub use self::world_robot::WorldRobot;

mod collision;
mod contact_rows;
mod narrow_phase;
mod object;
mod object_builder;
mod object_set;
mod object_world;
mod solver;
mod world_robot;
