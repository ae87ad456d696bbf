//! Watch praxis worlds in [Rerun](https://rerun.io): [`RerunRecorder`], an env wrapper
//! that logs what any env shows ([`praxis_env::render::View`]: the robot's links and
//! their frames, targets, goals, objects, boards, the ball's flight, the end-effector
//! trail), the reward and every number of `info` on a `step` timeline, and the camera
//! image where the env renders one — to a live viewer or an `.rrd` recording.
//!
//! The entity layout is docs/viewer.md's; the Python package's `RerunRecorder` logs the
//! same paths from the same views.
//!
//! Everything here is behind the `rerun` feature: without it the crate is empty, so that
//! `cargo test --workspace` does not build Rerun's SDK (`praxis --features viewer` and
//! `scripts/test_viewer.sh` turn it on).
#![cfg(feature = "rerun")]

pub use self::rerun_recorder::RerunRecorder;
pub use self::scene_log::SceneLog;

mod rerun_recorder;
mod scene_log;

pub use re_sdk::RecordingStream;

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Sink {
    /// A live viewer: one already listening on Rerun's port (9876), else a `rerun` from
    /// `PATH` started for it.
    Viewer,
    /// An `.rrd` file, written as the run goes (Rerun's own format, read by its viewer and
    /// its Python SDK).
    File(std::path::PathBuf),
}

/// What went wrong opening or writing a recording.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No viewer to show the recording in.
    #[error(
        "no Rerun viewer to connect to or start ({why}); install one with \
         `pip install rerun-sdk==0.36.3` (it puts `rerun` on PATH), or record to a file \
         with --rrd FILE"
    )]
    NoViewer {
        /// Rerun's message.
        why: String,
    },
    /// The recording could not be opened or written.
    #[error("Rerun recording {target}: {why}")]
    Recording {
        /// The file, or `viewer`.
        target: String,
        /// Rerun's message.
        why: String,
    },
}

/// The application id of praxis's recordings.
pub const APPLICATION_ID: &str = "praxis";

/// Open a recording stream to `sink`, named `recording` (the env id, say).
pub fn open(sink: &Sink, recording: &str) -> Result<RecordingStream, ViewerError> {
    let builder = re_sdk::RecordingStreamBuilder::new(APPLICATION_ID).recording_name(recording);
    match sink {
        // A missing viewer is an error here, not a stream that waits for a connection.
        Sink::Viewer => builder
            .spawn_opts(&re_sdk::SpawnOptions::default())
            .map_err(|e| ViewerError::NoViewer {
                // Rerun's first line says what failed; its install advice is ours below.
                why: e.to_string().lines().next().unwrap_or("").trim().to_owned(),
            }),
        Sink::File(path) => {
            if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty())
                && !parent.is_dir()
            {
                return Err(ViewerError::Recording {
                    target: path.display().to_string(),
                    why: format!("the folder {} does not exist", parent.display()),
                });
            }
            builder.save(path).map_err(|e| ViewerError::Recording {
                target: path.display().to_string(),
                why: e.to_string(),
            })
        }
    }
}

/// Write out what a stream holds (a file's last bytes, a viewer's last messages), waiting
/// at most five seconds for a viewer.
pub fn finish(rec: &RecordingStream) -> Result<(), ViewerError> {
    rec.flush_with_timeout(std::time::Duration::from_secs(5))
        .map_err(|e| ViewerError::Recording {
            target: "flush".into(),
            why: e.to_string(),
        })
}
