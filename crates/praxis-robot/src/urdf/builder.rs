//! The URDF tree (as `urdf-rs` reads it) turned into a [`RobotModel`]: links, joints,
//! inertials and collision shapes, each value checked (finite, positive, a known mesh)
//! with the offending element and its line named.

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Point3, Unit, Vector3};

use super::{
    UrdfSource, UrdfWarning, load_mesh_vertices, locate, pose_to_isometry, resolve_mesh_path,
};
use crate::error::{ModelError, SourceLocation};
use crate::model::{
    CollisionShape, Geometry, Inertial, Joint, JointKind, JointLimits, Link, Mimic, RobotModel,
};
use crate::{JointId, LinkId};

pub(super) struct Builder<'s, 'a> {
    pub(super) src: &'s UrdfSource<'a>,
    /// The text as given (before the repairs), whose hash identifies the model.
    pub(super) original: &'s str,
    /// What the model loads in a form of its own, as PyBullet loads it (see `lenient`).
    pub(super) warnings: std::cell::RefCell<Vec<UrdfWarning>>,
}

/// How far below zero a diagonal inertia may lie and still be read as 0 (kg·m²): numerical
/// noise of an exporter (iCub's `ixx = -5.4e-20`), not a wrong model.
pub const INERTIA_TOLERANCE: f64 = 1e-12;

impl Builder<'_, '_> {
    fn warn(&self, at: SourceLocation, message: String) {
        self.warnings.borrow_mut().push(UrdfWarning { at, message });
    }

    fn at(&self, kind: &str, name: &str) -> SourceLocation {
        SourceLocation {
            source: self.src.name.clone(),
            element: format!("{kind} '{name}'"),
            line: locate(self.src.text, kind, name),
        }
    }

    pub(super) fn build(&self, robot: &urdf_rs::Robot) -> Result<RobotModel, ModelError> {
        if robot.links.is_empty() {
            return Err(ModelError::NoLinks {
                source_name: self.src.name.clone(),
            });
        }
        // Name → URDF index, rejecting duplicates.
        let mut link_index = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(ModelError::DuplicateName {
                    at: self.at("link", &l.name),
                });
            }
        }
        let mut joint_names = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if joint_names.insert(j.name.as_str(), i).is_some() {
                return Err(ModelError::DuplicateName {
                    at: self.at("joint", &j.name),
                });
            }
        }
        // Tree structure: parent joint of each link.
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (ji, j) in robot.joints.iter().enumerate() {
            let parent =
                *link_index
                    .get(j.parent.link.as_str())
                    .ok_or_else(|| ModelError::UnknownLink {
                        at: self.at("joint", &j.name),
                        role: "parent",
                        link: j.parent.link.clone(),
                    })?;
            let child =
                *link_index
                    .get(j.child.link.as_str())
                    .ok_or_else(|| ModelError::UnknownLink {
                        at: self.at("joint", &j.name),
                        role: "child",
                        link: j.child.link.clone(),
                    })?;
            if parent == child {
                return Err(ModelError::KinematicLoop {
                    at: self.at("joint", &j.name),
                    link: j.child.link.clone(),
                    why: "is its own parent".into(),
                });
            }
            if let Some(other) = parent_joint[child] {
                return Err(ModelError::KinematicLoop {
                    at: self.at("joint", &j.name),
                    link: j.child.link.clone(),
                    why: format!(
                        "is already the child of joint '{}'",
                        robot.joints[other].name
                    ),
                });
            }
            parent_joint[child] = Some(ji);
            children[parent].push(ji);
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        if roots.is_empty() {
            let j = &robot.joints[0];
            return Err(ModelError::KinematicLoop {
                at: self.at("joint", &j.name),
                link: j.child.link.clone(),
                why: "lies on a cycle: every link has a parent".into(),
            });
        }
        if roots.len() > 1 {
            return Err(ModelError::MultipleRoots {
                source_name: self.src.name.clone(),
                roots: roots.iter().map(|&l| robot.links[l].name.clone()).collect(),
            });
        }
        // Depth-first order from the root, so parents precede children.
        let mut link_order = Vec::with_capacity(robot.links.len());
        let mut joint_order = Vec::with_capacity(robot.joints.len());
        let mut stack = vec![roots[0]];
        while let Some(l) = stack.pop() {
            link_order.push(l);
            for &ji in children[l].iter().rev() {
                joint_order.push(ji);
                let child = link_index[robot.joints[ji].child.link.as_str()];
                stack.push(child);
            }
        }
        // With one root and at most one parent per link, links not reached lie on a cycle.
        if link_order.len() < robot.links.len() {
            let lost = (0..robot.links.len())
                .find(|l| !link_order.contains(l))
                .unwrap_or(0);
            let ji = parent_joint[lost].unwrap_or(0);
            return Err(ModelError::KinematicLoop {
                at: self.at("joint", &robot.joints[ji].name),
                link: robot.links[lost].name.clone(),
                why: "lies on a cycle not connected to the root".into(),
            });
        }
        // Joints are ordered by their child link, so a joint's parent joint always comes first.
        let mut new_link = vec![0usize; robot.links.len()];
        for (new, &old) in link_order.iter().enumerate() {
            new_link[old] = new;
        }
        joint_order.sort_by_key(|&ji| new_link[link_index[robot.joints[ji].child.link.as_str()]]);
        let mut new_joint = vec![0usize; robot.joints.len()];
        for (new, &old) in joint_order.iter().enumerate() {
            new_joint[old] = new;
        }

        let mut joints = Vec::with_capacity(joint_order.len());
        for &old in &joint_order {
            let j = &robot.joints[old];
            joints.push(self.joint(
                j,
                LinkId(new_link[link_index[j.parent.link.as_str()]]),
                LinkId(new_link[link_index[j.child.link.as_str()]]),
            )?);
        }
        // Mimics refer to joints by name; resolve after all joints exist.
        for &old in &joint_order {
            let j = &robot.joints[old];
            if let Some(m) = &j.mimic {
                let at = || self.at("joint", &j.name);
                let Some(&target) = joint_names.get(m.joint.as_str()) else {
                    // PyBullet ignores <mimic>: the joint moves on its own there too.
                    self.warn(
                        at(),
                        format!(
                            "a mimic of '{}', which the URDF lacks: ignored, the joint moves on \
                             its own (as in PyBullet, which reads no mimic)",
                            m.joint
                        ),
                    );
                    continue;
                };
                let t = &robot.joints[target];
                if target == old {
                    return Err(ModelError::BadMimic {
                        at: at(),
                        joint: m.joint.clone(),
                        why: "a joint cannot mimic itself",
                    });
                }
                if matches!(t.joint_type, urdf_rs::JointType::Fixed) {
                    return Err(ModelError::BadMimic {
                        at: at(),
                        joint: m.joint.clone(),
                        why: "the mimicked joint is fixed",
                    });
                }
                if t.mimic.is_some() {
                    return Err(ModelError::BadMimic {
                        at: at(),
                        joint: m.joint.clone(),
                        why: "the mimicked joint is itself a mimic",
                    });
                }
                let multiplier = m.multiplier.unwrap_or(1.0);
                let offset = m.offset.unwrap_or(0.0);
                self.finite(&at, "mimic multiplier", multiplier)?;
                self.finite(&at, "mimic offset", offset)?;
                joints[new_joint[old]].mimic = Some(Mimic {
                    joint: JointId(new_joint[target]),
                    multiplier,
                    offset,
                });
            }
        }

        let mut links = Vec::with_capacity(link_order.len());
        for &old in &link_order {
            let l = &robot.links[old];
            links.push(Link {
                name: l.name.clone(),
                parent_joint: parent_joint[old].map(|ji| JointId(new_joint[ji])),
                inertial: self.inertial(l)?,
                collisions: self.collisions(l)?,
            });
        }

        let actuated: Vec<JointId> = joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.is_actuated())
            .map(|(i, _)| JointId(i))
            .collect();
        let rest = actuated
            .iter()
            .map(|&j| joints[j.0].limits.map_or(0.0, |l| l.clamp(0.0)))
            .collect();
        // Deepest link (last of the deepest) as the default end effector.
        let mut depth = vec![0usize; links.len()];
        for (i, l) in links.iter().enumerate() {
            if let Some(j) = l.parent_joint {
                depth[i] = depth[joints[j.0].parent.0] + 1;
            }
        }
        let end_effector = (0..links.len())
            .rev()
            .max_by_key(|&i| depth[i])
            .map_or(LinkId(0), LinkId);
        Ok(RobotModel {
            name: robot.name.clone(),
            links,
            joints,
            actuated,
            rest,
            allowed_contacts: Vec::new(),
            end_effector,
            source: crate::ModelSource::UrdfText {
                sha256: crate::sha256_hex(self.original.as_bytes()),
            },
        })
    }

    fn finite(
        &self,
        at: &dyn Fn() -> SourceLocation,
        field: &'static str,
        value: f64,
    ) -> Result<(), ModelError> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(ModelError::InvalidValue {
                at: at(),
                field,
                value,
                why: "must be a finite number",
            })
        }
    }

    fn positive(
        &self,
        at: &dyn Fn() -> SourceLocation,
        field: &'static str,
        value: f64,
    ) -> Result<(), ModelError> {
        self.finite(at, field, value)?;
        if value > 0.0 {
            Ok(())
        } else {
            Err(ModelError::InvalidValue {
                at: at(),
                field,
                value,
                why: "must be positive",
            })
        }
    }

    fn pose(
        &self,
        at: &dyn Fn() -> SourceLocation,
        pose: &urdf_rs::Pose,
    ) -> Result<Isometry3<f64>, ModelError> {
        for &v in pose.xyz.0.iter() {
            self.finite(at, "origin xyz", v)?;
        }
        for &v in pose.rpy.0.iter() {
            self.finite(at, "origin rpy", v)?;
        }
        Ok(pose_to_isometry(pose))
    }

    fn joint(
        &self,
        j: &urdf_rs::Joint,
        parent: LinkId,
        child: LinkId,
    ) -> Result<Joint, ModelError> {
        let at = || self.at("joint", &j.name);
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            ref other => {
                // Spherical, floating and planar joints: the rest of the model loads, the
                // joint held at its zero position, said once per joint.
                let kind = format!("{other:?}").to_lowercase();
                self.warn(
                    at(),
                    format!(
                        "a {kind} joint, which praxis's kinematics cannot move: loaded as \
                         fixed at its zero position (the rest of the model is whole)"
                    ),
                );
                JointKind::Fixed
            }
        };
        let origin = self.pose(&at, &j.origin)?;
        let axis_v = Vector3::from(j.axis.xyz.0);
        for &v in axis_v.iter() {
            self.finite(&at, "axis xyz", v)?;
        }
        let axis = if kind == JointKind::Fixed {
            Unit::try_new(axis_v, 1e-12).unwrap_or(Vector3::z_axis())
        } else {
            Unit::try_new(axis_v, 1e-12).ok_or_else(|| ModelError::ZeroAxis { at: at() })?
        };
        let limits = match kind {
            JointKind::Fixed => None,
            _ => {
                let l = &j.limit;
                for (field, v) in [
                    ("limit lower", l.lower),
                    ("limit upper", l.upper),
                    ("limit velocity", l.velocity),
                    ("limit effort", l.effort),
                ] {
                    self.finite(&at, field, v)?;
                }
                for (field, v) in [("limit velocity", l.velocity), ("limit effort", l.effort)] {
                    if v < 0.0 {
                        return Err(ModelError::InvalidValue {
                            at: at(),
                            field,
                            value: v,
                            why: "must not be negative",
                        });
                    }
                }
                let unbounded = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
                if kind == JointKind::Continuous {
                    Some(JointLimits {
                        lower: f64::NEG_INFINITY,
                        upper: f64::INFINITY,
                        velocity: unbounded(l.velocity),
                        effort: unbounded(l.effort),
                    })
                } else {
                    let (lower, upper) = if l.lower > l.upper {
                        // Bullet's convention: a lower bound above the upper one is no limit.
                        self.warn(
                            at(),
                            format!(
                                "limit lower = {} is above upper = {}: unlimited, as Bullet \
                                 reads it",
                                l.lower, l.upper
                            ),
                        );
                        (f64::NEG_INFINITY, f64::INFINITY)
                    } else {
                        (l.lower, l.upper)
                    };
                    Some(JointLimits {
                        lower,
                        upper,
                        velocity: unbounded(l.velocity),
                        effort: unbounded(l.effort),
                    })
                }
            }
        };
        Ok(Joint {
            name: j.name.clone(),
            alias: None,
            kind,
            parent,
            child,
            origin,
            axis,
            limits,
            mimic: None,
        })
    }

    fn inertial(&self, l: &urdf_rs::Link) -> Result<Option<Inertial>, ModelError> {
        let at = || self.at("link", &l.name);
        let i = &l.inertial;
        let mass = i.mass.value;
        self.finite(&at, "inertial mass", mass)?;
        if mass < 0.0 {
            return Err(ModelError::InvalidValue {
                at: at(),
                field: "inertial mass",
                value: mass,
                why: "must not be negative",
            });
        }
        let t = &i.inertia;
        for (field, v) in [
            ("inertia ixx", t.ixx),
            ("inertia ixy", t.ixy),
            ("inertia ixz", t.ixz),
            ("inertia iyy", t.iyy),
            ("inertia iyz", t.iyz),
            ("inertia izz", t.izz),
        ] {
            self.finite(&at, field, v)?;
        }
        let mut diagonal = [t.ixx, t.iyy, t.izz];
        for (field, v) in ["inertia ixx", "inertia iyy", "inertia izz"]
            .into_iter()
            .zip(diagonal.iter_mut())
        {
            if *v < -INERTIA_TOLERANCE {
                return Err(ModelError::InvalidValue {
                    at: at(),
                    field,
                    value: *v,
                    why: "diagonal inertia must not be negative",
                });
            }
            if *v < 0.0 {
                self.warn(
                    at(),
                    format!(
                        "{field} = {:e}: within {INERTIA_TOLERANCE:e} of zero, read as 0",
                        *v
                    ),
                );
                *v = 0.0;
            }
        }
        let [ixx, iyy, izz] = diagonal;
        if mass == 0.0 {
            return Ok(None);
        }
        Ok(Some(Inertial {
            origin: self.pose(&at, &i.origin)?,
            mass,
            inertia: Matrix3::new(ixx, t.ixy, t.ixz, t.ixy, iyy, t.iyz, t.ixz, t.iyz, izz),
        }))
    }

    fn collisions(&self, l: &urdf_rs::Link) -> Result<Vec<CollisionShape>, ModelError> {
        let at = || self.at("link", &l.name);
        let mut out = Vec::with_capacity(l.collision.len());
        for c in &l.collision {
            let origin = self.pose(&at, &c.origin)?;
            let geometry = match &c.geometry {
                urdf_rs::Geometry::Box { size } => {
                    for &v in size.0.iter() {
                        self.positive(&at, "box size", v)?;
                    }
                    Geometry::Box {
                        half_extents: Vector3::from(size.0) * 0.5,
                    }
                }
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    self.positive(&at, "cylinder radius", *radius)?;
                    self.positive(&at, "cylinder length", *length)?;
                    Geometry::Cylinder {
                        radius: *radius,
                        length: *length,
                    }
                }
                urdf_rs::Geometry::Capsule { radius, length } => {
                    self.positive(&at, "capsule radius", *radius)?;
                    self.finite(&at, "capsule length", *length)?;
                    if *length < 0.0 {
                        return Err(ModelError::InvalidValue {
                            at: at(),
                            field: "capsule length",
                            value: *length,
                            why: "must not be negative",
                        });
                    }
                    Geometry::Capsule {
                        radius: *radius,
                        length: *length,
                    }
                }
                urdf_rs::Geometry::Sphere { radius } => {
                    self.positive(&at, "sphere radius", *radius)?;
                    Geometry::Sphere { radius: *radius }
                }
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    // A negative scale mirrors the mesh (Talos', Tiago's left and right
                    // parts share one); its convex hull is the mirrored points' own, so the
                    // winding needs no fixing. Zero flattens it: refused.
                    let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
                    for &v in scale.iter() {
                        self.finite(&at, "mesh scale", v)?;
                        if v == 0.0 {
                            return Err(ModelError::InvalidValue {
                                at: at(),
                                field: "mesh scale",
                                value: v,
                                why: "must not be zero",
                            });
                        }
                    }
                    let resolved = resolve_mesh_path(
                        filename,
                        self.src.base_dir.as_deref(),
                        &self.src.package_paths,
                    );
                    let Some(path) = resolved.iter().find(|p| p.is_file()) else {
                        return Err(ModelError::MissingMesh {
                            at: at(),
                            filename: filename.clone(),
                            tried: resolved,
                        });
                    };
                    let vertices = load_mesh_vertices(path).map_err(|why| ModelError::BadMesh {
                        at: at(),
                        resolved: path.clone(),
                        why,
                    })?;
                    Geometry::ConvexHull {
                        points: vertices
                            .into_iter()
                            .map(|v| Point3::new(v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]))
                            .collect(),
                    }
                }
            };
            out.push(CollisionShape { origin, geometry });
        }
        Ok(out)
    }
}
