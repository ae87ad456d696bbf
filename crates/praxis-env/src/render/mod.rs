//! Headless rendering without a GPU: a ray caster over the scene's primitives (parry3d
//! ray casts, Lambert shading, a checkered floor, translucent markers), PNG snapshots and
//! animated GIF recordings of episodes; the named [`View`] of an env that the ray caster
//! and the viewers draw, and every geometry as a [`TriangleMesh`].

pub use self::camera::Camera;
pub use self::gif_recorder::GifRecorder;
pub use self::primitive::{Primitive, TARGET_COLOR, link_color};
pub use self::ray_caster::{render, save_png};
pub use self::triangle_mesh::TriangleMesh;
pub use self::view::{Item, Path, RobotView, View};

mod camera;
mod gif_recorder;
mod primitive;
mod ray_caster;
mod triangle_mesh;
mod view;
