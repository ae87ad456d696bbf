//! Unit tests of the joint-space robot: motors, limits, the ground.

use super::*;
use nalgebra::Point3;
use praxis_robot::bundled;

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// What PyBullet's sweeps leave of a row's velocity error: they stop once a sweep changes
/// no row's velocity by more than √PGS_RESIDUAL (≈ 3·10⁻⁴ rad/s).
const PGS_TOLERANCE: f64 = 1e-3;

#[test]
fn unsaturated_motors_close_the_position_gain_of_the_error_each_step() {
    let panda = bundled::panda();
    let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
    let q0 = arm.positions().to_vec();
    let motors = VelocityMotors::bullet(vec![1e6; 9]);
    // Holding still, the motor torques are gravity's (RNEA), to the sweeps' tolerance.
    arm.step(&q0, &motors).unwrap();
    let g = InverseDynamics::new(&panda)
        .gravity_torques(&q0, &G)
        .unwrap();
    for (t, g) in arm.torques().iter().zip(&g) {
        assert!((t - g).abs() < 0.1, "{t} vs {g}");
    }
    for v in arm.velocities() {
        assert!(v.abs() < PGS_TOLERANCE, "{v}");
    }
    let q0 = arm.positions().to_vec();
    let v0 = arm.velocities().to_vec();
    let mut target = q0.clone();
    target[3] += 0.001;
    arm.step(&target, &motors).unwrap();
    // Every joint reaches v* = k_p·error/Δt + v − k_d·v: joint 4 moves 10 % of its error,
    // the rest hold still against gravity.
    for (i, &v) in arm.velocities().iter().enumerate() {
        let wanted = 0.1 * (target[i] - q0[i]) / 0.002;
        assert!(
            (v - wanted).abs() < PGS_TOLERANCE,
            "joint {i}: {v} vs {wanted} (was {})",
            v0[i]
        );
    }
}

#[test]
fn saturated_motors_push_with_their_limit_and_the_rest_still_track() {
    let panda = bundled::panda();
    let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
    let mut target = arm.positions().to_vec();
    target[0] += 1.0;
    let mut limits = vec![1e6; 9];
    limits[0] = 5.0;
    arm.step(&target, &VelocityMotors::bullet(limits)).unwrap();
    assert_eq!(arm.torques()[0], 5.0);
    assert!(arm.velocities()[0] > 0.0 && arm.velocities()[0] < 0.1 / 0.002);
    for i in 1..9 {
        assert!(
            arm.velocities()[i].abs() < PGS_TOLERANCE,
            "joint {i}: {}",
            arm.velocities()[i]
        );
    }
}

#[test]
fn limits_stop_the_joint_and_bad_input_is_refused() {
    let panda = bundled::panda();
    let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
    let mut q = arm.positions().to_vec();
    q[3] = -0.0001; // joint 4's upper limit is 0
    let mut v = vec![0.0; 9];
    v[3] = 5.0;
    arm.set_state(&q, &v).unwrap();
    arm.step(&q, &VelocityMotors::bullet(vec![0.001; 9]))
        .unwrap();
    assert_eq!(arm.positions()[3], 0.0);
    assert_eq!(arm.velocities()[3], 0.0);
    assert!(
        arm.step(&q[..3], &VelocityMotors::bullet(vec![1.0; 9]))
            .is_err()
    );
    q[0] = f64::NAN;
    assert!(arm.set_state(&q, &v).is_err());
    assert!(ArticulatedRobot::new(&panda, 0.0, G).is_err());
}

#[test]
fn a_ground_pushes_back_as_its_spring_and_friction_holds_the_point() {
    let panda = bundled::panda_gym();
    let tip = panda.link_id("panda_leftfinger").unwrap();
    let point = Point3::new(0.0, 0.01, 0.0548);
    let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
    let mut q = arm.positions().to_vec();
    q[..7].copy_from_slice(&[0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79]);
    q[7] = 0.0;
    q[8] = 0.0;
    arm.set_state(&q, &[0.0; 9]).unwrap();
    let fk = praxis_robot::KinematicTree::new(&panda);
    let mut frames = fk.frames_buffer();
    let start = fk
        .forward_link(&q, tip, &mut frames)
        .unwrap()
        .transform_point(&point);
    let k = 30000.0;
    arm.set_ground(Some(GroundContact {
        height: start.z + 0.003,
        x: (-1.0, 1.0),
        y: (-1.0, 1.0),
        points: vec![(tip, vec![point])],
        stiffness: k,
        damping: 1000.0,
        friction: 0.5,
        speculative: 0.0,
    }));
    // The motors hold the pose against the ground 3 mm into the fingertip: at rest the
    // contact force is the spring's, k × penetration.
    let motors = VelocityMotors::bullet(vec![
        87.0, 87.0, 87.0, 87.0, 12.0, 120.0, 120.0, 170.0, 170.0,
    ]);
    for _ in 0..500 {
        arm.step(&q, &motors).unwrap();
    }
    let now = fk
        .forward_link(arm.positions(), tip, &mut frames)
        .unwrap()
        .transform_point(&point);
    let penetration = start.z + 0.003 - now.z;
    let force = arm.ground_forces()[0];
    assert!(penetration > 0.002 && penetration < 0.0031, "{penetration}");
    assert!(
        (force - k * penetration).abs() < 0.02 * force,
        "{force} vs {}",
        k * penetration
    );
    // Static friction holds the point sideways.
    assert!((now.x - start.x).abs() < 1e-3 && (now.y - start.y).abs() < 1e-3);
    // Without the ground there is no force.
    arm.set_ground(None);
    assert!(arm.ground_forces().is_empty());
}

#[test]
fn a_speculative_contact_brakes_a_point_closing_fast_and_leaves_one_at_rest_alone() {
    let panda = bundled::panda_gym();
    let tip = panda.link_id("panda_leftfinger").unwrap();
    let point = Point3::new(0.0, 0.01, 0.0548);
    let fk = praxis_robot::KinematicTree::new(&panda);
    let mut frames = fk.frames_buffer();
    let q = vec![0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79, 0.0, 0.0];
    let z = |q: &[f64], frames: &mut Vec<_>| {
        fk.forward_link(q, tip, frames)
            .unwrap()
            .transform_point(&point)
            .z
    };
    let start = z(&q, &mut frames);
    // The fingertip's vertical speed per rad/s of joint 4 (the elbow).
    let mut ahead = q.clone();
    ahead[3] += 1e-4;
    let rate = (z(&ahead, &mut frames) - start) / 1e-4;
    assert!(rate.abs() > 0.1, "{rate}");
    let gap = 0.0005;
    let ground = |speculative| GroundContact {
        height: start - gap,
        x: (-1.0, 1.0),
        y: (-1.0, 1.0),
        points: vec![(tip, vec![point])],
        stiffness: 30000.0,
        damping: 1000.0,
        friction: 0.5,
        speculative,
    };
    // One step from 0.5 mm above the surface, coasting (motors too weak to matter)
    // towards it at 2 m/s: the depth reached and the normal force.
    let mut v = vec![0.0; 9];
    v[3] = -2.0 / rate;
    let coast = |speculative, v: &[f64], frames: &mut Vec<_>| {
        let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
        arm.set_ground(Some(ground(speculative)));
        arm.set_state(&q, v).unwrap();
        arm.step(&q, &VelocityMotors::bullet(vec![1e-9; 9]))
            .unwrap();
        (
            start - gap - z(arm.positions(), frames),
            arm.ground_forces()[0],
        )
    };
    // Without a speculative contact the point is not a contact until it is below: 3.5 mm
    // in after the step, no force yet.
    let (depth, force) = coast(0.0, &v, &mut frames);
    assert!(
        (depth - 0.0035).abs() < 3e-4 && force == 0.0,
        "{depth} {force}"
    );
    // Within the 1.25 mm gap it is one: braked (by the soft contact) already in this step.
    let (braked, force) = coast(0.00125, &v, &mut frames);
    assert!(force > 100.0 && braked < depth - 0.001, "{braked} {force}");
    // At rest it is a contact that pushes nothing.
    let (_, force) = coast(0.00125, &[0.0; 9], &mut frames);
    assert_eq!(force, 0.0);
}
