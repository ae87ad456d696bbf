//! The `env` commands: list, run (random policy, GIF, traces, actions), bad configs.

mod common;

use common::*;

#[test]
fn env_list() {
    let o = praxis(&["env", "list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
}

#[test]
fn env_run_random_policy_and_record_a_gif() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-env-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gif = dir.join("episode.gif");
    let o = praxis(&[
        "env",
        "run",
        "PandaTargetEnv-v0",
        "--policy",
        "random",
        "--episodes",
        "2",
        "--seed",
        "4",
        "--config",
        "dof=SHOULDER,ELBOW",
        "--config",
        "max_episode_steps=6",
        "--config",
        "width=64",
        "--config",
        "height=48",
        "--record",
        gif.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("episode 0: return") && out.contains("episode 1: return"),
        "{out}"
    );
    // Two episodes of six steps, each with its start frame.
    assert!(out.contains("recorded 14 frames"), "{out}");
    assert_eq!(&std::fs::read(&gif).unwrap()[..6], b"GIF89a");
    // Same seed, same returns.
    let again = praxis(&[
        "env",
        "run",
        "PandaTargetEnv-v0",
        "--episodes",
        "2",
        "--seed",
        "4",
        "--config",
        "dof=SHOULDER,ELBOW",
        "--config",
        "max_episode_steps=6",
    ]);
    let first: Vec<&str> = out.lines().filter(|l| l.starts_with("episode")).collect();
    let second = stdout(&again);
    let second: Vec<&str> = second
        .lines()
        .filter(|l| l.starts_with("episode"))
        .collect();
    assert_eq!(first, second);
}

#[test]
fn env_run_rejects_bad_config() {
    let o = praxis(&[
        "env",
        "run",
        "PandaTargetEnv-v0",
        "--config",
        "control=sideways",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("control = 'sideways'"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&["env", "run", "Nope-v0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("unknown environment 'Nope-v0'"),
        "{}",
        stderr(&o)
    );
    // A key given twice is an error naming both values, the time limit's too.
    for (key, a, b) in [
        ("dof", "SHOULDER", "ELBOW"),
        ("max_episode_steps", "3", "4"),
    ] {
        let (first, second) = (format!("{key}={a}"), format!("{key}={b}"));
        let o = praxis(&[
            "env",
            "run",
            "PandaEnv-v0",
            "--config",
            &first,
            "--config",
            &second,
        ]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains(&format!("{key} = ")) && stderr(&o).contains("more than once"),
            "{}",
            stderr(&o)
        );
    }
    let o = praxis(&["env", "bench", "--steps", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("at least 10"), "{}", stderr(&o));
}

/// `env run --trace` writes every reset and step; its actions fed back with `--actions`
/// give the same trace, row for row.
#[test]
fn env_run_trace_and_actions_round_trip() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-trace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (first, second) = (dir.join("first.csv"), dir.join("second.csv"));
    let o = praxis(&[
        "env",
        "run",
        "PointReach-v0",
        "--episodes",
        "2",
        "--seed",
        "5",
        "--trace",
        first.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&first).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for col in [
        "kind",
        "act_0",
        "act_1",
        "reward",
        "terminated",
        "truncated",
        "obs_0",
        "info.distance",
    ] {
        assert!(header.contains(&col), "{header:?}");
    }
    let actions: String = std::iter::once("a0,a1\n".to_owned())
        .chain(
            text.lines()
                .skip(1)
                .filter(|l| l.starts_with("step,"))
                .map(|l| {
                    let c: Vec<&str> = l.split(',').collect();
                    format!("{},{}\n", c[2], c[3])
                }),
        )
        .collect();
    let actions_file = dir.join("actions.csv");
    std::fs::write(&actions_file, actions).unwrap();
    let o = praxis(&[
        "env",
        "run",
        "PointReach-v0",
        "--seed",
        "5",
        "--actions",
        actions_file.to_str().unwrap(),
        "--trace",
        second.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("episode 1:"), "{}", stdout(&o));
    assert_eq!(std::fs::read_to_string(&second).unwrap(), text);
}

/// panda-gym's tasks from the CLI: an episode recorded as a GIF, and actions replayed into
/// a trace that holds the goal-conditioned observation and the task's info.
#[test]
fn the_panda_gym_tasks_run_record_and_replay() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-tasks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gif = dir.join("push.gif");
    let o = praxis(&[
        "env",
        "run",
        "PandaPush-v3",
        "--episodes",
        "1",
        "--seed",
        "2",
        "--config",
        "width=64",
        "--config",
        "height=48",
        "--record",
        gif.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("recorded 51 frames"), "{}", stdout(&o));
    // The pitching humanoid records like the Panda: each pitch's start and its throw.
    let pitch_gif = dir.join("pitch.gif");
    let o = praxis(&[
        "env",
        "run",
        "Pitch-v0",
        "--episodes",
        "2",
        "--record",
        pitch_gif.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("recorded 4 frames"), "{}", stdout(&o));
    assert_eq!(&std::fs::read(&pitch_gif).unwrap()[..6], b"GIF89a");
    assert_eq!(&std::fs::read(&gif).unwrap()[..6], b"GIF89a");
    let actions = dir.join("actions.csv");
    std::fs::write(&actions, "a0,a1,a2\n1,0,-1\n0,0.5,0\n").unwrap();
    let trace = dir.join("trace.csv");
    let o = praxis(&[
        "env",
        "replay",
        "PandaSlideDense-v3",
        "--actions",
        actions.to_str().unwrap(),
        "--seed",
        "3",
        "--out",
        trace.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&trace).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    // 18 observation entries, the achieved and the desired goal: obs_0 … obs_23.
    assert!(
        header.contains(&"obs_23") && !header.contains(&"obs_24"),
        "{header:?}"
    );
    assert!(header.contains(&"info.is_success") && header.contains(&"info.distance"));
    assert_eq!(text.lines().count(), 4, "a reset and two steps");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--rrd` and `--view`: a recording where praxis has the viewer feature, else a refusal
/// naming the build that has it (exit 2); never a hang.
#[test]
fn env_run_rrd_records_or_names_the_viewer_build() {
    let dir = scratch_dir("env-rrd");
    let rrd = dir.join("run.rrd");
    let o = praxis(&[
        "env",
        "run",
        "PointReach-v0",
        "--episodes",
        "1",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    if cfg!(feature = "viewer") {
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains("logged to"), "{}", stdout(&o));
        assert!(std::fs::metadata(&rrd).unwrap().len() > 100);
    } else {
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("--features viewer"), "{}", stderr(&o));
        assert!(!rrd.exists());
    }
    for args in [
        &["pitch", "test", "--model", "nowhere", "--view"][..],
        &[
            "env",
            "replay",
            "PointReach-v0",
            "--actions",
            "none.csv",
            "--rrd",
            "/no/dir/x.rrd",
        ],
    ] {
        let o = praxis(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}
