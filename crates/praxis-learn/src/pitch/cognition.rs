//! The cognition learning loop (Fig 1, Fig 2): System 1 proposes, System 2 corrects and
//! teaches.

use praxis_env::tasks::pitch::{PitchWorld, TargetSquare, fitness, in_centre_column, waist_agrees};

use super::{
    Experience, NetworkKind, PitchConfig, PitchError, PitchRecord, Stage, System1, System2Episode,
    accepted, remember, system2,
};

/// What training did.
#[derive(Debug, Clone)]
pub struct Training {
    /// The trained System 1.
    pub system1: System1,
    /// Its training data: every accepted pitch, with where it landed.
    pub data: Vec<Experience>,
    /// Every pitch thrown.
    pub log: Vec<PitchRecord>,
    /// Every System 2 episode, with the board it was for.
    pub episodes: Vec<(u8, System2Episode)>,
    /// Pitches thrown in training.
    pub pitches: u64,
    /// Rounds run.
    pub rounds: usize,
    /// Whether System 1 alone hit every training target (within `accept_distance`).
    pub completed: bool,
}

/// Train on the configured boards: for each unfinished target, System 1 proposes and the
/// robot pitches; an accepted pitch — accurate (d ≤ `accept_distance`) and reasonable (on
/// the square, waist toward the target's side) — joins the training data and finishes the
/// target; otherwise System 2 takes over from System 1's output, its accepted pitches join
/// the data, and System 1 is retrained (pretraining + back-propagation). Rounds repeat until
/// every target is finished or `max_rounds`. `progress` is told the pitches thrown so far.
pub fn train(
    cfg: &PitchConfig,
    world: &mut PitchWorld,
    progress: &mut dyn FnMut(u64),
) -> Result<Training, PitchError> {
    cfg.validate()?;
    let targets: Vec<(u8, [f64; 2])> = cfg
        .training_targets
        .iter()
        .filter_map(|&b| TargetSquare::board_center(b).map(|c| (b, c)))
        .collect();
    let start = world.pitches();
    let mut s1 = System1::untrained(cfg, cfg.seed);
    let mut data = Vec::new();
    let mut log = Vec::new();
    let mut episodes = Vec::new();
    let mut done = vec![false; targets.len()];
    let mut failures = vec![0u32; targets.len()];
    let mut rounds = 0;
    let mut retrains = 0u64;
    while rounds < cfg.max_rounds && done.iter().any(|d| !d) {
        rounds += 1;
        for (i, &(board, target)) in targets.iter().enumerate() {
            if done[i] {
                continue;
            }
            let x = s1.predict(target);
            let o = world.pitch_normalized(&x)?;
            let d = o.distance_to(target);
            let ok = accepted(cfg, target, d, o.on_square, o.waist_angle);
            log.push(PitchRecord::new(
                world.pitches(),
                Stage::System1,
                target,
                x,
                &o,
                fitness(d, o.waist_angle),
                ok,
            ));
            progress(world.pitches() - start);
            if ok {
                remember(
                    &mut data,
                    Experience {
                        landed: o.square,
                        params: x,
                    },
                    cfg.accept_distance,
                );
                done[i] = true;
                continue;
            }
            let seed = cfg.seed ^ (0x5EED_0000 + episodes.len() as u64);
            // After each failed episode for a side target whose waist System 1 does not yet
            // turn toward it, System 2 starts from a wider vicinity of System 1's waist
            // angle (see `PitchConfig::waist_spread_growth`).
            let mut spread = [cfg.spread; 4];
            let turned = !in_centre_column(target[0])
                && waist_agrees(target[0], o.waist_angle)
                && o.waist_angle.abs() >= 1f64.to_radians();
            if !turned {
                spread[1] =
                    (cfg.spread * cfg.waist_spread_growth.powi(failures[i] as i32)).min(0.5);
            }
            let ep = system2(
                cfg,
                spread,
                world,
                target,
                x,
                seed,
                Stage::System2,
                &mut data,
                &mut log,
            )?;
            if ep.solution.is_none() {
                failures[i] += 1;
            }
            episodes.push((board, ep));
            retrains += 1;
            s1 = System1::fit(
                cfg,
                NetworkKind::Dbn,
                &data,
                cfg.finetune_epochs,
                cfg.seed.wrapping_add(retrains),
            )
            .0;
            progress(world.pitches() - start);
        }
    }
    Ok(Training {
        system1: s1,
        data,
        log,
        episodes,
        pitches: world.pitches() - start,
        rounds,
        completed: done.iter().all(|d| *d),
    })
}
