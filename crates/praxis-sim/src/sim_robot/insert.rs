//! Inserting a robot into a rapier world, pass by pass: the model checked, its links
//! grouped into rigid bodies across welded joints, the bodies with their merged mass
//! properties, their colliders, the multibody joints, then the controller's state.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use praxis_robot::collision::{parry_shape, to_pose};
use praxis_robot::{DofMask, Frame, InverseDynamics, JointKind, KinematicTree, RobotModel};
use rapier3d::prelude::*;

use super::{ROBOT_GROUPS, RobotState, SimJoint, SimRobot, SimRobotBuilder, iso_to_pose, vec3};
use crate::{SimError, World};

impl SimRobot {
    /// Insert the robot into `world`, pass by pass: check the model, group its links into
    /// rigid bodies (merged across welded joints), then the bodies, their colliders and
    /// the multibody joints, and finally the controller's state.
    pub(crate) fn insert(b: SimRobotBuilder, world: &mut World) -> Result<SimRobot, SimError> {
        let model = b.model;
        let mask = b.mask;
        let q0 = b.initial.unwrap_or_else(|| model.rest_pose().to_vec());
        check_supported(&model, &mask, &q0)?;
        let live = live_joints(&model, &mask);
        // Rigid offsets are taken at the rest pose (disabled joints are welded there).
        let kin = KinematicTree::new(&model);
        let mut frames = kin.frames_buffer();
        kin.forward(model.rest_pose(), &mut frames)?;
        let (link_body, heads) = group_links(&model, &live, &frames);
        let physics = &mut world.physics;
        let bodies = insert_bodies(&model, &link_body, &heads, &frames, physics)?;
        insert_colliders(&model, &link_body, &bodies, physics)?;
        let joints = insert_joints(&model, &live, &link_body, &bodies, b.joint_limits, physics)?;
        // No hidden joint damping: every torque on the joints is praxis's.
        if let Some(j) = joints.first()
            && let Some((mb, _)) = physics.multibody_joints.get_mut(j.handle)
        {
            mb.damping_mut().fill(0.0);
        }
        let dynamics = InverseDynamics::new(&model);
        let mm = dynamics.mass_matrix(model.rest_pose())?;
        let inertia = joints.iter().map(|j| mm[(j.index, j.index)]).collect();
        let n = joints.len();
        let mut robot = SimRobot {
            targets: joints.iter().map(|j| q0[j.index]).collect(),
            q_full: model.rest_pose().to_vec(),
            qd_full: vec![0.0; model.dof()],
            qdd_full: vec![0.0; model.dof()],
            qd_before: vec![0.0; n],
            accel: vec![None; n],
            held: vec![0.0; n],
            inertial: vec![0.0; n],
            max_effort: joints.iter().map(|j| j.max_effort).collect(),
            model,
            mask,
            controller: b.controller,
            dynamics,
            bodies,
            link_body,
            joints,
            inertia,
            state: RobotState {
                q: vec![0.0; n],
                qd: vec![0.0; n],
                torque: vec![0.0; n],
                mean_torque: vec![0.0; n],
                ..Default::default()
            },
        };
        let q_enabled: Vec<f64> = robot.joints.iter().map(|j| q0[j.index]).collect();
        robot.set_state(world, &q_enabled, &vec![0.0; n])?;
        if robot.controller.mode != crate::ControlMode::Position {
            robot.targets.iter_mut().for_each(|t| *t = 0.0);
        }
        Ok(robot)
    }
}

/// The model and mask a [`SimRobot`] can simulate: a mask of the model's length, a valid
/// initial pose, no mimic joints.
fn check_supported(model: &RobotModel, mask: &DofMask, q0: &[f64]) -> Result<(), SimError> {
    if mask.dof() != model.dof() {
        return Err(SimError::WrongLength {
            what: "dof mask",
            expected: model.dof(),
            got: mask.dof(),
        });
    }
    model.check_joint_vector(q0, false)?;
    for j in model.joints() {
        if j.mimic.is_some() {
            return Err(SimError::Unsupported {
                robot: model.name().to_owned(),
                what: format!("mimic joint '{}'", j.name),
            });
        }
    }
    Ok(())
}

/// For each joint of the model: its index in the joint vector if it moves (actuated and
/// enabled), `None` if it is welded.
fn live_joints(model: &RobotModel, mask: &DofMask) -> Vec<Option<usize>> {
    model
        .joints()
        .iter()
        .enumerate()
        .map(|(ji, _)| {
            model
                .actuated_joints()
                .iter()
                .position(|a| a.index() == ji)
                .filter(|&i| mask.is_enabled(i))
        })
        .collect()
}

/// The links grouped into rigid bodies across welded joints: for each link its body
/// (index into the heads) and its frame in the body's, and each body's head link.
fn group_links(
    model: &RobotModel,
    live: &[Option<usize>],
    frames: &[Frame],
) -> (Vec<(usize, Frame)>, Vec<usize>) {
    let mut link_body: Vec<(usize, Frame)> = Vec::with_capacity(model.links().len());
    let mut heads: Vec<usize> = vec![0];
    for (l, link) in model.links().iter().enumerate() {
        match link.parent_joint {
            None => link_body.push((0, Frame::identity())),
            Some(j) if live[j.index()].is_some() => {
                heads.push(l);
                link_body.push((heads.len() - 1, Frame::identity()));
            }
            Some(j) => {
                let parent = model.joint(j).parent.index();
                let group = link_body[parent].0;
                let head = frames[heads[group]];
                let offset = Frame {
                    rotation: head.rotation.transpose() * frames[l].rotation,
                    translation: head.rotation.transpose()
                        * (frames[l].translation - head.translation),
                };
                link_body.push((group, offset));
            }
        }
    }
    (link_body, heads)
}

/// One rapier body per group, with the merged links' mass properties (the base fixed).
fn insert_bodies(
    model: &RobotModel,
    link_body: &[(usize, Frame)],
    heads: &[usize],
    frames: &[Frame],
    physics: &mut PhysicsWorld,
) -> Result<Vec<RigidBodyHandle>, SimError> {
    let mut bodies = Vec::with_capacity(heads.len());
    for (g, &head) in heads.iter().enumerate() {
        let mut mprops = MassProperties::default();
        let mut mass = 0.0;
        for (l, link) in model.links().iter().enumerate() {
            let (lg, offset) = link_body[l];
            if lg != g {
                continue;
            }
            if let Some(i) = &link.inertial {
                let origin = offset.compose(&Frame::from_isometry(&i.origin));
                let r = origin.rotation;
                let inertia = r * i.inertia * r.transpose();
                let m = rapier3d::glamx::Mat3::from_cols(
                    vec3(&inertia.column(0).into()),
                    vec3(&inertia.column(1).into()),
                    vec3(&inertia.column(2).into()),
                );
                mprops += MassProperties::with_inertia_matrix(
                    vec3(&origin.translation),
                    i.mass as f32,
                    m,
                );
                mass += i.mass;
            }
        }
        if g > 0 && mass <= 0.0 {
            return Err(SimError::Unsupported {
                robot: model.name().to_owned(),
                what: format!("moving link '{}' without mass", model.links()[head].name),
            });
        }
        let rb = if g == 0 {
            RigidBodyBuilder::fixed()
        } else {
            RigidBodyBuilder::dynamic()
        }
        .pose(to_pose(&frames[head]))
        .can_sleep(false)
        .additional_mass_properties(mprops)
        .build();
        bodies.push(physics.bodies.insert(rb));
    }
    Ok(bodies)
}

/// The links' collision shapes as colliders of their bodies.
fn insert_colliders(
    model: &RobotModel,
    link_body: &[(usize, Frame)],
    bodies: &[RigidBodyHandle],
    physics: &mut PhysicsWorld,
) -> Result<(), SimError> {
    for (l, link) in model.links().iter().enumerate() {
        let (g, offset) = link_body[l];
        for c in &link.collisions {
            let Some((shape, extra)) = parry_shape(&c.geometry) else {
                return Err(SimError::Unsupported {
                    robot: model.name().to_owned(),
                    what: format!("degenerate collision mesh of link '{}'", link.name),
                });
            };
            let local = offset.compose(&Frame::from_isometry(&(c.origin * extra)));
            let collider = ColliderBuilder::new(shape)
                .position(to_pose(&local))
                .density(0.0)
                .friction(0.8)
                .collision_groups(ROBOT_GROUPS)
                .build();
            physics
                .colliders
                .insert_with_parent(collider, bodies[g], &mut physics.bodies);
        }
    }
    Ok(())
}

/// A multibody joint between the bodies of each moving joint (with its limits if
/// `joint_limits`).
fn insert_joints(
    model: &RobotModel,
    live: &[Option<usize>],
    link_body: &[(usize, Frame)],
    bodies: &[RigidBodyHandle],
    joint_limits: bool,
    physics: &mut PhysicsWorld,
) -> Result<Vec<SimJoint>, SimError> {
    let mut joints = Vec::new();
    for (ji, joint) in model.joints().iter().enumerate() {
        let Some(index) = live[ji] else { continue };
        let parent_link = joint.parent.index();
        let (pg, parent_offset) = link_body[parent_link];
        let cg = link_body[joint.child.index()].0;
        let axis = joint.axis.into_inner();
        let align = UnitQuaternion::rotation_between(&Vector3::x(), &axis).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
        });
        let align_iso = Isometry3::from_parts(Default::default(), align);
        let frame1 = parent_offset.to_isometry() * joint.origin * align_iso;
        let prismatic = joint.kind == JointKind::Prismatic;
        let (axes, free) = if prismatic {
            (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX)
        } else {
            (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX)
        };
        let mut builder = GenericJointBuilder::new(axes)
            .local_frame1(iso_to_pose(&frame1))
            .local_frame2(iso_to_pose(&align_iso));
        let limits = joint.limits.unwrap_or(praxis_robot::JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        });
        if joint_limits && limits.is_bounded() {
            builder = builder.limits(free, [limits.lower as f32, limits.upper as f32]);
        }
        let handle = physics
            .multibody_joints
            .insert(bodies[pg], bodies[cg], builder.build(), true)
            .ok_or_else(|| SimError::Unsupported {
                robot: model.name().to_owned(),
                what: format!(
                    "joint '{}' (rapier refused the multibody joint)",
                    joint.name
                ),
            })?;
        joints.push(SimJoint {
            handle,
            prismatic,
            axis,
            parent_body: bodies[pg],
            child_body: bodies[cg],
            index,
            max_velocity: limits.velocity,
            max_effort: limits.effort,
        });
    }
    Ok(joints)
}
