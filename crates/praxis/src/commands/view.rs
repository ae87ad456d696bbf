//! `--view` and `--rrd FILE`: the commands that run episodes show them in Rerun
//! (docs/viewer.md). The viewer is a cargo feature (`--features viewer`); without it the
//! flags are refused with the command that builds it.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use praxis_env::Env;

/// The viewer flags of `env run`, `env replay`, `rl eval` and `pitch`.
#[derive(Debug, Args, Clone, Default)]
pub struct ViewArgs {
    /// Show the episodes live in a Rerun viewer: one already listening on Rerun's port, or
    /// `rerun` from PATH started (`pip install rerun-sdk==0.36.*`). Needs a build with
    /// `--features viewer`.
    #[arg(long, conflicts_with = "rrd")]
    pub view: bool,
    /// Record the episodes as a Rerun recording (open it with `rerun FILE.rrd`). Needs a
    /// build with `--features viewer`.
    #[arg(long, value_name = "FILE.rrd")]
    pub rrd: Option<PathBuf>,
}

/// A recording in progress: what `finish` writes out and reports.
pub struct Viewing {
    #[cfg(feature = "viewer")]
    rec: praxis_viewer::RecordingStream,
    target: String,
}

impl ViewArgs {
    /// Whether a viewer or recording was asked for.
    pub fn wanted(&self) -> bool {
        self.view || self.rrd.is_some()
    }

    /// `env` wrapped in a `RerunRecorder` when asked for (the recording named `name`),
    /// else `env` itself.
    pub fn wrap(&self, env: Box<dyn Env>, name: &str) -> Result<(Box<dyn Env>, Option<Viewing>)> {
        if !self.wanted() {
            return Ok((env, None));
        }
        #[cfg(feature = "viewer")]
        {
            let (log, viewing) = self.open(name)?;
            Ok((
                Box::new(praxis_viewer::RerunRecorder::new(env, log)),
                Some(viewing),
            ))
        }
        #[cfg(not(feature = "viewer"))]
        {
            let _ = (env, name);
            Err(self.refusal())
        }
    }

    /// A scene log to the viewer or file asked for.
    #[cfg(feature = "viewer")]
    pub fn open(&self, name: &str) -> Result<(praxis_viewer::SceneLog, Viewing)> {
        let (sink, target) = match &self.rrd {
            Some(path) => (
                praxis_viewer::Sink::File(path.clone()),
                path.display().to_string(),
            ),
            None => (praxis_viewer::Sink::Viewer, "the Rerun viewer".to_string()),
        };
        let rec = praxis_viewer::open(&sink, name)?;
        let log = praxis_viewer::SceneLog::new(rec.clone())?;
        Ok((log, Viewing { rec, target }))
    }

    /// Without the feature: the flags refused, naming the build that has them.
    #[cfg(not(feature = "viewer"))]
    pub fn refusal(&self) -> anyhow::Error {
        let flag = if self.view { "--view" } else { "--rrd" };
        anyhow::anyhow!(
            "{flag}: this praxis was built without the viewer; build it with \
             `cargo build --release -p praxis --features viewer` (docs/viewer.md)"
        )
    }
}

impl Viewing {
    /// Write out what the recording holds and say where it went.
    pub fn finish(self, out: &mut impl std::io::Write) -> Result<()> {
        #[cfg(feature = "viewer")]
        praxis_viewer::finish(&self.rec)?;
        writeln!(out, "logged to {}", self.target)?;
        Ok(())
    }
}
