//! [`ObjectBuilder`]: an [`Object`] from its shape, mass, pose and surface, each value
//! checked.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use parry3d::math::Vector;
use parry3d::shape::{Ball, Cuboid, Cylinder, SharedShape};

use super::object::{Material, Object, ObjectShape};
use crate::SimError;

/// Builds an [`Object`]: `ObjectBuilder::cuboid(Vector3::repeat(0.02)).mass(1.0)
/// .translation(0.0, 0.0, 0.02).build()` is panda-gym's cube.
#[derive(Debug, Clone)]
pub struct ObjectBuilder {
    name: String,
    shape: ObjectShape,
    mass: f64,
    pose: Isometry3<f64>,
    material: Material,
    collides: bool,
}

impl ObjectBuilder {
    fn new(shape: ObjectShape) -> ObjectBuilder {
        ObjectBuilder {
            name: "object".into(),
            shape,
            mass: 0.0,
            pose: Isometry3::identity(),
            material: Material::default(),
            collides: true,
        }
    }
    /// A box with these half extents (m).
    pub fn cuboid(half_extents: Vector3<f64>) -> ObjectBuilder {
        Self::new(ObjectShape::Box { half_extents })
    }
    /// A sphere of this radius (m).
    pub fn ball(radius: f64) -> ObjectBuilder {
        Self::new(ObjectShape::Sphere { radius })
    }
    /// A cylinder along z of this radius and half height (m).
    pub fn cylinder(radius: f64, half_height: f64) -> ObjectBuilder {
        Self::new(ObjectShape::Cylinder {
            radius,
            half_height,
        })
    }
    /// Its name.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }
    /// Its mass (kg); 0 (the default) makes it fixed.
    pub fn mass(mut self, mass: f64) -> Self {
        self.mass = mass;
        self
    }
    /// Its centre's position (m).
    pub fn translation(mut self, x: f64, y: f64, z: f64) -> Self {
        self.pose.translation = Translation3::new(x, y, z);
        self
    }
    /// Its orientation.
    pub fn rotation(mut self, rotation: UnitQuaternion<f64>) -> Self {
        self.pose.rotation = rotation;
        self
    }
    /// Its surface.
    pub fn material(mut self, material: Material) -> Self {
        self.material = material;
        self
    }
    /// Its lateral friction coefficient (PyBullet's `lateralFriction`).
    pub fn lateral_friction(mut self, mu: f64) -> Self {
        self.material.lateral_friction = mu;
        self
    }
    /// A ghost: drawn, never touched (panda-gym's `ghost=True` goal markers).
    pub fn ghost(mut self) -> Self {
        self.collides = false;
        self
    }

    /// The object, or the first value out of range named.
    pub fn build(self) -> Result<Object, SimError> {
        let bad = |field, value, why| SimError::InvalidParameter { field, value, why };
        let positive = |field, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(bad(field, value, "must be a positive finite length"))
            }
        };
        let (collider, offset) = match self.shape {
            ObjectShape::Box { half_extents: h } => {
                for (f, v) in [
                    ("half_extents.x", h.x),
                    ("half_extents.y", h.y),
                    ("half_extents.z", h.z),
                ] {
                    positive(f, v)?;
                }
                let c = Cuboid::new(Vector::new(h.x as f32, h.y as f32, h.z as f32));
                (SharedShape::new(c), Isometry3::identity())
            }
            ObjectShape::Sphere { radius } => {
                positive("radius", radius)?;
                (
                    SharedShape::new(Ball::new(radius as f32)),
                    Isometry3::identity(),
                )
            }
            ObjectShape::Cylinder {
                radius,
                half_height,
            } => {
                positive("radius", radius)?;
                positive("half_height", half_height)?;
                // parry's cylinders stand along y; PyBullet's along z.
                let turn = UnitQuaternion::from_axis_angle(
                    &Vector3::x_axis(),
                    std::f64::consts::FRAC_PI_2,
                );
                let c = Cylinder::new(half_height as f32, radius as f32);
                (
                    SharedShape::new(c),
                    Isometry3::from_parts(Translation3::identity(), turn),
                )
            }
        };
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return Err(bad("mass", self.mass, "must be finite and ≥ 0 (0: fixed)"));
        }
        let m = self.material;
        for (f, v) in [
            ("lateral_friction", m.lateral_friction),
            ("spinning_friction", m.spinning_friction),
            ("rolling_friction", m.rolling_friction),
            ("restitution", m.restitution),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(f, v, "must be finite and ≥ 0"));
            }
        }
        let t = self.pose.translation.vector;
        if let Some((i, v)) = t.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SimError::NotFinite {
                what: "object position",
                index: i,
                value: *v,
            });
        }
        Ok(Object {
            name: self.name,
            inertia: self.shape.inertia(self.mass),
            shape: self.shape,
            collider,
            collider_offset: offset,
            mass: self.mass,
            material: self.material,
            collides: self.collides,
            pose: self.pose,
            linear_velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            rest_steps: 0,
            asleep: false,
        })
    }
}
