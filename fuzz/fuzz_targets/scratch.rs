//! A per-process scratch file for the targets whose parser reads a path.

use std::path::PathBuf;

/// Write `data` to this process's scratch file named `name` and return its path.
pub fn file(name: &str, data: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let path = dir.join(name);
    std::fs::write(&path, data).expect("scratch file");
    path
}
