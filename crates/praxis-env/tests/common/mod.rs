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
