//! Integration tests of praxis-robot: FK against PyBullet, Jacobian against finite
//! differences, IK round trips, URDF validation errors and collision checks.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, UnitQuaternion, Vector3};
use praxis_robot::{
    CollisionChecker, Contact, DofMask, Geometry, IkError, IkSolverBuilder, IkTarget, JointKind,
    KinematicTree, LookupError, ModelError, RobotModel, UrdfSource, bundled,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_pose(model: &RobotModel, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut q = model.rest_pose().to_vec();
    DofMask::all(model).sample(model, rng, &mut q);
    q
}

fn from_str(text: &str) -> Result<RobotModel, ModelError> {
    RobotModel::from_urdf(&UrdfSource {
        text,
        name: "test.urdf".into(),
        base_dir: None,
    })
}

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

// ---------------------------------------------------------------------------------------
// Collision checks

#[test]
fn rest_pose_is_collision_free() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    assert!(c.check(m.rest_pose()).unwrap().is_free());
    assert!(c.check(&[0.0; 9]).unwrap().is_free(), "zero pose");
}

#[test]
fn folded_pose_self_collides() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    // Elbow folded fully: the hand comes back onto the upper arm.
    let q = [0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.04, 0.04];
    let report = c.check(&q).unwrap();
    let hand = m.link_id("panda_hand").unwrap();
    let link3 = m.link_id("panda_link3").unwrap();
    assert!(
        report
            .contacts
            .contains(&Contact::SelfCollision { a: link3, b: hand }),
        "{report:?}"
    );
    let mut scratch = c.scratch();
    assert!(c.check_with(&q, &mut scratch).unwrap().is_some());
    assert!(c.check_with(m.rest_pose(), &mut scratch).unwrap().is_none());
}

#[test]
fn pose_below_the_floor_is_flagged() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    // Shoulder pitched fully forward with the elbow stretched: the wrist goes through the floor.
    let q = [0.0, 1.8, 0.0, -0.1, 0.0, 1.5, 0.0, 0.04, 0.04];
    let report = c.check(&q).unwrap();
    let floor: Vec<_> = report
        .contacts
        .iter()
        .filter_map(|c| match c {
            Contact::Floor { link, lowest_z } => Some((*link, *lowest_z)),
            _ => None,
        })
        .collect();
    assert!(!floor.is_empty(), "{report:?}");
    assert!(floor.iter().all(|(_, z)| *z < 0.0));
}

#[test]
fn allowed_and_adjacent_pairs_are_not_reported() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..2000 {
        let q = random_pose(&m, &mut rng);
        for contact in c.check(&q).unwrap().contacts {
            if let Contact::SelfCollision { a, b } = contact {
                assert!(!m.is_contact_allowed(a, b));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// URDF loading and errors

const TWO_LINK: &str = r#"<robot name="two">
  <link name="base"/>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.05" length="0.5"/></geometry></collision>
  </link>
  <link name="finger"/>
  <link name="twin"/>
  <link name="wheel"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="2" effort="10"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="arm"/><child link="finger"/><origin xyz="0 0 0.5"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" velocity="0.1" effort="5"/>
  </joint>
  <joint name="follow" type="prismatic">
    <parent link="arm"/><child link="twin"/><origin xyz="0 0 0.5"/>
    <axis xyz="1 0 0"/><limit lower="-0.2" upper="0" velocity="0.1" effort="5"/>
    <mimic joint="slide" multiplier="-2" offset="0.01"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="base"/><child link="wheel"/><axis xyz="0 0 1"/>
  </joint>
</robot>"#;

#[test]
fn urdf_joint_types_limits_and_mimic() {
    let m = from_str(TWO_LINK).unwrap();
    assert_eq!(m.dof(), 3, "mimic joints are not actuated");
    let names: Vec<&str> = (0..3).map(|i| m.actuated_joint(i).name.as_str()).collect();
    assert_eq!(names, ["j1", "slide", "spin"]);
    let spin = m.actuated_joint(2);
    assert_eq!(spin.kind, JointKind::Continuous);
    assert!(!spin.limits.unwrap().is_bounded());
    let kin = KinematicTree::new(&m);
    let mut frames = kin.frames_buffer();
    kin.forward(&[0.0, 0.05, 0.0], &mut frames).unwrap();
    let twin = frames[m.link_id("twin").unwrap().index()].translation;
    assert!(
        (twin - Vector3::new(-0.09, 0.0, 0.6)).norm() < 1e-12,
        "{twin}"
    );
    // Rotation about y by +0.5 rad moves the arm tip towards +x.
    kin.forward(&[0.5, 0.0, 0.0], &mut frames).unwrap();
    let tip = frames[m.link_id("finger").unwrap().index()].translation;
    assert!((tip - Vector3::new(0.5 * 0.5f64.sin(), 0.0, 0.1 + 0.5 * 0.5f64.cos())).norm() < 1e-12);
    let arm = m.link(m.link_id("arm").unwrap());
    assert!(
        matches!(arm.collisions[0].geometry, Geometry::Cylinder { radius, length } if radius == 0.05 && length == 0.5)
    );
    // A mimic's Jacobian column folds into its source.
    let mut jac = praxis_robot::Jacobian::zeros(3);
    kin.jacobian(
        &[0.0, 0.0, 0.0],
        m.link_id("twin").unwrap(),
        &Point3::origin(),
        &mut frames,
        &mut jac,
    )
    .unwrap();
    assert!((jac.linear(1) - Vector3::new(-2.0, 0.0, 0.0)).norm() < 1e-12);
    // Continuous joints are unbounded but still sampled in [-pi, pi].
    assert_eq!(
        spin.limits.unwrap().sampling_range(),
        (-std::f64::consts::PI, std::f64::consts::PI)
    );
    assert!(m.check_joint_vector(&[0.0, 0.0, 100.0], true).is_ok());
    assert!(matches!(
        m.check_joint_vector(&[2.0, 0.0, 0.0], true),
        Err(LookupError::OutOfLimits { .. })
    ));
}

fn error_of(text: &str) -> ModelError {
    match from_str(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

#[test]
fn malformed_xml_is_a_parse_error() {
    let e = error_of("<robot name=\"x\"><link name=\"a\"></robot>");
    assert!(matches!(e, ModelError::Parse { .. }), "{e:?}");
    assert!(e.to_string().contains("test.urdf"), "{e}");
}

#[test]
fn unknown_parent_link_names_joint_and_line() {
    let text = TWO_LINK.replace(
        r#"<parent link="arm"/><child link="finger"/>"#,
        r#"<parent link="elbow"/><child link="finger"/>"#,
    );
    let e = error_of(&text);
    match &e {
        ModelError::UnknownLink { at, role, link } => {
            assert_eq!((*role, link.as_str()), ("parent", "elbow"));
            assert_eq!(at.element, "joint 'slide'");
            assert_eq!(at.line, Some(14));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.to_string(),
        "test.urdf:14: joint 'slide': unknown parent link 'elbow'"
    );
}

#[test]
fn kinematic_loop_is_rejected() {
    // arm -> base closes a cycle (base then has a parent, and no root remains).
    let text = TWO_LINK.replace(
        "</robot>",
        r#"<joint name="back" type="fixed"><parent link="wheel"/><child link="base"/></joint></robot>"#,
    );
    assert!(matches!(error_of(&text), ModelError::KinematicLoop { .. }));
    // A link with two parents.
    let text = TWO_LINK.replace(
        "</robot>",
        r#"<joint name="again" type="fixed"><parent link="base"/><child link="finger"/></joint></robot>"#,
    );
    let e = error_of(&text);
    assert!(
        matches!(e, ModelError::KinematicLoop { ref link, .. } if link == "finger"),
        "{e:?}"
    );
}

#[test]
fn nan_and_negative_limits_are_rejected() {
    let text = TWO_LINK.replace(r#"lower="-1" upper="1""#, r#"lower="NaN" upper="1""#);
    let e = error_of(&text);
    assert!(
        matches!(
            e,
            ModelError::InvalidValue {
                field: "limit lower",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("joint 'j1'"));
    let text = TWO_LINK.replace(r#"velocity="2""#, r#"velocity="-2""#);
    assert!(
        matches!(error_of(&text), ModelError::InvalidValue { field: "limit velocity", value, .. } if value == -2.0)
    );
    let text = TWO_LINK.replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
    assert!(matches!(
        error_of(&text),
        ModelError::InvalidValue {
            why: "is above the upper limit",
            ..
        }
    ));
    let text = TWO_LINK.replace(r#"<mass value="1"/>"#, r#"<mass value="-1"/>"#);
    assert!(matches!(
        error_of(&text),
        ModelError::InvalidValue {
            field: "inertial mass",
            ..
        }
    ));
    let text = TWO_LINK.replace(r#"radius="0.05""#, r#"radius="0""#);
    assert!(matches!(
        error_of(&text),
        ModelError::InvalidValue {
            field: "cylinder radius",
            ..
        }
    ));
}

#[test]
fn bad_mimic_and_joint_type_are_rejected() {
    let text = TWO_LINK.replace(r#"<mimic joint="slide""#, r#"<mimic joint="nope""#);
    assert!(matches!(
        error_of(&text),
        ModelError::BadMimic {
            why: "no such joint",
            ..
        }
    ));
    let text = TWO_LINK.replace(r#"type="continuous""#, r#"type="floating""#);
    assert!(matches!(
        error_of(&text),
        ModelError::UnsupportedJoint { .. }
    ));
    let text = TWO_LINK.replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    assert!(matches!(error_of(&text), ModelError::ZeroAxis { .. }));
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("praxis-robot-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const MESH_URDF: &str = r#"<robot name="m">
  <link name="base"><collision><geometry><mesh filename="MESH" scale="2 2 2"/></geometry></collision></link>
</robot>"#;

#[test]
fn missing_mesh_is_reported_with_the_resolved_path() {
    let dir = temp_dir("missing");
    let path = dir.join("robot.urdf");
    std::fs::write(
        &path,
        MESH_URDF.replace("MESH", "package://pkg/meshes/base.obj"),
    )
    .unwrap();
    let e = RobotModel::from_urdf_file(&path).unwrap_err();
    match &e {
        ModelError::MissingMesh {
            filename,
            at,
            tried,
        } => {
            assert_eq!(filename, "package://pkg/meshes/base.obj");
            assert!(tried[0].starts_with(&dir));
            assert_eq!(at.line, Some(2));
            // The message lists every place it looked, not only the first.
            assert!(tried.len() > 2, "{tried:?}");
            for p in tried {
                assert!(e.to_string().contains(&p.display().to_string()), "{e}");
            }
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn relative_and_package_meshes_become_convex_hulls() {
    let dir = temp_dir("mesh");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let cube: String = (0..8)
        .map(|i| format!("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1))
        .collect();
    std::fs::write(dir.join("meshes/cube.obj"), cube).unwrap();
    for filename in [
        "meshes/cube.obj",
        "package://anything/meshes/cube.obj",
        "package://meshes/cube.obj",
    ] {
        let path = dir.join("robot.urdf");
        std::fs::write(&path, MESH_URDF.replace("MESH", filename)).unwrap();
        let m = RobotModel::from_urdf_file(&path).unwrap();
        match &m.links()[0].collisions[0].geometry {
            Geometry::ConvexHull { points } => {
                assert_eq!(points.len(), 8);
                assert!(
                    points
                        .iter()
                        .any(|p| p.x == 2.0 && p.y == 2.0 && p.z == 2.0),
                    "scaled"
                );
            }
            other => panic!("{other:?}"),
        }
        CollisionChecker::new(&m).unwrap();
    }
    std::fs::write(dir.join("meshes/cube.ply"), "ply\n").unwrap();
    let path = dir.join("robot.urdf");
    std::fs::write(&path, MESH_URDF.replace("MESH", "meshes/cube.ply")).unwrap();
    let e = RobotModel::from_urdf_file(&path).unwrap_err();
    assert!(matches!(e, ModelError::BadMesh { .. }));
    assert!(
        e.to_string().contains("unsupported mesh format '.ply'"),
        "{e}"
    );
    // A COLLADA file without geometry is refused as too small for a hull, naming it.
    std::fs::write(dir.join("meshes/cube.dae"), "<COLLADA/>").unwrap();
    std::fs::write(&path, MESH_URDF.replace("MESH", "meshes/cube.dae")).unwrap();
    let e = RobotModel::from_urdf_file(&path).unwrap_err().to_string();
    assert!(e.contains("cube.dae") && e.contains("0 vertices"), "{e}");
}

#[test]
fn pybullet_style_urdf_file_loads_from_disk() {
    // The bundled text written to disk loads identically from a file path.
    let dir = temp_dir("file");
    let path = dir.join("panda.urdf");
    std::fs::write(&path, bundled::PANDA_URDF).unwrap();
    let from_file = RobotModel::from_urdf_file(&path).unwrap();
    assert_eq!(from_file.dof(), 9);
    let bundled_joints: Vec<_> = bundled::panda()
        .joints()
        .iter()
        .map(|j| {
            let mut j = j.clone();
            j.alias = None;
            j
        })
        .collect();
    assert_eq!(from_file.joints(), bundled_joints.as_slice());
    let e = RobotModel::from_urdf_file(Path::new("/nonexistent/robot.urdf")).unwrap_err();
    assert!(matches!(e, ModelError::Io { .. }));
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

#[test]
fn links_joined_through_a_geometry_less_frame_are_adjacent() {
    let text = r#"<robot name="r">
      <link name="a"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <link name="mid"/>
      <link name="b"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <link name="c"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="mid"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <joint name="f" type="fixed"><parent link="mid"/><child link="b"/></joint>
      <joint name="g" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0 0.15"/></joint>
    </robot>"#;
    let m = from_str(text).unwrap();
    let id = |n: &str| m.link_id(n).unwrap();
    // `mid` hangs on a revolute joint, so a/b are not joined through fixed joints only…
    assert!(!m.are_adjacent(id("a"), id("b")));
    // …but b/c are parent and child.
    assert!(m.are_adjacent(id("b"), id("c")));
    let text = text.replace(
        r#"<joint name="j" type="revolute">"#,
        r#"<joint name="j" type="fixed">"#,
    );
    let m = from_str(&text).unwrap();
    assert!(m.are_adjacent(m.link_id("a").unwrap(), m.link_id("b").unwrap()));
    assert!(!m.are_adjacent(m.link_id("a").unwrap(), m.link_id("c").unwrap()));
    let c = CollisionChecker::new(&m).unwrap();
    // a and c overlap (0.15 apart, radii 0.1) and are not adjacent.
    assert_eq!(c.check(&[]).unwrap().contacts.len(), 1);
}

/// Bad input never panics: 2000 seeded mutations of the bundled URDF (numbers replaced by
/// NaN, negatives or garbage, tags and names corrupted, text truncated) each load or fail
/// with an error, and whatever loads can be evaluated.
#[test]
fn mutated_urdfs_never_panic() {
    let base = bundled::PANDA_URDF;
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let replacements = [
        "NaN",
        "-1",
        "inf",
        "abc",
        "",
        "1e309",
        "0",
        "\"",
        "<",
        "panda_link3",
    ];

    let mut loaded = 0;
    for _ in 0..2000 {
        let mut text = base.to_owned();
        for _ in 0..rng.random_range(1..4) {
            let kind = rng.random_range(0..3);
            let at = rng.random_range(0..text.len());
            let at = (0..=at)
                .rev()
                .find(|&i| text.is_char_boundary(i))
                .unwrap_or(0);
            match kind {
                0 => {
                    // Replace the next quoted attribute value.
                    if let Some(q) = text[at..].find('"') {
                        let start = at + q + 1;
                        if let Some(len) = text[start..].find('"') {
                            let r = replacements[rng.random_range(0..replacements.len())];
                            text.replace_range(start..start + len, r);
                        }
                    }
                }
                1 => text.truncate(at),
                _ => {
                    let end = (at + rng.random_range(1..20)).min(text.len());
                    let end = (end..=text.len())
                        .find(|&i| text.is_char_boundary(i))
                        .unwrap_or(text.len());
                    text.replace_range(at..end, "");
                }
            }
        }
        if let Ok(m) = from_str(&text) {
            loaded += 1;
            let kin = KinematicTree::new(&m);
            let mut frames = kin.frames_buffer();
            kin.forward(m.rest_pose(), &mut frames).unwrap();
            if let Ok(c) = CollisionChecker::new(&m) {
                let _ = c.check(m.rest_pose()).unwrap();
            }
        }
    }
    assert!(
        loaded > 0 && loaded < 2000,
        "mutations both load and fail: {loaded}"
    );
}

// ---------------------------------------------------------------------------------------
// Inverse dynamics

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// Holding torques equal the gradient of the potential energy (central differences).
#[test]
fn gravity_torques_are_the_potential_gradient() {
    let m = bundled::panda();
    let dynamics = praxis_robot::InverseDynamics::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for _ in 0..20 {
        let q = random_pose(&m, &mut rng);
        let tau = dynamics.gravity_torques(&q, &G).unwrap();
        for k in 0..m.dof() {
            let h = 1e-6;
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += h;
            qm[k] -= h;
            let du = (dynamics.potential_energy(&qp, &G).unwrap()
                - dynamics.potential_energy(&qm, &G).unwrap())
                / (2.0 * h);
            assert!((tau[k] - du).abs() < 1e-5, "joint {k}: {} vs {du}", tau[k]);
        }
    }
    // The shoulder carries most of the arm: tens of N·m in a stretched pose.
    let stretched = [0.0, 1.2, 0.0, -0.2, 0.0, 1.5, 0.0, 0.02, 0.02];
    let tau = dynamics.gravity_torques(&stretched, &G).unwrap();
    assert!(tau[1].abs() > 20.0 && tau[1].abs() < 87.0, "{tau:?}");
}

/// ½ q̇ᵀ M q̇ equals the links' kinetic energies from finite-difference velocities.
#[test]
fn mass_matrix_gives_the_links_kinetic_energy() {
    let m = bundled::panda();
    let dynamics = praxis_robot::InverseDynamics::new(&m);
    let kin = KinematicTree::new(&m);
    let (mut fp, mut fm) = (kin.frames_buffer(), kin.frames_buffer());
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for _ in 0..20 {
        let q = random_pose(&m, &mut rng);
        let qd: Vec<f64> = (0..m.dof())
            .map(|i| {
                if i < 7 {
                    rng.random_range(-1.0..1.0)
                } else {
                    rng.random_range(-0.02..0.02)
                }
            })
            .collect();
        let mm = dynamics.mass_matrix(&q).unwrap();
        assert!((&mm - mm.transpose()).abs().max() < 1e-9, "symmetric");
        assert!(mm.clone().cholesky().is_some(), "positive definite");
        let h = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        kin.forward(&qp, &mut fp).unwrap();
        kin.forward(&qm, &mut fm).unwrap();
        let mut expected = 0.0;
        for (i, link) in m.links().iter().enumerate() {
            let Some(inertial) = &link.inertial else {
                continue;
            };
            let c = Point3::from(inertial.origin.translation.vector);
            let v = (fp[i].transform_point(&c) - fm[i].transform_point(&c)) / (2.0 * h);
            let r = fp[i].rotation * fm[i].rotation.transpose();
            let w = Vector3::new(
                r[(2, 1)] - r[(1, 2)],
                r[(0, 2)] - r[(2, 0)],
                r[(1, 0)] - r[(0, 1)],
            ) / (4.0 * h);
            let rc = fp[i].rotation * inertial.origin.rotation.to_rotation_matrix().matrix();
            let inertia = rc * inertial.inertia * rc.transpose();
            expected += 0.5 * inertial.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w));
        }
        let ke = dynamics.kinetic_energy(&q, &qd).unwrap();
        assert!(
            (ke - expected).abs() < 1e-6 * (1.0 + expected),
            "{ke} vs {expected}"
        );
    }
}

/// Power balance: along q(t) = q + t q̇ + ½ t² q̈, d(KE + U)/dt = τ · q̇ with τ from RNEA,
/// which checks the Coriolis and centrifugal terms too.
#[test]
fn rnea_torques_satisfy_the_power_balance() {
    let m = bundled::panda();
    let dynamics = praxis_robot::InverseDynamics::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for _ in 0..20 {
        let q = random_pose(&m, &mut rng);
        let qd: Vec<f64> = (0..9)
            .map(|i| {
                if i < 7 {
                    rng.random_range(-1.5..1.5)
                } else {
                    rng.random_range(-0.02..0.02)
                }
            })
            .collect();
        let qdd: Vec<f64> = (0..9)
            .map(|i| {
                if i < 7 {
                    rng.random_range(-3.0..3.0)
                } else {
                    rng.random_range(-0.1..0.1)
                }
            })
            .collect();
        let tau = dynamics.torques(&q, &qd, &qdd, &G).unwrap();
        let energy = |t: f64| {
            let qt: Vec<f64> = (0..9)
                .map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i])
                .collect();
            let vt: Vec<f64> = (0..9).map(|i| qd[i] + t * qdd[i]).collect();
            dynamics.kinetic_energy(&qt, &vt).unwrap() + dynamics.potential_energy(&qt, &G).unwrap()
        };
        let h = 1e-5;
        let de = (energy(h) - energy(-h)) / (2.0 * h);
        let power: f64 = tau.iter().zip(&qd).map(|(a, b)| a * b).sum();
        assert!(
            (de - power).abs() < 1e-5 * (1.0 + power.abs()),
            "{de} vs {power}"
        );
    }
}

/// The URDF corpus (`tests/fixtures/urdf_corpus/`): what PyBullet loads, praxis loads with
/// a warning naming file, line and element; what praxis cannot model is refused naming
/// them too.
#[test]
fn urdf_corpus_loads_what_pybullet_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/urdf_corpus");
    // (file, the warning's line and a phrase of it); no warning expected: line 0.
    let loads: [(&str, usize, &str); 11] = [
        ("declaration_not_first.urdf", 4, "XML declaration"),
        ("trailing_nul.urdf", 15, "NUL"),
        ("commas_in_xyz.urdf", 11, "commas"),
        (
            "four_element_rpy.urdf",
            11,
            "4 numbers, the first three used",
        ),
        ("duplicate_axis.urdf", 13, "second <axis>"),
        (
            "plane_collision.urdf",
            3,
            "plane collision geometry dropped",
        ),
        (
            "mirrored_visual_mesh.urdf",
            6,
            "negative (mirrored) mesh scale",
        ),
        (
            "texture_without_filename.urdf",
            6,
            "<texture> without a file name",
        ),
        (
            "limit_without_velocity.urdf",
            13,
            "without effort or velocity",
        ),
        ("package_triple_slash.urdf", 0, ""),
        ("collada_mesh.urdf", 0, ""),
    ];
    for (file, line, phrase) in loads {
        let path = dir.join(file);
        let (model, warnings) = RobotModel::from_urdf_file_with_warnings(&path)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(model.dof(), 1, "{file}");
        if line == 0 {
            assert!(warnings.is_empty(), "{file}: {warnings:?}");
            continue;
        }
        let w = warnings
            .iter()
            .find(|w| w.message.contains(phrase))
            .unwrap_or_else(|| panic!("{file}: no warning '{phrase}' in {warnings:?}"));
        let text = w.to_string();
        assert!(
            text.contains(&format!("{file}:{line}:")) && text.starts_with("warning: "),
            "{text}"
        );
    }
    // The COLLADA cube: ±1 scaled by 0.5 and lifted by 4 in its node, centimetres, Y up.
    let (model, _) =
        RobotModel::from_urdf_file_with_warnings(dir.join("collada_mesh.urdf")).unwrap();
    let base = model.links().iter().find(|l| l.name == "base").unwrap();
    let praxis_robot::Geometry::ConvexHull { points } = &base.collisions[0].geometry else {
        panic!("not a hull: {:?}", base.collisions[0].geometry);
    };
    let (lo, hi) = points
        .iter()
        .fold(([f64::MAX; 3], [f64::MIN; 3]), |(lo, hi), p| {
            (
                [lo[0].min(p.x), lo[1].min(p.y), lo[2].min(p.z)],
                [hi[0].max(p.x), hi[1].max(p.y), hi[2].max(p.z)],
            )
        });
    for (k, (l, h)) in [(-0.005, 0.005), (-0.005, 0.005), (0.035, 0.045)]
        .iter()
        .enumerate()
    {
        assert!(
            (lo[k] - l).abs() < 1e-9 && (hi[k] - h).abs() < 1e-9,
            "axis {k}: {lo:?} {hi:?}"
        );
    }
    // Refused, naming file, line and element.
    for (file, line, element, phrase) in [
        (
            "lower_above_upper.urdf",
            8,
            "joint 'j1'",
            "above the upper limit",
        ),
        ("spherical_joint.urdf", 8, "joint 'j1'", "spherical"),
        ("floating_joint.urdf", 8, "joint 'j1'", "floating"),
        ("planar_joint.urdf", 8, "joint 'j1'", "planar"),
        ("unknown_joint_type.urdf", 8, "joint 'j1'", "'weird'"),
        (
            "link_without_name.urdf",
            5,
            "<link> in robot 'corpus'",
            "lacks the attribute 'name'",
        ),
        (
            "bad_number.urdf",
            6,
            "<cylinder> in link 'arm'",
            "radius=\"wide\" is not 1 number",
        ),
        (
            "joint_without_child.urdf",
            8,
            "joint 'j1'",
            "no <child> element",
        ),
    ] {
        let e = RobotModel::from_urdf_file(dir.join(file))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("{file}:{line}: {element}")) && e.contains(phrase),
            "{file}: {e}"
        );
    }
}

/// A collision mesh too large for a convex hull in reasonable time is refused at once,
/// naming the file and the limit, instead of keeping the loader busy for minutes.
#[test]
fn a_huge_mesh_is_refused_naming_the_file() {
    let dir = temp_dir("huge-mesh");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let triangles = praxis_robot::urdf::MAX_MESH_VERTICES / 3 + 1;
    let mut stl = vec![0u8; 80];
    stl.extend((triangles as u32).to_le_bytes());
    for t in 0..triangles {
        let mut tri = [0u8; 50];
        for (k, v) in [
            [0.0f32, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, t as f32 * 1e-6],
        ]
        .iter()
        .enumerate()
        {
            for (c, x) in v.iter().enumerate() {
                let o = 12 + 12 * k + 4 * c;
                tri[o..o + 4].copy_from_slice(&x.to_le_bytes());
            }
        }
        stl.extend(tri);
    }
    std::fs::write(dir.join("meshes/huge.stl"), stl).unwrap();
    let path = dir.join("robot.urdf");
    std::fs::write(&path, MESH_URDF.replace("MESH", "meshes/huge.stl")).unwrap();
    let t = std::time::Instant::now();
    let e = RobotModel::from_urdf_file(&path).unwrap_err().to_string();
    assert!(e.contains("huge.stl") && e.contains("simplify"), "{e}");
    assert!(
        t.elapsed().as_secs() < 20,
        "refused only after {:?}",
        t.elapsed()
    );
}

/// The composite-rigid-body mass matrix (forward dynamics) equals the RNEA one column by
/// column, and its bias torques equal RNEA at zero acceleration: Panda (both mass
/// property sets), the pitcher, and a robot with prismatic, continuous and mimic joints.
#[test]
fn crba_mass_matrix_and_bias_equal_rnea() {
    let inertial = r#"<inertial><origin xyz="0.03 -0.02 0.05"/><mass value="0.4"/><inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0.002" izz="0.015"/></inertial>"#;
    let massive = TWO_LINK
        .replace(
            r#"<link name="finger"/>"#,
            &format!(r#"<link name="finger">{inertial}</link>"#),
        )
        .replace(
            r#"<link name="twin"/>"#,
            &format!(r#"<link name="twin">{inertial}</link>"#),
        )
        .replace(
            r#"<link name="wheel"/>"#,
            &format!(r#"<link name="wheel">{inertial}</link>"#),
        );
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for m in [
        bundled::panda(),
        bundled::panda_gym(),
        bundled::pitcher(),
        from_str(&massive).unwrap(),
    ] {
        let dynamics = praxis_robot::InverseDynamics::new(&m);
        let mut ws = dynamics.workspace();
        let mut crba = nalgebra::DMatrix::zeros(m.dof(), m.dof());
        let mut bias = vec![0.0; m.dof()];
        for _ in 0..10 {
            let q = random_pose(&m, &mut rng);
            let qd: Vec<f64> = (0..m.dof()).map(|_| rng.random_range(-1.0..1.0)).collect();
            dynamics
                .mass_matrix_and_bias(&q, &qd, &G, &mut ws, &mut crba, &mut bias)
                .unwrap();
            let rnea = dynamics.mass_matrix(&q).unwrap();
            let scale = rnea.abs().max();
            assert!(
                (&crba - &rnea).abs().max() < 1e-12 * (1.0 + scale),
                "{}: {crba} vs {rnea}",
                m.name()
            );
            let expected = dynamics.torques(&q, &qd, &vec![0.0; m.dof()], &G).unwrap();
            for (b, e) in bias.iter().zip(&expected) {
                assert!(
                    (b - e).abs() < 1e-12 * (1.0 + e.abs()),
                    "{}: {b} vs {e}",
                    m.name()
                );
            }
        }
    }
}
