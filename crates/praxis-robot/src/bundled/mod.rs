//! Robots compiled into praxis, so every command works from any folder.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::{CollisionShape, Geometry, Inertial, ModelError, RobotModel, UrdfSource};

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
        package_paths: Vec::new(),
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

/// Mass properties (link, mass kg, centre of mass in the link frame m, principal moments
/// kg·m² along the link axes) of the Panda as panda-gym simulates it: PyBullet 3.2.7 loading
/// `pybullet_data/franka_panda/panda.urdf` without `URDF_USE_INERTIA_FROM_FILE` (panda-gym's
/// call) keeps that file's masses and centres of mass and computes the inertia from the
/// collision meshes; these are the values its `getDynamicsInfo` reports. Links not listed
/// (`panda_link0`, `panda_link8`, `panda_grasptarget`) are massless there.
pub const PANDA_GYM_MASS_PROPERTIES: [(&str, f64, [f64; 3], [f64; 3]); 10] = [
    (
        "panda_link1",
        2.7,
        [0.0, -0.04, -0.05],
        [
            0.022971310389984522,
            0.01776877102229142,
            0.011484087974461593,
        ],
    ),
    (
        "panda_link2",
        2.73,
        [0.0, -0.04, 0.06],
        [
            0.02349085160608955,
            0.011612936175750141,
            0.018228194873754607,
        ],
    ),
    (
        "panda_link3",
        2.04,
        [0.01, 0.01, -0.05],
        [
            0.010920469109455731,
            0.012580504703418519,
            0.011968102730050932,
        ],
    ),
    (
        "panda_link4",
        2.08,
        [-0.03, 0.03, 0.02],
        [
            0.011335035930755783,
            0.012248637158702998,
            0.013056772449709824,
        ],
    ),
    (
        "panda_link5",
        3.0,
        [0.0, 0.04, -0.12],
        [
            0.03567647060576987,
            0.029848038429338662,
            0.012802225427126258,
        ],
    ),
    (
        "panda_link6",
        1.3,
        [0.04, 0.0, 0.0],
        [
            0.003427981781879856,
            0.005116921975647636,
            0.005987757238480443,
        ],
    ),
    (
        "panda_link7",
        0.2,
        [0.0, 0.0, 0.08],
        [
            0.00036160707958990526,
            0.0003621570716527675,
            0.0005921080851494213,
        ],
    ),
    (
        "panda_hand",
        0.81,
        [0.0, 0.0, 0.04],
        [
            0.003719113196189524,
            0.0010161597230577961,
            0.0033883221196255096,
        ],
    ),
    (
        "panda_leftfinger",
        0.1,
        [0.0, 0.01, 0.02],
        [
            4.168136569435522e-05,
            3.8737797717464715e-05,
            1.6935402193251877e-05,
        ],
    ),
    (
        "panda_rightfinger",
        0.1,
        [0.0, -0.01, 0.02],
        [
            4.1681365694358424e-05,
            3.873779771746797e-05,
            1.693540219325834e-05,
        ],
    ),
];

/// The 18 vertices of the convex hull of PyBullet's Panda finger collision mesh
/// (`pybullet_data/franka_panda/meshes/collision/finger.obj`, 96 vertices; the hull by
/// scipy's Qhull), in the left finger's frame (m). PyBullet collides a URDF mesh as the
/// convex hull of its vertices; the right finger's collision is the same mesh turned by π
/// about z (`rpy="0 0 3.14159265359"`): these points with x and y negated.
pub const PANDA_FINGER_HULL: [[f64; 3]; 18] = [
    [0.010360, 0.026403, 0.000155],
    [0.010449, 0.002583, 0.000147],
    [-0.010387, 0.002534, 0.000132],
    [-0.010479, 0.016102, 0.018988],
    [-0.008730, -0.000024, 0.036165],
    [0.010401, 0.025253, 0.019037],
    [0.005840, 0.014274, 0.053803],
    [-0.010401, 0.026309, 0.000167],
    [0.008616, 0.013989, 0.051328],
    [0.010495, 0.015103, 0.018436],
    [0.008693, -0.000133, 0.050166],
    [-0.008623, -0.000057, 0.050953],
    [-0.010389, 0.025220, 0.019188],
    [-0.007778, 0.014218, 0.052366],
    [-0.005481, -0.000091, 0.053725],
    [-0.008841, 0.013918, 0.050589],
    [0.006138, -0.000021, 0.053578],
    [-0.005278, 0.014293, 0.053849],
];

/// The bundled Panda with the mass properties panda-gym's PyBullet gives it
/// ([`PANDA_GYM_MASS_PROPERTIES`]) and its fingers' collision meshes as PyBullet collides
/// them ([`PANDA_FINGER_HULL`], instead of the bundled URDF's boxes), for `PandaReach-v0`
/// and the panda-gym tasks: the kinematics (the same URDF numbers) are [`panda`]'s, the
/// dynamics and the fingers' surfaces panda-gym's.
pub fn panda_gym() -> RobotModel {
    let mut m = panda();
    let listed: Vec<&str> = PANDA_GYM_MASS_PROPERTIES.iter().map(|p| p.0).collect();
    let names: Vec<String> = m.links().iter().map(|l| l.name.clone()).collect();
    for name in names.iter().filter(|n| !listed.contains(&n.as_str())) {
        m.set_inertial(name, None)
            .expect("every link of the bundled Panda exists");
    }
    for (link, mass, com, moments) in PANDA_GYM_MASS_PROPERTIES {
        let inertial = Inertial {
            origin: Isometry3::translation(com[0], com[1], com[2]),
            mass,
            inertia: Matrix3::from_diagonal(&Vector3::from(moments)),
        };
        m.set_inertial(link, Some(inertial))
            .expect("the listed links are the bundled Panda's");
    }
    for (link, sign) in [("panda_leftfinger", 1.0), ("panda_rightfinger", -1.0)] {
        let points = PANDA_FINGER_HULL
            .iter()
            .map(|p| Point3::new(sign * p[0], sign * p[1], p[2]))
            .collect();
        let hull = CollisionShape {
            origin: Isometry3::identity(),
            geometry: Geometry::ConvexHull { points },
        };
        m.set_collisions(link, vec![hull])
            .expect("the fingers are the bundled Panda's");
    }
    m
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
        package_paths: Vec::new(),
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

/// A bundled robot by name, or else the URDF file at that path (no package folders: see
/// [`crate::RobotLoader`]).
pub fn load(spec: &str) -> Result<RobotModel, ModelError> {
    crate::RobotLoader::new().load(spec)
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
