//! Integration tests of praxis-env: the Gymnasium contract, seeding, determinism, vector
//! envs, termination, bad actions, wrappers and the registry.

use praxis_env::wrappers::{ClipAction, NormalizeObservation, RecordEpisodeStatistics, TimeLimit};
use praxis_env::{AutoresetMode, BoxSpace, Env, EnvError, ResetOptions, VectorEnv, make};
use praxis_robot::KinematicTree;

fn pairs(items: &[&str]) -> Vec<(String, String)> {
    praxis_env::parse_pairs(items).unwrap()
}

fn target_env(extra: &[&str]) -> Box<dyn Env> {
    make("PandaTargetEnv-v0", &pairs(extra)).unwrap()
}

#[test]
fn observation_layout_follows_eq_2_3_and_2_5() {
    let mut env = make("PandaEnv-v0", &[]).unwrap();
    let (obs, _) = env.reset(Some(0), &ResetOptions::default()).unwrap();
    assert_eq!(obs.len(), 18, "(θ, τ) of 9 joints");
    assert_eq!(env.action_space().dim(), 9);
    let mut env = target_env(&["dof=SHOULDER,ELBOW"]);
    let (obs, info) = env.reset(Some(0), &ResetOptions::default()).unwrap();
    assert_eq!(obs.len(), 2 + 2 + 3, "(θ, τ, target) with 2 DoF");
    assert_eq!(&obs[4..], info.get_vector("target").unwrap());
    assert!(env.observation_space().contains(&obs), "{obs:?}");
    // observe_gripper appends the gripper position and target − gripper.
    let mut env = target_env(&["dof=SHOULDER,ELBOW", "observe_gripper=true"]);
    let (obs, _) = env.reset(Some(0), &ResetOptions::default()).unwrap();
    assert_eq!(obs.len(), 7 + 6);
    let step = env.step(&[0.1, -0.1]).unwrap();
    let gripper = step.info.get_vector("gripper").unwrap();
    let target = &step.obs[4..7];
    for k in 0..3 {
        assert!((step.obs[7 + k] - gripper[k]).abs() < 1e-12);
        assert!((step.obs[10 + k] - (target[k] - gripper[k])).abs() < 1e-12);
    }
    assert!(env.observation_space().contains(&step.obs));
}

#[test]
fn reset_seeding_semantics() {
    let mut env = target_env(&[]);
    let t = |env: &mut Box<dyn Env>, seed| {
        env.reset(seed, &ResetOptions::default())
            .unwrap()
            .1
            .get_vector("target")
            .unwrap()
            .to_vec()
    };
    let a1 = t(&mut env, Some(7));
    let a2 = t(&mut env, None);
    let a3 = t(&mut env, None);
    assert_ne!(a1, a2, "reset(None) continues the stream");
    assert_ne!(a2, a3);
    assert_eq!(t(&mut env, Some(7)), a1, "re-seeding restarts it");
    assert_eq!(t(&mut env, None), a2);
    assert_ne!(t(&mut env, Some(8)), a1);
    for v in [&a1, &a2, &a3] {
        assert!(
            v[0] >= -0.5 && v[0] < 0.5 && v[1] >= -0.5 && v[1] < 0.5 && v[2] >= 0.0 && v[2] < 0.5,
            "Eq 2.4 box: {v:?}"
        );
    }
}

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

fn rollout(env: &mut Box<dyn Env>, seed: u64, steps: usize) -> Vec<f64> {
    let (mut out, _) = env.reset(Some(seed), &ResetOptions::default()).unwrap();
    env.action_space_mut().seed(seed);
    for _ in 0..steps {
        let a = env.action_space_mut().sample();
        let s = env.step(&a).unwrap();
        out.extend(&s.obs);
        out.push(s.reward);
        if s.terminated || s.truncated {
            let (o, _) = env.reset(None, &ResetOptions::default()).unwrap();
            out.extend(o);
        }
    }
    out
}

#[test]
fn same_seed_gives_bitwise_identical_trajectories() {
    let mut a = target_env(&["control=velocity"]);
    let mut b = target_env(&["control=velocity"]);
    assert_eq!(rollout(&mut a, 3, 60), rollout(&mut b, 3, 60));
    assert_ne!(rollout(&mut a, 3, 20), rollout(&mut b, 4, 20));
}

#[test]
fn vector_env_is_identical_for_one_and_two_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut v = VectorEnv::new(3, |_| {
                make(
                    "PandaTargetEnv-v0",
                    &pairs(&[
                        "dof=SHOULDER,ELBOW",
                        "control=velocity",
                        "max_episode_steps=5",
                    ]),
                )
            })
            .unwrap();
            let (mut out, _) = v.reset(Some(11)).unwrap();
            let mut space = BoxSpace::uniform(6, -1.0, 1.0);
            space.seed(5);
            let mut resets = 0;
            for _ in 0..12 {
                let s = v.step(&space.sample()).unwrap();
                out.extend(&s.obs);
                out.extend(&s.rewards);
                resets += s.infos.iter().filter(|i| i.contains("autoreset")).count();
            }
            (out, resets)
        })
    };
    let (one, resets) = run(1);
    assert!(resets >= 3, "episodes of 5 steps autoreset: {resets}");
    assert_eq!(one, run(2).0);
}

/// Same-step autoreset: the step that ends an episode already returns the next episode's
/// first observation, with the last one in `final_obs` and the ending step's info; no step
/// is spent on the reset.
#[test]
fn same_step_autoreset_returns_the_final_observation() {
    let make_v = |mode| {
        VectorEnv::new(2, |_| {
            make("PointReach-v0", &pairs(&["max_episode_steps=3"]))
        })
        .unwrap()
        .with_autoreset(mode)
    };
    let mut same = make_v(AutoresetMode::SameStep);
    let mut next = make_v(AutoresetMode::NextStep);
    assert_eq!(same.autoreset(), AutoresetMode::SameStep);
    same.reset(Some(4)).unwrap();
    next.reset(Some(4)).unwrap();
    let a = vec![0.5; 2 * same.act_dim()];
    for t in 0..3 {
        let (s, n) = (same.step(&a).unwrap(), next.step(&a).unwrap());
        assert_eq!(s.rewards, n.rewards, "step {t}");
        if t < 2 {
            assert_eq!(s.obs, n.obs);
            assert!(s.final_obs.iter().all(Option::is_none));
        } else {
            // Truncated here: next-step mode returns the final observation now and resets
            // on the next call; same-step mode returns it in final_obs.
            assert!(s.truncated.iter().all(|&x| x));
            for e in 0..2 {
                let d = same.obs_dim();
                assert_eq!(s.final_obs[e].as_deref(), Some(&n.obs[e * d..(e + 1) * d]));
            }
            assert_ne!(s.obs, n.obs);
            let r = next.step(&a).unwrap();
            assert!(r.infos.iter().all(|i| i.contains("autoreset")));
            assert_eq!(r.obs, s.obs, "both reset to the same next episode");
        }
    }
    // The next step of same-step mode is a real transition.
    let s = same.step(&a).unwrap();
    assert!(s.infos.iter().all(|i| !i.contains("autoreset")));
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
fn bad_actions_are_clear_errors() {
    let mut env = target_env(&[]);
    assert!(matches!(
        env.step(&[0.0; 9]),
        Err(EnvError::NeedsReset { .. })
    ));
    env.reset(Some(0), &ResetOptions::default()).unwrap();
    assert!(matches!(
        env.step(&[0.0; 3]),
        Err(EnvError::ActionShape {
            expected: 9,
            got: 3
        })
    ));
    let mut a = praxis_robot::bundled::PANDA_REST;
    a[2] = f64::NAN;
    let e = env.step(&a).unwrap_err();
    assert!(matches!(e, EnvError::ActionNotFinite { index: 2, .. }));
    assert_eq!(e.to_string(), "action[2] is not finite: NaN");
    // The env is still usable after a rejected action.
    env.step(&praxis_robot::bundled::PANDA_REST).unwrap();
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
fn spaces_sample_within_bounds_and_contain() {
    let mut space = BoxSpace::new(
        vec![-1.0, 0.0, f64::NEG_INFINITY, 2.0],
        vec![1.0, 0.5, f64::INFINITY, f64::INFINITY],
    );
    space.seed(3);
    let samples: Vec<Vec<f64>> = (0..1000).map(|_| space.sample()).collect();
    assert!(samples.iter().all(|s| space.contains(s)));
    space.seed(3);
    assert_eq!(space.sample(), samples[0], "seeded sampler");
    assert!(!space.contains(&[0.0, 0.6, 0.0, 3.0]));
    assert!(!space.contains(&[0.0, 0.1, f64::NAN, 3.0]));
    assert!(!space.contains(&[0.0]));
    let env = target_env(&["control=velocity", "dof=WRIST"]);
    assert_eq!(env.action_space().high(), &[2.61]);
}

#[test]
fn registry_rejects_unknown_ids_keys_and_values() {
    assert!(matches!(
        make("Nope-v9", &[]),
        Err(EnvError::UnknownEnv { .. })
    ));
    let e = make("PandaTargetEnv-v0", &pairs(&["colour=red"]))
        .err()
        .unwrap();
    assert!(matches!(e, EnvError::UnknownConfigKey { .. }), "{e}");
    let e = make("PandaTargetEnv-v0", &pairs(&["control=torque-ish"]))
        .err()
        .unwrap();
    assert!(
        e.to_string().contains("control = 'torque-ish'")
            && e.to_string().contains("expected `position` or `velocity`"),
        "{e}"
    );
    let e = make(
        "PandaTargetEnv-v0",
        &pairs(&["sim=reset-based", "control=velocity"]),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("needs control=position"), "{e}");
    assert!(make("PandaTargetEnv-v0", &pairs(&["dof=KNEE"])).is_err());
    assert!(praxis_env::parse_pairs(&["novalue"]).is_err());
}

#[test]
fn wrappers_truncate_clip_record_and_normalize() {
    let env = make("PointReach-v0", &pairs(&["max_episode_steps=0"])).unwrap();
    let mut env = RecordEpisodeStatistics::new(TimeLimit::new(ClipAction::new(env), 5));
    env.reset(
        Some(0),
        &ResetOptions {
            target: Some([0.9, 0.9, 0.0]),
            ..Default::default()
        },
    )
    .unwrap();
    let mut total = 0.0;
    for k in 0..5 {
        let s = env.step(&[-50.0, 0.0]).unwrap(); // clipped to -1
        total += s.reward;
        assert_eq!(s.truncated, k == 4);
        if k == 4 {
            assert_eq!(s.info.get_number("episode_length"), Some(5.0));
            assert!((s.info.get_number("episode_return").unwrap() - total).abs() < 1e-12);
        }
    }
    let mut norm = NormalizeObservation::new(make("PointReach-v0", &[]).unwrap(), 5.0);
    let mut all = Vec::new();
    for seed in 0..200 {
        all.push(norm.reset(Some(seed), &ResetOptions::default()).unwrap().0);
    }
    let (mean, var) = norm.statistics();
    assert!(
        mean.iter().all(|m| m.abs() < 0.15) && var.iter().all(|v| (v - 1.0 / 3.0).abs() < 0.1),
        "{mean:?} {var:?}"
    );
    assert!(all.iter().flatten().all(|v| v.abs() <= 5.0));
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

mod pitch {
    use praxis_env::tasks::pitch::{
        MotorParams, PitchWorld, PitchWorldConfig, SquareCameras, TargetSquare, fitness,
        waist_agrees,
    };

    fn quiet() -> PitchWorldConfig {
        PitchWorldConfig {
            noise_angle: 0.0,
            noise_velocity: 0.0,
            ..PitchWorldConfig::default()
        }
    }

    #[test]
    fn fitness_ranks_an_accurate_small_turn_above_a_miss() {
        let deg = |d: f64| d.to_radians();
        // An accurate pitch at a side column (8° turn) beats a straight pitch a board off.
        assert!(fitness(0.01, deg(8.0)) > fitness(0.33, 0.0));
        assert!(fitness(0.01, deg(8.0)) > fitness(0.33, deg(-3.0)));
        // Among equally accurate pitches the smaller turn wins, either direction.
        assert!(fitness(0.01, deg(2.0)) > fitness(0.01, deg(8.0)));
        assert_eq!(fitness(0.01, deg(5.0)), fitness(0.01, deg(-5.0)));
        // Closer is better at the same turn.
        assert!(fitness(0.0, deg(8.0)) > fitness(0.015, deg(8.0)));
        // With w in radians the waist term would win instead (the reason for revolutions).
        let radians = |d: f64, w: f64| 1.0 / (0.1 + d) + 200.0 / (1.0 + w.abs());
        assert!(radians(0.01, deg(8.0)) < radians(0.33, 0.0));
    }

    #[test]
    fn waist_direction_rule() {
        assert!(waist_agrees(1.0 / 6.0, 0.1)); // left target, turned left
        assert!(!waist_agrees(1.0 / 6.0, -0.1));
        assert!(waist_agrees(5.0 / 6.0, -0.1));
        assert!(!waist_agrees(5.0 / 6.0, 0.1));
        assert!(waist_agrees(0.5, 0.1) && waist_agrees(0.5, -0.1));
    }

    #[test]
    fn boards_are_numbered_left_to_right_top_to_bottom() {
        assert_eq!(TargetSquare::board_center(1), Some([1.0 / 6.0, 1.0 / 6.0]));
        assert_eq!(TargetSquare::board_center(6), Some([5.0 / 6.0, 0.5]));
        assert_eq!(TargetSquare::board_center(0), None);
        for k in 1..=9 {
            let c = TargetSquare::board_center(k).unwrap();
            assert_eq!(TargetSquare::board_at(c), Some(k));
        }
        assert_eq!(TargetSquare::board_at([1.2, 0.5]), None);
        let sq = TargetSquare::default();
        let p = sq.to_world([0.25, 0.75]);
        assert!((p[0] - 1.40).abs() < 1e-12);
        let back = sq.to_square(p[1], p[2]);
        assert!((back[0] - 0.25).abs() < 1e-12 && (back[1] - 0.75).abs() < 1e-12);
        // Left of the square as seen from the robot is +y.
        assert!(sq.to_world([0.0, 0.5])[1] > sq.to_world([1.0, 0.5])[1]);
    }

    #[test]
    fn cameras_read_within_their_pixel_resolution() {
        let sq = TargetSquare::default();
        let cams = SquareCameras::default();
        for uv in [[0.5, 0.5], [0.1, 0.9], [0.9, 0.05], [-0.2, 1.3]] {
            let r = cams.read(&sq, sq.to_world(uv)).unwrap();
            // One pixel is at most 0.6 m × 2.15 m / 400 px / 0.6 m ≈ 0.009 of the square.
            assert!(
                (r.square[0] - uv[0]).abs() < 0.01,
                "{uv:?} -> {:?}",
                r.square
            );
            assert!(
                (r.square[1] - uv[1]).abs() < 0.01,
                "{uv:?} -> {:?}",
                r.square
            );
        }
        let centre = cams.read(&sq, sq.to_world([0.5, 0.5])).unwrap();
        assert_eq!(centre.top[0], 160);
        assert_eq!(centre.side[1], 120);
        // A lob above the top camera (1.2 m over the square's top edge) cannot be imaged:
        // no reading, instead of a pinhole projection through a near-zero depth.
        let high = sq.to_world([0.5, -4.0]);
        assert!(high[2] > sq.top() + cams.top_clearance);
        assert!(cams.read(&sq, high).is_none());
    }

    #[test]
    fn a_pitch_flies_through_rapier_and_is_measured() {
        let mut w = PitchWorld::new(quiet()).unwrap();
        let mid = [0.5, 0.5, 0.8, 0.5];
        let a = w.pitch_normalized(&mid).unwrap();
        let b = w.pitch_normalized(&mid).unwrap();
        assert_eq!(a, b, "noise-free pitches repeat exactly");
        assert_eq!(w.pitches(), 2);
        assert!(a.on_square && a.board.is_some(), "{:?}", a.square);
        let c = a.crossing.unwrap();
        assert!((c[0] - 1.40).abs() < 1e-9);
        assert!(a.flight_time > 0.1 && a.flight_time < 1.0);
        // Released forward and a little above the shoulder, at a few m/s.
        assert!(a.release_velocity[0] > 2.0 && a.release_point[2] > 0.76);
        // Turning the waist to the right moves the ball right (larger x on the square).
        let right = w.pitch_normalized(&[0.5, 0.3, 0.8, 0.5]).unwrap();
        assert!(right.square[0] > a.square[0] + 0.2, "{:?}", right.square);
        assert!(right.waist_angle < 0.0);
        // A faster swing lands higher (smaller y).
        let fast = w.pitch_normalized(&[0.6, 0.5, 0.8, 0.5]).unwrap();
        assert!(fast.square[1] < a.square[1]);
    }

    #[test]
    fn air_drag_shortens_the_flight() {
        let p = MotorParams {
            velocity: 10.0,
            waist: 0.0,
            release: -0.2,
            elbow: -0.5,
        };
        let with = PitchWorld::new(quiet()).unwrap().pitch(&p).unwrap();
        let mut vacuum = quiet();
        vacuum.drag_coefficient = 0.0;
        let without = PitchWorld::new(vacuum).unwrap().pitch(&p).unwrap();
        assert_eq!(with.release_velocity, without.release_velocity);
        // Drag slows the ball: it reaches the plane later and lower.
        assert!(with.flight_time > without.flight_time);
        assert!(with.crossing.unwrap()[2] < without.crossing.unwrap()[2]);
    }

    #[test]
    fn actuator_noise_scatters_pitches_reproducibly() {
        let run = |seed| {
            let cfg = PitchWorldConfig {
                seed,
                ..PitchWorldConfig::default()
            };
            let mut w = PitchWorld::new(cfg).unwrap();
            (0..3)
                .map(|_| w.pitch_normalized(&[0.5, 0.5, 0.8, 0.5]).unwrap().square)
                .collect::<Vec<_>>()
        };
        let a = run(1);
        assert_eq!(a, run(1));
        assert_ne!(a[0], a[1]);
        assert_ne!(a, run(2));
    }

    #[test]
    fn short_balls_and_bad_input() {
        let mut w = PitchWorld::new(quiet()).unwrap();
        // Slowest swing, released early and high: lands on the floor before the square.
        let short = w.pitch_normalized(&[0.0, 0.5, 0.0, 0.5]).unwrap();
        assert!(!short.on_square && short.landing.is_some() && short.crossing.is_none());
        assert!(
            short.square[1] > 1.0,
            "below the square: {:?}",
            short.square
        );
        let e = w.pitch_normalized(&[f64::NAN, 0.5, 0.5, 0.5]).unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
        let bad = PitchWorldConfig {
            ball_mass: -1.0,
            ..PitchWorldConfig::default()
        };
        let e = PitchWorld::new(bad).unwrap_err().to_string();
        assert!(e.contains("ball_mass"), "{e}");
    }
}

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

/// `Pitch-v0`: spaces, one pitch per episode, seeding, Eq 9 and its info.
#[test]
fn pitch_env_contract() {
    use praxis_env::tasks::pitch::{TargetSquare, fitness};
    let mut env = make("Pitch-v0", &pairs(&["boards=1,3,5,7,9"])).unwrap();
    assert_eq!(env.observation_space().low(), &[0.0, 0.0]);
    assert_eq!(env.observation_space().high(), &[1.0, 1.0]);
    assert_eq!(env.action_space().dim(), 4);
    let run = |env: &mut Box<dyn Env>, seed| {
        let mut out = Vec::new();
        let (obs, _) = env.reset(Some(seed), &ResetOptions::default()).unwrap();
        for k in 0..3 {
            let obs = if k == 0 {
                obs.clone()
            } else {
                env.reset(None, &ResetOptions::default()).unwrap().0
            };
            let board = TargetSquare::board_at([obs[0], obs[1]]).unwrap();
            assert!([1, 3, 5, 7, 9].contains(&board), "{obs:?}");
            let s = env.step(&[0.0, 0.0, 0.6, 0.0]).unwrap();
            assert!(s.terminated && !s.truncated);
            assert_eq!(s.obs, obs);
            let d = s.info.get_number("distance").unwrap();
            let w = s.info.get_number("waist_angle").unwrap();
            assert_eq!(s.reward, fitness(d, w));
            let landing = s.info.get_vector("landing").unwrap();
            let dd = ((landing[0] - obs[0]).powi(2) + (landing[1] - obs[1]).powi(2)).sqrt();
            assert!((dd - d).abs() < 1e-12);
            let hit = s.info.get_number("board").unwrap();
            assert_eq!(s.info.get_flag("is_success"), Some(hit == f64::from(board)),);
            assert!(matches!(
                env.step(&[0.0; 4]),
                Err(EnvError::NeedsReset { .. })
            ));
            out.push((obs, s.reward));
        }
        out
    };
    let a = run(&mut env, 3);
    assert_eq!(a, run(&mut env, 3), "the same seed repeats exactly");
    let mut other = make("Pitch-v0", &[]).unwrap();
    let Err(e) = make("Pitch-v0", &pairs(&["boards=0,10"])) else {
        panic!("boards=0,10 accepted")
    };
    assert!(e.to_string().contains("boards"), "{e}");
    let (obs, _) = other
        .reset(
            Some(0),
            &ResetOptions {
                target: Some([0.1, 0.2, 0.0]),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(obs, vec![0.1, 0.2]);
}

/// A deterministic policy whose row i depends only on observation i, with one extra.
struct TowardsGoal;

impl praxis_env::RolloutPolicy for TowardsGoal {
    type Worker = ();
    fn extras(&self) -> usize {
        1
    }
    fn worker(&self, _: std::ops::Range<usize>) -> Self::Worker {}
    fn act(&self, _: &mut (), obs: &[f64], actions: &mut [f64], extras: &mut [f64]) {
        let (od, ad) = (obs.len() / extras.len(), actions.len() / extras.len());
        for (j, o) in obs.chunks(od).enumerate() {
            for k in 0..ad {
                // PointReach observes (position, goal): push 3× towards the goal (clipped).
                actions[j * ad + k] = 3.0 * (o[ad + k] - o[k]) + 0.3;
            }
            extras[j] = o[0];
        }
    }
}

/// `VectorEnv::rollout` equals stepping the same-step vector env by hand with the same
/// actions, for 1 and 3 threads, and its episodes are the ones that ended, in order.
#[test]
fn rollout_equals_stepping_by_hand_for_any_thread_count() {
    let make_vec = || {
        VectorEnv::new(5, |_| praxis_env::make("PointReach-v0", &[]))
            .unwrap()
            .with_autoreset(AutoresetMode::SameStep)
    };
    let (steps, policy) = (60, TowardsGoal);
    let by_hand = {
        let mut v = make_vec();
        let (mut obs, _) = v.reset(Some(11)).unwrap();
        let mut rows = Vec::new();
        for _ in 0..steps {
            let mut a = vec![0.0; 5 * v.act_dim()];
            let mut x = vec![0.0; 5];
            praxis_env::RolloutPolicy::act(&policy, &mut (), &obs, &mut a, &mut x);
            let clipped: Vec<f64> = a
                .chunks(v.act_dim())
                .flat_map(|r| v.envs()[0].action_space().clip(r))
                .collect();
            let s = v.step(&clipped).unwrap();
            rows.push((
                obs.clone(),
                a,
                x,
                s.rewards.clone(),
                s.terminated.clone(),
                s.truncated.clone(),
                s.final_obs.clone(),
            ));
            obs = s.obs;
        }
        (rows, obs)
    };
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let r = pool.install(|| {
            let mut v = make_vec();
            v.reset(Some(11)).unwrap();
            v.rollout(steps, &policy).unwrap()
        });
        let (od, ad) = (r.obs_dim, r.act_dim);
        let mut ended = 0;
        for (t, (obs, a, x, rew, term, trunc, fin)) in by_hand.0.iter().enumerate() {
            for e in 0..5 {
                let i = r.index(t, e);
                assert_eq!(
                    &r.obs[i * od..(i + 1) * od],
                    &obs[e * od..(e + 1) * od],
                    "t {t} env {e}"
                );
                assert_eq!(&r.actions[i * ad..(i + 1) * ad], &a[e * ad..(e + 1) * ad]);
                assert_eq!(r.extras[i], x[e]);
                assert_eq!(
                    (r.rewards[i], r.terminated[i], r.truncated[i]),
                    (rew[e], term[e], trunc[e])
                );
                assert_eq!(r.final_obs[i], fin[e]);
                ended += usize::from(term[e] || trunc[e]);
            }
        }
        assert_eq!(r.last_obs, by_hand.1, "{threads} threads");
        assert!(ended >= 5, "episodes must end within the rollout ({ended})");
        assert_eq!(r.episodes.len(), ended);
        assert!(
            r.episodes
                .windows(2)
                .all(|w| (w[0].step, w[0].env) < (w[1].step, w[1].env))
        );
    }
}

#[test]
fn rollout_needs_a_reset_first() {
    let mut v = VectorEnv::new(2, |_| praxis_env::make("PointReach-v0", &[])).unwrap();
    let e = v.rollout(3, &TowardsGoal).unwrap_err();
    assert!(e.to_string().contains("reset"), "{e}");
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
