//! End-to-end tests of the `praxis` binary: output snapshots (insta), exit codes and error
//! messages for bad input.

use std::path::PathBuf;
use std::process::{Command, Output};

fn praxis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_praxis"))
        .args(args)
        .output()
        .expect("the praxis binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

#[test]
fn robot_show_panda() {
    let o = praxis(&["robot", "show", "panda"]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
}

#[test]
fn robot_fk_rest_pose() {
    let o = praxis(&["robot", "fk", "--joints", "rest", "--pose"]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
}

#[test]
fn robot_fk_with_dof_subset_and_link() {
    let o = praxis(&[
        "robot",
        "fk",
        "--dof",
        "SHOULDER,ELBOW",
        "--joints",
        "0.3,-1.2",
        "--link",
        "panda_hand",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
}

/// The batch form reproduces PyBullet's grasp-target positions from the FK fixture.
#[test]
fn robot_fk_batch_csv_matches_pybullet() {
    let fixture = include_str!("../../praxis-robot/tests/fixtures/panda_fk_pybullet.csv");
    let mut csv = String::from("q1,q2,q3,q4,q5,q6,q7,q8,q9\n");
    let mut expected = Vec::new();
    for line in fixture.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        csv.push_str(&v[..9].join(","));
        csv.push('\n');
        expected.push([v[16], v[17], v[18]].map(|s| s.parse::<f64>().unwrap()));
    }
    let path = temp_file("joints.csv", &csv);
    let o = praxis(&["robot", "fk", "--input", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), expected.len());
    for (row, e) in rows.iter().zip(&expected) {
        let p: Vec<f64> = row.split(',').map(|s| s.parse().unwrap()).collect();
        for k in 0..3 {
            assert!((p[k] - e[k]).abs() < 1e-6, "{row} vs {e:?}");
        }
    }
}

/// `--robot FILE.urdf` loads a robot from disk; the bundled Panda's URDF written to a file
/// gives the same FK as the bundled robot.
#[test]
fn robot_fk_batch_with_a_urdf_file() {
    let urdf = include_str!("../../praxis-robot/src/bundled/panda.urdf");
    let path = temp_file("panda_copy.urdf", urdf);
    let rows = "0,0,0,0,0,0,0,0,0\n0.1,-0.5,0.2,-2.0,0.3,1.9,-0.4,0.01,0.02\n";
    let csv = temp_file("two.csv", rows);
    let from_file = praxis(&[
        "robot",
        "fk",
        "--robot",
        path.to_str().unwrap(),
        "--input",
        csv.to_str().unwrap(),
        "--link",
        "panda_hand",
    ]);
    assert!(from_file.status.success(), "{}", stderr(&from_file));
    let bundled = praxis(&[
        "robot",
        "fk",
        "--input",
        csv.to_str().unwrap(),
        "--link",
        "panda_hand",
    ]);
    assert_eq!(stdout(&from_file), stdout(&bundled));
    assert_eq!(stdout(&bundled).lines().count(), 2);
}

#[test]
fn robot_fk_batch_reports_file_and_line_of_a_bad_row() {
    let path = temp_file("bad.csv", "0,0,0,0,0,0,0,0,0\n0,0,0,abc,0,0,0,0,0\n");
    let o = praxis(&["robot", "fk", "--input", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("bad.csv:2"), "{err}");
    assert!(err.contains("'abc' is not a finite number"), "{err}");
    assert!(err.contains("panda_joint4"), "{err}");
}

#[test]
fn robot_fk_rejects_wrong_count_and_nan() {
    let o = praxis(&["robot", "fk", "--joints", "0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected 9 joint values"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&["robot", "fk", "--joints", "0,0,0,NaN,0,0,0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not finite"), "{}", stderr(&o));
    let o = praxis(&["robot", "fk", "--joints", "rest", "--link", "panda_nose"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("unknown link 'panda_nose'"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn robot_ik_solution_reaches_the_target() {
    let o = praxis(&["robot", "ik", "--target", "0.4", "-0.2", "0.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("converged"), "{out}");
    let joints = out
        .lines()
        .find_map(|l| l.strip_prefix("joints: "))
        .unwrap();
    let fk = praxis(&["robot", "fk", "--joints", joints]);
    let p: Vec<f64> = stdout(&fk)
        .trim()
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    let d = ((p[0] - 0.4).powi(2) + (p[1] + 0.2).powi(2) + (p[2] - 0.3).powi(2)).sqrt();
    assert!(d < 2e-4, "{p:?}");
}

#[test]
fn robot_ik_unreachable_target_exits_1() {
    let o = praxis(&["robot", "ik", "--target", "2", "0", "0", "--restarts", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("did not converge"), "{}", stderr(&o));
}

#[test]
fn robot_check_free_and_colliding() {
    let o = praxis(&["robot", "check", "--joints", "rest"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o), "free\n");
    let o = praxis(&["robot", "check", "--joints", "0,0,0,-3.0,0,0,0,0.04,0.04"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stdout(&o).contains("self-collision: panda_link3 / panda_hand"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn malformed_urdf_file_is_a_clear_error() {
    let path = temp_file(
        "broken.urdf",
        "<robot name=\"b\"><link name=\"a\">\n</robot>",
    );
    let o = praxis(&["robot", "show", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("broken.urdf") && err.contains("malformed URDF"),
        "{err}"
    );
    let o = praxis(&["robot", "show", "no_such_robot"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown robot 'no_such_robot'"));
}

#[test]
fn robot_show_of_a_urdf_file_with_mimic() {
    let path = temp_file(
        "gripper.urdf",
        r#"<robot name="gripper"><link name="palm"/><link name="l"/><link name="r"/>
        <joint name="left" type="prismatic"><parent link="palm"/><child link="l"/><axis xyz="0 1 0"/>
          <limit lower="0" upper="0.04" velocity="0.1" effort="20"/></joint>
        <joint name="right" type="prismatic"><parent link="palm"/><child link="r"/><axis xyz="0 -1 0"/>
          <limit lower="0" upper="0.04" velocity="0.1" effort="20"/><mimic joint="left"/></joint></robot>"#,
    );
    let o = praxis(&["robot", "show", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o).replace(path.to_str().unwrap(), "FILE");
    insta::assert_snapshot!(out);
}

#[test]
fn robot_demo_tours_the_robot_layer() {
    // (Bare `praxis` runs the pitching experiment, too long for a test; its pieces are
    // tested by issue_3_pitch_train_test_eval_report.)
    let o = praxis(&["robot", "demo"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("rest pose collision check: free"), "{out}");
    assert!(out.contains("1000/1000 solved"), "{out}");
    let o = praxis(&["robot", "demo", "--targets", "50", "--seed", "3"]);
    assert!(stdout(&o).contains("50/50 solved"), "{}", stdout(&o));
}

#[test]
fn robot_help() {
    let o = praxis(&["robot", "--help"]);
    assert!(o.status.success());
    insta::assert_snapshot!(stdout(&o));
}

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
    assert!(out.contains("recorded 12 frames"), "{out}");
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
}

#[test]
fn blackbox_train_then_eval() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-blackbox-{}", std::process::id()));
    let o = praxis(&[
        "blackbox",
        "train",
        "--optimizer",
        "es",
        "--dof",
        "SHOULDER",
        "--hidden",
        "8",
        "--episodes",
        "20",
        "--eval-targets",
        "50",
        "--seed",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("DoF SHOULDER: 41 parameters"), "{out}");
    assert!(
        out.contains("20 episodes") && out.contains("trained:") && out.contains("random weights:"),
        "{out}"
    );
    let config = std::fs::read_to_string(dir.join("config.txt")).unwrap();
    assert!(
        config.contains("optimizer = \"es\"") && config.contains("seed = 2"),
        "{config}"
    );
    let e = praxis(&[
        "blackbox",
        "eval",
        "--model",
        dir.to_str().unwrap(),
        "--targets",
        "50",
    ]);
    assert!(e.status.success(), "{}", stderr(&e));
    assert!(stdout(&e).starts_with("mean error"), "{}", stdout(&e));
    // Issue 7: the supervised network beside it on the same targets.
    let data = dir.join("d.h5");
    let o = praxis(&[
        "dataset",
        "generate",
        "--dof",
        "SHOULDER",
        "--samples",
        "2000",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let ik = dir.join("ik");
    let o = praxis(&[
        "ik",
        "train",
        "--data",
        data.to_str().unwrap(),
        "--out",
        ik.to_str().unwrap(),
        "--epochs",
        "3",
        "--hidden",
        "16",
        "--eval-targets",
        "20",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = praxis(&[
        "blackbox",
        "eval",
        "--model",
        dir.to_str().unwrap(),
        "--targets",
        "50",
        "--compare",
        ik.to_str().unwrap(),
    ]);
    assert!(e.status.success(), "{}", stderr(&e));
    let s = stdout(&e);
    assert_eq!(s.lines().count(), 2, "{s}");
    assert!(
        s.lines()
            .all(|l| l.contains("mean error") && l.contains("(50 targets)")),
        "{s}"
    );
    let bad = praxis(&["blackbox", "eval", "--model", "/nonexistent/run"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("controller.txt"), "{}", stderr(&bad));
}

#[test]
fn issue_3_pitch_train_test_eval_report() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-pitch-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    // A one-round experiment: quick, complete folder, not the paper's result.
    let o = praxis(&[
        "pitch",
        "train",
        "--out",
        out,
        "--seed",
        "2",
        "--set",
        "max_rounds=2",
        "--set",
        "pso_iterations=4",
        "--set",
        "finetune_epochs=300",
        "--set",
        "curve_runs=2",
        "--set",
        "curve_epochs=30",
        "--set",
        "random_points=5",
        "--set",
        "baselines=false",
        "--set",
        "accept_distance=0.3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("final test: hits ") && s.contains("/9\n"), "{s}");
    assert!(s.contains(&format!("run folder: {out}")), "{s}");
    for f in [
        "config.txt",
        "summary.md",
        "metrics.csv",
        "training_pitches.csv",
        "final_test.csv",
        "final_test.png",
        "fig11a_learning_curves.png",
        "fig11_boxplots.png",
        "fig12_pso_fitness.png",
        "model/pitch_config.txt",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let config = std::fs::read_to_string(dir.join("config.txt")).unwrap();
    assert!(
        config.contains("seed = 2\n") && config.contains("max_rounds = 2\n"),
        "{config}"
    );

    let o = praxis(&["pitch", "test", "--model", out]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("final test: hits "), "{}", stdout(&o));

    let targets = temp_file("pitch_targets.csv", "x,y\n0.5,0.5\n0.2,0.8\n0.9,0.1\n");
    let o = praxis(&[
        "pitch",
        "eval",
        "--model",
        out,
        "--targets",
        targets.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("hits: ") && s.contains("/3") && s.contains("max error"),
        "{s}"
    );

    let o = praxis(&["pitch", "report", out]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("# Pitching game"), "{}", stdout(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pitch_bad_input_exits_2() {
    let o = praxis(&["pitch", "train", "--set", "finetune_learning_rate=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("finetune_learning_rate"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&["pitch", "train", "--set", "training_targets="]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("empty"), "{}", stderr(&o));
    let cfg = temp_file("pitch.cfg", "seed = 1\nparticles = -3\n");
    let o = praxis(&["pitch", "train", "--config", cfg.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pitch.cfg:2"), "{}", stderr(&o));
    let o = praxis(&["pitch", "test", "--model", "/nonexistent/run"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pitch_config.txt"), "{}", stderr(&o));
    let o = praxis(&["pitch", "report", "/nonexistent/run"]);
    assert_eq!(o.status.code(), Some(2));
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Issue 4 end to end: generate → info → efficient → ik train → eval → solve.
#[test]
fn issue_4_dataset_and_ik_commands() {
    let dir = scratch_dir("ik");
    let data = dir.join("d.h5");
    let d = data.to_str().unwrap();
    let o = praxis(&[
        "dataset",
        "generate",
        "--dof",
        "SHOULDER,ELBOW",
        "--samples",
        "3000",
        "--seed",
        "4",
        "--workers",
        "2",
        "--out",
        d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("3000 samples drawn") && s.contains("pruned") && s.contains("below the floor"),
        "{s}"
    );
    assert!(!dir.join("d.h5.partial").exists());
    let o = praxis(&["dataset", "info", d]);
    assert!(o.status.success(), "{}", stderr(&o));
    let info = stdout(&o).replace(&d.to_string(), "D.h5");
    insta::assert_snapshot!(info);

    let energy = dir.join("e.h5");
    let o = praxis(&[
        "dataset",
        "generate",
        "--dof",
        "SHOULDER",
        "--samples",
        "40",
        "--energy",
        "--out",
        energy.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let eff = dir.join("eff.h5");
    let o = praxis(&[
        "dataset",
        "efficient",
        energy.to_str().unwrap(),
        "--epsilon",
        "0.05",
        "--out",
        eff.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("kept "), "{}", stdout(&o));
    // The plain dataset has no energy column: a clear refusal.
    let o = praxis(&[
        "dataset",
        "efficient",
        d,
        "--out",
        dir.join("x.h5").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no 'energy' column"), "{}", stderr(&o));

    let run = dir.join("run");
    let o = praxis(&[
        "ik",
        "train",
        "--data",
        d,
        "--out",
        run.to_str().unwrap(),
        "--epochs",
        "8",
        "--activation",
        "relu",
        "--learning-rate",
        "0.003",
        "--batch",
        "128",
        "--eval-targets",
        "100",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("34178 parameters") || s.contains("parameters"),
        "{s}"
    );
    assert!(s.contains("held-out: mean error"), "{s}");
    let o = praxis(&[
        "ik",
        "eval",
        "--model",
        run.to_str().unwrap(),
        "--targets",
        "50",
        "--numeric",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("network: mean") && s.contains("numeric IK: mean"),
        "{s}"
    );
    let o = praxis(&[
        "ik",
        "solve",
        "--model",
        run.to_str().unwrap(),
        "0.4",
        "0.0",
        "0.3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("panda_joint2 = ")
            && s.contains("panda_joint4 = ")
            && s.contains("position error"),
        "{s}"
    );
}

#[test]
fn issue_4_bad_dataset_files_are_exit_2_with_the_reason() {
    let dir = scratch_dir("ik-bad");
    let o = praxis(&[
        "ik",
        "train",
        "--data",
        dir.join("missing.h5").to_str().unwrap(),
        "--out",
        dir.join("r").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.h5"), "{}", stderr(&o));
    let junk = temp_file("junk.h5", "not hdf5");
    let o = praxis(&["dataset", "info", junk.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not a readable HDF5 dataset"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&[
        "dataset",
        "generate",
        "--dof",
        "NOPE",
        "--samples",
        "10",
        "--out",
        dir.join("x.h5").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("NOPE"), "{}", stderr(&o));
    assert!(!dir.join("x.h5").exists() && !dir.join("x.h5.partial").exists());
    let o = praxis(&[
        "ik",
        "solve",
        "--model",
        dir.to_str().unwrap(),
        "0",
        "0",
        "0.3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not a trained IK model"),
        "{}",
        stderr(&o)
    );
}

/// Issue 6: `rl train` on the smoke-test preset, `rl eval` prints the success line, a
/// resumed run continues, bad input is exit 2.
#[test]
fn issue_6_rl_train_eval_resume_and_errors() {
    let dir = scratch_dir("rl");
    let out = dir.join("run");
    let o_ = out.to_str().unwrap();
    let args = [
        "rl",
        "train",
        "--preset",
        "point",
        "--total-timesteps",
        "4000",
        "--n-steps",
        "100",
        "--hidden",
        "16,16",
        "--out",
        o_,
    ];
    let o = praxis(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("PPO on PointReach-v0 (point): 4000 timesteps, 10 updates"),
        "{}",
        stdout(&o)
    );
    let config = std::fs::read_to_string(out.join("config.txt")).unwrap();
    assert!(
        config.contains("batch_size = 64")
            && config.contains("gamma = 0.95")
            && config.contains("clip_range = 0.2"),
        "{config}"
    );
    let o = praxis(&["rl", "eval", "--policy", o_, "--episodes", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.starts_with("success rate: ") && s.contains("mean final distance: "),
        "{s}"
    );
    let o = praxis(&[
        "rl",
        "train",
        "--preset",
        "point",
        "--total-timesteps",
        "6000",
        "--out",
        o_,
        "--resume",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("6000 timesteps, 15 updates"),
        "{}",
        stdout(&o)
    );
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    assert_eq!(metrics.lines().count(), 16);
    let o = praxis(&["rl", "train", "--preset", "99"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown '99'"), "{}", stderr(&o));
    let o = praxis(&["rl", "eval", "--policy", dir.join("nope").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("nope: no such file or folder"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&["rl", "eval", "--policy", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not a PPO run folder"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&[
        "rl",
        "eval",
        "--policy",
        o_,
        "--record",
        dir.join("x.gif").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot render"), "{}", stderr(&o));
    // A run folder without its final policy (stopped early) points at its checkpoint.
    std::fs::remove_dir_all(out.join("policy")).unwrap();
    let o = praxis(&["rl", "eval", "--policy", o_, "--episodes", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--policy"), "{}", stderr(&o));
    let ck = out.join("checkpoint");
    let o = praxis(&[
        "rl",
        "eval",
        "--policy",
        ck.to_str().unwrap(),
        "--episodes",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A URDF inside a ROS-style package (`pkg/urdf/robot.urdf` with `package://pkg/meshes/…`)
/// loads when named relative to the working directory, as when named by an absolute path.
#[test]
fn package_meshes_resolve_from_a_relative_urdf_path() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-relative-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("pkg/urdf")).unwrap();
    std::fs::create_dir_all(dir.join("pkg/meshes")).unwrap();
    let cube: String = (0..8)
        .map(|i| format!("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1))
        .collect();
    std::fs::write(dir.join("pkg/meshes/cube.obj"), cube).unwrap();
    std::fs::write(
        dir.join("pkg/urdf/robot.urdf"),
        r#"<robot name="m">
  <link name="base"><collision><geometry><mesh filename="package://pkg/meshes/cube.obj"/></geometry></collision></link>
</robot>"#,
    )
    .unwrap();
    for (cwd, path) in [
        (dir.join("pkg/urdf"), "robot.urdf".to_owned()),
        (dir.clone(), "pkg/urdf/robot.urdf".to_owned()),
        (
            dir.clone(),
            dir.join("pkg/urdf/robot.urdf").display().to_string(),
        ),
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_praxis"))
            .args(["robot", "show", &path])
            .current_dir(&cwd)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{path} from {}: {}",
            cwd.display(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

/// A URDF fault PyBullet tolerates loads with a warning on stderr naming file, line and
/// element; one praxis cannot model is exit 2 naming them.
#[test]
fn urdf_faults_warn_or_refuse_naming_the_line() {
    let corpus = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../praxis-robot/tests/fixtures/urdf_corpus"
    );
    let o = praxis(&["robot", "show", &format!("{corpus}/commas_in_xyz.urdf")]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("commas_in_xyz.urdf:11: <origin> in joint 'j1'")
            && stderr(&o).starts_with("warning: "),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("actuated DoF: 1"), "{}", stdout(&o));
    let o = praxis(&["robot", "show", &format!("{corpus}/spherical_joint.urdf")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("spherical_joint.urdf:8: joint 'j1'"),
        "{}",
        stderr(&o)
    );
}

/// CLI papercuts: exponent-form negative numbers as values, `robot show --robot`, list
/// flags given space-separated, `fk --input`'s header rule and separators.
#[test]
fn papercuts_negative_exponents_robot_flag_lists_and_csv_headers() {
    let o = praxis(&["robot", "ik", "--target", "-6.8e-12", "0.3", "0.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = praxis(&["robot", "show", "--robot", "panda"]);
    assert!(
        o.status.success() && stdout(&o).contains("panda (bundled)"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&["ik", "train", "--help"]);
    assert!(stdout(&o).contains("[default: 256,128]"), "{}", stdout(&o));
    let o = praxis(&[
        "ik",
        "train",
        "--data",
        "/nonexistent.h5",
        "--out",
        "/tmp/x",
        "--hidden",
        "32",
        "16",
    ]);
    assert!(
        !stderr(&o).contains("unexpected argument"),
        "{}",
        stderr(&o)
    );
    // A header naming the joints (names or aliases) is a header;
    // a header alone, or rows separated by ';', are refused.
    let csv = temp_file("named.csv", "SHOULDER,ELBOW\n0.1,0.2\n");
    let o = praxis(&[
        "robot",
        "fk",
        "--dof",
        "SHOULDER,ELBOW",
        "--input",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 1, "{}", stdout(&o));
    let csv = temp_file("semicolons.csv", "0;0;0;0;0;0;0;0;0\n");
    let o = praxis(&["robot", "fk", "--input", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("semicolons.csv:1") && stderr(&o).contains("comma-separated"),
        "{}",
        stderr(&o)
    );
    let csv = temp_file("header_only.csv", "panda_joint2,panda_joint4\n");
    let o = praxis(&[
        "robot",
        "fk",
        "--dof",
        "SHOULDER,ELBOW",
        "--input",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no rows of"), "{}", stderr(&o));
    let o = praxis(&["ik", "solve", "--model", "/nonexistent"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// `package://` meshes outside the URDF's folder tree are found through `--package-path`
/// or `PRAXIS_PACKAGE_PATH`; without them the error lists every path tried.
#[test]
fn package_path_flag_and_variable_find_meshes_elsewhere() {
    let root = std::env::temp_dir().join(format!("praxis-cli-pkgpath-{}", std::process::id()));
    let (robots, packages) = (root.join("robots"), root.join("ws/src"));
    std::fs::create_dir_all(&robots).unwrap();
    std::fs::create_dir_all(packages.join("mypkg/meshes")).unwrap();
    let cube: String = (0..8)
        .map(|i| format!("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1))
        .collect();
    std::fs::write(packages.join("mypkg/meshes/cube.obj"), cube).unwrap();
    let urdf = robots.join("r.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="r"><link name="base"><collision><geometry><mesh filename="package://mypkg/meshes/cube.obj"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    let urdf = urdf.to_str().unwrap();
    let o = praxis(&["robot", "show", urdf]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("looked for"), "{}", stderr(&o));
    let o = praxis(&[
        "--package-path",
        packages.to_str().unwrap(),
        "robot",
        "show",
        urdf,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = Command::new(env!("CARGO_BIN_EXE_praxis"))
        .args(["robot", "show", urdf])
        .env("PRAXIS_PACKAGE_PATH", &packages)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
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

/// Off a terminal (here: a pipe) long work reports in plain lines instead of a bar: at
/// least the final state, with the count and the unit.
#[test]
fn progress_off_a_terminal_is_plain_lines() {
    let out = std::env::temp_dir().join(format!("praxis-cli-progress-{}.h5", std::process::id()));
    let _ = std::fs::remove_file(&out);
    let o = praxis(&[
        "dataset",
        "generate",
        "--dof",
        "SHOULDER",
        "--samples",
        "3000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("3000/3000 samples") && err.contains("(done)"),
        "{err}"
    );
    assert!(!err.contains('\u{1b}'), "no terminal escapes: {err:?}");
    let _ = std::fs::remove_file(&out);
}

/// An OS error is printed once, not once per level of the error chain.
#[test]
fn os_errors_are_printed_once() {
    let file = temp_file("not-a-folder", "x");
    let o = praxis(&[
        "blackbox",
        "train",
        "--episodes",
        "1",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.matches("os error").count(), 1, "{err}");
    assert!(err.contains("not-a-folder"), "{err}");
}

/// `blackbox train --budget-seconds` alone governs the run (the default episode count
/// does not cut it short); with both, the first reached ends it and the output says which;
/// NaN, negative or zero limits are refused naming the key.
#[test]
fn blackbox_budgets_mean_what_they_say() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-budget-{}", std::process::id()));
    let run = |args: &[&str], out: &str| {
        let mut all = vec![
            "blackbox",
            "train",
            "--dof",
            "SHOULDER",
            "--hidden",
            "4",
            "--eval-targets",
            "20",
        ];
        all.extend_from_slice(args);
        let out = dir.join(out);
        all.extend(["--out", out.to_str().unwrap()]);
        (praxis(&all), out)
    };
    let (o, out) = run(&["--budget-seconds", "1"], "budget");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("stopped by the wall-clock budget (1 s)"),
        "{}",
        stdout(&o)
    );
    let config = std::fs::read_to_string(out.join("config.txt")).unwrap();
    assert!(config.contains("episodes = 4294967295"), "{config}");
    let (o, _) = run(&["--budget-seconds", "100", "--episodes", "3"], "both");
    assert!(
        stdout(&o).contains("stopped by the episode count (3)"),
        "{}",
        stdout(&o)
    );
    for (arg, key) in [
        ("--budget-seconds=nan", "budget_seconds"),
        ("--budget-seconds=-5", "budget_seconds"),
        ("--crash-penalty=nan", "crash_penalty"),
        ("--targets-per-episode=0", "targets_per_episode"),
        ("--episodes=0", "episodes"),
    ] {
        let (o, _) = run(&[arg], "bad");
        assert_eq!(o.status.code(), Some(2), "{arg}");
        assert!(stderr(&o).contains(key), "{arg}: {}", stderr(&o));
    }
}

/// A benchmark's `--out` is checked before the measurement, not after it.
#[test]
fn bench_out_is_checked_first() {
    let file = temp_file("plain-file", "x");
    let bad = file.join("figures.json");
    for args in [
        vec![
            "env",
            "bench",
            "--steps",
            "100000000",
            "--out",
            bad.to_str().unwrap(),
        ],
        vec![
            "bench",
            "kinematics",
            "--samples",
            "100000000",
            "--out",
            bad.to_str().unwrap(),
        ],
    ] {
        let t = std::time::Instant::now();
        let o = praxis(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
        assert!(
            t.elapsed().as_secs() < 30,
            "{args:?} measured before failing"
        );
    }
}

/// Issue 17: a run folder that holds a run is refused (no mixed folders), `--overwrite`
/// replaces the run's files (and refuses a folder holding others), `status.txt` tells a finished run from an interrupted one, and output
/// files are never overwritten unasked or while they are read.
#[test]
fn issue_17_no_silent_overwrites() {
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

/// Issue 17: Ctrl-C (SIGINT) or SIGTERM on `dataset generate` stops it cleanly: exit 130,
/// no `.partial` file and no file under the final name.
#[cfg(unix)]
#[test]
fn issue_17_interrupted_dataset_generation_leaves_nothing_behind() {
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

/// Issue 17: Ctrl-C or SIGTERM on a training command that stops at once marks its run
/// folder `interrupted`, says how to resume where it can (`rl train`), exits 130, and the
/// half-done run is not taken for finished.
#[test]
fn issue_17_an_interrupted_run_is_marked_interrupted() {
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

/// Issue 17: Ctrl-C on `ik train` stops at the end of the epoch with a checkpoint (exit
/// 130, status `interrupted`, the resume command printed); `--resume` refuses new
/// hyperparameters and ends with exactly the uninterrupted run's network.
#[test]
fn issue_17_ik_train_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    ik_train_resumes_after("-INT");
}

/// Issue 17: after SIGKILL, `ik train --resume` continues from the last periodic
/// checkpoint to the same network.
#[test]
fn issue_17_ik_train_resumes_after_sigkill_to_the_uninterrupted_result() {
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

/// Issue 17: `pitch train` checkpoints after every stage; Ctrl-C ends it at once (exit
/// 130, the resume command printed) and `--resume` runs the remaining stages to the
/// uninterrupted run's results.
#[test]
fn issue_17_pitch_train_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    pitch_resumes_after("-INT");
}

/// Issue 17: after SIGKILL, `pitch train --resume` keeps the finished stages and ends with
/// the same results.
#[test]
fn issue_17_pitch_train_resumes_after_sigkill_to_the_uninterrupted_result() {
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

/// Issue 17: `ik morphology` checkpoints after every cell and its trainings checkpoint
/// their epochs; Ctrl-C stops the current training at its next epoch (exit 130, the
/// resume command printed) and `--resume` ends with the uninterrupted run's networks.
#[test]
fn issue_17_ik_morphology_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    morphology_resumes_after("-INT");
}

/// Issue 17: after SIGKILL in the middle of a cell, `ik morphology --resume` continues it
/// (from its training's checkpoint, or from its start) to the same networks.
#[test]
fn issue_17_ik_morphology_resumes_after_sigkill_to_the_uninterrupted_result() {
    morphology_resumes_after("-KILL");
}

fn morphology_resumes_after(signal: &str) {
    resumes_after_signal(
        signal,
        &format!("morphology-resume{signal}"),
        &[
            "ik",
            "morphology",
            "--max-dof",
            "2",
            "--samples",
            "20000",
            "--energy-samples",
            "200",
            "--epochs",
            "30",
            "--eval-targets",
            "50",
        ],
        "checkpoint/manifest.txt",
        &["ik", "morphology", "--resume"],
        &["--seed", "3"],
        &[
            "dof2_plain/model/weights.safetensors",
            "dof2_task-space/model/weights.safetensors",
            "datasets/dof2_efficient.h5",
        ],
    );
}

/// Issue 17: the same for `blackbox train`: a checkpoint every 200 episodes and on Ctrl-C;
/// `--resume` ends with the uninterrupted run's network and learning curve.
#[test]
fn issue_17_blackbox_train_resumes_after_ctrl_c_to_the_uninterrupted_result() {
    blackbox_resumes_after("-INT");
}

/// Issue 17: after SIGKILL `blackbox train --resume` continues from the last periodic
/// checkpoint to the same result.
#[test]
fn issue_17_blackbox_train_resumes_after_sigkill_to_the_uninterrupted_result() {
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

/// The number that follows `marker` in `text` (a figure of a command's output).
fn number_after(text: &str, marker: &str) -> f64 {
    text.split(marker)
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("no number after {marker:?} in: {text}"))
}

/// The tiny grid of the benchmark tests: one DoF set, every learner, budgets of seconds.
const TINY_BENCHMARK: [&str; 27] = [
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
    "cognition_targets=5",
    "--set",
    "cognition_final_epochs=20",
    "--set",
    "energy_targets=3",
];

/// Issue 16: `praxis benchmark` on a tiny grid writes every file with every column; its
/// accuracy figures agree with `ik eval`, `blackbox eval` and `rl eval` on the same targets; a run
/// resumed after losing cells equals the uninterrupted one; bad options exit 2 naming
/// the option.
#[test]
fn issue_16_benchmark_tiny_grid_files_agreement_resume_and_errors() {
    let dir = scratch_dir("benchmark");
    let whole = dir.join("whole");
    let mut args: Vec<&str> = TINY_BENCHMARK.to_vec();
    args.extend(["--out", whole.to_str().unwrap()]);
    let o = praxis(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "config.txt",
        "results.csv",
        "report.md",
        "accuracy_vs_dof.svg",
        "accuracy_vs_cpu.svg",
        "energy_per_reach.svg",
        "status.txt",
    ] {
        assert!(whole.join(f).is_file(), "missing {f}");
    }
    let rows: Vec<praxis_learn::benchmark::CellRow> =
        praxis_report::read_records(&whole.join("results.csv")).unwrap();
    assert_eq!(rows.len(), 9, "one row per learner");
    for r in &rows {
        assert_eq!(r.targets, 40);
        assert!(r.mean_mm.is_finite() && r.energy_j.is_finite(), "{r:?}");
        if r.learner != "numeric" {
            assert!(r.parameters > 0 && r.train_cpu_s >= 0.0, "{r:?}");
        }
    }
    let numeric = rows.iter().find(|r| r.learner == "numeric").unwrap();
    assert!(numeric.mean_mm < 1.0, "{numeric:?}");
    let report = std::fs::read_to_string(whole.join("report.md")).unwrap();
    for section in [
        "## Accuracy",
        "## Resource efficiency",
        "## Morphology",
        "## Conclusions",
    ] {
        assert!(report.contains(section), "{report}");
    }
    // The standalone evaluations of the same models on the same targets agree.
    for (learner, cmd) in [
        ("supervised-joint", "ik"),
        ("es", "blackbox"),
        ("cognition", "ik"),
        ("cognition-numeric", "ik"),
    ] {
        let model = whole.join(format!("cells/dof1-{learner}/run"));
        let o = praxis(&[
            cmd,
            "eval",
            "--model",
            model.to_str().unwrap(),
            "--targets",
            "40",
            "--seed",
            "5",
        ]);
        assert!(o.status.success(), "{learner}: {}", stderr(&o));
        let mean_m = number_after(&stdout(&o), "mean error ");
        let row = rows.iter().find(|r| r.learner == learner).unwrap();
        assert!(
            (1e3 * mean_m - row.mean_mm).abs() < 0.05,
            "{learner}: eval {mean_m} m, benchmark {} mm",
            row.mean_mm
        );
    }
    // `rl eval` of the PPO cell's policy on the cell's targets (`targets.csv`, the
    // benchmark's seed 0) gives the benchmark's mean error.
    let cell = whole.join("cells/dof1-ppo");
    let (policy, targets) = (cell.join("run"), cell.join("targets.csv"));
    let eval_on_targets = |extra: &[&str]| {
        let mut args = vec![
            "rl",
            "eval",
            "--policy",
            policy.to_str().unwrap(),
            "--targets",
            targets.to_str().unwrap(),
        ];
        args.extend(extra);
        praxis(&args)
    };
    let o = eval_on_targets(&["--seed", "0"]);
    assert!(o.status.success(), "ppo: {}", stderr(&o));
    let out = stdout(&o);
    let mean_m = number_after(&out, "mean final distance: ");
    assert!(out.contains("(40 episodes of"), "{out}");
    let row = rows.iter().find(|r| r.learner == "ppo").unwrap();
    assert!(
        (1e3 * mean_m - row.mean_mm).abs() < 0.05,
        "ppo: rl eval {mean_m} m, benchmark {} mm",
        row.mean_mm
    );
    let o = eval_on_targets(&["--episodes", "3"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--targets"), "{}", stderr(&o));
    // A run that lost its last cells (killed) resumes with only those, to the same figures.
    let part = dir.join("part");
    let mut args: Vec<&str> = TINY_BENCHMARK.to_vec();
    args.extend(["--out", part.to_str().unwrap()]);
    assert!(praxis(&args).status.success());
    let csv = std::fs::read_to_string(part.join("results.csv")).unwrap();
    let kept: Vec<&str> = csv.lines().take(4).collect();
    std::fs::write(part.join("results.csv"), kept.join("\n") + "\n").unwrap();
    std::fs::write(part.join("status.txt"), "running\n").unwrap();
    let o = praxis(&[
        "benchmark",
        "--resume",
        "--out",
        part.to_str().unwrap(),
        "--seed",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--seed"), "{}", stderr(&o));
    let o = praxis(&["benchmark", "--resume", "--out", part.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let resumed: Vec<praxis_learn::benchmark::CellRow> =
        praxis_report::read_records(&part.join("results.csv")).unwrap();
    let accuracy = |rows: &[praxis_learn::benchmark::CellRow]| -> Vec<String> {
        rows.iter()
            .map(|r| {
                format!(
                    "{} {} {} {} {}",
                    r.learner, r.mse_m2, r.mean_mm, r.crash_rate, r.energy_j
                )
            })
            .collect()
    };
    assert_eq!(accuracy(&rows), accuracy(&resumed));
    // Bad options.
    for (flag, value) in [
        ("--learners", "nope"),
        ("--budget", "huge"),
        ("--eval-targets", "0"),
        ("--morphology-threshold", "-1"),
        ("--set", "ppo_timesteps=0"),
        ("--set", "bogus=1"),
    ] {
        let o = praxis(&[
            "benchmark",
            flag,
            value,
            "--out",
            dir.join("bad").to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let e = stderr(&o);
        let named = flag.trim_start_matches("--");
        let key = value.split('=').next().unwrap();
        assert!(
            e.contains(named) || e.contains(key) || e.contains(&named.replace('-', "_")),
            "{flag} {value}: {e}"
        );
    }
}

/// Issues 16 and 17: Ctrl-C on `praxis benchmark` ends it at once with the finished cells
/// kept (exit 130, the resume command printed); `--resume` runs the missing cells to the
/// uninterrupted run's models.
#[test]
fn issue_17_benchmark_resumes_after_ctrl_c_to_the_uninterrupted_result() {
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
