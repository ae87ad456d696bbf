use praxis_robot::{Frame, Geometry};

/// Something to draw: a shape at a pose with a colour (alpha < 1 is translucent).
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    /// The shape (URDF conventions).
    pub geometry: Geometry,
    /// Its world pose.
    pub pose: Frame,
    /// RGBA in [0, 1].
    pub color: [f32; 4],
}
