//! Helpers shared by praxis-env's test binaries.
#![allow(dead_code)] // each test binary uses some of the helpers

use praxis_env::{Env, ResetOptions, make};

pub fn pairs(items: &[&str]) -> Vec<(String, String)> {
    praxis_env::parse_pairs(items).unwrap()
}

pub fn target_env(extra: &[&str]) -> Box<dyn Env> {
    make("PandaTargetEnv-v0", &pairs(extra)).unwrap()
}

pub fn rollout(env: &mut Box<dyn Env>, seed: u64, steps: usize) -> Vec<f64> {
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

/// The scripted expert's success rate on `id` over seeds 0..`seeds`; with `float32`, as
/// Python runs it (float32 observations in, float32 actions out).
pub fn expert_success_rate(id: &str, seeds: u64, float32: bool) -> f64 {
    let mut env = make(id, &[]).unwrap();
    let mut expert = praxis_env::tasks::panda_gym::Expert::new(id).unwrap();
    let limit = praxis_env::spec(id).unwrap().max_episode_steps.unwrap();
    let seen = |x: &[f64]| -> Vec<f64> {
        if float32 {
            x.iter().map(|&v| v as f32 as f64).collect()
        } else {
            x.to_vec()
        }
    };
    let mut wins = 0;
    for seed in 0..seeds {
        let (mut obs, _) = env.reset(Some(seed), &ResetOptions::default()).unwrap();
        expert.reset();
        for _ in 0..limit {
            let step = env.step(&seen(&expert.act(&seen(&obs)).unwrap())).unwrap();
            obs = step.obs;
            if step.terminated {
                wins += 1;
                break;
            }
        }
    }
    wins as f64 / seeds as f64
}

/// Each `(task, points)`: `rate(task, seeds)` within one episode of the praxis figure of
/// the Python run that recorded `statistics` (a fixture's `statistics.json`) and within
/// `points` of its panda-gym figure.
pub fn check_recorded_statistics(
    statistics: &std::path::Path,
    tasks: &[(&str, f64)],
    rate: impl Fn(&str, u64) -> f64,
) {
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(statistics).unwrap()).unwrap();
    for &(task, points) in tasks {
        let theirs = stats[task]["panda_gym"].as_f64().unwrap();
        let recorded = stats[task]["praxis"].as_f64().unwrap();
        let seeds = stats[task]["seeds"].as_u64().unwrap();
        let ours = rate(task, seeds);
        assert!(
            (ours - recorded).abs() <= 1.0 / seeds as f64 + 1e-9,
            "{task}: {ours} here, {recorded} in the recording run"
        );
        assert!(
            (ours - theirs).abs() <= points + 1e-9,
            "{task}: praxis {ours}, panda-gym {theirs}"
        );
    }
}
