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
    /// Linear velocity (m/s), updated from the physics after every step.
    pub linear_velocity: [f64; 3],
    /// Quadratic air-drag constant `k` (kg/m): the force `−k·|v|·v` is applied every substep.
    pub drag: f64,
    /// Whether it collides with robots.
    pub robot_contacts: bool,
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
    drag: f64,
    robot_contacts: bool,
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
            drag: 0.0,
            robot_contacts: true,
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
    /// Quadratic air drag `F = −k·|v|·v` with `k = ½·ρ·C_d·A` (kg/m); 0 (the default) for none.
    /// See [`air_drag_constant`].
    pub fn quadratic_drag(mut self, k: f64) -> Self {
        self.drag = k;
        self
    }
    /// Whether it collides with robots (default true). A thrown ball that must not touch
    /// the arm that throws it sets false.
    pub fn robot_contacts(mut self, on: bool) -> Self {
        self.robot_contacts = on;
        self
    }
    pub(crate) fn build(self) -> Body {
        Body {
            geometry: self.geometry,
            pose: self.pose,
            color: self.color,
            kind: self.kind,
            linear_velocity: [0.0; 3],
            drag: self.drag,
            robot_contacts: self.robot_contacts,
            rapier: None,
            mass: self.mass,
        }
    }
}

/// The quadratic-drag constant `k = ½·ρ·C_d·A` (kg/m) of a sphere of `diameter` (m) with drag
/// coefficient `drag_coefficient` in air of density `air_density` (kg/m³).
pub fn air_drag_constant(diameter: f64, drag_coefficient: f64, air_density: f64) -> f64 {
    let area = std::f64::consts::PI * diameter * diameter / 4.0;
    0.5 * air_density * drag_coefficient * area
}
