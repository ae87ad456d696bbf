//! panda-gym's Reach, Push and Slide (`Panda{Reach,Push,Slide}{,Joints}{,Dense}-v3`): the
//! goal-conditioned contract, the layouts, the rewards, a scripted push, an object pushed
//! off the table, bad input, rendering.

mod common;

use praxis_env::{Env, GOAL_KEYS, Info, ResetOptions, make};

use common::*;

const IDS: [&str; 12] = [
    "PandaReach-v3",
    "PandaReachDense-v3",
    "PandaReachJoints-v3",
    "PandaReachJointsDense-v3",
    "PandaPush-v3",
    "PandaPushDense-v3",
    "PandaPushJoints-v3",
    "PandaPushJointsDense-v3",
    "PandaSlide-v3",
    "PandaSlideDense-v3",
    "PandaSlideJoints-v3",
    "PandaSlideJointsDense-v3",
];

fn parts(env: &dyn Env, obs: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let d = env.goal().unwrap().observation_dict();
    let part = |k| obs[d.range(k).unwrap()].to_vec();
    (
        part("observation"),
        part("achieved_goal"),
        part("desired_goal"),
    )
}

#[test]
fn every_task_has_panda_gyms_spaces_and_layout() {
    for id in IDS {
        let mut env = make(id, &[]).unwrap();
        let d = env
            .goal()
            .expect("goal-conditioned")
            .observation_dict()
            .clone();
        let keys: Vec<&str> = d.entries().iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, GOAL_KEYS);
        let with_object = !id.contains("Reach");
        assert_eq!(
            d.get("observation").unwrap().dim(),
            if with_object { 18 } else { 6 },
            "{id}"
        );
        assert_eq!(d.get("achieved_goal").unwrap().dim(), 3);
        let act = if id.contains("Joints") { 7 } else { 3 };
        assert_eq!(env.action_space().dim(), act, "{id}");
        assert!(env.action_space().low().iter().all(|&x| x == -1.0));
        let (obs, info) = env.reset(Some(3), &ResetOptions::default()).unwrap();
        assert!(d.contains(&obs), "{id}: {obs:?}");
        assert!(info.get_flag("is_success").is_some());
        let (o, achieved, desired) = parts(env.as_ref(), &obs);
        // The robot starts in panda-gym's neutral pose: the end effector at (0.0384, 0,
        // 0.1974), as panda-gym reports it.
        assert!(
            (o[0] - 0.0384).abs() < 1e-3 && o[1].abs() < 1e-6 && (o[2] - 0.1974).abs() < 1e-3,
            "{id}: {o:?}"
        );
        if with_object {
            assert_eq!(&achieved[..], &o[6..9], "{id}: the object's position");
        } else {
            assert_eq!(&achieved[..], &o[..3], "{id}: the end effector");
        }
        let (lo, hi) = match &id[5..9] {
            "Reac" => ([-0.15, -0.15, 0.0], [0.15, 0.15, 0.3]),
            "Push" => ([-0.15, -0.15, 0.02], [0.15, 0.15, 0.02]),
            _ => ([0.25, -0.15, 0.03], [0.55, 0.15, 0.03]),
        };
        for k in 0..3 {
            assert!(
                desired[k] >= lo[k] && desired[k] <= hi[k],
                "{id}: goal {desired:?}"
            );
        }
        let step = env.step(&vec![0.0; act]).unwrap();
        assert!(d.contains(&step.obs));
        assert_eq!(env.metadata().render_fps, 25.0);
    }
}

#[test]
fn rewards_are_the_goal_envs_functions_of_the_goals() {
    for id in ["PandaPush-v3", "PandaPushDense-v3", "PandaReach-v3"] {
        let mut env = make(id, &[]).unwrap();
        let (obs, _) = env.reset(Some(5), &ResetOptions::default()).unwrap();
        let step = env.step(&[0.3, -0.2, 0.1]).unwrap();
        let goal = env.goal().unwrap();
        let (_, achieved, desired) = parts(env.as_ref(), &step.obs);
        let info = Info::new();
        assert_eq!(
            step.reward,
            goal.compute_reward(&achieved, &desired, &info),
            "{id}"
        );
        assert_eq!(
            step.terminated,
            goal.compute_terminated(&achieved, &desired, &info)
        );
        // Batched, with a second row that reaches its goal.
        let a2: Vec<f64> = achieved.iter().chain(&desired).copied().collect();
        let d2: Vec<f64> = desired.iter().chain(&desired).copied().collect();
        let mut out = [9.0; 2];
        goal.compute_rewards(&a2, &d2, &mut out).unwrap();
        assert_eq!(out[0], step.reward);
        assert_eq!(out[1], if id.contains("Dense") { 0.0 } else { -0.0 });
        assert!(goal.compute_rewards(&a2[..5], &d2, &mut out).is_err());
        let mut nan = a2.clone();
        nan[1] = f64::NAN;
        assert!(
            goal.compute_rewards(&nan, &d2, &mut out)
                .unwrap_err()
                .to_string()
                .contains("achieved_goal[1]")
        );
        if !id.contains("Dense") {
            assert!(step.reward == -1.0 || step.reward == 0.0);
        }
        let _ = obs;
    }
}

/// End-effector actions towards `to` (world), at most 5 cm per step.
fn toward(ee: &[f64], to: [f64; 3]) -> Vec<f64> {
    (0..3)
        .map(|k| ((to[k] - ee[k]) / 0.05).clamp(-1.0, 1.0))
        .collect()
}

/// A scripted pusher written against the observation alone: the gripper goes above a
/// point 5 cm behind the object (opposite the direction to `aim`), down to the object's
/// centre height, then through the object towards `aim`.
fn push_policy(obs: &[f64], achieved: &[f64], aim: [f64; 2]) -> Vec<f64> {
    let ee = &obs[..3];
    let (dx, dy) = (aim[0] - achieved[0], aim[1] - achieved[1]);
    let n = dx.hypot(dy).max(1e-9);
    let (ux, uy) = (dx / n, dy / n);
    let behind = [achieved[0] - 0.05 * ux, achieved[1] - 0.05 * uy];
    // How far the gripper is behind the object along the push, and off its line.
    let along = (achieved[0] - ee[0]) * ux + (achieved[1] - ee[1]) * uy;
    let across = (-(achieved[0] - ee[0]) * uy + (achieved[1] - ee[1]) * ux).abs();
    let lined_up = along > 0.03 && across < 0.01;
    if lined_up && ee[2] < 0.03 {
        toward(ee, [aim[0] + 0.02 * ux, aim[1] + 0.02 * uy, 0.02])
    } else if (ee[0] - behind[0]).hypot(ee[1] - behind[1]) < 0.01 {
        toward(ee, [behind[0], behind[1], 0.02])
    } else {
        toward(ee, [behind[0], behind[1], 0.06])
    }
}

#[test]
fn a_scripted_push_brings_the_cube_to_its_goal_and_ends_the_episode() {
    let mut env = make("PandaPush-v3", &[]).unwrap();
    let options = ResetOptions {
        target: Some([0.1, 0.0, 0.02]),
        object: Some([-0.05, 0.0, 0.02]),
        ..Default::default()
    };
    let (mut obs, _) = env.reset(Some(0), &options).unwrap();
    let mut success = None;
    for t in 0..50 {
        let (o, achieved, _) = parts(env.as_ref(), &obs);
        let a = push_policy(&o, &achieved, [0.1, 0.0]);
        let step = env.step(&a).unwrap();
        obs = step.obs;
        if step.terminated {
            assert_eq!(step.info.get_flag("is_success"), Some(true));
            assert_eq!(step.reward, 0.0);
            success = Some(t);
            break;
        }
        assert_eq!(step.reward, -1.0);
    }
    let (_, achieved, _) = parts(env.as_ref(), &obs);
    assert!(success.is_some(), "the cube ended at {achieved:?}");
    assert!(
        (achieved[2] - 0.02).abs() < 2e-3,
        "the cube left the table's surface: {achieved:?}"
    );
    assert!(
        env.step(&[0.0; 3]).is_err(),
        "stepping after termination needs a reset"
    );
}

#[test]
fn a_cube_left_alone_stays_where_it_was_placed() {
    let mut env = make("PandaPush-v3", &[]).unwrap();
    let options = ResetOptions {
        object: Some([0.1, 0.1, 0.02]),
        ..Default::default()
    };
    env.reset(Some(0), &options).unwrap();
    let mut last = vec![];
    for _ in 0..50 {
        let step = env.step(&[0.0; 3]).unwrap();
        last = parts(env.as_ref(), &step.obs).1;
        assert!(!step.terminated || step.info.get_flag("is_success") == Some(true));
    }
    let moved =
        ((last[0] - 0.1).powi(2) + (last[1] - 0.1).powi(2) + (last[2] - 0.02).powi(2)).sqrt();
    assert!(moved < 5e-4, "the cube moved {moved} m on its own");
}

#[test]
fn a_cube_pushed_off_the_table_falls_to_the_floor_and_the_episode_goes_on() {
    let mut env = make("PandaPush-v3", &[]).unwrap();
    let options = ResetOptions {
        target: Some([-0.15, -0.15, 0.02]),
        object: Some([0.0, 0.15, 0.02]),
        ..Default::default()
    };
    let (mut obs, _) = env.reset(Some(0), &options).unwrap();
    for _ in 0..50 {
        let (o, achieved, _) = parts(env.as_ref(), &obs);
        let step = env.step(&push_policy(&o, &achieved, [0.0, 0.6])).unwrap();
        assert!(step.obs.iter().all(|x| x.is_finite()));
        assert!(!step.terminated);
        obs = step.obs;
    }
    let (_, achieved, _) = parts(env.as_ref(), &obs);
    // The table ends at y = 0.35; panda-gym's floor is 0.4 m below its top.
    assert!(
        achieved[1] > 0.35 && (achieved[2] + 0.4).abs() < 0.03,
        "the cube is at {achieved:?}"
    );
}

#[test]
fn bad_actions_goals_and_options_are_named_errors() {
    let mut env = make("PandaPush-v3", &[]).unwrap();
    env.reset(Some(0), &ResetOptions::default()).unwrap();
    let e = env.step(&[0.0, f64::NAN, 0.0]).unwrap_err();
    assert!(e.to_string().contains("[1]"), "{e}");
    assert!(env.step(&[0.0; 4]).is_err());
    let outside = ResetOptions {
        target: Some([0.5, 0.0, 0.02]),
        ..Default::default()
    };
    let e = env.reset(None, &outside).unwrap_err().to_string();
    assert!(e.contains("target") && e.contains("outside"), "{e}");
    let floating = ResetOptions {
        object: Some([0.0, 0.0, 0.3]),
        ..Default::default()
    };
    assert!(
        env.reset(None, &floating)
            .unwrap_err()
            .to_string()
            .contains("object")
    );
    let joints = ResetOptions {
        initial_joints: Some(vec![0.0; 9]),
        ..Default::default()
    };
    assert!(env.reset(None, &joints).is_err());
    let mut reach = make("PandaReach-v3", &[]).unwrap();
    let object = ResetOptions {
        object: Some([0.0, 0.0, 0.02]),
        ..Default::default()
    };
    let e = reach.reset(None, &object).unwrap_err().to_string();
    assert!(e.contains("no object"), "{e}");
    let e = match make("PandaPush-v3", &pairs(&["distance_treshold=0.1"])) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("a misspelt key should be refused"),
    };
    assert!(e.contains("distance_treshold"), "{e}");
}

#[test]
fn the_same_seed_gives_the_same_episode() {
    let run = || {
        let mut env = make("PandaSlide-v3", &[]).unwrap();
        let (mut obs, _) = env.reset(Some(11), &ResetOptions::default()).unwrap();
        for k in 0..10 {
            obs = env.step(&[1.0, (k as f64 * 0.3).sin(), -0.5]).unwrap().obs;
        }
        obs
    };
    assert_eq!(run(), run());
}

#[test]
fn the_picture_shows_the_arm_the_object_and_its_goal() {
    let mut env = make(
        "PandaPush-v3",
        &pairs(&["render_mode=rgb_array", "width=320", "height=240"]),
    )
    .unwrap();
    let options = ResetOptions {
        target: Some([0.1, 0.1, 0.02]),
        object: Some([-0.1, -0.1, 0.02]),
        ..Default::default()
    };
    env.reset(Some(0), &options).unwrap();
    let img = env.render().unwrap().unwrap();
    let px: Vec<&[u8]> = img.data.chunks_exact(3).collect();
    let green = |p: &&[u8]| p[1] as i32 > p[0] as i32 + 60 && p[1] as i32 > p[2] as i32 + 60;
    let object = px.iter().filter(|p| green(p) && p[0] < 80).count();
    let goal = px.iter().filter(|p| green(p) && p[0] >= 80).count();
    assert!(
        object > 10 && goal > 10,
        "object {object}, goal {goal} pixels"
    );
}

#[test]
fn an_episodes_first_observation_gives_the_options_that_start_it_again() {
    // System 2 runs a learner's failed episode again from its start (offpolicy::guide):
    // the start options of a first observation reset to that observation, and the same
    // actions then give the same episode.
    for id in [
        "PandaReach-v3",
        "PandaPush-v3",
        "PandaSlide-v3",
        "PandaPickAndPlace-v3",
        "PandaStack-v3",
        "PandaFlip-v3",
        "PointGoal-v0",
    ] {
        let mut a = make(id, &[]).unwrap();
        let mut b = make(id, &[]).unwrap();
        let (first, _) = a.reset(Some(11), &ResetOptions::default()).unwrap();
        let options = a.goal().unwrap().start_options(&first).expect(id);
        let (again, _) = b.reset(Some(999), &options).unwrap();
        assert_eq!(first, again, "{id}");
        let act = a.action_space().dim();
        for t in 0..20 {
            let u: Vec<f64> = (0..act)
                .map(|k| ((t * 7 + k * 3) % 11) as f64 / 5.0 - 1.0)
                .collect();
            let (sa, sb) = (a.step(&u).unwrap(), b.step(&u).unwrap());
            assert_eq!(sa.obs, sb.obs, "{id}, step {t}");
            if sa.terminated {
                break;
            }
        }
        // The wrong length: no options.
        assert!(
            a.goal().unwrap().start_options(&first[1..]).is_none(),
            "{id}"
        );
    }
    // A point's start outside its square is a named error.
    let mut p = make("PointGoal-v0", &[]).unwrap();
    let bad = ResetOptions {
        initial_joints: Some(vec![2.0, 0.0]),
        ..ResetOptions::default()
    };
    let err = p.reset(Some(0), &bad).unwrap_err().to_string();
    assert!(err.contains("initial_joints"), "{err}");
}
