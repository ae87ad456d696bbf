//! Black-box IK: the loss against a direct computation, parameter counts, determinism
//! across thread counts, save/load, and that training beats random weights.

use praxis_learn::blackbox::{
    BlackboxConfig, IkController, IkObjective, OptimizerKind, sample_targets, train,
};
use praxis_optim::Objective;
use praxis_robot::{CollisionChecker, KinematicTree, RobotLoader, bundled};

fn dof(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

#[test]
fn parameter_counts_of_the_thesis_network() {
    let panda = bundled::panda();
    for (names, n) in [
        (dof(&["SHOULDER"]), 34_049),
        (dof(&["SHOULDER", "ELBOW"]), 34_178),
        (dof(&["SHOULDER", "ELBOW", "WRIST"]), 34_307),
        (dof(&bundled::PANDA_ARM), 34_823),
    ] {
        let c = IkController::new(&panda, &names, &[256, 128], 0).unwrap();
        assert_eq!(c.net.num_params(), n, "{names:?}");
    }
}

/// The objective's loss of a fixed network equals FK + collision check done by hand.
#[test]
fn loss_of_a_fixed_network_equals_a_direct_computation() {
    let panda = bundled::panda();
    let controller = IkController::new(&panda, &dof(&["SHOULDER", "ELBOW"]), &[16, 8], 5).unwrap();
    let targets = sample_targets(&controller, 25, 9).unwrap();
    let objective = IkObjective::new(controller.clone(), 0.7).unwrap();
    objective.set_targets(targets.clone());
    let x: Vec<f64> = controller.net.params().iter().map(|&v| v as f64).collect();
    let loss = objective.evaluate(&x);
    let kin = KinematicTree::new(&panda);
    let checker = CollisionChecker::new(&panda).unwrap();
    let mut frames = kin.frames_buffer();
    let mut direct = 0.0;
    for t in &targets {
        let q = controller.solve(*t);
        assert!(
            panda.check_joint_vector(&q, true).is_ok(),
            "outputs stay within the limits"
        );
        let p = kin
            .forward_link(&q, panda.end_effector(), &mut frames)
            .unwrap()
            .translation;
        direct += if checker.check(&q).unwrap().is_free() {
            ((p.x - t[0]).powi(2) + (p.y - t[1]).powi(2) + (p.z - t[2]).powi(2)).sqrt()
        } else {
            0.7
        };
    }
    direct /= targets.len() as f64;
    // The objective runs the network on the whole batch, `solve` on one target (praxis-nn's
    // small-batch path): the same f32 network, summed in another order (< 1 µm apart).
    assert!((loss - direct).abs() < 1e-6, "{loss} vs {direct}");
}

fn tiny(optimizer: OptimizerKind, seed: u64) -> BlackboxConfig {
    BlackboxConfig {
        optimizer,
        dof: dof(&["SHOULDER"]),
        hidden: vec![16],
        episodes: 300,
        es_pairs: 16,
        es_sigma: 0.05,
        es_learning_rate: 0.05,
        population: Some(20),
        eval_targets: 200,
        seed,
        ..Default::default()
    }
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("praxis-blackbox-{name}-{}", std::process::id()))
}

#[test]
fn training_beats_random_weights_and_writes_the_run_folder() {
    for kind in [OptimizerKind::Es, OptimizerKind::De, OptimizerKind::Pso] {
        let out = temp(kind.as_str());
        let report = train(&tiny(kind, 1), &RobotLoader::new(), &out, |_, _, _| {}).unwrap();
        assert_eq!(report.generations, 300);
        assert!(
            report.trained.mean_error < 0.6 * report.random.mean_error,
            "{}: trained {} vs random {}",
            kind.as_str(),
            report.trained,
            report.random
        );
        for f in [
            "config.txt",
            "metrics.csv",
            "loss_vs_evaluations.svg",
            "loss_vs_seconds.svg",
            "accuracy.txt",
            "model/weights.safetensors",
            "model/controller.txt",
        ] {
            assert!(out.join(f).is_file(), "{}: {f}", kind.as_str());
        }
        let csv = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
        assert_eq!(csv.lines().count(), 301);
        // The saved controller reproduces the reported accuracy.
        let panda = bundled::panda();
        let c = IkController::load(&panda, &out.join("model")).unwrap();
        let targets = sample_targets(
            &c,
            200,
            1u64.wrapping_add(praxis_learn::salts::HELD_OUT_TARGETS),
        )
        .unwrap();
        let acc = praxis_learn::blackbox::evaluate(&c, c.net.params(), &targets).unwrap();
        assert!((acc.mean_error - report.trained.mean_error).abs() < 1e-9);
    }
}

#[test]
fn training_is_deterministic_across_thread_counts() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let out = temp(&format!("det{threads}"));
        let mut cfg = tiny(OptimizerKind::Es, 3);
        cfg.episodes = 30;
        let r = pool.install(|| train(&cfg, &RobotLoader::new(), &out, |_, _, _| {}).unwrap());
        let csv = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
        let losses: Vec<String> = csv
            .lines()
            .map(|l| l.split(',').skip(3).collect::<Vec<_>>().join(","))
            .collect();
        (r.trained, losses)
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn bad_inputs_are_errors() {
    let panda = bundled::panda();
    assert!(IkController::new(&panda, &dof(&["KNEE"]), &[8], 0).is_err());
    assert!(IkController::new(&panda, &dof(&["SHOULDER"]), &[8, 0], 0).is_err());
    let mut cfg = tiny(OptimizerKind::Es, 0);
    cfg.episodes = 0;
    assert!(train(&cfg, &RobotLoader::new(), &temp("bad"), |_, _, _| {}).is_err());
    assert!(IkController::load(&panda, &temp("nowhere")).is_err());
}

/// a black-box run stopped by its flag writes a checkpoint (optimiser, target
/// stream, histories) and says so; resumed, it ends with exactly the uninterrupted run's
/// network and per-generation losses, for each optimiser. A checkpoint of another
/// optimiser's run is refused.
#[test]
fn an_interrupted_blackbox_run_resumes_to_the_uninterrupted_result() {
    use praxis_learn::TrainControl;
    use praxis_learn::blackbox::{GenerationMetrics, train_with};
    use std::sync::atomic::{AtomicBool, Ordering};
    let losses = |run: &std::path::Path| -> Vec<String> {
        praxis_report::read_records::<GenerationMetrics>(&run.join("metrics.csv"))
            .unwrap()
            .iter()
            .map(|r| {
                format!(
                    "{} {} {} {}",
                    r.generation, r.evaluations, r.loss_mean, r.loss_best
                )
            })
            .collect()
    };
    for kind in [OptimizerKind::Es, OptimizerKind::De, OptimizerKind::Pso] {
        let mut config = tiny(kind, 5);
        config.episodes = 260;
        let whole = temp(&format!("whole-{}", kind.as_str()));
        let _ = std::fs::remove_dir_all(&whole);
        train(&config, &RobotLoader::new(), &whole, |_, _, _| {}).unwrap();
        let out = temp(&format!("stopped-{}", kind.as_str()));
        let _ = std::fs::remove_dir_all(&out);
        let stop = AtomicBool::new(false);
        let control = TrainControl {
            mode: praxis_learn::RunMode::New,
            stop: Some(&stop),
        };
        // Stopped past the first periodic checkpoint (200), so the resume replaces it.
        let e = train_with(&config, &RobotLoader::new(), &out, control, |g, _, _| {
            if g == 230 {
                stop.store(true, Ordering::SeqCst);
            }
        })
        .unwrap_err();
        assert!(
            matches!(e, praxis_learn::ik::IkLearnError::Interrupted { .. }),
            "{e}"
        );
        let status = std::fs::read_to_string(out.join("status.txt")).unwrap();
        assert_eq!(status.trim(), "interrupted");
        assert!(!out.join("model").exists(), "no model before the run ends");
        let resume = TrainControl {
            mode: praxis_learn::RunMode::Resume,
            stop: None,
        };
        if kind == OptimizerKind::Pso {
            // The checkpoint of a PSO run does not resume an ES config.
            let mut other = config.clone();
            other.optimizer = OptimizerKind::Es;
            let e = train_with(&other, &RobotLoader::new(), &out, resume, |_, _, _| {})
                .unwrap_err()
                .to_string();
            assert!(e.contains("search.bin") && e.contains("a pso state"), "{e}");
        }
        let mut first = None;
        let r = train_with(&config, &RobotLoader::new(), &out, resume, |g, _, _| {
            first.get_or_insert(g);
        })
        .unwrap();
        assert_eq!(first, Some(231), "{}", kind.as_str());
        assert_eq!(r.generations, 260);
        assert_eq!(
            std::fs::read(whole.join("model/weights.safetensors")).unwrap(),
            std::fs::read(out.join("model/weights.safetensors")).unwrap(),
            "{}: the resumed network differs",
            kind.as_str()
        );
        assert_eq!(losses(&whole), losses(&out), "{}", kind.as_str());
        let status = std::fs::read_to_string(out.join("status.txt")).unwrap();
        assert_eq!(status.trim(), "complete");
    }
}

/// ES with its generations evaluated by 3 in-process workers (the protocol the Ray actors
/// use: seeds out, costs back) gives the single-process run bit for bit, also across a
/// stop and resume; DE is refused.
#[test]
fn distributed_es_equals_the_single_process_run() {
    use praxis_learn::TrainControl;
    use praxis_learn::blackbox::{LocalWorkers, train_distributed};
    use std::sync::atomic::{AtomicBool, Ordering};
    let mut config = tiny(OptimizerKind::Es, 3);
    config.episodes = 230;
    let whole = temp("dist-whole");
    let _ = std::fs::remove_dir_all(&whole);
    let single = train(&config, &RobotLoader::new(), &whole, |_, _, _| {}).unwrap();
    let out = temp("dist-split");
    let _ = std::fs::remove_dir_all(&out);
    let stop = AtomicBool::new(false);
    let control = TrainControl {
        mode: praxis_learn::RunMode::New,
        stop: Some(&stop),
    };
    let mut workers = LocalWorkers::new(3);
    train_distributed(
        &config,
        &RobotLoader::new(),
        &out,
        control,
        &mut workers,
        |g, _, _| {
            if g == 210 {
                stop.store(true, Ordering::SeqCst);
            }
        },
    )
    .unwrap_err();
    let resume = TrainControl {
        mode: praxis_learn::RunMode::Resume,
        stop: None,
    };
    let mut workers = LocalWorkers::new(2);
    let split = train_distributed(
        &config,
        &RobotLoader::new(),
        &out,
        resume,
        &mut workers,
        |_, _, _| {},
    )
    .unwrap();
    assert_eq!(split.trained, single.trained);
    assert_eq!(split.evaluations, single.evaluations);
    assert_eq!(
        std::fs::read(whole.join("model/weights.safetensors")).unwrap(),
        std::fs::read(out.join("model/weights.safetensors")).unwrap(),
        "the distributed network differs"
    );
    let de = tiny(OptimizerKind::De, 3);
    let e = train_distributed(
        &de,
        &RobotLoader::new(),
        &temp("dist-de"),
        TrainControl::default(),
        &mut workers,
        |_, _, _| {},
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("optimizer") && e.contains("de"), "{e}");
    for d in [whole, out] {
        let _ = std::fs::remove_dir_all(d);
    }
}
