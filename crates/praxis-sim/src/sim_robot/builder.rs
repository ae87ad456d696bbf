//! [`SimRobotBuilder`]: how a robot is inserted into a world.

use praxis_robot::{DofMask, RobotModel};

use crate::JointController;

/// Configures the insertion of a robot: which joints are free, the controller, limits.
#[derive(Debug, Clone)]
pub struct SimRobotBuilder {
    pub(super) model: RobotModel,
    pub(super) mask: DofMask,
    pub(super) controller: JointController,
    pub(super) joint_limits: bool,
    pub(super) initial: Option<Vec<f64>>,
}

impl SimRobotBuilder {
    /// All actuated joints free, the default controller, URDF position limits on, starting
    /// at the model's rest pose.
    pub fn new(model: &RobotModel) -> Self {
        SimRobotBuilder {
            mask: DofMask::all(model),
            model: model.clone(),
            controller: JointController::default(),
            joint_limits: true,
            initial: None,
        }
    }
    /// The free joints; the others are welded at the rest pose (their links merge into one body).
    pub fn dof_mask(mut self, mask: DofMask) -> Self {
        self.mask = mask;
        self
    }
    /// The joint controller.
    pub fn controller(mut self, c: JointController) -> Self {
        self.controller = c;
        self
    }
    /// Whether the URDF position limits are enforced (as rapier joint limits).
    pub fn joint_limits(mut self, on: bool) -> Self {
        self.joint_limits = on;
        self
    }
    /// The initial full joint vector (default: the rest pose).
    pub fn initial(mut self, q: Vec<f64>) -> Self {
        self.initial = Some(q);
        self
    }
}
