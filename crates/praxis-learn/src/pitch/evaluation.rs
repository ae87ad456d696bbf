//! Tests of System 1 alone: the nine boards, finer grids, any list of targets.

use std::path::Path;

use praxis_env::tasks::pitch::{PitchOutcome, PitchWorld, TargetSquare, fitness};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{PitchError, PitchRecord, Stage, System1};

/// One test pitch.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TestPitch {
    /// The target.
    pub target: [f64; 2],
    /// Where the ball landed.
    pub landed: [f64; 2],
    /// Distance (square units).
    pub distance: f64,
    /// Whether it counts as a hit.
    pub hit: bool,
    /// The full record.
    pub record: PitchRecord,
}

/// The result of a test.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TestResult {
    /// The test's name.
    pub name: String,
    /// Its pitches.
    pub pitches: Vec<TestPitch>,
}

impl TestResult {
    /// Hits.
    pub fn hits(&self) -> usize {
        self.pitches.iter().filter(|p| p.hit).count()
    }
    /// Targets.
    pub fn len(&self) -> usize {
        self.pitches.len()
    }
    /// Whether it has no pitches.
    pub fn is_empty(&self) -> bool {
        self.pitches.is_empty()
    }
    /// Mean distance (square units).
    pub fn mean_distance(&self) -> f64 {
        self.pitches.iter().map(|p| p.distance).sum::<f64>() / self.len().max(1) as f64
    }
    /// Largest distance.
    pub fn max_distance(&self) -> f64 {
        self.pitches.iter().map(|p| p.distance).fold(0.0, f64::max)
    }
    /// Pitches within `d` of their target.
    pub fn within(&self, d: f64) -> usize {
        self.pitches.iter().filter(|p| p.distance <= d).count()
    }
}

/// How a test pitch counts as a hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HitRule {
    /// The ball is on the board whose centre is the target (the paper's final test).
    Board,
    /// The ball is within this distance of the target (square units).
    Radius(f64),
}

impl HitRule {
    /// Whether pitch `o` at `target` is a hit.
    pub fn hit(self, o: &PitchOutcome, target: [f64; 2]) -> bool {
        match self {
            HitRule::Board => o.board.is_some() && o.board == TargetSquare::board_at(target),
            HitRule::Radius(r) => o.distance_to(target) <= r,
        }
    }
}

/// Pitch once at each target with System 1 alone.
pub fn test_targets(
    name: &str,
    s1: &System1,
    world: &mut PitchWorld,
    targets: &[[f64; 2]],
    rule: HitRule,
) -> Result<TestResult, PitchError> {
    test_policy(name, &|t| s1.predict(t), world, targets, rule)
}

/// Pitch once at each target with the parameters (scaled to [0, 1]) `policy` gives it.
pub fn test_policy(
    name: &str,
    policy: &dyn Fn([f64; 2]) -> [f64; 4],
    world: &mut PitchWorld,
    targets: &[[f64; 2]],
    rule: HitRule,
) -> Result<TestResult, PitchError> {
    test_policy_observed(name, policy, world, targets, rule, &mut |_, _, _| Ok(()))
}

/// What [`test_policy_observed`] shows each pitch to: the world after it, the target and
/// the outcome.
pub type PitchObserver<'a> =
    dyn FnMut(&PitchWorld, [f64; 2], &PitchOutcome) -> Result<(), PitchError> + 'a;

/// [`test_policy`], showing each pitch to `on_pitch` (the world after it, the target and
/// the outcome): how a viewer logs the test pitches.
pub fn test_policy_observed(
    name: &str,
    policy: &dyn Fn([f64; 2]) -> [f64; 4],
    world: &mut PitchWorld,
    targets: &[[f64; 2]],
    rule: HitRule,
    on_pitch: &mut PitchObserver<'_>,
) -> Result<TestResult, PitchError> {
    let mut pitches = Vec::with_capacity(targets.len());
    for &t in targets {
        let x = policy(t);
        let o = world.pitch_normalized(&x)?;
        on_pitch(world, t, &o)?;
        let d = o.distance_to(t);
        let hit = rule.hit(&o, t);
        let record = PitchRecord::new(
            world.pitches(),
            Stage::Test,
            t,
            x,
            &o,
            fitness(d, o.waist_angle),
            hit,
        );
        pitches.push(TestPitch {
            target: t,
            landed: o.square,
            distance: d,
            hit,
            record,
        });
    }
    Ok(TestResult {
        name: name.to_owned(),
        pitches,
    })
}

/// The nine board centres, 1–9.
pub fn board_targets() -> Vec<[f64; 2]> {
    (1..=9).filter_map(TargetSquare::board_center).collect()
}

/// The centres of an n × n grid over the square.
pub fn grid_targets(n: usize) -> Vec<[f64; 2]> {
    let c = |i: usize| (i as f64 + 0.5) / n as f64;
    (0..n * n).map(|k| [c(k % n), c(k / n)]).collect()
}

/// `n` uniform random points of the square.
pub fn random_targets(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| [rng.random::<f64>(), rng.random::<f64>()])
        .collect()
}

/// Read `x,y` targets (square coordinates) from a CSV with a header row.
pub fn read_targets(path: &Path) -> Result<Vec<[f64; 2]>, PitchError> {
    let columns = ["x".to_string(), "y".to_string()];
    let rows = praxis_report::read_number_rows(path, &columns, |_| false).map_err(|e| match e {
        praxis_report::ReportError::BadCsv { path, line, why } => PitchError::BadTargets {
            path,
            line: line.unwrap_or(0) as usize,
            why,
        },
        e => PitchError::BadTargets {
            path: path.to_owned(),
            line: 0,
            why: e.to_string(),
        },
    })?;
    Ok(rows.iter().map(|r| [r.values[0], r.values[1]]).collect())
}
