//! A robot model inserted into a rapier world as one multibody (reduced coordinates) with a
//! fixed base, driven by praxis's own joint controller.

use nalgebra::{Isometry3, Vector3};
use praxis_robot::collision::to_pose;
use praxis_robot::{DofMask, Frame, InverseDynamics, RobotModel};
use rapier3d::prelude::*;

mod builder;
mod insert;

pub use self::builder::SimRobotBuilder;
use crate::error::check_vector;
use crate::{Coupling, JointController, SimError, World};

/// Index of a robot in its [`crate::Scene`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RobotHandle(pub(crate) usize);

#[derive(Debug, Clone)]
struct SimJoint {
    handle: MultibodyJointHandle,
    prismatic: bool,
    /// Unit axis in the child body frame.
    axis: Vector3<f64>,
    parent_body: RigidBodyHandle,
    child_body: RigidBodyHandle,
    /// Entry of the model's joint vector.
    index: usize,
    max_velocity: f64,
    max_effort: f64,
}

/// The runtime state of a simulated robot, readable after every step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotState {
    /// Positions of the enabled joints.
    pub q: Vec<f64>,
    /// Velocities of the enabled joints.
    pub qd: Vec<f64>,
    /// Torques applied in the last substep.
    pub torque: Vec<f64>,
    /// Mean torques over the last step's substeps (what the observation reports).
    pub mean_torque: Vec<f64>,
    /// Work done by the joint torques in the last step, Σ τ·ω·Δt over its substeps (J).
    pub step_energy: f64,
    /// Sum of |τ·ω·Δt| in the last step: energy spent, counting braking as spent too (J).
    pub step_energy_abs: f64,
    /// Work since the last reset (J).
    pub total_energy: f64,
    /// Steps since the last reset.
    pub steps: u64,
}

/// A robot in a world.
#[derive(Debug, Clone)]
pub struct SimRobot {
    model: RobotModel,
    mask: DofMask,
    controller: JointController,
    dynamics: InverseDynamics,
    bodies: Vec<RigidBodyHandle>,
    /// For each link: its body (index into `bodies`) and the link frame in the body frame.
    link_body: Vec<(usize, Frame)>,
    joints: Vec<SimJoint>,
    /// The mass matrix's diagonal at the rest pose, per enabled joint (independent loops).
    inertia: Vec<f64>,
    targets: Vec<f64>,
    /// Full joint vectors of the controller's dynamics pass (disabled joints at rest, still).
    q_full: Vec<f64>,
    qd_full: Vec<f64>,
    qdd_full: Vec<f64>,
    /// Joint velocities the controller saw at the start of the current substep.
    qd_before: Vec<f64>,
    /// Per enabled joint: the commanded acceleration, held and inertial torques of the
    /// control law ([`JointController::torques`]), and the effort limit.
    accel: Vec<Option<f64>>,
    held: Vec<f64>,
    inertial: Vec<f64>,
    max_effort: Vec<f64>,
    state: RobotState,
}

/// Robot colliders touch the ground and other bodies but never each other: self-collision
/// is detected kinematically (praxis-robot's checker), and the capsules of adjacent links
/// overlap by construction.
const ROBOT_GROUPS: InteractionGroups = InteractionGroups::new(
    Group::GROUP_1,
    Group::ALL.difference(Group::GROUP_1),
    InteractionTestMode::And,
);

fn iso_to_pose(iso: &Isometry3<f64>) -> Pose {
    to_pose(&Frame::from_isometry(iso))
}

fn vec3(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

impl SimRobot {
    /// The robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The enabled joints.
    pub fn dof_mask(&self) -> &DofMask {
        &self.mask
    }

    /// The controller.
    pub fn controller(&self) -> &JointController {
        &self.controller
    }

    /// Number of enabled joints (the length of targets and state vectors).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The state after the last step.
    pub fn state(&self) -> &RobotState {
        &self.state
    }

    /// The full joint vector (disabled joints at rest) of the current state.
    pub fn full_positions(&self) -> Vec<f64> {
        let mut q = self.model.rest_pose().to_vec();
        for (j, v) in self.joints.iter().zip(&self.state.q) {
            q[j.index] = *v;
        }
        q
    }

    /// Set the controller's targets (positions, velocities or torques of the enabled joints).
    pub fn set_targets(&mut self, targets: &[f64]) -> Result<(), SimError> {
        check_vector("joint targets", targets, self.joints.len())?;
        self.targets.copy_from_slice(targets);
        Ok(())
    }

    /// The current targets.
    pub fn targets(&self) -> &[f64] {
        &self.targets
    }

    /// Teleport the enabled joints to positions `q` with velocities `qd` (no dynamics), and
    /// reset the energy counters. Position targets are set to `q` (hold).
    pub fn set_state(&mut self, world: &mut World, q: &[f64], qd: &[f64]) -> Result<(), SimError> {
        check_vector("joint positions", q, self.joints.len())?;
        check_vector("joint velocities", qd, self.joints.len())?;
        let physics = &mut world.physics;
        if let Some(first) = self.joints.first() {
            let Some((mb, _)) = physics.multibody_joints.get_mut(first.handle) else {
                return Ok(());
            };
            let mut disp = vec![0.0f32; mb.ndofs()];
            let mut vel = vec![0.0f32; mb.ndofs()];
            for (k, j) in self.joints.iter().enumerate() {
                if let Some((mb, link_id)) = physics.multibody_joints.get(j.handle) {
                    let Some(link) = mb.link(link_id) else {
                        continue;
                    };
                    let coord = link.joint().coords()[if j.prismatic { 0 } else { 3 }];
                    disp[link.assembly_id()] = q[k] as f32 - coord;
                    vel[link.assembly_id()] = qd[k] as f32;
                }
            }
            if let Some((mb, _)) = physics.multibody_joints.get_mut(first.handle) {
                mb.apply_displacements(&disp);
                mb.generalized_velocity_mut().copy_from_slice(&vel);
                mb.forward_kinematics(&physics.bodies, false);
                mb.update_rigid_bodies(&mut physics.bodies, true);
            }
        }
        if self.controller.mode == crate::ControlMode::Position {
            self.targets.copy_from_slice(q);
        }
        self.read(world);
        self.state.torque.iter_mut().for_each(|t| *t = 0.0);
        self.state.mean_torque.iter_mut().for_each(|t| *t = 0.0);
        self.state.step_energy = 0.0;
        self.state.step_energy_abs = 0.0;
        self.state.total_energy = 0.0;
        self.state.steps = 0;
        Ok(())
    }

    /// Read positions and velocities from the physics into the state.
    pub(crate) fn read(&mut self, world: &World) {
        for (k, j) in self.joints.iter().enumerate() {
            if let Some((mb, link_id)) = world.physics.multibody_joints.get(j.handle)
                && let Some(link) = mb.link(link_id)
            {
                self.state.q[k] = link.joint().coords()[if j.prismatic { 0 } else { 3 }] as f64;
                self.state.qd[k] = mb.joint_velocity(link)[0] as f64;
            }
        }
    }

    /// Compute and apply the joint torques for the next substep: the controller's law
    /// ([`JointController::torques`]) on the robot's dynamics; an error of the dynamics
    /// pass is returned, never turned into a torque.
    pub(crate) fn apply_torques(&mut self, world: &mut World) -> Result<(), SimError> {
        self.read(world);
        self.qd_before.copy_from_slice(&self.state.qd);
        let c = self.controller;
        let dt = world.substep_dt();
        for (k, j) in self.joints.iter().enumerate() {
            let (q, qd) = (self.state.q[k], self.state.qd[k]);
            self.q_full[j.index] = q;
            self.qd_full[j.index] = qd;
            self.accel[k] = c.acceleration(self.targets[k], q, qd, j.max_velocity, dt);
            self.qdd_full[j.index] = self.accel[k].unwrap_or(0.0);
        }
        if self.accel.iter().any(Option::is_some) {
            let g = if c.gravity_compensation {
                Vector3::from(world.gravity())
            } else {
                Vector3::zeros()
            };
            match c.coupling {
                Coupling::Independent => {
                    // The gravity feed-forward needs an RNEA pass only when it is on.
                    let gravity = if c.gravity_compensation {
                        Some(self.dynamics.gravity_torques(&self.q_full, &g)?)
                    } else {
                        None
                    };
                    for (k, j) in self.joints.iter().enumerate() {
                        self.held[k] = gravity.as_ref().map_or(0.0, |t| t[j.index]);
                        self.inertial[k] = self.inertia[k] * self.qdd_full[j.index];
                    }
                }
                Coupling::ComputedTorque => {
                    let (inertial, bias) = self.dynamics.torques_split(
                        &self.q_full,
                        &self.qd_full,
                        &self.qdd_full,
                        &g,
                    )?;
                    for (k, j) in self.joints.iter().enumerate() {
                        self.held[k] = bias[j.index];
                        self.inertial[k] = inertial[j.index];
                    }
                }
            }
        }
        c.torques(
            &self.accel,
            &self.targets,
            &self.held,
            &self.inertial,
            &self.max_effort,
            &mut self.state.torque,
        );
        let bodies = &mut world.physics.bodies;
        for &h in &self.bodies {
            if let Some(rb) = bodies.get_mut(h) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        for (k, j) in self.joints.iter().enumerate() {
            let tau = self.state.torque[k];
            let Some(child) = bodies.get(j.child_body) else {
                continue;
            };
            let axis = child.rotation() * vec3(&j.axis);
            let at = child.translation();
            let t = axis * tau as f32;
            for (h, sign) in [(j.child_body, 1.0f32), (j.parent_body, -1.0)] {
                if let Some(rb) = bodies.get_mut(h) {
                    if j.prismatic {
                        rb.add_force_at_point(t * sign, at, true);
                    } else {
                        rb.add_torque(t * sign, true);
                    }
                }
            }
        }
        Ok(())
    }

    /// Account the work of the substep just taken.
    pub(crate) fn after_substep(&mut self, world: &World, first: bool, substeps: usize) {
        self.read(world);
        let dt = world.substep_dt();
        if first {
            self.state.step_energy = 0.0;
            self.state.step_energy_abs = 0.0;
            self.state.mean_torque.iter_mut().for_each(|t| *t = 0.0);
        }
        for k in 0..self.joints.len() {
            // The torque is constant over the substep; the joint speed goes from the value
            // the controller saw to the one after the step: use their mean.
            let w = self.state.torque[k] * 0.5 * (self.qd_before[k] + self.state.qd[k]) * dt;
            self.state.step_energy += w;
            self.state.step_energy_abs += w.abs();
            self.state.mean_torque[k] += self.state.torque[k] / substeps as f64;
        }
    }

    pub(crate) fn finish_step(&mut self) -> Result<(), SimError> {
        self.state.total_energy += self.state.step_energy;
        self.state.steps += 1;
        for (k, j) in self.joints.iter().enumerate() {
            if !(self.state.q[k].is_finite() && self.state.qd[k].is_finite()) {
                return Err(SimError::NonFinite {
                    joint: self.model.actuated_joint(j.index).name.clone(),
                    steps: self.state.steps,
                });
            }
        }
        Ok(())
    }

    /// World position and velocity (m, m/s) of a point fixed in a link, given in the link's
    /// frame, from the physics (the rigid body carrying the link).
    pub fn link_point_state(
        &self,
        world: &World,
        link: praxis_robot::LinkId,
        point: [f64; 3],
    ) -> Option<([f64; 3], [f64; 3])> {
        let (g, offset) = self.link_body.get(link.index())?;
        let rb = world.physics.bodies.get(self.bodies[*g])?;
        let frame = pose_to_frame(rb.position()).compose(offset);
        let p = frame.rotation * Vector3::from(point) + frame.translation;
        let v = rb.velocity_at_point(Vector::new(p.x as f32, p.y as f32, p.z as f32));
        Some(([p.x, p.y, p.z], [v.x as f64, v.y as f64, v.z as f64]))
    }

    /// World frames of all links from the physics (for rendering and checks).
    pub fn link_frames(&self, world: &World) -> Vec<Frame> {
        self.link_body
            .iter()
            .map(|(g, offset)| {
                let body = world.physics.bodies.get(self.bodies[*g]);
                let f = body.map_or(Frame::identity(), |rb| pose_to_frame(rb.position()));
                f.compose(offset)
            })
            .collect()
    }
}

/// A rapier (f32) pose as an f64 frame.
pub(crate) fn pose_to_frame(p: &Pose) -> Frame {
    let r = rapier3d::glamx::Mat3::from_quat(p.rotation);
    Frame {
        rotation: nalgebra::Matrix3::new(
            r.x_axis.x as f64,
            r.y_axis.x as f64,
            r.z_axis.x as f64,
            r.x_axis.y as f64,
            r.y_axis.y as f64,
            r.z_axis.y as f64,
            r.x_axis.z as f64,
            r.y_axis.z as f64,
            r.z_axis.z as f64,
        ),
        translation: Vector3::new(
            p.translation.x as f64,
            p.translation.y as f64,
            p.translation.z as f64,
        ),
    }
}
