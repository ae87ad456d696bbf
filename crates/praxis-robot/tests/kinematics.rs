//! FK against PyBullet, batches, the Jacobian against finite differences, IK round trips, DoF masks, the bundled Panda's table.

mod common;

use nalgebra::{Point3, UnitQuaternion, Vector3};
use praxis_robot::{
    DofMask, IkError, IkSolverBuilder, IkTarget, JointKind, KinematicTree, LookupError, bundled,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use common::*;

// ---------------------------------------------------------------------------------------
// Bundled Panda

#[test]
#[allow(clippy::approx_constant)] // -3.1416 is Table 2.1's value, not pi
fn bundled_panda_has_table_2_1_limits_and_aliases() {
    let m = bundled::panda();
    assert_eq!(m.dof(), 9);
    let table = [
        ("SHOULDER_ROT", -2.9671, 2.9671, 2.175),
        ("SHOULDER", -1.8326, 1.8326, 2.175),
        ("ELBOW_START_ROT", -2.9671, 2.9671, 2.175),
        ("ELBOW", -3.1416, 0.0, 2.175),
        ("ELBOW_END_ROT", -2.9671, 2.9671, 2.61),
        ("WRIST", -0.0873, 3.8223, 2.61),
        ("WRIST_ROT", -2.9671, 2.9671, 2.61),
        ("FINGER1", 0.0, 0.04, 0.02),
        ("FINGER2", 0.0, 0.04, 0.02),
    ];
    for (i, (alias, lo, hi, vel)) in table.into_iter().enumerate() {
        assert_eq!(m.actuated_index(alias).unwrap(), i);
        assert_eq!(m.actuated_index(&alias.to_lowercase()).unwrap(), i);
        let l = m.actuated_joint(i).limits.unwrap();
        assert_eq!((l.lower, l.upper, l.velocity), (lo, hi, vel), "{alias}");
        let kind = if i < 7 {
            JointKind::Revolute
        } else {
            JointKind::Prismatic
        };
        assert_eq!(m.actuated_joint(i).kind, kind);
    }
    // Realistic masses (Gaz et al. 2019: links 0-7 sum to 16.692 kg; hand 0.73 kg, fingers
    // 2 x 0.015 kg; two virtual 1 g frames), and no massless link in the physics.
    let total: f64 = m
        .links()
        .iter()
        .filter_map(|l| l.inertial.as_ref())
        .map(|i| i.mass)
        .sum();
    assert!((total - 17.454).abs() < 1e-3, "total mass {total}");
    let link1 = m
        .link(m.link_id("panda_link1").unwrap())
        .inertial
        .as_ref()
        .unwrap();
    assert_eq!(link1.mass, 4.970684);
    assert!(m.links().iter().all(|l| l.inertial.is_some()));
    assert_eq!(m.link(m.end_effector()).name, "panda_grasptarget");
}

/// PyBullet's FK of its own panda.urdf (scripts/pybullet_fk_fixture.py) agrees with praxis's
/// FK of the bundled Panda to 1e-6 m and 1e-6 in the quaternion.
#[test]
fn fk_matches_pybullet() {
    let m = bundled::panda();
    let kin = KinematicTree::new(&m);
    let mut frames = kin.frames_buffer();
    let text = include_str!("fixtures/panda_fk_pybullet.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut rows = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        kin.forward(&v[..9], &mut frames).unwrap();
        for (k, name) in ["panda_hand", "panda_grasptarget", "panda_leftfinger"]
            .iter()
            .enumerate()
        {
            let base = 9 + 7 * k;
            assert!(header[base].starts_with(name));
            let f = frames[m.link_id(name).unwrap().index()];
            let p = Vector3::new(v[base], v[base + 1], v[base + 2]);
            assert!(
                (f.translation - p).norm() < 1e-6,
                "{name} {line}: {} vs {p}",
                f.translation
            );
            let q = nalgebra::Quaternion::new(v[base + 6], v[base + 3], v[base + 4], v[base + 5]);
            let ours = f.quaternion();
            let d = (ours.coords - q.coords)
                .norm()
                .min((ours.coords + q.coords).norm());
            assert!(d < 1e-6, "{name} orientation differs by {d}");
        }
        rows += 1;
    }
    assert_eq!(rows, 200);
}

#[test]
fn forward_link_and_batches_agree_with_full_forward() {
    let m = bundled::panda();
    let kin = KinematicTree::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let ee = m.end_effector();
    let n = 10_000;
    let qs: Vec<f64> = (0..n).flat_map(|_| random_pose(&m, &mut rng)).collect();
    let mut serial = vec![[0.0; 3]; n];
    let mut parallel = vec![[0.0; 3]; n];
    kin.positions_batch(&qs, ee, &mut serial).unwrap();
    kin.positions_batch_parallel(&qs, ee, &mut parallel)
        .unwrap();
    assert_eq!(serial, parallel);
    let mut frames = kin.frames_buffer();
    for (row, p) in qs.chunks(9).zip(&serial).step_by(997) {
        kin.forward(row, &mut frames).unwrap();
        let t = frames[ee.index()].translation;
        assert_eq!([t.x, t.y, t.z], *p);
    }
    let mut short = vec![[0.0; 3]; n - 1];
    assert!(matches!(
        kin.positions_batch(&qs, ee, &mut short),
        Err(LookupError::WrongLength { .. })
    ));
    assert!(matches!(
        kin.forward(&[0.0; 3], &mut frames),
        Err(LookupError::WrongLength {
            expected: 9,
            got: 3
        })
    ));
}

// ---------------------------------------------------------------------------------------
// Jacobian

#[test]
fn jacobian_matches_central_finite_differences() {
    let m = bundled::panda();
    let kin = KinematicTree::new(&m);
    let mut frames = kin.frames_buffer();
    let mut jac = praxis_robot::Jacobian::zeros(m.dof());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let point = Point3::new(0.01, -0.02, 0.03);
    let h = 1e-6;
    for link_name in ["panda_grasptarget", "panda_leftfinger", "panda_link4"] {
        let link = m.link_id(link_name).unwrap();
        for _ in 0..50 {
            let q = random_pose(&m, &mut rng);
            kin.jacobian(&q, link, &point, &mut frames, &mut jac)
                .unwrap();
            for c in 0..m.dof() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[c] += h;
                qm[c] -= h;
                let fp = kin.forward_link(&qp, link, &mut frames).unwrap();
                let fm = kin.forward_link(&qm, link, &mut frames).unwrap();
                let dp = (fp.transform_point(&point) - fm.transform_point(&point)) / (2.0 * h);
                // The rotation between the two poses is exp([w]x 2h); its skew part gives w.
                let r = fp.rotation * fm.rotation.transpose();
                let dr = Vector3::new(
                    r[(2, 1)] - r[(1, 2)],
                    r[(0, 2)] - r[(2, 0)],
                    r[(1, 0)] - r[(0, 1)],
                ) / (4.0 * h);
                assert!(
                    (jac.linear(c) - dp).norm() < 1e-6,
                    "{link_name} col {c}: {} vs {dp}",
                    jac.linear(c)
                );
                assert!(
                    (jac.angular(c) - dr).norm() < 1e-6,
                    "{link_name} col {c} angular"
                );
            }
        }
    }
}

/// From the frames of a full forward pass, the Jacobian is `jacobian`'s to the bit; a
/// Jacobian buffer or frames of the wrong size are errors.
#[test]
fn jacobian_at_frames_is_the_jacobian_without_the_forward_pass() {
    let m = bundled::panda_gym();
    let kin = KinematicTree::new(&m);
    let (mut frames, mut full) = (kin.frames_buffer(), kin.frames_buffer());
    let (mut a, mut b) = (
        praxis_robot::Jacobian::zeros(m.dof()),
        praxis_robot::Jacobian::zeros(m.dof()),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let point = Point3::new(0.003, 0.01, -0.02);
    for link_name in ["panda_leftfinger", "panda_rightfinger", "panda_link5"] {
        let link = m.link_id(link_name).unwrap();
        for _ in 0..20 {
            let q = random_pose(&m, &mut rng);
            let tip_a = kin.jacobian(&q, link, &point, &mut frames, &mut a).unwrap();
            kin.forward(&q, &mut full).unwrap();
            let tip_b = kin.jacobian_at_frames(link, &point, &full, &mut b).unwrap();
            assert_eq!(tip_a, tip_b);
            for c in 0..m.dof() {
                assert_eq!(a.linear(c), b.linear(c), "{link_name} col {c}");
                assert_eq!(a.angular(c), b.angular(c), "{link_name} col {c}");
            }
        }
    }
    let link = m.link_id("panda_leftfinger").unwrap();
    let mut wrong = praxis_robot::Jacobian::zeros(m.dof() - 1);
    assert!(matches!(
        kin.jacobian_at_frames(link, &point, &full, &mut wrong),
        Err(LookupError::WrongLength { .. })
    ));
    assert!(matches!(
        kin.jacobian_at_frames(link, &point, &full[..2], &mut b),
        Err(LookupError::WrongLength { .. })
    ));
}

// ---------------------------------------------------------------------------------------
// IK

#[test]
fn ik_position_round_trip_succeeds_at_least_99_5_percent() {
    let m = bundled::panda();
    let kin = KinematicTree::new(&m);
    let mut frames = kin.frames_buffer();
    let mask = DofMask::from_names(
        &m,
        &[
            "SHOULDER_ROT",
            "SHOULDER",
            "ELBOW_START_ROT",
            "ELBOW",
            "ELBOW_END_ROT",
            "WRIST",
            "WRIST_ROT",
        ],
    )
    .unwrap();
    let mut solver = IkSolverBuilder::new(&m).dof_mask(mask).seed(1).build();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let n = 2000;
    let mut ok = 0;
    for _ in 0..n {
        let q = random_pose(&m, &mut rng);
        let target = kin
            .forward_link(&q, m.end_effector(), &mut frames)
            .unwrap()
            .translation;
        if let Ok(s) = solver.solve(&IkTarget::Position(target)) {
            let got = kin
                .forward_link(&s.q, m.end_effector(), &mut frames)
                .unwrap()
                .translation;
            assert!((got - target).norm() <= 1e-4);
            assert!(
                m.check_joint_vector(&s.q, true).is_ok(),
                "solution within limits"
            );
            ok += 1;
        }
    }
    assert!(ok as f64 / n as f64 >= 0.995, "success {ok}/{n}");
}

#[test]
fn ik_full_pose_round_trip() {
    let m = bundled::panda();
    let kin = KinematicTree::new(&m);
    let mut frames = kin.frames_buffer();
    let mut solver = IkSolverBuilder::new(&m).seed(2).build();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let n = 300;
    let mut ok = 0;
    for _ in 0..n {
        let q = random_pose(&m, &mut rng);
        let target = kin
            .forward_link(&q, m.end_effector(), &mut frames)
            .unwrap()
            .to_isometry();
        if let Ok(s) = solver.solve(&IkTarget::Pose(target)) {
            let got = kin
                .forward_link(&s.q, m.end_effector(), &mut frames)
                .unwrap();
            assert!((got.translation - target.translation.vector).norm() <= 1e-4);
            assert!(got.quaternion().angle_to(&target.rotation) <= 1e-3);
            ok += 1;
        }
    }
    assert!(ok as f64 / n as f64 >= 0.98, "success {ok}/{n}");
}

#[test]
fn ik_reports_structured_error_for_unreachable_target() {
    let m = bundled::panda();
    let mut solver = IkSolverBuilder::new(&m).restarts(3).build();
    match solver.solve(&IkTarget::Position(Vector3::new(3.0, 0.0, 0.5))) {
        Err(IkError::NotConverged {
            best_position_error,
            restarts,
            best,
            ..
        }) => {
            assert!(best_position_error > 1.5);
            assert_eq!(restarts, 3);
            assert_eq!(best.len(), 9);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    assert!(matches!(
        solver.solve(&IkTarget::Position(Vector3::new(f64::NAN, 0.0, 0.0))),
        Err(IkError::TargetNotFinite)
    ));
}

#[test]
fn ik_respects_the_dof_mask() {
    let m = bundled::panda();
    let kin = KinematicTree::new(&m);
    let mut frames = kin.frames_buffer();
    let mask = DofMask::from_names(&m, &["SHOULDER", "ELBOW"]).unwrap();
    let mut q = m.rest_pose().to_vec();
    q[1] = 0.3;
    q[3] = -1.2;
    let target = kin
        .forward_link(&q, m.end_effector(), &mut frames)
        .unwrap()
        .translation;
    let s = IkSolverBuilder::new(&m)
        .dof_mask(mask.clone())
        .build()
        .solve(&IkTarget::Position(target))
        .unwrap();
    for i in 0..9 {
        if !mask.is_enabled(i) {
            assert_eq!(s.q[i], m.rest_pose()[i], "joint {i} stays locked");
        }
    }
}

// ---------------------------------------------------------------------------------------
// DoF masks

#[test]
fn dof_mask_locks_disabled_joints_at_rest() {
    let m = bundled::panda();
    let mask = DofMask::from_names(&m, &["SHOULDER", "panda_joint4"]).unwrap();
    assert_eq!(mask.indices(), &[1, 3]);
    let mut full = vec![0.0; 9];
    mask.expand(&[0.5, -1.0], m.rest_pose(), &mut full).unwrap();
    let mut expected = m.rest_pose().to_vec();
    expected[1] = 0.5;
    expected[3] = -1.0;
    assert_eq!(full, expected);
    assert_eq!(mask.reduce(&full), vec![0.5, -1.0]);
    assert!(mask.expand(&[0.5], m.rest_pose(), &mut full).is_err());
    assert!(matches!(
        DofMask::from_names(&m, &["KNEE"]),
        Err(LookupError::UnknownJoint { .. })
    ));
}

#[test]
fn rotation_convention_is_urdf_rpy() {
    // URDF rpy = fixed-axis roll, pitch, yaw: R = Rz(y) Ry(p) Rx(r).
    let text = r#"<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 0" rpy="0.1 0.2 0.3"/></joint></robot>"#;
    let m = from_str(text).unwrap();
    let r = m.joints()[0].origin.rotation;
    let expected = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.2)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.1);
    assert!(r.angle_to(&expected) < 1e-12);
}
