//! Where a robot model came from, so that a trained model folder can name its robot
//! exactly: a bundled name, or a URDF file with the SHA-256 of its content.

use std::path::PathBuf;

use sha2::{Digest, Sha256};

/// The origin of a [`crate::RobotModel`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModelSource {
    /// A robot bundled with praxis (`panda`, `pitcher`).
    Bundled(String),
    /// A URDF file: its absolute path and the SHA-256 of its bytes (hex).
    UrdfFile {
        /// The file, made absolute.
        path: PathBuf,
        /// SHA-256 of the file's content, lowercase hex.
        sha256: String,
    },
    /// URDF text given directly: the SHA-256 of the text (hex).
    UrdfText {
        /// SHA-256 of the text, lowercase hex.
        sha256: String,
    },
}

impl ModelSource {
    /// What [`crate::bundled::load`] takes to load the same robot again: the bundled name
    /// or the file's path (`None` for text).
    pub fn spec(&self) -> Option<String> {
        match self {
            ModelSource::Bundled(name) => Some(name.clone()),
            ModelSource::UrdfFile { path, .. } => Some(path.display().to_string()),
            ModelSource::UrdfText { .. } => None,
        }
    }

    /// The SHA-256 of the URDF (`None` for a bundled robot).
    pub fn sha256(&self) -> Option<&str> {
        match self {
            ModelSource::Bundled(_) => None,
            ModelSource::UrdfFile { sha256, .. } | ModelSource::UrdfText { sha256 } => Some(sha256),
        }
    }
}

/// SHA-256 of `bytes`, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}
