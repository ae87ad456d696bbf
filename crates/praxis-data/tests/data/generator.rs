use praxis_data::{DataError, Dataset, EnergyConfig, EnergySim, GeneratorBuilder};
use praxis_robot::{CollisionChecker, DofMask, KinematicTree, bundled};

use crate::scratch;

#[test]
fn same_seed_gives_the_same_file_for_any_worker_count() {
    let dir = scratch("workers");
    let model = bundled::panda();
    let mut files = Vec::new();
    for workers in [1, 2, 3] {
        let path = dir.join(format!("w{workers}.h5"));
        let report = GeneratorBuilder::new(&model)
            .dof(&["SHOULDER_ROT", "SHOULDER", "ELBOW"])
            .samples(2500)
            .chunk(300)
            .workers(workers)
            .seed(11)
            .build()
            .unwrap()
            .run(&path, |_| {})
            .unwrap();
        assert_eq!(report.drawn, 2500);
        files.push(Dataset::read(&path).unwrap());
    }
    assert_eq!(files[0], files[1]);
    assert_eq!(files[0], files[2]);
    let other = dir.join("seed12.h5");
    GeneratorBuilder::new(&model)
        .dof(&["SHOULDER_ROT", "SHOULDER", "ELBOW"])
        .samples(2500)
        .chunk(300)
        .seed(12)
        .build()
        .unwrap()
        .run(&other, |_| {})
        .unwrap();
    assert_ne!(Dataset::read(&other).unwrap().cartesian, files[0].cartesian);
}

#[test]
fn samples_are_fk_of_their_joints_within_limits_and_collisions_are_pruned() {
    let dir = scratch("fk");
    let model = bundled::panda();
    let path = dir.join("all.h5");
    let dof: Vec<&str> = bundled::PANDA_ARM.to_vec();
    let report = GeneratorBuilder::new(&model)
        .dof(&dof)
        .samples(3000)
        .seed(3)
        .build()
        .unwrap()
        .run(&path, |_| {})
        .unwrap();
    let d = Dataset::read(&path).unwrap();
    assert_eq!(d.len() as u64, report.kept);
    assert_eq!(
        report.kept + report.pruned_floor + report.pruned_self_collision,
        3000
    );
    assert!(
        report.pruned_floor > 0,
        "all seven joints reach the floor sometimes"
    );
    assert_eq!(d.meta.pruned_floor, report.pruned_floor);
    assert_eq!(d.meta.dof_names, dof);
    let mask = DofMask::from_names(&model, &dof).unwrap();
    let tree = KinematicTree::new(&model);
    let checker = CollisionChecker::new(&model).unwrap();
    let mut frames = tree.frames_buffer();
    for i in (0..d.len()).step_by(37) {
        let mut q = model.rest_pose().to_vec();
        mask.expand(d.joint_row(i), model.rest_pose(), &mut q)
            .unwrap();
        for (k, &j) in mask.indices().iter().enumerate() {
            let (lo, hi) = model.sampling_range(j);
            assert!((lo..=hi).contains(&d.joint_row(i)[k]));
        }
        let p = tree
            .forward_link(&q, model.end_effector(), &mut frames)
            .unwrap()
            .translation;
        for k in 0..3 {
            assert!((p[k] - d.cartesian[i][k]).abs() < 1e-12);
        }
        assert!(checker.check(&q).unwrap().is_free());
    }
}

#[test]
fn energy_grows_with_the_move_and_is_zero_at_rest() {
    let model = bundled::panda();
    let mask = DofMask::from_names(&model, &["SHOULDER"]).unwrap();
    let mut sim = EnergySim::new(&model, mask, EnergyConfig::default()).unwrap();
    let rest = model.rest_pose()[1];
    let (at_rest, settled) = sim.energy(&[rest]).unwrap();
    assert!(settled && at_rest < 1e-6, "{at_rest}");
    let (small, s1) = sim.energy(&[rest + 0.2]).unwrap();
    let (large, s2) = sim.energy(&[rest + 1.2]).unwrap();
    assert!(s1 && s2);
    assert!(
        small > 0.0 && large > 2.0 * small,
        "small {small} J, large {large} J"
    );
    // The same move costs the same every time (the scene is restored to rest).
    assert_eq!(sim.energy(&[rest + 0.2]).unwrap().0, small);
}

#[test]
fn energy_column_is_written_when_asked() {
    let dir = scratch("energy");
    let path = dir.join("e.h5");
    let report = GeneratorBuilder::new(&bundled::panda())
        .dof(&["SHOULDER", "ELBOW"])
        .samples(40)
        .chunk(16)
        .workers(2)
        .energy(Some(EnergyConfig::default()))
        .build()
        .unwrap()
        .run(&path, |_| {})
        .unwrap();
    let d = Dataset::read(&path).unwrap();
    let e = d.energy.as_ref().expect("energy column");
    assert_eq!(e.len() as u64, report.kept);
    assert!(e.iter().all(|&w| w >= 0.0) && e.iter().any(|&w| w > 0.1));
    assert!(
        d.meta
            .energy_definition
            .as_deref()
            .unwrap_or("")
            .contains("tau*omega*dt")
    );
}

#[test]
fn bad_settings_are_errors() {
    let model = bundled::panda();
    let e = GeneratorBuilder::new(&model)
        .dof(&["NOPE"])
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("NOPE"), "{e}");
    assert!(matches!(
        GeneratorBuilder::new(&model).samples(0).build(),
        Err(DataError::Config {
            field: "samples",
            ..
        })
    ));
    assert!(matches!(
        GeneratorBuilder::new(&model).workers(0).build(),
        Err(DataError::Config {
            field: "workers",
            ..
        })
    ));
}

/// A dataset of a URDF robot names the file (absolute) and its SHA-256, so the dataset
/// alone says which robot made it; a bundled robot's names it.
#[test]
fn a_urdf_robot_dataset_records_the_file_and_its_hash() {
    let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../praxis-robot/tests/fixtures/urdf_corpus/package_triple_slash.urdf");
    let model = praxis_robot::RobotModel::from_urdf_file(&urdf).unwrap();
    let path = scratch("urdf-robot").join("d.h5");
    GeneratorBuilder::new(&model)
        .dof(&["j1"])
        .samples(200)
        .build()
        .unwrap()
        .run(&path, |_| {})
        .unwrap();
    let meta = Dataset::read(&path).unwrap().meta;
    assert_eq!(
        std::path::PathBuf::from(&meta.robot),
        std::fs::canonicalize(&urdf).unwrap()
    );
    let hash = praxis_robot::sha256_hex(&std::fs::read(&urdf).unwrap());
    assert_eq!(meta.urdf_sha256.as_deref(), Some(hash.as_str()));
    let path = scratch("bundled-robot").join("d.h5");
    GeneratorBuilder::new(&bundled::panda())
        .dof(&["SHOULDER"])
        .samples(100)
        .build()
        .unwrap()
        .run(&path, |_| {})
        .unwrap();
    let meta = Dataset::read(&path).unwrap().meta;
    assert_eq!((meta.robot.as_str(), meta.urdf_sha256), ("panda", None));
}
