//! PandaEnv-v0 and PandaTargetEnv-v0: targets, termination, reset-based steps, rewards, blow-ups, rendering, the two physics backends.

mod common;

use praxis_env::{Env, EnvError, ResetOptions, make};
use praxis_robot::KinematicTree;

use common::*;

#[test]
fn reachable_targets_lie_on_the_enabled_joints_workspace() {
    let mut env = target_env(&["dof=SHOULDER"]);
    let panda = praxis_robot::bundled::panda();
    let kin = KinematicTree::new(&panda);
    let mut frames = kin.frames_buffer();
    let (lo, hi) = panda.sampling_range(1);
    let arc: Vec<[f64; 3]> = (0..=20000)
        .map(|k| {
            let mut q = panda.rest_pose().to_vec();
            q[1] = lo + (hi - lo) * k as f64 / 20000.0;
            let t = kin
                .forward_link(&q, panda.end_effector(), &mut frames)
                .unwrap()
                .translation;
            [t.x, t.y, t.z]
        })
        .collect();
    for seed in 0..10 {
        let (_, info) = env.reset(Some(seed), &ResetOptions::default()).unwrap();
        let t = info.get_vector("target").unwrap();
        let d = arc
            .iter()
            .map(|p| ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2) + (p[2] - t[2]).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min);
        assert!(d < 1e-3, "target {t:?} is {d} m from the shoulder's arc");
        assert!(t[2] >= 0.0 && t[2] < 0.5);
    }
}

#[test]
fn folding_the_elbow_terminates_with_the_colliding_pair() {
    for sim in ["sim=reset-based", "sim=dynamic"] {
        let mut env = target_env(&[sim]);
        env.reset(Some(0), &ResetOptions::default()).unwrap();
        let action = [0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.04, 0.04];
        let mut ended = None;
        for _ in 0..100 {
            let s = env.step(&action).unwrap();
            if s.terminated {
                ended = Some(s);
                break;
            }
        }
        let s = ended.unwrap_or_else(|| panic!("{sim}: no termination"));
        let pair = s.info.get_text("collision").unwrap();
        assert!(pair.contains(" / "), "{sim}: {pair}");
        assert!(matches!(
            env.step(&action),
            Err(EnvError::NeedsReset { .. })
        ));
    }
}

#[test]
fn reaching_through_the_floor_terminates() {
    let mut env = target_env(&["sim=reset-based"]);
    env.reset(Some(0), &ResetOptions::default()).unwrap();
    let s = env
        .step(&[0.0, 1.8, 0.0, -0.1, 0.0, 1.5, 0.0, 0.04, 0.04])
        .unwrap();
    assert!(s.terminated);
    assert!(
        s.info
            .get_text("collision")
            .unwrap()
            .contains("below the floor"),
        "{:?}",
        s.info
    );
}

#[test]
fn reset_based_step_lands_on_the_fk_of_the_action_and_dynamic_converges_to_it() {
    let action = [0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.6, 0.02, 0.02];
    let panda = praxis_robot::bundled::panda();
    let kin = KinematicTree::new(&panda);
    let mut frames = kin.frames_buffer();
    let fk = kin
        .forward_link(&action, panda.end_effector(), &mut frames)
        .unwrap()
        .translation;
    let mut rbs = target_env(&["sim=reset-based"]);
    rbs.reset(Some(0), &ResetOptions::default()).unwrap();
    let s = rbs.step(&action).unwrap();
    let g = s.info.get_vector("gripper").unwrap();
    assert!((g[0] - fk.x).abs() < 1e-12 && (g[2] - fk.z).abs() < 1e-12);
    assert_eq!(s.info.get_number("energy"), Some(0.0));
    let mut dynamic = target_env(&[]);
    dynamic.reset(Some(0), &ResetOptions::default()).unwrap();
    let mut last = None;
    for _ in 0..60 {
        last = Some(dynamic.step(&action).unwrap());
    }
    let s = last.unwrap();
    let g = s.info.get_vector("gripper").unwrap();
    let d = ((g[0] - fk.x).powi(2) + (g[1] - fk.y).powi(2) + (g[2] - fk.z).powi(2)).sqrt();
    assert!(d < 0.01, "dynamic gripper {g:?} vs FK {fk}: {d} m");
    assert!(
        s.info.get_number("distance").is_some() && s.info.get_number("reward_distance").is_some()
    );
}

#[test]
fn reward_terms_are_named_and_add_up() {
    let mut env = target_env(&[
        "reward=distance-energy",
        "w_max=2",
        "k=0.5",
        "control=velocity",
    ]);
    env.reset(Some(1), &ResetOptions::default()).unwrap();
    let mut moved = false;
    for _ in 0..10 {
        let s = env
            .step(&[1.0, 1.0, -1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0])
            .unwrap();
        let (rd, re) = (
            s.info.get_number("reward_distance").unwrap(),
            s.info.get_number("reward_energy").unwrap(),
        );
        assert!((s.reward - (rd + re)).abs() < 1e-12);
        assert!((rd - (1.0 - s.info.get_number("distance").unwrap())).abs() < 1e-12);
        assert!((-0.5..=0.0).contains(&re));
        moved |= s.info.get_number("energy").unwrap() > 0.0;
    }
    assert!(moved, "velocity commands spend energy");
    let mut lift = make("PandaEnv-v0", &[]).unwrap();
    lift.reset(Some(0), &ResetOptions::default()).unwrap();
    let s = lift.step(&praxis_robot::bundled::PANDA_REST).unwrap();
    let z = s.info.get_vector("gripper").unwrap()[2];
    assert!((s.info.get_number("reward_lift").unwrap() - z).abs() < 1e-12);
}

#[test]
fn a_physics_blow_up_ends_the_episode_with_info() {
    // rapier's multibody blows up from absurd velocities; the joint-space backend stops
    // every joint on its limit instead (its stops are inelastic).
    let mut env = target_env(&["control=velocity", "physics=rapier"]);
    let options = ResetOptions {
        initial_velocities: Some(vec![1e30; 9]),
        ..Default::default()
    };
    env.reset(Some(0), &options).unwrap();
    let s = env.step(&[0.0; 9]).unwrap();
    assert!(s.terminated);
    assert!(
        s.info
            .get_text("physics_blow_up")
            .unwrap()
            .contains("non-finite"),
        "{:?}",
        s.info
    );
}

#[test]
fn rgb_array_renders_the_arm_and_gif_recording_round_trips() {
    let mut env = target_env(&[
        "render_mode=rgb_array",
        "width=96",
        "height=72",
        "sim=reset-based",
    ]);
    env.reset(Some(0), &ResetOptions::default()).unwrap();
    let rest = env.render().unwrap().unwrap();
    assert_eq!(
        (rest.width, rest.height, rest.data.len()),
        (96, 72, 96 * 72 * 3)
    );
    // The robot's white links are in the picture: bright pixels that the empty scene lacks.
    let mut empty = target_env(&[
        "render_mode=rgb_array",
        "width=96",
        "height=72",
        "sim=reset-based",
        "camera_eye=0,0,-5",
        "camera_target=0,0,-6",
    ]);
    empty.reset(Some(0), &ResetOptions::default()).unwrap();
    assert_ne!(rest, empty.render().unwrap().unwrap());
    let s = env
        .step(&[1.2, 0.3, 0.0, -1.5, 0.0, 1.5, 0.0, 0.04, 0.04])
        .unwrap();
    assert!(!s.terminated);
    let moved = env.render().unwrap().unwrap();
    let changed = rest
        .data
        .iter()
        .zip(&moved.data)
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > 100,
        "moving the arm changes the picture ({changed} bytes)"
    );
    let dir = std::env::temp_dir().join(format!("praxis-env-gif-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("episode.gif");
    let mut rec = praxis_env::render::GifRecorder::create(&path, 96, 72, 25.0).unwrap();
    for img in [&rest, &moved, &rest] {
        rec.push(img).unwrap();
    }
    assert!(rec.push(&praxis_env::RgbImage::new(10, 10)).is_err());
    rec.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    let mut decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(&path).unwrap())
        .unwrap();
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(frames, 3);
    let png_path = dir.join("frame.png");
    praxis_env::render::save_png(&rest, &png_path).unwrap();
    assert_eq!(&std::fs::read(&png_path).unwrap()[1..4], b"PNG");
    // No render mode: nothing.
    let mut plain = target_env(&[]);
    plain.reset(Some(0), &ResetOptions::default()).unwrap();
    assert!(plain.render().unwrap().is_none());
}

/// Every rendering env draws its target so that a person sees it at 320 × 240: an opaque
/// saturated green sphere of at least 150 pixels, in the first frame and after steps.
#[test]
fn rendered_targets_are_visible() {
    let green = |img: &praxis_env::RgbImage| {
        img.data
            .chunks(3)
            .filter(|p| p[1] as i32 > p[0] as i32 + 50 && p[1] as i32 > p[2] as i32 + 50)
            .count()
    };
    for (id, config) in [
        ("PandaTargetEnv-v0", vec!["render_mode=rgb_array"]),
        (
            "PandaTargetEnv-v0",
            vec!["render_mode=rgb_array", "sim=reset-based"],
        ),
        ("PandaReach-v0", vec!["render_mode=rgb_array"]),
    ] {
        let mut env = make(id, &pairs(&config)).unwrap();
        for seed in 0..3 {
            env.reset(Some(seed), &ResetOptions::default()).unwrap();
            let img = env.render().unwrap().unwrap();
            assert_eq!((img.width, img.height), (320, 240));
            let n = green(&img);
            assert!(n >= 150, "{id} {config:?} seed {seed}: {n} target pixels");
            env.step(&vec![0.0; env.action_space().dim()]).unwrap();
            assert!(
                green(&env.render().unwrap().unwrap()) >= 150,
                "{id} after a step"
            );
        }
    }
}

/// `physics=articulated` runs PandaTargetEnv on praxis's joint-space backend with
/// the same controller: the same actions move the arm as on rapier (joint angles within
/// 20 mrad after 1 s of position targets; first-order integrators at 1/240 s), the
/// disabled joints stay welded, and the energy bookkeeping agrees within 10 %.
#[test]
fn articulated_physics_moves_the_arm_as_rapier() {
    let run = |physics: &str| {
        let mut env = target_env(&["dof=SHOULDER,ELBOW", &format!("physics={physics}")]);
        let (obs0, _) = env.reset(Some(2), &ResetOptions::default()).unwrap();
        let (mut energy, mut last) = (0.0, obs0.clone());
        for k in 0..24 {
            let a = if k < 12 { [0.4, -1.2] } else { [-0.3, -0.8] };
            let s = env.step(&a).unwrap();
            assert!(!s.terminated, "{physics}: {:?}", s.info);
            energy += s.info.get_number("energy").unwrap();
            last = s.obs;
        }
        (obs0, last, energy)
    };
    let (r0, rapier, e_rapier) = run("rapier");
    let (a0, articulated, e_articulated) = run("articulated");
    assert_eq!(r0, a0, "the same start");
    for k in 0..2 {
        assert!(
            (rapier[k] - articulated[k]).abs() < 0.02,
            "joint {k}: rapier {} articulated {}",
            rapier[k],
            articulated[k]
        );
    }
    assert!(
        (e_rapier - e_articulated).abs() < 0.1 * e_rapier,
        "energy {e_rapier} vs {e_articulated}"
    );
    let Err(e) = make("PandaTargetEnv-v0", &pairs(&["physics=bullet"])) else {
        panic!("bad physics accepted")
    };
    assert!(e.to_string().contains("physics"), "{e}");
}

/// PandaEnv-v0 starts at rest at the rest pose whatever the seed; `initial_joints` varies
/// the start.
#[test]
fn panda_env_starts_at_rest_for_every_seed_and_initial_joints_vary_it() {
    let mut env = make("PandaEnv-v0", &[]).unwrap();
    let (a, _) = env.reset(Some(1), &ResetOptions::default()).unwrap();
    let (b, _) = env.reset(Some(2), &ResetOptions::default()).unwrap();
    assert_eq!(a, b);
    let mut q = praxis_robot::bundled::panda().rest_pose().to_vec();
    q[0] += 0.3;
    let options = ResetOptions {
        initial_joints: Some(q),
        ..Default::default()
    };
    let (c, _) = env.reset(Some(1), &options).unwrap();
    assert_ne!(a, c);
}
