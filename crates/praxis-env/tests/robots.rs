//! The thesis's envs on robots other than the Panda (`robot` and `ee_link` keys): three arms
//! of three makers from the URDF corpus (`tests/fixtures/robots/`, see its README), each
//! with targets in its own workspace that the arm reaches.

mod common;

use nalgebra::Vector3;
use praxis_env::tasks::workspace_box;
use praxis_env::{Env, ResetOptions, make};
use praxis_robot::{DofMask, IkSolverBuilder, IkTarget, RobotModel};

use common::*;

fn fixture(name: &str) -> String {
    format!(
        "{}/tests/fixtures/robots/{name}/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Each arm's targets lie in its workspace box (not Eq 2.4's Panda box) and its own numeric
/// IK, executed as a reset-based position action, reaches them: success in the env.
#[test]
fn a_ur5_an_iiwa_and_an_xarm_reach_targets_in_their_own_workspaces() {
    for (name, ee) in [
        ("ur5", "ee_link"),
        ("iiwa14", "lbr_iiwa_link_7"),
        ("xarm6", "link6"),
    ] {
        let path = fixture(name);
        let robot = format!("robot={path}");
        let ee_key = format!("ee_link={ee}");
        let mut env = make(
            "PandaTargetEnv-v0",
            &pairs(&[robot.as_str(), ee_key.as_str(), "sim=reset-based"]),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut model = RobotModel::from_urdf_file(&path).unwrap();
        model.set_end_effector(ee).unwrap();
        let mask = DofMask::all(&model);
        let n = mask.count();
        assert_eq!(env.action_space().dim(), n, "{name}");
        let (lo, hi) = workspace_box(&model, &mask).unwrap();
        let mut solver = IkSolverBuilder::new(&model)
            .dof_mask(mask.clone())
            .seed(1)
            .build();
        let (mut reached, episodes) = (0, 20);
        for ep in 0..episodes {
            let (obs, _) = env.reset(Some(ep), &ResetOptions::default()).unwrap();
            let t = [obs[2 * n], obs[2 * n + 1], obs[2 * n + 2]];
            for k in 0..3 {
                assert!(
                    t[k] >= lo[k] && t[k] <= hi[k],
                    "{name}: target {t:?} outside {lo:?}..{hi:?}"
                );
            }
            let Ok(s) = solver.solve(&IkTarget::Position(Vector3::from(t))) else {
                continue;
            };
            let step = env.step(&mask.reduce(&s.q)).unwrap();
            if step.info.get_flag("is_success") == Some(true) {
                reached += 1;
            }
        }
        assert!(
            reached >= episodes * 3 / 4,
            "{name}: reached {reached} of {episodes} targets"
        );
    }
}

/// The workspace is the robot's own: a UR5 reaches farther than Eq 2.4's box, and a bad
/// robot or end-effector link is a config error naming the key.
#[test]
fn the_workspace_is_the_robots_and_bad_keys_are_named() {
    let model = RobotModel::from_urdf_file(fixture("ur5")).unwrap();
    let (lo, hi) = workspace_box(&model, &DofMask::all(&model)).unwrap();
    assert!(hi[0] > 0.7 && lo[0] < -0.7 && hi[2] > 0.7, "{lo:?} {hi:?}");
    let ur5 = format!("robot={}", fixture("ur5"));
    let Err(e) = make(
        "PandaTargetEnv-v0",
        &pairs(&[ur5.as_str(), "ee_link=no_such_link"]),
    ) else {
        panic!("a missing link was accepted");
    };
    let e = e.to_string();
    assert!(e.contains("ee_link") && e.contains("no_such_link"), "{e}");
    let Err(e) = make("PandaTargetEnv-v0", &pairs(&["robot=/no/such/arm.urdf"])) else {
        panic!("a missing URDF was accepted");
    };
    let e = e.to_string();
    assert!(e.contains("robot") && e.contains("arm.urdf"), "{e}");
}
