//! A scene: a world with the ground plane at z = 0, bodies and robots, stepped together.

use rapier3d::prelude::*;

use crate::{Body, BodyBuilder, BodyHandle, BodyKind, RobotHandle, SceneSnapshot, SimError};
use crate::{SimRobot, SimRobotBuilder, World};
use praxis_robot::Frame;
use praxis_robot::collision::{parry_shape, to_pose};

/// Collision groups of bodies that do not touch robots (robot colliders are group 1).
const NON_ROBOT_GROUPS: InteractionGroups = InteractionGroups::new(
    Group::GROUP_2,
    Group::ALL.difference(Group::GROUP_1),
    InteractionTestMode::And,
);

/// A world with a ground plane, bodies and robots.
#[derive(Debug)]
pub struct Scene {
    pub(crate) world: World,
    pub(crate) bodies: Vec<Body>,
    pub(crate) robots: Vec<SimRobot>,
}

impl Scene {
    /// A scene on `world` with the ground: a fixed half-space below z = 0.
    pub fn new(mut world: World) -> Scene {
        let ground = world
            .physics
            .bodies
            .insert(RigidBodyBuilder::fixed().build());
        let collider = ColliderBuilder::new(SharedShape::halfspace(Vector::Z))
            .friction(0.8)
            .build();
        let physics = &mut world.physics;
        physics
            .colliders
            .insert_with_parent(collider, ground, &mut physics.bodies);
        Scene {
            world,
            bodies: Vec::new(),
            robots: Vec::new(),
        }
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world, mutably (e.g. for direct rapier access).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Add a body.
    pub fn add_body(&mut self, builder: BodyBuilder) -> Result<BodyHandle, SimError> {
        let mut body = builder.build();
        if body.kind != BodyKind::Visual {
            let (shape, extra) = parry_shape(&body.geometry).ok_or(SimError::InvalidParameter {
                field: "body geometry",
                value: 0.0,
                why: "degenerate convex hull",
            })?;
            let rb = match body.kind {
                BodyKind::Fixed => RigidBodyBuilder::fixed(),
                _ => RigidBodyBuilder::dynamic(),
            }
            .pose(to_pose(&body.pose))
            .build();
            let handle = self.world.physics.bodies.insert(rb);
            let volume_density = if body.kind == BodyKind::Dynamic {
                let c = ColliderBuilder::new(shape.clone()).build();
                (body.mass / c.volume() as f64) as f32
            } else {
                0.0
            };
            let mut collider = ColliderBuilder::new(shape)
                .position(to_pose(&Frame::from_isometry(&extra)))
                .density(volume_density);
            if !body.robot_contacts {
                collider = collider.collision_groups(NON_ROBOT_GROUPS);
            }
            let collider = collider.build();
            let physics = &mut self.world.physics;
            physics
                .colliders
                .insert_with_parent(collider, handle, &mut physics.bodies);
            body.rapier = Some(handle);
        }
        self.bodies.push(body);
        Ok(BodyHandle(self.bodies.len() - 1))
    }

    /// A body (its pose is current after every step).
    pub fn body(&self, h: BodyHandle) -> Option<&Body> {
        self.bodies.get(h.0)
    }

    /// All bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Move a body (teleport; velocities of dynamic bodies are zeroed).
    pub fn set_body_pose(&mut self, h: BodyHandle, pose: Frame) {
        self.teleport(h, |p| *p = pose, [0.0; 3]);
    }

    /// Set a dynamic body's position (orientation kept) and linear velocity; its angular
    /// velocity is zeroed. Used to carry a held object and to hand it over at release.
    pub fn set_body_state(&mut self, h: BodyHandle, position: [f64; 3], velocity: [f64; 3]) {
        self.teleport(
            h,
            |p| p.translation = nalgebra::Vector3::from(position),
            velocity,
        );
    }

    /// Change a body's pose with `edit` and give it linear velocity `velocity` and no
    /// angular velocity, in praxis's record and in rapier.
    fn teleport(&mut self, h: BodyHandle, edit: impl FnOnce(&mut Frame), velocity: [f64; 3]) {
        let Some(body) = self.bodies.get_mut(h.0) else {
            return;
        };
        edit(&mut body.pose);
        body.linear_velocity = velocity;
        if let Some(rb) = body
            .rapier
            .and_then(|r| self.world.physics.bodies.get_mut(r))
        {
            rb.set_position(to_pose(&body.pose), true);
            rb.set_linvel(
                Vector::new(velocity[0] as f32, velocity[1] as f32, velocity[2] as f32),
                true,
            );
            rb.set_angvel(Vector::ZERO, true);
        }
    }

    /// Insert a robot with a fixed base at the world origin.
    pub fn add_robot(&mut self, builder: SimRobotBuilder) -> Result<RobotHandle, SimError> {
        let robot = SimRobot::insert(builder, &mut self.world)?;
        self.robots.push(robot);
        Ok(RobotHandle(self.robots.len() - 1))
    }

    /// A robot.
    pub fn robot(&self, h: RobotHandle) -> Result<&SimRobot, SimError> {
        self.robots
            .get(h.0)
            .ok_or(SimError::UnknownRobot { index: h.0 })
    }

    /// A robot, mutably (to set targets).
    pub fn robot_mut(&mut self, h: RobotHandle) -> Result<&mut SimRobot, SimError> {
        self.robots
            .get_mut(h.0)
            .ok_or(SimError::UnknownRobot { index: h.0 })
    }

    /// Teleport a robot's enabled joints (see [`SimRobot::set_state`]).
    pub fn set_robot_state(
        &mut self,
        h: RobotHandle,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(), SimError> {
        let robot = self
            .robots
            .get_mut(h.0)
            .ok_or(SimError::UnknownRobot { index: h.0 })?;
        robot.set_state(&mut self.world, q, qd)
    }

    /// Advance one timestep: for each substep, every robot's controller applies its
    /// torques, then rapier integrates. Fails when the physics blows up (non-finite state).
    pub fn step(&mut self) -> Result<(), SimError> {
        let n = self.world.substeps;
        for s in 0..n {
            for r in &mut self.robots {
                r.apply_torques(&mut self.world)?;
            }
            for body in self.bodies.iter().filter(|b| b.drag > 0.0) {
                if let Some(rb) = body
                    .rapier
                    .and_then(|r| self.world.physics.bodies.get_mut(r))
                {
                    let v = rb.linvel();
                    rb.reset_forces(false);
                    rb.add_force(-(body.drag as f32) * v.length() * v, false);
                }
            }
            self.world.substep();
            for r in &mut self.robots {
                r.after_substep(&self.world, s == 0, n);
            }
        }
        for body in &mut self.bodies {
            if let Some(rb) = body.rapier.and_then(|r| self.world.physics.bodies.get(r)) {
                body.pose = crate::sim_robot::pose_to_frame(rb.position());
                let v = rb.linvel();
                body.linear_velocity = [v.x as f64, v.y as f64, v.z as f64];
            }
        }
        for r in &mut self.robots {
            r.finish_step()?;
        }
        Ok(())
    }

    /// Save the whole physical state (bodies, joints, contacts, robots' controllers).
    pub fn snapshot(&self) -> SceneSnapshot {
        SceneSnapshot::take(self)
    }

    /// Return to a snapshot taken from this scene.
    pub fn restore(&mut self, snapshot: &SceneSnapshot) {
        snapshot.apply(self);
    }
}
