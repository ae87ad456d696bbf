//! Learning-rate schedules shared by the learners.

/// Cosine decay from `start` (progress 0) to `end` (progress 1):
/// `end + ½(start − end)(1 + cos πp)`.
pub fn cosine_decay(start: f64, end: f64, progress: f64) -> f64 {
    end + 0.5 * (start - end) * (1.0 + (std::f64::consts::PI * progress).cos())
}

/// How a learning rate changes over a run (`constant`, `linear`, `cosine`): the sweep
/// axis of the thesis's future work ("different learning rates and schedules").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LrSchedule {
    /// The initial rate throughout.
    #[default]
    Constant,
    /// Linear decay from the initial rate to 0 at the end (Stable-Baselines3's
    /// `linear_schedule`).
    Linear,
    /// Cosine decay from the initial rate to 0 at the end.
    Cosine,
}

impl LrSchedule {
    /// Every schedule.
    pub const ALL: [LrSchedule; 3] = [LrSchedule::Constant, LrSchedule::Linear, LrSchedule::Cosine];

    /// The rate at `progress` ∈ [0, 1] of a run that starts at `initial`.
    pub fn rate(self, initial: f64, progress: f64) -> f64 {
        let p = progress.clamp(0.0, 1.0);
        match self {
            LrSchedule::Constant => initial,
            LrSchedule::Linear => initial * (1.0 - p),
            LrSchedule::Cosine => cosine_decay(initial, 0.0, p),
        }
    }

    /// Its name in configs and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            LrSchedule::Constant => "constant",
            LrSchedule::Linear => "linear",
            LrSchedule::Cosine => "cosine",
        }
    }
}

impl std::fmt::Display for LrSchedule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for LrSchedule {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        LrSchedule::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| format!("unknown schedule `{s}` (constant, linear or cosine)"))
    }
}

#[cfg(test)]
mod tests {
    use super::{LrSchedule, cosine_decay};

    #[test]
    fn schedules_start_at_the_initial_rate_and_decay_to_zero() {
        for k in LrSchedule::ALL {
            assert_eq!(k.rate(3e-4, 0.0), 3e-4, "{k}");
            assert_eq!(k.as_str().parse::<LrSchedule>(), Ok(k));
        }
        assert_eq!(LrSchedule::Constant.rate(3e-4, 1.0), 3e-4);
        assert!((LrSchedule::Linear.rate(3e-4, 0.25) - 2.25e-4).abs() < 1e-18);
        assert!(LrSchedule::Cosine.rate(3e-4, 1.0).abs() < 1e-18);
        assert!(LrSchedule::Cosine.rate(1.0, 0.25) > LrSchedule::Linear.rate(1.0, 0.25));
        assert!("step".parse::<LrSchedule>().unwrap_err().contains("`step`"));
    }

    #[test]
    fn cosine_decay_runs_from_start_to_end() {
        assert_eq!(cosine_decay(1.0, 0.1, 0.0), 1.0);
        assert!((cosine_decay(1.0, 0.1, 1.0) - 0.1).abs() < 1e-15);
        assert!((cosine_decay(1.0, 0.0, 0.5) - 0.5).abs() < 1e-15);
    }
}
