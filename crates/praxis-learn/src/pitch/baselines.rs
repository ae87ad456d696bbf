//! The comparisons beyond the paper, on the same world and seed: how many pitches each
//! method needs before System-1-style single pitches hit all nine boards.
//!
//! * **PSO alone** — System 2 on each of the nine boards with no System 1: the swarm starts
//!   anywhere in the motor ranges; the test re-pitches each board's solution once.
//! * **System 1 on random pitches** — random postures are pitched, the reasonable ones that
//!   hit the square become System 1's data (landing point → parameters); the pool doubles
//!   until the nine-board test is 9/9.
//! * **PPO on `Pitch-v0`** — the `pitch` preset's PPO, one pitch per episode, trained on the
//!   training boards with Eq 9 as the reward; its deterministic policy (the mean action)
//!   takes the nine-board test every few updates, until 9/9 or `ppo_pitches` are spent.
//! * **SAC on `Pitch-v0`** — the off-policy `point` preset's SAC (64-64 networks, a
//!   gradient step per pitch), the same env, boards and reward; its deterministic policy
//!   (tanh of the mean) takes the nine-board test every [`SAC_TEST_EVERY`] pitches, until
//!   9/9 or `sac_pitches` are spent.
//! * **Ballistics + learned residual** (after TossingBot) — a drag-free ballistic model on
//!   the pitcher's kinematics gives the waist angle and swing speed for a fixed release
//!   posture; a residual, affine in the target, corrects where it aims, refitted from the
//!   errors of the training boards after every round.

use praxis_env::tasks::pitch::{PitchWorld, TargetSquare, waist_agrees};
use praxis_robot::{KinematicTree, bundled};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{
    Experience, HitRule, NetworkKind, PitchConfig, PitchError, Stage, System1, board_targets,
    remember, system2, test_policy, test_targets,
};

/// What a comparison did.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BaselineResult {
    /// The method.
    pub name: String,
    /// Pitches thrown in all (training and tests).
    pub pitches: u64,
    /// Hits of its last nine-board test.
    pub hits: usize,
    /// Whether it reached 9/9 within its budget.
    pub reached: bool,
    /// How the budget was spent.
    pub note: String,
}

/// PSO alone on each board, from a swarm anywhere in the motor ranges.
pub fn pso_alone(cfg: &PitchConfig, world: &mut PitchWorld) -> Result<BaselineResult, PitchError> {
    let start = world.pitches();
    let mut solutions = Vec::new();
    let mut data = Vec::new();
    let mut log = Vec::new();
    let mut episodes = 0;
    for (k, &t) in board_targets().iter().enumerate() {
        let mut solved = None;
        for attempt in 0..5u64 {
            episodes += 1;
            let ep = system2(
                cfg,
                [0.5; 4],
                world,
                t,
                [0.5; 4],
                cfg.seed ^ (0xA1_0000 + 16 * k as u64 + attempt),
                Stage::Baseline,
                &mut data,
                &mut log,
            )?;
            if ep.solution.is_some() {
                solved = ep.solution;
                break;
            }
        }
        solutions.push((t, solved));
    }
    let mut hits = 0;
    for (t, s) in &solutions {
        let Some(p) = s else { continue };
        let o = world.pitch_normalized(p)?;
        if HitRule::Board.hit(&o, *t) {
            hits += 1;
        }
    }
    let solved = solutions.iter().filter(|s| s.1.is_some()).count();
    Ok(BaselineResult {
        name: "PSO alone (no System 1)".into(),
        pitches: world.pitches() - start,
        hits,
        reached: hits == 9,
        note: format!(
            "{episodes} PSO episodes, {solved}/9 boards solved, then one test pitch each"
        ),
    })
}

/// System 1 trained on random pitches, the pool doubling from 16 up to 1024.
pub fn random_system1(
    cfg: &PitchConfig,
    world: &mut PitchWorld,
) -> Result<BaselineResult, PitchError> {
    let start = world.pitches();
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0xBA5E);
    let mut data: Vec<Experience> = Vec::new();
    let mut thrown = 0usize;
    let mut target = 16usize;
    let mut hits = 0;
    let mut rounds = 0;
    while target <= 1024 {
        while thrown < target {
            let p: [f64; 4] = std::array::from_fn(|_| rng.random::<f64>());
            let o = world.pitch_normalized(&p)?;
            thrown += 1;
            if o.on_square && waist_agrees(o.square[0], o.waist_angle) {
                remember(
                    &mut data,
                    Experience {
                        landed: o.square,
                        params: p,
                    },
                    cfg.accept_distance / 2.0,
                );
            }
        }
        rounds += 1;
        let epochs = System1::bounded_epochs(data.len(), cfg.finetune_epochs);
        let (s1, _) = System1::fit(cfg, NetworkKind::Dbn, &data, epochs, cfg.seed ^ 0xBA5E);
        let r = test_targets("random", &s1, world, &board_targets(), HitRule::Board)?;
        hits = r.hits();
        if hits == 9 {
            break;
        }
        target *= 2;
    }
    Ok(BaselineResult {
        name: "System 1 on random pitches".into(),
        pitches: world.pitches() - start,
        hits,
        reached: hits == 9,
        note: format!(
            "{thrown} random pitches ({} kept), {rounds} nine-board tests",
            data.len()
        ),
    })
}

/// The drag-free ballistic model on the pitcher's kinematics.
struct Ballistics {
    kin: KinematicTree,
    seat: praxis_robot::LinkId,
    square: TargetSquare,
    ranges: praxis_env::tasks::pitch::MotorRanges,
    release: f64,
    elbow: f64,
}

impl Ballistics {
    fn seat(&self, q: [f64; 3]) -> [f64; 3] {
        let mut frames = self.kin.frames_buffer();
        self.kin
            .forward_link(&q, self.seat, &mut frames)
            .map(|f| [f.translation.x, f.translation.y, f.translation.z])
            .unwrap_or([0.0; 3])
    }

    /// Release point and hand velocity per rad/s of shoulder speed.
    fn release_state(&self, waist: f64) -> ([f64; 3], [f64; 3]) {
        let h = 1e-5;
        let q = [waist, self.release, self.elbow];
        let p = self.seat(q);
        let a = self.seat([waist, self.release + h, self.elbow]);
        let b = self.seat([waist, self.release - h, self.elbow]);
        (p, std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * h)))
    }

    /// Lateral position where the drag-free path crosses the square's plane.
    fn lateral(&self, waist: f64) -> f64 {
        let (p, d) = self.release_state(waist);
        p[1] + d[1] / d[0] * (self.square.distance - p[0])
    }

    /// Parameters (scaled to [0, 1]) aimed at square point `aim`.
    fn params(&self, aim: [f64; 2]) -> [f64; 4] {
        let goal = self.square.to_world(aim);
        // Waist: bisection (the lateral crossing falls as the waist turns right).
        let (mut lo, mut hi) = (self.ranges.low[1], self.ranges.high[1]);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.lateral(mid) > goal[1] {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let waist = 0.5 * (lo + hi);
        let (p, d) = self.release_state(waist);
        let horizontal = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let run = ((goal[0] - p[0]).powi(2) + (goal[1] - p[1]).powi(2)).sqrt();
        let drop = p[2] + d[2] / horizontal * run - goal[2];
        let omega = if drop > 1e-6 {
            (0.5 * 9.81 * run * run / (horizontal * horizontal * drop)).sqrt()
        } else {
            self.ranges.high[0]
        };
        let m = praxis_env::tasks::pitch::MotorParams {
            velocity: omega,
            waist,
            release: self.release,
            elbow: self.elbow,
        };
        let x = self.ranges.normalize(&m);
        std::array::from_fn(|i| x[i].clamp(0.0, 1.0))
    }
}

/// Least-squares affine fit `r(u, v) = a·u + b·v + c` of one coordinate.
fn fit_affine(points: &[([f64; 2], f64)]) -> [f64; 3] {
    // Normal equations with a small ridge, solved by Cramer's rule.
    let mut m = [[1e-9; 3]; 3];
    let mut r = [0.0; 3];
    for (x, y) in points {
        let f = [x[0], x[1], 1.0];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += f[i] * f[j];
            }
            r[i] += f[i] * y;
        }
    }
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&m);
    if d.abs() < 1e-12 {
        let mean = points.iter().map(|p| p.1).sum::<f64>() / points.len().max(1) as f64;
        return [0.0, 0.0, mean];
    }
    std::array::from_fn(|k| {
        let mut a = m;
        for i in 0..3 {
            a[i][k] = r[i];
        }
        det(&a) / d
    })
}

/// Ballistics with a learned residual, refitted on the training boards every round.
pub fn ballistic_residual(
    cfg: &PitchConfig,
    world: &mut PitchWorld,
) -> Result<BaselineResult, PitchError> {
    if world.config().pitcher != praxis_env::tasks::pitch::Pitcher::Humanoid {
        // The model is the humanoid's three joints; the Panda's whip has none written yet.
        return Ok(BaselineResult {
            name: "Ballistics + learned residual".into(),
            pitches: 0,
            hits: 0,
            reached: false,
            note: "not run: its ballistic model is the humanoid pitcher's kinematics".into(),
        });
    }
    let start = world.pitches();
    let model = bundled::pitcher();
    let ranges = world.config().ranges;
    let mid = |i: usize, f: f64| ranges.low[i] + f * (ranges.high[i] - ranges.low[i]);
    let b = Ballistics {
        kin: KinematicTree::new(&model),
        seat: model.end_effector(),
        square: world.config().square,
        ranges,
        release: mid(2, 0.75),
        elbow: mid(3, 0.5),
    };
    let train: Vec<[f64; 2]> = cfg
        .training_targets
        .iter()
        .filter_map(|&k| TargetSquare::board_center(k))
        .collect();
    let mut aims = train.clone();
    let mut residual = [[0.0; 3]; 2];
    let mut hits = 0;
    let mut rounds = 0;
    for _ in 0..cfg.max_rounds.min(15) {
        rounds += 1;
        for (t, aim) in train.iter().zip(aims.iter_mut()) {
            let p = b.params(*aim);
            let o = world.pitch_normalized(&p)?;
            for k in 0..2 {
                aim[k] += t[k] - o.square[k];
            }
        }
        for (k, coeffs) in residual.iter_mut().enumerate() {
            let pts: Vec<([f64; 2], f64)> = train
                .iter()
                .zip(&aims)
                .map(|(t, a)| (*t, a[k] - t[k]))
                .collect();
            *coeffs = fit_affine(&pts);
        }
        let aimed = |t: [f64; 2]| {
            b.params(std::array::from_fn(|k| {
                t[k] + residual[k][0] * t[0] + residual[k][1] * t[1] + residual[k][2]
            }))
        };
        hits = test_policy("ballistic", &aimed, world, &board_targets(), HitRule::Board)?.hits();
        if hits == 9 {
            break;
        }
    }
    Ok(BaselineResult {
        name: "Ballistics + learned residual".into(),
        pitches: world.pitches() - start,
        hits,
        reached: hits == 9,
        note: format!(
            "{rounds} rounds of {} training pitches and a nine-board test",
            train.len()
        ),
    })
}

/// Updates of PPO between two nine-board tests.
pub const PPO_TEST_EVERY: u64 = 4;

/// A learned pitching policy: the target (square coordinates) to the motor parameters in
/// [0, 1].
type PitchPolicy = Box<dyn Fn([f64; 2]) -> [f64; 4]>;

/// The env settings of the RL comparisons: the training boards and the experiment's noise.
fn pitch_env_config(cfg: &PitchConfig) -> Vec<(String, String)> {
    let boards: Vec<String> = cfg.training_targets.iter().map(u8::to_string).collect();
    [
        ("boards", boards.join(",")),
        ("noise_angle_deg", cfg.noise_angle_deg.to_string()),
        ("noise_velocity", cfg.noise_velocity.to_string()),
    ]
    .map(|(k, v)| (k.to_owned(), v))
    .to_vec()
}

/// An action in [−1, 1]⁴ as motor parameters in [0, 1].
fn action_to_params(a: &[f64]) -> [f64; 4] {
    std::array::from_fn(|i| 0.5 * (a[i].clamp(-1.0, 1.0) + 1.0))
}

/// An RL comparison: `train(total, resume)` trains up to `total` pitches (resuming after
/// the first chunk) and returns the pitches trained and the policy, which then takes the
/// nine-board test in `world`; chunks of `chunk` until 9/9 or `budget`.
fn tested_in_chunks(
    cfg: &PitchConfig,
    world: &mut PitchWorld,
    (algo, policy_kind): (&str, &str),
    (budget, chunk): (u64, u64),
    mut train: impl FnMut(u64, bool) -> Result<(u64, PitchPolicy), PitchError>,
) -> Result<BaselineResult, PitchError> {
    let start = world.pitches();
    let (mut trained, mut hits, mut tests) = (0u64, 0, 0);
    while trained + chunk <= budget.max(chunk) && hits < 9 {
        let (now, policy) = train(trained + chunk, trained > 0)?;
        trained = now;
        hits = test_policy(algo, &*policy, world, &board_targets(), HitRule::Board)?.hits();
        tests += 1;
        if trained >= budget {
            break;
        }
    }
    Ok(BaselineResult {
        name: format!("{algo} on {}", cfg.pitcher.env_id()),
        pitches: trained + (world.pitches() - start),
        hits,
        reached: hits == 9,
        note: format!(
            "{trained} {algo} pitches on boards {:?} (reward Eq 9), {tests} nine-board tests of the {policy_kind}",
            cfg.training_targets
        ),
    })
}

/// PPO on `Pitch-v0` (the `pitch` preset, seeded by the experiment's seed), trained on the
/// training boards with the experiment's actuator noise, its run folder `dir`; the mean
/// action is tested on the nine boards in `world` every [`PPO_TEST_EVERY`] updates. Counts
/// PPO's pitches and the test pitches.
pub fn ppo_pitch(
    cfg: &PitchConfig,
    world: &mut PitchWorld,
    dir: &std::path::Path,
) -> Result<BaselineResult, PitchError> {
    use crate::ppo::{self, ActorCritic, Preset};
    let mut config = Preset::Pitch.config();
    config.env = cfg.pitcher.env_id().into();
    config.seed = cfg.seed;
    config.env_config = pitch_env_config(cfg);
    let chunk = PPO_TEST_EVERY * (config.num_envs * config.n_steps) as u64;
    tested_in_chunks(
        cfg,
        world,
        ("PPO", "mean action"),
        (cfg.ppo_pitches, chunk),
        |total, resume| {
            config.total_timesteps = total;
            let report = ppo::train(&config, dir, resume, |_| {})?;
            let ac = ActorCritic::load(&dir.join("policy"))?;
            let ws = std::cell::RefCell::new(praxis_nn::Workspace::default());
            let policy = move |t: [f64; 2]| {
                action_to_params(&ac.means(&ac.encode(&t), &mut ws.borrow_mut()))
            };
            Ok((report.timesteps, Box::new(policy) as PitchPolicy))
        },
    )
}

/// Training pitches of SAC between two nine-board tests.
pub const SAC_TEST_EVERY: u64 = 1024;

/// SAC on `Pitch-v0` (the off-policy `point` preset, seeded by the experiment's seed),
/// trained on the training boards with the experiment's actuator noise, its run folder
/// `dir`; the deterministic policy is tested on the nine boards in `world` every
/// [`SAC_TEST_EVERY`] pitches. Counts SAC's pitches and the test pitches.
pub fn sac_pitch(
    cfg: &PitchConfig,
    world: &mut PitchWorld,
    dir: &std::path::Path,
) -> Result<BaselineResult, PitchError> {
    sac_pitch_every(cfg, world, dir, SAC_TEST_EVERY)
}

/// [`sac_pitch`] with a nine-board test every `every` training pitches (each chunk
/// resumes the run from its checkpoint).
pub fn sac_pitch_every(
    cfg: &PitchConfig,
    world: &mut PitchWorld,
    dir: &std::path::Path,
    every: u64,
) -> Result<BaselineResult, PitchError> {
    use crate::offpolicy::{self, Algo, OffPolicyPolicy, OffPolicyPreset};
    let mut config = OffPolicyPreset::Point.config(Algo::Sac);
    config.env = cfg.pitcher.env_id().into();
    config.seed = cfg.seed;
    config.env_config = pitch_env_config(cfg);
    // The nine-board test replaces the preset's evaluation; a checkpoint after every chunk.
    let chunk = every.max(1);
    config.eval_episodes = 0;
    config.eval_freq = chunk;
    config.checkpoint_freq = chunk;
    tested_in_chunks(
        cfg,
        world,
        ("SAC", "deterministic policy"),
        (cfg.sac_pitches, chunk),
        |total, resume| {
            config.total_timesteps = total;
            let report = offpolicy::train(&config, dir, resume, |_| {})?;
            let policy = OffPolicyPolicy::load(&dir.join("policy"))?;
            let ws = std::cell::RefCell::new(praxis_nn::Workspace::default());
            let act = move |t: [f64; 2]| action_to_params(&policy.act(&t, &mut ws.borrow_mut()));
            Ok((report.timesteps, Box::new(act) as PitchPolicy))
        },
    )
}
