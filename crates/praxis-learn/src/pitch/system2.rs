//! System 2: the inertia-weight PSO that takes over from System 1 for one target (§III.E,
//! Fig 7). Every particle evaluation is a pitch.

use praxis_env::tasks::pitch::{PitchWorld, fitness};
use praxis_optim::{Bounds, Optimizer, Pso, PsoConfig};

use super::{Experience, PitchConfig, PitchError, PitchRecord, Stage};

/// What one System 2 episode did.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct System2Episode {
    /// The target (square coordinates).
    pub target: [f64; 2],
    /// Best fitness (Eq 9) after each iteration.
    pub best_fitness: Vec<f64>,
    /// Mean fitness of each iteration's particles.
    pub mean_fitness: Vec<f64>,
    /// The accepted parameters (scaled to [0, 1]), if an accurate, reasonable pitch was found.
    pub solution: Option<[f64; 4]>,
    /// The best parameters seen.
    pub best: [f64; 4],
    /// Pitches thrown.
    pub pitches: u64,
}

/// Whether a pitch at `target` is accepted: on the square, waist toward the target's side,
/// within `accept_distance`.
pub fn accepted(cfg: &PitchConfig, target: [f64; 2], d: f64, on_square: bool, waist: f64) -> bool {
    on_square
        && praxis_env::tasks::pitch::waist_agrees(target[0], waist)
        && d <= cfg.accept_distance
}

/// Add an experience to System 1's data. An earlier experience that landed within twice
/// `accept_distance` of it is replaced: System 1 learns a function of the landing point,
/// and when the slow system found a different posture for the same spot (the four motor
/// parameters are redundant for a 2-D target), the newest correction wins.
pub fn remember(data: &mut Vec<Experience>, e: Experience, accept_distance: f64) {
    let near = |x: &Experience| {
        let (du, dv) = (x.landed[0] - e.landed[0], x.landed[1] - e.landed[1]);
        (du * du + dv * dv).sqrt() <= 2.0 * accept_distance
    };
    data.retain(|x| !near(x));
    data.push(e);
}

/// Run System 2 from System 1's output `start`, its swarm drawn uniformly within
/// `start ± spread` (per motor parameter, in [0, 1] units). The episode's solution (its first accepted
/// pitch: accurate and reasonable) joins `data` with its landing point (see [`remember`]); every pitch is logged
/// in `log`. Stops at an accepted pitch, when the best fitness has not improved for
/// `pso_stall` iterations, or after `pso_iterations`.
#[allow(clippy::too_many_arguments)]
pub fn system2(
    cfg: &PitchConfig,
    spread: [f64; 4],
    world: &mut PitchWorld,
    target: [f64; 2],
    start: [f64; 4],
    seed: u64,
    stage: Stage,
    data: &mut Vec<Experience>,
    log: &mut Vec<PitchRecord>,
) -> Result<System2Episode, PitchError> {
    let bounds = Bounds::uniform(4, 0.0, 1.0)?;
    let mut pso = Pso::new(
        bounds,
        PsoConfig {
            particles: cfg.particles,
            c1: cfg.c1,
            c2: cfg.c2,
            inertia: cfg.inertia,
            inertia_decay: cfg.inertia_decay,
            max_velocity: cfg.max_velocity,
            start: Some((start.to_vec(), spread.to_vec())),
            seed,
        },
    )?;
    let before = world.pitches();
    let mut ep = System2Episode {
        target,
        best_fitness: Vec::new(),
        mean_fitness: Vec::new(),
        solution: None,
        best: start,
        pitches: 0,
    };
    let mut best_f = f64::NEG_INFINITY;
    let mut stall = 0;
    for _ in 0..cfg.pso_iterations {
        let xs = pso.ask();
        let mut costs = Vec::with_capacity(xs.len());
        let mut sum = 0.0;
        for x in &xs {
            let p: [f64; 4] = std::array::from_fn(|i| x[i]);
            let o = world.pitch_normalized(&p)?;
            let d = o.distance_to(target);
            let f = fitness(d, o.waist_angle);
            let ok = accepted(cfg, target, d, o.on_square, o.waist_angle);
            if ok && ep.solution.is_none() {
                remember(
                    data,
                    Experience {
                        landed: o.square,
                        params: p,
                    },
                    cfg.accept_distance,
                );
            }
            log.push(PitchRecord::new(
                world.pitches(),
                stage,
                target,
                p,
                &o,
                f,
                ok,
            ));
            if ok && ep.solution.is_none() {
                ep.solution = Some(p);
            }
            if f > best_f + 1e-9 {
                best_f = f;
                ep.best = p;
                stall = 0;
            }
            sum += f;
            costs.push(-f);
        }
        pso.tell(&costs)?;
        ep.best_fitness.push(best_f);
        ep.mean_fitness.push(sum / xs.len() as f64);
        if ep.solution.is_some() {
            break;
        }
        stall += 1;
        if stall > cfg.pso_stall {
            break;
        }
    }
    ep.pitches = world.pitches() - before;
    Ok(ep)
}
