//! How a robot is loaded from what a user names: a bundled robot, or a URDF file whose
//! `package://` meshes are looked up in the folders the loader is given.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use crate::urdf::{UrdfSource, UrdfWarning};
use crate::{ModelError, RobotModel, bundled};

/// The environment variable that programs over praxis read for extra package folders
/// (colon-separated, as `PATH`): the CLI and the Python package pass it to
/// [`RobotLoader::with_path_list`]; the library itself reads no environment.
pub const PACKAGE_PATH_VAR: &str = "PRAXIS_PACKAGE_PATH";

/// Loads robots by name or URDF path, with the folders searched for ROS packages.
///
/// `package://PKG/rest` is looked up beside the URDF and in the folders above it first,
/// then as `DIR/PKG/rest` in each package folder, in the order given.
///
/// ```
/// use praxis_robot::RobotLoader;
/// let loader = RobotLoader::new().with_package_paths(["/opt/ros/share".into()]);
/// let panda = loader.load("panda").unwrap();
/// assert_eq!(panda.dof(), 9);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RobotLoader {
    package_paths: Vec<PathBuf>,
}

impl RobotLoader {
    /// A loader with no package folders.
    pub fn new() -> RobotLoader {
        RobotLoader::default()
    }

    /// The loader with `dirs` appended to its package folders.
    pub fn with_package_paths(mut self, dirs: impl IntoIterator<Item = PathBuf>) -> RobotLoader {
        self.package_paths.extend(dirs);
        self
    }

    /// The loader with the folders of a `PATH`-style list appended (as the value of
    /// [`PACKAGE_PATH_VAR`]; empty entries are skipped, `None` adds nothing).
    pub fn with_path_list(self, list: Option<&OsStr>) -> RobotLoader {
        let dirs: Vec<PathBuf> = list
            .map(|v| {
                std::env::split_paths(v)
                    .filter(|p| !p.as_os_str().is_empty())
                    .collect()
            })
            .unwrap_or_default();
        self.with_package_paths(dirs)
    }

    /// The package folders, in search order.
    pub fn package_paths(&self) -> &[PathBuf] {
        &self.package_paths
    }

    /// A bundled robot by name (`panda`, `pitcher`), or else the URDF file at that path.
    pub fn load(&self, spec: &str) -> Result<RobotModel, ModelError> {
        Ok(self.load_with_warnings(spec)?.0)
    }

    /// [`RobotLoader::load`], with the URDF faults repaired or skipped as PyBullet does
    /// (none for a bundled robot).
    pub fn load_with_warnings(
        &self,
        spec: &str,
    ) -> Result<(RobotModel, Vec<UrdfWarning>), ModelError> {
        if let Some(m) = bundled::by_name(spec) {
            return Ok((m, Vec::new()));
        }
        let path = Path::new(spec);
        if !path.exists() {
            return Err(ModelError::UnknownRobot {
                spec: spec.to_owned(),
                known: bundled::NAMES.join(", "),
            });
        }
        self.urdf_file_with_warnings(path)
    }

    /// The robot of a URDF file; meshes resolve against the file's folder (made absolute,
    /// so `package://` paths find the package above it whether the file was named by a
    /// relative or an absolute path), then against the package folders.
    pub fn urdf_file_with_warnings(
        &self,
        path: &Path,
    ) -> Result<(RobotModel, Vec<UrdfWarning>), ModelError> {
        let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
            path: path.to_owned(),
            source,
        })?;
        let base_dir = path
            .parent()
            .map(|p| {
                if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                }
            })
            .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf()));
        let (mut model, warnings) = RobotModel::from_urdf_with_warnings(&UrdfSource {
            text: &text,
            name: path.display().to_string(),
            base_dir,
            package_paths: self.package_paths.clone(),
        })?;
        model.source = crate::ModelSource::UrdfFile {
            path: std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned()),
            sha256: crate::sha256_hex(text.as_bytes()),
        };
        Ok((model, warnings))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_list_adds_its_folders_in_order_and_skips_empty_entries() {
        let list = std::env::join_paths(["/a", "", "/b"]).unwrap();
        let loader = RobotLoader::new()
            .with_package_paths([PathBuf::from("/first")])
            .with_path_list(Some(&list));
        assert_eq!(
            loader.package_paths(),
            [
                PathBuf::from("/first"),
                PathBuf::from("/a"),
                PathBuf::from("/b")
            ]
        );
        assert!(
            RobotLoader::new()
                .with_path_list(None)
                .package_paths()
                .is_empty()
        );
    }
}
