//! Building a [`RobotModel`] from URDF (parsed by `urdf-rs`), with validation that names
//! the offending element and line.

pub use self::builder::INERTIA_TOLERANCE;
pub use self::lenient::UrdfWarning;
pub use self::mesh::{MAX_MESH_VERTICES, load_mesh_vertices};

mod builder;
mod lenient;
mod mesh;

use self::builder::Builder;

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::error::ModelError;
use crate::model::RobotModel;

/// Where a URDF document came from: used to resolve mesh paths and to name errors.
#[derive(Debug, Clone)]
pub struct UrdfSource<'a> {
    /// The XML text.
    pub text: &'a str,
    /// Name used in error messages (a path, or `<bundled panda>`).
    pub name: String,
    /// Folder that `package://` and relative mesh paths resolve against (`None`: meshes are an error).
    pub base_dir: Option<PathBuf>,
    /// Folders holding ROS packages, searched for `package://PKG/rest` as `DIR/PKG/rest`
    /// after `base_dir` and the folders above it (see [`crate::RobotLoader`]).
    pub package_paths: Vec<PathBuf>,
}

impl RobotModel {
    /// Load a robot from a URDF file; meshes resolve against the file's folder (made
    /// absolute, so `package://` paths find the package above it whether the file was
    /// named by a relative or an absolute path). No package folders are searched: a
    /// [`crate::RobotLoader`] gives them.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<RobotModel, ModelError> {
        Ok(RobotModel::from_urdf_file_with_warnings(path)?.0)
    }

    /// [`RobotModel::from_urdf_file`], with the faults it repaired or skipped as PyBullet
    /// does (see [`UrdfWarning`]).
    pub fn from_urdf_file_with_warnings(
        path: impl AsRef<Path>,
    ) -> Result<(RobotModel, Vec<UrdfWarning>), ModelError> {
        crate::RobotLoader::new().urdf_file_with_warnings(path.as_ref())
    }

    /// Load a robot from URDF text.
    pub fn from_urdf(src: &UrdfSource<'_>) -> Result<RobotModel, ModelError> {
        Ok(RobotModel::from_urdf_with_warnings(src)?.0)
    }

    /// [`RobotModel::from_urdf`], with the faults it repaired or skipped as PyBullet does.
    pub fn from_urdf_with_warnings(
        src: &UrdfSource<'_>,
    ) -> Result<(RobotModel, Vec<UrdfWarning>), ModelError> {
        // What PyBullet tolerates is repaired first (lines kept in place).
        let text_as_given = src.text;
        let (text, warnings) = lenient::repair(src.text, &src.name)?;
        let src = &UrdfSource {
            text: &text,
            name: src.name.clone(),
            base_dir: src.base_dir.clone(),
            package_paths: src.package_paths.clone(),
        };
        // Well-formedness first, for an error message with line and column.
        let doc = roxmltree::Document::parse(src.text).map_err(|e| ModelError::Parse {
            source_name: src.name.clone(),
            message: e.to_string(),
        })?;
        if doc.root_element().tag_name().name() != "robot" {
            return Err(ModelError::Parse {
                source_name: src.name.clone(),
                message: format!(
                    "the root element is <{}>, expected <robot>",
                    doc.root_element().tag_name().name()
                ),
            });
        }
        let robot = urdf_rs::read_from_string(src.text).map_err(|e| ModelError::Parse {
            source_name: src.name.clone(),
            message: e.to_string(),
        })?;
        let builder = Builder {
            src,
            original: text_as_given,
            warnings: Default::default(),
        };
        let model = builder.build(&robot)?;
        let mut warnings = warnings;
        warnings.extend(builder.warnings.into_inner());
        warnings.sort_by_key(|w| w.at.line);
        Ok((model, warnings))
    }
}

/// A URDF `<origin xyz rpy>` as an isometry (rpy: fixed-axis roll about x, pitch about y, yaw about z).
pub fn pose_to_isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    )
}

/// Candidate files for a URDF mesh reference, most likely first.
///
/// `package://PKG/rest` is looked up as `BASE/PKG/rest`, `BASE/rest`, then `rest` and
/// `PKG/rest` in each folder above `BASE` (the usual `PKG/urdf/robot.urdf` layout);
/// `file://` paths are taken as they are; relative paths resolve against `BASE`; then the
/// `package_paths` (`DIR/PKG/rest`).
pub fn resolve_mesh_path(
    filename: &str,
    base_dir: Option<&Path>,
    package_paths: &[PathBuf],
) -> Vec<PathBuf> {
    if let Some(abs) = filename.strip_prefix("file://") {
        return vec![PathBuf::from(abs)];
    }
    let Some(base) = base_dir else {
        return vec![PathBuf::from(filename)];
    };
    if let Some(rest) = filename.strip_prefix("package://") {
        // `package:///path` (an empty package name, which PyBullet accepts): the path
        // relative to the URDF's folder and the folders above it.
        if let Some(path) = rest.strip_prefix('/') {
            // Every folder above the URDF's, as PyBullet searches (Talos' `package:///
            // example-robot-data/robots/…` lies four levels up), then the package folders.
            let mut out = vec![base.join(path)];
            out.extend(base.ancestors().skip(1).map(|a| a.join(path)));
            out.extend(package_paths.iter().map(|d| d.join(path)));
            out.push(PathBuf::from(rest));
            return out;
        }
        let after_pkg = rest.split_once('/').map_or(rest, |(_, r)| r);
        let mut out = vec![base.join(rest), base.join(after_pkg)];
        for anc in base.ancestors().skip(1).take(3) {
            out.push(anc.join(after_pkg));
            out.push(anc.join(rest));
        }
        out.extend(package_paths.iter().map(|d| d.join(rest)));
        return out;
    }
    let p = Path::new(filename);
    if p.is_absolute() {
        vec![p.to_path_buf()]
    } else {
        vec![base.join(p)]
    }
}

/// The 1-based line of `<kind ... name="name"` in `text`, if present.
fn locate(text: &str, kind: &str, name: &str) -> Option<usize> {
    let open = format!("<{kind}");
    let mut from = 0;
    while let Some(pos) = text[from..].find(&open) {
        let start = from + pos;
        let tag_end = text[start..].find('>').map_or(text.len(), |e| start + e);
        let tag = &text[start..tag_end];
        let next = tag.as_bytes().get(open.len()).copied();
        if matches!(next, Some(b' ' | b'\t' | b'\n' | b'\r'))
            && (tag.contains(&format!("name=\"{name}\""))
                || tag.contains(&format!("name='{name}'")))
        {
            return Some(text[..start].matches('\n').count() + 1);
        }
        from = start + open.len();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_finds_the_element_line() {
        let text = "<robot>\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\">\n";
        assert_eq!(locate(text, "link", "a"), Some(2));
        assert_eq!(locate(text, "joint", "j"), Some(3));
        assert_eq!(locate(text, "link", "j"), None);
    }

    #[test]
    fn a_triple_slash_package_path_is_looked_for_in_every_folder_above() {
        // Talos' `package:///example-robot-data/robots/…`, from share/example-robot-data/
        // robots/talos_data/robots: found in share/, four folders up.
        let base = Path::new("/p/share/example-robot-data/robots/talos_data/robots");
        let c = resolve_mesh_path(
            "package:///example-robot-data/robots/talos_data/meshes/a.stl",
            Some(base),
            &[PathBuf::from("/ros")],
        );
        assert_eq!(
            c[0],
            base.join("example-robot-data/robots/talos_data/meshes/a.stl")
        );
        assert!(c.contains(&PathBuf::from(
            "/p/share/example-robot-data/robots/talos_data/meshes/a.stl"
        )));
        assert!(c.contains(&PathBuf::from(
            "/ros/example-robot-data/robots/talos_data/meshes/a.stl"
        )));
    }

    #[test]
    fn package_paths_try_the_urdf_folder_first() {
        let dirs = [PathBuf::from("/ros/share")];
        let c = resolve_mesh_path(
            "package://pkg/meshes/a.stl",
            Some(Path::new("/x/pkg/urdf")),
            &dirs,
        );
        assert_eq!(c[0], PathBuf::from("/x/pkg/urdf/pkg/meshes/a.stl"));
        assert_eq!(c[1], PathBuf::from("/x/pkg/urdf/meshes/a.stl"));
        assert!(c.contains(&PathBuf::from("/x/pkg/meshes/a.stl")));
        // The package folders come last.
        assert_eq!(
            c.last(),
            Some(&PathBuf::from("/ros/share/pkg/meshes/a.stl"))
        );
    }
}
