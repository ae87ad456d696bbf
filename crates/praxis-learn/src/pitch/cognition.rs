//! The pitching game's cognition learning (Fig 1, Fig 2) on the shared loop of
//! [`crate::cognition`]: System 1 (the DBN) proposes, System 2 (the PSO) corrects and
//! teaches.

use praxis_env::tasks::pitch::{
    PitchOutcome, PitchWorld, TargetSquare, in_centre_column, waist_agrees,
};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::system2::{PitchAttempts, remember, remember_hindsight, system2_config};
use super::{
    Experience, NetworkKind, PitchConfig, PitchError, PitchRecord, Stage, System1, System2Episode,
};
use crate::cognition::{Attempt, Attempts, CognitionTask, Who, learn};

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
    /// Practice rounds run after training (`practice_pitches`), and whether the last one
    /// met `practice_hit_rate`.
    pub practice: Practice,
}

/// What practice (`practice_pitches`) did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct Practice {
    /// Practice rounds run (each `practice_pitches` pitches).
    pub rounds: usize,
    /// Hits (within `hit_radius`) of the last round.
    pub last_hits: usize,
    /// Whether the last round met `practice_hit_rate`.
    pub passed: bool,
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
    let boards: Vec<(u8, [f64; 2])> = cfg
        .training_targets
        .iter()
        .filter_map(|&b| TargetSquare::board_center(b).map(|c| (b, c)))
        .collect();
    let targets: Vec<[f64; 2]> = boards.iter().map(|b| b.1).collect();
    let start = world.pitches();
    let mut data = Vec::new();
    let mut log = Vec::new();
    let mut task = PitchTask {
        s1: System1::untrained(cfg, cfg.seed),
        start,
        attempts: PitchAttempts {
            cfg,
            world,
            data: &mut data,
            log: &mut log,
            system2_stage: Stage::System2,
            own_hindsight: false,
        },
    };
    let learned = learn(
        &mut task,
        &targets,
        &system2_config(cfg),
        cfg.max_rounds,
        cfg.seed,
        progress,
    )?;
    let practice = task.practise()?;
    let s1 = task.s1;
    let pitches = world.pitches() - start;
    Ok(Training {
        system1: s1,
        data,
        log,
        episodes: learned
            .episodes
            .into_iter()
            .map(|(i, ep)| (boards[i].0, System2Episode::of(boards[i].1, ep)))
            .collect(),
        pitches,
        rounds: learned.rounds,
        completed: learned.completed,
        practice,
    })
}

/// The pitching game as a cognition learning task: System 1 the DBN over motor
/// parameters, attempts pitches in the world.
struct PitchTask<'a> {
    s1: System1,
    start: u64,
    attempts: PitchAttempts<'a>,
}

/// Salt of the exploration pitches' stream (`explore_pitches`).
const SALT_EXPLORE: u64 = 0xE7;
/// Salt of the practice pitches' stream (`practice_pitches`).
const SALT_PRACTICE: u64 = 0xE8;
/// Practice refits are numbered from here, apart from training's (their seeds and their
/// exploration streams differ from every training refit's).
const PRACTICE_REFITS: u64 = 1 << 32;

impl PitchTask<'_> {
    /// `explore_pitches` of System 1 at targets anywhere on the square, perturbed within
    /// `spread`, kept where they land on its branch (hindsight's rule, accepted or not).
    fn explore(&mut self, retrains: u64) -> Result<(), PitchError> {
        let cfg = self.attempts.cfg;
        if cfg.explore_pitches == 0 {
            return Ok(());
        }
        let mut rng = ChaCha8Rng::seed_from_u64(praxis_env::seeding::derive_seed(
            cfg.seed,
            retrains,
            SALT_EXPLORE,
        ));
        for _ in 0..cfg.explore_pitches {
            let t = [rng.random::<f64>(), rng.random::<f64>()];
            let own = self.s1.predict(t);
            let x: Vec<f64> = own
                .iter()
                .map(|p| (p + cfg.spread * (2.0 * rng.random::<f64>() - 1.0)).clamp(0.0, 1.0))
                .collect();
            let (_, o) = self.attempts.attempt(t, &x, Who::System1)?;
            remember_hindsight(
                self.attempts.data,
                cfg,
                Who::System1,
                &x,
                &o,
                Some(&self.s1),
            );
        }
        Ok(())
    }

    /// Practice after training (`practice_pitches`): System 1 alone pitches at targets
    /// drawn uniformly over the square (logged as [`Stage::Practice`]). A round with fewer
    /// than `practice_hit_rate` of them within `hit_radius` teaches System 1 what it did:
    /// each of its pitches that landed on the square with the waist the right way joins
    /// the data as the parameters for where it landed, replacing the data within twice
    /// `accept_distance` of that spot (the newest pitch of a spot wins, as System 2's
    /// corrections do: System 1's own pitches lie on its current branch, so they also
    /// clear out examples of other branches that its fit averaged); then System 1 is
    /// refitted (with its exploration pitches, as every refit) and practises again, at
    /// most `practice_rounds` rounds. System 1 is left as the last round measured it.
    fn practise(&mut self) -> Result<Practice, PitchError> {
        let cfg = self.attempts.cfg;
        let mut practice = Practice::default();
        if cfg.practice_pitches == 0 {
            return Ok(practice);
        }
        let needed = (cfg.practice_hit_rate * cfg.practice_pitches as f64).ceil() as usize;
        for round in 0..cfg.practice_rounds as u64 {
            let mut rng = ChaCha8Rng::seed_from_u64(praxis_env::seeding::derive_seed(
                cfg.seed,
                round,
                SALT_PRACTICE,
            ));
            let mut hits = 0;
            let mut pitched = Vec::with_capacity(cfg.practice_pitches);
            for _ in 0..cfg.practice_pitches {
                let t = [rng.random::<f64>(), rng.random::<f64>()];
                let x = self.s1.predict(t);
                let (_, o) = self.attempts.attempt(t, &x, Who::System1)?;
                if let Some(r) = self.attempts.log.last_mut() {
                    r.stage = Stage::Practice;
                }
                if o.distance_to(t) <= cfg.hit_radius {
                    hits += 1;
                }
                if o.on_square && waist_agrees(o.square[0], o.waist_angle) {
                    pitched.push(Experience {
                        landed: o.square,
                        params: x,
                    });
                }
            }
            practice = Practice {
                rounds: round as usize + 1,
                last_hits: hits,
                passed: hits >= needed,
            };
            if practice.passed || round + 1 == cfg.practice_rounds as u64 {
                break;
            }
            for e in pitched {
                remember(self.attempts.data, e, cfg.accept_distance);
            }
            self.retrain(PRACTICE_REFITS + round)?;
        }
        Ok(practice)
    }
}

impl Attempts for PitchTask<'_> {
    type Target = [f64; 2];
    type Outcome = PitchOutcome;
    type Error = PitchError;

    fn attempt(
        &mut self,
        target: [f64; 2],
        x: &[f64],
        who: Who,
    ) -> Result<(Attempt, PitchOutcome), PitchError> {
        let (attempt, o) = self.attempts.attempt(target, x, who)?;
        if !attempt.accepted {
            let cfg = self.attempts.cfg;
            remember_hindsight(self.attempts.data, cfg, who, x, &o, Some(&self.s1));
        }
        Ok((attempt, o))
    }

    fn remember(&mut self, x: &[f64], outcome: &PitchOutcome) {
        self.attempts.remember(x, outcome);
    }
}

impl CognitionTask for PitchTask<'_> {
    fn propose(&mut self, target: [f64; 2]) -> Vec<f64> {
        self.s1.predict(target).to_vec()
    }

    /// After each failed episode for a side target whose waist System 1 does not yet turn
    /// toward it, System 2 starts from a wider vicinity of System 1's waist angle (see
    /// `PitchConfig::waist_spread_growth`).
    fn spread(&self, _: usize, target: [f64; 2], o: &PitchOutcome, failures: u32) -> Vec<f64> {
        let cfg = self.attempts.cfg;
        let mut spread = vec![cfg.spread; 4];
        let turned = !in_centre_column(target[0])
            && waist_agrees(target[0], o.waist_angle)
            && o.waist_angle.abs() >= 1f64.to_radians();
        if !turned {
            spread[1] = (cfg.spread * cfg.waist_spread_growth.powi(failures as i32)).min(0.5);
        }
        spread
    }

    fn retrain(&mut self, retrains: u64) -> Result<(), PitchError> {
        let cfg = self.attempts.cfg;
        let epochs = if cfg.hindsight {
            // Hindsight's data grows by the hundred: bound a refit's sample updates.
            System1::bounded_epochs(self.attempts.data.len(), cfg.finetune_epochs)
        } else {
            cfg.finetune_epochs
        };
        self.s1 = System1::fit(
            cfg,
            NetworkKind::Dbn,
            self.attempts.data,
            epochs,
            cfg.seed.wrapping_add(retrains),
        )
        .0;
        self.explore(retrains)?;
        Ok(())
    }

    fn attempts(&self) -> u64 {
        self.attempts.world.pitches() - self.start
    }
}
