use nalgebra::{Matrix3, Point3, Vector3};
use rayon::prelude::*;

use super::{Frame, Jacobian};
use crate::LinkId;
use crate::error::LookupError;
use crate::model::{JointKind, RobotModel};

/// Which coordinate axis a joint turns about, so the common cases skip a full matrix product.
#[derive(Debug, Clone, Copy, PartialEq)]
enum AxisKind {
    X,
    Y,
    Z,
    General,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    Fixed,
    Revolute,
    Prismatic,
}

/// One joint of the compiled tree: how the child frame follows from the parent frame.
#[derive(Debug, Clone, Copy)]
struct Step {
    parent: usize,
    child: usize,
    origin_rotation: Matrix3<f64>,
    origin_translation: Vector3<f64>,
    /// Whether `origin_rotation` is exactly the identity (skips a matrix product).
    origin_is_identity: bool,
    axis: Vector3<f64>,
    axis_kind: AxisKind,
    /// The sign of the axis when it is a coordinate axis (so −z turns as z with −q).
    axis_sign: f64,
    motion: Motion,
    /// Joint-vector entry driving this joint, with `q = multiplier · q[source] + offset`.
    source: usize,
    multiplier: f64,
    offset: f64,
}

/// Forward kinematics of a [`RobotModel`], compiled into a flat list of steps.
///
/// Evaluation never allocates: callers own the `frames` buffer (one [`Frame`] per link,
/// see [`KinematicTree::frames_buffer`]). The base (root link) is at the world origin.
#[derive(Debug, Clone)]
pub struct KinematicTree {
    steps: Vec<Step>,
    n_links: usize,
    dof: usize,
    /// For each link, the steps from the root down to it (indices into `steps`), flattened.
    chain_start: Vec<usize>,
    chain: Vec<usize>,
}

impl KinematicTree {
    /// Compile the kinematics of a model.
    pub fn new(model: &RobotModel) -> KinematicTree {
        let actuated_index = |j: usize| {
            model
                .actuated_joints()
                .iter()
                .position(|a| a.index() == j)
                .unwrap_or(0)
        };
        let steps: Vec<Step> = model
            .joints()
            .iter()
            .enumerate()
            .map(|(ji, joint)| {
                let rot = *joint.origin.rotation.to_rotation_matrix().matrix();
                let axis = joint.axis.into_inner();
                let (axis_kind, axis_sign) = classify_axis(&axis);
                let motion = match joint.kind {
                    JointKind::Fixed => Motion::Fixed,
                    JointKind::Revolute | JointKind::Continuous => Motion::Revolute,
                    JointKind::Prismatic => Motion::Prismatic,
                };
                let (source, multiplier, offset) = match (joint.kind, joint.mimic) {
                    (JointKind::Fixed, _) => (0, 0.0, 0.0),
                    (_, Some(m)) => (actuated_index(m.joint.index()), m.multiplier, m.offset),
                    (_, None) => (actuated_index(ji), 1.0, 0.0),
                };
                Step {
                    parent: joint.parent.index(),
                    child: joint.child.index(),
                    origin_rotation: rot,
                    origin_is_identity: rot == Matrix3::identity(),
                    origin_translation: joint.origin.translation.vector,
                    axis,
                    axis_kind,
                    axis_sign,
                    motion,
                    source,
                    multiplier,
                    offset,
                }
            })
            .collect();
        let n_links = model.links().len();
        let mut chain_start = Vec::with_capacity(n_links + 1);
        let mut chain = Vec::new();
        for link in 0..n_links {
            chain_start.push(chain.len());
            let mut path = Vec::new();
            let mut l = link;
            while let Some(j) = model.links()[l].parent_joint {
                path.push(j.index());
                l = model.joints()[j.index()].parent.index();
            }
            path.reverse();
            chain.extend(path);
        }
        chain_start.push(chain.len());
        KinematicTree {
            steps,
            n_links,
            dof: model.dof(),
            chain_start,
            chain,
        }
    }

    /// Length of the joint vector.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of links (the length of a frames buffer).
    pub fn link_count(&self) -> usize {
        self.n_links
    }

    /// A frames buffer of the right size.
    pub fn frames_buffer(&self) -> Vec<Frame> {
        vec![Frame::identity(); self.n_links]
    }

    fn check(&self, q: &[f64], frames: &[Frame]) -> Result<(), LookupError> {
        expect_length(self.dof, q.len())?;
        expect_length(self.n_links, frames.len())
    }

    fn check_batch(&self, qs: &[f64], out: &[[f64; 3]]) -> Result<(), LookupError> {
        if self.dof == 0 || qs.len() != out.len() * self.dof {
            return Err(LookupError::WrongLength {
                expected: out.len() * self.dof,
                got: qs.len(),
            });
        }
        Ok(())
    }

    #[inline(always)]
    fn apply(&self, s: &Step, q: &[f64], frames: &mut [Frame]) {
        let parent = frames[s.parent];
        let mut rotation = if s.origin_is_identity {
            parent.rotation
        } else {
            parent.rotation * s.origin_rotation
        };
        let mut translation = parent.translation + parent.rotation * s.origin_translation;
        match s.motion {
            Motion::Fixed => {}
            Motion::Revolute => {
                let angle = s.multiplier * q[s.source] + s.offset;
                rotation = rotate(&rotation, s.axis_kind, s.axis_sign, &s.axis, angle);
            }
            Motion::Prismatic => {
                let d = s.multiplier * q[s.source] + s.offset;
                translation += rotation * (s.axis * d);
            }
        }
        frames[s.child] = Frame {
            rotation,
            translation,
        };
    }

    /// World frames of all links for joint vector `q`.
    pub fn forward(&self, q: &[f64], frames: &mut [Frame]) -> Result<(), LookupError> {
        self.check(q, frames)?;
        frames[0] = Frame::identity();
        for s in &self.steps {
            self.apply(s, q, frames);
        }
        Ok(())
    }

    /// World frame of one link, computing only the joints between it and the root.
    /// The other entries of `frames` are left stale.
    pub fn forward_link(
        &self,
        q: &[f64],
        link: LinkId,
        frames: &mut [Frame],
    ) -> Result<Frame, LookupError> {
        self.check(q, frames)?;
        frames[0] = Frame::identity();
        let l = link.index();
        for &si in &self.chain[self.chain_start[l]..self.chain_start[l + 1]] {
            self.apply(&self.steps[si], q, frames);
        }
        Ok(frames[l])
    }

    /// Positions of one link's origin for a batch of joint vectors (`qs` row-major,
    /// `dof` values per row; `out` one entry per row). Runs on the calling thread.
    pub fn positions_batch(
        &self,
        qs: &[f64],
        link: LinkId,
        out: &mut [[f64; 3]],
    ) -> Result<(), LookupError> {
        self.check_batch(qs, out)?;
        let mut frames = self.frames_buffer();
        for (row, o) in qs.chunks_exact(self.dof).zip(out.iter_mut()) {
            let f = self.forward_link(row, link, &mut frames)?;
            *o = [f.translation.x, f.translation.y, f.translation.z];
        }
        Ok(())
    }

    /// [`KinematicTree::positions_batch`] split across rayon's thread pool.
    pub fn positions_batch_parallel(
        &self,
        qs: &[f64],
        link: LinkId,
        out: &mut [[f64; 3]],
    ) -> Result<(), LookupError> {
        self.check_batch(qs, out)?;
        const CHUNK: usize = 4096;
        qs.par_chunks(CHUNK * self.dof)
            .zip(out.par_chunks_mut(CHUNK))
            .try_for_each(|(q, o)| self.positions_batch(q, link, o))
    }

    /// Geometric Jacobian of a point fixed in `link` (given in the link frame) for joint
    /// vector `q`; also leaves the frames of the link's chain in `frames`.
    ///
    /// Column `i` is the velocity of the point (linear, then angular velocity of the link)
    /// per unit velocity of joint-vector entry `i`; mimic joints add into their source column.
    pub fn jacobian(
        &self,
        q: &[f64],
        link: LinkId,
        point: &Point3<f64>,
        frames: &mut [Frame],
        jac: &mut Jacobian,
    ) -> Result<Frame, LookupError> {
        expect_length(self.dof, jac.cols())?;
        self.forward_link(q, link, frames)?;
        self.jacobian_at_frames(link, point, frames, jac)
    }

    /// [`KinematicTree::jacobian`] from `frames` that already hold the link chain's frames
    /// of the joint vector (as [`KinematicTree::forward`] or [`KinematicTree::forward_link`]
    /// of it left them): the same columns without the forward pass.
    pub fn jacobian_at_frames(
        &self,
        link: LinkId,
        point: &Point3<f64>,
        frames: &[Frame],
        jac: &mut Jacobian,
    ) -> Result<Frame, LookupError> {
        expect_length(self.dof, jac.cols())?;
        expect_length(self.n_links, frames.len())?;
        let tip = frames[link.index()];
        let p = tip.rotation * point.coords + tip.translation;
        jac.clear();
        let l = link.index();
        for &si in &self.chain[self.chain_start[l]..self.chain_start[l + 1]] {
            let s = &self.steps[si];
            if s.motion == Motion::Fixed {
                continue;
            }
            let f = &frames[s.child];
            let axis = f.rotation * s.axis;
            let (lin, ang) = match s.motion {
                Motion::Revolute => (axis.cross(&(p - f.translation)), axis),
                _ => (axis, Vector3::zeros()),
            };
            jac.add_to_column(s.source, lin * s.multiplier, ang * s.multiplier);
        }
        Ok(tip)
    }
}

/// `got` values where `expected` are needed: an error unless equal.
fn expect_length(expected: usize, got: usize) -> Result<(), LookupError> {
    if got == expected {
        Ok(())
    } else {
        Err(LookupError::WrongLength { expected, got })
    }
}

fn classify_axis(axis: &Vector3<f64>) -> (AxisKind, f64) {
    let exact = |i: usize| {
        (0..3).all(|k| {
            if k == i {
                axis[k].abs() == 1.0
            } else {
                axis[k] == 0.0
            }
        })
    };
    for (i, kind) in [(0, AxisKind::X), (1, AxisKind::Y), (2, AxisKind::Z)] {
        if exact(i) {
            return (kind, axis[i].signum());
        }
    }
    (AxisKind::General, 1.0)
}

/// `m · R(axis, angle)`.
#[inline(always)]
fn rotate(
    m: &Matrix3<f64>,
    kind: AxisKind,
    sign: f64,
    axis: &Vector3<f64>,
    angle: f64,
) -> Matrix3<f64> {
    let (s, c) = super::sincos::sin_cos(sign * angle);
    let (m0, m1, m2) = (m.column(0), m.column(1), m.column(2));
    match kind {
        AxisKind::Z => Matrix3::from_columns(&[c * m0 + s * m1, c * m1 - s * m0, m2.into()]),
        AxisKind::X => Matrix3::from_columns(&[m0.into(), c * m1 + s * m2, c * m2 - s * m1]),
        AxisKind::Y => Matrix3::from_columns(&[c * m0 - s * m2, m1.into(), s * m0 + c * m2]),
        AxisKind::General => {
            let r =
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), angle);
            m * r.matrix()
        }
    }
}
