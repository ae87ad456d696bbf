//! PandaReach-v0 against panda-gym's PandaReachDense-v3 step by step: the recorded
//! end-effector trajectories of `tests/fixtures/panda_gym_reach/*.csv` (panda-gym 3.0.7 on
//! PyBullet 3.2.7, written by `scripts/panda_gym_replay.py --record`) replayed action by
//! action. Tolerance: 5 mm per step and the same reward within that distance, over all 50
//! steps of every sequence — pressing straight down onto panda-gym's table, and the random
//! sequence's fingertips sliding over it, included (see docs/env.md).

use std::path::Path;

use praxis_env::{Env, ResetOptions, make};

#[derive(Debug, serde::Deserialize)]
struct Row {
    step: usize,
    a0: f64,
    a1: f64,
    a2: f64,
    x: f64,
    y: f64,
    z: f64,
    reward: f64,
    goal_x: f64,
    goal_y: f64,
    goal_z: f64,
}

const TOLERANCE: f64 = 0.005;

/// The worst end-effector deviation over the first `steps` steps of sequence `name`.
fn replay(name: &str, steps: usize) -> f64 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/panda_gym_reach")
        .join(format!("{name}.csv"));
    let rows: Vec<Row> = csv::Reader::from_path(&path)
        .unwrap()
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(rows.len(), 51, "{name}: 50 steps and the start");
    let config = [("terminate_on_success".to_owned(), "false".to_owned())];
    let mut env = make("PandaReach-v0", &config).unwrap();
    let goal = [rows[0].goal_x, rows[0].goal_y, rows[0].goal_z];
    let options = ResetOptions {
        target: Some(goal),
        ..Default::default()
    };
    let (obs, _) = env.reset(Some(0), &options).unwrap();
    // The same forward kinematics: the start agrees to rounding.
    let start = [rows[0].x, rows[0].y, rows[0].z];
    for k in 0..3 {
        assert!((obs[k] - start[k]).abs() < 1e-9, "{name}: start {obs:?}");
    }
    let mut worst: f64 = 0.0;
    for r in &rows[1..=steps] {
        let step = env.step(&[r.a0, r.a1, r.a2]).unwrap();
        let d = ((step.obs[0] - r.x).powi(2)
            + (step.obs[1] - r.y).powi(2)
            + (step.obs[2] - r.z).powi(2))
        .sqrt();
        assert!(
            d <= TOLERANCE,
            "{name}: step {}: {:.2} mm from panda-gym's end effector",
            r.step,
            d * 1000.0
        );
        assert!(
            (step.reward - r.reward).abs() <= TOLERANCE,
            "{name}: step {}",
            r.step
        );
        worst = worst.max(d);
    }
    worst
}

#[test]
fn constant_small_random_proportional_and_downward_actions_move_the_end_effector_as_panda_gym() {
    let mut report = Vec::new();
    for (name, steps) in [
        ("constant-x", 50),
        ("small", 50),
        ("random", 50),
        ("p-gain-1", 50),
        ("p-gain-0.3", 50),
        ("constant-down", 50),
    ] {
        let worst = replay(name, steps);
        report.push(format!("{name}: {steps} steps, ≤ {:.2} mm", worst * 1000.0));
    }
    println!("{}", report.join("\n"));
}
