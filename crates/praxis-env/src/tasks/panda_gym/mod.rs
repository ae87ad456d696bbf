//! panda-gym's tasks on praxis's physics: the shared arm (`arm.rs`, also PandaReach-v0's),
//! the three tasks' tables, objects and ranges (`task.rs`) and the goal-conditioned env
//! ([`PandaTask`], `panda_task.rs`).

pub use self::panda_task::{Control, PandaTask, PandaTaskConfig, RewardType, task_id};
pub use self::task::TaskKind;

pub(crate) mod arm;
mod panda_task;
mod task;
