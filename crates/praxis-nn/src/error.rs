//! Errors of the network crate.

use std::path::PathBuf;

/// Everything that can go wrong saving, loading or configuring a network.
#[derive(Debug, thiserror::Error)]
pub enum NnError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A weights file is not valid safetensors or lacks a tensor.
    #[error("{path}: invalid weights: {why}")]
    BadWeights {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// A config file is malformed.
    #[error("{path}: invalid network config: {why}")]
    BadConfig {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// A flat parameter vector of the wrong length.
    #[error("expected {expected} parameters, got {got}")]
    WrongParamCount {
        /// Parameters of the network.
        expected: usize,
        /// Parameters given.
        got: usize,
    },
}
