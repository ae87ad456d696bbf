//! An env's [`View`] as Python data, for `praxis.wrappers.RerunRecorder` (which logs it
//! with Rerun's Python SDK under the same entity paths as the Rust `praxis-viewer`).

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

use numpy::{PyArray1, PyArrayMethods};
use praxis_env::render::{Primitive, TriangleMesh, View};
use praxis_robot::Frame;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// A frame as `(translation, quaternion xyzw)`, shifted by `origin`.
fn pose(frame: &Frame, origin: [f64; 3]) -> ([f64; 3], [f64; 4]) {
    let q = frame.quaternion();
    (
        [0, 1, 2].map(|k| frame.translation[k] + origin[k]),
        [q.i, q.j, q.k, q.w],
    )
}

/// A mesh as `vertices` (`v × 3` float32) and `triangles` (`t × 3` uint32) in `d`.
fn put_mesh(py: Python<'_>, d: &Bound<'_, PyDict>, mesh: TriangleMesh) -> PyResult<()> {
    let nv = mesh.vertices.len();
    let nt = mesh.triangles.len();
    let v: Vec<f32> = mesh.vertices.into_iter().flatten().collect();
    let t: Vec<u32> = mesh.triangles.into_iter().flatten().collect();
    d.set_item("vertices", PyArray1::from_vec(py, v).reshape([nv, 3])?)?;
    d.set_item("triangles", PyArray1::from_vec(py, t).reshape([nt, 3])?)?;
    Ok(())
}

/// A stable number for a shape and colour: a viewer sends an item's mesh again only when
/// it changes.
fn shape_id(p: &Primitive) -> u64 {
    let mut h = DefaultHasher::new();
    format!("{:?}{:?}", p.geometry, p.color).hash(&mut h);
    h.finish()
}

/// The view as a dict: `origin`, `end_effector` (world frame) or `None`, `items` (each
/// `name`, `shape_id`, `translation`, `quaternion`, `color`, and with `meshes` its
/// `vertices`/`triangles`), `paths` (`name`, `points` `n × 3`, `radius`, `color`), and
/// `robot` or `None` (`links`, `translations` `n × 3`, `quaternions` `n × 4` xyzw,
/// `joint_names`, `joints`, and with `meshes` `shapes`: every collision shape as `link`,
/// `index`, its pose in the link frame, `color` and its mesh).
pub fn view_dict<'py>(
    py: Python<'py>,
    view: &View<'_>,
    meshes: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let origin = view.origin;
    d.set_item("origin", origin.to_vec())?;
    d.set_item(
        "end_effector",
        view.end_effector.map(|p| view.to_world(p).to_vec()),
    )?;
    let items = PyList::empty(py);
    for item in &view.items {
        let p = &item.primitive;
        let e = PyDict::new(py);
        let (t, q) = pose(&p.pose, origin);
        e.set_item("name", &item.name)?;
        e.set_item("shape_id", shape_id(p))?;
        e.set_item("translation", t.to_vec())?;
        e.set_item("quaternion", q.to_vec())?;
        e.set_item("color", p.color.to_vec())?;
        if meshes {
            put_mesh(py, &e, TriangleMesh::of(&p.geometry))?;
        }
        items.append(e)?;
    }
    d.set_item("items", items)?;
    let paths = PyList::empty(py);
    for path in &view.paths {
        let e = PyDict::new(py);
        let pts: Vec<f64> = path.points.iter().flat_map(|p| view.to_world(*p)).collect();
        e.set_item("name", &path.name)?;
        e.set_item(
            "points",
            PyArray1::from_vec(py, pts).reshape([path.points.len(), 3])?,
        )?;
        e.set_item("radius", path.radius)?;
        e.set_item("color", path.color.to_vec())?;
        paths.append(e)?;
    }
    d.set_item("paths", paths)?;
    match &view.robot {
        None => d.set_item("robot", py.None())?,
        Some(r) => {
            let e = PyDict::new(py);
            let links = r.model.links();
            let n = links.len().min(r.frames.len());
            let (mut ts, mut qs) = (Vec::with_capacity(3 * n), Vec::with_capacity(4 * n));
            for f in &r.frames[..n] {
                let (t, q) = pose(f, origin);
                ts.extend(t);
                qs.extend(q);
            }
            let names: Vec<&str> = links[..n].iter().map(|l| l.name.as_str()).collect();
            e.set_item("links", names)?;
            e.set_item("translations", PyArray1::from_vec(py, ts).reshape([n, 3])?)?;
            e.set_item("quaternions", PyArray1::from_vec(py, qs).reshape([n, 4])?)?;
            let joint_names: Vec<&str> = r
                .model
                .actuated_joints()
                .iter()
                .map(|&j| r.model.joint(j).name.as_str())
                .collect();
            e.set_item("joint_names", joint_names)?;
            e.set_item("joints", PyArray1::from_slice(py, &r.joints))?;
            if meshes {
                let shapes = PyList::empty(py);
                for link in links {
                    for (k, c) in link.collisions.iter().enumerate() {
                        let s = PyDict::new(py);
                        let (t, q) = pose(&Frame::from_isometry(&c.origin), [0.0; 3]);
                        s.set_item("link", &link.name)?;
                        s.set_item("index", k)?;
                        s.set_item("translation", t.to_vec())?;
                        s.set_item("quaternion", q.to_vec())?;
                        s.set_item("color", praxis_env::render::link_color(&link.name).to_vec())?;
                        put_mesh(py, &s, TriangleMesh::of(&c.geometry))?;
                        shapes.append(s)?;
                    }
                }
                e.set_item("shapes", shapes)?;
            }
            d.set_item("robot", e)?;
        }
    }
    Ok(d)
}
