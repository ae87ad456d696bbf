//! The pitching game's cognition learning (Fig 1, Fig 2) on the shared loop of
//! [`crate::cognition`]: System 1 (the DBN) proposes, System 2 (the PSO) corrects and
//! teaches.

use praxis_env::tasks::pitch::{
    PitchOutcome, PitchWorld, TargetSquare, in_centre_column, waist_agrees,
};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::system2::{PitchAttempts, remember_hindsight, system2_config};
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
