//! [`WorldRobot`]: a joint-space robot placed in an [`super::ObjectWorld`], with its links'
//! collision shapes (the URDF's: primitives, and meshes as convex hulls as PyBullet uses
//! them), its links' surfaces, and the links whose contacts are compliant (PyBullet's
//! `contactStiffness`/`contactDamping`, which panda-gym's Panda sets on its fingers).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use parry3d::shape::SharedShape;
use praxis_robot::collision::parry_shape;
use praxis_robot::{LinkId, RobotModel};

use super::object::Material;
use crate::{ArticulatedRobot, SimError};

/// One collision shape of a link, placed in the link frame.
#[derive(Debug, Clone)]
pub(crate) struct LinkCollider {
    pub(crate) link: LinkId,
    pub(crate) shape: SharedShape,
    pub(crate) local: Isometry3<f64>,
    /// A sphere around the shape (centre in the link frame, radius): the broad phase's
    /// first, cheap test.
    pub(crate) sphere: (Vector3<f64>, f64),
    /// Bullet's collision margin of the shape (m): the surface lies this far outside it
    /// (a convex hull's; a primitive's margin is inside its surface, so 0 here).
    pub(crate) margin: f64,
}

/// Bullet's collision margin of a URDF mesh's convex hull (m): PyBullet's URDF importer
/// sets `gUrdfDefaultCollisionMargin` = 0.001 on every mesh shape it builds.
pub const CONVEX_HULL_MARGIN: f64 = 0.001;

/// A robot on its joint coordinates, its base placed in the world.
#[derive(Debug, Clone)]
pub struct WorldRobot {
    pub(crate) arm: ArticulatedRobot,
    pub(crate) base: Isometry3<f64>,
    pub(crate) colliders: Vec<LinkCollider>,
    /// Per link.
    pub(crate) materials: Vec<Material>,
    /// Per link: contact stiffness (N/m) and damping (N·s/m), where compliant.
    pub(crate) compliance: Vec<Option<(f64, f64)>>,
    link_names: Vec<String>,
    robot_name: String,
}

impl WorldRobot {
    /// `arm` (built from `model`) with its base at `base_position` (panda-gym's Panda:
    /// (−0.6, 0, 0)), unrotated; every link with PyBullet's default surface.
    pub fn new(
        arm: ArticulatedRobot,
        model: &RobotModel,
        base_position: Vector3<f64>,
    ) -> Result<WorldRobot, SimError> {
        if let Some((index, &value)) = base_position
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(SimError::NotFinite {
                what: "robot base position",
                index,
                value,
            });
        }
        let mut colliders = Vec::new();
        for link in model.links() {
            for c in &link.collisions {
                let (shape, offset) =
                    parry_shape(&c.geometry).ok_or_else(|| SimError::Unsupported {
                        robot: model.name().to_string(),
                        what: format!("a degenerate collision shape of link '{}'", link.name),
                    })?;
                let local = c.origin * offset;
                let ball = shape.compute_local_bounding_sphere();
                let centre = ball.center();
                let centre = local.transform_point(&nalgebra::Point3::new(
                    centre.x as f64,
                    centre.y as f64,
                    centre.z as f64,
                ));
                let margin = match c.geometry {
                    praxis_robot::Geometry::ConvexHull { .. } => CONVEX_HULL_MARGIN,
                    _ => 0.0,
                };
                colliders.push(LinkCollider {
                    link: model.link_id(&link.name)?,
                    shape,
                    local,
                    sphere: (centre.coords, ball.radius() as f64 + margin),
                    margin,
                });
            }
        }
        let n = model.links().len();
        Ok(WorldRobot {
            arm,
            base: Isometry3::from_parts(
                Translation3::from(base_position),
                UnitQuaternion::identity(),
            ),
            colliders,
            materials: vec![Material::default(); n],
            compliance: vec![None; n],
            link_names: model.links().iter().map(|l| l.name.clone()).collect(),
            robot_name: model.name().to_string(),
        })
    }

    fn link(&self, name: &str) -> Result<usize, SimError> {
        self.link_names
            .iter()
            .position(|l| l == name)
            .ok_or_else(|| SimError::Unsupported {
                robot: self.robot_name.clone(),
                what: format!("no link named '{name}'"),
            })
    }

    /// Set link `name`'s surface (PyBullet's `changeDynamics` on that link).
    pub fn link_material(mut self, name: &str, material: Material) -> Result<Self, SimError> {
        let i = self.link(name)?;
        self.materials[i] = material;
        Ok(self)
    }

    /// Make link `name`'s contacts compliant: an implicit spring–damper of `stiffness`
    /// (N/m) and `damping` (N·s/m) instead of a rigid contact.
    pub fn link_compliance(
        mut self,
        name: &str,
        stiffness: f64,
        damping: f64,
    ) -> Result<Self, SimError> {
        let i = self.link(name)?;
        for (field, value) in [("stiffness", stiffness), ("damping", damping)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SimError::InvalidParameter {
                    field,
                    value,
                    why: "must be positive",
                });
            }
        }
        self.compliance[i] = Some((stiffness, damping));
        Ok(self)
    }

    /// The robot.
    pub fn arm(&self) -> &ArticulatedRobot {
        &self.arm
    }
    /// The robot, to place it or change its settings.
    pub fn arm_mut(&mut self) -> &mut ArticulatedRobot {
        &mut self.arm
    }
    /// The base's pose in the world.
    pub fn base(&self) -> &Isometry3<f64> {
        &self.base
    }
}
