//! The Gymnasium contract on praxis's envs: observation layouts, seeding, determinism, spaces, bad actions, the registry, wrappers.

mod common;

use praxis_env::wrappers::{ClipAction, NormalizeObservation, RecordEpisodeStatistics, TimeLimit};
use praxis_env::{BoxSpace, Env, EnvError, ResetOptions, make};

use common::*;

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
fn same_seed_gives_bitwise_identical_trajectories() {
    let mut a = target_env(&["control=velocity"]);
    let mut b = target_env(&["control=velocity"]);
    assert_eq!(rollout(&mut a, 3, 60), rollout(&mut b, 3, 60));
    assert_ne!(rollout(&mut a, 3, 20), rollout(&mut b, 4, 20));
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
    // The registry's own key is among the known ones, for every env.
    assert!(e.to_string().contains("max_episode_steps"), "{e}");
    let e = make("PointReach-v0", &pairs(&["colour=red"]))
        .err()
        .unwrap();
    assert!(e.to_string().contains("(known: max_episode_steps)"), "{e}");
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

/// Every registered spec's render metadata is what its env built on the default config
/// reports (Python registers the ids from the specs without building an env).
#[test]
fn every_spec_carries_its_envs_render_metadata() {
    use praxis_env::{REGISTRY, RenderMode};
    for spec in REGISTRY {
        let env = make(spec.id, &[]).unwrap();
        let meta = env.metadata();
        let modes: Vec<RenderMode> = meta
            .render_modes
            .iter()
            .copied()
            .filter(|m| *m != RenderMode::None)
            .collect();
        assert_eq!(modes, spec.render_modes, "{}", spec.id);
        assert!(
            (meta.render_fps - spec.render_fps).abs() < 1e-9,
            "{}: {} against the spec's {}",
            spec.id,
            meta.render_fps,
            spec.render_fps
        );
    }
}

/// PointGoal-v0, the goal-conditioned smoke env: observation, achieved and desired goal
/// end to end, the sparse reward as its `compute_reward`, success ending the episode.
#[test]
fn point_goal_is_point_reach_goal_conditioned() {
    let mut env = praxis_env::make("PointGoal-v0", &[]).unwrap();
    let d = env.goal().unwrap().observation_dict().clone();
    assert_eq!(d.flat_dim(), 6);
    let (obs, _) = env
        .reset(
            Some(1),
            &ResetOptions {
                target: Some([0.3, 0.0, 0.0]),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(&obs[0..2], &obs[2..4], "the achieved goal is the position");
    assert_eq!(&obs[4..6], &[0.3, 0.0]);
    let mut last = None;
    for _ in 0..40 {
        let (p, g) = (&last.as_ref().unwrap_or(&obs)[2..4], [0.3, 0.0]);
        let a = [(g[0] - p[0]) * 10.0, (g[1] - p[1]) * 10.0].map(|x: f64| x.clamp(-1.0, 1.0));
        let step = env.step(&a).unwrap();
        let goal = env.goal().unwrap();
        let r = goal.compute_reward(&step.obs[2..4], &step.obs[4..6], &step.info);
        assert_eq!(step.reward, r);
        if step.terminated {
            assert_eq!(step.reward, 0.0);
            return;
        }
        assert_eq!(step.reward, -1.0);
        last = Some(step.obs);
    }
    panic!("the proportional controller never reached the goal");
}
