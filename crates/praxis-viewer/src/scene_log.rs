//! [`SceneLog`]: a [`View`] and a step's numbers logged to a Rerun stream under
//! docs/viewer.md's entity paths, every position in the env's world frame.

use std::collections::HashMap;

use praxis_env::render::{TriangleMesh, View};
use praxis_env::{Info, InfoValue, RgbImage};
use praxis_robot::{Frame, Geometry};
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{
    Image, LineStrips3D, Mesh3D, Points3D, Scalars, TextLog, Transform3D, ViewCoordinates,
};
use re_sdk_types::components::Color;
use re_sdk_types::datatypes::{Quaternion, Rgba32};

use crate::ViewerError;

/// The timeline of env calls: every reset and every step has its own place, counted over
/// the whole run.
pub const STEP_TIMELINE: &str = "step";
/// The timeline of episodes.
pub const EPISODE_TIMELINE: &str = "episode";
/// The most points of the end-effector trail (the oldest are dropped).
const TRAIL_POINTS: usize = 2000;

/// What has been logged already, so each step sends only what changed: the robot's
/// meshes once, an item's mesh when its shape or colour changes, its pose every step.
pub struct SceneLog {
    rec: RecordingStream,
    robot_logged: bool,
    items: HashMap<String, (Geometry, [f32; 4])>,
    trail: Vec<[f32; 3]>,
}

fn err(e: impl std::fmt::Display) -> ViewerError {
    ViewerError::Recording {
        target: "log".into(),
        why: e.to_string(),
    }
}

fn rgba(c: [f32; 4]) -> Rgba32 {
    let u = c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    Rgba32::from_unmultiplied_rgba(u[0], u[1], u[2], u[3])
}

fn color(c: [f32; 4]) -> Color {
    Color::from(rgba(c))
}

/// A frame as Rerun's transform, shifted by `origin`.
fn transform(frame: &Frame, origin: [f64; 3]) -> Transform3D {
    let q = frame.quaternion();
    let t = [0, 1, 2].map(|k| (frame.translation[k] + origin[k]) as f32);
    Transform3D::from_translation_rotation(
        t,
        Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]),
    )
}

fn mesh(geometry: &Geometry, c: [f32; 4]) -> Mesh3D {
    let m = TriangleMesh::of(geometry);
    Mesh3D::new(m.vertices)
        .with_triangle_indices(m.triangles)
        .with_albedo_factor(rgba(c))
}

impl SceneLog {
    /// A log into `rec`; the world's axes (z up) are logged once.
    pub fn new(rec: RecordingStream) -> Result<SceneLog, ViewerError> {
        rec.log_static("world", &ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(err)?;
        Ok(SceneLog {
            rec,
            robot_logged: false,
            items: HashMap::new(),
            trail: Vec::new(),
        })
    }

    /// The stream.
    pub fn recording(&self) -> &RecordingStream {
        &self.rec
    }

    /// Set the time of what follows: the run's step count and the episode index.
    pub fn set_time(&self, step: i64, episode: i64) {
        self.rec.set_time_sequence(STEP_TIMELINE, step);
        self.rec.set_time_sequence(EPISODE_TIMELINE, episode);
    }

    /// A new episode: the trail starts again; `text` goes to the `events` log.
    pub fn new_episode(&mut self, text: &str) -> Result<(), ViewerError> {
        self.trail.clear();
        self.rec.log("events", &TextLog::new(text)).map_err(err)
    }

    /// Log a view at the current time: the robot (its links' meshes once, static, at
    /// `world/robot/<link>/<k>` in the link frame; each link's frame at
    /// `world/robot/<link>`; the joints as scalars at `joints/<joint>`), each item at
    /// `world/<name>`, each path at `world/<name>`, the end effector at
    /// `world/end_effector` and its trail at `world/end_effector/trail`.
    pub fn log_view(&mut self, view: &View<'_>) -> Result<(), ViewerError> {
        let origin = view.origin;
        if let Some(robot) = &view.robot {
            let links = robot.model.links();
            if !self.robot_logged {
                for link in links {
                    for (k, shape) in link.collisions.iter().enumerate() {
                        let path = format!("world/robot/{}/{k}", link.name);
                        let local = Frame::from_isometry(&shape.origin);
                        self.rec
                            .log_static(path.as_str(), &transform(&local, [0.0; 3]))
                            .map_err(err)?;
                        let c = praxis_env::render::link_color(&link.name);
                        self.rec
                            .log_static(path.as_str(), &mesh(&shape.geometry, c))
                            .map_err(err)?;
                    }
                }
                self.robot_logged = true;
            }
            for (link, frame) in links.iter().zip(&robot.frames) {
                let path = format!("world/robot/{}", link.name);
                self.rec
                    .log(path.as_str(), &transform(frame, origin))
                    .map_err(err)?;
            }
            let model = robot.model;
            for (&id, &q) in model.actuated_joints().iter().zip(&robot.joints) {
                let path = format!("joints/{}", model.joint(id).name);
                self.rec
                    .log(path.as_str(), &Scalars::single(q))
                    .map_err(err)?;
            }
        }
        for item in &view.items {
            let path = format!("world/{}", item.name);
            let p = &item.primitive;
            let key = (p.geometry.clone(), p.color);
            if self.items.get(&item.name) != Some(&key) {
                self.rec
                    .log(path.as_str(), &mesh(&p.geometry, p.color))
                    .map_err(err)?;
                self.items.insert(item.name.clone(), key);
            }
            self.rec
                .log(path.as_str(), &transform(&p.pose, origin))
                .map_err(err)?;
        }
        for line in &view.paths {
            let points: Vec<[f32; 3]> = line
                .points
                .iter()
                .map(|p| view.to_world(*p).map(|v| v as f32))
                .collect();
            self.rec
                .log(
                    format!("world/{}", line.name).as_str(),
                    &LineStrips3D::new([points])
                        .with_radii([line.radius as f32])
                        .with_colors([color(line.color)]),
                )
                .map_err(err)?;
        }
        if let Some(ee) = view.end_effector {
            let p = view.to_world(ee).map(|v| v as f32);
            self.rec
                .log(
                    "world/end_effector",
                    &Points3D::new([p])
                        .with_radii([0.008])
                        .with_colors([color(EE_COLOR)]),
                )
                .map_err(err)?;
            if self.trail.len() == TRAIL_POINTS {
                self.trail.remove(0);
            }
            self.trail.push(p);
            if self.trail.len() > 1 {
                self.rec
                    .log(
                        "world/end_effector/trail",
                        &LineStrips3D::new([self.trail.clone()])
                            .with_radii([0.002])
                            .with_colors([color(EE_COLOR)]),
                    )
                    .map_err(err)?;
            }
        }
        Ok(())
    }

    /// Log a step's numbers at the current time: the reward at `reward` (none at a
    /// reset), every number and flag (0 or 1) of `info` at `info/<key>`.
    pub fn log_numbers(&self, reward: Option<f64>, info: &Info) -> Result<(), ViewerError> {
        if let Some(r) = reward {
            self.rec.log("reward", &Scalars::single(r)).map_err(err)?;
        }
        for (key, value) in &info.0 {
            let v = match value {
                InfoValue::Number(v) => *v,
                InfoValue::Flag(b) => f64::from(u8::from(*b)),
                _ => continue,
            };
            if v.is_finite() {
                self.rec
                    .log(format!("info/{key}").as_str(), &Scalars::single(v))
                    .map_err(err)?;
            }
        }
        Ok(())
    }

    /// Log a rendered frame at `camera/image`.
    pub fn log_image(&self, image: &RgbImage) -> Result<(), ViewerError> {
        let resolution = [image.width as u32, image.height as u32];
        self.rec
            .log(
                "camera/image",
                &Image::from_rgb24(image.data.clone(), resolution),
            )
            .map_err(err)
    }
}

/// The end effector's colour: magenta, unlike the arm, the targets and the objects.
const EE_COLOR: [f32; 4] = [0.85, 0.2, 0.75, 1.0];
