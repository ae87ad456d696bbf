//! What distinguishes panda-gym's six tasks: the table, the objects, the gripper, the goal
//! and how goals and objects are drawn, the success rule and the time limit. Every constant
//! is panda-gym's (`panda_gym/envs/tasks/*.py`, `panda_gym/envs/panda_tasks.py`,
//! `panda_gym/__init__.py`, `panda_gym/pybullet.py`; docs/env.md lists them with their
//! sources).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use praxis_sim::{Material, ObjectBuilder};
use rand::Rng;

use super::arm::TableTop;

/// The edge of panda-gym's cubes (`object_size` = 0.04 m in Push, PickAndPlace, Stack, Flip).
pub const CUBE: f64 = 0.04;

/// The task (key of the registered id: `PandaReach-v3`, …, `PandaFlip-v3`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskKind {
    /// Bring the end effector to the goal.
    Reach,
    /// Push a 4 cm cube to a goal on the table.
    Push,
    /// Flick a low-friction puck to a goal beyond reach.
    Slide,
    /// Grasp a 4 cm cube and carry it to a goal, in the air 70 % of the time.
    PickAndPlace,
    /// Put two cubes (2 kg, 1 kg) on two goals, the second on top of the first.
    Stack,
    /// Turn a cube to a goal orientation.
    Flip,
}

/// What a goal is: a point (or two) or an orientation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GoalKind {
    /// `n` points' positions end to end (3·n values); the distance is their Euclidean norm.
    Positions(usize),
    /// A unit quaternion (x, y, z, w); the distance is 1 − ⟨q, q*⟩² (`angle_distance`).
    Orientation,
}

impl GoalKind {
    /// Values in a goal.
    pub fn dim(self) -> usize {
        match self {
            GoalKind::Positions(n) => 3 * n,
            GoalKind::Orientation => 4,
        }
    }

    /// The distance between an achieved and a desired goal.
    pub fn distance(self, a: &[f64], b: &[f64]) -> f64 {
        match self {
            GoalKind::Positions(_) => a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt(),
            GoalKind::Orientation => {
                let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
                1.0 - dot * dot
            }
        }
    }
}

impl TaskKind {
    /// Every task, in panda-gym's order of registration.
    pub const ALL: [TaskKind; 6] = [
        TaskKind::Reach,
        TaskKind::Slide,
        TaskKind::Push,
        TaskKind::PickAndPlace,
        TaskKind::Stack,
        TaskKind::Flip,
    ];

    /// Its name in the ids (`Reach`, `Push`, …).
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::Reach => "Reach",
            TaskKind::Push => "Push",
            TaskKind::Slide => "Slide",
            TaskKind::PickAndPlace => "PickAndPlace",
            TaskKind::Stack => "Stack",
            TaskKind::Flip => "Flip",
        }
    }

    /// The task of a name in the ids.
    pub fn from_name(name: &str) -> Option<TaskKind> {
        TaskKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether the fingers are held closed (`block_gripper=True`: Reach, Push, Slide) or
    /// moved by the action's last entry.
    pub fn gripper_blocked(self) -> bool {
        matches!(self, TaskKind::Reach | TaskKind::Push | TaskKind::Slide)
    }

    /// The registered time limit (steps): 100 for Stack, 50 for the others.
    pub fn max_episode_steps(self) -> usize {
        if self == TaskKind::Stack { 100 } else { 50 }
    }

    /// The default success threshold: 0.1 (Stack's 6-D norm), 0.2 (Flip's angle distance),
    /// 0.05 m for the others.
    pub fn distance_threshold(self) -> f64 {
        match self {
            TaskKind::Stack => 0.1,
            TaskKind::Flip => 0.2,
            _ => 0.05,
        }
    }

    /// The goal.
    pub fn goal_kind(self) -> GoalKind {
        match self {
            TaskKind::Stack => GoalKind::Positions(2),
            TaskKind::Flip => GoalKind::Orientation,
            _ => GoalKind::Positions(1),
        }
    }

    /// Whether the observation gives the objects' orientation as a quaternion (x, y, z, w;
    /// Flip) or as PyBullet's Euler angles (the others).
    pub fn quaternion_observation(self) -> bool {
        self == TaskKind::Flip
    }

    /// How many objects it has (Reach none, Stack two, the others one).
    pub fn object_count(self) -> usize {
        match self {
            TaskKind::Reach => 0,
            TaskKind::Stack => 2,
            _ => 1,
        }
    }

    /// Values each object adds to the `observation`: position, orientation (PyBullet's
    /// three Euler angles, or Flip's quaternion), linear and angular velocity.
    pub fn object_observation_dim(self) -> usize {
        if self.quaternion_observation() {
            13
        } else {
            12
        }
    }

    /// Values of the `observation`: the end effector's position and velocity, the fingers'
    /// width where the gripper is free, then the objects.
    pub fn observation_dim(self) -> usize {
        6 + usize::from(!self.gripper_blocked())
            + self.object_observation_dim() * self.object_count()
    }

    /// The table: `create_table(length, width=0.7, height=0.4, x_offset)` with length 1.1,
    /// offset −0.3 or, for Slide, length 1.4, offset −0.1: half extents and centre (top at
    /// z = 0).
    pub fn table(self) -> (Vector3<f64>, Vector3<f64>) {
        let (length, x_offset) = match self {
            TaskKind::Slide => (1.4, -0.1),
            _ => (1.1, -0.3),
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

    /// The objects (name, builder): Push's, PickAndPlace's and Flip's cube (`create_box`,
    /// half extents 0.02, mass 1, PyBullet's default friction 0.5), Slide's puck
    /// (`create_cylinder`, radius 0.03, height 0.03, mass 1, lateral friction 0.04),
    /// Stack's `object1` (2 kg) and `object2` (1 kg).
    pub fn objects(self) -> Vec<(&'static str, ObjectBuilder)> {
        let cube = |mass| ObjectBuilder::cuboid(Vector3::repeat(CUBE / 2.0)).mass(mass);
        match self {
            TaskKind::Reach => Vec::new(),
            TaskKind::Push | TaskKind::PickAndPlace | TaskKind::Flip => vec![("object", cube(1.0))],
            TaskKind::Slide => vec![(
                "object",
                ObjectBuilder::cylinder(0.03, 0.015)
                    .mass(1.0)
                    .material(Material {
                        lateral_friction: 0.04,
                        ..Material::default()
                    }),
            )],
            TaskKind::Stack => vec![("object1", cube(2.0)), ("object2", cube(1.0))],
        }
    }

    /// The range of the goal's (first) point, world frame: Reach's box ±0.15 × ±0.15 ×
    /// [0, 0.3]; Push's square ±0.15 at the cube's centre height 0.02; Slide's square ±0.15
    /// around x = 0.4 at height 0.03 (half of `object_size` 0.06, as panda-gym places it);
    /// PickAndPlace's box ±0.15 × ±0.15 × [0.02, 0.22]; Stack's bottom cube's square ±0.15
    /// at 0.02 (the top cube's goal is 4 cm above it). Flip's goal is an orientation.
    pub fn goal_range(self) -> Option<([f64; 3], [f64; 3])> {
        let h = CUBE / 2.0;
        match self {
            TaskKind::Reach => Some(([-0.15, -0.15, 0.0], [0.15, 0.15, 0.3])),
            TaskKind::Push | TaskKind::Stack => Some(([-0.15, -0.15, h], [0.15, 0.15, h])),
            TaskKind::Slide => Some(([0.25, -0.15, 0.03], [0.55, 0.15, 0.03])),
            TaskKind::PickAndPlace => Some(([-0.15, -0.15, h], [0.15, 0.15, h + 0.2])),
            TaskKind::Flip => None,
        }
    }

    /// The objects' starting range (world frame): ±0.15 × ±0.15 at the placing height
    /// (Slide 0.03, the cubes 0.02; Stack's `object2` 0.06, dropping onto the table or
    /// onto `object1`).
    pub fn object_range(self, object: usize) -> ([f64; 3], [f64; 3]) {
        let z = match (self, object) {
            (TaskKind::Slide, _) => 0.03,
            (TaskKind::Stack, 1) => 1.5 * CUBE,
            _ => CUBE / 2.0,
        };
        ([-0.15, -0.15, z], [0.15, 0.15, z])
    }

    /// Draw a goal as panda-gym does: uniform in the range (PickAndPlace: on the table —
    /// z = 0.02 — with probability 0.3); Stack's two points share one draw; Flip's is a
    /// uniformly random rotation (`scipy`'s `Rotation.random`: Shoemake's method).
    pub fn sample_goal(self, rng: &mut impl Rng) -> Vec<f64> {
        match self {
            TaskKind::Flip => {
                let q = random_rotation(rng);
                vec![q.i, q.j, q.k, q.w]
            }
            _ => {
                let (lo, hi) = self.goal_range().unwrap_or(([0.0; 3], [0.0; 3]));
                let mut p = uniform(rng, lo, hi);
                if self == TaskKind::PickAndPlace && rng.random::<f64>() < 0.3 {
                    p[2] = lo[2];
                }
                self.goal_of_point(p)
            }
        }
    }

    /// The goal of its (first) point: the point itself, or for Stack the point and the
    /// top cube's goal 4 cm above it.
    pub fn goal_of_point(self, p: [f64; 3]) -> Vec<f64> {
        let mut goal = p.to_vec();
        if self == TaskKind::Stack {
            goal.extend([p[0], p[1], p[2] + CUBE]);
        }
        goal
    }
}

/// A point drawn uniformly in the box from `lo` to `hi` (a flat axis keeps `lo`).
pub fn uniform(rng: &mut impl Rng, lo: [f64; 3], hi: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| {
        if hi[k] > lo[k] {
            rng.random_range(lo[k]..hi[k])
        } else {
            lo[k]
        }
    })
}

/// A rotation drawn uniformly on SO(3) (Shoemake 1992, "Uniform random rotations").
pub fn random_rotation(rng: &mut impl Rng) -> UnitQuaternion<f64> {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    UnitQuaternion::from_quaternion(Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ))
}
