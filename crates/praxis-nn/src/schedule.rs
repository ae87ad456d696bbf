//! Learning-rate schedules shared by the learners.

/// Cosine decay from `start` (progress 0) to `end` (progress 1):
/// `end + ½(start − end)(1 + cos πp)`.
pub fn cosine_decay(start: f64, end: f64, progress: f64) -> f64 {
    end + 0.5 * (start - end) * (1.0 + (std::f64::consts::PI * progress).cos())
}

#[cfg(test)]
mod tests {
    use super::cosine_decay;

    #[test]
    fn cosine_decay_runs_from_start_to_end() {
        assert_eq!(cosine_decay(1.0, 0.1, 0.0), 1.0);
        assert!((cosine_decay(1.0, 0.1, 1.0) - 0.1).abs() < 1e-15);
        assert!((cosine_decay(1.0, 0.0, 0.5) - 0.5).abs() < 1e-15);
    }
}
