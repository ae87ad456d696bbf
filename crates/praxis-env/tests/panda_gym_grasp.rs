//! PandaPickAndPlace-v3, PandaStack-v3 and PandaFlip-v3 against panda-gym's: the scripted
//! expert's grasp-lift-carry-place runs of `tests/fixtures/panda_gym_grasp/*.csv`
//! (panda-gym 3.0.7 on PyBullet 3.2.7, written by `scripts/panda_gym_grasp.py --record`)
//! replayed action by action, and the expert's success rates over 200 seeds against
//! panda-gym's recorded ones (`statistics.json`). docs/env.md reads the figures.

mod common;

use std::path::{Path, PathBuf};

use praxis_env::{Env, ResetOptions, make};

#[derive(Debug, serde::Deserialize)]
struct Row {
    step: usize,
    a0: f64,
    a1: f64,
    a2: f64,
    a3: f64,
    width: f64,
    obj_x: f64,
    obj_y: f64,
    obj_z: f64,
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/panda_gym_grasp")
}

/// What a replay of sequence `name` gives: the cube's worst deviation (m) up to the grasp
/// and while carried, and how many steps it was carried.
struct Replay {
    to_grasp: f64,
    carried: f64,
    carried_steps: usize,
}

/// Replay `name` (the cube starts at `object`, the goal is `goal`, as the recording placed
/// them). The grasp is panda-gym's first closing of the fingers after they opened (they
/// start closed); carried are the steps after it with the cube above 3 cm there (the
/// script's definitions).
fn replay(name: &str, object: [f64; 3], goal: [f64; 3]) -> Replay {
    let rows: Vec<Row> = csv::Reader::from_path(fixtures().join(format!("{name}.csv")))
        .unwrap()
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap();
    let opened = rows.iter().position(|r| r.width > 0.06).unwrap();
    let grasp = rows[opened..]
        .iter()
        .position(|r| r.width < 0.05)
        .map(|k| opened + k)
        .expect("the recording grasps");
    let mut env = make("PandaPickAndPlace-v3", &[]).unwrap();
    let options = ResetOptions {
        target: Some(goal),
        object: Some(object),
        ..Default::default()
    };
    let (mut obs, _) = env.reset(Some(0), &options).unwrap();
    let mut out = Replay {
        to_grasp: 0.0,
        carried: 0.0,
        carried_steps: 0,
    };
    for r in &rows {
        if r.step > 0 {
            let step = env.step(&[r.a0, r.a1, r.a2, r.a3]).unwrap();
            obs = step.obs;
            if step.terminated {
                break;
            }
        }
        let theirs = [r.obj_x, r.obj_y, r.obj_z];
        let d = (0..3)
            .map(|k| (obs[7 + k] - theirs[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        if r.step <= grasp {
            out.to_grasp = out.to_grasp.max(d);
        } else if r.obj_z > 0.03 {
            out.carried = out.carried.max(d);
            out.carried_steps += 1;
        }
    }
    out
}

#[test]
fn a_grasp_lift_carry_follows_panda_gym_within_a_centimetre_then_two() {
    for (name, object, goal) in [
        ("pick-carry", [0.05, 0.05, 0.02], [-0.1, -0.1, 0.2]),
        ("pick-place-table", [-0.05, 0.08, 0.02], [0.1, -0.08, 0.02]),
    ] {
        let r = replay(name, object, goal);
        assert!(
            r.carried_steps >= 5,
            "{name}: carried {} steps",
            r.carried_steps
        );
        assert!(r.to_grasp < 0.01, "{name}: {} m to the grasp", r.to_grasp);
        assert!(r.carried < 0.02, "{name}: {} m carried", r.carried);
    }
}

/// Within 5 points of panda-gym on PickAndPlace and Stack (end-effector control, as the
/// issue names them), and within one episode of the Python run that recorded the figures.
/// Flip's expert turns the cube about z only and so succeeds on few goals on both; its
/// rates and the joint-control variants' are in docs/env.md, not checked here (CI time).
#[test]
fn the_experts_succeed_as_often_as_in_panda_gym() {
    common::check_recorded_statistics(
        &fixtures().join("statistics.json"),
        &[("PandaPickAndPlace-v3", 0.05), ("PandaStack-v3", 0.05)],
        |task, seeds| common::expert_success_rate(task, seeds, true),
    );
}
