//! [`Object`]: a free rigid body on the table (or a fixed one: the table itself), its
//! [`ObjectShape`] and its [`Material`].

use nalgebra::{Isometry3, Matrix3, Vector3};
use parry3d::shape::SharedShape;

/// The shape of an object, in its own frame (centred on its centre of mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObjectShape {
    /// A box with these half extents (m).
    Box {
        /// Half extents along x, y, z.
        half_extents: Vector3<f64>,
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A cylinder along the object's z axis (PyBullet's `GEOM_CYLINDER`).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half of its height (m).
        half_height: f64,
    },
}

impl ObjectShape {
    /// The diagonal of a solid body's inertia tensor of mass `mass` (kg·m²), about its
    /// centre, in its frame.
    pub fn inertia(&self, mass: f64) -> Vector3<f64> {
        match *self {
            ObjectShape::Box { half_extents: h } => {
                let (x, y, z) = (
                    (2.0 * h.x).powi(2),
                    (2.0 * h.y).powi(2),
                    (2.0 * h.z).powi(2),
                );
                Vector3::new(y + z, x + z, x + y) * (mass / 12.0)
            }
            ObjectShape::Sphere { radius } => Vector3::repeat(0.4 * mass * radius * radius),
            ObjectShape::Cylinder {
                radius,
                half_height,
            } => {
                let side = mass * (3.0 * radius * radius + (2.0 * half_height).powi(2)) / 12.0;
                Vector3::new(side, side, 0.5 * mass * radius * radius)
            }
        }
    }

    /// Its largest distance from the centre (m): the radius of a bounding sphere.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            ObjectShape::Box { half_extents } => half_extents.norm(),
            ObjectShape::Sphere { radius } => radius,
            ObjectShape::Cylinder {
                radius,
                half_height,
            } => radius.hypot(half_height),
        }
    }
}

/// The surface of an object, as PyBullet's `changeDynamics` sets it. Two touching objects
/// combine theirs as Bullet does (`btManifoldResult`): lateral friction μ = μa·μb,
/// spinning and rolling friction a.spin·b.μ + b.spin·a.μ, restitution ea·eb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Coulomb friction coefficient along the surface.
    pub lateral_friction: f64,
    /// Torsional friction about the contact normal (m: a torque per unit normal force).
    pub spinning_friction: f64,
    /// Rolling friction (m: a torque per unit normal force).
    pub rolling_friction: f64,
    /// Coefficient of restitution (0: no bounce).
    pub restitution: f64,
}

impl Default for Material {
    /// PyBullet's defaults for a body it creates: μ = 0.5, no spinning or rolling
    /// friction, no restitution (`btCollisionObject`'s constructor).
    fn default() -> Self {
        Material {
            lateral_friction: 0.5,
            spinning_friction: 0.0,
            rolling_friction: 0.0,
            restitution: 0.0,
        }
    }
}

/// A rigid body of the object world: dynamic (mass > 0) or fixed (mass 0, as PyBullet's
/// `baseMass=0`: it never moves and other objects rest on it). Pose and velocities in
/// the world frame; the angular velocity in world coordinates.
#[derive(Debug, Clone)]
pub struct Object {
    pub(crate) name: String,
    pub(crate) shape: ObjectShape,
    /// The shape as parry's collider (cylinders along parry's y axis, turned by
    /// `collider_offset`).
    pub(crate) collider: SharedShape,
    pub(crate) collider_offset: Isometry3<f64>,
    pub(crate) mass: f64,
    /// Diagonal of the inertia about the centre, in the object's frame.
    pub(crate) inertia: Vector3<f64>,
    pub(crate) material: Material,
    /// Whether it takes part in collisions (false: a ghost, drawn only, as panda-gym's goal).
    pub(crate) collides: bool,
    pub(crate) pose: Isometry3<f64>,
    pub(crate) linear_velocity: Vector3<f64>,
    pub(crate) angular_velocity: Vector3<f64>,
    /// Consecutive steps it has been at rest (see [`ObjectWorldSettings::sleep_steps`]).
    ///
    /// [`ObjectWorldSettings::sleep_steps`]: super::ObjectWorldSettings::sleep_steps
    pub(crate) rest_steps: u32,
    /// Asleep: not moved (nor its contacts solved) until something moving touches it.
    pub(crate) asleep: bool,
}

impl Object {
    /// Its name (as panda-gym names its bodies: `object`, `table`, `target`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Its shape.
    pub fn shape(&self) -> ObjectShape {
        self.shape
    }
    /// Its mass (kg; 0 for a fixed object).
    pub fn mass(&self) -> f64 {
        self.mass
    }
    /// Its surface.
    pub fn material(&self) -> Material {
        self.material
    }
    /// Whether it is fixed (mass 0).
    pub fn is_fixed(&self) -> bool {
        self.mass == 0.0
    }
    /// Whether it collides (false for a ghost).
    pub fn collides(&self) -> bool {
        self.collides
    }
    /// Its pose in the world.
    pub fn pose(&self) -> &Isometry3<f64> {
        &self.pose
    }
    /// Its centre's position (m).
    pub fn position(&self) -> Vector3<f64> {
        self.pose.translation.vector
    }
    /// Its linear velocity (m/s).
    pub fn linear_velocity(&self) -> Vector3<f64> {
        self.linear_velocity
    }
    /// Its angular velocity in world coordinates (rad/s).
    pub fn angular_velocity(&self) -> Vector3<f64> {
        self.angular_velocity
    }

    /// Whether it is asleep: at rest long enough that the world stopped moving it until
    /// something moving touches it (never for a fixed object).
    pub fn is_asleep(&self) -> bool {
        self.asleep
    }

    /// Wake it (the count of its resting steps starts again).
    pub(crate) fn wake(&mut self) {
        self.asleep = false;
        self.rest_steps = 0;
    }

    /// Whether it moves this step: dynamic and awake.
    pub(crate) fn moves(&self) -> bool {
        !self.is_fixed() && !self.asleep
    }

    /// 1/m, 0 for an object that does not move (fixed, or asleep: as fixed as the table
    /// for a step's rows).
    pub(crate) fn inverse_mass(&self) -> f64 {
        if !self.moves() { 0.0 } else { 1.0 / self.mass }
    }

    /// The inverse inertia tensor in world coordinates (zero for an object that does not
    /// move).
    pub(crate) fn inverse_inertia_world(&self) -> Matrix3<f64> {
        if !self.moves() {
            return Matrix3::zeros();
        }
        let r = self.pose.rotation.to_rotation_matrix();
        let inv = Matrix3::from_diagonal(&self.inertia.map(|i| 1.0 / i));
        r.matrix() * inv * r.matrix().transpose()
    }

    /// The inertia tensor in world coordinates.
    pub(crate) fn inertia_world(&self) -> Matrix3<f64> {
        let r = self.pose.rotation.to_rotation_matrix();
        r.matrix() * Matrix3::from_diagonal(&self.inertia) * r.matrix().transpose()
    }
}
