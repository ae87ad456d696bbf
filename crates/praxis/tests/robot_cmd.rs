//! The `robot` commands and URDF loading through the CLI: output, exit codes, errors that
//! name file, line and value.

mod common;

use std::process::Command;

use common::*;

#[test]
fn robot_show_panda() {
    let o = praxis(&["robot", "show", "panda"]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
}

#[test]
fn robot_fk_rest_pose() {
    let o = praxis(&["robot", "fk", "--joints", "rest", "--pose"]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
}

#[test]
fn robot_fk_with_dof_subset_and_link() {
    let o = praxis(&[
        "robot",
        "fk",
        "--dof",
        "SHOULDER,ELBOW",
        "--joints",
        "0.3,-1.2",
        "--link",
        "panda_hand",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
    // The joints separated by spaces, as a user may type them: the same.
    let spaced = praxis(&[
        "robot",
        "fk",
        "--dof",
        "SHOULDER",
        "ELBOW",
        "--joints",
        "0.3,-1.2",
        "--link",
        "panda_hand",
    ]);
    assert!(spaced.status.success(), "{}", stderr(&spaced));
    assert_eq!(stdout(&spaced), stdout(&o));
}

/// The batch form reproduces PyBullet's grasp-target positions from the FK fixture.
#[test]
fn robot_fk_batch_csv_matches_pybullet() {
    let fixture = include_str!("../../praxis-robot/tests/fixtures/panda_fk_pybullet.csv");
    let mut csv = String::from("q1,q2,q3,q4,q5,q6,q7,q8,q9\n");
    let mut expected = Vec::new();
    for line in fixture.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        csv.push_str(&v[..9].join(","));
        csv.push('\n');
        expected.push([v[16], v[17], v[18]].map(|s| s.parse::<f64>().unwrap()));
    }
    let path = temp_file("joints.csv", &csv);
    let o = praxis(&["robot", "fk", "--input", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), expected.len());
    for (row, e) in rows.iter().zip(&expected) {
        let p: Vec<f64> = row.split(',').map(|s| s.parse().unwrap()).collect();
        for k in 0..3 {
            assert!((p[k] - e[k]).abs() < 1e-6, "{row} vs {e:?}");
        }
    }
}

/// `--robot FILE.urdf` loads a robot from disk; the bundled Panda's URDF written to a file
/// gives the same FK as the bundled robot.
#[test]
fn robot_fk_batch_with_a_urdf_file() {
    let urdf = include_str!("../../praxis-robot/src/bundled/panda.urdf");
    let path = temp_file("panda_copy.urdf", urdf);
    let rows = "0,0,0,0,0,0,0,0,0\n0.1,-0.5,0.2,-2.0,0.3,1.9,-0.4,0.01,0.02\n";
    let csv = temp_file("two.csv", rows);
    let from_file = praxis(&[
        "robot",
        "fk",
        "--robot",
        path.to_str().unwrap(),
        "--input",
        csv.to_str().unwrap(),
        "--link",
        "panda_hand",
    ]);
    assert!(from_file.status.success(), "{}", stderr(&from_file));
    let bundled = praxis(&[
        "robot",
        "fk",
        "--input",
        csv.to_str().unwrap(),
        "--link",
        "panda_hand",
    ]);
    assert_eq!(stdout(&from_file), stdout(&bundled));
    assert_eq!(stdout(&bundled).lines().count(), 2);
}

#[test]
fn robot_fk_batch_reports_file_and_line_of_a_bad_row() {
    let path = temp_file("bad.csv", "0,0,0,0,0,0,0,0,0\n0,0,0,abc,0,0,0,0,0\n");
    let o = praxis(&["robot", "fk", "--input", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("bad.csv:2"), "{err}");
    assert!(err.contains("'abc' is not a finite number"), "{err}");
    assert!(err.contains("panda_joint4"), "{err}");
}

#[test]
fn robot_fk_rejects_wrong_count_and_nan() {
    let o = praxis(&["robot", "fk", "--joints", "0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected 9 joint values"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&["robot", "fk", "--joints", "0,0,0,NaN,0,0,0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not finite"), "{}", stderr(&o));
    let o = praxis(&["robot", "fk", "--joints", "rest", "--link", "panda_nose"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("unknown link 'panda_nose'"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn robot_ik_solution_reaches_the_target() {
    let o = praxis(&["robot", "ik", "--target", "0.4", "-0.2", "0.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("converged"), "{out}");
    let joints = out
        .lines()
        .find_map(|l| l.strip_prefix("joints: "))
        .unwrap();
    let fk = praxis(&["robot", "fk", "--joints", joints]);
    let p: Vec<f64> = stdout(&fk)
        .trim()
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    let d = ((p[0] - 0.4).powi(2) + (p[1] + 0.2).powi(2) + (p[2] - 0.3).powi(2)).sqrt();
    assert!(d < 2e-4, "{p:?}");
}

#[test]
fn robot_ik_unreachable_target_exits_1() {
    let o = praxis(&["robot", "ik", "--target", "2", "0", "0", "--restarts", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("did not converge"), "{}", stderr(&o));
}

#[test]
fn robot_check_free_and_colliding() {
    let o = praxis(&["robot", "check", "--joints", "rest"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o), "free\n");
    let o = praxis(&["robot", "check", "--joints", "0,0,0,-3.0,0,0,0,0.04,0.04"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stdout(&o).contains("self-collision: panda_link3 / panda_hand"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn malformed_urdf_file_is_a_clear_error() {
    let path = temp_file(
        "broken.urdf",
        "<robot name=\"b\"><link name=\"a\">\n</robot>",
    );
    let o = praxis(&["robot", "show", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("broken.urdf") && err.contains("malformed URDF"),
        "{err}"
    );
    let o = praxis(&["robot", "show", "no_such_robot"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown robot 'no_such_robot'"));
}

#[test]
fn robot_show_of_a_urdf_file_with_mimic() {
    let path = temp_file(
        "gripper.urdf",
        r#"<robot name="gripper"><link name="palm"/><link name="l"/><link name="r"/>
        <joint name="left" type="prismatic"><parent link="palm"/><child link="l"/><axis xyz="0 1 0"/>
          <limit lower="0" upper="0.04" velocity="0.1" effort="20"/></joint>
        <joint name="right" type="prismatic"><parent link="palm"/><child link="r"/><axis xyz="0 -1 0"/>
          <limit lower="0" upper="0.04" velocity="0.1" effort="20"/><mimic joint="left"/></joint></robot>"#,
    );
    let o = praxis(&["robot", "show", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o).replace(path.to_str().unwrap(), "FILE");
    insta::assert_snapshot!(out);
}

#[test]
fn robot_demo_tours_the_robot_layer() {
    // (Bare `praxis` runs the pitching experiment, too long for a test; its pieces are
    // tested by pitch_train_test_eval_report.)
    let o = praxis(&["robot", "demo"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("rest pose collision check: free"), "{out}");
    assert!(out.contains("1000/1000 solved"), "{out}");
    let o = praxis(&["robot", "demo", "--targets", "50", "--seed", "3"]);
    assert!(stdout(&o).contains("50/50 solved"), "{}", stdout(&o));
}

#[test]
fn robot_help() {
    let o = praxis(&["robot", "--help"]);
    assert!(o.status.success());
    insta::assert_snapshot!(stdout(&o));
}

/// A URDF inside a ROS-style package (`pkg/urdf/robot.urdf` with `package://pkg/meshes/…`)
/// loads when named relative to the working directory, as when named by an absolute path.
#[test]
fn package_meshes_resolve_from_a_relative_urdf_path() {
    let dir = std::env::temp_dir().join(format!("praxis-cli-relative-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("pkg/urdf")).unwrap();
    std::fs::create_dir_all(dir.join("pkg/meshes")).unwrap();
    let cube: String = (0..8)
        .map(|i| format!("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1))
        .collect();
    std::fs::write(dir.join("pkg/meshes/cube.obj"), cube).unwrap();
    std::fs::write(
        dir.join("pkg/urdf/robot.urdf"),
        r#"<robot name="m">
  <link name="base"><collision><geometry><mesh filename="package://pkg/meshes/cube.obj"/></geometry></collision></link>
</robot>"#,
    )
    .unwrap();
    for (cwd, path) in [
        (dir.join("pkg/urdf"), "robot.urdf".to_owned()),
        (dir.clone(), "pkg/urdf/robot.urdf".to_owned()),
        (
            dir.clone(),
            dir.join("pkg/urdf/robot.urdf").display().to_string(),
        ),
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_praxis"))
            .args(["robot", "show", &path])
            .current_dir(&cwd)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{path} from {}: {}",
            cwd.display(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

/// A URDF fault PyBullet tolerates loads with a warning on stderr naming file, line and
/// element; a broken model is exit 2 naming them.
#[test]
fn urdf_faults_warn_or_refuse_naming_the_line() {
    let corpus = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../praxis-robot/tests/fixtures/urdf_corpus"
    );
    let o = praxis(&["robot", "show", &format!("{corpus}/commas_in_xyz.urdf")]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("commas_in_xyz.urdf:11: <origin> in joint 'j1'")
            && stderr(&o).starts_with("warning: "),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("actuated DoF: 1"), "{}", stdout(&o));
    // A spherical joint loads as fixed, said once; a real negative inertia is refused.
    let o = praxis(&["robot", "show", &format!("{corpus}/spherical_joint.urdf")]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o)
            .matches("spherical_joint.urdf:8: joint 'j1'")
            .count(),
        1,
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("actuated DoF: 0"), "{}", stdout(&o));
    let o = praxis(&["robot", "show", &format!("{corpus}/negative_inertia.urdf")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("negative_inertia.urdf:2: link 'base'"),
        "{}",
        stderr(&o)
    );
}

/// `package://` meshes outside the URDF's folder tree are found through `--package-path`
/// or `PRAXIS_PACKAGE_PATH`; without them the error lists every path tried.
#[test]
fn package_path_flag_and_variable_find_meshes_elsewhere() {
    let root = std::env::temp_dir().join(format!("praxis-cli-pkgpath-{}", std::process::id()));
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
        r#"<robot name="r"><link name="base"><collision><geometry><mesh filename="package://mypkg/meshes/cube.obj"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    let urdf = urdf.to_str().unwrap();
    let o = praxis(&["robot", "show", urdf]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("looked for"), "{}", stderr(&o));
    let o = praxis(&[
        "--package-path",
        packages.to_str().unwrap(),
        "robot",
        "show",
        urdf,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = Command::new(env!("CARGO_BIN_EXE_praxis"))
        .args(["robot", "show", urdf])
        .env("PRAXIS_PACKAGE_PATH", &packages)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
}
