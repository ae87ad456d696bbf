use std::path::Path;

use nalgebra::Vector3;
use parry3d::math::Vector;
use parry3d::query::Ray;
use praxis_robot::collision::{parry_shape, to_pose};

use super::{Camera, Primitive};
use crate::RgbImage;

struct Prepared {
    shape: parry3d::shape::SharedShape,
    pose: parry3d::math::Pose,
    center: Vector3<f64>,
    radius: f64,
    color: [f32; 4],
}

/// Render `primitives` over a checkered floor (z = 0) and a sky gradient.
pub fn render(camera: &Camera, primitives: &[Primitive]) -> RgbImage {
    let prepared: Vec<Prepared> = primitives
        .iter()
        .filter_map(|p| {
            let (shape, extra) = parry_shape(&p.geometry)?;
            let frame = p.pose.compose(&praxis_robot::Frame::from_isometry(&extra));
            let pose = to_pose(&frame);
            let bs = shape.compute_bounding_sphere(&pose);
            let c = bs.center();
            Some(Prepared {
                shape,
                pose,
                center: Vector3::new(c.x as f64, c.y as f64, c.z as f64),
                radius: bs.radius() as f64,
                color: p.color,
            })
        })
        .collect();
    let (w, h) = (camera.width.max(1), camera.height.max(1));
    let eye = Vector3::from(camera.eye);
    let forward = (Vector3::from(camera.target) - eye).normalize();
    let right = forward
        .cross(&Vector3::z())
        .try_normalize(1e-9)
        .unwrap_or(Vector3::x());
    let up = right.cross(&forward);
    let tan = (camera.fov_y_deg.to_radians() / 2.0).tan();
    let aspect = w as f64 / h as f64;
    let light = Vector3::new(0.4, 0.3, 1.0).normalize();
    let mut img = RgbImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let sx = (2.0 * (x as f64 + 0.5) / w as f64 - 1.0) * tan * aspect;
            let sy = (1.0 - 2.0 * (y as f64 + 0.5) / h as f64) * tan;
            let dir = (forward + right * sx + up * sy).normalize();
            let rgb = shade(&prepared, &eye, &dir, &light);
            let i = 3 * (y * w + x);
            for (byte, v) in img.data[i..i + 3].iter_mut().zip(rgb) {
                *byte = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
            }
        }
    }
    img
}

fn shade(
    prims: &[Prepared],
    eye: &Vector3<f64>,
    dir: &Vector3<f64>,
    light: &Vector3<f64>,
) -> [f64; 3] {
    // Background: floor or sky.
    let mut best_t = f64::INFINITY;
    let mut color = if dir.z < -1e-9 {
        let t = -eye.z / dir.z;
        best_t = t;
        let p = eye + dir * t;
        let checker = ((p.x / 0.25).floor() + (p.y / 0.25).floor()) as i64 % 2 == 0;
        let base = if checker { 0.78 } else { 0.62 };
        let fade = (-t / 8.0).exp();
        let v = base * fade + 0.85 * (1.0 - fade);
        [v, v, v * 0.98]
    } else {
        let s = 0.6 + 0.4 * dir.z.max(0.0);
        [0.55 * s + 0.3, 0.7 * s + 0.2, 0.95]
    };
    let ray = Ray::new(
        Vector::new(eye.x as f32, eye.y as f32, eye.z as f32),
        Vector::new(dir.x as f32, dir.y as f32, dir.z as f32),
    );
    let mut translucent: Vec<(f64, [f64; 4])> = Vec::new();
    for p in prims {
        // Bounding-sphere cull.
        let oc = p.center - eye;
        let along = oc.dot(dir);
        if along + p.radius < 0.0 || oc.norm_squared() - along * along > p.radius * p.radius {
            continue;
        }
        let Some(hit) = p
            .shape
            .cast_ray_and_get_normal(&p.pose, &ray, best_t as f32, true)
        else {
            continue;
        };
        let t = hit.time_of_impact as f64;
        let n = Vector3::new(
            hit.normal.x as f64,
            hit.normal.y as f64,
            hit.normal.z as f64,
        );
        // The sun from above plus a little light from the camera, so that faces turned
        // away from the sun (a vertical board facing the viewer) keep their colour.
        let lambert = 0.35 + 0.45 * n.dot(light).max(0.0) + 0.25 * (-n.dot(dir)).max(0.0);
        let c = [
            p.color[0] as f64 * lambert,
            p.color[1] as f64 * lambert,
            p.color[2] as f64 * lambert,
        ];
        if p.color[3] >= 1.0 {
            if t < best_t {
                best_t = t;
                color = c;
            }
        } else {
            translucent.push((t, [c[0], c[1], c[2], p.color[3] as f64]));
        }
    }
    translucent.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (t, c) in translucent {
        if t < best_t {
            for (dst, src) in color.iter_mut().zip(c) {
                *dst = *dst * (1.0 - c[3]) + src * c[3];
            }
        }
    }
    color
}

/// Write an image as PNG (atomically: a temporary file renamed into place).
pub fn save_png(img: &RgbImage, path: &Path) -> std::io::Result<()> {
    let tmp = path.with_extension("png.tmp");
    {
        let file = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        let mut enc = png::Encoder::new(file, img.width as u32, img.height as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(std::io::Error::other)?;
        writer
            .write_image_data(&img.data)
            .map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)?;
    }
    std::fs::rename(&tmp, path)
}
