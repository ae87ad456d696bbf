//! Headless rendering without a GPU: a ray caster over the scene's primitives (parry3d
//! ray casts, Lambert shading, a checkered floor, translucent markers), PNG snapshots and
//! animated GIF recordings of episodes.

pub use self::camera::Camera;
pub use self::gif_recorder::GifRecorder;
pub use self::primitive::{Primitive, TARGET_COLOR};
pub use self::ray_caster::{render, save_png};

mod camera;
mod gif_recorder;
mod primitive;
mod ray_caster;
