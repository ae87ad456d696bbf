//! The vector env and rollouts: thread-count independence, same-step autoreset, rollouts against stepping by hand.

mod common;

use praxis_env::{AutoresetMode, BoxSpace, Env, Schedule, VectorEnv, make};

use common::*;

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
                resets += s.autoreset.iter().filter(|&&r| r).count();
            }
            (out, resets)
        })
    };
    let (one, resets) = run(1);
    assert!(resets >= 3, "episodes of 5 steps autoreset: {resets}");
    assert_eq!(one, run(2).0);
}

/// A vector env's own pool (`with_threads`) steps on that many threads, whatever the
/// global pool, and gives the same numbers as the global pool; 0 threads is an error.
#[test]
fn own_threads_step_on_their_pool_and_change_no_number() {
    let run = |threads: Option<usize>| {
        let mut v = VectorEnv::new(4, |_| make("PandaPush-v3", &[])).unwrap();
        if let Some(t) = threads {
            v = v.with_threads(t).unwrap();
            assert_eq!(v.threads(), t);
        }
        let (mut out, _) = v.reset(Some(3)).unwrap();
        let mut space = BoxSpace::uniform(4 * v.act_dim(), -1.0, 1.0);
        space.seed(9);
        for _ in 0..6 {
            out.extend(v.step(&space.sample()).unwrap().obs);
        }
        out
    };
    let global = run(None);
    assert_eq!(global, run(Some(1)));
    assert_eq!(global, run(Some(3)));
    let v = VectorEnv::new(1, |_| make("PointReach-v0", &[])).unwrap();
    let err = v.with_threads(0).unwrap_err().to_string();
    assert!(err.contains("at least 1"), "{err}");
}

/// Every schedule (the worker threads, the calling thread, the adaptive choice between
/// them, which switches as it measures) gives the same numbers, autoresets included.
#[test]
fn every_schedule_gives_the_same_numbers() {
    let run = |schedule: Schedule| {
        let mut v = VectorEnv::new(3, |_| {
            make("PointReach-v0", &pairs(&["max_episode_steps=4"]))
        })
        .unwrap()
        .with_threads(2)
        .unwrap()
        .with_schedule(schedule);
        assert_eq!(v.schedule(), schedule);
        let (mut out, _) = v.reset(Some(21)).unwrap();
        let mut space = BoxSpace::uniform(3 * v.act_dim(), -1.0, 1.0);
        space.seed(2);
        let mut resets = 0;
        // Enough steps for the adaptive schedule to measure both ways and retry.
        for _ in 0..80 {
            let s = v.step(&space.sample()).unwrap();
            out.extend(&s.obs);
            out.extend(&s.rewards);
            resets += s.autoreset.iter().filter(|&&r| r).count();
        }
        (out, resets)
    };
    let (parallel, resets) = run(Schedule::Parallel);
    assert!(resets >= 30, "episodes of 4 steps autoreset: {resets}");
    assert_eq!(parallel, run(Schedule::Serial).0);
    assert_eq!(parallel, run(Schedule::Adaptive).0);
    assert_eq!(Schedule::default(), Schedule::Adaptive);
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
            assert!(r.autoreset.iter().all(|&x| x));
            assert!(
                r.infos.iter().all(|i| !i.contains("autoreset")),
                "no info key"
            );
            assert_eq!(r.obs, s.obs, "both reset to the same next episode");
        }
    }
    // The next step of same-step mode is a real transition.
    let s = same.step(&a).unwrap();
    assert!(s.autoreset.iter().all(|&x| !x));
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
