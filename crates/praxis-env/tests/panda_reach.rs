//! PandaReach-v0: rendering, end-effector moves as panda-gym's, the DoF it moves.

mod common;

use praxis_env::{Env, ResetOptions, make};

use common::*;

/// PandaReach-v0 renders (for `rl eval --record`): the arm and the red goal are in the
/// picture, and an image is only made in `rgb_array` mode.
#[test]
fn panda_reach_renders_the_arm_and_the_goal() {
    let mut plain = make("PandaReach-v0", &[]).unwrap();
    plain.reset(Some(1), &ResetOptions::default()).unwrap();
    assert!(plain.render().unwrap().is_none());
    let mut env = make(
        "PandaReach-v0",
        &pairs(&["render_mode=rgb_array", "width=160", "height=120"]),
    )
    .unwrap();
    env.reset(Some(1), &ResetOptions::default()).unwrap();
    let img = env.render().unwrap().unwrap();
    assert_eq!((img.width, img.height), (160, 120));
    let px: Vec<&[u8]> = img.data.chunks_exact(3).collect();
    // The goal is the saturated green sphere (see `rendered_targets_are_visible`).
    let goal = px
        .iter()
        .filter(|p| p[1] as i32 > p[0] as i32 + 50 && p[1] as i32 > p[2] as i32 + 50)
        .count();
    let white = px.iter().filter(|p| p.iter().all(|&c| c > 200)).count();
    if let Ok(dir) = std::env::var("PRAXIS_TEST_IMAGES") {
        praxis_env::render::save_png(&img, &std::path::Path::new(&dir).join("reach.png")).unwrap();
    }
    assert!(goal > 10 && white > 50, "goal {goal}, white {white}");
}

/// PandaReach-v0 (the `reach` preset): actions move the end effector by about 5 cm
/// each, a zero action holds it, episodes are 50 steps, reward −d and `is_success` agree.
#[test]
fn panda_reach_moves_the_end_effector_as_panda_gym() {
    let keep_going = [("terminate_on_success".to_owned(), "false".to_owned())];
    let mut env = make("PandaReach-v0", &keep_going).unwrap();
    assert_eq!(
        (env.observation_space().dim(), env.action_space().dim()),
        (9, 3)
    );
    let (obs, info) = env.reset(Some(3), &ResetOptions::default()).unwrap();
    let goal = [obs[6], obs[7], obs[8]];
    assert!(goal[0].abs() <= 0.15 && goal[1].abs() <= 0.15 && (0.0..0.3).contains(&goal[2]));
    assert!(info.get_number("distance").is_some());
    let held = obs[..3].to_vec();
    let mut last = env.step(&[0.0, 0.0, 0.0]).unwrap();
    for _ in 0..9 {
        last = env.step(&[0.0, 0.0, 0.0]).unwrap();
    }
    let drift: f64 = (0..3)
        .map(|k| (last.obs[k] - held[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    // A zero action holds the position but for the IK turning the gripper exactly down from
    // the neutral pose's 0.26° tilt: 1.19 mm over 10 steps, as panda-gym (1.18 mm).
    assert!(
        (0.9e-3..1.5e-3).contains(&drift),
        "a zero action drifted {drift} m"
    );
    let x0 = last.obs[0];
    last = env.step(&[1.0, 0.0, 0.0]).unwrap();
    // panda-gym's PyBullet motors move it 2.68 cm for this unit action.
    assert!(
        last.obs[0] - x0 > 0.02 && last.obs[0] - x0 < 0.035,
        "moved {}",
        last.obs[0] - x0
    );
    // Two more steps of +5 cm, then zero actions (goal = where the end effector is, as
    // panda-gym): the arm comes to rest within a few steps, 7.7 cm further on (panda-gym).
    for a in [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0] {
        last = env.step(&[a, 0.0, 0.0]).unwrap();
    }
    let moved = last.obs[0] - x0;
    assert!(
        (0.07..0.1).contains(&moved),
        "three 5 cm steps moved {moved} m"
    );
    let speed = last.obs[3..6].iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!(speed < 1e-3, "still moving at {speed} m/s");
    last = env.step(&[0.0, 0.0, 0.0]).unwrap();
    let d = last.info.get_number("distance").unwrap();
    assert!((last.reward + d).abs() < 1e-12);
    let mut steps = 20;
    while !last.truncated {
        last = env.step(&[0.0, 0.0, 0.0]).unwrap();
        steps += 1;
        assert!(!last.terminated);
    }
    assert_eq!(steps, 50);
    // Put the goal at the end effector: success, which (as panda-gym v3) ends the episode.
    let mut env = make("PandaReach-v0", &[]).unwrap();
    let (obs, _) = env
        .reset(
            Some(3),
            &ResetOptions {
                // panda-gym's world frame: the base at (-0.6, 0, 0).
                target: Some([0.0384, 0.0, 0.1974]),
                ..Default::default()
            },
        )
        .unwrap();
    assert!((obs[6] - 0.0384).abs() < 1e-12 && (obs[0] - 0.0384).abs() < 1e-4);
    let s = env.step(&[0.0, 0.0, 0.0]).unwrap();
    assert_eq!(
        s.info.0.get("is_success").map(|v| format!("{v:?}")),
        Some("Flag(true)".into())
    );
    assert!(s.terminated && !s.truncated);
    let e = env.step(&[0.0, 0.0, 0.0]).unwrap_err().to_string();
    assert!(e.contains("reset"), "{e}");
    let Err(e) = make(
        "PandaReach-v0",
        &[("terminate_on_success".into(), "maybe".into())],
    ) else {
        panic!("terminate_on_success=maybe was accepted")
    };
    let e = e.to_string();
    assert!(e.contains("true or false"), "{e}");
}

/// PandaReach-v0 with `dof`: IK moves only the enabled joints, the others hold the neutral
/// pose; the default is the seven arm joints, exactly as before the key existed.
#[test]
fn panda_reach_dof_limits_the_joints_ik_moves() {
    let arm = "dof=panda_joint1,panda_joint2,panda_joint3,panda_joint4,panda_joint5,panda_joint6,panda_joint7";
    let mut default = make("PandaReach-v0", &[]).unwrap();
    let mut explicit = make("PandaReach-v0", &pairs(&[arm])).unwrap();
    assert_eq!(rollout(&mut default, 4, 30), rollout(&mut explicit, 4, 30));

    let mut two = make("PandaReach-v0", &pairs(&["dof=SHOULDER,ELBOW"])).unwrap();
    let (start, _) = two.reset(Some(1), &ResetOptions::default()).unwrap();
    let mut moved = start.clone();
    for _ in 0..5 {
        moved = two.step(&[1.0, 0.0, 0.0]).unwrap().obs;
    }
    // SHOULDER and ELBOW move in the arm's vertical plane: no sideways motion (y) beyond
    // the few µm that PyBullet's iterative motor solve lets the held joints drift, but the
    // end effector does move.
    assert!(
        (moved[1] - start[1]).abs() < 1e-4,
        "y moved: {start:?} -> {moved:?}"
    );
    assert!((moved[0] - start[0]).abs() + (moved[2] - start[2]).abs() > 0.01);
    let Err(e) = make("PandaReach-v0", &pairs(&["dof=NOSE"])) else {
        panic!("dof=NOSE accepted")
    };
    assert!(e.to_string().contains("NOSE"), "{e}");
}
