//! PPO: GAE by hand, the clipped loss's gradient by finite differences, learning the
//! smoke-test env, determinism, exact resume.

use praxis_learn::ppo::gae::{StepEnd, gae};
use praxis_learn::ppo::loss::{clipped_surrogate, log_prob};
use praxis_learn::ppo::{
    ActorCritic, EpisodeRecord, PpoConfig, PpoError, Preset, UpdateMetrics, evaluate, train,
};

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-ppo-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// γ = 0.5, λ = 0.5, worked by hand:
/// t2 terminated: A2 = r2 − V2 = 1 − 0.5 = 0.5 (its next value, 9, is not used)
/// t1 running:    δ1 = 0 + 0.5·0.5 − 1 = −0.75; A1 = −0.75 + 0.25·0.5 = −0.625
/// t0 running:    δ0 = 1 + 0.5·1 − 2 = −0.5;    A0 = −0.5 + 0.25·(−0.625) = −0.65625
/// t3 truncated: δ3 = 2 + 0.5·4 − 1 = 3 (nothing carried back across it);
/// t4 running, last step, bootstrap 2: δ4 = 0 + 0.5·2 − 3 = −2.
#[test]
fn gae_matches_a_hand_computed_example() {
    let rewards = [1.0, 0.0, 1.0, 2.0, 0.0];
    let values = [2.0, 1.0, 0.5, 1.0, 3.0];
    let next = [1.0, 0.5, 9.0, 4.0, 2.0];
    let ends = [
        StepEnd::Running,
        StepEnd::Running,
        StepEnd::Terminated,
        StepEnd::Truncated,
        StepEnd::Running,
    ];
    let a = gae(&rewards, &values, &next, &ends, 0.5, 0.5);
    let expected = [-0.65625, -0.625, 0.5, 3.0, -2.0];
    for (x, y) in a.iter().zip(expected) {
        assert!((x - y).abs() < 1e-12, "{a:?}");
    }
}

/// The analytic gradients of the clipped surrogate against central differences, in the
/// unclipped regime and for both signs of the advantage; zero where the clip is active.
#[test]
fn clipped_surrogate_gradient_matches_finite_differences() {
    let action = [0.3, -0.7, 1.1];
    let mean = [0.1, -0.5, 0.9];
    let log_std = [-0.2, 0.1, -0.4];
    for (old_shift, adv) in [(0.05, 1.3), (-0.05, -0.8), (-0.6, 1.0), (0.6, -1.0)] {
        let old = log_prob(&action, &mean, &log_std) + old_shift;
        let mut dm = [0.0; 3];
        let mut ds = [0.0; 3];
        let (_, ratio, clipped) =
            clipped_surrogate(&action, &mean, &log_std, old, adv, 0.2, &mut dm, &mut ds);
        let f = |m: &[f64], s: &[f64]| {
            let mut a = [0.0; 3];
            let mut b = [0.0; 3];
            clipped_surrogate(&action, m, s, old, adv, 0.2, &mut a, &mut b).0
        };
        let h = 1e-6;
        for i in 0..3 {
            let (mut mp, mut mm) = (mean, mean);
            mp[i] += h;
            mm[i] -= h;
            let fd = (f(&mp, &log_std) - f(&mm, &log_std)) / (2.0 * h);
            assert!(
                (fd - dm[i]).abs() < 1e-6,
                "mean {i}: {fd} vs {} (ratio {ratio})",
                dm[i]
            );
            let (mut sp, mut sm) = (log_std, log_std);
            sp[i] += h;
            sm[i] -= h;
            let fd = (f(&mean, &sp) - f(&mean, &sm)) / (2.0 * h);
            assert!((fd - ds[i]).abs() < 1e-6, "log std {i}: {fd} vs {}", ds[i]);
        }
        // ρ = e^0.6 with A > 0 and ρ = e^−0.6 with A < 0 lie beyond the clip on the side the
        // advantage favours: the gradient is cut.
        assert_eq!(
            clipped,
            old_shift.abs() > 0.5,
            "shift {old_shift}, ratio {ratio}"
        );
        if clipped {
            assert!(dm.iter().all(|&g| g == 0.0));
        }
    }
}

fn point(total: u64, seed: u64) -> PpoConfig {
    PpoConfig {
        total_timesteps: total,
        n_steps: 100,
        num_envs: 4,
        hidden: vec![32, 32],
        learning_rate: 1e-3,
        seed,
        ..Preset::Point.config()
    }
}

/// Every figure of a metrics row but the wall-clock ones, as text (NaN equals NaN).
fn deterministic(r: &UpdateMetrics) -> String {
    let r = UpdateMetrics {
        seconds: 0.0,
        steps_per_second: 0.0,
        ..r.clone()
    };
    format!("{r:?}")
}

/// The smoke test: PointReach-v0 learned from scratch within a small budget.
#[test]
fn learns_the_point_reach_smoke_test() {
    let dir = scratch("learn");
    let report = train(&point(40_000, 1), &dir, false, |_| {}).unwrap();
    let first = report.rows.first().unwrap().mean_return;
    let ac = ActorCritic::load(&dir.join("policy")).unwrap();
    let mut env = praxis_env::make("PointReach-v0", &[]).unwrap();
    let e = evaluate(&ac, env.as_mut(), 50, 1000, |_| Ok(())).unwrap();
    let (success, distance, ret) = (e.success_rate, e.mean_distance, e.mean_return);
    assert!(
        success >= 0.9,
        "success {success}, final distance {distance}, return {ret} (first update's return {first})"
    );
    for f in [
        "config.txt",
        "metrics.csv",
        "return.png",
        "success.png",
        "losses.png",
        "policy/actor/weights.safetensors",
        "checkpoint/updates.txt",
        "episodes.csv",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    // One row per finished episode, in order; the per-update episode counts add up.
    let rows: Vec<EpisodeRecord> = praxis_report::read_records(&dir.join("episodes.csv")).unwrap();
    let counted: usize = report.rows.iter().map(|r| r.episodes).sum();
    assert_eq!(rows.len(), counted);
    assert!(
        rows.windows(2).all(|w| w[0].timesteps <= w[1].timesteps),
        "timesteps in order"
    );
    // The metrics read back by name equal the report's.
    let back: Vec<UpdateMetrics> = praxis_report::read_records(&dir.join("metrics.csv")).unwrap();
    assert_eq!(format!("{back:?}"), format!("{:?}", report.rows));
}

#[test]
fn same_seed_same_returns() {
    let a = train(&point(2_000, 3), &scratch("det-a"), false, |_| {}).unwrap();
    let b = train(&point(2_000, 3), &scratch("det-b"), false, |_| {}).unwrap();
    let cols = |r: &[UpdateMetrics]| {
        r.iter()
            .map(|x| format!("{} {} {}", x.mean_return, x.policy_loss, x.value_loss))
            .collect::<Vec<_>>()
    };
    assert_eq!(cols(&a.rows), cols(&b.rows));
    let c = train(&point(2_000, 4), &scratch("det-c"), false, |_| {}).unwrap();
    assert_ne!(cols(&a.rows), cols(&c.rows));
}

/// The rollout runs environments in groups, one group per rayon task, sized by the thread
/// count: 1 and 3 threads (groups of 4 and of 2) give the same run, number for number.
#[test]
fn same_run_for_any_thread_count() {
    let run = |threads: usize, name: &str| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| train(&point(3 * 400, 6), &scratch(name), false, |_| {}).unwrap())
    };
    let (one, three) = (run(1, "threads-1"), run(3, "threads-3"));
    assert_eq!(one.rows.len(), 3);
    for (a, b) in one.rows.iter().zip(&three.rows) {
        assert_eq!(deterministic(a), deterministic(b));
    }
}

/// Interrupted after 10 updates and resumed, the run's next updates equal those of an
/// uninterrupted run, and so does its `episodes.csv` (appended at each checkpoint) — also
/// when the run was killed while appending the episodes after its checkpoint (rows past
/// it and a torn last line, which the resume drops).
#[test]
fn resuming_a_checkpoint_gives_the_same_next_update() {
    let whole_dir = scratch("whole");
    let whole = train(&point(12 * 400, 5), &whole_dir, false, |_| {}).unwrap();
    let dir = scratch("resumed");
    train(&point(10 * 400, 5), &dir, false, |_| {}).unwrap();
    let episodes = dir.join("episodes.csv");
    let mut text = std::fs::read_to_string(&episodes).unwrap();
    text.push_str("10,4400,1.5,0,-0.2,7,true,0.01\n10,44");
    std::fs::write(&episodes, text).unwrap();
    let resumed = train(&point(12 * 400, 5), &dir, true, |_| {}).unwrap();
    let without_time = |path: &std::path::Path| -> Vec<String> {
        praxis_report::read_records::<EpisodeRecord>(path)
            .unwrap()
            .into_iter()
            .map(|e| format!("{:?}", EpisodeRecord { seconds: 0.0, ..e }))
            .collect()
    };
    let all = without_time(&whole_dir.join("episodes.csv"));
    assert!(all.iter().any(|e| e.contains("update: 11")), "{all:?}");
    assert_eq!(all, without_time(&episodes));
    assert_eq!(resumed.rows.len(), 12);
    for u in 10..12 {
        assert_eq!(
            deterministic(&whole.rows[u]),
            deterministic(&resumed.rows[u]),
            "update {u}"
        );
    }
}

/// Resume refuses a run whose metrics.csv is missing, truncated or malformed instead of
/// continuing with part of its history gone.
#[test]
fn resume_refuses_a_broken_metrics_csv() {
    let dir = scratch("broken-metrics");
    train(&point(10 * 400, 2), &dir, false, |_| {}).unwrap();
    let metrics = dir.join("metrics.csv");
    let good = std::fs::read_to_string(&metrics).unwrap();
    let resume = || train(&point(12 * 400, 2), &dir, true, |_| {});
    let lines: Vec<&str> = good.lines().collect();
    // Truncated: the last three updates' rows lost.
    std::fs::write(&metrics, lines[..lines.len() - 3].join("\n") + "\n").unwrap();
    let e = resume().unwrap_err().to_string();
    assert!(
        e.contains("metrics.csv") && e.contains("cannot resume"),
        "{e}"
    );
    // A cell that is not a number: the error names the line.
    let mut broken = lines.clone();
    let bad_row = broken[4].replacen(',', ",x", 1);
    broken[4] = &bad_row;
    std::fs::write(&metrics, broken.join("\n") + "\n").unwrap();
    let e = resume().unwrap_err().to_string();
    assert!(
        e.contains("metrics.csv:5") && e.contains("column timesteps"),
        "{e}"
    );
    // Missing.
    std::fs::remove_file(&metrics).unwrap();
    let e = resume().unwrap_err().to_string();
    assert!(e.contains("metrics.csv"), "{e}");
    // Restored, it resumes.
    std::fs::write(&metrics, &good).unwrap();
    assert_eq!(resume().unwrap().rows.len(), 12);
}

#[test]
fn bad_settings_and_files_are_errors() {
    let cfg = PpoConfig {
        batch_size: 0,
        ..point(100, 0)
    };
    assert!(matches!(
        train(&cfg, &scratch("bad"), false, |_| {}),
        Err(PpoError::Config { .. })
    ));
    let cfg = PpoConfig {
        env: "Nope-v0".into(),
        ..point(100, 0)
    };
    let e = train(&cfg, &scratch("bad2"), false, |_| {}).unwrap_err();
    assert!(e.to_string().contains("Nope-v0"), "{e}");
    assert!(matches!(
        ActorCritic::load(&scratch("missing")),
        Err(PpoError::Nn(_)) | Err(PpoError::BadPolicy { .. })
    ));
}

/// PPO on `Pitch-v0` (one pitch per episode, reward Eq 9) with a tiny budget: its mean
/// action earns more than random pitches on the same seeded targets.
#[test]
fn ppo_on_pitch_v0_improves_over_random_pitches() {
    let dir = scratch("pitch");
    let config = PpoConfig {
        n_steps: 32,
        total_timesteps: 8 * 4 * 32,
        seed: 4,
        ..Preset::Pitch.config()
    };
    let report = train(&config, &dir, false, |_| {}).unwrap();
    assert_eq!(report.timesteps, 1024);
    let ac = ActorCritic::load(&dir.join("policy")).unwrap();
    let mut env = praxis_env::make("Pitch-v0", &[]).unwrap();
    let trained = evaluate(&ac, env.as_mut(), 64, 500, |_| Ok(())).unwrap();
    let mut random = 0.0;
    for k in 0..64u64 {
        env.reset(Some(500 + k), &Default::default()).unwrap();
        env.action_space_mut().seed(k);
        let a = env.action_space_mut().sample();
        random += env.step(&a).unwrap().reward / 64.0;
    }
    assert!(
        trained.mean_return > random + 5.0,
        "trained {} vs random {random}",
        trained.mean_return
    );
}

/// A policy folder stands alone: copied out of its run, it loads by itself (its env from
/// `policy.toml`), and from its files only (no praxis) the mean action is recomputed as
/// `rl eval` computes it.
#[test]
fn a_policy_folder_is_enough_to_run_the_policy_elsewhere() {
    let dir = scratch("standalone");
    train(&point(800, 9), &dir, false, |_| {}).unwrap();
    let alone = scratch("standalone-copy");
    std::fs::create_dir_all(alone.join("actor")).unwrap();
    for f in [
        "actor/weights.safetensors",
        "actor/config.json",
        "log_std.txt",
        "policy.toml",
    ] {
        std::fs::copy(dir.join("policy").join(f), alone.join(f)).unwrap();
    }
    std::fs::create_dir_all(alone.join("critic")).unwrap();
    for f in [
        "critic/weights.safetensors",
        "critic/config.json",
        "obs_bounds.txt",
    ] {
        std::fs::copy(dir.join("policy").join(f), alone.join(f)).unwrap();
    }
    let (config, ac) = ActorCritic::load_run(&alone).unwrap();
    assert_eq!(config.env, "PointReach-v0");
    let meta: toml::Table = std::fs::read_to_string(alone.join("policy.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let floats = |k: &str| -> Vec<f64> {
        meta[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect()
    };
    let (lo, hi, alo, ahi) = (
        floats("obs_low"),
        floats("obs_high"),
        floats("action_low"),
        floats("action_high"),
    );
    let mut env = praxis_env::make("PointReach-v0", &[]).unwrap();
    let (obs, _) = env.reset(Some(3), &Default::default()).unwrap();
    let x: Vec<f64> = obs
        .iter()
        .enumerate()
        .map(|(i, &o)| {
            if lo[i].is_finite() && hi[i].is_finite() && hi[i] > lo[i] {
                (o - 0.5 * (lo[i] + hi[i])) / (0.5 * (hi[i] - lo[i]))
            } else {
                o
            }
        })
        .collect();
    let x = crate::forward_from_safetensors(&alone.join("actor/weights.safetensors"), x, f64::tanh);
    let mine: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(k, a)| a.clamp(alo[k], ahi[k]))
        .collect();
    let theirs = env
        .action_space()
        .clip(&ac.means(&ac.encode(&obs), &mut praxis_nn::Workspace::default()));
    for (a, b) in mine.iter().zip(&theirs) {
        assert!((a - b).abs() < 1e-5, "files {mine:?} vs policy {theirs:?}");
    }
}

/// Resume verifies the checkpoint against its manifest: weights from another save or a
/// bogus update count are refused; a kill between the checkpoint's two renames (only
/// `checkpoint.new/` left) still resumes, to the same updates as an uninterrupted run.
#[test]
fn resume_verifies_the_checkpoint() {
    let dir = scratch("verified");
    let other = scratch("other-save");
    train(&point(10 * 400, 3), &dir, false, |_| {}).unwrap();
    train(&point(10 * 400, 4), &other, false, |_| {}).unwrap();
    let ck = dir.join("checkpoint");
    let resume = || train(&point(11 * 400, 3), &dir, true, |_| {});
    let weights = ck.join("actor/weights.safetensors");
    let good = std::fs::read(&weights).unwrap();
    std::fs::copy(other.join("checkpoint/actor/weights.safetensors"), &weights).unwrap();
    let e = resume().unwrap_err().to_string();
    assert!(
        e.contains("actor/weights.safetensors") && e.contains("SHA-256"),
        "{e}"
    );
    std::fs::write(&weights, &good).unwrap();
    std::fs::write(ck.join("updates.txt"), "7\n").unwrap();
    let e = resume().unwrap_err().to_string();
    assert!(
        e.contains("updates.txt") && e.contains("cannot resume"),
        "{e}"
    );
    std::fs::write(ck.join("updates.txt"), "10\n").unwrap();
    std::fs::rename(&ck, dir.join("checkpoint.new")).unwrap();
    let resumed = resume().unwrap();
    let whole = train(
        &point(11 * 400, 3),
        &scratch("verified-whole"),
        false,
        |_| {},
    )
    .unwrap();
    assert_eq!(
        deterministic(&resumed.rows[10]),
        deterministic(&whole.rows[10])
    );
    assert!(ck.join("manifest.txt").is_file());
    assert!(!dir.join("checkpoint.new").exists());
}

/// A linear learning-rate schedule changes the updates (its rate falls to 0), and a run
/// stopped by `TrainControl` and resumed equals the uninterrupted one under it.
#[test]
fn a_scheduled_run_stops_and_resumes_to_the_uninterrupted_result() {
    use praxis_learn::TrainControl;
    use praxis_learn::ppo::train_with;
    use std::sync::atomic::{AtomicBool, Ordering};
    let config = PpoConfig {
        lr_schedule: praxis_nn::LrSchedule::Linear,
        ..point(6 * 400, 4)
    };
    let constant = train(&point(6 * 400, 4), &scratch("constant"), false, |_| {}).unwrap();
    let whole = train(&config, &scratch("linear"), false, |_| {}).unwrap();
    assert_eq!(
        deterministic(&whole.rows[0]),
        deterministic(&constant.rows[0])
    );
    assert_ne!(
        deterministic(&whole.rows[5]),
        deterministic(&constant.rows[5])
    );
    let dir = scratch("linear-stopped");
    let stop = AtomicBool::new(false);
    let control = TrainControl {
        mode: praxis_learn::RunMode::New,
        stop: Some(&stop),
    };
    let e = train_with(&config, &dir, control, |m| {
        if m.update == 2 {
            stop.store(true, Ordering::SeqCst);
        }
    })
    .unwrap_err();
    assert!(matches!(e, PpoError::Interrupted { .. }), "{e}");
    let status = std::fs::read_to_string(dir.join("status.txt")).unwrap();
    assert_eq!(status.trim(), "interrupted");
    let resumed = train(&config, &dir, true, |_| {}).unwrap();
    for u in 0..6 {
        assert_eq!(
            deterministic(&resumed.rows[u]),
            deterministic(&whole.rows[u]),
            "update {u}"
        );
    }
}
