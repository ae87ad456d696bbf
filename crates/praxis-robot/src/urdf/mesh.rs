//! Reading the vertices of collision meshes (Wavefront OBJ, binary and ASCII STL, COLLADA), which
//! praxis approximates by their convex hull.

use std::path::Path;

/// Read the vertex positions of an `.obj`, `.stl` or COLLADA `.dae` mesh.
///
/// Other formats are rejected with a message: convert them, or replace the mesh by
/// primitives in the URDF.
pub fn load_mesh_vertices(path: &Path) -> Result<Vec<[f64; 3]>, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let vertices = match ext.as_str() {
        "obj" => parse_obj(&String::from_utf8_lossy(&bytes))?,
        "stl" => parse_stl(&bytes)?,
        "dae" => parse_collada(&String::from_utf8_lossy(&bytes))?,
        other => {
            return Err(format!(
                "unsupported mesh format '.{other}': praxis reads .obj, .stl and .dae and \
                 approximates them by their convex hull; convert the mesh or use \
                 box/cylinder/sphere/capsule"
            ));
        }
    };
    if vertices.len() > MAX_MESH_VERTICES {
        return Err(format!(
            "mesh has {} vertices (about {} triangles), more than the {MAX_MESH_VERTICES} \
             praxis approximates by a convex hull (the hull would take minutes); simplify it \
             (e.g. Blender's Decimate or MeshLab's quadric edge collapse) or use primitives",
            vertices.len(),
            vertices.len() / 3
        ));
    }
    if vertices.len() < 4 {
        return Err(format!(
            "mesh has {} vertices; a convex hull needs at least 4",
            vertices.len()
        ));
    }
    Ok(vertices)
}

fn parse_obj(text: &str) -> Result<Vec<[f64; 3]>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        if it.next() != Some("v") {
            continue;
        }
        let mut v = [0.0; 3];
        for c in v.iter_mut() {
            *c = it
                .next()
                .and_then(|t| t.parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("line {}: malformed vertex '{line}'", n + 1))?;
        }
        out.push(v);
    }
    Ok(out)
}

fn parse_stl(bytes: &[u8]) -> Result<Vec<[f64; 3]>, String> {
    // Binary STL: 80-byte header, u32 count, 50 bytes per triangle.
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * n {
            let mut out = Vec::with_capacity(3 * n);
            for t in 0..n {
                let tri = &bytes[84 + 50 * t..84 + 50 * (t + 1)];
                for k in 0..3 {
                    let mut v = [0.0; 3];
                    for (c, slot) in v.iter_mut().enumerate() {
                        let o = 12 + 12 * k + 4 * c;
                        *slot =
                            f32::from_le_bytes([tri[o], tri[o + 1], tri[o + 2], tri[o + 3]]) as f64;
                    }
                    if v.iter().any(|x| !x.is_finite()) {
                        return Err(format!("triangle {t}: non-finite vertex"));
                    }
                    out.push(v);
                }
            }
            return Ok(out);
        }
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|_| "neither a binary STL of consistent size nor ASCII STL".to_owned())?;
    if !text.trim_start().starts_with("solid") {
        return Err("neither a binary STL of consistent size nor ASCII STL".to_owned());
    }
    parse_obj(
        &text
            .lines()
            .filter_map(|l| {
                l.trim_start()
                    .strip_prefix("vertex")
                    .map(|r| format!("v {r}"))
            })
            .collect::<Vec<_>>()
            .join("\n"),
    )
}

/// The most vertices a collision mesh may have (100 000 triangles of an STL): the convex
/// hull of more takes minutes.
pub const MAX_MESH_VERTICES: usize = 300_000;

/// The first descendant of `n` with tag `tag`.
fn find<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.descendants().find(|c| c.has_tag_name(tag))
}

/// The vertices of a COLLADA (`.dae`) document, in metres and Z up: the `POSITION` sources
/// of its meshes, placed by the nodes of its visual scene that instantiate them
/// (`matrix`, `translate`, `rotate`, `scale`), or as they are when no scene instantiates
/// them. Read with roxmltree; only what a convex hull needs (no materials, no animation).
fn parse_collada(text: &str) -> Result<Vec<[f64; 3]>, String> {
    use nalgebra::{Matrix4, Rotation3, Unit, Vector3};
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("malformed COLLADA: {e}"))?;
    let root = doc.root_element();
    let numbers = |n: roxmltree::Node| -> Result<Vec<f64>, String> {
        n.text()
            .unwrap_or("")
            .split_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .map_err(|_| format!("'{t}' is not a number"))
            })
            .collect()
    };
    let meter = find(root, "unit")
        .and_then(|u| u.attribute("meter"))
        .and_then(|m| m.parse::<f64>().ok())
        .unwrap_or(1.0);
    let up = find(root, "up_axis")
        .and_then(|u| u.text())
        .unwrap_or("Y_UP")
        .trim()
        .to_owned();
    // Positions per geometry id.
    let mut geometries: Vec<(String, Vec<[f64; 3]>)> = Vec::new();
    for g in root.descendants().filter(|n| n.has_tag_name("geometry")) {
        let Some(mesh) = g.children().find(|c| c.has_tag_name("mesh")) else {
            continue;
        };
        let Some(vertices) = mesh.children().find(|c| c.has_tag_name("vertices")) else {
            continue;
        };
        let source_id = vertices
            .children()
            .find(|i| i.has_tag_name("input") && i.attribute("semantic") == Some("POSITION"))
            .and_then(|i| i.attribute("source"))
            .map(|s| s.trim_start_matches('#').to_owned());
        let Some(src) = source_id.and_then(|id| {
            mesh.children()
                .find(|c| c.has_tag_name("source") && c.attribute("id") == Some(id.as_str()))
        }) else {
            continue;
        };
        let Some(array) = find(src, "float_array") else {
            continue;
        };
        let v = numbers(array)?;
        let points = v.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
        geometries.push((g.attribute("id").unwrap_or("").to_owned(), points));
    }
    // A node's transform: its transform elements in order.
    let local = |node: roxmltree::Node| -> Result<Matrix4<f64>, String> {
        let mut m = Matrix4::identity();
        for t in node.children().filter(roxmltree::Node::is_element) {
            let v = || numbers(t);
            let step = match t.tag_name().name() {
                "matrix" => {
                    let v = v()?;
                    if v.len() != 16 {
                        return Err("a <matrix> needs 16 numbers".into());
                    }
                    Matrix4::from_row_slice(&v)
                }
                "translate" => match v()?[..] {
                    [x, y, z] => Matrix4::new_translation(&Vector3::new(x, y, z)),
                    _ => return Err("a <translate> needs 3 numbers".into()),
                },
                "scale" => match v()?[..] {
                    [x, y, z] => Matrix4::new_nonuniform_scaling(&Vector3::new(x, y, z)),
                    _ => return Err("a <scale> needs 3 numbers".into()),
                },
                "rotate" => match v()?[..] {
                    [x, y, z, deg] => Unit::try_new(Vector3::new(x, y, z), 1e-12)
                        .map(|a| Rotation3::from_axis_angle(&a, deg.to_radians()).to_homogeneous())
                        .unwrap_or_else(Matrix4::identity),
                    _ => return Err("a <rotate> needs 4 numbers".into()),
                },
                _ => continue,
            };
            m *= step;
        }
        Ok(m)
    };
    let mut out = Vec::new();
    let instances: Vec<_> = root
        .descendants()
        .filter(|n| n.has_tag_name("instance_geometry"))
        .filter(|n| n.ancestors().any(|a| a.has_tag_name("visual_scene")))
        .collect();
    let mut placed = |points: &[[f64; 3]], m: &Matrix4<f64>| {
        for p in points {
            let q = m.transform_point(&nalgebra::Point3::new(p[0], p[1], p[2]));
            out.push([q.x, q.y, q.z]);
        }
    };
    if instances.is_empty() {
        for (_, points) in &geometries {
            placed(points, &Matrix4::identity());
        }
    } else {
        for inst in instances {
            let id = inst.attribute("url").unwrap_or("").trim_start_matches('#');
            let Some((_, points)) = geometries.iter().find(|(g, _)| g == id) else {
                continue;
            };
            // Compose the transforms of the enclosing nodes, outermost first.
            let mut nodes: Vec<_> = inst
                .ancestors()
                .filter(|a| a.has_tag_name("node"))
                .collect();
            nodes.reverse();
            let mut m = Matrix4::identity();
            for n in nodes {
                m *= local(n)?;
            }
            placed(points, &m);
        }
    }
    // To metres and Z up.
    for p in &mut out {
        let [x, y, z] = p.map(|c| c * meter);
        *p = match up.as_str() {
            "Y_UP" => [x, -z, y],
            "X_UP" => [-y, -z, x],
            _ => [x, y, z],
        };
    }
    if out.iter().flatten().any(|c| !c.is_finite()) {
        return Err("a vertex is not finite".into());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_vertices_are_read() {
        let v = parse_obj("# c\nv 0 0 0\nv 1 0 0\nvn 0 0 1\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert_eq!(v, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        assert!(parse_obj("v 1 x 0\n").is_err());
    }

    #[test]
    fn ascii_and_binary_stl_agree() {
        let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        let a = parse_stl(ascii.as_bytes()).unwrap();
        let mut bin = vec![0u8; 80];
        bin.extend_from_slice(&1u32.to_le_bytes());
        bin.extend_from_slice(&[0u8; 12]);
        for v in [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]] {
            for c in v {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
        bin.extend_from_slice(&[0u8; 2]);
        assert_eq!(parse_stl(&bin).unwrap(), a);
    }
}
