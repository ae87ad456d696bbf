use praxis_robot::{Frame, Geometry};

/// The colour of a rendered target: opaque, saturated green, unlike the grey floor and
/// the white and grey arm.
pub const TARGET_COLOR: [f32; 4] = [0.1, 0.85, 0.15, 1.0];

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

impl Primitive {
    /// A robot's collision shapes at the link frames `frames` (the model's FK), arm links
    /// white, hand, fingers and the first and last links dark, plus an optional target
    /// sphere: its centre and radius (a task passes its success distance, so the sphere is
    /// the region to reach).
    pub fn robot_scene(
        model: &praxis_robot::RobotModel,
        frames: &[Frame],
        target: Option<([f64; 3], f64)>,
    ) -> Vec<Primitive> {
        let mut out = Vec::new();
        for (link, frame) in model.links().iter().zip(frames) {
            let color = if link.name.contains("finger") || link.name.contains("hand") {
                [0.25, 0.25, 0.28, 1.0]
            } else if link.name.ends_with("link0") || link.name.ends_with("link7") {
                [0.3, 0.3, 0.32, 1.0]
            } else {
                [0.93, 0.93, 0.95, 1.0]
            };
            for c in &link.collisions {
                out.push(Primitive {
                    geometry: c.geometry.clone(),
                    pose: frame.compose(&Frame::from_isometry(&c.origin)),
                    color,
                });
            }
        }
        if let Some((t, radius)) = target {
            let mut pose = Frame::identity();
            pose.translation = nalgebra::Vector3::from(t);
            out.push(Primitive {
                geometry: Geometry::Sphere { radius },
                pose,
                color: TARGET_COLOR,
            });
        }
        out
    }
}
