//! The learners end to end through the CLI: datasets and supervised IK, black-box IK,
//! PPO, the pitching experiment, the benchmark grid.

mod common;

use common::*;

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
    // The supervised network beside it on the same targets.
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
    // It says what ended it.
    assert!(stdout(&o).contains("3 epochs in"), "{}", stdout(&o));
    assert!(stdout(&o).contains("(all of them)"), "{}", stdout(&o));
    assert!(stderr(&o).contains("3/3 epochs") || !stderr(&o).contains("(stopped)"));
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
fn pitch_train_test_eval_report() {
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
    // The Panda's defaults apply to every key set nowhere, however the pitcher is named:
    // without hindsight its exploration (a Panda default) is refused, naming it.
    let panda = temp_file("panda.cfg", "pitcher = \"panda\"\nhindsight = false\n");
    for args in [
        &["--pitcher", "panda", "--hindsight", "false"][..],
        &["--set", "pitcher=panda", "--set", "hindsight=false"],
        &["--config", panda.to_str().unwrap()],
    ] {
        let o = praxis(&[&["pitch", "train"][..], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("explore_pitches"), "{}", stderr(&o));
    }
    let o = praxis(&["pitch", "test", "--model", "/nonexistent/run"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pitch_config.txt"), "{}", stderr(&o));
    let o = praxis(&["pitch", "report", "/nonexistent/run"]);
    assert_eq!(o.status.code(), Some(2));
}

/// End to end: generate → info → efficient → ik train → eval → solve.
#[test]
fn dataset_generate_info_efficient_then_ik_train_eval_solve() {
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
fn bad_dataset_files_are_exit_2_with_the_reason() {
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

/// `rl train` on the smoke-test preset, `rl eval` prints the success line, a
/// resumed run continues, bad input is exit 2.
#[test]
fn rl_train_eval_resume_and_errors() {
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
    // Resuming the complete run trains nothing and reports the run's own figures: its
    // label and its training time, not this call's fraction of a second.
    let whole = stdout(&o);
    let o = praxis(&["rl", "train", "--resume", "--out", o_]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = |t: &str| t.lines().next().unwrap_or("").to_owned();
    assert_eq!(first(&stdout(&o)), first(&whole), "{}", stdout(&o));
    assert!(first(&whole).contains("s of training ("), "{whole}");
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

/// `praxis benchmark` on a tiny grid writes every file with every column; its
/// accuracy figures agree with `ik eval`, `blackbox eval` and `rl eval` on the same targets; a run
/// resumed after losing cells equals the uninterrupted one; bad options exit 2 naming
/// the option.
#[test]
fn benchmark_tiny_grid_files_agreement_resume_and_errors() {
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
    assert_eq!(rows.len(), 10, "one row per learner");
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
    // A line per cell off a terminal, counting the three cells it kept.
    let err = stderr(&o);
    for done in 3..rows.len() {
        assert!(
            err.contains(&format!("{done}/{} cells", rows.len())),
            "{err}"
        );
    }
    assert!(!err.contains(&format!(" 2/{} cells", rows.len())), "{err}");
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

#[test]
fn rl_train_off_policy_eval_and_errors() {
    let dir = scratch_dir("rl-offpolicy");
    let run = dir.join("sac");
    let run_s = run.to_str().unwrap();
    let o = praxis(&[
        "rl",
        "train",
        "--algo",
        "sac",
        "--total-timesteps",
        "1500",
        "--learning-starts",
        "200",
        "--eval-freq",
        "500",
        "--checkpoint-freq",
        "500",
        "--eval-episodes",
        "2",
        "--hidden",
        "16,16",
        "--batch-size",
        "32",
        "--out",
        run_s,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("SAC on PointReach-v0 (point): 1500 timesteps, 1300 gradient steps"),
        "{text}"
    );
    for f in [
        "config.txt",
        "metrics.csv",
        "episodes.csv",
        "success.png",
        "policy/offpolicy.toml",
        "checkpoint/replay.safetensors",
    ] {
        assert!(run.join(f).is_file(), "{f}");
    }
    assert!(
        std::fs::read_to_string(run.join("config.txt"))
            .unwrap()
            .contains("algo = \"sac\"")
    );
    let o = praxis(&["rl", "eval", "--policy", run_s, "--episodes", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("success rate:")
            && stdout(&o).contains("3 episodes of PointReach-v0, SAC"),
        "{}",
        stdout(&o)
    );
    // A resume is the run's own learner without --algo.
    let o = praxis(&[
        "rl",
        "train",
        "--resume",
        "--out",
        run_s,
        "--total-timesteps",
        "2000",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("SAC on PointReach-v0 (point): 2000 timesteps"),
        "{}",
        stdout(&o)
    );
    // Bad input: exit 2, naming the flag.
    let cases: [(&[&str], &str); 6] = [
        (
            &["--algo", "sac", "--n-steps", "5"],
            "--n-steps is not a setting of --algo sac",
        ),
        (
            &["--algo", "ppo", "--tau", "0.1"],
            "--tau is not a setting of --algo ppo",
        ),
        (&["--algo", "dqn"], "--algo: unknown 'dqn'"),
        (
            &["--algo", "tqc", "--preset", "73"],
            "--preset: unknown '73' for --algo tqc",
        ),
        (
            &["--algo", "td3", "--buffer-size", "10"],
            "invalid buffer_size",
        ),
        (&["--algo", "sac", "--her"], "invalid her"),
    ];
    for (args, message) in cases {
        let mut a = vec!["rl", "train"];
        a.extend(args);
        let out = dir.join(format!("bad{}", args.join("")));
        a.extend(["--out", out.to_str().unwrap()]);
        let o = praxis(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
    }
}

/// The thesis's env on another maker's arm (`robot=` a URDF): PPO and SAC train on it, the
/// run's config keeps the robot, and `rl eval` runs the policy on the same arm.
#[test]
fn rl_trains_on_a_urdf_arm_other_than_the_panda() {
    let dir = scratch_dir("rl-robot");
    let urdf = format!(
        "{}/../praxis-env/tests/fixtures/robots/xarm6/xarm6.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let robot = format!("robot={urdf}");
    let ppo = dir.join("ppo");
    let o = praxis(&[
        "rl",
        "train",
        "--preset",
        "73",
        "--env-config",
        &robot,
        "--env-config",
        "dof=joint2,joint3",
        "--total-timesteps",
        "2048",
        "--out",
        ppo.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let config = std::fs::read_to_string(ppo.join("config.txt")).unwrap();
    assert!(config.contains("xarm6.urdf"), "{config}");
    // Resumed for longer, the run keeps its preset's label (it once said "(point)").
    let o = praxis(&[
        "rl",
        "train",
        "--resume",
        "--out",
        ppo.to_str().unwrap(),
        "--total-timesteps",
        "4096",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("PPO on PandaTargetEnv-v0 (73): 4096 timesteps"),
        "{}",
        stdout(&o)
    );
    let o = praxis(&[
        "rl",
        "eval",
        "--policy",
        ppo.to_str().unwrap(),
        "--episodes",
        "3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("success rate"), "{}", stdout(&o));
    let sac = dir.join("sac");
    let o = praxis(&[
        "rl",
        "train",
        "--algo",
        "sac",
        "--env",
        "PandaTargetEnv-v0",
        "--env-config",
        &robot,
        "--total-timesteps",
        "600",
        "--learning-starts",
        "200",
        "--out",
        sac.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("SAC on PandaTargetEnv-v0"),
        "{}",
        stdout(&o)
    );
}

/// `rl train --system2` reports System 2's work, and `rl compare` draws a guided run
/// beside an unguided one against all env steps; bad input is exit 2.
#[test]
fn rl_train_system2_and_compare() {
    let dir = scratch_dir("rl-compare");
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec![
            "rl",
            "train",
            "--algo",
            "sac",
            "--preset",
            "point-goal",
            "--total-timesteps",
            "3000",
            "--eval-freq",
            "1000",
            "--eval-episodes",
            "3",
            "--hidden",
            "32,32",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = praxis(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        (out, stdout(&o))
    };
    let (her, _) = run("her", &[]);
    let (guided, s) = run("guided", &["--system2"]);
    assert!(
        s.contains("System 2: ") && s.contains("env steps in all"),
        "{s}"
    );
    let solved = number_after(&s, "System 2: ");
    assert!(solved >= 1.0, "{s}");
    let out = dir.join("cmp");
    let (h, g, o_) = (
        her.to_str().unwrap(),
        guided.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    let o = praxis(&["rl", "compare", h, g, "--out", o_]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("| SAC + HER (seed 0) |") && s.contains("| SAC + HER + System 2 (seed 0) |"),
        "{s}"
    );
    for f in ["compare_success.png", "compare_success_time.png"] {
        let bytes = std::fs::read(out.join(f)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"), "{f}");
    }
    // One row per round of each run; the guided run's all-steps column counts System 2.
    let table = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    let rows: Vec<&str> = table.lines().skip(1).collect();
    let of = |label: &str| rows.iter().filter(|r| r.starts_with(label)).count();
    assert_eq!(of("SAC + HER (seed 0),"), 3, "{table}");
    assert!(of("SAC + HER + System 2 (seed 0),") >= 2, "{table}");
    let last: Vec<&str> = rows.last().unwrap().split(',').collect();
    let (all, own, s2): (u64, u64, u64) = (
        last[2].parse().unwrap(),
        last[3].parse().unwrap(),
        last[4].parse().unwrap(),
    );
    assert!(s2 > 0 && all == own + s2, "{table}");
    // A second comparison into the same folder is refused; labels must match the runs.
    refused(&["rl", "compare", h, g, "--out", o_], "--overwrite");
    let again = ["rl", "compare", h, g, "--out", o_, "--overwrite"];
    refused(
        &[&again[..], &["--labels", "a"]].concat(),
        "1 labels for 2 runs",
    );
    // A folder without a run names the file it lacks.
    let empty = dir.to_str().unwrap();
    refused(
        &["rl", "compare", h, empty, "--out", o_, "--overwrite"],
        "config.txt",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
