//! Integration tests of praxis-sim: torque accounting against independent inverse
//! dynamics, energy balance, determinism, snapshots, DoF welding.

use nalgebra::Vector3;
use praxis_robot::{DofMask, InverseDynamics, KinematicTree, bundled};
use praxis_sim::{
    ControlMode, Coupling, JointController, RobotHandle, Scene, SimError, SimRobotBuilder,
    WorldBuilder,
};

fn panda_scene(
    gravity: [f64; 3],
    controller: JointController,
    limits: bool,
) -> (Scene, RobotHandle) {
    panda_scene_in(WorldBuilder::new().gravity(gravity), controller, limits)
}

/// The bundled Panda alone in the world `world` describes.
fn panda_scene_in(
    world: WorldBuilder,
    controller: JointController,
    limits: bool,
) -> (Scene, RobotHandle) {
    let mut scene = Scene::new(world.build().unwrap());
    let panda = bundled::panda();
    let robot = scene
        .add_robot(
            SimRobotBuilder::new(&panda)
                .controller(controller)
                .joint_limits(limits),
        )
        .unwrap();
    (scene, robot)
}

/// Holding the rest pose, the applied torques equal the gravity torques of the RNEA
/// (an independent computation on the URDF model) within 5 %, with and without the
/// controller's gravity feed-forward.
#[test]
fn holding_torques_match_inverse_dynamics() {
    let panda = bundled::panda();
    let dynamics = InverseDynamics::new(&panda);
    let g = Vector3::new(0.0, 0.0, -9.81);
    for (compensation, coupling) in [
        (true, Coupling::ComputedTorque),
        (false, Coupling::ComputedTorque),
        (true, Coupling::Independent),
        (false, Coupling::Independent),
    ] {
        let controller = JointController {
            gravity_compensation: compensation,
            coupling,
            ..Default::default()
        };
        let (mut scene, robot) = panda_scene([0.0, 0.0, -9.81], controller, true);
        for _ in 0..480 {
            scene.step().unwrap();
        }
        let r = scene.robot(robot).unwrap();
        let s = r.state();
        assert!(s.qd.iter().all(|v| v.abs() < 1e-3), "settled: {:?}", s.qd);
        let expected = dynamics.gravity_torques(&r.full_positions(), &g).unwrap();
        for (i, (tau, e)) in s.mean_torque.iter().zip(&expected).enumerate() {
            let tol = (0.05 * e.abs()).max(0.02);
            assert!(
                (tau - e).abs() <= tol,
                "{coupling:?}, compensation {compensation}, joint {i}: applied {tau}, RNEA {e}"
            );
        }
        // The shoulder and elbow carry real load in the rest pose.
        assert!(
            expected[1].abs() > 3.0 && expected[3].abs() > 20.0,
            "{expected:?}"
        );
    }
}

/// With gravity and limits off, the work of the applied torques over a motion equals the
/// change of kinetic energy within 2 %.
#[test]
fn work_equals_kinetic_energy_change() {
    let panda = bundled::panda();
    let dynamics = InverseDynamics::new(&panda);
    let controller = JointController {
        mode: ControlMode::Velocity,
        gravity_compensation: false,
        ..Default::default()
    };
    let (mut scene, robot) = panda_scene([0.0, 0.0, 0.0], controller, false);
    let ke = |scene: &Scene| {
        let r = scene.robot(robot).unwrap();
        dynamics
            .kinetic_energy(&r.full_positions(), &r.state().qd)
            .unwrap()
    };
    let start = ke(&scene);
    scene
        .robot_mut(robot)
        .unwrap()
        .set_targets(&[0.5, -0.4, 0.3, 0.6, -0.6, 0.8, 0.5, 0.0, 0.0])
        .unwrap();
    let mut work = 0.0;
    for _ in 0..72 {
        scene.step().unwrap();
        work += scene.robot(robot).unwrap().state().step_energy;
    }
    let end = ke(&scene);
    assert!(end - start > 0.1, "the arm moves: ΔKE = {}", end - start);
    let rel = (work - (end - start)).abs() / (end - start);
    eprintln!(
        "work {work} J, ΔKE {} J ({:.3} %)",
        end - start,
        100.0 * rel
    );
    assert!(
        rel < 0.02,
        "work {work} vs ΔKE {} ({:.2} %)",
        end - start,
        100.0 * rel
    );
    assert!((scene.robot(robot).unwrap().state().total_energy - work).abs() < 1e-9);
}

#[test]
fn same_inputs_give_bitwise_identical_trajectories() {
    let run = || {
        let (mut scene, robot) = panda_scene([0.0, 0.0, -9.81], JointController::default(), true);
        let mut out = Vec::new();
        for k in 0..200 {
            let t = k as f64 * 0.01;
            let target = [
                0.3 * t.sin(),
                -0.7,
                0.1,
                -2.2 + 0.2 * t,
                0.0,
                1.6,
                0.7,
                0.02,
                0.03,
            ];
            scene
                .robot_mut(robot)
                .unwrap()
                .set_targets(&target)
                .unwrap();
            scene.step().unwrap();
            out.extend_from_slice(&scene.robot(robot).unwrap().state().q);
        }
        out
    };
    assert_eq!(run(), run());
}

#[test]
fn snapshot_restore_replays_exactly() {
    let (mut scene, robot) = panda_scene([0.0, 0.0, -9.81], JointController::default(), true);
    scene
        .robot_mut(robot)
        .unwrap()
        .set_targets(&[0.5, -0.2, 0.0, -2.0, 0.3, 1.8, 0.4, 0.01, 0.01])
        .unwrap();
    for _ in 0..20 {
        scene.step().unwrap();
    }
    let snap = scene.snapshot();
    let t0 = scene.world().time();
    let mut first = Vec::new();
    for _ in 0..100 {
        scene.step().unwrap();
        first.extend_from_slice(&scene.robot(robot).unwrap().state().q);
    }
    scene.restore(&snap);
    assert_eq!(scene.world().time(), t0);
    let mut second = Vec::new();
    for _ in 0..100 {
        scene.step().unwrap();
        second.extend_from_slice(&scene.robot(robot).unwrap().state().q);
    }
    assert_eq!(first, second);
}

/// The physics' link poses agree with praxis-robot's FK at the simulated joint positions,
/// and disabled joints stay welded at the rest pose.
#[test]
fn physics_poses_match_fk_and_disabled_joints_stay_at_rest() {
    let panda = bundled::panda();
    let mask = DofMask::from_names(&panda, &["SHOULDER", "ELBOW"]).unwrap();
    let world = WorldBuilder::new().build().unwrap();
    let mut scene = Scene::new(world);
    let robot = scene
        .add_robot(SimRobotBuilder::new(&panda).dof_mask(mask))
        .unwrap();
    assert_eq!(scene.robot(robot).unwrap().dof(), 2);
    scene
        .robot_mut(robot)
        .unwrap()
        .set_targets(&[0.2, -1.5])
        .unwrap();
    for _ in 0..240 {
        scene.step().unwrap();
    }
    let r = scene.robot(robot).unwrap();
    let q = r.full_positions();
    assert!(
        (q[1] - 0.2).abs() < 0.01 && (q[3] + 1.5).abs() < 0.01,
        "{q:?}"
    );
    let kin = KinematicTree::new(&panda);
    let mut frames = kin.frames_buffer();
    kin.forward(&q, &mut frames).unwrap();
    for (a, b) in r.link_frames(scene.world()).iter().zip(&frames) {
        assert!(
            (a.translation - b.translation).norm() < 1e-4,
            "{} vs {}",
            a.translation,
            b.translation
        );
    }
}

#[test]
fn bad_targets_are_errors_not_panics() {
    let (mut scene, robot) = panda_scene([0.0, 0.0, -9.81], JointController::default(), true);
    let r = scene.robot_mut(robot).unwrap();
    assert!(matches!(
        r.set_targets(&[0.0; 3]),
        Err(SimError::WrongLength {
            expected: 9,
            got: 3,
            ..
        })
    ));
    let mut t = [0.0; 9];
    t[4] = f64::NAN;
    assert!(matches!(
        r.set_targets(&t),
        Err(SimError::NotFinite { index: 4, .. })
    ));
    assert!(WorldBuilder::new().timestep(0.0).build().is_err());
    assert!(WorldBuilder::new().substeps(0).build().is_err());
}

/// Regression: in panda-gym's neutral pose the Panda's joints 1 and 3 are nearly
/// parallel. The old per-joint velocity loops (scaled by the diagonal of M at rest) drove
/// their light null-space mode unstable: both sat at ±87 N·m against each other and the
/// arm drifted. With the computed-torque controller the pose holds with small torques,
/// at the default 1/240 s step and at a coarse 1/60 s step alike.
#[test]
fn holds_the_neutral_pose_with_nearly_parallel_joints() {
    let mut panda = bundled::panda();
    let neutral = [0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79, 0.0, 0.0];
    panda.set_rest_pose(&neutral).unwrap();
    let dynamics = InverseDynamics::new(&panda);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let expected = dynamics.gravity_torques(&neutral, &g).unwrap();
    for dt in [1.0 / 240.0, 1.0 / 60.0] {
        let world = WorldBuilder::new()
            .gravity([0.0, 0.0, -9.81])
            .timestep(dt)
            .build()
            .unwrap();
        let mut scene = Scene::new(world);
        let robot = scene
            .add_robot(
                SimRobotBuilder::new(&panda)
                    .controller(JointController {
                        position_gain: 40.0,
                        ..Default::default()
                    })
                    .initial(neutral.to_vec()),
            )
            .unwrap();
        let steps = (2.0 / dt) as usize;
        let mut worst = 0.0f64;
        for _ in 0..steps {
            scene.step().unwrap();
            let s = scene.robot(robot).unwrap().state();
            for (tau, e) in s.torque.iter().zip(&expected) {
                worst = worst.max((tau - e).abs());
            }
        }
        let r = scene.robot(robot).unwrap();
        let drift = r
            .full_positions()
            .iter()
            .zip(&neutral)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(drift < 1e-3, "dt {dt}: drift {drift} rad");
        assert!(worst < 2.0, "dt {dt}: torque off gravity by {worst} N·m");
    }
}

// ---------------------------------------------------------------------------------------
// The joint-space backend (`ArticulatedRobot`) against energy, RNEA and rapier.

use praxis_sim::{ArticulatedRobot, Integrator};

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

fn swinging_start() -> Vec<f64> {
    vec![0.3, 0.9, -0.4, -1.2, 0.5, 1.4, 0.2, 0.02, 0.02]
}

/// No controller, damping or limits: a swinging arm keeps its energy — with the RK4
/// integrator within 0.5 % of its energy over 10 s at 1 ms (measured: ~2·10⁻⁵). (Semi-
/// implicit Euler, the default, drifts ~1 % per second of such a swing at 1 ms: its error
/// is first order, and it is not symplectic for a configuration-dependent mass matrix.)
#[test]
fn articulated_energy_is_conserved_while_swinging() {
    let panda = bundled::panda();
    let mut arm = ArticulatedRobot::new(&panda, 0.001, G).unwrap();
    arm.set_limits(false);
    arm.set_integrator(Integrator::RungeKutta4);
    arm.set_state(&swinging_start(), &[0.0; 9]).unwrap();
    let free = JointController {
        mode: ControlMode::Torque,
        ..Default::default()
    };
    let e0 = arm.energy().unwrap();
    let (mut lowest_pe, mut worst) = (f64::INFINITY, 0.0f64);
    let dynamics = InverseDynamics::new(&panda);
    for _ in 0..10_000 {
        arm.step_controlled(&[0.0; 9], &free).unwrap();
        let e = arm.energy().unwrap();
        worst = worst.max((e - e0).abs());
        lowest_pe = lowest_pe.min(dynamics.potential_energy(arm.positions(), &G).unwrap());
    }
    let moving = e0 - lowest_pe;
    assert!(moving > 5.0, "the arm swings: {moving} J");
    assert!(
        worst <= 0.005 * e0.abs(),
        "energy drift {worst} J of {e0} J"
    );
}

/// Under the computed-torque controller, the joints' work Σ τ·Δq equals the change of
/// kinetic + potential energy within 1 % (RK4 at 1 ms; semi-implicit Euler's first-order
/// energy error makes that 2.7 % on this motion).
#[test]
fn articulated_work_equals_the_energy_change() {
    let panda = bundled::panda();
    let mut arm = ArticulatedRobot::new(&panda, 0.001, G).unwrap();
    arm.set_limits(false);
    arm.set_integrator(Integrator::RungeKutta4);
    let controller = JointController::default();
    let e0 = arm.energy().unwrap();
    let target = [0.5, -0.2, 0.3, -1.5, -0.6, 2.0, 0.5, 0.01, 0.01];
    let mut work = 0.0;
    for _ in 0..1500 {
        work += arm.step_controlled(&target, &controller).unwrap();
    }
    let change = arm.energy().unwrap() - e0;
    assert!(change.abs() > 1.0, "the arm moves: ΔE = {change}");
    assert!(
        (work - change).abs() <= 0.01 * change.abs(),
        "work {work} vs ΔE {change}"
    );
}

/// Holding a pose, the computed-torque controller applies RNEA's gravity torques.
#[test]
fn articulated_holding_torques_are_rnea() {
    let panda = bundled::panda();
    let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
    let q = panda.rest_pose().to_vec();
    for _ in 0..10 {
        arm.step_controlled(&q, &JointController::default())
            .unwrap();
    }
    let g = InverseDynamics::new(&panda)
        .gravity_torques(arm.positions(), &G)
        .unwrap();
    for (t, g) in arm.torques().iter().zip(&g) {
        assert!((t - g).abs() < 1e-9 * (1.0 + g.abs()), "{t} vs {g}");
    }
    assert!(g[1].abs() > 3.0 && g[3].abs() > 20.0, "{g:?}");
}

/// The two backends agree on a contact-free 1 s trajectory under the same torques (gravity
/// compensation plus a 0.5 N·m excitation that swings the joints by up to 3 rad, limits
/// off), at 1 ms and at 1/240 s. Both are first-order integrators (rapier's in single
/// precision), so they differ by O(Δt): stated tolerances 30 mrad at 1 ms and 130 mrad at
/// 1/240 s on every arm joint (measured 28 and 120, on the light wrist joint 5), and the
/// difference must shrink with the step as first order predicts (4.2× the step: 2–8× the
/// difference), i.e. both converge on the same trajectory.
#[test]
fn articulated_and_rapier_agree_without_contacts() {
    let panda = bundled::panda();
    let dynamics = InverseDynamics::new(&panda);
    let mut worst = Vec::new();
    for (dt, tol) in [(0.001, 0.03), (1.0 / 240.0, 0.13)] {
        let torque_mode = JointController {
            mode: ControlMode::Torque,
            ..Default::default()
        };
        let (mut scene, robot) = panda_scene_in(
            WorldBuilder::new().gravity([0.0, 0.0, -9.81]).timestep(dt),
            torque_mode,
            false,
        );
        let mut arm = ArticulatedRobot::new(&panda, dt, G).unwrap();
        arm.set_limits(false);
        let steps = (1.0 / dt).round() as usize;
        for k in 0..steps {
            let t = k as f64 * dt;
            let q = arm.positions().to_vec();
            let mut tau = dynamics.gravity_torques(&q, &G).unwrap();
            for (i, x) in tau.iter_mut().enumerate().take(7) {
                *x += 0.5 * (3.0 * t + i as f64).sin();
            }
            arm.step_controlled(&tau, &torque_mode).unwrap();
            scene.robot_mut(robot).unwrap().set_targets(&tau).unwrap();
            scene.step().unwrap();
        }
        let rapier = scene.robot(robot).unwrap().full_positions();
        for (i, (a, r)) in arm.positions().iter().zip(&rapier).enumerate().take(7) {
            assert!(
                (a - r).abs() <= tol,
                "Δt {dt}: joint {i}: articulated {a}, rapier {r}"
            );
        }
        let diff = arm
            .positions()
            .iter()
            .zip(&rapier)
            .take(7)
            .map(|(a, r)| (a - r).abs())
            .fold(0.0, f64::max);
        worst.push(diff);
    }
    let ratio = worst[1] / worst[0];
    assert!(
        (2.0..8.0).contains(&ratio),
        "difference ratio {ratio}: {worst:?}"
    );
}

#[test]
fn articulated_steps_are_bitwise_deterministic() {
    let panda = bundled::panda();
    let run = || {
        let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
        let target = [0.5, -0.2, 0.3, -1.5, -0.6, 2.0, 0.5, 0.01, 0.01];
        for _ in 0..300 {
            arm.step_controlled(&target, &JointController::default())
                .unwrap();
        }
        arm.positions()
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

mod objects;
