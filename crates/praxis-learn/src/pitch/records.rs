//! The CSV records of a pitching run, one serde type per file, written and read back by
//! name.

use serde::{Deserialize, Serialize};

use super::{PitchRecord, Stage};

/// A row of `training_pitches.csv` and of the test files (`final_test.csv`, …): one pitch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PitchRow {
    /// The pitch's number in the world's count.
    pub pitch: u64,
    /// Who threw it.
    pub stage: Stage,
    /// The target (square coordinates).
    pub target_x: f64,
    /// See `target_x`.
    pub target_y: f64,
    /// Release velocity, scaled to [0, 1].
    pub velocity: f64,
    /// Waist angle, scaled to [0, 1].
    pub waist: f64,
    /// Release angle, scaled to [0, 1].
    pub release: f64,
    /// Elbow angle, scaled to [0, 1].
    pub elbow: f64,
    /// Where it landed (square coordinates).
    pub landed_x: f64,
    /// See `landed_x`.
    pub landed_y: f64,
    /// Distance to the target (square units).
    pub distance: f64,
    /// Waist angle at release (degrees).
    pub waist_deg: f64,
    /// Whether it landed on the square.
    pub on_square: bool,
    /// The board it hit (0: none).
    pub board: u8,
    /// Fitness (Eq 9).
    pub fitness: f64,
    /// Accepted (accurate and reasonable); in a test: a hit.
    pub accepted: bool,
}

impl From<&PitchRecord> for PitchRow {
    fn from(r: &PitchRecord) -> PitchRow {
        PitchRow {
            pitch: r.pitch,
            stage: r.stage,
            target_x: r.target[0],
            target_y: r.target[1],
            velocity: r.params[0],
            waist: r.params[1],
            release: r.params[2],
            elbow: r.params[3],
            landed_x: r.landed[0],
            landed_y: r.landed[1],
            distance: r.distance,
            waist_deg: r.waist_deg,
            on_square: r.on_square,
            board: r.board,
            fitness: r.fitness,
            accepted: r.accepted,
        }
    }
}

/// A row of `training_data.csv`: one accepted pitch of System 1's training data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingSample {
    /// Where it landed (the network's input).
    pub landed_x: f64,
    /// See `landed_x`.
    pub landed_y: f64,
    /// The motor parameters (the network's output), scaled to [0, 1].
    pub velocity: f64,
    /// See `velocity`.
    pub waist: f64,
    /// See `velocity`.
    pub release: f64,
    /// See `velocity`.
    pub elbow: f64,
}

/// A row of `pso_fitness.csv`: one iteration of one System 2 episode (Fig 12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PsoIteration {
    /// The System 2 episode (from 0).
    pub episode: usize,
    /// Its training board.
    pub board: u8,
    /// The iteration (from 1).
    pub iteration: usize,
    /// Best fitness so far.
    pub best_fitness: f64,
    /// Mean fitness of the swarm.
    pub mean_fitness: f64,
    /// Whether the episode found an accepted pitch.
    pub solved: bool,
}

/// A row of `learning_curves.csv`: ANN vs DBN RMSE at one epoch (Fig 11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// The epoch (from 1).
    pub epoch: usize,
    /// Mean RMSE of the ANN runs.
    pub ann_rmse_mean: f64,
    /// Its standard deviation.
    pub ann_rmse_sd: f64,
    /// Mean RMSE of the DBN runs.
    pub dbn_rmse_mean: f64,
    /// Its standard deviation.
    pub dbn_rmse_sd: f64,
}

/// A row of `baselines.csv`: one comparison method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaselineRow {
    /// The method.
    pub method: String,
    /// Pitches it spent.
    pub pitches: u64,
    /// Hits of its last nine-board test.
    pub hits: usize,
    /// Whether it reached 9/9 within its budget.
    pub reached: bool,
}

/// The one row of a run's `metrics.csv`: the headline figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// Final test hits (of 9).
    pub final_hits: usize,
    /// Pitches spent in training.
    pub training_pitches: u64,
    /// Whether System 1 alone hit every training board.
    pub completed: bool,
    /// 5 × 5 grid hits.
    pub grid_hits: usize,
    /// Random-point hits.
    pub random_hits: usize,
    /// Random points tested.
    pub random_total: usize,
    /// Mean distance of the final test's pitches.
    pub final_mean_distance: f64,
    /// Mean distance of the grid test's pitches.
    pub grid_mean_distance: f64,
    /// Mean distance of the random test's pitches.
    pub random_mean_distance: f64,
}
