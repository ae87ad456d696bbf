//! The subcommands, one module each.

pub mod bench;
pub mod robot;

/// Exit code of an error: 1 when a solver ran and found no solution, 2 for bad input.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    let not_converged = err
        .downcast_ref::<praxis_robot::IkError>()
        .is_some_and(|e| matches!(e, praxis_robot::IkError::NotConverged { .. }));
    if not_converged || err.downcast_ref::<Negative>().is_some() {
        1
    } else {
        2
    }
}

/// A command that ran correctly but whose answer is "no" (IK found no solution, the pose
/// collides): exit code 1, message on stderr.
#[derive(Debug)]
pub struct Negative(pub String);

impl std::fmt::Display for Negative {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Negative {}
