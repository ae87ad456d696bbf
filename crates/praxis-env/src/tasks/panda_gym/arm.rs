//! panda-gym's Panda on praxis's joint-space physics, shared by `PandaReach-v0` and the
//! goal-conditioned tasks: the arm with PyBullet's mass properties and its fingertips'
//! compliant contact with the table, PyBullet's motors, the end effector's state as
//! PyBullet reports it, and the gripper-down orientation of panda-gym's IK.

use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};
use praxis_robot::{DampedPoseIk, DofMask, Frame, Jacobian, KinematicTree, LinkId, RobotModel};
use praxis_sim::{ArticulatedRobot, GroundContact};

use super::super::panda_reach::{REACH_ACTION_SCALE, REACH_BASE};
use crate::EnvError;

/// panda-gym's Reach and Push table (`create_table(length=1.1, width=0.7, height=0.4,
/// x_offset=-0.3)`): its top at z = 0, x ∈ [−0.85, 0.25], y ∈ ±0.35.
pub const REACH_TABLE_TOP: TableTop = TableTop {
    x: [-0.85, 0.25],
    y: [-0.35, 0.35],
    z: 0.0,
};

/// panda-gym's table under the fingertips: x and y extents and the top's height, in the
/// world frame, and where the robot's base stands in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableTop {
    /// Extent along x (m).
    pub x: [f64; 2],
    /// Extent along y (m).
    pub y: [f64; 2],
    /// Height of the top (m).
    pub z: f64,
}

/// The corners of a Panda fingertip's flat end in the left finger's frame (m): PyBullet's
/// collision mesh `finger.obj` with its 1 mm collision margin. The right finger's mesh is
/// turned by π about z, so its corners are these with x and y negated.
const FINGERTIP_CORNERS: [[f64; 3]; 4] = [
    [0.0058, 0.0143, 0.0548],
    [-0.0053, 0.0143, 0.0548],
    [-0.0055, 0.0, 0.0548],
    [0.0061, 0.0, 0.0548],
];

/// The fingers' contact stiffness and damping in PyBullet's Panda (N/m, N·s/m), and the
/// friction of finger (1.0) on table (0.5), PyBullet's product of the two.
pub const FINGER_CONTACT: (f64, f64, f64) = (30000.0, 1000.0, 0.5);

/// Bullet's contact breaking threshold for a fingertip (m): 0.02 × the angular motion disc of
/// `finger.obj` (its bounding sphere's radius plus the sphere centre's distance from the link
/// origin, ≈ 62 mm). A fingertip that close above the table is already a contact.
pub const FINGER_CONTACT_THRESHOLD: f64 = 0.00125;

/// panda-gym's motor force limits (N·m for the arm, N for the fingers).
pub const REACH_MOTOR_FORCES: [f64; 9] = [87.0, 87.0, 87.0, 87.0, 12.0, 120.0, 120.0, 170.0, 170.0];

/// The arm on joint coordinates with panda-gym's table under the fingertips.
pub fn panda_gym_arm(model: &RobotModel, timestep: f64) -> Result<ArticulatedRobot, EnvError> {
    panda_gym_arm_on(model, timestep, &REACH_TABLE_TOP, REACH_BASE)
}

/// The arm on joint coordinates with `table` under its fingertips, its base at `base`
/// (world frame).
pub fn panda_gym_arm_on(
    model: &RobotModel,
    timestep: f64,
    table: &TableTop,
    base: [f64; 3],
) -> Result<ArticulatedRobot, EnvError> {
    let mut arm = ArticulatedRobot::new(model, timestep, Vector3::new(0.0, 0.0, -9.81))?;
    let corners = |sign: f64| -> Vec<Point3<f64>> {
        FINGERTIP_CORNERS
            .iter()
            .map(|c| Point3::new(sign * c[0], sign * c[1], c[2]))
            .collect()
    };
    let (stiffness, damping, friction) = FINGER_CONTACT;
    arm.set_ground(Some(GroundContact {
        height: table.z - base[2],
        x: (table.x[0] - base[0], table.x[1] - base[0]),
        y: (table.y[0] - base[1], table.y[1] - base[1]),
        points: vec![
            (model.link_id("panda_leftfinger")?, corners(1.0)),
            (model.link_id("panda_rightfinger")?, corners(-1.0)),
        ],
        stiffness,
        damping,
        friction,
        speculative: FINGER_CONTACT_THRESHOLD,
    }));
    Ok(arm)
}

/// panda-gym's end-effector orientation target, (x, y, z, w) = (1, 0, 0, 0): the gripper
/// pointing down.
fn gripper_down() -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(0.0, 1.0, 0.0, 0.0))
}

/// The end effector's position and velocity as PyBullet reports them (its cached link
/// transforms lag one physics step): the position from the joint positions before the
/// last physics step; the velocity of the current state, in the link frame, turned into
/// the world by that earlier rotation. Both in the robot's base frame.
pub fn ee_state(
    kinematics: &KinematicTree,
    frames: &mut [Frame],
    jacobian: &mut Jacobian,
    arm: &ArticulatedRobot,
    ee: LinkId,
) -> Result<([f64; 3], [f64; 3]), EnvError> {
    let tip = kinematics.jacobian(arm.positions(), ee, &Point3::origin(), frames, jacobian)?;
    let mut v = Vector3::zeros();
    for (c, w) in arm.velocities().iter().enumerate() {
        v += jacobian.linear(c) * *w;
    }
    let before = kinematics.forward_link(arm.previous_positions(), ee, frames)?;
    let v = before.rotation * (tip.rotation.transpose() * v);
    let p = before.translation;
    Ok(([p.x, p.y, p.z], [v.x, v.y, v.z]))
}

/// What panda-gym's arm shows, in the robot's base frame (the view's origin is the base in
/// panda-gym's world): the links at `frames` (FK of `joints`), and as the end effector the
/// position the observation reports, `ee` in the world frame (PyBullet's link state, which
/// lags the drawn links by a physics step, as panda-gym's does).
pub fn arm_view<'a>(
    model: &'a RobotModel,
    frames: &[Frame],
    joints: Vec<f64>,
    ee: [f64; 3],
) -> crate::render::View<'a> {
    crate::render::View {
        origin: REACH_BASE,
        end_effector: Some([0, 1, 2].map(|k| ee[k] - REACH_BASE[k])),
        robot: Some(crate::render::RobotView {
            model,
            frames: frames.to_vec(),
            joints,
        }),
        ..Default::default()
    }
}

/// panda-gym's end-effector action: the target is the end effector's position `ee`
/// (world frame) + 0.05·a with its z kept ≥ 0, turned into joints by PyBullet's pose IK
/// from `q` with the gripper down, moving the joints `mask` enables.
pub fn ee_action_targets(
    ik: &mut DampedPoseIk,
    q: &[f64],
    ee: [f64; 3],
    a: &[f64],
    mask: &DofMask,
) -> Result<Vec<f64>, EnvError> {
    let mut goal = Vector3::from(ee) + REACH_ACTION_SCALE * Vector3::new(a[0], a[1], a[2]);
    goal.z = goal.z.max(0.0);
    let goal = goal - Vector3::from(REACH_BASE);
    Ok(ik.solve_masked(q, &goal, &gripper_down(), mask)?)
}
