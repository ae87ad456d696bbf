//! The scratch memory of the dynamics passes, so that a simulation step allocates nothing.

use nalgebra::{Matrix3, Vector3};

use crate::kinematics::Frame;

/// One link's mass properties in world axes for the current pose.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BodyWorld {
    /// Centre of mass relative to the link-frame origin, in world axes.
    pub(crate) com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in world axes.
    pub(crate) inertia: Matrix3<f64>,
}

/// Per-link scratch of one RNEA pass.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LinkState {
    pub(crate) omega: Vector3<f64>,
    pub(crate) alpha: Vector3<f64>,
    /// Linear acceleration of the link-frame origin.
    pub(crate) acc: Vector3<f64>,
    pub(crate) force: Vector3<f64>,
    pub(crate) moment: Vector3<f64>,
}

/// Scratch buffers for [`InverseDynamics::mass_matrix_and_bias`](crate::InverseDynamics::mass_matrix_and_bias),
/// made once by [`InverseDynamics::workspace`](crate::InverseDynamics::workspace) and
/// reused every step. After a pass it holds the link frames of the positions it was given.
#[derive(Debug, Clone)]
pub struct DynamicsWorkspace {
    pub(crate) frames: Vec<Frame>,
    pub(crate) bodies: Vec<BodyWorld>,
    /// Per joint: its axis in world axes, and its twist (angular velocity, linear velocity
    /// of the point at the world origin) for a unit joint rate.
    pub(crate) axes: Vec<Vector3<f64>>,
    pub(crate) twists: Vec<(Vector3<f64>, Vector3<f64>)>,
    pub(crate) links: Vec<LinkState>,
    /// (mass, first moment Σ m c, rotational inertia about the world origin) per subtree.
    pub(crate) subtree: Vec<(f64, Vector3<f64>, Matrix3<f64>)>,
    pub(crate) zero: Vec<f64>,
}

impl DynamicsWorkspace {
    pub(crate) fn new(links: usize, joints: usize, dof: usize) -> DynamicsWorkspace {
        DynamicsWorkspace {
            frames: vec![Frame::identity(); links],
            bodies: vec![BodyWorld::default(); links],
            axes: vec![Vector3::zeros(); joints],
            twists: vec![(Vector3::zeros(), Vector3::zeros()); joints],
            links: vec![LinkState::default(); links],
            subtree: vec![(0.0, Vector3::zeros(), Matrix3::zeros()); links],
            zero: vec![0.0; dof],
        }
    }

    /// The link frames (world from link) of the last pass's positions.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The link frames, for a caller that recomputes them (a Jacobian at the same pose).
    pub fn frames_mut(&mut self) -> &mut [Frame] {
        &mut self.frames
    }
}
