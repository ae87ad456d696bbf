use super::{Joint, JointKind, Link};
use crate::error::LookupError;
use crate::{JointId, LinkId};

/// A robot: a tree of links connected by joints, parents stored before children.
///
/// The *joint vector* of a model has one entry per actuated joint (movable and not a
/// mimic), in [`RobotModel::actuated_joints`] order; that is the order `praxis robot show`
/// lists and every API here takes.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) actuated: Vec<JointId>,
    pub(crate) rest: Vec<f64>,
    pub(crate) allowed_contacts: Vec<(LinkId, LinkId)>,
    pub(crate) end_effector: LinkId,
    pub(crate) source: super::ModelSource,
}

impl RobotModel {
    /// The robot's name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the model came from (bundled name, or URDF file and content hash).
    pub fn source(&self) -> &super::ModelSource {
        &self.source
    }

    /// All links, parents first; `links()[id.index()]` is the link of `id`.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints, parents first.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The link of an id.
    pub fn link(&self, id: LinkId) -> &Link {
        &self.links[id.0]
    }

    /// The joint of an id.
    pub fn joint(&self, id: JointId) -> &Joint {
        &self.joints[id.0]
    }

    /// The root link (fixed to the world).
    pub fn root(&self) -> LinkId {
        LinkId(0)
    }

    /// Number of actuated joints: the length of a joint vector.
    pub fn dof(&self) -> usize {
        self.actuated.len()
    }

    /// The actuated joints in joint-vector order.
    pub fn actuated_joints(&self) -> &[JointId] {
        &self.actuated
    }

    /// The rest pose (a joint vector). For URDF files it is zero clamped into the limits.
    pub fn rest_pose(&self) -> &[f64] {
        &self.rest
    }

    /// The default end-effector link (the grasp target for the Panda, the deepest link otherwise).
    pub fn end_effector(&self) -> LinkId {
        self.end_effector
    }

    /// Link pairs whose contact is allowed (they touch by construction).
    pub fn allowed_contacts(&self) -> &[(LinkId, LinkId)] {
        &self.allowed_contacts
    }

    /// Find a link by name.
    pub fn link_id(&self, name: &str) -> Result<LinkId, LookupError> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .map(LinkId)
            .ok_or_else(|| LookupError::UnknownLink {
                name: name.to_owned(),
                known: self
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Position in the joint vector of an actuated joint, by URDF name or alias
    /// (aliases are matched case-insensitively).
    pub fn actuated_index(&self, name: &str) -> Result<usize, LookupError> {
        self.actuated
            .iter()
            .position(|&j| {
                let joint = &self.joints[j.0];
                joint.name == name
                    || joint
                        .alias
                        .as_deref()
                        .is_some_and(|a| a.eq_ignore_ascii_case(name))
            })
            .ok_or_else(|| LookupError::UnknownJoint {
                name: name.to_owned(),
                known: self.actuated_names().join(", "),
            })
    }

    /// `name (ALIAS)` for each actuated joint.
    fn actuated_names(&self) -> Vec<String> {
        self.actuated
            .iter()
            .map(|&j| {
                let joint = &self.joints[j.0];
                match &joint.alias {
                    Some(a) => format!("{} ({a})", joint.name),
                    None => joint.name.clone(),
                }
            })
            .collect()
    }

    /// The joint of each entry of a joint vector.
    pub fn actuated_joint(&self, index: usize) -> &Joint {
        &self.joints[self.actuated[index].0]
    }

    /// The range joint-vector entry `index` is sampled from: its limits, or [−π, π] when
    /// unbounded (continuous joints).
    pub fn sampling_range(&self, index: usize) -> (f64, f64) {
        self.actuated_joint(index)
            .limits
            .map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| {
                l.sampling_range()
            })
    }

    /// Check a joint vector: right length, finite, and (when `within_limits`) inside the limits.
    pub fn check_joint_vector(&self, q: &[f64], within_limits: bool) -> Result<(), LookupError> {
        if q.len() != self.dof() {
            return Err(LookupError::WrongLength {
                expected: self.dof(),
                got: q.len(),
            });
        }
        for (i, &v) in q.iter().enumerate() {
            let joint = self.actuated_joint(i);
            if !v.is_finite() {
                return Err(LookupError::NotFinite {
                    index: i,
                    joint: joint.name.clone(),
                    value: v,
                });
            }
            if within_limits
                && let Some(l) = joint.limits
                && (v < l.lower || v > l.upper)
            {
                return Err(LookupError::OutOfLimits {
                    joint: joint.name.clone(),
                    value: v,
                    lower: l.lower,
                    upper: l.upper,
                });
            }
        }
        Ok(())
    }

    /// Whether two links are adjacent: parent and child, or connected through fixed joints
    /// and intermediate links without collision geometry (such as the Panda's link8 frame).
    pub fn are_adjacent(&self, a: LinkId, b: LinkId) -> bool {
        self.geometric_parent(a) == Some(b) || self.geometric_parent(b) == Some(a)
    }

    /// The nearest ancestor with collision geometry, reached through geometry-less links
    /// that hang on fixed joints (the direct parent otherwise).
    fn geometric_parent(&self, link: LinkId) -> Option<LinkId> {
        let mut parent = self.joints[self.links[link.0].parent_joint?.0].parent;
        while self.links[parent.0].collisions.is_empty() {
            let Some(j) = self.links[parent.0].parent_joint else {
                break;
            };
            if self.joints[j.0].kind != JointKind::Fixed {
                break;
            }
            parent = self.joints[j.0].parent;
        }
        Some(parent)
    }

    /// Whether a link is rigidly attached to the root (through fixed joints only).
    pub fn is_fixed_to_root(&self, link: LinkId) -> bool {
        let mut l = link;
        while let Some(j) = self.links[l.0].parent_joint {
            let joint = &self.joints[j.0];
            if joint.kind != JointKind::Fixed {
                return false;
            }
            l = joint.parent;
        }
        true
    }

    /// Set the alias of an actuated joint (used for the bundled robots' names from the thesis).
    pub fn set_alias(&mut self, joint: &str, alias: &str) -> Result<(), LookupError> {
        let i = self.actuated_index(joint)?;
        let id = self.actuated[i];
        self.joints[id.0].alias = Some(alias.to_owned());
        Ok(())
    }

    /// Replace the rest pose; it must be a finite joint vector within the limits.
    pub fn set_rest_pose(&mut self, rest: &[f64]) -> Result<(), LookupError> {
        self.check_joint_vector(rest, true)?;
        self.rest = rest.to_vec();
        Ok(())
    }

    /// Allow contact between two links (by name).
    pub fn allow_contact(&mut self, a: &str, b: &str) -> Result<(), LookupError> {
        let (a, b) = (self.link_id(a)?, self.link_id(b)?);
        let pair = if a < b { (a, b) } else { (b, a) };
        if !self.allowed_contacts.contains(&pair) {
            self.allowed_contacts.push(pair);
        }
        Ok(())
    }

    /// Whether contact between two links is allowed (adjacent or listed).
    pub fn is_contact_allowed(&self, a: LinkId, b: LinkId) -> bool {
        let pair = if a < b { (a, b) } else { (b, a) };
        self.are_adjacent(a, b) || self.allowed_contacts.contains(&pair)
    }

    /// Replace the mass properties of a link (by name); `None` makes it massless.
    pub fn set_inertial(
        &mut self,
        link: &str,
        inertial: Option<super::Inertial>,
    ) -> Result<(), LookupError> {
        let id = self.link_id(link)?;
        self.links[id.0].inertial = inertial;
        Ok(())
    }

    /// Replace the collision shapes of a link (by name).
    pub fn set_collisions(
        &mut self,
        link: &str,
        collisions: Vec<super::CollisionShape>,
    ) -> Result<(), LookupError> {
        let id = self.link_id(link)?;
        self.links[id.0].collisions = collisions;
        Ok(())
    }

    /// Set the default end-effector link.
    pub fn set_end_effector(&mut self, link: &str) -> Result<(), LookupError> {
        self.end_effector = self.link_id(link)?;
        Ok(())
    }
}
