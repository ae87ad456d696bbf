//! Helpers shared by the CLI's test binaries: run the binary, read its output, scratch
//! folders and files, the tiny benchmark grid.
#![allow(dead_code)] // each test binary uses some of the helpers

use std::path::PathBuf;
use std::process::{Command, Output};

pub fn praxis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_praxis"))
        .args(args)
        .output()
        .expect("the praxis binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn temp_file(name: &str, contents: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The number that follows `marker` in `text` (a figure of a command's output).
pub fn number_after(text: &str, marker: &str) -> f64 {
    text.split(marker)
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("no number after {marker:?} in: {text}"))
}

/// The tiny grid of the benchmark tests: one DoF set, every learner, budgets of seconds.
pub const TINY_BENCHMARK: [&str; 31] = [
    "benchmark",
    "--dof-sets",
    "SHOULDER,ELBOW",
    "--eval-targets",
    "40",
    "--target-seed",
    "5",
    "--set",
    "samples=3000",
    "--set",
    "energy_samples=200",
    "--set",
    "epochs=3",
    "--set",
    "es_episodes=30",
    "--set",
    "de_episodes=10",
    "--set",
    "de_population=8",
    "--set",
    "ppo_timesteps=2048",
    "--set",
    "sac_timesteps=1500",
    "--set",
    "cognition_targets=5",
    "--set",
    "cognition_final_epochs=20",
    "--set",
    "cognition_pretrain_epochs=20",
    "--set",
    "energy_targets=3",
];

/// Run the binary on `args` and check that it refuses them: exit 2 (bad input) with
/// `needle` in its error.
pub fn refused(args: &[&str], needle: &str) {
    let o = praxis(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
}
