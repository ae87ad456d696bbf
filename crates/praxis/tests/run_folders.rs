//! Run folders as a user meets them: `--overwrite` removes only what its run wrote, bad
//! arguments write nothing, every long job survives Ctrl-C, SIGTERM and SIGKILL at any
//! point (before its first checkpoint included) and resumes to the uninterrupted result,
//! a resume refuses a changed setting, and Ctrl-C leaves no temporary file behind.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;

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
    let bb = dir.join("bb");
    let o = praxis(&["blackbox", "train", "--robot", "nope", "--out", s(&bb)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("unknown robot 'nope'"),
        "{}",
        stderr(&o)
    );
    assert!(!bb.exists(), "nothing was written");
    // A joint the robot lacks is the only thing said: no progress line before it.
    let o = praxis(&["blackbox", "train", "--dof", "FOO", "--out", s(&bb)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("unknown joint 'FOO'"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("episodes"), "{}", stderr(&o));
    assert!(!bb.exists(), "nothing was written");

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

/// SIGKILL before the first checkpoint (as soon as `config.txt` is written): the
/// `--resume` the run offers starts it again from its beginning and ends with the
/// uninterrupted run's result.
#[test]
fn rl_train_resumes_after_a_kill_before_its_first_checkpoint() {
    resumes_after_signal(
        "-KILL",
        "rl-early",
        &[
            "rl",
            "train",
            "--preset",
            "point",
            "--total-timesteps",
            "12288",
        ],
        "config.txt",
        &["rl", "train", "--resume"],
        &["--seed", "9"],
        &["policy/actor/weights.safetensors"],
    );
}

#[test]
fn ik_train_resumes_after_a_kill_before_its_first_checkpoint() {
    let dir = scratch_dir("ik-early-data");
    let data = dir.join("d.h5");
    dataset(&data);
    resumes_after_signal(
        "-KILL",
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
        "config.txt",
        &["ik", "train", "--resume"],
        &["--seed", "9"],
        &["model/weights.safetensors"],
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

/// a run folder that holds a run is refused (no mixed folders), `--overwrite`
/// replaces the run's files (and refuses a folder holding others), `status.txt` tells a finished run from an interrupted one, and output
/// files are never overwritten unasked or while they are read.
#[test]
fn no_silent_overwrites() {
    let dir = scratch_dir("overwrite");
    let data = dir.join("d.h5");
    let d = data.to_str().unwrap();
    let generate = |extra: &[&str]| {
        let mut args = vec![
            "dataset",
            "generate",
            "--dof",
            "SHOULDER",
            "--samples",
            "300",
            "--out",
            d,
        ];
        args.extend_from_slice(extra);
        praxis(&args)
    };
    assert!(generate(&[]).status.success());
    let before = std::fs::read(&data).unwrap();
    let o = generate(&["--seed", "9"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("exists") && stderr(&o).contains("--overwrite"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(&data).unwrap(),
        before,
        "the file is untouched"
    );
    let o = generate(&["--seed", "9", "--overwrite"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(std::fs::read(&data).unwrap(), before);
    // An output that is its own input is refused even with --overwrite.
    let o = praxis(&["dataset", "efficient", d, "--out", d, "--overwrite"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is the input file"), "{}", stderr(&o));

    let run = dir.join("run");
    let r = run.to_str().unwrap();
    let train = |extra: &[&str]| {
        let mut args = vec![
            "ik", "train", "--data", d, "--out", r, "--epochs", "2", "--hidden", "8",
        ];
        args.extend_from_slice(extra);
        praxis(&args)
    };
    let o = train(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(run.join("status.txt")).unwrap(),
        "complete\n"
    );
    std::fs::write(run.join("stale.txt"), "from the first run").unwrap();
    let config = std::fs::read_to_string(run.join("config.txt")).unwrap();
    let o = train(&["--seed", "5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("already holds a run"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(run.join("config.txt")).unwrap(),
        config
    );
    // A file the run did not write: --overwrite refuses, naming it, and deletes nothing.
    let o = train(&["--seed", "5", "--overwrite"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("stale.txt"), "{}", stderr(&o));
    assert!(run.join("stale.txt").is_file() && run.join("model").is_dir());
    std::fs::remove_file(run.join("stale.txt")).unwrap();
    let o = train(&["--seed", "5", "--overwrite"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(run.join("config.txt"))
            .unwrap()
            .contains("seed = 5")
    );

    // rl train: the same refusal; --resume with --overwrite contradicts itself.
    let ppo = dir.join("ppo");
    let p = ppo.to_str().unwrap();
    let rl = |extra: &[&str]| {
        let mut args = vec![
            "rl",
            "train",
            "--preset",
            "point",
            "--total-timesteps",
            "512",
            "--out",
            p,
        ];
        args.extend_from_slice(extra);
        praxis(&args)
    };
    assert!(rl(&[]).status.success());
    assert_eq!(rl(&[]).status.code(), Some(2));
    let o = rl(&["--resume", "--overwrite"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--overwrite would delete it"),
        "{}",
        stderr(&o)
    );

    // A run that did not finish is not reported as if it had.
    let pitch = dir.join("pitch");
    std::fs::create_dir_all(&pitch).unwrap();
    std::fs::write(pitch.join("summary.md"), "# partial\n").unwrap();
    std::fs::write(pitch.join("status.txt"), "running\n").unwrap();
    let o = praxis(&["pitch", "report", pitch.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stderr(&o).contains("did not finish"), "{}", stderr(&o));
}

/// Ctrl-C (SIGINT) or SIGTERM on `dataset generate` stops it cleanly: exit 130,
/// no `.partial` file and no file under the final name.
#[cfg(unix)]
#[test]
fn interrupted_dataset_generation_leaves_nothing_behind() {
    let dir = scratch_dir("interrupt");
    for signal in ["-INT", "-TERM"] {
        let out = dir.join(format!("big{signal}.h5"));
        let child = Command::new(env!("CARGO_BIN_EXE_praxis"))
            .args([
                "dataset",
                "generate",
                "--dof",
                "SHOULDER,ELBOW",
                "--samples",
                "200000000",
            ])
            .arg("--out")
            .arg(&out)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until it has started writing.
        let partial = dir.join(format!("big{signal}.h5.partial"));
        let started = std::time::Instant::now();
        while !partial.exists() && started.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        assert!(partial.exists(), "the generator started");
        std::thread::sleep(std::time::Duration::from_millis(300));
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
        assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
        assert!(!partial.exists(), "no partial file left");
        assert!(!out.exists(), "no file under the final name");
    }
}

/// Ctrl-C or SIGTERM on a training command that stops at once marks its run
/// folder `interrupted`, says how to resume where it can (`rl train`), exits 130, and the
/// half-done run is not taken for finished.
#[test]
fn an_interrupted_run_is_marked_interrupted() {
    let dir = scratch_dir("interrupted-run");
    let runs: [(&str, Vec<String>, Option<&str>); 2] = [
        ("pitch", ["pitch", "train"].map(String::from).to_vec(), None),
        (
            "rl",
            [
                "rl",
                "train",
                "--preset",
                "point",
                "--total-timesteps",
                "100000000",
            ]
            .map(String::from)
            .to_vec(),
            Some("praxis rl train --resume --out"),
        ),
    ];
    for (signal, (name, args, resume)) in ["-INT", "-TERM"].iter().zip(runs) {
        let out = dir.join(name);
        let child = Command::new(env!("CARGO_BIN_EXE_praxis"))
            .args(&args)
            .arg("--out")
            .arg(&out)
            .stderr(std::process::Stdio::piped())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let status = out.join("status.txt");
        let started = std::time::Instant::now();
        while !status.exists() && started.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        assert!(status.exists(), "{name}: the run started");
        std::thread::sleep(std::time::Duration::from_millis(500));
        let killed = Command::new("kill")
            .args([*signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "{name}: {}", stderr(&o));
        assert_eq!(
            std::fs::read_to_string(&status).unwrap().trim(),
            "interrupted",
            "{name}"
        );
        assert!(stderr(&o).contains("marked interrupted"), "{}", stderr(&o));
        if let Some(r) = resume {
            assert!(stderr(&o).contains(r), "{}", stderr(&o));
        }
    }
    // A half-done pitching run is refused by the report.
    let pitch = dir.join("pitch");
    std::fs::create_dir_all(&pitch).unwrap();
    std::fs::write(pitch.join("config.txt"), "seed = 0\n").unwrap();
    std::fs::write(pitch.join("status.txt"), "interrupted\n").unwrap();
    let o = praxis(&["pitch", "report", pitch.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
}

/// Run `args --out DIR` twice: once whole, once stopped by SIGINT after `wait_for` (a
/// path under the run folder) appears. The stopped run exits 130 naming its resume
/// command and is marked `interrupted`; `resume --out DIR FLAG` is refused naming the
/// flag; `resume --out DIR` completes it, and every file of `same` is byte-equal to the
/// uninterrupted run's.
fn resumes_after_ctrl_c(
    name: &str,
    args: &[&str],
    wait_for: &str,
    resume: &[&str],
    refused_flag: &[&str],
    same: &[&str],
) {
    resumes_after_signal("-INT", name, args, wait_for, resume, refused_flag, same);
}

/// [`resumes_after_ctrl_c`] with another signal: after SIGKILL the folder still says
/// `running` (nothing could mark it) and the resume starts from the last checkpoint.
fn resumes_after_signal(
    signal: &str,
    name: &str,
    args: &[&str],
    wait_for: &str,
    resume: &[&str],
    refused_flag: &[&str],
    same: &[&str],
) {
    let dir = scratch_dir(name);
    let train = |out: &std::path::Path| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_praxis"));
        c.args(args)
            .arg("--out")
            .arg(out)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped());
        c
    };
    let whole = dir.join("whole");
    let o = train(&whole).output().unwrap();
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    let out = dir.join("stopped");
    let child = train(&out).spawn().unwrap();
    let marker = out.join(wait_for);
    let started = std::time::Instant::now();
    while !marker.exists() && started.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(marker.exists(), "{name}: {wait_for} was written");
    Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    let o = child.wait_with_output().unwrap();
    if wait_for == "config.txt" {
        assert!(
            !out.join("checkpoint/manifest.txt").exists(),
            "{name}: stopped before the first checkpoint"
        );
    }
    let status = || std::fs::read_to_string(out.join("status.txt")).unwrap();
    if signal == "-KILL" {
        assert_eq!(o.status.code(), None, "{name}: killed");
        assert_eq!(status().trim(), "running", "{name}");
    } else {
        assert_eq!(o.status.code(), Some(130), "{name}: {}", stderr(&o));
        let command = format!("{} --out", resume.join(" "));
        assert!(
            stderr(&o).contains(&format!("praxis {command}")),
            "{name}: {}",
            stderr(&o)
        );
        assert_eq!(status().trim(), "interrupted", "{name}");
    }
    let out_s = out.to_str().unwrap();
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = resume.to_vec();
        a.extend(["--out", out_s]);
        a.extend(extra);
        praxis(&a)
    };
    let o = with(refused_flag);
    assert_eq!(o.status.code(), Some(2), "{name}");
    assert!(
        stderr(&o).contains(refused_flag[0]),
        "{name}: {}",
        stderr(&o)
    );
    let o = with(&[]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    assert_eq!(status().trim(), "complete", "{name}");
    for f in same {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(out.join(f)).unwrap(),
            "{name}: the resumed run's {f} differs from the uninterrupted one"
        );
    }
}

/// Ctrl-C on `ik train` stops at the end of the epoch with a checkpoint (exit
/// 130, status `interrupted`, the resume command printed); `--resume` refuses new
/// hyperparameters and ends with exactly the uninterrupted run's network.
#[test]
fn ik_train_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    ik_train_resumes_after("-INT");
}

/// after SIGKILL, `ik train --resume` continues from the last periodic
/// checkpoint to the same network.
#[test]
fn ik_train_resumes_after_sigkill_to_the_uninterrupted_result() {
    ik_train_resumes_after("-KILL");
}

fn ik_train_resumes_after(signal: &str) {
    let dir = scratch_dir(&format!("ik-resume-data{signal}"));
    let data = dir.join("d.h5");
    let o = praxis(&[
        "dataset",
        "generate",
        "--samples",
        "3000",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let data = data.to_str().unwrap();
    resumes_after_signal(
        signal,
        &format!("ik-resume{signal}"),
        &[
            "ik", "train", "--epochs", "150", "--hidden", "32", "32", "--data", data,
        ],
        "checkpoint/manifest.txt",
        &["ik", "train", "--resume"],
        &["--epochs", "10"],
        &["model/weights.safetensors"],
    );
}

/// `pitch train` checkpoints after every stage; Ctrl-C ends it at once (exit
/// 130, the resume command printed) and `--resume` runs the remaining stages to the
/// uninterrupted run's results.
#[test]
fn pitch_train_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    pitch_resumes_after("-INT");
}

/// after SIGKILL, `pitch train --resume` keeps the finished stages and ends with
/// the same results.
#[test]
fn pitch_train_resumes_after_sigkill_to_the_uninterrupted_result() {
    pitch_resumes_after("-KILL");
}

fn pitch_resumes_after(signal: &str) {
    resumes_after_signal(
        signal,
        &format!("pitch-resume{signal}"),
        &[
            "pitch",
            "train",
            "--seed",
            "2",
            "--noise-angle-deg",
            "0.02",
            "--noise-velocity",
            "0.0005",
            "--finetune-epochs",
            "20000",
            "--accept-distance",
            "0.05",
            "--pso-iterations",
            "10",
            "--random-points",
            "10",
            "--curve-runs",
            "1",
            "--curve-epochs",
            "30",
            "--baselines",
            "false",
        ],
        "checkpoint/manifest.txt",
        &["pitch", "train", "--resume"],
        &["--seed", "3"],
        &[
            "final_test.csv",
            "random_test.csv",
            "learning_curves.csv",
            "metrics.csv",
        ],
    );
}

/// `ik morphology` is the benchmark on DoF sets growing one joint at a time, with the
/// supervised learners and numeric IK: after SIGKILL, `ik morphology --resume` runs the
/// missing cells only and ends with the uninterrupted run's networks; the loss figures of
/// Fig 3.9/3.10 are drawn.
#[test]
fn ik_morphology_is_the_benchmark_grid_and_resumes_after_sigkill() {
    resumes_after_signal(
        "-KILL",
        "morphology-resume",
        &[
            "ik",
            "morphology",
            "--max-dof",
            "2",
            "--set",
            "samples=3000",
            "--set",
            "energy_samples=200",
            "--set",
            "epochs=3",
            "--set",
            "energy_targets=2",
            "--eval-targets",
            "40",
        ],
        "results.csv",
        &["ik", "morphology", "--resume"],
        &["--seed", "3"],
        &[
            "cells/dof2-supervised-joint/run/model/weights.safetensors",
            "cells/dof2-supervised-efficient/run/model/weights.safetensors",
            "cells/dof2-supervised-task/run/model/weights.safetensors",
        ],
    );
    let whole = std::env::temp_dir()
        .join(format!(
            "praxis-cli-morphology-resume-{}",
            std::process::id()
        ))
        .join("whole");
    let rows: Vec<praxis_learn::benchmark::CellRow> =
        praxis_report::read_records(&whole.join("results.csv")).unwrap();
    let cells: Vec<String> = rows
        .iter()
        .map(|r| format!("{} {}", r.dof_count, r.learner))
        .collect();
    assert_eq!(
        cells,
        [
            "1 supervised-joint",
            "1 supervised-efficient",
            "1 supervised-task",
            "1 numeric",
            "2 supervised-joint",
            "2 supervised-efficient",
            "2 supervised-task",
            "2 numeric"
        ]
    );
    for f in [
        "fig3_9_joint_losses.svg",
        "fig3_10_efficient_losses.svg",
        "report.md",
    ] {
        assert!(whole.join(f).is_file(), "missing {f}");
    }
    // `--max-dof` stands for the DoF sets: with `--dof-sets` it is refused.
    let o = praxis(&[
        "ik",
        "morphology",
        "--max-dof",
        "2",
        "--dof-sets",
        "SHOULDER",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--max-dof"), "{}", stderr(&o));
    let o = praxis(&[
        "ik",
        "morphology",
        "--max-dof",
        "9",
        "--out",
        "/nonexistent/x",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("max-dof"), "{}", stderr(&o));
}

/// the same for `blackbox train`: a checkpoint every 200 episodes and on Ctrl-C;
/// `--resume` ends with the uninterrupted run's network and learning curve.
#[test]
fn blackbox_train_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    blackbox_resumes_after("-INT");
}

/// after SIGKILL `blackbox train --resume` continues from the last periodic
/// checkpoint to the same result.
#[test]
fn blackbox_train_resumes_after_sigkill_to_the_uninterrupted_result() {
    blackbox_resumes_after("-KILL");
}

fn blackbox_resumes_after(signal: &str) {
    resumes_after_signal(
        signal,
        &format!("blackbox-resume{signal}"),
        &[
            "blackbox",
            "train",
            "--dof",
            "SHOULDER",
            "--hidden",
            "16",
            "--episodes",
            "600",
            "--es-pairs",
            "8",
            "--targets-per-episode",
            "10",
            "--eval-targets",
            "50",
        ],
        "checkpoint/manifest.txt",
        &["blackbox", "train", "--resume"],
        &["--seed", "3"],
        &["model/weights.safetensors"],
    );
}

/// Issues 16 and 17: Ctrl-C on `praxis benchmark` ends it at once with the finished cells
/// kept (exit 130, the resume command printed); `--resume` runs the missing cells to the
/// uninterrupted run's models.
#[test]
fn benchmark_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    resumes_after_ctrl_c(
        "benchmark-resume",
        &TINY_BENCHMARK,
        "results.csv",
        &["benchmark", "--resume"],
        &["--seed", "2"],
        &[
            "cells/dof1-supervised-task/run/model/weights.safetensors",
            "cells/dof1-cognition/run/model/weights.safetensors",
            "cells/dof1-ppo/run/policy/actor/weights.safetensors",
        ],
    );
}

/// The off-policy learners checkpoint every `--checkpoint-freq` steps with the replay
/// buffer; Ctrl-C ends the run at its next round (exit 130, the resume command printed)
/// and `--resume` continues from the last checkpoint to the uninterrupted run's policy.
#[test]
fn sac_train_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    offpolicy_resumes_after("-INT");
}

/// after SIGKILL, `rl train --algo tqc --resume` continues from the last checkpoint
/// (replay buffer included) to the same policy.
#[test]
fn tqc_train_resumes_after_sigkill_to_the_uninterrupted_result() {
    offpolicy_resumes_after("-KILL");
}

fn offpolicy_resumes_after(signal: &str) {
    let algo = if signal == "-INT" { "sac" } else { "tqc" };
    resumes_after_signal(
        signal,
        &format!("offpolicy-resume{signal}"),
        &[
            "rl",
            "train",
            "--algo",
            algo,
            "--preset",
            "point-goal",
            "--total-timesteps",
            "8000",
            "--eval-freq",
            "500",
            "--checkpoint-freq",
            "1000",
            "--eval-episodes",
            "2",
            "--hidden",
            "32,32",
            "--batch-size",
            "64",
        ],
        "checkpoint/manifest.txt",
        &["rl", "train", "--algo", algo, "--resume"],
        &["--tau", "0.01"],
        &["policy/weights.safetensors", "policy/offpolicy.toml"],
    );
}
