//! Errors of the simulation layer.

/// Everything that can go wrong building or stepping a simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A robot feature the simulation does not support yet.
    #[error("robot '{robot}': {what} is not supported by the simulation")]
    Unsupported {
        /// The robot's name.
        robot: String,
        /// What, e.g. `mimic joint 'x'`.
        what: String,
    },
    /// A vector of the wrong length (joint targets, positions, velocities).
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength {
        /// Which vector.
        what: &'static str,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A NaN or infinite input value.
    #[error("{what}[{index}] is not finite: {value}")]
    NotFinite {
        /// Which vector.
        what: &'static str,
        /// Position in it.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A builder parameter out of range.
    #[error("invalid {field} = {value}: {why}")]
    InvalidParameter {
        /// The parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        why: &'static str,
    },
    /// The physics produced a non-finite state (a blow-up).
    #[error("physics blow-up: non-finite state of joint '{joint}' after {steps} steps")]
    NonFinite {
        /// The first joint found non-finite.
        joint: String,
        /// Steps taken since the last reset.
        steps: u64,
    },
    /// A robot handle that does not belong to this scene.
    #[error("no robot with handle {index} in this scene")]
    UnknownRobot {
        /// The handle's index.
        index: usize,
    },
    /// An object handle that does not belong to this world.
    #[error("no object with handle {index} in this world")]
    UnknownObject {
        /// The handle's index.
        index: usize,
    },
    /// An object's state became non-finite (a blow-up).
    #[error("physics blow-up: non-finite state of object '{object}' after {steps} steps")]
    ObjectBlowUp {
        /// The object.
        object: String,
        /// Steps taken.
        steps: u64,
    },
    /// An error of the robot model (boxed: it is large and rare).
    #[error(transparent)]
    Model(Box<praxis_robot::ModelError>),
    /// A joint vector rejected by the robot model.
    #[error(transparent)]
    Lookup(#[from] praxis_robot::LookupError),
}

impl From<praxis_robot::ModelError> for SimError {
    fn from(e: praxis_robot::ModelError) -> Self {
        SimError::Model(Box::new(e))
    }
}

/// `x` must hold `expected` values (the error names it as `what`).
pub(crate) fn check_length(what: &'static str, x: &[f64], expected: usize) -> Result<(), SimError> {
    if x.len() != expected {
        return Err(SimError::WrongLength {
            what,
            expected,
            got: x.len(),
        });
    }
    Ok(())
}

/// `x` must hold `expected` finite values.
pub(crate) fn check_vector(what: &'static str, x: &[f64], expected: usize) -> Result<(), SimError> {
    check_length(what, x, expected)?;
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SimError::NotFinite { what, index, value });
    }
    Ok(())
}
