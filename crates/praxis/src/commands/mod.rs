//! The subcommands, one module each.

pub mod bench;
pub mod benchmark;
pub mod blackbox;
pub mod dataset;
pub mod env;
pub mod ik;
pub mod overrides;
pub mod pitch;
pub mod rl;
pub mod robot;
pub mod view;

/// The robot loader of this process: `--package-path` and `PRAXIS_PACKAGE_PATH`, set once
/// by `main` before a command runs.
static ROBOT_LOADER: std::sync::OnceLock<praxis_robot::RobotLoader> = std::sync::OnceLock::new();

/// Set the loader every command loads robots with (`main`, once).
pub fn set_robot_loader(loader: praxis_robot::RobotLoader) {
    let _ = ROBOT_LOADER.set(loader);
}

/// The loader of [`set_robot_loader`] (one without package folders before it is set).
pub fn robot_loader() -> &'static praxis_robot::RobotLoader {
    ROBOT_LOADER.get_or_init(praxis_robot::RobotLoader::new)
}

/// Exit code of an error: 1 when a solver ran and found no solution, 2 for bad input.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    if err
        .downcast_ref::<praxis_data::DataError>()
        .is_some_and(|e| matches!(e, praxis_data::DataError::Interrupted { .. }))
        || err
            .downcast_ref::<praxis_learn::ik::IkLearnError>()
            .is_some_and(|e| matches!(e, praxis_learn::ik::IkLearnError::Interrupted { .. }))
        || err
            .downcast_ref::<praxis_learn::ppo::PpoError>()
            .is_some_and(|e| matches!(e, praxis_learn::ppo::PpoError::Interrupted { .. }))
        || err
            .downcast_ref::<praxis_learn::offpolicy::OffPolicyError>()
            .is_some_and(|e| {
                matches!(
                    e,
                    praxis_learn::offpolicy::OffPolicyError::Interrupted { .. }
                )
            })
    {
        return 130;
    }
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

/// Set by the Ctrl-C / SIGTERM handler for a command that stops cleanly on it.
pub static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
/// Whether the running command watches [`STOP`]; otherwise a signal ends the process at
/// once (exit 130), as without a handler.
pub static INTERRUPTIBLE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// The run folder the running command writes, and how to continue it: what the interrupt
/// handler marks `interrupted` and names.
static RUN_FOLDER: std::sync::Mutex<Option<(std::path::PathBuf, Option<String>)>> =
    std::sync::Mutex::new(None);

/// The file being written under a temporary name (`NAME.h5.partial`): removed when a
/// signal ends the process at once.
static PARTIAL_FILE: std::sync::Mutex<Option<std::path::PathBuf>> = std::sync::Mutex::new(None);

/// Tell the interrupt handler that this command writes `out` under its temporary name
/// ([`praxis_data::partial_path`]), which a second Ctrl-C (an exit at once) must not leave
/// behind.
pub fn watch_partial(out: &std::path::Path) {
    if let Ok(mut slot) = PARTIAL_FILE.lock() {
        *slot = Some(praxis_data::partial_path(out));
    }
}

/// Tell the interrupt handler which run folder this command writes and, where it can be
/// resumed, the command that resumes it.
pub fn watch_run(out: &std::path::Path, resume: Option<String>) {
    if let Ok(mut slot) = RUN_FOLDER.lock() {
        *slot = Some((out.to_owned(), resume));
    }
}

/// Install the Ctrl-C / SIGTERM handler: a command that watches [`STOP`] is asked to stop
/// (a second signal ends the process); any other command ends at once with exit code 130,
/// after marking its run folder `interrupted` (so no eval or report takes it for finished)
/// and saying how to resume it where it can be.
pub fn install_interrupt_handler() {
    use std::sync::atomic::Ordering;
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTIBLE.load(Ordering::SeqCst) && !STOP.swap(true, Ordering::SeqCst) {
            eprintln!("\ninterrupted: stopping cleanly (again to quit at once)");
            return;
        }
        if let Some(partial) = PARTIAL_FILE.try_lock().ok().and_then(|slot| slot.clone()) {
            let _ = std::fs::remove_file(partial);
        }
        let run = RUN_FOLDER.try_lock().ok().and_then(|slot| slot.clone());
        if let Some((dir, resume)) = run
            && praxis_report::RunDir::mark_interrupted(&dir).unwrap_or(false)
        {
            eprintln!(
                "\ninterrupted: {} is marked interrupted (status.txt){}",
                dir.display(),
                resume.map_or(String::new(), |r| format!("; continue it with `{r}`"))
            );
        }
        std::process::exit(130);
    });
}

/// How a run command takes its folder `out`, from its `--resume` and `--overwrite` flags,
/// checked before any work and writing nothing: a new run refuses a folder that holds one,
/// `--overwrite` one that holds files its run did not write (naming them), `--resume` one
/// without a run. The library removes the old run's files only once the new run's
/// arguments are all checked ([`praxis_report::RunDir::open`]).
pub fn run_mode(
    out: &std::path::Path,
    resume: bool,
    overwrite: bool,
) -> anyhow::Result<praxis_report::RunMode> {
    use praxis_report::RunMode;
    if resume && overwrite {
        anyhow::bail!(
            "--resume continues the run in {}; --overwrite would delete it",
            out.display()
        );
    }
    let mode = match (resume, overwrite) {
        (true, _) => RunMode::Resume,
        (false, true) => RunMode::Overwrite,
        (false, false) => RunMode::New,
    };
    praxis_report::check_start(out, mode)?;
    Ok(mode)
}

/// The config a `--resume` of the run in `out` continues with: its `config.txt`, with
/// `apply` laying the flags given over it; a flag that would change it (but for the keys
/// of `may_change`) is refused, naming the flag and both values. A key `a_b` is given as
/// `--a-b`; a key of a nested table is given as `tables` says (`("training.", "--")`: the
/// table's keys are flags; `("budgets.", "--set ")`: they are `--set` keys).
pub fn resume_config<T>(
    out: &std::path::Path,
    may_change: &[&str],
    tables: &[(&str, &str)],
    apply: impl FnOnce(T) -> anyhow::Result<T>,
) -> anyhow::Result<T>
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + Clone,
{
    let flag = |key: &str| {
        let (form, rest) = tables
            .iter()
            .find_map(|(prefix, form)| key.strip_prefix(prefix).map(|rest| (*form, rest)))
            .unwrap_or(("--", key));
        if form == "--" {
            format!("--{}", rest.replace('_', "-"))
        } else {
            format!("{form}{rest}")
        }
    };
    praxis_report::resume_config::<T, anyhow::Error>(out, may_change, apply).map_err(|e| {
        match e.downcast_ref::<praxis_report::ReportError>() {
            Some(praxis_report::ReportError::ChangedOnResume { changed, .. }) => {
                let named: Vec<String> = changed
                    .iter()
                    .map(|c| {
                        format!(
                            "{} ({} in config.txt, {} given)",
                            flag(&c.key),
                            c.stored,
                            c.given
                        )
                    })
                    .collect();
                let also = if may_change.is_empty() {
                    String::new()
                } else {
                    let flags: Vec<String> = may_change.iter().map(|k| flag(k)).collect();
                    format!(" (only {} can)", flags.join(", "))
                };
                anyhow::anyhow!(
                    "--resume continues the run in {} with its own config.txt; {} cannot change on resume{also}",
                    out.display(),
                    named.join(", ")
                )
            }
            _ => e,
        }
    })
}

/// Before writing the output file `out`: refuse one that exists unless `overwrite`, and
/// always refuse one that is also an input (it would be destroyed while read).
pub fn check_new_file(
    out: &std::path::Path,
    overwrite: bool,
    inputs: &[&std::path::Path],
) -> anyhow::Result<()> {
    if let Ok(o) = out.canonicalize() {
        for input in inputs {
            if input.canonicalize().is_ok_and(|i| i == o) {
                anyhow::bail!(
                    "--out {}: is the input file too; write to another file",
                    out.display()
                );
            }
        }
        if !overwrite {
            anyhow::bail!(
                "--out {}: exists; choose another file or pass --overwrite to replace it",
                out.display()
            );
        }
    }
    Ok(())
}

/// Check before a long measurement that its `--out` file can be written (its folder is
/// made), so a bad path fails at once instead of after the work.
pub fn check_writable(path: &std::path::Path) -> anyhow::Result<()> {
    use anyhow::Context;
    if path.is_dir() {
        anyhow::bail!("--out {}: is a folder; give a file name", path.display());
    }
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--out {}: cannot create {}", path.display(), dir.display()))?;
    let probe = dir.join(format!(".praxis-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").with_context(|| {
        format!(
            "--out {}: cannot write into {}",
            path.display(),
            dir.display()
        )
    })?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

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

/// Seconds between the plain progress lines printed when stderr is not a terminal.
const PLAIN_EVERY_SECONDS: u64 = 10;

/// Progress on stderr: a bar (or spinner) on a terminal; elsewhere (nohup, CI, a
/// notebook) a plain line every ten seconds, as SB3's logger prints, and one at the end.
pub struct Progress {
    bar: indicatif::ProgressBar,
    plain: Option<std::sync::Arc<std::sync::Mutex<Plain>>>,
}

/// The state of the plain lines.
struct Plain {
    len: Option<u64>,
    unit: String,
    position: u64,
    message: String,
    started: std::time::Instant,
    printed: std::time::Instant,
}

impl Plain {
    /// Print the line if the last one is ten seconds old.
    fn print_if_due(&mut self) {
        if self.printed.elapsed().as_secs() >= PLAIN_EVERY_SECONDS {
            self.printed = std::time::Instant::now();
            eprintln!("{}", self.line());
        }
    }

    fn line(&self) -> String {
        let secs = self.started.elapsed().as_secs();
        let done = match self.len {
            Some(len) => format!("{}/{len} {}", self.position, self.unit),
            None => String::new(),
        };
        format!(
            "[{:02}:{:02}] {done} {}",
            secs / 60,
            secs % 60,
            self.message
        )
        .trim()
        .to_owned()
    }
}

impl Progress {
    fn new(bar: indicatif::ProgressBar, len: Option<u64>, unit: &str) -> Progress {
        use std::io::IsTerminal;
        let plain = (!std::io::stderr().is_terminal()).then(|| {
            let now = std::time::Instant::now();
            std::sync::Arc::new(std::sync::Mutex::new(Plain {
                len,
                unit: unit.to_owned(),
                position: 0,
                message: String::new(),
                started: now,
                printed: now,
            }))
        });
        Progress { bar, plain }
    }

    fn update(&self, f: impl FnOnce(&mut Plain)) {
        if let Some(p) = &self.plain
            && let Ok(mut p) = p.lock()
        {
            f(&mut p);
            p.print_if_due();
        }
    }

    /// Keep the elapsed time moving through long steps that report nothing (a benchmark
    /// cell): the bar redraws every second, and off a terminal the plain line still comes
    /// every ten seconds. The ticking ends with the progress.
    pub fn with_heartbeat(self) -> Progress {
        self.bar
            .enable_steady_tick(std::time::Duration::from_secs(1));
        if let Some(p) = &self.plain {
            let weak = std::sync::Arc::downgrade(p);
            std::thread::spawn(move || {
                while let Some(p) = weak.upgrade() {
                    if let Ok(mut p) = p.lock() {
                        p.print_if_due();
                    }
                    drop(p);
                    std::thread::sleep(std::time::Duration::from_secs(1));
                }
            });
        }
        self
    }

    /// Set the position (of the bar's length).
    pub fn set_position(&self, pos: u64) {
        self.bar.set_position(pos);
        self.update(|p| p.position = pos);
    }

    /// Advance by `n`.
    pub fn inc(&self, n: u64) {
        self.bar.inc(n);
        self.update(|p| p.position += n);
    }

    /// Set the message after the bar.
    pub fn set_message(&self, msg: impl Into<String>) {
        let msg = msg.into();
        self.update(|p| p.message = msg.clone());
        self.bar.set_message(msg);
    }

    /// Off a terminal, print the plain line now (a step long enough to deserve its own
    /// line, as a benchmark cell starting); on a terminal the bar already shows it.
    pub fn print_now(&self) {
        if let Some(p) = &self.plain
            && let Ok(mut p) = p.lock()
        {
            p.printed = std::time::Instant::now();
            eprintln!("{}", p.line());
        }
    }

    /// Redraw a spinner.
    pub fn tick(&self) {
        self.bar.tick();
        self.update(|_| {});
    }

    /// Remove the bar; off a terminal, print the last state once: `(done)` where the
    /// count reached its length (or has none), `(stopped)` where it ended short of it (an
    /// error, an interruption, an early stop the command reports itself).
    pub fn finish_and_clear(&self) {
        self.bar.finish_and_clear();
        if let Some(p) = &self.plain
            && let Ok(p) = p.lock()
        {
            let end = match p.len {
                Some(len) if p.position < len => "stopped",
                _ => "done",
            };
            eprintln!("{} ({end})", p.line());
        }
    }
}

/// A progress bar of `len` `unit`s on stderr (plain lines off a terminal).
pub fn progress_bar(len: u64, unit: &str) -> Progress {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40}} {{pos}}/{{len}} {unit} {{elapsed}} {{msg}}"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    Progress::new(bar, Some(len), unit)
}

/// A spinner on stderr for work of unknown length (plain lines off a terminal).
pub fn spinner() -> Progress {
    let bar =
        indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr());
    let style = indicatif::ProgressStyle::with_template("{spinner} {elapsed} {msg}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner());
    bar.set_style(style);
    Progress::new(bar, None, "")
}
