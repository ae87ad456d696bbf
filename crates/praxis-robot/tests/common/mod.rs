//! Helpers shared by praxis-robot's test binaries.
#![allow(dead_code)] // each test binary uses some of the helpers

use std::path::PathBuf;

use praxis_robot::{DofMask, ModelError, RobotModel, UrdfSource};
use rand_chacha::ChaCha8Rng;

pub fn random_pose(model: &RobotModel, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut q = model.rest_pose().to_vec();
    DofMask::all(model).sample(model, rng, &mut q);
    q
}

pub fn from_str(text: &str) -> Result<RobotModel, ModelError> {
    RobotModel::from_urdf(&UrdfSource {
        text,
        name: "test.urdf".into(),
        base_dir: None,
        package_paths: Vec::new(),
    })
}

/// [`from_str`]'s source, for the loaders that also return warnings.
pub fn source(text: &str) -> UrdfSource<'_> {
    UrdfSource {
        text,
        name: "test.urdf".into(),
        base_dir: None,
        package_paths: Vec::new(),
    }
}

pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("praxis-robot-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn error_of(text: &str) -> ModelError {
    match from_str(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

// ---------------------------------------------------------------------------------------
// URDF loading and errors

pub const TWO_LINK: &str = r#"<robot name="two">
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

pub const MESH_URDF: &str = r#"<robot name="m">
  <link name="base"><collision><geometry><mesh filename="MESH" scale="2 2 2"/></geometry></collision></link>
</robot>"#;
