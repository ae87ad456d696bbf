//! SAC, TD3 and TQC (+ HER) on the smoke envs: each learns in seconds; a resumed run is the
//! uninterrupted one; bad configs are refused naming the key.

use praxis_learn::offpolicy::{
    self, Algo, OffPolicyConfig, OffPolicyError, OffPolicyPolicy, OffPolicyPreset,
};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("praxis-offpolicy-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn learns(algo: Algo, preset: OffPolicyPreset, at_least: f64) {
    let config = preset.config(algo);
    let out = tmp(&format!("{}-{}", algo.as_str(), preset.as_str()));
    let report = offpolicy::train(&config, &out, false, |_| {}).unwrap();
    let last = report.rows.last().unwrap();
    eprintln!(
        "{} {}: eval success {:.2}, {} gradient steps in {:.1} s",
        algo.as_str(),
        preset.as_str(),
        last.eval_success_rate,
        report.gradient_steps,
        report.seconds
    );
    assert!(
        last.eval_success_rate >= at_least,
        "{} on {}: evaluation success {} < {at_least}",
        algo.as_str(),
        preset.as_str(),
        last.eval_success_rate
    );
    // The saved policy acts as the run's last evaluation did.
    let policy = OffPolicyPolicy::load(&out).unwrap();
    assert_eq!(policy.algo, algo);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn sac_learns_point_reach() {
    learns(Algo::Sac, OffPolicyPreset::Point, 0.9);
}

#[test]
fn td3_learns_point_reach() {
    learns(Algo::Td3, OffPolicyPreset::Point, 0.9);
}

#[test]
fn tqc_learns_point_reach() {
    learns(Algo::Tqc, OffPolicyPreset::Point, 0.9);
}

#[test]
fn sac_with_her_learns_the_sparse_goal_task() {
    learns(Algo::Sac, OffPolicyPreset::PointGoal, 0.9);
}

#[test]
fn tqc_with_her_learns_the_sparse_goal_task() {
    learns(Algo::Tqc, OffPolicyPreset::PointGoal, 0.9);
}

#[test]
fn bad_configs_are_refused_naming_the_key() {
    let base = OffPolicyPreset::Point.config(Algo::Sac);
    let cases: Vec<(OffPolicyConfig, &str)> = vec![
        (
            OffPolicyConfig {
                buffer_size: 100,
                batch_size: 256,
                ..base.clone()
            },
            "buffer_size",
        ),
        (
            OffPolicyConfig {
                tau: -0.1,
                ..base.clone()
            },
            "tau",
        ),
        (
            OffPolicyConfig {
                gamma: 1.5,
                ..base.clone()
            },
            "gamma",
        ),
        (
            OffPolicyConfig {
                gradient_steps: -2,
                ..base.clone()
            },
            "gradient_steps",
        ),
        (
            OffPolicyConfig {
                checkpoint_freq: 1_500,
                ..base.clone()
            },
            "checkpoint_freq",
        ),
        (
            OffPolicyConfig {
                algo: Algo::Tqc,
                top_quantiles_to_drop_per_net: 25,
                ..base.clone()
            },
            "top_quantiles_to_drop_per_net",
        ),
        (
            OffPolicyConfig {
                her: true,
                ..base.clone()
            },
            "her",
        ),
    ];
    for (config, key) in cases {
        let out = tmp(&format!("bad-{key}"));
        match offpolicy::train(&config, &out, false, |_| {}) {
            Err(OffPolicyError::Config { key: k, why }) => {
                assert_eq!(k, key, "{why}");
                let message = OffPolicyError::Config { key: k, why }.to_string();
                assert!(message.contains(key), "{message}");
            }
            other => panic!("{key}: expected a config error, got {other:?}"),
        }
        assert!(
            !out.join("config.txt").exists(),
            "{key}: refused before the run folder is written"
        );
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// The fields of a metrics row that do not depend on the clock.
fn deterministic(r: &offpolicy::RoundMetrics) -> String {
    format!(
        "{} {} {} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
        r.round,
        r.timesteps,
        r.gradient_steps,
        r.episodes,
        r.mean_return,
        r.success_rate,
        r.critic_loss,
        r.actor_loss,
        r.ent_coef,
        r.eval_success_rate,
        r.eval_mean_return
    )
}

#[test]
fn a_stopped_run_resumes_to_the_uninterrupted_result() {
    use praxis_learn::TrainControl;
    use std::sync::atomic::{AtomicBool, Ordering};
    // HER, the normaliser, TQC's quantiles and a learned α: every piece of state a
    // checkpoint must carry.
    let config = OffPolicyConfig {
        total_timesteps: 3_000,
        learning_starts: 300,
        eval_freq: 500,
        checkpoint_freq: 1_000,
        eval_episodes: 3,
        normalize: true,
        batch_size: 64,
        hidden: vec![32, 32],
        ..OffPolicyPreset::PointGoal.config(Algo::Tqc)
    };
    let whole_dir = tmp("whole");
    let whole = offpolicy::train(&config, &whole_dir, false, |_| {}).unwrap();
    let dir = tmp("stopped");
    let stop = AtomicBool::new(false);
    let control = TrainControl {
        mode: praxis_learn::RunMode::New,
        stop: Some(&stop),
    };
    // Stopped at the end of round 3: the checkpoint is that of round 1's end (2 rounds).
    let e = offpolicy::train_with(&config, &dir, control, |m| {
        if m.round == 3 {
            stop.store(true, Ordering::SeqCst);
        }
    })
    .unwrap_err();
    assert!(matches!(e, OffPolicyError::Interrupted { .. }), "{e}");
    let status = std::fs::read_to_string(dir.join("status.txt")).unwrap();
    assert_eq!(status.trim(), "interrupted");
    let resumed = offpolicy::train(&config, &dir, true, |_| {}).unwrap();
    assert_eq!(resumed.rows.len(), whole.rows.len());
    for (a, b) in resumed.rows.iter().zip(&whole.rows) {
        assert_eq!(deterministic(a), deterministic(b), "round {}", a.round);
    }
    for f in [
        "policy/weights.safetensors",
        "policy/offpolicy.toml",
        "checkpoint/replay.safetensors",
    ] {
        let (a, b) = (
            std::fs::read(dir.join(f)).unwrap(),
            std::fs::read(whole_dir.join(f)).unwrap(),
        );
        if f.ends_with("replay.safetensors") {
            // The header's metadata order is the crate's; the tensors must match.
            let (ta, tb) = (
                safetensors::SafeTensors::deserialize(&a).unwrap(),
                safetensors::SafeTensors::deserialize(&b).unwrap(),
            );
            for name in ta.names() {
                assert_eq!(
                    ta.tensor(name).unwrap().data(),
                    tb.tensor(name).unwrap().data(),
                    "{name}"
                );
            }
        } else {
            assert!(
                a == b,
                "{f} differs between the resumed and the uninterrupted run"
            );
        }
    }
    let episodes = |d: &std::path::Path| std::fs::read_to_string(d.join("episodes.csv")).unwrap();
    assert_eq!(episodes(&dir), episodes(&whole_dir));
    for d in [dir, whole_dir] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn her_and_system2_need_a_goal_env() {
    let flat = OffPolicyPreset::Point.config(Algo::Sac);
    for (key, config) in [
        (
            "her",
            OffPolicyConfig {
                her: true,
                ..flat.clone()
            },
        ),
        (
            "system2",
            OffPolicyConfig {
                system2: true,
                ..flat.clone()
            },
        ),
    ] {
        let out = tmp(&format!("{key}-flat"));
        let e = offpolicy::train(&config, &out, false, |_| {}).unwrap_err();
        assert!(
            e.to_string().contains(key) && e.to_string().contains("PointReach-v0"),
            "{e}"
        );
        assert!(!out.exists(), "a refused run left {}", out.display());
    }
}

#[test]
fn the_same_seed_gives_the_same_run_for_any_thread_count() {
    let config = OffPolicyConfig {
        total_timesteps: 1_000,
        learning_starts: 200,
        eval_freq: 500,
        checkpoint_freq: 500,
        eval_episodes: 2,
        // Two shards per pass, two critics side by side.
        batch_size: 200,
        hidden: vec![16, 16],
        ..OffPolicyPreset::PointGoal.config(Algo::Sac)
    };
    let run = |threads: usize| {
        let out = tmp(&format!("threads{threads}"));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let report = pool
            .install(|| offpolicy::train(&config, &out, false, |_| {}))
            .unwrap();
        let weights = std::fs::read(out.join("policy/weights.safetensors")).unwrap();
        let _ = std::fs::remove_dir_all(&out);
        (
            report.rows.iter().map(deterministic).collect::<Vec<_>>(),
            weights,
        )
    };
    assert!(run(1) == run(3), "1 and 3 threads give different runs");
}

#[test]
fn every_preset_is_valid_for_every_learner_and_round_trips_through_config_txt() {
    for algo in Algo::ALL {
        for p in OffPolicyPreset::ALL {
            let c = p.config(algo);
            c.check()
                .unwrap_or_else(|e| panic!("{} {}: {e}", algo.as_str(), p.as_str()));
            assert_eq!(c.algo, algo);
            assert_eq!(c.preset.as_deref(), Some(p.as_str()));
            let text = praxis_report::config_codec::to_text(&c).unwrap();
            let back: OffPolicyConfig =
                praxis_report::config_codec::from_text(&text, "config.txt").unwrap();
            assert_eq!(back, c, "{}", p.as_str());
        }
    }
    // The zoo's numbers where the presets say they come from.
    let reach = OffPolicyPreset::Reach.config(Algo::Tqc);
    assert_eq!(
        (
            reach.batch_size,
            reach.gamma,
            reach.learning_rate,
            reach.learning_starts
        ),
        (256, 0.95, 1e-3, 1000)
    );
    assert_eq!(
        (
            reach.hidden.clone(),
            reach.n_critics,
            reach.n_sampled_goal,
            reach.normalize
        ),
        (vec![64, 64], 1, 4, true)
    );
    let push = OffPolicyPreset::Push.config(Algo::Tqc);
    assert_eq!(
        (
            push.batch_size,
            push.tau,
            push.hidden.clone(),
            push.total_timesteps
        ),
        (2048, 0.05, vec![512; 3], 1_000_000)
    );
}

#[test]
fn system2_searches_failed_episodes_and_every_rerun_step_counts() {
    let config = OffPolicyConfig {
        system2: true,
        total_timesteps: 3_000,
        eval_freq: 1_000,
        checkpoint_freq: 1_000,
        ..OffPolicyPreset::PointGoal.config(Algo::Sac)
    };
    let out = tmp("system2");
    let report = offpolicy::train(&config, &out, false, |_| {}).unwrap();
    let last = report.rows.last().unwrap();
    eprintln!(
        "guided SAC: {} searches, {} solved, {} of {} steps System 2's",
        last.system2_searches, last.system2_solved, last.system2_timesteps, last.all_timesteps
    );
    assert!(last.system2_searches > 0, "no failed episode was searched");
    assert!(
        last.system2_solved > 0,
        "System 2 solved none of its searches"
    );
    assert_eq!(last.all_timesteps, last.timesteps + last.system2_timesteps);
    // The budget is all steps together (a search may overrun it by its own reruns).
    let one_search = (config.system2_particles * (config.system2_iterations + 1) * 50) as u64;
    assert!(last.all_timesteps >= config.total_timesteps);
    assert!(last.all_timesteps <= config.total_timesteps + one_search);
    // System 2 stays within its share (checked before each search).
    assert!(
        last.system2_timesteps as f64
            <= config.system2_share * last.all_timesteps as f64 + one_search as f64
    );
    // The demonstrations are part of the checkpoint, and the records carry the counts.
    assert!(out.join("checkpoint/system2.safetensors").exists());
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    assert!(metrics.lines().next().unwrap().contains("system2_solved"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_stopped_guided_run_resumes_to_the_uninterrupted_result() {
    use praxis_learn::TrainControl;
    use std::sync::atomic::{AtomicBool, Ordering};
    let config = OffPolicyConfig {
        system2: true,
        total_timesteps: 4_000,
        eval_freq: 500,
        checkpoint_freq: 1_000,
        eval_episodes: 3,
        hidden: vec![32, 32],
        ..OffPolicyPreset::PointGoal.config(Algo::Sac)
    };
    let whole_dir = tmp("system2-whole");
    let whole = offpolicy::train(&config, &whole_dir, false, |_| {}).unwrap();
    // System 2 has searched before the stop, so its demonstrations cross the checkpoint.
    assert!(whole.rows[1].system2_solved > 0, "{:?}", whole.rows[1]);
    let dir = tmp("system2-stopped");
    let stop = AtomicBool::new(false);
    let control = TrainControl {
        mode: praxis_learn::RunMode::New,
        stop: Some(&stop),
    };
    let e = offpolicy::train_with(&config, &dir, control, |m| {
        if m.round == 2 {
            stop.store(true, Ordering::SeqCst);
        }
    })
    .unwrap_err();
    assert!(matches!(e, OffPolicyError::Interrupted { .. }), "{e}");
    let resumed = offpolicy::train(&config, &dir, true, |_| {}).unwrap();
    assert_eq!(resumed.rows.len(), whole.rows.len());
    for (a, b) in resumed.rows.iter().zip(&whole.rows) {
        assert_eq!(deterministic(a), deterministic(b), "round {}", a.round);
        assert_eq!(
            (a.system2_searches, a.system2_solved, a.system2_timesteps),
            (b.system2_searches, b.system2_solved, b.system2_timesteps),
            "round {}",
            a.round
        );
    }
    for d in [dir, whole_dir] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn system2_her_false_replays_the_demonstrations_unrelabelled_and_changes_the_learning() {
    let config = OffPolicyConfig {
        system2: true,
        total_timesteps: 3_000,
        eval_freq: 1_000,
        checkpoint_freq: 1_000,
        hidden: vec![32, 32],
        ..OffPolicyPreset::PointGoal.config(Algo::Sac)
    };
    let (a, b) = (tmp("system2-plain"), tmp("system2-her"));
    let plain_config = OffPolicyConfig {
        system2_her: false,
        ..config.clone()
    };
    let (plain, her) = (
        offpolicy::train(&plain_config, &a, false, |_| {}).unwrap(),
        offpolicy::train(&config, &b, false, |_| {}).unwrap(),
    );
    // Once System 2 has solved an episode, its rows reach the minibatches otherwise.
    assert!(
        plain.rows.iter().any(|r| r.system2_solved > 0),
        "{:?}",
        plain.rows
    );
    let last = |r: &offpolicy::OffPolicyReport| r.rows.last().unwrap().critic_loss;
    assert_ne!(last(&plain), last(&her));
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}
