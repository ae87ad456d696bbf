use praxis_robot::{Frame, Geometry};

/// The colour of a rendered target: opaque, saturated green, unlike the grey floor and
/// the white and grey arm.
pub const TARGET_COLOR: [f32; 4] = [0.1, 0.85, 0.15, 1.0];

/// The colour a robot link is drawn in: hand and fingers dark, the first and last links
/// grey, the others white.
pub fn link_color(name: &str) -> [f32; 4] {
    if name.contains("finger") || name.contains("hand") {
        [0.25, 0.25, 0.28, 1.0]
    } else if name.ends_with("link0") || name.ends_with("link7") {
        [0.3, 0.3, 0.32, 1.0]
    } else {
        [0.93, 0.93, 0.95, 1.0]
    }
}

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
            let color = link_color(&link.name);
            for c in &link.collisions {
                out.push(Primitive {
                    geometry: c.geometry.clone(),
                    pose: frame.compose(&Frame::from_isometry(&c.origin)),
                    color,
                });
            }
        }
        if let Some((t, radius)) = target {
            out.push(Primitive::at(Geometry::Sphere { radius }, t, TARGET_COLOR));
        }
        out
    }

    /// An object at its pose, shifted by `offset` (into the drawing's frame).
    pub fn object(
        object: &praxis_sim::Object,
        offset: nalgebra::Vector3<f64>,
        color: [f32; 4],
    ) -> Primitive {
        let mut pose = Frame::from_isometry(object.pose());
        pose.translation += offset;
        Primitive {
            geometry: geometry_of(object.shape()),
            pose,
            color,
        }
    }

    /// A geometry centred at `position`, unrotated (a target, a board, a ball).
    pub fn at(geometry: Geometry, position: [f64; 3], color: [f32; 4]) -> Primitive {
        let mut pose = Frame::identity();
        pose.translation = nalgebra::Vector3::from(position);
        Primitive {
            geometry,
            pose,
            color,
        }
    }

    /// An object's shape at `position`, unrotated: a goal marker.
    pub fn ghost(shape: praxis_sim::ObjectShape, position: [f64; 3], color: [f32; 4]) -> Primitive {
        Primitive::at(geometry_of(shape), position, color)
    }
}

/// An object's shape as a URDF geometry (cylinders along z in both).
fn geometry_of(shape: praxis_sim::ObjectShape) -> Geometry {
    match shape {
        praxis_sim::ObjectShape::Box { half_extents } => Geometry::Box { half_extents },
        praxis_sim::ObjectShape::Sphere { radius } => Geometry::Sphere { radius },
        praxis_sim::ObjectShape::Cylinder {
            radius,
            half_height,
        } => Geometry::Cylinder {
            radius,
            length: 2.0 * half_height,
        },
    }
}
