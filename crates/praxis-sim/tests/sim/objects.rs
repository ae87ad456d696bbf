//! Objects on the table: rest, friction, stacking, ghosts, determinism and bad input, in
//! panda-gym's scene (its table, its 4 cm 1 kg cube, Slide's cylinder).

use nalgebra::{UnitQuaternion, Vector3};
use praxis_sim::{ObjectBuilder, ObjectHandle, ObjectWorld, ObjectWorldSettings, SimError};

/// panda-gym's Push table (1.1 × 0.7 × 0.4 m, top at z = 0, centred at x = −0.3) in a
/// world of PyBullet's defaults.
fn table_world() -> ObjectWorld {
    table_world_with(ObjectWorldSettings::default())
}

/// The table in a world of these settings.
fn table_world_with(settings: ObjectWorldSettings) -> ObjectWorld {
    let mut w = ObjectWorld::new(settings).unwrap();
    w.insert(
        ObjectBuilder::cuboid(Vector3::new(0.55, 0.35, 0.2))
            .name("table")
            .translation(-0.3, 0.0, -0.2)
            .build()
            .unwrap(),
    );
    w
}

fn cube(w: &mut ObjectWorld, z: f64) -> ObjectHandle {
    w.insert(
        ObjectBuilder::cuboid(Vector3::repeat(0.02))
            .name("object")
            .mass(1.0)
            .translation(0.0, 0.0, z)
            .build()
            .unwrap(),
    )
}

fn steps(w: &mut ObjectWorld, n: usize) {
    for _ in 0..n {
        w.step().unwrap();
    }
}

fn z(w: &ObjectWorld, h: ObjectHandle) -> f64 {
    w.object(h).unwrap().position().z
}

/// Rest without sleeping: the solve's own precision (its 1e-12 threshold) holds the cube.
#[test]
fn a_dropped_cube_settles_on_the_table_and_stays() {
    let mut w = table_world_with(ObjectWorldSettings {
        sleep_steps: 0,
        ..ObjectWorldSettings::default()
    });
    let c = cube(&mut w, 0.03);
    steps(&mut w, 500);
    let rest = w.object(c).unwrap().position();
    assert!((rest.z - 0.02).abs() < 5e-4, "rests at z = {}", rest.z);
    assert!(rest.xy().norm() < 1e-4, "slid to {rest:?}");
    steps(&mut w, 1000);
    let later = w.object(c).unwrap().position();
    let moved = (later - rest).norm();
    let tilt = w.object(c).unwrap().pose().rotation.angle();
    println!(
        "rest z = {:.6} m, moved {moved:.2e} m in 1000 steps, tilt {tilt:.1e} rad",
        rest.z
    );
    assert!(moved < 1e-6, "moved {moved} m at rest");
    assert!(tilt < 1e-4, "tilted by {tilt} rad");
    assert_eq!(w.contacts().len(), 4, "a face on the table: four corners");
    assert!(!w.object(c).unwrap().is_asleep());
}

/// With sleeping (the default) the settled cube falls asleep and then does not move at
/// all; a cube dropped onto it wakes it, and the two settle and sleep again.
#[test]
fn a_settled_cube_sleeps_and_a_falling_cube_wakes_it() {
    let mut w = table_world();
    let low = cube(&mut w, 0.03);
    steps(&mut w, 500);
    assert!(w.object(low).unwrap().is_asleep(), "asleep after 500 steps");
    assert!(
        w.contacts().is_empty(),
        "a sleeping cube's contacts are not looked for"
    );
    let rest = *w.object(low).unwrap().pose();
    steps(&mut w, 1000);
    assert_eq!(
        *w.object(low).unwrap().pose(),
        rest,
        "asleep, it does not move"
    );
    let high = w.insert(
        ObjectBuilder::cuboid(Vector3::repeat(0.02))
            .mass(1.0)
            .translation(0.005, 0.0, 0.1)
            .build()
            .unwrap(),
    );
    // The falling cube reaches the contact margin (2 cm above the lower cube) at once.
    let mut woke = None;
    for k in 0..200 {
        w.step().unwrap();
        if woke.is_none() && !w.object(low).unwrap().is_asleep() {
            woke = Some(k);
        }
    }
    let woke = woke.expect("the impact wakes the lower cube");
    assert!(woke < 100, "woke at step {woke}");
    assert!(
        (z(&w, high) - 0.06).abs() < 1e-3,
        "the top cube rests on it at {}",
        z(&w, high)
    );
    steps(&mut w, 500);
    assert!(w.object(low).unwrap().is_asleep() && w.object(high).unwrap().is_asleep());
    // Given a velocity, a sleeper wakes and slides.
    w.set_velocity(low, Vector3::new(0.3, 0.0, 0.0), Vector3::zeros())
        .unwrap();
    w.step().unwrap();
    assert!(!w.object(low).unwrap().is_asleep());
    assert!(w.object(low).unwrap().linear_velocity().x > 0.1);
}

#[test]
fn a_pushed_cube_stops_where_its_friction_says() {
    let mut w = table_world();
    let c = cube(&mut w, 0.02);
    steps(&mut w, 200);
    let start = w.object(c).unwrap().position();
    let v0 = 0.5;
    w.set_velocity(c, Vector3::new(v0, 0.0, 0.0), Vector3::zeros())
        .unwrap();
    steps(&mut w, 500);
    let o = w.object(c).unwrap();
    assert!(
        o.linear_velocity().norm() < 1e-4,
        "still moving: {:?}",
        o.linear_velocity()
    );
    // Coulomb: d = v0² / (2 μ g), μ = 0.5 · 0.5 (Bullet multiplies the two frictions).
    let predicted = v0 * v0 / (2.0 * 0.25 * 9.81);
    let slid = o.position().x - start.x;
    println!("slid {slid:.5} m, friction predicts {predicted:.5} m");
    assert!(
        (slid - predicted).abs() < 0.05 * predicted,
        "slid {slid} m, friction predicts {predicted} m"
    );
    assert!((o.position().y - start.y).abs() < 1e-4 && (o.position().z - 0.02).abs() < 5e-4);
}

#[test]
fn slides_cylinder_falls_to_its_half_height_and_slides_far() {
    let mut w = table_world();
    // Slide's puck: radius 3 cm, height 3 cm, friction 0.04, placed at z = 3 cm.
    let puck = w.insert(
        ObjectBuilder::cylinder(0.03, 0.015)
            .mass(1.0)
            .lateral_friction(0.04)
            .translation(0.0, 0.0, 0.03)
            .build()
            .unwrap(),
    );
    steps(&mut w, 500);
    assert!(
        (z(&w, puck) - 0.015).abs() < 5e-4,
        "rests at {}",
        z(&w, puck)
    );
    w.set_velocity(puck, Vector3::new(0.3, 0.0, 0.0), Vector3::zeros())
        .unwrap();
    let x0 = w.object(puck).unwrap().position().x;
    steps(&mut w, 1000);
    // μ = 0.04 · 0.5: d = v0² / (2 μ g) = 0.229 m (≈ 0.23 s to stop).
    let slid = w.object(puck).unwrap().position().x - x0;
    assert!((slid - 0.229).abs() < 0.02, "slid {slid} m");
}

#[test]
fn a_cube_rests_on_a_cube() {
    let mut w = table_world();
    let low = cube(&mut w, 0.02);
    let high = cube(&mut w, 0.065);
    steps(&mut w, 1500);
    assert!((z(&w, low) - 0.02).abs() < 5e-4);
    assert!(
        (z(&w, high) - 0.06).abs() < 1e-3,
        "top cube at {}",
        z(&w, high)
    );
    let drift = w.object(high).unwrap().position().xy().norm();
    assert!(drift < 1e-4, "top cube drifted {drift} m");
}

#[test]
fn a_ghost_falls_through_and_a_sphere_rolls_on() {
    let mut w = table_world();
    let ghost = w.insert(
        ObjectBuilder::cuboid(Vector3::repeat(0.02))
            .mass(1.0)
            .ghost()
            .translation(0.0, 0.2, 0.02)
            .build()
            .unwrap(),
    );
    let ball = w.insert(
        ObjectBuilder::ball(0.02)
            .mass(0.1)
            .translation(-0.3, 0.0, 0.02)
            .build()
            .unwrap(),
    );
    w.set_velocity(ball, Vector3::new(0.2, 0.0, 0.0), Vector3::zeros())
        .unwrap();
    steps(&mut w, 250);
    assert!(
        z(&w, ghost) < -0.2,
        "the ghost did not fall: {}",
        z(&w, ghost)
    );
    let b = w.object(ball).unwrap();
    // Sliding friction turns the slide into rolling (v = 5/7 v0 for a solid ball), which
    // no friction then slows (rolling friction 0) beyond PyBullet's damping.
    assert!((b.position().z - 0.02).abs() < 5e-4);
    let v = b.linear_velocity().x;
    assert!((v - 0.2 * 5.0 / 7.0).abs() < 0.01, "rolls at {v} m/s");
    let w_rolling = b.angular_velocity().y * 0.02;
    assert!((w_rolling - v).abs() < 1e-3, "ω r = {w_rolling}, v = {v}");
}

#[test]
fn the_same_world_steps_to_the_same_bits() {
    let run = || {
        let mut w = table_world();
        let c = cube(&mut w, 0.05);
        w.set_velocity(c, Vector3::new(0.3, 0.1, 0.0), Vector3::new(1.0, 2.0, 3.0))
            .unwrap();
        steps(&mut w, 400);
        let o = w.object(c).unwrap();
        (o.position(), o.pose().rotation, o.linear_velocity())
    };
    assert_eq!(run(), run());
}

#[test]
fn bad_objects_and_states_are_named_errors() {
    let e = ObjectBuilder::cuboid(Vector3::new(0.02, -1.0, 0.02))
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("half_extents.y"), "{e}");
    let e = ObjectBuilder::ball(0.02)
        .mass(f64::NAN)
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("mass"), "{e}");
    let e = ObjectBuilder::ball(0.02)
        .lateral_friction(-0.1)
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("lateral_friction"), "{e}");
    let mut w = table_world();
    let c = cube(&mut w, 0.02);
    let e = w.set_pose(
        c,
        Vector3::new(0.0, f64::INFINITY, 0.0),
        UnitQuaternion::identity(),
    );
    assert!(
        matches!(e, Err(SimError::NotFinite { index: 1, .. })),
        "{e:?}"
    );
    let e = w.set_velocity(c, Vector3::zeros(), Vector3::new(0.0, 0.0, f64::NAN));
    assert!(
        matches!(e, Err(SimError::NotFinite { index: 5, .. })),
        "{e:?}"
    );
    assert!(matches!(
        w.object(ObjectHandle::from_index(9)),
        Err(SimError::UnknownObject { index: 9 })
    ));
    let bad = ObjectWorldSettings {
        timestep: 0.0,
        ..ObjectWorldSettings::default()
    };
    assert!(
        ObjectWorld::new(bad)
            .unwrap_err()
            .to_string()
            .contains("timestep")
    );
}

#[test]
fn a_copy_of_the_world_steps_as_the_world_does() {
    let mut w = table_world();
    let c = cube(&mut w, 0.05);
    let puck = w.insert(
        ObjectBuilder::cylinder(0.03, 0.015)
            .mass(1.0)
            .translation(0.1, 0.0, 0.02)
            .build()
            .unwrap(),
    );
    w.set_velocity(c, Vector3::new(0.4, 0.0, 0.0), Vector3::zeros())
        .unwrap();
    steps(&mut w, 150);
    // A copy carries no contact history: the next steps depend on the state alone.
    let mut copy = w.clone();
    steps(&mut w, 300);
    steps(&mut copy, 300);
    for h in [c, puck] {
        assert_eq!(w.object(h).unwrap().pose(), copy.object(h).unwrap().pose());
    }
}

/// panda-gym's Panda on joint coordinates, its base at (−0.6, 0, 0), in the table world
/// with its fingers' surface and compliance (friction 1.0, stiffness 30 000 N/m, damping
/// 1 000 N·s/m), and a cube at `cube_xy`.
fn panda_push_world(cube_xy: (f64, f64)) -> (ObjectWorld, ObjectHandle, praxis_robot::RobotModel) {
    use praxis_sim::{ArticulatedRobot, Material, WorldRobot};
    let model = praxis_robot::bundled::panda_gym();
    let mut arm = ArticulatedRobot::new(&model, 0.002, Vector3::new(0.0, 0.0, -9.81)).unwrap();
    let neutral = [0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79, 0.0, 0.0];
    arm.set_state(&neutral, &[0.0; 9]).unwrap();
    let finger = Material {
        lateral_friction: 1.0,
        spinning_friction: 0.001,
        ..Material::default()
    };
    let mut robot = WorldRobot::new(arm, &model, Vector3::new(-0.6, 0.0, 0.0)).unwrap();
    for name in ["panda_leftfinger", "panda_rightfinger"] {
        robot = robot
            .link_material(name, finger)
            .unwrap()
            .link_compliance(name, 30000.0, 1000.0)
            .unwrap();
    }
    let mut w = table_world();
    w.set_robot(robot).unwrap();
    let c = w.insert(
        ObjectBuilder::cuboid(Vector3::repeat(0.02))
            .mass(1.0)
            .translation(cube_xy.0, cube_xy.1, 0.02)
            .build()
            .unwrap(),
    );
    (w, c, model)
}

/// Drive the end effector (panda-gym's `panda_grasptarget`) to `goal` (world) with the
/// gripper down and the fingers closed, as panda-gym's controller does: per 0.04 s
/// control step the pose IK from the current joints, then 20 physics steps of the motors;
/// returns the deepest overlap of a robot–object contact seen (m).
fn drive(
    w: &mut ObjectWorld,
    model: &praxis_robot::RobotModel,
    goal: Vector3<f64>,
    control_steps: usize,
) -> f64 {
    use nalgebra::Quaternion;
    use praxis_sim::VelocityMotors;
    let mut ik = praxis_robot::DampedPoseIk::new(model, model.end_effector());
    let down = UnitQuaternion::from_quaternion(Quaternion::new(0.0, 1.0, 0.0, 0.0));
    let motors = VelocityMotors::bullet(vec![
        87.0, 87.0, 87.0, 87.0, 12.0, 120.0, 120.0, 170.0, 170.0,
    ]);
    let mut deepest: f64 = 0.0;
    for _ in 0..control_steps {
        let q = w.robot().unwrap().arm().positions().to_vec();
        let mut target = ik
            .solve(&q, &(goal - Vector3::new(-0.6, 0.0, 0.0)), &down)
            .unwrap();
        target[7] = 0.0;
        target[8] = 0.0;
        for _ in 0..20 {
            w.step_robot(&target, &motors).unwrap();
            for c in w.contacts().iter().filter(|c| c.robot.is_some()) {
                deepest = deepest.max(-c.distance);
            }
        }
    }
    deepest
}

/// The end effector's world position at joints `q`.
fn ee_position(model: &praxis_robot::RobotModel, q: &[f64]) -> Vector3<f64> {
    let tree = praxis_robot::KinematicTree::new(model);
    let mut frames = tree.frames_buffer();
    let f = tree
        .forward_link(q, model.end_effector(), &mut frames)
        .unwrap();
    f.translation + Vector3::new(-0.6, 0.0, 0.0)
}

/// Turn the Panda's base joint from where it stands by `dtheta` per 0.04 s control step
/// (20 physics steps of the motors), the other joints held; returns the deepest overlap of
/// a robot–object contact seen (m).
fn turn_base(w: &mut ObjectWorld, dtheta: f64, control_steps: usize) -> f64 {
    let motors = praxis_sim::VelocityMotors::bullet(vec![
        87.0, 87.0, 87.0, 87.0, 12.0, 120.0, 120.0, 170.0, 170.0,
    ]);
    let mut target = w.robot().unwrap().arm().positions().to_vec();
    target[7] = 0.0;
    target[8] = 0.0;
    let mut deepest: f64 = 0.0;
    for _ in 0..control_steps {
        target[0] += dtheta;
        for _ in 0..20 {
            w.step_robot(&target, &motors).unwrap();
            for c in w.contacts().iter().filter(|c| c.robot.is_some()) {
                deepest = deepest.max(-c.distance);
            }
        }
    }
    deepest
}

#[test]
fn the_panda_pushes_a_cube_along_the_table() {
    // The gripper down at the cube's centre height 5 cm beside it, then swept sideways
    // by the base joint at 1 cm per control step (0.25 m/s) through where it stood.
    let (mut w, c, model) = panda_push_world((-0.07, 0.05));
    drive(&mut w, &model, Vector3::new(-0.07, 0.0, 0.02), 40);
    let before = w.object(c).unwrap().position();
    assert!(
        (before - Vector3::new(-0.07, 0.05, 0.02)).norm() < 1e-3,
        "touched on the way: {before:?}"
    );
    let q = w.robot().unwrap().arm().positions().to_vec();
    let reach = (ee_position(&model, &q) - Vector3::new(-0.6, 0.0, 0.0))
        .xy()
        .norm();
    let deepest = turn_base(&mut w, 0.01 / reach, 12);
    let after = w.object(c).unwrap().position();
    let q = w.robot().unwrap().arm().positions().to_vec();
    let ee = ee_position(&model, &q);
    println!(
        "cube {before:?} → {after:?}; gripper at {ee:?}; deepest robot overlap {deepest:.4} m"
    );
    // The fingers end 12 cm along the arc; the cube ahead of them, on the table.
    assert!(
        after.y > ee.y + 0.015,
        "the cube should be ahead of the fingers: {after:?}, {ee:?}"
    );
    assert!(
        after.y < ee.y + 0.06,
        "the cube flew ahead: {after:?}, {ee:?}"
    );
    assert!((after.z - 0.02).abs() < 2e-3, "{after:?}");
    assert!(
        deepest < 0.005,
        "the fingers sank {deepest} m into the cube"
    );
}

#[test]
fn a_world_with_a_robot_is_stepped_with_its_targets() {
    let (mut w, _, _) = panda_push_world((0.0, 0.0));
    assert!(w.step().unwrap_err().to_string().contains("step_robot"));
    let mut plain = table_world();
    let motors = praxis_sim::VelocityMotors::bullet(vec![1.0; 9]);
    assert!(
        plain
            .step_robot(&[0.0; 9], &motors)
            .unwrap_err()
            .to_string()
            .contains("no robot")
    );
    let e = w.step_robot(&[0.0; 8], &motors).unwrap_err();
    assert!(
        matches!(
            e,
            SimError::WrongLength {
                expected: 9,
                got: 8,
                ..
            }
        ),
        "{e}"
    );
}
