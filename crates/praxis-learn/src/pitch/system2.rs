//! System 2: the inertia-weight PSO that takes over from System 1 for one target (§III.E,
//! Fig 7). Every particle evaluation is a pitch.

use praxis_env::tasks::pitch::{PitchOutcome, PitchWorld, fitness, waist_agrees};

use crate::cognition::{Attempt, Attempts, Episode, System2Config, Who, system2_episode};

use super::{Experience, PitchConfig, PitchError, PitchRecord, Stage, System1};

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
    data.retain(|x| !lands_near(x, e.landed, accept_distance));
    data.push(e);
}

/// Add an experience only where System 1's data has none within twice `accept_distance`
/// (hindsight's examples: an accepted correction there stays).
fn remember_if_new(data: &mut Vec<Experience>, e: Experience, accept_distance: f64) {
    if !data
        .iter()
        .any(|x| lands_near(x, e.landed, accept_distance))
    {
        data.push(e);
    }
}

/// Hindsight (`hindsight`, `hindsight_branch`): a missed pitch with parameters `x` by
/// `who` that ended in `o` joins `data` (see [`remember_if_new`]) as the parameters for
/// the place it landed, when it landed on the square with the waist turned toward that
/// side. Without a branch (`hindsight_branch` 0) only System 2's misses join; with one,
/// a miss of either system joins when every parameter lies within the branch of
/// `system1`'s answer for the landing point (none without `system1`).
pub(super) fn remember_hindsight(
    data: &mut Vec<Experience>,
    cfg: &PitchConfig,
    who: Who,
    x: &[f64],
    o: &PitchOutcome,
    system1: Option<&System1>,
) {
    if !(cfg.hindsight && o.on_square && waist_agrees(o.square[0], o.waist_angle)) {
        return;
    }
    let on_branch = match (cfg.hindsight_branch > 0.0, system1) {
        (false, _) => who == Who::System2,
        (true, Some(s1)) => x
            .iter()
            .zip(s1.predict(o.square))
            .all(|(p, q)| (p - q).abs() <= cfg.hindsight_branch),
        (true, None) => false,
    };
    if on_branch {
        let e = Experience {
            landed: o.square,
            params: std::array::from_fn(|i| x[i]),
        };
        remember_if_new(data, e, cfg.accept_distance);
    }
}

/// Whether `x` landed within twice `accept_distance` of `landed`.
fn lands_near(x: &Experience, landed: [f64; 2], accept_distance: f64) -> bool {
    let (du, dv) = (x.landed[0] - landed[0], x.landed[1] - landed[1]);
    (du * du + dv * dv).sqrt() <= 2.0 * accept_distance
}

/// The pitching world as cognition learning's [`Attempts`]: every attempt is a pitch,
/// scored by Eq 9 and [`accepted`], and logged; an accepted one is remembered with its
/// landing point.
pub(super) struct PitchAttempts<'a> {
    pub(super) cfg: &'a PitchConfig,
    pub(super) world: &'a mut PitchWorld,
    pub(super) data: &'a mut Vec<Experience>,
    pub(super) log: &'a mut Vec<PitchRecord>,
    /// The stage System 2's pitches are logged under.
    pub(super) system2_stage: Stage,
    /// Whether it applies hindsight ([`remember_hindsight`]) to its misses itself; the
    /// cognition task, which knows System 1, applies it in its stead.
    pub(super) own_hindsight: bool,
}

impl Attempts for PitchAttempts<'_> {
    type Target = [f64; 2];
    type Outcome = PitchOutcome;
    type Error = PitchError;

    fn attempt(
        &mut self,
        target: [f64; 2],
        x: &[f64],
        who: Who,
    ) -> Result<(Attempt, PitchOutcome), PitchError> {
        let p: [f64; 4] = std::array::from_fn(|i| x[i]);
        let o = self.world.pitch_normalized(&p)?;
        let d = o.distance_to(target);
        let f = fitness(d, o.waist_angle);
        let ok = accepted(self.cfg, target, d, o.on_square, o.waist_angle);
        let stage = match who {
            Who::System1 => Stage::System1,
            Who::System2 => self.system2_stage,
        };
        self.log.push(PitchRecord::new(
            self.world.pitches(),
            stage,
            target,
            p,
            &o,
            f,
            ok,
        ));
        if !ok && self.own_hindsight {
            remember_hindsight(self.data, self.cfg, who, x, &o, None);
        }
        Ok((
            Attempt {
                fitness: f,
                accepted: ok,
            },
            o,
        ))
    }

    fn remember(&mut self, x: &[f64], o: &PitchOutcome) {
        remember(
            self.data,
            Experience {
                landed: o.square,
                params: std::array::from_fn(|i| x[i]),
            },
            self.cfg.accept_distance,
        );
    }
}

/// System 2's settings from the pitching config.
pub(super) fn system2_config(cfg: &PitchConfig) -> System2Config {
    System2Config {
        swarm: praxis_optim::PsoConfig {
            particles: cfg.particles,
            c1: cfg.c1,
            c2: cfg.c2,
            inertia: cfg.inertia,
            inertia_decay: cfg.inertia_decay,
            max_velocity: cfg.max_velocity,
            start: None,
            seed: 0,
        },
        iterations: cfg.pso_iterations,
        stall: cfg.pso_stall,
    }
}

impl System2Episode {
    /// A generic episode for `target` in the pitching record's terms.
    pub(super) fn of(target: [f64; 2], ep: Episode) -> System2Episode {
        let arr = |v: &[f64]| -> [f64; 4] { std::array::from_fn(|i| v[i]) };
        System2Episode {
            target,
            best_fitness: ep.best_fitness,
            mean_fitness: ep.mean_fitness,
            solution: ep.solution.as_deref().map(arr),
            best: arr(&ep.best),
            pitches: ep.attempts,
        }
    }
}

/// Run System 2 from System 1's output `start`, its swarm drawn uniformly within
/// `start ± spread` (per motor parameter, in [0, 1] units), through the shared
/// [`system2_episode`]. The episode's solution (its first accepted pitch: accurate and
/// reasonable) joins `data` with its landing point (see [`remember`]); every pitch is
/// logged in `log` under `stage`. Stops at an accepted pitch, when the best fitness has not
/// improved for `pso_stall` iterations, or after `pso_iterations`.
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
    let mut attempts = PitchAttempts {
        cfg,
        world,
        data,
        log,
        system2_stage: stage,
        own_hindsight: true,
    };
    let ep = system2_episode(
        &mut attempts,
        &system2_config(cfg),
        target,
        &start,
        &spread,
        seed,
    )?;
    Ok(System2Episode::of(target, ep))
}
