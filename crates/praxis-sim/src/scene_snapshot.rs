//! A saved physical state of a [`crate::Scene`], for fast resets.

use rapier3d::prelude::*;

use crate::{Body, Scene, SimRobot};

/// Everything needed to put a scene back where it was: rapier's sets (bodies, colliders,
/// joints, islands, broad and narrow phase with its contact cache), the time, the bodies'
/// poses and the robots' controller state.
#[derive(Clone)]
pub struct SceneSnapshot {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    time: f64,
    scene_bodies: Vec<Body>,
    robots: Vec<SimRobot>,
}

impl std::fmt::Debug for SceneSnapshot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneSnapshot")
            .field("time", &self.time)
            .field("bodies", &self.bodies.len())
            .finish()
    }
}

impl SceneSnapshot {
    pub(crate) fn take(scene: &Scene) -> SceneSnapshot {
        let p = &scene.world.physics;
        SceneSnapshot {
            bodies: p.bodies.clone(),
            colliders: p.colliders.clone(),
            impulse_joints: p.impulse_joints.clone(),
            multibody_joints: p.multibody_joints.clone(),
            islands: p.islands.clone(),
            broad_phase: p.broad_phase.clone(),
            narrow_phase: p.narrow_phase.clone(),
            time: scene.world.time,
            scene_bodies: scene.bodies.clone(),
            robots: scene.robots.clone(),
        }
    }

    pub(crate) fn apply(&self, scene: &mut Scene) {
        let p = &mut scene.world.physics;
        p.bodies.clone_from(&self.bodies);
        p.colliders.clone_from(&self.colliders);
        p.impulse_joints.clone_from(&self.impulse_joints);
        p.multibody_joints.clone_from(&self.multibody_joints);
        p.islands.clone_from(&self.islands);
        p.broad_phase.clone_from(&self.broad_phase);
        p.narrow_phase.clone_from(&self.narrow_phase);
        scene.world.time = self.time;
        scene.bodies.clone_from(&self.scene_bodies);
        scene.robots.clone_from(&self.robots);
    }
}
