//! Errors of the optimisers.

/// Everything that can go wrong configuring or driving an optimiser.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimError {
    /// A configuration value out of range.
    #[error("invalid {field} = {value}: {why}")]
    InvalidConfig {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        why: &'static str,
    },
    /// `tell` got a different number of costs than `ask` handed out candidates.
    #[error("told {got} costs for {expected} candidates")]
    CountMismatch {
        /// Candidates asked.
        expected: usize,
        /// Costs told.
        got: usize,
    },
    /// A cost is NaN.
    #[error("cost of candidate {index} is NaN")]
    NanCost {
        /// The candidate.
        index: usize,
    },
    /// A vector of the wrong dimension.
    #[error("expected dimension {expected}, got {got}")]
    WrongDimension {
        /// The optimiser's dimension.
        expected: usize,
        /// The given one.
        got: usize,
    },
}
