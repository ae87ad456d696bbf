//! Robots compiled into praxis, so every command works from any folder.

use crate::{ModelError, RobotModel, UrdfSource};

/// The bundled Panda URDF text (see the comment at its top for where each number comes from).
pub const PANDA_URDF: &str = include_str!("panda.urdf");

/// The bundled pitcher URDF text (the humanoid upper body of the pitching game, seed 000).
pub const PITCHER_URDF: &str = include_str!("pitcher.urdf");

/// Names of the bundled robots, as the CLI accepts them.
pub const NAMES: &[&str] = &["panda", "pitcher"];

/// The pitcher's wind-up pose: waist straight, arm behind the head (shoulder −120°), elbow
/// straight.
pub const PITCHER_REST: [f64; 3] = [0.0, -2.0944, 0.0];

/// The thesis's names of the Panda's nine DoF (seed 001, Fig 2.2), in joint-vector order.
pub const PANDA_ALIASES: [(&str, &str); 9] = [
    ("panda_joint1", "SHOULDER_ROT"),
    ("panda_joint2", "SHOULDER"),
    ("panda_joint3", "ELBOW_START_ROT"),
    ("panda_joint4", "ELBOW"),
    ("panda_joint5", "ELBOW_END_ROT"),
    ("panda_joint6", "WRIST"),
    ("panda_joint7", "WRIST_ROT"),
    ("panda_finger_joint1", "FINGER1"),
    ("panda_finger_joint2", "FINGER2"),
];

/// The thesis's names of the Panda's seven arm joints (the DoFs its experiments enable; the
/// fingers excluded), in joint-vector order.
pub const PANDA_ARM: [&str; 7] = [
    "SHOULDER_ROT",
    "SHOULDER",
    "ELBOW_START_ROT",
    "ELBOW",
    "ELBOW_END_ROT",
    "WRIST",
    "WRIST_ROT",
];

/// The Panda's rest pose: Franka's "ready" posture (0, −π/4, 0, −3π/4, 0, π/2, π/4) with the
/// gripper open (0.04 m per finger).
pub const PANDA_REST: [f64; 9] = [
    0.0,
    -std::f64::consts::FRAC_PI_4,
    0.0,
    -3.0 * std::f64::consts::FRAC_PI_4,
    0.0,
    std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_4,
    0.04,
    0.04,
];

/// Link pairs of the Panda that touch by construction and are never reported as collisions
/// (parent–child pairs are always allowed).
pub const PANDA_ALLOWED_CONTACTS: [(&str, &str); 3] = [
    // The wrist flange (link7) carries the hand through the massless link8 frame.
    ("panda_link7", "panda_hand"),
    // Closed fingers touch each other.
    ("panda_leftfinger", "panda_rightfinger"),
    // The fingers' roots sit on the flange side of the hand, next to link7's capsule.
    ("panda_link7", "panda_leftfinger"),
];

/// The Franka Emika Panda: 9 actuated DoF (7 arm joints, 2 fingers), end effector
/// `panda_grasptarget` (between the fingertips), aliases from the thesis.
pub fn panda() -> RobotModel {
    build_panda().expect("the bundled Panda URDF is valid (checked by the crate's tests)")
}

fn build_panda() -> Result<RobotModel, Box<dyn std::error::Error>> {
    let mut m = RobotModel::from_urdf(&UrdfSource {
        text: PANDA_URDF,
        name: "<bundled panda>".into(),
        base_dir: None,
    })?;
    for (joint, alias) in PANDA_ALIASES {
        m.set_alias(joint, alias)?;
    }
    for (a, b) in PANDA_ALLOWED_CONTACTS {
        m.allow_contact(a, b)?;
    }
    m.set_rest_pose(&PANDA_REST)?;
    m.set_end_effector("panda_grasptarget")?;
    m.source = crate::ModelSource::Bundled("panda".into());
    Ok(m)
}

/// The pitcher of the pitching game (seed 000): waist yaw, shoulder and elbow pitch of the
/// right arm; end effector `pitcher_ball_seat` (the centre of the held ball). See the comment
/// at the top of `pitcher.urdf` for its dimensions and the meaning of each joint.
pub fn pitcher() -> RobotModel {
    build_pitcher().expect("the bundled pitcher URDF is valid (checked by the crate's tests)")
}

fn build_pitcher() -> Result<RobotModel, Box<dyn std::error::Error>> {
    let mut m = RobotModel::from_urdf(&UrdfSource {
        text: PITCHER_URDF,
        name: "<bundled pitcher>".into(),
        base_dir: None,
    })?;
    for (joint, alias) in [
        ("pitcher_waist", "WAIST"),
        ("pitcher_shoulder", "SHOULDER"),
        ("pitcher_elbow", "ELBOW"),
    ] {
        m.set_alias(joint, alias)?;
    }
    m.set_rest_pose(&PITCHER_REST)?;
    m.set_end_effector("pitcher_ball_seat")?;
    m.source = crate::ModelSource::Bundled("pitcher".into());
    Ok(m)
}

/// A bundled robot by name (`panda`, `pitcher`), or `None`.
pub fn by_name(name: &str) -> Option<RobotModel> {
    match name.to_ascii_lowercase().as_str() {
        "panda" => Some(panda()),
        "pitcher" => Some(pitcher()),
        _ => None,
    }
}

/// A bundled robot by name, or else the URDF file at that path.
pub fn load(spec: &str) -> Result<RobotModel, ModelError> {
    Ok(load_with_warnings(spec)?.0)
}

/// [`load`], with the URDF faults repaired or skipped as PyBullet does (none for a bundled
/// robot).
pub fn load_with_warnings(
    spec: &str,
) -> Result<(RobotModel, Vec<crate::urdf::UrdfWarning>), ModelError> {
    if let Some(m) = by_name(spec) {
        return Ok((m, Vec::new()));
    }
    let path = std::path::Path::new(spec);
    if !path.exists() {
        return Err(ModelError::UnknownRobot {
            spec: spec.to_owned(),
            known: NAMES.join(", "),
        });
    }
    RobotModel::from_urdf_file_with_warnings(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_panda_builds() {
        build_panda().unwrap();
    }

    #[test]
    fn bundled_pitcher_builds() {
        let m = build_pitcher().unwrap();
        assert_eq!(m.dof(), 3);
    }
}
