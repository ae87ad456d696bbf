//! Reading the vertices of collision meshes (Wavefront OBJ, binary and ASCII STL), which
//! praxis approximates by their convex hull.

use std::path::Path;

/// Read the vertex positions of an `.obj` or `.stl` mesh.
///
/// Other formats (e.g. COLLADA `.dae`) are rejected with a message: convert them, or
/// replace the mesh by primitives in the URDF.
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
        other => {
            return Err(format!(
                "unsupported mesh format '.{other}': praxis reads .obj and .stl and approximates \
                 them by their convex hull; convert the mesh or use box/cylinder/sphere/capsule"
            ));
        }
    };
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
