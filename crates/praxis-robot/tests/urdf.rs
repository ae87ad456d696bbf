//! URDF loading: joint types, limits and mimic, validation errors with their lines, meshes and packages, mutated files, the corpus PyBullet loads.

mod common;

use std::path::Path;

use nalgebra::{Point3, Vector3};
use praxis_robot::{
    CollisionChecker, Geometry, JointKind, KinematicTree, LookupError, ModelError, RobotLoader,
    RobotModel, bundled,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use common::*;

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
    // A lower bound above the upper one is Bullet's "no limit": loaded unlimited.
    let text = TWO_LINK.replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
    let (model, warnings) = RobotModel::from_urdf_with_warnings(&source(&text)).unwrap();
    assert!(
        model
            .joints()
            .iter()
            .any(|j| j.limits.is_some_and(|l| !l.is_bounded()))
    );
    assert!(
        warnings.iter().any(|w| w.message.contains("unlimited")),
        "{warnings:?}"
    );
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
fn mimics_of_missing_joints_load_and_zero_axes_are_refused() {
    // A mimic of a joint the URDF lacks loads (PyBullet reads no mimic), with a warning;
    // one of itself stays an error.
    let text = TWO_LINK.replace(r#"<mimic joint="slide""#, r#"<mimic joint="nope""#);
    let (model, warnings) = RobotModel::from_urdf_with_warnings(&source(&text)).unwrap();
    assert!(model.joints().iter().all(|j| j.mimic.is_none()));
    assert!(
        warnings.iter().any(|w| w.message.contains("'nope'")),
        "{warnings:?}"
    );
    let text = TWO_LINK.replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    assert!(matches!(error_of(&text), ModelError::ZeroAxis { .. }));
}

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

/// A package outside the URDF's folder tree is found through the loader's package folders
/// only: the library reads no environment variable, and a loader without the folder fails
/// naming every path it tried.
#[test]
fn package_folders_are_a_loader_option() {
    let root = temp_dir("loader");
    let (robots, packages) = (root.join("robots"), root.join("ws/src"));
    std::fs::create_dir_all(&robots).unwrap();
    std::fs::create_dir_all(packages.join("mypkg/meshes")).unwrap();
    let cube: String = (0..8)
        .map(|i| format!("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1))
        .collect();
    std::fs::write(packages.join("mypkg/meshes/cube.obj"), cube).unwrap();
    let urdf = robots.join("r.urdf");
    std::fs::write(
        &urdf,
        MESH_URDF.replace("MESH", "package://mypkg/meshes/cube.obj"),
    )
    .unwrap();
    let spec = urdf.to_str().unwrap();
    match RobotLoader::new().load(spec).unwrap_err() {
        ModelError::MissingMesh { tried, .. } => {
            assert!(!tried.iter().any(|p| p.starts_with(&packages)), "{tried:?}")
        }
        other => panic!("{other:?}"),
    }
    let loader = RobotLoader::new().with_package_paths([packages.clone()]);
    let m = loader.load(spec).unwrap();
    assert!(matches!(
        m.links()[0].collisions[0].geometry,
        Geometry::ConvexHull { .. }
    ));
    // The file's hash names the model whichever loader found its meshes.
    assert_eq!(
        m.source().sha256(),
        RobotLoader::new()
            .with_path_list(Some(packages.as_os_str()))
            .load(spec)
            .unwrap()
            .source()
            .sha256()
    );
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

/// The URDF corpus (`tests/fixtures/urdf_corpus/`): what PyBullet loads, praxis loads with
/// a warning naming file, line and element; what praxis cannot model is refused naming
/// them too.
#[test]
fn urdf_corpus_loads_what_pybullet_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/urdf_corpus");
    // (file, the warning's line, a phrase of it, the DoFs loaded); no warning: line 0.
    let loads: [(&str, usize, &str, usize); 22] = [
        ("declaration_not_first.urdf", 4, "XML declaration", 1),
        ("trailing_nul.urdf", 15, "NUL", 1),
        ("commas_in_xyz.urdf", 11, "commas", 1),
        (
            "four_element_rpy.urdf",
            11,
            "4 numbers, the first three used",
            1,
        ),
        ("duplicate_axis.urdf", 13, "second <axis>", 1),
        (
            "plane_collision.urdf",
            3,
            "plane collision geometry dropped",
            1,
        ),
        (
            "mirrored_visual_mesh.urdf",
            6,
            "negative (mirrored) mesh scale",
            1,
        ),
        (
            "texture_without_filename.urdf",
            6,
            "<texture> without a file name",
            1,
        ),
        (
            "limit_without_velocity.urdf",
            13,
            "without effort or velocity",
            1,
        ),
        ("package_triple_slash.urdf", 0, "", 1),
        ("collada_mesh.urdf", 0, "", 1),
        // The 18 files of the PyBullet corpus praxis refused (docs/robot.md).
        ("mirrored_collision_mesh.urdf", 0, "", 1),
        (
            "tiny_negative_inertia.urdf",
            2,
            "ixx = -5.4e-20: within 1e-12 of zero, read as 0",
            1,
        ),
        (
            "trailing_dot_number.urdf",
            13,
            "lower=\"-1.57.\" read as \"-1.57\"",
            1,
        ),
        (
            "xacro_substitution.urdf",
            11,
            "unexpanded xacro substitution",
            1,
        ),
        (
            "verbose_in_collision.urdf",
            3,
            "praxis does not read <verbose> here",
            1,
        ),
        (
            "capsule_in_collision_checking.urdf",
            4,
            "lacks the attribute 'radius': praxis does not read <capsule> here",
            1,
        ),
        (
            "unknown_mimic.urdf",
            8,
            "a mimic of 'index_q1', which the URDF lacks",
            1,
        ),
        (
            "lower_above_upper.urdf",
            8,
            "unlimited, as Bullet reads it",
            1,
        ),
        ("spherical_joint.urdf", 8, "a spherical joint", 0),
        ("floating_joint.urdf", 8, "a floating joint", 0),
        ("planar_joint.urdf", 8, "a planar joint", 0),
    ];
    for (file, line, phrase, dof) in loads {
        let path = dir.join(file);
        let (model, warnings) = RobotModel::from_urdf_file_with_warnings(&path)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(model.dof(), dof, "{file}");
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
    // What the repairs read: PyBullet's numbers (checked against pybullet 3.2.7).
    let limits = |file: &str| {
        let (m, _) = RobotModel::from_urdf_file_with_warnings(dir.join(file)).unwrap();
        m.joints()
            .iter()
            .find_map(|j| j.limits)
            .map(|l| (l.lower, l.upper))
    };
    assert_eq!(limits("trailing_dot_number.urdf"), Some((-1.57, 1.0)));
    assert_eq!(
        limits("lower_above_upper.urdf"),
        Some((f64::NEG_INFINITY, f64::INFINITY))
    );
    let (xacro, _) =
        RobotModel::from_urdf_file_with_warnings(dir.join("xacro_substitution.urdf")).unwrap();
    let j = &xacro.joints()[0];
    assert!(j.origin.rotation.angle() < 1e-12, "identity, as PyBullet");
    let (mirrored, _) =
        RobotModel::from_urdf_file_with_warnings(dir.join("mirrored_collision_mesh.urdf")).unwrap();
    let praxis_robot::Geometry::ConvexHull { points } = &mirrored.links()[0].collisions[0].geometry
    else {
        panic!("not a hull");
    };
    let z = points.iter().map(|p| p.z.abs()).fold(0.0, f64::max);
    let x = points.iter().map(|p| p.x).fold(f64::MIN, f64::max);
    assert!(
        (z - 0.025).abs() < 1e-12 && (x - 0.05).abs() < 1e-12,
        "{z} {x}"
    );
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
        (
            "negative_inertia.urdf",
            2,
            "link 'base'",
            "diagonal inertia must not be negative",
        ),
        ("zero_mesh_scale.urdf", 2, "link 'base'", "must not be zero"),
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
