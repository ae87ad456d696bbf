//! The joint-space backend's steps allocate nothing: a counting global allocator (in this
//! test binary only) sees no allocation during the steps, for the PyBullet motors with
//! saturated joints and a touching ground, and for the joint controller in every coupling
//! and integrator, and for objects sliding, stacked and touching on the table.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::{Point3, Vector3};
use praxis_robot::bundled;
use praxis_sim::{
    ArticulatedRobot, ControlMode, Coupling, GroundContact, Integrator, JointController,
    ObjectBuilder, ObjectHandle, ObjectWorld, ObjectWorldSettings, VelocityMotors,
};

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a
// thread-local cell touched without allocating.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

fn count() {
    let _ = COUNTING.try_with(|on| {
        if on.get() {
            ALLOCATIONS.with(|n| n.set(n.get() + 1));
        }
    });
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations(f: impl FnOnce()) -> usize {
    ALLOCATIONS.with(|n| n.set(0));
    COUNTING.with(|on| on.set(true));
    f();
    COUNTING.with(|on| on.set(false));
    ALLOCATIONS.with(|n| n.get())
}

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

#[test]
fn motor_steps_with_saturation_and_ground_contact_allocate_nothing() {
    let panda = bundled::panda_gym();
    let tip = panda.link_id("panda_leftfinger").unwrap();
    let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
    let mut q = arm.positions().to_vec();
    q[..7].copy_from_slice(&[0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79]);
    arm.set_state(&q, &[0.0; 9]).unwrap();
    arm.set_ground(Some(GroundContact {
        height: 0.2,
        x: (-1.0, 1.0),
        y: (-1.0, 1.0),
        points: vec![(tip, vec![Point3::new(0.0, 0.01, 0.0548)])],
        stiffness: 30000.0,
        damping: 1000.0,
        friction: 0.5,
        speculative: 0.00125,
    }));
    let motors = VelocityMotors::bullet(vec![
        87.0, 87.0, 87.0, 87.0, 12.0, 120.0, 120.0, 170.0, 170.0,
    ]);
    // A target far away (every motor saturates) pressing the fingertip down into the ground.
    let mut far = q.clone();
    far[1] += 0.8;
    far[3] += 0.8;
    arm.step(&far, &motors).unwrap();
    let n = allocations(|| {
        for _ in 0..200 {
            arm.step(&far, &motors).unwrap();
        }
    });
    assert!(
        arm.ground_forces()[0] > 0.0,
        "the fingertip should touch the ground"
    );
    assert!(
        arm.torques()
            .iter()
            .zip(&motors.max_force)
            .any(|(t, l)| t.abs() == *l),
        "some motor should saturate: {:?}",
        arm.torques()
    );
    assert_eq!(n, 0, "allocations in 200 motor steps");
}

#[test]
fn controlled_steps_allocate_nothing_in_any_coupling_or_integrator() {
    let panda = bundled::panda();
    for integrator in [Integrator::SemiImplicitEuler, Integrator::RungeKutta4] {
        for coupling in [Coupling::ComputedTorque, Coupling::Independent] {
            for gravity_compensation in [true, false] {
                for mode in [
                    ControlMode::Position,
                    ControlMode::Velocity,
                    ControlMode::Torque,
                ] {
                    let controller = JointController {
                        mode,
                        coupling,
                        gravity_compensation,
                        ..Default::default()
                    };
                    let mut arm = ArticulatedRobot::new(&panda, 0.001, G).unwrap();
                    arm.set_integrator(integrator);
                    let mut flags = vec![true; 9];
                    flags[8] = false;
                    arm.lock_disabled(&praxis_robot::DofMask::from_flags(flags));
                    let targets: Vec<f64> = arm.positions().iter().map(|q| q + 0.3).collect();
                    arm.step_controlled(&targets, &controller).unwrap();
                    let n = allocations(|| {
                        for _ in 0..100 {
                            arm.step_controlled(&targets, &controller).unwrap();
                        }
                    });
                    assert_eq!(
                        n, 0,
                        "{integrator:?} {coupling:?} compensation {gravity_compensation} {mode:?}"
                    );
                }
            }
        }
    }
}

/// A table, two stacked cubes, a cylinder and a ball, settled for 300 steps.
fn settled_objects(settings: ObjectWorldSettings) -> (ObjectWorld, ObjectHandle) {
    let mut w = ObjectWorld::new(settings).unwrap();
    let table = ObjectBuilder::cuboid(Vector3::new(0.55, 0.35, 0.2)).translation(-0.3, 0.0, -0.2);
    w.insert(table.build().unwrap());
    let cube = |z| {
        ObjectBuilder::cuboid(Vector3::repeat(0.02))
            .mass(1.0)
            .translation(0.0, 0.0, z)
            .build()
            .unwrap()
    };
    let low = w.insert(cube(0.02));
    w.insert(cube(0.06));
    w.insert(
        ObjectBuilder::cylinder(0.03, 0.015)
            .mass(1.0)
            .translation(0.2, 0.0, 0.03)
            .build()
            .unwrap(),
    );
    w.insert(
        ObjectBuilder::ball(0.02)
            .mass(0.1)
            .translation(-0.2, 0.0, 0.02)
            .build()
            .unwrap(),
    );
    for _ in 0..300 {
        w.step().unwrap();
    }
    (w, low)
}

#[test]
fn object_steps_allocate_nothing_once_every_pair_has_touched() {
    // Sleeping off: every contact solved every step.
    let awake = ObjectWorldSettings {
        sleep_steps: 0,
        ..ObjectWorldSettings::default()
    };
    let (mut w, low) = settled_objects(awake);
    w.set_velocity(low, Vector3::new(0.3, 0.0, 0.0), Vector3::zeros())
        .unwrap();
    w.step().unwrap();
    let n = allocations(|| {
        for _ in 0..200 {
            w.step().unwrap();
        }
    });
    assert!(w.contacts().len() >= 10, "contacts: {}", w.contacts().len());
    assert_eq!(n, 0, "allocations in 200 object steps");
}

#[test]
fn sleeping_and_waking_allocate_nothing() {
    let (mut w, low) = settled_objects(ObjectWorldSettings::default());
    let asleep = |w: &ObjectWorld| w.objects().iter().filter(|(_, o)| o.is_asleep()).count();
    assert_eq!(
        asleep(&w),
        4,
        "all four settled objects asleep after 300 steps"
    );
    let n = allocations(|| {
        // The push wakes the lower cube, whose contacts wake the upper one.
        w.set_velocity(low, Vector3::new(0.3, 0.0, 0.0), Vector3::zeros())
            .unwrap();
        for _ in 0..200 {
            w.step().unwrap();
        }
    });
    assert_eq!(n, 0, "allocations in 200 object steps");
}

#[test]
fn robot_and_object_steps_allocate_nothing() {
    use praxis_sim::{Material, WorldRobot};
    let model = bundled::panda_gym();
    let mut arm = ArticulatedRobot::new(&model, 0.002, G).unwrap();
    // The gripper down at z = 2 cm beside a cube (found by the push test's IK).
    let mut w = ObjectWorld::new(ObjectWorldSettings::default()).unwrap();
    let table = ObjectBuilder::cuboid(Vector3::new(0.55, 0.35, 0.2)).translation(-0.3, 0.0, -0.2);
    w.insert(table.build().unwrap());
    let neutral = [0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79, 0.0, 0.0];
    arm.set_state(&neutral, &[0.0; 9]).unwrap();
    let finger = Material {
        lateral_friction: 1.0,
        spinning_friction: 0.001,
        ..Material::default()
    };
    let robot = WorldRobot::new(arm, &model, Vector3::new(-0.6, 0.0, 0.0))
        .unwrap()
        .link_material("panda_leftfinger", finger)
        .unwrap()
        .link_compliance("panda_leftfinger", 30000.0, 1000.0)
        .unwrap();
    w.set_robot(robot).unwrap();
    // A pillar from the table up to the fingertips, and a cube on the table.
    let q = w.robot().unwrap().arm().positions().to_vec();
    let tree = praxis_robot::KinematicTree::new(&model);
    let mut frames = tree.frames_buffer();
    let tip = tree
        .forward_link(&q, model.end_effector(), &mut frames)
        .unwrap();
    let top = tip.translation.z - 0.005;
    let pillar = ObjectBuilder::cuboid(Vector3::new(0.02, 0.02, top / 2.0))
        .mass(0.5)
        .translation(tip.translation.x - 0.6, tip.translation.y, top / 2.0);
    w.insert(pillar.build().unwrap());
    w.insert(
        ObjectBuilder::cuboid(Vector3::repeat(0.02))
            .mass(1.0)
            .translation(0.0, 0.0, 0.02)
            .build()
            .unwrap(),
    );
    let motors = VelocityMotors::bullet(vec![
        87.0, 87.0, 87.0, 87.0, 12.0, 120.0, 120.0, 170.0, 170.0,
    ]);
    for _ in 0..100 {
        w.step_robot(&neutral, &motors).unwrap();
    }
    let n = allocations(|| {
        for _ in 0..200 {
            w.step_robot(&neutral, &motors).unwrap();
        }
    });
    let touching = w.contacts().iter().filter(|c| c.robot.is_some()).count();
    assert!(touching > 0, "the fingertips should press on the pillar");
    assert_eq!(n, 0, "allocations in 200 robot-and-object steps");
}
