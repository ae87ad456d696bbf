//! Env throughput (`praxis env bench`): physics steps/s, env steps/s of the reach tasks
//! (dynamic and reset-based) and vector-env scaling, measured under seeded random actions.

use std::time::Instant;

use crate::{BoxSpace, Env, EnvError, ResetOptions, Schedule, VectorEnv, make, parse_pairs};

/// What [`env_throughput`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvThroughput {
    /// Env steps per measurement (the base of each one's step count).
    pub steps: usize,
    /// 1/240 s world steps of the 9-DoF Panda under position control on rapier
    /// (`physics=rapier`), per second.
    pub physics_steps_per_s: f64,
    /// The 7-DoF reach task at 0.04 s per env step (10 × 0.004 s physics steps) on rapier.
    pub reach_env_steps_per_s: f64,
    /// The same task on 2 × 0.02 s physics steps (rapier).
    pub reach_env_steps_per_s_0_02: f64,
    /// The 10 × 0.004 s task on the joint-space backend (`physics=articulated`).
    pub reach_env_steps_per_s_articulated: f64,
    /// The task at panda-gym's own resolution, 20 × 2 ms, on the joint-space backend.
    pub reach_env_steps_per_s_articulated_2ms: f64,
    /// `PandaReach-v0` on its defaults.
    pub panda_reach_v0_steps_per_s: f64,
    /// The reach task, reset-based simulation.
    pub reach_env_steps_per_s_reset_based: f64,
    /// A vector env of four reach tasks on one thread.
    pub vector4_steps_per_s_1_thread: f64,
    /// The same on two threads.
    pub vector4_steps_per_s_2_threads: f64,
}

impl EnvThroughput {
    /// The figures by name, in order, with the derived ratios.
    pub fn figures(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("physics_steps_per_s", self.physics_steps_per_s),
            ("reach_env_steps_per_s", self.reach_env_steps_per_s),
            (
                "reach_env_steps_per_s_0_02",
                self.reach_env_steps_per_s_0_02,
            ),
            (
                "reach_env_steps_per_s_articulated",
                self.reach_env_steps_per_s_articulated,
            ),
            (
                "reach_env_steps_per_s_articulated_2ms",
                self.reach_env_steps_per_s_articulated_2ms,
            ),
            (
                "panda_reach_v0_steps_per_s",
                self.panda_reach_v0_steps_per_s,
            ),
            (
                "reach_env_steps_per_s_reset_based",
                self.reach_env_steps_per_s_reset_based,
            ),
            (
                "reset_based_speedup",
                self.reach_env_steps_per_s_reset_based / self.reach_env_steps_per_s,
            ),
            (
                "vector4_steps_per_s_1_thread",
                self.vector4_steps_per_s_1_thread,
            ),
            (
                "vector4_steps_per_s_2_threads",
                self.vector4_steps_per_s_2_threads,
            ),
            (
                "vector_scaling_2_threads",
                self.vector4_steps_per_s_2_threads / self.vector4_steps_per_s_1_thread,
            ),
        ]
    }
}

/// Env steps per second of `steps` seeded random actions (reset when an episode ends).
pub fn steps_per_second(env: &mut dyn Env, steps: usize, seed: u64) -> Result<f64, EnvError> {
    env.reset(Some(seed), &ResetOptions::default())?;
    env.action_space_mut().seed(seed);
    let actions: Vec<Vec<f64>> = (0..steps)
        .map(|_| env.action_space_mut().sample())
        .collect();
    let start = Instant::now();
    for a in &actions {
        let s = env.step(a)?;
        if s.terminated || s.truncated {
            env.reset(None, &ResetOptions::default())?;
        }
    }
    Ok(steps as f64 / start.elapsed().as_secs_f64())
}

/// Measure with `steps` (at least 10) env steps per measurement (physics: 5×, the cheap
/// tasks: 4× or 20×).
pub fn env_throughput(steps: usize) -> Result<EnvThroughput, EnvError> {
    let n = steps.max(10);
    // Physics alone: one env step = one 1/240 s world step (PyBullet's default).
    let physics_cfg = parse_pairs(&[
        "control=position",
        "frame_skip=1",
        "max_episode_steps=0",
        "physics=rapier",
    ])?;
    let mut physics = make("PandaTargetEnv-v0", &physics_cfg)?;
    // A reach task with panda-gym's 0.04 s per step (PandaReachJoints-v3: 20 × 1/500 s).
    let reach = [
        "timestep=0.004",
        "frame_skip=10",
        "dof=SHOULDER_ROT,SHOULDER,ELBOW_START_ROT,ELBOW,ELBOW_END_ROT,WRIST,WRIST_ROT",
        "max_episode_steps=50",
    ];
    let mut rapier_cfg = reach.to_vec();
    rapier_cfg.push("physics=rapier");
    let mut dynamic = make("PandaTargetEnv-v0", &parse_pairs(&rapier_cfg)?)?;
    // The same task on two 0.02 s physics steps (the controller's gains are discretised
    // exactly, so the response hardly depends on the step).
    let mut coarse_cfg = rapier_cfg.clone();
    coarse_cfg.retain(|p| !p.starts_with("timestep=") && !p.starts_with("frame_skip="));
    coarse_cfg.extend(["timestep=0.02", "frame_skip=2"]);
    let mut coarse = make("PandaTargetEnv-v0", &parse_pairs(&coarse_cfg)?)?;
    let mut joint_space_cfg = reach.to_vec();
    joint_space_cfg.push("physics=articulated");
    let mut joint_space = make("PandaTargetEnv-v0", &parse_pairs(&joint_space_cfg)?)?;
    let mut fine_cfg = joint_space_cfg.clone();
    fine_cfg.retain(|p| !p.starts_with("timestep=") && !p.starts_with("frame_skip="));
    fine_cfg.extend(["timestep=0.002", "frame_skip=20"]);
    let mut fine = make("PandaTargetEnv-v0", &parse_pairs(&fine_cfg)?)?;
    let mut ee = make("PandaReach-v0", &[])?;
    let mut rbs_cfg = reach.to_vec();
    rbs_cfg.push("sim=reset-based");
    let mut rbs = make("PandaTargetEnv-v0", &parse_pairs(&rbs_cfg)?)?;
    // Vector env scaling over rayon threads.
    let vec_sps = |threads: usize| -> Result<f64, EnvError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| EnvError::Threads(e.to_string()))?;
        pool.install(|| {
            // Always across the threads: this measures how a step scales over them.
            let mut v = VectorEnv::new(4, |_| make("PandaTargetEnv-v0", &parse_pairs(&reach)?))?
                .with_schedule(Schedule::Parallel);
            v.reset(Some(3))?;
            let one = v.envs()[0].action_space();
            let mut space = BoxSpace::new(one.low().repeat(4), one.high().repeat(4));
            space.seed(3);
            let steps = n / 4;
            let actions: Vec<Vec<f64>> = (0..steps).map(|_| space.sample()).collect();
            let start = Instant::now();
            for act in &actions {
                v.step(act)?;
            }
            Ok((steps * 4) as f64 / start.elapsed().as_secs_f64())
        })
    };
    Ok(EnvThroughput {
        steps: n,
        physics_steps_per_s: steps_per_second(physics.as_mut(), n * 5, 0)?,
        reach_env_steps_per_s: steps_per_second(dynamic.as_mut(), n, 1)?,
        reach_env_steps_per_s_0_02: steps_per_second(coarse.as_mut(), n * 4, 1)?,
        reach_env_steps_per_s_articulated: steps_per_second(joint_space.as_mut(), n * 4, 1)?,
        reach_env_steps_per_s_articulated_2ms: steps_per_second(fine.as_mut(), n * 2, 1)?,
        panda_reach_v0_steps_per_s: steps_per_second(ee.as_mut(), n * 4, 1)?,
        reach_env_steps_per_s_reset_based: steps_per_second(rbs.as_mut(), n * 20, 2)?,
        vector4_steps_per_s_1_thread: vec_sps(1)?,
        vector4_steps_per_s_2_threads: vec_sps(2)?,
    })
}
