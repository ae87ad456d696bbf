//! panda-gym's PickAndPlace, Stack and Flip (`Panda{PickAndPlace,Stack,Flip}{,Joints}{,Dense}-v3`):
//! the free gripper holding a cube by friction alone, the layouts, goal sampling, success
//! rules and time limits, the scripted experts, and bad input (a cube thrown off the table,
//! a gripper rammed through a cube).

mod common;

use praxis_env::tasks::panda_gym::{Expert, TaskKind};
use praxis_env::{Env, GOAL_KEYS, ResetOptions, make, spec};

const TASKS: [&str; 3] = ["PickAndPlace", "Stack", "Flip"];

fn ids() -> Vec<String> {
    let mut out = Vec::new();
    for t in TASKS {
        for c in ["", "Joints"] {
            for r in ["", "Dense"] {
                out.push(format!("Panda{t}{c}{r}-v3"));
            }
        }
    }
    out
}

fn part(env: &dyn Env, obs: &[f64], key: &str) -> Vec<f64> {
    let d = env.goal().unwrap().observation_dict();
    obs[d.range(key).unwrap()].to_vec()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn every_task_has_panda_gyms_layout_and_time_limit() {
    for kind in TaskKind::ALL {
        assert_eq!(kind.object_count(), kind.objects().len(), "{kind:?}");
    }
    for id in ids() {
        let mut env = make(&id, &[]).unwrap();
        let d = env
            .goal()
            .expect("goal-conditioned")
            .observation_dict()
            .clone();
        let keys: Vec<&str> = d.entries().iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, GOAL_KEYS);
        let (obs, goal) = if id.contains("PickAndPlace") {
            (19, 3)
        } else if id.contains("Stack") {
            (31, 6)
        } else {
            (20, 4)
        };
        assert_eq!(d.get("observation").unwrap().dim(), obs, "{id}");
        assert_eq!(d.get("achieved_goal").unwrap().dim(), goal, "{id}");
        assert_eq!(d.get("desired_goal").unwrap().dim(), goal, "{id}");
        // The arm's moves and the fingers.
        let act = if id.contains("Joints") { 8 } else { 4 };
        assert_eq!(env.action_space().dim(), act, "{id}");
        let limit = if id.contains("Stack") { 100 } else { 50 };
        assert_eq!(spec(&id).unwrap().max_episode_steps, Some(limit), "{id}");
        let (o, info) = env.reset(Some(5), &ResetOptions::default()).unwrap();
        assert!(d.contains(&o), "{id}: {o:?}");
        assert!(info.get_flag("is_success").is_some());
        // The fingers start closed (panda-gym's neutral pose: width 0).
        assert_eq!(part(env.as_ref(), &o, "observation")[6], 0.0);
    }
}

#[test]
fn goals_are_drawn_as_panda_gym_draws_them() {
    let mut pick = make("PandaPickAndPlace-v3", &[]).unwrap();
    let mut on_table = 0;
    for s in 0..400 {
        let (o, _) = pick.reset(Some(s), &ResetOptions::default()).unwrap();
        let g = part(pick.as_ref(), &o, "desired_goal");
        assert!(g[0].abs() <= 0.15 && g[1].abs() <= 0.15 && (0.02..=0.22).contains(&g[2]));
        on_table += usize::from(g[2] == 0.02);
    }
    // 30 % on the table (and the uniform draw's own share near 0.02 is nil).
    assert!(
        (90..=150).contains(&on_table),
        "{on_table} of 400 on the table"
    );
    let mut stack = make("PandaStack-v3", &[]).unwrap();
    for s in 0..50 {
        let (o, _) = stack.reset(Some(s), &ResetOptions::default()).unwrap();
        let g = part(stack.as_ref(), &o, "desired_goal");
        assert_eq!((g[0], g[1]), (g[3], g[4]), "{g:?}");
        assert!((g[5] - g[2] - 0.04).abs() < 1e-12 && g[2] == 0.02, "{g:?}");
    }
    let mut flip = make("PandaFlip-v3", &[]).unwrap();
    let mut mean_w = 0.0;
    for s in 0..400 {
        let (o, _) = flip.reset(Some(s), &ResetOptions::default()).unwrap();
        let g = part(flip.as_ref(), &o, "desired_goal");
        assert!((dist(&g, &[0.0; 4]) - 1.0).abs() < 1e-9, "{g:?}");
        // The cube starts unrotated: achieved = (0, 0, 0, 1).
        assert_eq!(
            part(flip.as_ref(), &o, "achieved_goal"),
            vec![0.0, 0.0, 0.0, 1.0]
        );
        mean_w += g[3].abs() / 400.0;
    }
    // Shoemake's w = √u₁·sin 2πu₃: E|w| = (2/3)·(2/π) ≈ 0.424; a bias would show.
    assert!((mean_w - 0.4244).abs() < 0.03, "mean |w| = {mean_w}");
}

/// Drive `env` with the expert until `until` holds or `steps` pass; the last observation.
fn drive(
    env: &mut Box<dyn Env>,
    expert: &mut Expert,
    mut obs: Vec<f64>,
    steps: usize,
    until: impl Fn(&[f64]) -> bool,
) -> Vec<f64> {
    for _ in 0..steps {
        if until(&obs) {
            break;
        }
        let a = expert.act(&obs).unwrap();
        let s = env.step(&a).unwrap();
        obs = s.obs;
        assert!(!s.terminated, "the goal is out of reach of this test");
    }
    obs
}

#[test]
fn a_grasped_cube_is_held_by_friction_alone_and_falls_when_the_fingers_open() {
    let mut env = make("PandaPickAndPlace-v3", &[]).unwrap();
    let options = ResetOptions {
        object: Some([0.0, 0.0, 0.02]),
        target: Some([0.15, 0.15, 0.22]),
        ..Default::default()
    };
    let (mut o, _) = env.reset(Some(0), &options).unwrap();
    // Over the cube with the fingers open, down around it, closed on it (centred: an
    // off-centre grasp leaves the pair of fingers free to drift along their axis, in
    // PyBullet as here), lifted.
    let toward = |o: &[f64], to: [f64; 3], gain: f64, grip: f64| {
        let mut a: Vec<f64> = (0..3)
            .map(|k| (gain * (to[k] - o[k]) / 0.05).clamp(-1.0, 1.0))
            .collect();
        a.push(grip);
        a
    };
    for _ in 0..12 {
        o = env
            .step(&toward(&o, [0.0, 0.0, 0.06], 1.0, 1.0))
            .unwrap()
            .obs;
    }
    for _ in 0..8 {
        o = env
            .step(&toward(&o, [0.0, 0.0, 0.02], 0.5, 1.0))
            .unwrap()
            .obs;
    }
    for _ in 0..4 {
        o = env.step(&[0.0, 0.0, 0.0, -1.0]).unwrap().obs;
    }
    for _ in 0..6 {
        o = env.step(&[0.0, 0.0, 1.0, -1.0]).unwrap().obs;
    }
    let obs = o;
    assert!(obs[9] > 0.06, "not lifted: {obs:?}");
    // Held still for 100 steps (arm still, fingers squeezing): the cube does not slip.
    let relative = |o: &[f64]| [o[7] - o[0], o[8] - o[1], o[9] - o[2]];
    let mut o = obs;
    // The lift's motion settles first (the arm decelerates; the cube sags into the grasp).
    for _ in 0..10 {
        o = env.step(&[0.0, 0.0, 0.0, -1.0]).unwrap().obs;
    }
    let start = relative(&o);
    for t in 0..100 {
        o = env.step(&[0.0, 0.0, 0.0, -1.0]).unwrap().obs;
        if std::env::var("PRAXIS_DEBUG_SLIP").is_ok() && t % 10 == 0 {
            eprintln!("{t} {:?}", relative(&o));
        }
    }
    let slip = dist(&relative(&o), &start);
    assert!(
        slip < 1e-3,
        "the cube slipped {slip} m in the grasp: {start:?} to {:?}",
        relative(&o)
    );
    assert!(o[9] > 0.06);
    // Fingers open: it falls onto the table.
    for _ in 0..15 {
        o = env.step(&[0.0, 0.0, 0.0, 1.0]).unwrap().obs;
    }
    assert!(o[6] > 0.06, "fingers {}", o[6]);
    assert!((o[9] - 0.02).abs() < 2e-3, "the cube is at z = {}", o[9]);
}

/// The experts as a smoke test of the tasks (their statistics against panda-gym's are in
/// `panda_gym_grasp.rs`): each solves its task most of the time on praxis, from the
/// observation alone.
#[test]
fn the_scripted_experts_solve_their_tasks() {
    for (id, at_least) in [
        ("PandaReach-v3", 1.0),
        ("PandaReachJoints-v3", 0.9),
        ("PandaPush-v3", 0.6),
        ("PandaPickAndPlace-v3", 0.85),
        ("PandaPickAndPlaceJoints-v3", 0.85),
        ("PandaStack-v3", 0.6),
    ] {
        let rate = common::expert_success_rate(id, 20, false);
        assert!(rate >= at_least, "{id}: {rate}");
    }
}

#[test]
fn a_cube_thrown_off_the_table_falls_to_the_floor_and_the_episode_goes_on() {
    let mut env = make("PandaPickAndPlace-v3", &[]).unwrap();
    let options = ResetOptions {
        object: Some([0.1, 0.15, 0.02]),
        target: Some([-0.15, -0.15, 0.22]),
        ..Default::default()
    };
    let (obs, _) = env.reset(Some(0), &options).unwrap();
    let mut expert = Expert::new("PandaPickAndPlace-v3").unwrap();
    let mut o = drive(&mut env, &mut expert, obs, 30, |o| o[9] > 0.06);
    assert!(o[9] > 0.06);
    // Flung: full speed outwards and up, letting go on the way.
    for k in 0..50 {
        let grip = if k < 4 { -1.0 } else { 1.0 };
        let s = env.step(&[1.0, 1.0, 1.0, grip]).unwrap();
        assert!(s.obs.iter().all(|x| x.is_finite()));
        assert!(!s.terminated);
        o = s.obs;
    }
    // Off the table (x beyond 0.25 or |y| beyond 0.35), on the floor 0.4 m below.
    assert!(
        o[7] > 0.25 || o[8].abs() > 0.35,
        "the cube is at {:?}",
        &o[7..10]
    );
    assert!((o[9] + 0.38).abs() < 0.02, "the cube is at z = {}", o[9]);
}

#[test]
fn a_gripper_rammed_down_through_a_cube_gives_finite_observations() {
    for id in [
        "PandaPickAndPlace-v3",
        "PandaStackJoints-v3",
        "PandaFlip-v3",
    ] {
        let mut env = make(id, &[]).unwrap();
        let (o, _) = env.reset(Some(2), &ResetOptions::default()).unwrap();
        let obj = part(env.as_ref(), &o, "observation")[7..10].to_vec();
        let mut expert = Expert::new(id).unwrap();
        let n = env.action_space().dim();
        // Above the cube, fingers open, then down as hard as it goes, closing and opening.
        let mut obs = drive(&mut env, &mut expert, o, 12, |o| {
            (o[0] - obj[0]).hypot(o[1] - obj[1]) < 0.01 && o[6] > 0.07
        });
        for k in 0..40 {
            let mut a = vec![0.0; n];
            if n == 4 {
                a[2] = -1.0;
            } else {
                a[1] = 1.0;
                a[3] = 1.0;
            }
            a[n - 1] = if k % 6 < 3 { -1.0 } else { 1.0 };
            match env.step(&a) {
                Ok(s) => {
                    assert!(s.obs.iter().all(|x| x.is_finite()), "{id}: {:?}", s.obs);
                    // No blow-up (a squeezed-out cube may spin past panda-gym's ±10 bounds,
                    // which panda-gym does not clip either).
                    assert!(s.obs.iter().all(|x| x.abs() < 100.0), "{id}: {:?}", s.obs);
                    obs = s.obs;
                    if s.terminated {
                        break;
                    }
                }
                Err(e) => panic!("{id}: {e}"),
            }
        }
        assert!(
            obs[9] > -0.5,
            "{id}: the cube fell through the table: {obs:?}"
        );
    }
}

#[test]
fn bad_options_and_expert_input_are_named_errors() {
    let mut flip = make("PandaFlip-v3", &[]).unwrap();
    let e = flip
        .reset(
            None,
            &ResetOptions {
                target: Some([0.0, 0.0, 0.1]),
                ..Default::default()
            },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("goal_quaternion"), "{e}");
    let e = flip
        .reset(
            None,
            &ResetOptions {
                goal_quaternion: Some([0.0, 0.0, 0.0, 2.0]),
                ..Default::default()
            },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("unit quaternion"), "{e}");
    let q = [0.0, 0.0, 0.5f64.sqrt(), 0.5f64.sqrt()];
    let (o, _) = flip
        .reset(
            None,
            &ResetOptions {
                goal_quaternion: Some(q),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(part(flip.as_ref(), &o, "desired_goal"), q.to_vec());
    let mut pick = make("PandaPickAndPlace-v3", &[]).unwrap();
    let e = pick
        .reset(
            None,
            &ResetOptions {
                object2: Some([0.0, 0.0, 0.06]),
                ..Default::default()
            },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("object2"), "{e}");
    let e = pick
        .reset(
            None,
            &ResetOptions {
                target: Some([0.0, 0.0, 0.5]),
                ..Default::default()
            },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("target") && e.contains("outside"), "{e}");
    assert!(pick.step(&[0.0; 3]).is_err());
    let mut stack = make("PandaStack-v3", &[]).unwrap();
    let (o, _) = stack
        .reset(
            None,
            &ResetOptions {
                target: Some([0.1, 0.0, 0.02]),
                object2: Some([-0.1, 0.0, 0.06]),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(
        part(stack.as_ref(), &o, "desired_goal"),
        vec![0.1, 0.0, 0.02, 0.1, 0.0, 0.06]
    );
    let mut expert = Expert::new("PandaStack-v3").unwrap();
    let e = expert.act(&o[..10]).unwrap_err().to_string();
    assert!(e.contains("Stack") && e.contains("43"), "{e}");
    let mut bad = o.clone();
    bad[3] = f64::NAN;
    assert!(
        expert
            .act(&bad)
            .unwrap_err()
            .to_string()
            .contains("value 3")
    );
    assert!(Expert::new("PandaJuggle-v3").is_err());
    assert_eq!(TaskKind::from_name("Stack"), Some(TaskKind::Stack));
}

/// PandaStack-v3, seed 172, the expert on float32 observations (as from Python): at step
/// 52 a finger's hull grazed the second cube and parry's EPA returned a zero normal, which
/// made a contact row without a direction and the arm's state NaN. The narrow phase now
/// takes the penetration's own direction there.
#[test]
fn a_graze_whose_epa_normal_is_zero_does_not_blow_up() {
    let id = "PandaStack-v3";
    let mut env = make(id, &[]).unwrap();
    let mut expert = Expert::new(id).unwrap();
    let (mut obs, _) = env.reset(Some(172), &ResetOptions::default()).unwrap();
    expert.reset();
    let f32s = |x: &[f64]| x.iter().map(|&v| v as f32 as f64).collect::<Vec<_>>();
    for t in 0..100 {
        let a = f32s(&expert.act(&f32s(&obs)).unwrap());
        let s = env
            .step(&a)
            .unwrap_or_else(|e| panic!("step {}: {e}", t + 1));
        obs = s.obs;
        if s.terminated {
            break;
        }
    }
}
