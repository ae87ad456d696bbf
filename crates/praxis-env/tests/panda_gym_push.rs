//! PandaPush-v3 and PandaSlide-v3 against panda-gym's: the scripted runs of
//! `tests/fixtures/panda_gym_push/*.csv` (panda-gym 3.0.7 on PyBullet 3.2.7, written by
//! `scripts/panda_gym_push_replay.py --record`) replayed action by action, and a scripted
//! pusher's success rate over 200 seeds against panda-gym's recorded one
//! (`statistics.json`). docs/env.md reads the figures.

mod common;

use std::path::{Path, PathBuf};

use praxis_env::{Env, ResetOptions, make};

#[derive(Debug, serde::Deserialize)]
struct Row {
    step: usize,
    a0: f64,
    a1: f64,
    a2: f64,
    ee_x: f64,
    ee_y: f64,
    ee_z: f64,
    obj_x: f64,
    obj_y: f64,
    obj_z: f64,
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/panda_gym_push")
}

/// The worst object and end-effector deviations (m) of sequence `name` over its steps, and
/// the first step the object parts by more than 1 cm; the object starts at `object` (as the
/// recording placed it) and the goal is `goal`.
fn replay(name: &str, task: &str, object: [f64; 3], goal: [f64; 3]) -> (f64, f64, Option<usize>) {
    let rows: Vec<Row> = csv::Reader::from_path(fixtures().join(format!("{name}.csv")))
        .unwrap()
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap();
    let mut env = make(task, &[]).unwrap();
    let options = ResetOptions {
        target: Some(goal),
        object: Some(object),
        ..Default::default()
    };
    let (mut obs, _) = env.reset(Some(0), &options).unwrap();
    let (mut obj_worst, mut ee_worst, mut parted): (f64, f64, Option<usize>) = (0.0, 0.0, None);
    for r in &rows {
        if r.step > 0 {
            let step = env.step(&[r.a0, r.a1, r.a2]).unwrap();
            obs = step.obs;
            if step.terminated && r.step + 1 < rows.len() {
                break;
            }
        }
        let d = |x: &[f64], y: [f64; 3]| (0..3).map(|k| (x[k] - y[k]).powi(2)).sum::<f64>().sqrt();
        let obj = d(&obs[6..9], [r.obj_x, r.obj_y, r.obj_z]);
        obj_worst = obj_worst.max(obj);
        ee_worst = ee_worst.max(d(&obs[0..3], [r.ee_x, r.ee_y, r.ee_z]));
        if obj > 0.01 && parted.is_none() {
            parted = Some(r.step);
        }
    }
    (obj_worst, ee_worst, parted)
}

#[test]
fn straight_pushes_follow_panda_gym_within_a_centimetre_at_every_step() {
    for (name, object, goal) in [
        ("push-straight", [-0.05, 0.0, 0.02], [0.1, 0.0, 0.02]),
        ("push-lose", [-0.05, 0.0, 0.02], [0.12, 0.0, 0.02]),
    ] {
        let (obj, ee, parted) = replay(name, "PandaPush-v3", object, goal);
        assert!(
            obj < 0.01 && parted.is_none(),
            "{name}: the cube parts by {obj} m"
        );
        assert!(ee < 0.005, "{name}: the end effector parts by {ee} m");
    }
}

/// An off-centre push turns the cube; with the fingers' collision meshes as PyBullet's
/// (convex hulls with Bullet's 1 mm margin) it follows panda-gym within 1 cm at every step
/// too (9.2 mm at worst; 22.7 mm with the bundled URDF's finger boxes).
#[test]
fn an_oblique_push_follows_panda_gym_within_a_centimetre() {
    let (obj, ee, parted) = replay(
        "push-oblique",
        "PandaPush-v3",
        [-0.05, 0.05, 0.02],
        [0.1, -0.05, 0.02],
    );
    assert!(ee < 0.005, "the end effector parts by {ee} m");
    assert!(obj < 0.01 && parted.is_none(), "the cube parts by {obj} m");
}

/// A flick sends the puck sliding alone: its outcome is the impact's momentum transfer,
/// which is chaotic (moving the puck's start by 1e-9 m moves its end by 1.5 cm;
/// docs/env.md). What holds: the end effector within 5 mm and the puck within 1 cm up to
/// the step after the impact (the fingers reach the puck at step 6); after it the two
/// slide apart at about 1 cm per step, 9 cm at the episode's end.
#[test]
fn a_flick_parts_only_after_the_impact() {
    let (obj, ee, parted) = replay(
        "slide-flick",
        "PandaSlide-v3",
        [-0.05, 0.0, 0.03],
        [0.4, 0.0, 0.03],
    );
    assert!(ee < 0.005, "the end effector parts by {ee} m");
    assert!(parted.is_none_or(|t| t > 7), "parted at step {parted:?}");
    assert!(obj < 0.1, "the puck parts by {obj} m");
}

/// The scripted pusher of `scripts/panda_gym_push_replay.py`, step for step.
struct Pusher {
    aim: [f64; 2],
    pushing: usize,
}

impl Pusher {
    fn act(&mut self, obs: &[f64]) -> [f64; 3] {
        let toward =
            |ee: &[f64], to: [f64; 3]| [0, 1, 2].map(|k| ((to[k] - ee[k]) / 0.05).clamp(-1.0, 1.0));
        let (ee, obj) = (&obs[0..3], &obs[6..9]);
        let d = [self.aim[0] - obj[0], self.aim[1] - obj[1]];
        let n = d[0].hypot(d[1]).max(1e-9);
        let u = [d[0] / n, d[1] / n];
        let behind = [obj[0] - 0.05 * u[0], obj[1] - 0.05 * u[1]];
        let along = (obj[0] - ee[0]) * u[0] + (obj[1] - ee[1]) * u[1];
        let across = ((obj[0] - ee[0]) * -u[1] + (obj[1] - ee[1]) * u[0]).abs();
        if self.pushing > 0 || (along > 0.03 && across < 0.01 && ee[2] < 0.03) {
            self.pushing += 1;
            return toward(
                ee,
                [self.aim[0] + 0.02 * u[0], self.aim[1] + 0.02 * u[1], 0.02],
            );
        }
        if (ee[0] - behind[0]).hypot(ee[1] - behind[1]) < 0.01 {
            return toward(ee, [behind[0], behind[1], 0.02]);
        }
        toward(ee, [behind[0], behind[1], 0.06])
    }
}

fn success_rate(task: &str, seeds: u64) -> f64 {
    let mut wins = 0;
    for seed in 0..seeds {
        let mut env = make(task, &[]).unwrap();
        let (mut obs, _) = env.reset(Some(seed), &ResetOptions::default()).unwrap();
        let mut pusher = Pusher {
            aim: [obs[obs.len() - 3], obs[obs.len() - 2]],
            pushing: 0,
        };
        let mut success = false;
        for _ in 0..50 {
            // As in Python: the pusher sees the float32 observation and acts in float32.
            let seen: Vec<f64> = obs.iter().map(|&x| x as f32 as f64).collect();
            let a = pusher.act(&seen).map(|x| x as f32 as f64);
            let step = env.step(&a).unwrap();
            obs = step.obs;
            success = step.info.get_flag("is_success") == Some(true);
            if step.terminated || step.truncated {
                break;
            }
        }
        wins += usize::from(success);
    }
    wins as f64 / seeds as f64
}

/// Within 5 points of panda-gym (Push 1.5 apart, Slide 2.5 in the recording run), and
/// within one episode of that run (the pusher's arithmetic here is f64, NumPy's there: a
/// flick's outcome is sensitive enough that one of the 200 episodes may flip).
#[test]
fn a_scripted_pusher_succeeds_as_often_as_in_panda_gym() {
    common::check_recorded_statistics(
        &fixtures().join("statistics.json"),
        &[("PandaPush-v3", 0.05), ("PandaSlide-v3", 0.05)],
        success_rate,
    );
}
