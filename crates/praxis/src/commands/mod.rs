//! The subcommands, one module each.

pub mod bench;
pub mod blackbox;
pub mod dataset;
pub mod env;
pub mod ik;
pub mod overrides;
pub mod pitch;
pub mod rl;
pub mod robot;

/// Exit code of an error: 1 when a solver ran and found no solution, 2 for bad input.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    let not_converged = err
        .downcast_ref::<praxis_robot::IkError>()
        .is_some_and(|e| matches!(e, praxis_robot::IkError::NotConverged { .. }));
    if not_converged || err.downcast_ref::<Negative>().is_some() {
        1
    } else {
        2
    }
}

/// A command that ran correctly but whose answer is "no" (IK found no solution, the pose
/// collides): exit code 1, message on stderr.
#[derive(Debug)]
pub struct Negative(pub String);

impl std::fmt::Display for Negative {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Negative {}

/// Write `{"name": value, …}` (in the given order) to `path` atomically.
pub fn write_json_figures(path: &std::path::Path, figures: &[(&str, f64)]) -> anyhow::Result<()> {
    let map: serde_json::Map<String, serde_json::Value> = figures
        .iter()
        .map(|(k, v)| ((*k).to_owned(), serde_json::json!(v)))
        .collect();
    let mut text = serde_json::to_string_pretty(&map)?;
    text.push('\n');
    praxis_report::write_atomic(path, text.as_bytes())?;
    Ok(())
}

/// A progress bar on stderr that stays hidden when stderr is not a terminal.
pub fn progress_bar(len: u64, unit: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40}} {{pos}}/{{len}} {unit} {{elapsed}} {{msg}}"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

/// A spinner on stderr for work of unknown length; hidden when stderr is not a terminal.
pub fn spinner() -> indicatif::ProgressBar {
    let bar =
        indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr());
    let style = indicatif::ProgressStyle::with_template("{spinner} {elapsed} {msg}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner());
    bar.set_style(style);
    bar
}
