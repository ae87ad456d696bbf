//! What distinguishes panda-gym's Reach, Push and Slide: the table, the object, the goal
//! and object ranges. Every constant is panda-gym's (`panda_gym/envs/tasks/*.py`,
//! `panda_gym/pybullet.py`; docs/env.md lists them with their sources).

use nalgebra::Vector3;
use praxis_sim::{Material, ObjectBuilder};

use super::arm::TableTop;

/// The task (key of the registered id: `PandaReach-v3`, `PandaPush-v3`, `PandaSlide-v3`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskKind {
    /// Bring the end effector to the goal.
    Reach,
    /// Push a 4 cm cube to a goal on the table.
    Push,
    /// Flick a low-friction puck to a goal beyond reach.
    Slide,
}

impl TaskKind {
    /// Its name in the ids (`Reach`, `Push`, `Slide`).
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::Reach => "Reach",
            TaskKind::Push => "Push",
            TaskKind::Slide => "Slide",
        }
    }

    /// The table: `create_table(length, width=0.7, height=0.4, x_offset)` with length 1.1,
    /// offset −0.3 (Reach, Push) or length 1.4, offset −0.1 (Slide): half extents and
    /// centre (top at z = 0).
    pub fn table(self) -> (Vector3<f64>, Vector3<f64>) {
        let (length, x_offset) = match self {
            TaskKind::Reach | TaskKind::Push => (1.1, -0.3),
            TaskKind::Slide => (1.4, -0.1),
        };
        (
            Vector3::new(length / 2.0, 0.35, 0.2),
            Vector3::new(x_offset, 0.0, -0.2),
        )
    }

    /// The table's top, for the fingertips' contact.
    pub fn table_top(self) -> TableTop {
        let (half, centre) = self.table();
        TableTop {
            x: [centre.x - half.x, centre.x + half.x],
            y: [centre.y - half.y, centre.y + half.y],
            z: centre.z + half.z,
        }
    }

    /// The object, if the task has one: Push's cube (`create_box`, half extents 0.02, mass
    /// 1, PyBullet's default friction 0.5), Slide's puck (`create_cylinder`, radius 0.03,
    /// height 0.03, mass 1, lateral friction 0.04).
    pub fn object(self) -> Option<ObjectBuilder> {
        match self {
            TaskKind::Reach => None,
            TaskKind::Push => Some(ObjectBuilder::cuboid(Vector3::repeat(0.02)).mass(1.0)),
            TaskKind::Slide => Some(ObjectBuilder::cylinder(0.03, 0.015).mass(1.0).material(
                Material {
                    lateral_friction: 0.04,
                    ..Material::default()
                },
            )),
        }
    }

    /// The goal's range (world frame): Reach's box ±0.15 × ±0.15 × [0, 0.3]; Push's
    /// square ±0.15 at the cube's centre height 0.02; Slide's square ±0.15 around
    /// x = 0.4 at height 0.03 (half of `object_size` 0.06, as panda-gym places it).
    pub fn goal_range(self) -> ([f64; 3], [f64; 3]) {
        match self {
            TaskKind::Reach => ([-0.15, -0.15, 0.0], [0.15, 0.15, 0.3]),
            TaskKind::Push => ([-0.15, -0.15, 0.02], [0.15, 0.15, 0.02]),
            TaskKind::Slide => ([0.25, -0.15, 0.03], [0.55, 0.15, 0.03]),
        }
    }

    /// The object's starting range (world frame): ±0.15 × ±0.15 at its placing height
    /// (Push 0.02, Slide 0.03).
    pub fn object_range(self) -> Option<([f64; 3], [f64; 3])> {
        match self {
            TaskKind::Reach => None,
            TaskKind::Push => Some(([-0.15, -0.15, 0.02], [0.15, 0.15, 0.02])),
            TaskKind::Slide => Some(([-0.15, -0.15, 0.03], [0.15, 0.15, 0.03])),
        }
    }
}
