//! Non-robot bodies of a scene: obstacles, balls, and visual-only markers such as targets.

use praxis_robot::{Frame, Geometry};
use rapier3d::prelude::RigidBodyHandle;

/// Index of a body in its [`crate::Scene`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BodyHandle(pub(crate) usize);

/// How a body takes part in the physics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyKind {
    /// Drawn only: no collider, not simulated (a target marker).
    Visual,
    /// A fixed collider.
    Fixed,
    /// A simulated rigid body.
    Dynamic,
}

/// A body in a scene.
#[derive(Debug, Clone)]
pub struct Body {
    /// Its shape (in the body frame, URDF conventions).
    pub geometry: Geometry,
    /// Its pose (updated from the physics for dynamic bodies).
    pub pose: Frame,
    /// RGBA colour for rendering, components in [0, 1].
    pub color: [f32; 4],
    /// How it takes part in the physics.
    pub kind: BodyKind,
    pub(crate) rapier: Option<RigidBodyHandle>,
    pub(crate) mass: f64,
}

/// Builds a [`Body`] for [`crate::Scene::add_body`].
#[derive(Debug, Clone)]
pub struct BodyBuilder {
    geometry: Geometry,
    pose: Frame,
    color: [f32; 4],
    kind: BodyKind,
    mass: f64,
}

impl BodyBuilder {
    /// A body of this shape at the origin; dynamic, 1 kg, grey.
    pub fn new(geometry: Geometry) -> Self {
        BodyBuilder {
            geometry,
            pose: Frame::identity(),
            color: [0.6, 0.6, 0.6, 1.0],
            kind: BodyKind::Dynamic,
            mass: 1.0,
        }
    }
    /// Its pose.
    pub fn pose(mut self, pose: Frame) -> Self {
        self.pose = pose;
        self
    }
    /// Its position (m).
    pub fn position(mut self, p: [f64; 3]) -> Self {
        self.pose.translation = nalgebra::Vector3::from(p);
        self
    }
    /// Its colour.
    pub fn color(mut self, rgba: [f32; 4]) -> Self {
        self.color = rgba;
        self
    }
    /// How it takes part in the physics.
    pub fn kind(mut self, kind: BodyKind) -> Self {
        self.kind = kind;
        self
    }
    /// Its mass (kg), for dynamic bodies.
    pub fn mass(mut self, kg: f64) -> Self {
        self.mass = kg;
        self
    }
    pub(crate) fn build(self) -> Body {
        Body {
            geometry: self.geometry,
            pose: self.pose,
            color: self.color,
            kind: self.kind,
            rapier: None,
            mass: self.mass,
        }
    }
}
