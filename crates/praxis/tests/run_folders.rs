//! Run folders as a user meets them: `--overwrite` removes only what its run wrote, bad
//! arguments write nothing, `--resume` works whenever it is offered (a kill before the
//! first checkpoint included) and refuses a changed setting, and Ctrl-C leaves no
//! temporary file behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn praxis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_praxis"))
        .args(args)
        .output()
        .expect("the praxis binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-runs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Wait (at most a minute) for `path` to exist.
fn wait_for(path: &Path) -> bool {
    let started = Instant::now();
    while !path.exists() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(Duration::from_millis(5));
    }
    path.exists()
}

/// A small dataset for `ik train`.
fn dataset(path: &Path) {
    let o = praxis(&[
        "dataset",
        "generate",
        "--dof",
        "SHOULDER",
        "--samples",
        "2000",
        "--out",
        s(path),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `--overwrite` on a folder that holds the run's input dataset, or the user's own files and
/// folders (the working directory), is refused naming them, and nothing is deleted; once
/// they are gone it replaces exactly the run's files.
#[test]
fn overwrite_removes_only_the_files_its_run_wrote() {
    let dir = scratch_dir("overwrite");
    let d = dir.join("d");
    std::fs::create_dir_all(d.join("notes")).unwrap();
    std::fs::write(d.join("notes/todo.txt"), "mine").unwrap();
    let data = d.join("ik.h5");
    dataset(&data);
    let before = std::fs::read(&data).unwrap();
    let train = |extra: &[&str]| {
        let mut args = vec![
            "ik",
            "train",
            "--data",
            s(&data),
            "--out",
            s(&d),
            "--epochs",
            "2",
            "--hidden",
            "8",
        ];
        args.extend_from_slice(extra);
        praxis(&args)
    };
    let o = train(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest = std::fs::read_to_string(d.join("files.txt")).unwrap();
    assert!(manifest.lines().any(|l| l == "model"), "{manifest}");
    assert!(!manifest.contains("ik.h5") && !manifest.contains("notes"));
    let o = train(&["--seed", "5", "--overwrite"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("ik.h5") && e.contains("notes"), "{e}");
    assert_eq!(
        std::fs::read(&data).unwrap(),
        before,
        "the dataset is untouched"
    );
    assert!(d.join("notes/todo.txt").is_file() && d.join("model").is_dir());

    // Moved away, the old run is replaced: its files go, the new run's come.
    let run = dir.join("run");
    std::fs::rename(&d, &run).unwrap();
    let moved = dir.join("ik.h5");
    std::fs::rename(run.join("ik.h5"), &moved).unwrap();
    std::fs::remove_dir_all(run.join("notes")).unwrap();
    std::fs::write(run.join("metrics.csv.tmp"), "a torn write of the run's").unwrap();
    let o = praxis(&[
        "ik",
        "train",
        "--data",
        s(&moved),
        "--out",
        s(&run),
        "--epochs",
        "2",
        "--hidden",
        "8",
        "--seed",
        "5",
        "--overwrite",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!run.join("metrics.csv.tmp").exists());
    let config = std::fs::read_to_string(run.join("config.txt")).unwrap();
    assert!(config.contains("seed = 5"), "{config}");
}

/// Bad arguments are refused before the run folder is made: nothing is written, so the
/// corrected command needs neither `--overwrite` nor `--resume`; and a bad `--overwrite`
/// leaves the run it would replace whole.
#[test]
fn bad_arguments_write_nothing() {
    let dir = scratch_dir("bad-args");
    let out = dir.join("bench");
    let o = praxis(&["benchmark", "--dof-sets", "FOO", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("FOO"), "{}", stderr(&o));
    assert!(!out.exists(), "nothing was written");

    let ppo = dir.join("ppo");
    let rl = |extra: &[&str]| {
        let mut args = vec!["rl", "train", "--total-timesteps", "1024", "--out", s(&ppo)];
        args.extend_from_slice(extra);
        praxis(&args)
    };
    let o = rl(&["--preset", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--preset"), "{}", stderr(&o));
    assert!(!ppo.exists());
    let o = rl(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let config = std::fs::read(ppo.join("config.txt")).unwrap();
    let policy = std::fs::read(ppo.join("policy/actor/weights.safetensors")).unwrap();
    let o = rl(&["--overwrite", "--env-config", "nonsense=1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("nonsense"), "{}", stderr(&o));
    assert_eq!(std::fs::read(ppo.join("config.txt")).unwrap(), config);
    assert_eq!(
        std::fs::read(ppo.join("policy/actor/weights.safetensors")).unwrap(),
        policy
    );
    assert_eq!(
        std::fs::read_to_string(ppo.join("status.txt")).unwrap(),
        "complete\n"
    );
}

/// SIGKILL before the first checkpoint: the `--resume` the run offers starts it again from
/// its beginning and ends with the uninterrupted run's result.
fn resumes_after_an_early_kill(name: &str, args: &[&str], resume: &[&str], same: &str) {
    let dir = scratch_dir(name);
    let whole = dir.join("whole");
    let mut a = args.to_vec();
    a.extend(["--out", s(&whole)]);
    let o = praxis(&a);
    assert!(o.status.success(), "{name}: {}", stderr(&o));

    let out = dir.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_praxis"))
        .args(args)
        .arg("--out")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    assert!(wait_for(&out.join("config.txt")), "{name}: the run started");
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !out.join("checkpoint/manifest.txt").exists(),
        "{name}: killed before the first checkpoint"
    );
    let mut r = resume.to_vec();
    r.extend(["--out", s(&out)]);
    let o = praxis(&r);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    assert_eq!(
        std::fs::read(whole.join(same)).unwrap(),
        std::fs::read(out.join(same)).unwrap(),
        "{name}: the resumed run's {same} differs from the uninterrupted one"
    );
}

#[test]
fn rl_train_resumes_after_a_kill_before_its_first_checkpoint() {
    resumes_after_an_early_kill(
        "rl-early",
        &[
            "rl",
            "train",
            "--preset",
            "point",
            "--total-timesteps",
            "12288",
        ],
        &["rl", "train", "--resume"],
        "policy/actor/weights.safetensors",
    );
}

#[test]
fn ik_train_resumes_after_a_kill_before_its_first_checkpoint() {
    let dir = scratch_dir("ik-early-data");
    let data = dir.join("d.h5");
    dataset(&data);
    resumes_after_an_early_kill(
        "ik-early",
        &[
            "ik",
            "train",
            "--data",
            s(&data),
            "--epochs",
            "15",
            "--hidden",
            "16",
        ],
        &["ik", "train", "--resume"],
        "model/weights.safetensors",
    );
}

/// `--resume` keeps the run's own config and label: `--preset` is refused, a flag that
/// changes a setting is refused naming it and both values, the same value is accepted,
/// and `--total-timesteps` lengthens the run.
#[test]
fn a_resume_refuses_changed_settings_and_keeps_the_label() {
    let dir = scratch_dir("resume-guard");
    let ppo = dir.join("ppo");
    let rl = |extra: &[&str]| {
        let mut args = vec!["rl", "train", "--out", s(&ppo)];
        args.extend_from_slice(extra);
        praxis(&args)
    };
    let o = rl(&[
        "--preset",
        "point",
        "--total-timesteps",
        "1024",
        "--seed",
        "4",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let config = std::fs::read_to_string(ppo.join("config.txt")).unwrap();
    let o = rl(&["--resume", "--preset", "73"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--preset"), "{}", stderr(&o));
    let o = rl(&["--resume", "--seed", "5"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("--seed (4 in config.txt, 5 given)"), "{e}");
    assert_eq!(
        std::fs::read_to_string(ppo.join("config.txt")).unwrap(),
        config
    );
    let o = rl(&["--resume", "--seed", "4", "--total-timesteps", "2048"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("(point)"), "{}", stdout(&o));
    assert!(stdout(&o).contains("2048 timesteps"), "{}", stdout(&o));
}

/// Ctrl-C on `dataset generate`, with and without the energy moves, at several moments:
/// exit 130 within seconds, and neither `NAME.h5.partial` nor `NAME.h5` left.
#[cfg(unix)]
#[test]
fn ctrl_c_on_dataset_generate_never_leaves_a_partial_file() {
    let dir = scratch_dir("sigint-partial");
    for (k, (energy, wait_ms)) in [
        (true, 0),
        (true, 300),
        (true, 1000),
        (false, 0),
        (false, 50),
    ]
    .into_iter()
    .enumerate()
    {
        let out = dir.join(format!("d{k}.h5"));
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_praxis"));
        cmd.args([
            "dataset",
            "generate",
            "--samples",
            "100000000",
            "--out",
            s(&out),
        ]);
        if energy {
            cmd.arg("--energy");
        }
        let child = cmd
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let partial = dir.join(format!("d{k}.h5.partial"));
        assert!(wait_for(&partial), "run {k} started");
        std::thread::sleep(Duration::from_millis(wait_ms));
        let sent = Instant::now();
        let killed = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        assert!(
            sent.elapsed().as_secs() < 20,
            "run {k}: stopped in {:?}",
            sent.elapsed()
        );
        assert_eq!(o.status.code(), Some(130), "run {k}: {}", stderr(&o));
        assert!(
            !partial.exists(),
            "run {k} (energy {energy}): a partial file is left"
        );
        assert!(!out.exists(), "run {k}: no file under the final name");
    }
}
