use nalgebra::{Isometry3, Unit, Vector3};

use crate::{JointId, LinkId};

/// The motion a joint allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the axis within limits.
    Revolute,
    /// Unlimited rotation about the axis.
    Continuous,
    /// Translation along the axis within limits.
    Prismatic,
    /// No motion.
    Fixed,
}

impl JointKind {
    /// The URDF spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
        }
    }
}

/// Position, velocity and effort limits of a joint (SI units: rad or m, rad/s or m/s, N·m or N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position (−∞ for continuous joints).
    pub lower: f64,
    /// Highest position (+∞ for continuous joints).
    pub upper: f64,
    /// Largest speed magnitude.
    pub velocity: f64,
    /// Largest effort magnitude.
    pub effort: f64,
}

impl JointLimits {
    /// Whether the position range is bounded on both sides.
    pub fn is_bounded(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }

    /// The range used for sampling: the limits, or [−π, π] for an unbounded joint.
    pub fn sampling_range(&self) -> (f64, f64) {
        if self.is_bounded() {
            (self.lower, self.upper)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        }
    }

    /// Clamp a position into the limits.
    pub fn clamp(&self, q: f64) -> f64 {
        q.clamp(self.lower, self.upper)
    }
}

/// A joint that follows another: `q = multiplier · q_joint + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// The joint followed (never itself a mimic).
    pub joint: JointId,
    /// Gear ratio.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// A joint connecting a parent link to a child link.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The URDF name.
    pub name: String,
    /// An alternative name accepted by the CLI (e.g. the thesis's `SHOULDER`).
    pub alias: Option<String>,
    /// The motion type.
    pub kind: JointKind,
    /// Parent link.
    pub parent: LinkId,
    /// Child link.
    pub child: LinkId,
    /// Pose of the joint frame (= child link frame at q = 0) in the parent link frame.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits; `None` for fixed joints.
    pub limits: Option<JointLimits>,
    /// Set when this joint follows another.
    pub mimic: Option<Mimic>,
}

impl Joint {
    /// Whether the joint is an independent degree of freedom (movable and not a mimic).
    pub fn is_actuated(&self) -> bool {
        self.kind != JointKind::Fixed && self.mimic.is_none()
    }
}
