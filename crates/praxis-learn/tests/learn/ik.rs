//! Supervised IK (thesis §3.1): training on generated datasets, the task-space loss,
//! save/load, dataset checks, determinism.

use std::path::PathBuf;

use praxis_data::{Dataset, GeneratorBuilder};
use praxis_learn::ik::supervised::{LossKind, Schedule, SupervisedConfig, train};
use praxis_learn::ik::{
    IkController, IkLearnError, OutputMap, evaluate, numeric_ik, sample_targets,
};
use praxis_nn::Activation;
use praxis_robot::bundled;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-learn-ik-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn dataset(dir: &std::path::Path, dof: &[&str], samples: u64, seed: u64) -> (Dataset, PathBuf) {
    let path = dir.join("data.h5");
    GeneratorBuilder::new(&bundled::panda())
        .dof(dof)
        .samples(samples)
        .seed(seed)
        .build()
        .unwrap()
        .run(&path, |_| {})
        .unwrap();
    (Dataset::read(&path).unwrap(), path)
}

fn quick(loss: LossKind, epochs: usize) -> SupervisedConfig {
    SupervisedConfig {
        loss,
        hidden: vec![64, 64],
        activation: Activation::Relu,
        schedule: Schedule::Cosine,
        learning_rate: 3e-3,
        batch: 128,
        epochs,
        eval_targets: 200,
        ..SupervisedConfig::default()
    }
}

/// The issue's core loop: generate a 2-DoF dataset, train the MLP, and reach the target
/// box's reachable targets within centimetres; the run folder holds every artefact and the
/// saved controller reproduces the trained one.
#[test]
fn a_two_dof_network_learns_ik_and_round_trips() {
    let dir = scratch("two-dof");
    let (data, path) = dataset(&dir, &["SHOULDER", "ELBOW"], 8000, 1);
    let model = bundled::panda();
    let out = dir.join("run");
    let mut epochs_seen = 0;
    let report = train(
        &quick(LossKind::Joint, 25),
        &model,
        &data,
        &path,
        &out,
        |_, _, _| epochs_seen += 1,
    )
    .unwrap();
    assert_eq!(epochs_seen, report.epochs);
    assert!(report.test_loss < 0.01, "test loss {}", report.test_loss);
    assert!(report.accuracy.mean_error < 0.03, "{}", report.accuracy);
    for f in [
        "config.txt",
        "metrics.csv",
        "loss.png",
        "error.png",
        "accuracy.txt",
        "model/weights.safetensors",
        "model/controller.txt",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let png = std::fs::read(out.join("loss.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let loaded = IkController::load(&model, &out.join("model")).unwrap();
    let targets = sample_targets(&loaded, 50, 9).unwrap();
    let acc = evaluate(&loaded, loaded.net.params(), &targets).unwrap();
    assert!(acc.mean_error < 0.04, "{acc}");
    // The saved controller is the trained one: on the targets the training run scored it
    // on, its accuracy is the report's, bit for bit.
    let config = quick(LossKind::Joint, 25);
    let scored = sample_targets(
        &loaded,
        config.eval_targets,
        config
            .seed
            .wrapping_add(praxis_learn::salts::HELD_OUT_TARGETS),
    )
    .unwrap();
    let again = evaluate(&loaded, loaded.net.params(), &scored).unwrap();
    assert_eq!(
        again.mean_error.to_bits(),
        report.accuracy.mean_error.to_bits()
    );
    assert_eq!(
        again.p95_error.to_bits(),
        report.accuracy.p95_error.to_bits()
    );
    assert_eq!(again.mse.to_bits(), report.accuracy.mse.to_bits());
    // controller.txt is TOML; the bare `key = value` lines of folders older than TOML are
    // refused, naming the file.
    let meta = out.join("model/controller.txt");
    let toml_text = std::fs::read_to_string(&meta).unwrap();
    assert!(toml_text.contains("robot = \"panda\""), "{toml_text}");
    let old = format!(
        "robot = panda\ndof = {}\noutput = linear: q = clamp(mid + half * y)\n",
        data.meta.dof_names.join(",")
    );
    std::fs::write(&meta, old).unwrap();
    let e = IkController::load(&model, &out.join("model"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("controller.txt"), "{e}");
    std::fs::write(&meta, toml_text).unwrap();
    // An untrained network of the same shape is far worse.
    let random = IkController::new(&model, &data.meta.dof_names, &[64, 64], 0).unwrap();
    let r = evaluate(&random, random.net.params(), &targets).unwrap();
    assert!(
        r.mean_error > 3.0 * acc.mean_error,
        "random {r} vs trained {acc}"
    );
}

/// With the base rotation added the dataset is one-to-many (two yaw branches per target):
/// the joint loss averages the branches, the task-space loss does not.
#[test]
fn task_space_loss_beats_the_joint_loss_when_dofs_overlap() {
    let dir = scratch("overlap");
    let (data, path) = dataset(&dir, &["SHOULDER_ROT", "SHOULDER", "ELBOW"], 8000, 2);
    let model = bundled::panda();
    let joint = train(
        &quick(LossKind::Joint, 40),
        &model,
        &data,
        &path,
        &dir.join("j"),
        |_, _, _| {},
    )
    .unwrap();
    let task = train(
        &quick(LossKind::TaskSpace, 40),
        &model,
        &data,
        &path,
        &dir.join("t"),
        |_, _, _| {},
    )
    .unwrap();
    assert!(
        task.accuracy.mean_error < 0.75 * joint.accuracy.mean_error,
        "task-space {} vs joint {}",
        task.accuracy,
        joint.accuracy
    );
}

#[test]
fn same_seed_same_training() {
    let dir = scratch("determinism");
    let (data, path) = dataset(&dir, &["SHOULDER", "ELBOW"], 2000, 3);
    let model = bundled::panda();
    let cfg = quick(LossKind::TaskSpace, 3);
    let a = train(&cfg, &model, &data, &path, &dir.join("a"), |_, _, _| {}).unwrap();
    let b = train(&cfg, &model, &data, &path, &dir.join("b"), |_, _, _| {}).unwrap();
    assert_eq!(a.train_loss, b.train_loss);
    assert_eq!(a.accuracy, b.accuracy);
    let wa = praxis_nn::Mlp::load(&dir.join("a/model")).unwrap();
    let wb = praxis_nn::Mlp::load(&dir.join("b/model")).unwrap();
    assert!(wa.params() == wb.params(), "the saved weights differ");
}

#[test]
fn a_dataset_of_another_robot_or_too_small_is_refused() {
    let dir = scratch("bad-dataset");
    let (mut data, path) = dataset(&dir, &["SHOULDER"], 50, 4);
    let model = bundled::panda();
    data.meta.robot = "pitcher".into();
    let e = train(
        &quick(LossKind::Joint, 1),
        &model,
        &data,
        &path,
        &dir.join("r"),
        |_, _, _| {},
    )
    .unwrap_err();
    assert!(matches!(e, IkLearnError::BadDataset { .. }), "{e}");
    assert!(e.to_string().contains("pitcher"));
    data.meta.robot = "panda".into();
    data.cartesian.truncate(1);
    data.joints.truncate(1);
    let e = train(
        &quick(LossKind::Joint, 1),
        &model,
        &data,
        &path,
        &dir.join("r"),
        |_, _, _| {},
    )
    .unwrap_err();
    assert!(matches!(e, IkLearnError::BadDataset { .. }), "{e}");
    let bad = SupervisedConfig {
        test_fraction: 1.5,
        ..quick(LossKind::Joint, 1)
    };
    let (data, path) = dataset(&dir, &["SHOULDER"], 50, 4);
    assert!(matches!(
        train(&bad, &model, &data, &path, &dir.join("r"), |_, _, _| {}),
        Err(IkLearnError::Config { .. })
    ));
}

#[test]
fn numeric_ik_baseline_is_sub_millimetre_on_reachable_targets() {
    let model = bundled::panda();
    let c = IkController::new(
        &model,
        &["SHOULDER".into(), "ELBOW".into(), "WRIST".into()],
        &[4],
        0,
    )
    .unwrap();
    let targets = sample_targets(&c, 40, 5).unwrap();
    let n = numeric_ik(&c, &targets, 0).unwrap();
    assert!(n.accuracy.mean_error < 1e-3, "{}", n.accuracy);
    assert!(n.ms_per_query > 0.0);
}

/// A saved IK model folder stands alone: from `weights.safetensors`, `config.json` and
/// `controller.txt` only (no praxis, no robot model), the joint values are recomputed as
/// the controller commands them, for both output maps and a continuous-free DoF set.
#[test]
fn a_model_folder_is_enough_to_run_the_network_elsewhere() {
    let model = praxis_robot::bundled::panda();
    let dof: Vec<String> = ["SHOULDER", "ELBOW", "WRIST"].map(String::from).to_vec();
    for (k, output) in [OutputMap::Linear, OutputMap::Tanh].into_iter().enumerate() {
        let c = IkController::new(&model, &dof, &[16, 8], k as u64)
            .unwrap()
            .with_input_box([-0.5, -0.6, 0.0], [0.7, 0.6, 1.1])
            .with_output(output);
        let dir = scratch(&format!("standalone-{k}"));
        c.save(&dir).unwrap();
        // The files alone.
        let meta: toml::Table = std::fs::read_to_string(dir.join("controller.txt"))
            .unwrap()
            .parse()
            .unwrap();
        let cfg: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("config.json")).unwrap())
                .unwrap();
        let nums = |key: &str| -> Vec<f64> {
            meta[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_float().unwrap())
                .collect()
        };
        let (low, high, lower, upper) = (
            nums("input_low"),
            nums("input_high"),
            nums("lower"),
            nums("upper"),
        );
        assert_eq!(meta["robot"].as_str(), Some("panda"));
        assert_eq!(meta["joints"].as_array().unwrap().len(), 3);
        let sigmoid = cfg["hidden_activation"] == "sigmoid";
        for t in [[0.3, -0.2, 0.4], [0.5, 0.1, 0.2], [-0.1, 0.4, 0.6]] {
            let x: Vec<f64> = (0..3)
                .map(|i| 2.0 * (t[i] - low[i]) / (high[i] - low[i]) - 1.0)
                .collect();
            let hidden: fn(f64) -> f64 = if sigmoid {
                |v| 1.0 / (1.0 + (-v).exp())
            } else {
                f64::tanh
            };
            let x = crate::forward_from_safetensors(&dir.join("weights.safetensors"), x, hidden);
            let q: Vec<f64> = x
                .iter()
                .enumerate()
                .map(|(k, &y)| {
                    let (mid, half) = (0.5 * (lower[k] + upper[k]), 0.5 * (upper[k] - lower[k]));
                    match meta["output"].as_str() {
                        Some("tanh") => mid + half * y.tanh(),
                        _ => (mid + half * y).clamp(lower[k], upper[k]),
                    }
                })
                .collect();
            let full = c.solve(t);
            let mine: Vec<f64> = c.mask().indices().iter().map(|&i| full[i]).collect();
            for (a, b) in q.iter().zip(&mine) {
                assert!(
                    (a - b).abs() < 1e-5,
                    "{output:?}: files {q:?} vs controller {mine:?}"
                );
            }
        }
    }
}

/// A controller of a URDF robot records the file and its SHA-256: the folder loads the
/// robot again by itself, and a URDF changed since training is refused.
#[test]
fn a_urdf_robot_model_folder_names_its_file_and_hash() {
    let dir = scratch("urdf-robot");
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("arm.urdf");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../praxis-robot/tests/fixtures/urdf_corpus/limit_without_velocity.urdf"
    ))
    .unwrap()
    .replace(
        r#"<limit lower="-1" upper="1"/>"#,
        r#"<limit lower="-1" upper="1" effort="5" velocity="1"/>"#,
    );
    std::fs::write(&urdf, &text).unwrap();
    let model = praxis_robot::RobotModel::from_urdf_file(&urdf).unwrap();
    let c = IkController::new(&model, &["j1".to_owned()], &[4], 0).unwrap();
    c.save(&dir.join("model")).unwrap();
    let meta = std::fs::read_to_string(dir.join("model/controller.txt")).unwrap();
    assert!(
        meta.contains("urdf_sha256 = \"") && meta.contains("arm.urdf"),
        "{meta}"
    );
    let back =
        IkController::load_run(&dir.join("model"), &praxis_robot::RobotLoader::new()).unwrap();
    assert_eq!(back.solve([0.1, 0.0, 0.3]), c.solve([0.1, 0.0, 0.3]));
    std::fs::write(&urdf, text.replace("0.1", "0.2")).unwrap();
    let e = IkController::load_run(&dir.join("model"), &praxis_robot::RobotLoader::new())
        .unwrap_err()
        .to_string();
    assert!(e.contains("has changed since the model was trained"), "{e}");
}

/// a supervised run stopped by its flag writes a checkpoint and says so
/// (`Interrupted`, status `interrupted`); resumed, it ends with exactly the uninterrupted
/// run's network and per-epoch losses. Both losses with a warm-up switch and plateau decay
/// in between, and a checkpoint that does not match its manifest is refused.
#[test]
fn an_interrupted_supervised_run_resumes_to_the_uninterrupted_result() {
    use praxis_learn::ik::supervised::{TrainControl, train_with};
    use std::sync::atomic::{AtomicBool, Ordering};
    let dir = scratch("resume");
    let (data, path) = dataset(&dir, &["SHOULDER", "ELBOW"], 3000, 4);
    let model = bundled::panda();
    let config = SupervisedConfig {
        warmup_epochs: 10,
        schedule: Schedule::Plateau,
        plateau_epochs: 3,
        plateau_delta: 1e-4,
        min_learning_rate: 1e-30,
        ..quick(LossKind::TaskSpace, 40)
    };
    let whole = dir.join("whole");
    train(&config, &model, &data, &path, &whole, |_, _, _| {}).unwrap();
    let out = dir.join("stopped");
    let stop = AtomicBool::new(false);
    let control = TrainControl {
        mode: praxis_learn::RunMode::New,
        stop: Some(&stop),
    };
    let e = train_with(
        &config,
        &model,
        &data,
        (&path, &out),
        control,
        |epoch, _, _| {
            if epoch == 26 {
                stop.store(true, Ordering::SeqCst);
            }
        },
    )
    .unwrap_err();
    assert!(matches!(e, IkLearnError::Interrupted { .. }), "{e}");
    assert_eq!(
        std::fs::read_to_string(out.join("status.txt"))
            .unwrap()
            .trim(),
        "interrupted"
    );
    // A tampered checkpoint is refused.
    let state = out.join("checkpoint/state.toml");
    let good = std::fs::read_to_string(&state).unwrap();
    std::fs::write(&state, good.replace("epoch = 27", "epoch = 20")).unwrap();
    let resume = TrainControl {
        mode: praxis_learn::RunMode::Resume,
        stop: None,
    };
    let e = train_with(&config, &model, &data, (&path, &out), resume, |_, _, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("state.toml") && e.contains("SHA-256"), "{e}");
    std::fs::write(&state, good).unwrap();
    train_with(&config, &model, &data, (&path, &out), resume, |_, _, _| {}).unwrap();
    assert_eq!(
        std::fs::read(whole.join("model/weights.safetensors")).unwrap(),
        std::fs::read(out.join("model/weights.safetensors")).unwrap(),
        "the resumed network differs"
    );
    let losses = |run: &std::path::Path| -> Vec<String> {
        praxis_report::read_records::<praxis_learn::ik::supervised::EpochMetrics>(
            &run.join("metrics.csv"),
        )
        .unwrap()
        .iter()
        .map(|r| {
            format!(
                "{} {} {} {}",
                r.epoch, r.learning_rate, r.train_loss, r.test_loss
            )
        })
        .collect()
    };
    assert_eq!(losses(&whole), losses(&out));
    assert_eq!(
        std::fs::read_to_string(out.join("status.txt"))
            .unwrap()
            .trim(),
        "complete"
    );
}

/// cognition learning on the arm with a tiny budget: System 1 alone ends up
/// reaching every training target (the loop's goal), beats the untrained network on
/// held-out targets by far, every reach is counted, and the run folder has every file.
#[test]
fn cognition_learning_on_the_arm_reaches_its_training_targets() {
    use praxis_learn::ik::cognition::{CognitionPoint, ReachCognitionConfig, train};
    let dir = scratch("cognition");
    let config = ReachCognitionConfig {
        targets: 12,
        eval_targets: 100,
        accept_distance: 0.02,
        hidden: vec![32, 32],
        retrain_epochs: 60,
        final_epochs: 200,
        target_error: 0.2,
        seed: 3,
        ..ReachCognitionConfig::default()
    };
    let (r, last) = cognition_run(&config, &dir);
    assert!(r.completed, "{}", r.text());
    assert_eq!(last, r.reaches, "progress counts every reach");
    assert!(r.reaches > 12, "System 2 ran: {}", r.text());
    assert!(r.episodes > 0 && r.samples >= 12, "{}", r.text());
    assert!(
        r.trained.mean_error < 0.2 * r.untrained.mean_error,
        "{}",
        r.text()
    );
    for f in [
        "config.txt",
        "curve.csv",
        "error_vs_reaches.svg",
        "accuracy.txt",
        "model/weights.safetensors",
        "random_data_model/weights.safetensors",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let curve: Vec<CognitionPoint> = praxis_report::read_records(&dir.join("curve.csv")).unwrap();
    // The untrained network, one point per retrain (= System 2 episode), the final fit.
    assert_eq!(curve.len(), r.episodes + 2);
    assert!(curve.windows(2).all(|w| w[1].reaches >= w[0].reaches));
    assert_eq!(curve.last().unwrap().reaches, r.reaches);
    // The reaches before System 1 alone first met the accuracy level, read off the curve.
    let first = curve
        .iter()
        .find(|p| p.mean_error_mm <= 200.0)
        .map(|p| p.reaches);
    assert!(
        first.is_some() && first == r.reaches_to_target,
        "{}",
        r.text()
    );
    // The same seed gives the same run.
    let again = train(
        &config,
        &bundled::panda(),
        &scratch("cognition-again"),
        praxis_learn::RunMode::New,
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(
        (again.reaches, again.trained.mean_error),
        (r.reaches, r.trained.mean_error)
    );
    assert!(r.random_data.is_some(), "{}", r.text());
    // Numeric IK as System 2 (one reach per episode) completes the same targets with
    // fewer reaches than the swarm; this run skips the random-data baseline.
    let numeric_config = ReachCognitionConfig {
        system2: praxis_learn::ik::cognition::System2Kind::Numeric,
        random_baseline: false,
        ..config.clone()
    };
    let numeric_dir = scratch("cognition-numeric");
    let numeric = train(
        &numeric_config,
        &bundled::panda(),
        &numeric_dir,
        praxis_learn::RunMode::New,
        &mut |_| {},
    )
    .unwrap();
    assert!(numeric.random_data.is_none());
    assert!(!numeric_dir.join("random_data_model").exists());
    assert!(numeric.text().contains("not trained"), "{}", numeric.text());
    assert!(numeric.completed, "{}", numeric.text());
    assert!(numeric.episodes > 0, "{}", numeric.text());
    assert!(
        numeric.reaches <= 12 * numeric.rounds as u64 + numeric.episodes as u64,
        "one reach per System 1 proposal and per numeric episode: {}",
        numeric.text()
    );
    assert!(
        numeric.reaches < r.reaches,
        "{} vs {}",
        numeric.text(),
        r.text()
    );
    assert!(numeric.trained.mean_error < 0.2 * numeric.untrained.mean_error);
    // Bad settings name the field.
    let bad = ReachCognitionConfig {
        accept_distance: -1.0,
        ..config
    };
    let e = cognition_error(&bad, "cognition-bad");
    assert!(e.contains("accept_distance"), "{e}");
}

/// Cognition learning on all seven joints with System 1 in task space, on a small budget:
/// the loop (System 1's reaches, System 2's corrections, the retrains) improves System 1
/// over its start (the network after the pretraining through FK, before any reach) on
/// held-out targets within a few thousand reaches; every reach is counted, the model
/// knowledge is named, and a pretraining without the task-space loss is refused.
#[test]
fn cognition_on_seven_joints_improves_over_system_1s_start() {
    use praxis_learn::ik::cognition::{CognitionPoint, ReachCognitionConfig, System2Kind};
    let dir = scratch("cognition-7dof");
    let seven: Vec<String> = bundled::PANDA_ARM.iter().map(|s| s.to_string()).collect();
    let config = ReachCognitionConfig {
        dof: seven,
        hidden: vec![64, 64],
        targets: 400,
        eval_targets: 100,
        pretrain_epochs: 15,
        retrain_every: 40,
        retrain_epochs: 5,
        final_epochs: 40,
        max_rounds: 2,
        system2: System2Kind::Numeric,
        random_baseline: false,
        seed: 5,
        ..ReachCognitionConfig::task_space()
    };
    let (r, last) = cognition_run(&config, &dir);
    let curve: Vec<CognitionPoint> = praxis_report::read_records(&dir.join("curve.csv")).unwrap();
    // The untrained network, then System 1's start: pretrained through FK, no reach spent.
    let start = &curve[1];
    assert_eq!((start.reaches, start.samples), (0, 0));
    assert!(start.mean_error_mm < curve[0].mean_error_mm, "{curve:?}");
    assert!(
        1e3 * r.trained.mean_error < 0.8 * start.mean_error_mm,
        "start {:.1} mm, after the loop {}",
        start.mean_error_mm,
        r.text()
    );
    assert!(r.reaches <= 3_000, "{}", r.text());
    assert_eq!(last, r.reaches, "progress counts every reach");
    assert!(r.episodes > 0 && r.samples > 0, "{}", r.text());
    assert!(
        r.reaches <= 400 * r.rounds as u64 + r.episodes as u64,
        "one reach per proposal and per numeric episode: {}",
        r.text()
    );
    assert!(r.text().contains("FK and its Jacobian"), "{}", r.text());
    let bad = ReachCognitionConfig {
        system1_loss: LossKind::Joint,
        ..config
    };
    let e = cognition_error(&bad, "cognition-7dof-bad");
    assert!(e.contains("pretrain_epochs"), "{e}");
}

/// A cognition run on the arm into `dir`, and the last reach count its progress was told.
fn cognition_run(
    config: &praxis_learn::ik::cognition::ReachCognitionConfig,
    dir: &std::path::Path,
) -> (praxis_learn::ik::cognition::ReachCognitionReport, u64) {
    let mut last = 0;
    let r = praxis_learn::ik::cognition::train(
        config,
        &bundled::panda(),
        dir,
        praxis_learn::RunMode::New,
        &mut |n| last = n,
    )
    .unwrap();
    (r, last)
}

/// The error of a cognition run on the arm that must fail, in words.
fn cognition_error(
    config: &praxis_learn::ik::cognition::ReachCognitionConfig,
    name: &str,
) -> String {
    praxis_learn::ik::cognition::train(
        config,
        &bundled::panda(),
        &scratch(name),
        praxis_learn::RunMode::New,
        &mut |_| {},
    )
    .unwrap_err()
    .to_string()
}

/// The report says what ended a run: all its epochs, or the learning-rate floor.
#[test]
fn a_supervised_run_says_what_ended_it() {
    let dir = scratch("ended-by");
    let (data, path) = dataset(&dir, &["SHOULDER"], 1000, 4);
    let model = bundled::panda();
    let full = quick(LossKind::Joint, 3);
    let r = train(&full, &model, &data, &path, &dir.join("full"), |_, _, _| {}).unwrap();
    assert_eq!((r.epochs, r.ended_by.as_str()), (3, "epochs"));
    // A floor above the starting learning rate: the first epoch ends it.
    let floor = SupervisedConfig {
        min_learning_rate: 1e3,
        ..quick(LossKind::Joint, 3)
    };
    let r = train(
        &floor,
        &model,
        &data,
        &path,
        &dir.join("floor"),
        |_, _, _| {},
    )
    .unwrap();
    assert_eq!((r.epochs, r.ended_by.as_str()), (1, "min_learning_rate"));
    let text = std::fs::read_to_string(dir.join("floor/accuracy.txt")).unwrap();
    assert!(text.contains("ended_by = min_learning_rate"), "{text}");
}
