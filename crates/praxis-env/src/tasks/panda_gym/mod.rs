//! panda-gym's tasks on praxis's physics: the shared arm (`arm.rs`, also PandaReach-v0's),
//! the six tasks' tables, objects, goals and ranges (`task.rs`), the goal-conditioned env
//! ([`PandaTask`], `panda_task.rs`) and the scripted experts that solve them from the
//! observation alone ([`Expert`], `expert.rs`).

pub use self::expert::Expert;
pub use self::panda_task::{
    Control, FINGER_ACTION_SCALE, PandaTask, PandaTaskConfig, RewardType, parse_task_id, task_id,
};
pub use self::task::{CUBE, GoalKind, TaskKind};

pub(crate) mod arm;
mod expert;
mod panda_task;
mod task;
