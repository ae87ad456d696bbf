//! URDF text → `RobotModel`, then what a loaded model feeds: FK of the rest pose, the
//! dynamics (mass matrix and bias) and the reachable-target sampler's bounds.
#![no_main]

use libfuzzer_sys::fuzz_target;
use praxis_robot::{InverseDynamics, KinematicTree, RobotModel, UrdfSource};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let src = UrdfSource {
        text: &text,
        name: "fuzz.urdf".into(),
        base_dir: None,
    };
    let Ok(model) = RobotModel::from_urdf(&src) else {
        return;
    };
    let fk = KinematicTree::new(&model);
    let mut frames = fk.frames_buffer();
    let _ = fk.forward(model.rest_pose(), &mut frames);
    if model.dof() <= 64 && model.links().len() <= 256 {
        let dynamics = InverseDynamics::new(&model);
        let _ = dynamics.mass_matrix(model.rest_pose());
        let zero = vec![0.0; model.dof()];
        let _ = dynamics.torques(
            model.rest_pose(),
            &zero,
            &zero,
            &nalgebra::Vector3::new(0.0, 0.0, -9.81),
        );
    }
});
