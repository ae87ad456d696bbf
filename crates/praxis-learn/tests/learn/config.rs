//! Every learner's config goes through the one codec: written as `config.txt` (TOML),
//! read back to the same struct; `--set` pairs typed as TOML; bad keys and values are
//! refused naming them.

use praxis_learn::benchmark::BenchmarkConfig;
use praxis_learn::blackbox::{BlackboxConfig, OptimizerKind};
use praxis_learn::ik::supervised::{LossKind, Schedule, SupervisedConfig, SupervisedRun};
use praxis_learn::pitch::PitchConfig;
use praxis_learn::ppo::{PpoConfig, Preset};
use praxis_nn::Activation;
use praxis_report::config_codec::{from_text, read_file};
use praxis_report::{ReportError, RunDir, RunMode};

fn round_trip<T>(name: &str, config: &T) -> T
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default + PartialEq + std::fmt::Debug,
{
    let dir = std::env::temp_dir().join(format!("praxis-config-{name}-{}", std::process::id()));
    let run = RunDir::open(&dir, RunMode::New).unwrap();
    run.write_config(config).unwrap();
    let back: T = read_file(&run.file("config.txt")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    back
}

#[test]
fn every_learner_config_round_trips_through_config_txt() {
    for preset in Preset::ALL {
        let mut c = preset.config();
        c.target_kl = Some(0.02);
        c.seed = 7;
        assert_eq!(round_trip("ppo", &c), c, "{}", preset.as_str());
    }
    let c = BlackboxConfig {
        optimizer: OptimizerKind::Pso,
        dof: vec!["SHOULDER".into(), "WRIST".into()],
        budget_seconds: Some(12.5),
        population: Some(33),
        pso_inertia: 0.7,
        seed: 3,
        ..BlackboxConfig::default()
    };
    assert_eq!(round_trip("blackbox", &c), c);
    let c = SupervisedRun {
        dataset: "data/x.h5".into(),
        dof: vec!["SHOULDER".into()],
        training: SupervisedConfig {
            loss: LossKind::TaskSpace,
            schedule: Schedule::Cosine,
            activation: Activation::Relu,
            hidden: vec![64],
            budget_seconds: Some(3.0),
            ..SupervisedConfig::default()
        },
    };
    assert_eq!(round_trip("supervised", &c), c);
    let c = BenchmarkConfig::morphology(3).unwrap();
    assert_eq!(round_trip("morphology", &c), c);
    let c = PitchConfig {
        seed: 9,
        training_targets: vec![2, 4],
        baselines: false,
        ..PitchConfig::default()
    };
    assert_eq!(round_trip("pitch", &c), c);
}

#[test]
fn set_pairs_are_typed_as_toml_lists_or_strings() {
    use praxis_report::config_codec::overlay_pairs;
    let pairs = |items: &[&str]| items.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let c: PitchConfig = overlay_pairs(
        &PitchConfig::default(),
        &pairs(&["hidden=4,4", "training_targets=[1, 9]", "seed=7"]),
        "--set",
    )
    .unwrap();
    assert_eq!(
        (c.hidden, c.training_targets, c.seed),
        (vec![4, 4], vec![1, 9], 7)
    );
    let c: BlackboxConfig = overlay_pairs(
        &BlackboxConfig::default(),
        &pairs(&["optimizer=de", "dof=SHOULDER,ELBOW", "budget_seconds=60"]),
        "--set",
    )
    .unwrap();
    assert_eq!(c.optimizer, OptimizerKind::De);
    assert_eq!(c.dof, ["SHOULDER", "ELBOW"]);
    assert_eq!(c.budget_seconds, Some(60.0));
    let e = overlay_pairs(&PitchConfig::default(), &pairs(&["seed=many"]), "--set")
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set") && e.contains("seed"), "{e}");
    let e = overlay_pairs(&PitchConfig::default(), &pairs(&["seed"]), "--set")
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected KEY=VALUE"), "{e}");
}

#[test]
fn bad_keys_and_values_are_refused_naming_them() {
    let err = |r: Result<PpoConfig, ReportError>| r.unwrap_err().to_string();
    let e = err(from_text("seed = 1\nlearning_rat = 0.1\n", "c.toml"));
    assert!(e.contains("c.toml:2") && e.contains("learning_rat"), "{e}");
    let e = err(from_text("n_steps = \"many\"\n", "c.toml"));
    assert!(e.contains("c.toml") && e.contains("n_steps"), "{e}");
    // The `key = value` lines of configs older than TOML are refused, naming the line.
    let e = err(from_text("env = X\nn_steps = many\n", "old.txt"));
    assert!(e.contains("old.txt") && e.contains("line 1"), "{e}");
    let e = PitchConfig::parse("particles = 0\n", "p.txt")
        .unwrap_err()
        .to_string();
    assert!(e.contains("particles"), "{e}");
}
