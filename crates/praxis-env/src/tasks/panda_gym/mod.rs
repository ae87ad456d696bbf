//! panda-gym's tasks on praxis's physics.

pub(crate) mod arm;
