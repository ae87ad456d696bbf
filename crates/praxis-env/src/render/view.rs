//! What an env shows, named: the robot (its model and every link's frame), the targets,
//! goals, objects, boards and balls, paths such as a ball's flight, and the end effector.
//! The ray caster draws a view's primitives ([`View::primitives`]); a viewer (the
//! `praxis-viewer` crate, the Python package's `RerunRecorder`) logs its parts by name.

use praxis_robot::{Frame, Geometry, RobotModel};

use super::Primitive;

/// The robot in a view: its model, every link's frame and the joint vector.
#[derive(Debug, Clone)]
pub struct RobotView<'a> {
    /// The model (links in order; their collision shapes are what is drawn).
    pub model: &'a RobotModel,
    /// Every link's frame in the view's frame, in the model's link order.
    pub frames: Vec<Frame>,
    /// The joint vector (one value per actuated joint).
    pub joints: Vec<f64>,
}

/// A named thing other than the robot: a target, a goal marker, an object, a board, a ball.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// Its name, a path of `/`-separated words (`target`, `object/0`, `goal/0`, `board/3`).
    pub name: String,
    /// Its shape, pose and colour.
    pub primitive: Primitive,
}

/// A named polyline: a pitched ball's flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// Its name (`ball_flight`).
    pub name: String,
    /// Its points in the view's frame, in order.
    pub points: Vec<[f64; 3]>,
    /// The line's radius (m); the ray caster draws the path as dots of this radius.
    pub radius: f64,
    /// RGBA in [0, 1].
    pub color: [f32; 4],
}

/// Everything an env shows at one instant.
#[derive(Debug, Clone, Default)]
pub struct View<'a> {
    /// Where the view's frame lies in the env's world frame (panda-gym's tasks draw in the
    /// robot's base frame, which sits at (−0.6, 0, 0) of their world): a viewer adds it to
    /// every position, so that what it shows is in the frame of the env's observations.
    pub origin: [f64; 3],
    /// The robot, where there is one.
    pub robot: Option<RobotView<'a>>,
    /// The named things other than the robot.
    pub items: Vec<Item>,
    /// The named paths.
    pub paths: Vec<Path>,
    /// The end effector's position in the view's frame, for its trail.
    pub end_effector: Option<[f64; 3]>,
}

/// The most dots the ray caster draws of a path.
const PATH_DOTS: usize = 40;

impl View<'_> {
    /// An item, added by name.
    pub fn push(&mut self, name: impl Into<String>, primitive: Primitive) {
        self.items.push(Item {
            name: name.into(),
            primitive,
        });
    }

    /// What the ray caster draws: the robot's collision shapes at its link frames, the
    /// items, and each path as at most 40 evenly spaced dots.
    pub fn primitives(&self) -> Vec<Primitive> {
        let mut out = match &self.robot {
            Some(r) => Primitive::robot_scene(r.model, &r.frames, None),
            None => Vec::new(),
        };
        out.extend(self.items.iter().map(|i| i.primitive.clone()));
        for path in &self.paths {
            let every = path.points.len().div_ceil(PATH_DOTS).max(1);
            for p in path.points.iter().step_by(every) {
                out.push(Primitive::at(
                    Geometry::Sphere {
                        radius: path.radius,
                    },
                    *p,
                    path.color,
                ));
            }
        }
        out
    }

    /// A position of the view's frame in the env's world frame.
    pub fn to_world(&self, p: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|k| p[k] + self.origin[k])
    }
}
