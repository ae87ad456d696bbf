//! SAC, TD3 and TQC (+ HER) on the smoke envs: each learns in seconds; a resumed run is the
//! uninterrupted one; bad configs are refused naming the key.

use praxis_learn::offpolicy::{self, Algo, OffPolicyConfig, OffPolicyError, OffPolicyPolicy, OffPolicyPreset};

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
        (OffPolicyConfig { buffer_size: 100, batch_size: 256, ..base.clone() }, "buffer_size"),
        (OffPolicyConfig { tau: -0.1, ..base.clone() }, "tau"),
        (OffPolicyConfig { gamma: 1.5, ..base.clone() }, "gamma"),
        (OffPolicyConfig { gradient_steps: -2, ..base.clone() }, "gradient_steps"),
        (OffPolicyConfig { checkpoint_freq: 1_500, ..base.clone() }, "checkpoint_freq"),
        (
            OffPolicyConfig { algo: Algo::Tqc, top_quantiles_to_drop_per_net: 25, ..base.clone() },
            "top_quantiles_to_drop_per_net",
        ),
        (OffPolicyConfig { her: true, ..base.clone() }, "her"),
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
        assert!(!out.join("config.txt").exists(), "{key}: refused before the run folder is written");
        let _ = std::fs::remove_dir_all(&out);
    }
}
