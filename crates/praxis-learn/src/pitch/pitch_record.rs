//! One logged pitch (written as a [`super::records::PitchRow`]).

use praxis_env::tasks::pitch::PitchOutcome;

/// Which part of the experiment threw a pitch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    /// System 1's proposal during training.
    System1,
    /// A System 2 (PSO) particle during training.
    System2,
    /// System 1 practising after training (`practice_pitches`).
    Practice,
    /// A test pitch (System 1 alone).
    Test,
    /// A pitch of a comparison method.
    Baseline,
}

impl Stage {
    /// The name in CSVs.
    pub fn as_str(self) -> &'static str {
        match self {
            Stage::System1 => "system1",
            Stage::System2 => "system2",
            Stage::Practice => "practice",
            Stage::Test => "test",
            Stage::Baseline => "baseline",
        }
    }
}

/// One pitch as the experiment logs it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PitchRecord {
    /// The pitch's number in the world's count.
    pub pitch: u64,
    /// Who threw it.
    pub stage: Stage,
    /// The target (square coordinates).
    pub target: [f64; 2],
    /// Motor parameters scaled to [0, 1].
    pub params: [f64; 4],
    /// Where it landed (square coordinates).
    pub landed: [f64; 2],
    /// Distance to the target (square units).
    pub distance: f64,
    /// Waist angle at release (degrees).
    pub waist_deg: f64,
    /// Whether it hit the square.
    pub on_square: bool,
    /// Board hit (0: none).
    pub board: u8,
    /// Fitness (Eq 9).
    pub fitness: f64,
    /// Whether it was accepted (accurate and reasonable).
    pub accepted: bool,
}

impl PitchRecord {
    /// A record of outcome `o`.
    pub fn new(
        pitch: u64,
        stage: Stage,
        target: [f64; 2],
        params: [f64; 4],
        o: &PitchOutcome,
        fitness: f64,
        accepted: bool,
    ) -> PitchRecord {
        PitchRecord {
            pitch,
            stage,
            target,
            params,
            landed: o.square,
            distance: o.distance_to(target),
            waist_deg: o.waist_angle.to_degrees(),
            on_square: o.on_square,
            board: o.board.unwrap_or(0),
            fitness,
            accepted,
        }
    }
}
