//! [`ObjectWorld`]: free rigid bodies on fixed ones under gravity, stepped as PyBullet
//! steps a floating-base `btMultiBody` with no links (what `createMultiBody` makes for
//! panda-gym's cube): collision detection on the current poses, the free velocities
//! (gravity, PyBullet's default damping, the gyroscopic term), the contact rows solved on
//! them by projected Gauss–Seidel, then the poses integrated with the new velocities.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::collision::{
    CollisionScratch, ContactPoint, MAX_POINTS, find_contacts, find_robot_contacts,
};
use super::contact_rows::{Bodies, RowSettings, Rows};
use super::object::Object;
use super::object_set::{ObjectHandle, ObjectSet};
use super::solver::{solve, sweep};
use super::world_robot::WorldRobot;
use crate::SimError;
use crate::VelocityMotors;
use crate::articulated::{PGS_RESIDUAL, PGS_SWEEPS};

/// The world's constants, each from PyBullet (`PhysicsServerCommandProcessor`'s world
/// setup and `btMultiBody`'s constructor) unless said otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectWorldSettings {
    /// Gravity (m/s²; panda-gym: (0, 0, −9.81)).
    pub gravity: Vector3<f64>,
    /// Timestep (s; panda-gym: 1/500).
    pub timestep: f64,
    /// Contact ERP: the fraction of an overlap removed per step (`m_erp2` = 0.08).
    pub contact_erp: f64,
    /// Added to every contact distance (`m_linearSlop` = 1e-5 m).
    pub linear_slop: f64,
    /// Distance within which a gap is already a (speculative) contact (Bullet's
    /// `gContactBreakingThreshold` = 0.02 m).
    pub contact_margin: f64,
    /// Gauss–Seidel sweeps at most (`m_numIterations` = 50).
    pub sweeps: usize,
    /// Sweeps stop once no row's squared velocity change ((m/s)²) in a sweep exceeds
    /// this. 1e-12, not PyBullet's `m_leastSquaresResidualThreshold` = 1e-7: at 1e-7 the
    /// sweeps stop with velocity errors of ≈ 1e-5 m/s and a cube at rest on the table
    /// creeps 22 µm per 1 000 steps (tilting 0.3 mrad); at 1e-12 it takes 14 sweeps instead
    /// of 6 and moves 0.14 µm.
    pub residual: f64,
    /// Linear damping k: acceleration −k·(1 + |v|)·v (`btMultiBody::m_linearDamping` = 0.04,
    /// used as both of Bullet's damping constants).
    pub linear_damping: f64,
    /// Angular damping, the same on ω (`m_angularDamping` = 0.04).
    pub angular_damping: f64,
    /// Sleeping (praxis's; PyBullet does not let these bodies sleep): an object whose
    /// speeds stay below [`sleep_linear`](Self::sleep_linear) and
    /// [`sleep_angular`](Self::sleep_angular) for this many consecutive steps, touching no
    /// link of the robot, is frozen exactly and its contacts are no longer solved, until
    /// the robot or a moving object touches it or it is placed or given a velocity. Its
    /// rows then no longer keep the robot's sweeps going to the objects' tighter threshold:
    /// the sweeps stop at the robot's own (PyBullet's). 0: never.
    pub sleep_steps: u32,
    /// Speed below which an object counts as at rest (m/s).
    pub sleep_linear: f64,
    /// Angular speed below which an object counts as at rest (rad/s).
    pub sleep_angular: f64,
}

impl Default for ObjectWorldSettings {
    fn default() -> Self {
        ObjectWorldSettings {
            gravity: Vector3::new(0.0, 0.0, -9.81),
            timestep: 1.0 / 500.0,
            contact_erp: 0.08,
            linear_slop: 1e-5,
            contact_margin: 0.02,
            sweeps: 50,
            residual: 1e-12,
            linear_damping: 0.04,
            angular_damping: 0.04,
            sleep_steps: 50,
            sleep_linear: 1e-4,
            sleep_angular: 1e-3,
        }
    }
}

/// Objects and the buffers of their steps (kept, so a step allocates nothing once every
/// pair of objects has been in contact).
#[derive(Debug, Clone)]
pub struct ObjectWorld {
    settings: ObjectWorldSettings,
    objects: ObjectSet,
    contacts: Vec<ContactPoint>,
    rows: Rows,
    vel: Vec<[f64; 6]>,
    /// Each object's inverse inertia in world coordinates at the step's poses (zero for a
    /// fixed one), computed once per step for the free motion and the rows.
    inv_inertia: Vec<Matrix3<f64>>,
    collision: CollisionScratch,
    steps: u64,
    last_sweeps: usize,
    /// Boxed, so that a step takes it out and puts it back without copying it.
    robot: Option<Box<WorldRobot>>,
}

impl ObjectWorld {
    /// A world with these settings and no objects; the settings checked.
    pub fn new(settings: ObjectWorldSettings) -> Result<ObjectWorld, SimError> {
        let bad = |field, value, why| Err(SimError::InvalidParameter { field, value, why });
        let s = settings;
        if !(s.timestep.is_finite() && s.timestep > 0.0) {
            return bad("timestep", s.timestep, "must be positive");
        }
        for (f, v) in [
            ("contact_erp", s.contact_erp),
            ("linear_slop", s.linear_slop),
            ("contact_margin", s.contact_margin),
            ("residual", s.residual),
            ("linear_damping", s.linear_damping),
            ("angular_damping", s.angular_damping),
            ("sleep_linear", s.sleep_linear),
            ("sleep_angular", s.sleep_angular),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(f, v, "must be finite and ≥ 0");
            }
        }
        if s.sweeps == 0 {
            return bad("sweeps", 0.0, "must be at least 1");
        }
        if let Some(&g) = s.gravity.iter().find(|g| !g.is_finite()) {
            return bad("gravity", g, "must be finite");
        }
        Ok(ObjectWorld {
            settings,
            objects: ObjectSet::new(),
            contacts: Vec::new(),
            rows: Rows::default(),
            vel: Vec::new(),
            inv_inertia: Vec::new(),
            collision: CollisionScratch::default(),
            steps: 0,
            last_sweeps: 0,
            robot: None,
        })
    }

    /// Put a robot in the world (replacing any); its timestep must be the world's.
    pub fn set_robot(&mut self, robot: WorldRobot) -> Result<(), SimError> {
        let dt = robot.arm.timestep();
        if dt != self.settings.timestep {
            return Err(SimError::InvalidParameter {
                field: "robot timestep",
                value: dt,
                why: "must equal the world's timestep",
            });
        }
        self.robot = Some(Box::new(robot));
        self.reserve_buffers();
        Ok(())
    }
    /// The world's robot, if it has one.
    pub fn robot(&self) -> Option<&WorldRobot> {
        self.robot.as_deref()
    }
    /// The world's robot, to place it.
    pub fn robot_mut(&mut self) -> Option<&mut WorldRobot> {
        self.robot.as_deref_mut()
    }

    /// Its settings.
    pub fn settings(&self) -> &ObjectWorldSettings {
        &self.settings
    }
    /// Add an object; its handle.
    pub fn insert(&mut self, object: Object) -> ObjectHandle {
        self.vel.push([0.0; 6]);
        self.inv_inertia.push(Matrix3::zeros());
        let handle = self.objects.insert(object);
        self.reserve_buffers();
        handle
    }

    /// Room for every pair's points and rows (object pairs, and each link shape of the
    /// robot with each object), so that steps never grow a buffer.
    fn reserve_buffers(&mut self) {
        let n = self.vel.len();
        let colliders = self.robot.as_ref().map_or(0, |r| r.colliders.len());
        let robot_pairs = colliders * n;
        let pairs = n * n.saturating_sub(1) / 2 + robot_pairs;
        let points = pairs * MAX_POINTS;
        self.contacts
            .reserve(points.saturating_sub(self.contacts.len()));
        self.rows.reserve(points, pairs);
        if let Some(r) = &self.robot {
            // Per robot contact point: a normal and two friction rows, and per pair three
            // torsion rows.
            let rows = robot_pairs * (3 * MAX_POINTS + 3);
            self.rows.robot.reserve(rows, r.arm.positions().len());
        }
    }
    /// Its objects.
    pub fn objects(&self) -> &ObjectSet {
        &self.objects
    }
    /// The object of `handle`.
    pub fn object(&self, handle: ObjectHandle) -> Result<&Object, SimError> {
        self.objects.get(handle).ok_or(SimError::UnknownObject {
            index: handle.index(),
        })
    }
    /// Place an object (PyBullet's `resetBasePositionAndOrientation`): pose set, velocities
    /// zero.
    pub fn set_pose(
        &mut self,
        handle: ObjectHandle,
        position: Vector3<f64>,
        rotation: UnitQuaternion<f64>,
    ) -> Result<(), SimError> {
        if let Some((index, &value)) = position.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SimError::NotFinite {
                what: "object position",
                index,
                value,
            });
        }
        let o = self.object_mut(handle)?;
        o.pose.translation.vector = position;
        o.pose.rotation = rotation;
        o.linear_velocity = Vector3::zeros();
        o.angular_velocity = Vector3::zeros();
        o.wake();
        Ok(())
    }
    /// Set an object's velocities (PyBullet's `resetBaseVelocity`; ignored for a fixed one).
    pub fn set_velocity(
        &mut self,
        handle: ObjectHandle,
        linear: Vector3<f64>,
        angular: Vector3<f64>,
    ) -> Result<(), SimError> {
        if let Some((index, &value)) = linear
            .iter()
            .chain(angular.iter())
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(SimError::NotFinite {
                what: "object velocity",
                index,
                value,
            });
        }
        let o = self.object_mut(handle)?;
        if !o.is_fixed() {
            o.linear_velocity = linear;
            o.angular_velocity = angular;
            o.wake();
        }
        Ok(())
    }
    fn object_mut(&mut self, handle: ObjectHandle) -> Result<&mut Object, SimError> {
        self.objects
            .objects
            .get_mut(handle.index())
            .ok_or(SimError::UnknownObject {
                index: handle.index(),
            })
    }
    /// The contact points found in the last step.
    pub fn contacts(&self) -> &[ContactPoint] {
        &self.contacts
    }
    /// The Gauss–Seidel sweeps the last step took.
    pub fn last_sweeps(&self) -> usize {
        self.last_sweeps
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// One timestep of the objects; a world with a robot is stepped by
    /// [`ObjectWorld::step_robot`]. A non-finite state afterwards (a blow-up) is an error
    /// naming the object.
    pub fn step(&mut self) -> Result<(), SimError> {
        if self.robot.is_some() {
            return Err(SimError::InvalidParameter {
                field: "step",
                value: 0.0,
                why: "the world has a robot: step it with step_robot and its motor targets",
            });
        }
        self.begin_step(None)?;
        let s = self.settings;
        self.last_sweeps = solve(&mut self.rows, &mut self.vel, s.sweeps, s.residual);
        self.end_step()
    }

    /// One timestep of robot and objects together: the robot's PyBullet motors drive
    /// towards `targets` while its links, the objects and the table touch, every row in one
    /// projected Gauss–Seidel loop (the robot's motor and table rows, then the objects'
    /// rows, per sweep), until neither part changes a velocity by more than its threshold
    /// (the robot's PyBullet one, the objects' own) or 50 sweeps. Returns the robot's
    /// joint work of the step (J).
    pub fn step_robot(
        &mut self,
        targets: &[f64],
        motors: &VelocityMotors,
    ) -> Result<f64, SimError> {
        let mut robot = self.robot.take().ok_or(SimError::InvalidParameter {
            field: "step_robot",
            value: 0.0,
            why: "the world has no robot",
        })?;
        let done = self.step_with(&mut robot, targets, motors);
        self.robot = Some(robot);
        done
    }

    fn step_with(
        &mut self,
        robot: &mut WorldRobot,
        targets: &[f64],
        motors: &VelocityMotors,
    ) -> Result<f64, SimError> {
        robot.arm.begin_motor_step(targets, motors)?;
        self.begin_step(Some(robot))?;
        let s = self.settings;
        let sweeps = s.sweeps.max(PGS_SWEEPS);
        self.last_sweeps = sweeps;
        for k in 0..sweeps {
            let robot_change = robot.arm.pgs_sweep(k, &motors.max_force);
            let (_, qd) = robot.arm.solver_state();
            let object_change = sweep(&mut self.rows, &mut self.vel, qd.as_mut_slice());
            if robot_change <= PGS_RESIDUAL && object_change <= s.residual {
                self.last_sweeps = k + 1;
                break;
            }
        }
        let energy = robot.arm.end_motor_step()?;
        self.end_step()?;
        Ok(energy)
    }

    /// A step up to its solve: contacts, free velocities, rows.
    fn begin_step(&mut self, robot: Option<&mut WorldRobot>) -> Result<(), SimError> {
        let s = self.settings;
        let dt = s.timestep;
        let objects = &mut self.objects.objects;
        // The contacts, found again when one wakes a sleeping object (whose contacts with
        // fixed and sleeping ones were not looked for).
        loop {
            find_contacts(
                objects,
                s.contact_margin,
                &mut self.collision,
                &mut self.contacts,
            );
            if let Some(robot) = robot.as_deref() {
                find_robot_contacts(
                    robot,
                    objects,
                    s.contact_margin,
                    &mut self.collision,
                    &mut self.contacts,
                );
            }
            if !wake_touched(objects, &self.contacts) {
                break;
            }
        }
        // The free velocities: gravity, damping and the gyroscopic term, explicitly.
        for ((o, v), inv) in objects
            .iter()
            .zip(self.vel.iter_mut())
            .zip(self.inv_inertia.iter_mut())
        {
            *inv = o.inverse_inertia_world();
            if !o.moves() {
                *v = [0.0; 6];
                continue;
            }
            let lin = o.linear_velocity;
            let ang = o.angular_velocity;
            let lin_acc = s.gravity - lin * (s.linear_damping * (1.0 + lin.norm()));
            let gyro = *inv * (-ang.cross(&(o.inertia_world() * ang)));
            let ang_acc = gyro - ang * (s.angular_damping * (1.0 + ang.norm()));
            let (l, a) = (lin + lin_acc * dt, ang + ang_acc * dt);
            *v = [l.x, l.y, l.z, a.x, a.y, a.z];
        }
        let settings = RowSettings {
            dt,
            erp: s.contact_erp,
            linear_slop: s.linear_slop,
        };
        let bodies = Bodies {
            objects,
            vel: &self.vel,
            inv_inertia: &self.inv_inertia,
        };
        self.rows.build(bodies, &self.contacts, settings, robot)
    }

    /// A step after its solve: the objects' poses integrated.
    fn end_step(&mut self) -> Result<(), SimError> {
        let s = self.settings;
        let dt = s.timestep;
        self.steps += 1;
        for (i, (o, v)) in self.objects.objects.iter_mut().zip(&self.vel).enumerate() {
            if !o.moves() {
                continue;
            }
            o.linear_velocity = Vector3::new(v[0], v[1], v[2]);
            o.angular_velocity = Vector3::new(v[3], v[4], v[5]);
            o.pose.translation.vector += o.linear_velocity * dt;
            let turn = UnitQuaternion::from_scaled_axis(o.angular_velocity * dt);
            o.pose.rotation = turn * o.pose.rotation;
            let finite = o.pose.translation.vector.iter().all(|x| x.is_finite())
                && v.iter().all(|x| x.is_finite());
            if !finite {
                return Err(SimError::ObjectBlowUp {
                    object: o.name.clone(),
                    steps: self.steps,
                });
            }
            let resting = o.linear_velocity.norm() < s.sleep_linear
                && o.angular_velocity.norm() < s.sleep_angular
                && !self.contacts.iter().any(|c| c.robot.is_some() && c.b == i);
            o.rest_steps = if resting {
                o.rest_steps.saturating_add(1)
            } else {
                0
            };
            if s.sleep_steps > 0 && o.rest_steps >= s.sleep_steps {
                o.asleep = true;
                o.linear_velocity = Vector3::zeros();
                o.angular_velocity = Vector3::zeros();
            }
        }
        Ok(())
    }
}

/// Wake every sleeping object that a contact joins to the robot or to an active object
/// (one that moved in the last step, or that the robot touches, or that was just woken or
/// placed); whether any woke. A resting object touching a sleeping one leaves it asleep,
/// so that a resting stack falls asleep piece by piece.
fn wake_touched(objects: &mut [Object], contacts: &[ContactPoint]) -> bool {
    let mut woke = false;
    for c in contacts.iter().filter(|c| c.robot.is_some()) {
        let o = &mut objects[c.b];
        woke |= o.asleep;
        o.wake();
    }
    let active = |o: &Object| o.moves() && o.rest_steps == 0;
    for c in contacts.iter().filter(|c| c.robot.is_none()) {
        let (a, b) = (c.a, c.b);
        if objects[b].asleep && active(&objects[a]) {
            objects[b].wake();
            woke = true;
        } else if objects[a].asleep && active(&objects[b]) {
            objects[a].wake();
            woke = true;
        }
    }
    woke
}
