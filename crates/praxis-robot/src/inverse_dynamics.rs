//! Rigid-body dynamics of a [`RobotModel`] by the recursive Newton–Euler algorithm (RNEA),
//! in world coordinates and f64: joint torques for given positions, velocities and
//! accelerations, gravity torques, the joint-space mass matrix (by RNEA column by column,
//! and by the composite-rigid-body algorithm, CRBA, for forward dynamics) and the energies.
//!
//! This is praxis's independent reference for the physics: the simulation's applied
//! torques and energy accounting are tested against it.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::dynamics_workspace::{BodyWorld, DynamicsWorkspace, LinkState};
use crate::error::LookupError;
use crate::kinematics::KinematicTree;
use crate::model::{JointKind, RobotModel};

#[derive(Debug, Clone)]
struct BodyInertia {
    mass: f64,
    /// Centre of mass in the link frame.
    com: Vector3<f64>,
    /// Inertia about the COM, in the link frame.
    inertia: Matrix3<f64>,
}

#[derive(Debug, Clone)]
struct JointInfo {
    parent: usize,
    child: usize,
    kind: JointKind,
    axis: Vector3<f64>,
    /// Joint-vector entry and gear of the joint (`None` for fixed joints).
    source: Option<(usize, f64, f64)>,
}

/// Inverse dynamics of one robot (fixed base at the world origin).
#[derive(Debug, Clone)]
pub struct InverseDynamics {
    kinematics: KinematicTree,
    bodies: Vec<BodyInertia>,
    joints: Vec<JointInfo>,
    /// Per joint: itself and the joints on its path to the root that have a joint-vector
    /// entry, nearest first, as (joint, entry, gear) — the pairs the CRBA visits.
    ancestors: Vec<Vec<(usize, usize, f64)>>,
    dof: usize,
}

impl InverseDynamics {
    /// Collect the model's mass properties and joint axes.
    pub fn new(model: &RobotModel) -> InverseDynamics {
        let bodies = model
            .links()
            .iter()
            .map(|l| match &l.inertial {
                Some(i) => {
                    let r = *i.origin.rotation.to_rotation_matrix().matrix();
                    BodyInertia {
                        mass: i.mass,
                        com: i.origin.translation.vector,
                        inertia: r * i.inertia * r.transpose(),
                    }
                }
                None => BodyInertia {
                    mass: 0.0,
                    com: Vector3::zeros(),
                    inertia: Matrix3::zeros(),
                },
            })
            .collect();
        let index_of = |j: usize| model.actuated_joints().iter().position(|a| a.index() == j);
        let joints = model
            .joints()
            .iter()
            .enumerate()
            .map(|(ji, j)| JointInfo {
                parent: j.parent.index(),
                child: j.child.index(),
                kind: j.kind,
                axis: j.axis.into_inner(),
                source: match (j.kind, j.mimic) {
                    (JointKind::Fixed, _) => None,
                    (_, Some(m)) => index_of(m.joint.index()).map(|s| (s, m.multiplier, m.offset)),
                    (_, None) => index_of(ji).map(|s| (s, 1.0, 0.0)),
                },
            })
            .collect::<Vec<JointInfo>>();
        let mut parent_joint = vec![None; model.links().len()];
        for (ji, j) in joints.iter().enumerate() {
            parent_joint[j.child] = Some(ji);
        }
        let ancestors = (0..joints.len())
            .map(|ji| {
                let mut path = Vec::new();
                let mut k = Some(ji);
                while let Some(ki) = k {
                    if let Some((sk, mk, _)) = joints[ki].source {
                        path.push((ki, sk, mk));
                    }
                    k = parent_joint[joints[ki].parent];
                }
                path
            })
            .collect();
        InverseDynamics {
            kinematics: KinematicTree::new(model),
            bodies,
            joints,
            ancestors,
            dof: model.dof(),
        }
    }

    /// A workspace made for another robot is refused.
    fn check_workspace(&self, ws: &DynamicsWorkspace) -> Result<(), LookupError> {
        if ws.frames.len() != self.bodies.len() || ws.zero.len() != self.dof {
            return Err(LookupError::WrongLength {
                expected: self.bodies.len(),
                got: ws.frames.len(),
            });
        }
        Ok(())
    }

    /// Scratch buffers for [`InverseDynamics::mass_matrix_and_bias`].
    pub fn workspace(&self) -> DynamicsWorkspace {
        DynamicsWorkspace::new(self.bodies.len(), self.joints.len(), self.dof)
    }

    /// Forward kinematics of `q` into the workspace and each body's world-axis mass
    /// properties.
    fn prepare(&self, q: &[f64], ws: &mut DynamicsWorkspace) -> Result<(), LookupError> {
        self.kinematics.forward(q, &mut ws.frames)?;
        for ((b, f), w) in self.bodies.iter().zip(&ws.frames).zip(&mut ws.bodies) {
            *w = BodyWorld {
                com: f.rotation * b.com,
                inertia: f.rotation * b.inertia * f.rotation.transpose(),
            };
        }
        for ((j, axis), twist) in self.joints.iter().zip(&mut ws.axes).zip(&mut ws.twists) {
            let f = &ws.frames[j.child];
            *axis = f.rotation * j.axis;
            *twist = match j.kind {
                JointKind::Prismatic => (Vector3::zeros(), *axis),
                _ => (*axis, f.translation.cross(axis)),
            };
        }
        Ok(())
    }

    fn check(&self, v: &[f64]) -> Result<(), LookupError> {
        if v.len() != self.dof {
            return Err(LookupError::WrongLength {
                expected: self.dof,
                got: v.len(),
            });
        }
        Ok(())
    }

    /// Joint torques τ = M(q) q̈ + C(q, q̇) q̇ + g(q) for gravity vector `gravity` (m/s²,
    /// e.g. (0, 0, −9.81)); forces for prismatic joints.
    pub fn torques(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: &Vector3<f64>,
    ) -> Result<Vec<f64>, LookupError> {
        self.check(q)?;
        self.check(qd)?;
        self.check(qdd)?;
        let mut ws = self.workspace();
        self.prepare(q, &mut ws)?;
        let mut tau = vec![0.0; self.dof];
        self.rnea(&mut ws, qd, qdd, gravity, &mut tau);
        Ok(tau)
    }

    /// The two parts of [`InverseDynamics::torques`], from one forward-kinematics pass:
    /// the inertial torques M(q) q̈ and the bias torques C(q, q̇) q̇ + g(q). Their sum is
    /// the full torque; a controller that must respect effort limits scales the first.
    pub fn torques_split(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: &Vector3<f64>,
    ) -> Result<(Vec<f64>, Vec<f64>), LookupError> {
        self.check(q)?;
        self.check(qd)?;
        self.check(qdd)?;
        let mut ws = self.workspace();
        self.prepare(q, &mut ws)?;
        let zero = vec![0.0; self.dof];
        let mut inertial = vec![0.0; self.dof];
        let mut bias = vec![0.0; self.dof];
        self.rnea(&mut ws, &zero, qdd, &Vector3::zeros(), &mut inertial);
        self.rnea(&mut ws, qd, &zero, gravity, &mut bias);
        Ok((inertial, bias))
    }

    /// The torques that hold pose `q` still against gravity.
    pub fn gravity_torques(
        &self,
        q: &[f64],
        gravity: &Vector3<f64>,
    ) -> Result<Vec<f64>, LookupError> {
        let zero = vec![0.0; self.dof];
        self.torques(q, &zero, &zero, gravity)
    }

    /// The joint-space mass matrix M(q) (dof × dof, symmetric positive definite).
    pub fn mass_matrix(&self, q: &[f64]) -> Result<DMatrix<f64>, LookupError> {
        self.check(q)?;
        let mut ws = self.workspace();
        self.prepare(q, &mut ws)?;
        let zero = vec![0.0; self.dof];
        let mut m = DMatrix::zeros(self.dof, self.dof);
        let mut e = vec![0.0; self.dof];
        let mut col = vec![0.0; self.dof];
        for k in 0..self.dof {
            e[k] = 1.0;
            self.rnea(&mut ws, &zero, &e, &Vector3::zeros(), &mut col);
            m.set_column(k, &nalgebra::DVector::from_column_slice(&col));
            e[k] = 0.0;
        }
        Ok(m)
    }

    /// The mass matrix M(q) into `mass` and the bias torques C(q, q̇) q̇ + g(q) into `bias`
    /// from one forward-kinematics pass into the workspace (which then holds the frames of
    /// `q`): what a forward-dynamics step needs, M(q) q̈ = τ − bias. Allocates nothing.
    pub fn mass_matrix_and_bias(
        &self,
        q: &[f64],
        qd: &[f64],
        gravity: &Vector3<f64>,
        ws: &mut DynamicsWorkspace,
        mass: &mut DMatrix<f64>,
        bias: &mut [f64],
    ) -> Result<(), LookupError> {
        if mass.nrows() != self.dof || mass.ncols() != self.dof {
            return Err(LookupError::WrongLength {
                expected: self.dof,
                got: mass.nrows(),
            });
        }
        self.bias_into(q, qd, gravity, ws, bias)?;
        self.crba(ws, mass);
        Ok(())
    }

    /// The bias torques C(q, q̇) q̇ + g(q) (RNEA at zero acceleration) into `out`, using the
    /// workspace's buffers: allocates nothing. With `qd` zero they are the gravity torques,
    /// with `gravity` zero the velocity terms alone.
    pub fn bias_into(
        &self,
        q: &[f64],
        qd: &[f64],
        gravity: &Vector3<f64>,
        ws: &mut DynamicsWorkspace,
        out: &mut [f64],
    ) -> Result<(), LookupError> {
        self.check(q)?;
        self.check(qd)?;
        self.check(out)?;
        self.check_workspace(ws)?;
        self.prepare(q, ws)?;
        let zero = std::mem::take(&mut ws.zero);
        self.rnea(ws, qd, &zero, gravity, out);
        ws.zero = zero;
        Ok(())
    }

    /// The kinematic tree this uses (for a caller's frames buffer).
    pub fn kinematics(&self) -> &KinematicTree {
        &self.kinematics
    }

    /// Kinetic energy ½ q̇ᵀ M(q) q̇ (J).
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64, LookupError> {
        self.check(qd)?;
        let m = self.mass_matrix(q)?;
        let v = nalgebra::DVector::from_column_slice(qd);
        Ok(0.5 * (v.transpose() * m * &v)[(0, 0)])
    }

    /// Potential energy −Σ mᵢ g·cᵢ of the links' centres of mass (J; zero at the base origin).
    pub fn potential_energy(&self, q: &[f64], gravity: &Vector3<f64>) -> Result<f64, LookupError> {
        self.check(q)?;
        let mut frames = self.kinematics.frames_buffer();
        self.kinematics.forward(q, &mut frames)?;
        Ok(self
            .bodies
            .iter()
            .zip(&frames)
            .map(|(b, f)| -b.mass * gravity.dot(&(f.rotation * b.com + f.translation)))
            .sum())
    }

    /// The mass matrix by the composite-rigid-body algorithm, in world coordinates: each
    /// body's subtree inertia (mass, first moment Σ m c, rotational inertia about the world
    /// origin), then M[i][j] = S_jᵀ (I_subtree(i) S_i) for every joint j on the path from
    /// joint i to the root, S the joints' twists.
    fn crba(&self, ws: &mut DynamicsWorkspace, mass: &mut DMatrix<f64>) {
        let frames = &ws.frames;
        let sub = &mut ws.subtree;
        for ((b, (f, w)), s) in self
            .bodies
            .iter()
            .zip(frames.iter().zip(&ws.bodies))
            .zip(sub.iter_mut())
        {
            let c = w.com + f.translation;
            let cx = c.cross_matrix();
            *s = (b.mass, b.mass * c, w.inertia - b.mass * cx * cx);
        }
        for j in self.joints.iter().rev() {
            let (m, h, i) = sub[j.child];
            let p = &mut sub[j.parent];
            p.0 += m;
            p.1 += h;
            p.2 += i;
        }
        mass.fill(0.0);
        for (ji, j) in self.joints.iter().enumerate() {
            let Some((si, mi, _)) = j.source else {
                continue;
            };
            let (w, v) = ws.twists[ji];
            let (m, h, i) = sub[j.child];
            // The subtree's momentum for the unit twist: angular about the origin, linear.
            let ang = i * w + h.cross(&v);
            let lin = m * v - h.cross(&w);
            for &(ki, sk, mk) in &self.ancestors[ji] {
                let (wk, vk) = ws.twists[ki];
                let e = mi * mk * (wk.dot(&ang) + vk.dot(&lin));
                mass[(sk, si)] += e;
                if ki != ji {
                    mass[(si, sk)] += e;
                }
            }
        }
    }

    /// RNEA on the workspace's frames and body properties (see
    /// [`InverseDynamics::prepare`]) into `tau`.
    fn rnea(
        &self,
        ws: &mut DynamicsWorkspace,
        qd: &[f64],
        qdd: &[f64],
        gravity: &Vector3<f64>,
        tau: &mut [f64],
    ) {
        let frames = &ws.frames;
        let s = &mut ws.links;
        s.fill(LinkState::default());
        // Gravity as an upward acceleration of the base.
        s[0].acc = -gravity;
        for (j, &axis) in self.joints.iter().zip(&ws.axes) {
            let (p, c) = (j.parent, j.child);
            let (w_p, al_p, a_p) = (s[p].omega, s[p].alpha, s[p].acc);
            let r = frames[c].translation - frames[p].translation;
            let (v, a) = j
                .source
                .map_or((0.0, 0.0), |(i, m, _)| (m * qd[i], m * qdd[i]));
            let base = a_p + al_p.cross(&r) + w_p.cross(&w_p.cross(&r));
            let st = &mut s[c];
            match j.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    st.omega = w_p + axis * v;
                    st.alpha = al_p + axis * a + w_p.cross(&(axis * v));
                    st.acc = base;
                }
                JointKind::Prismatic => {
                    st.omega = w_p;
                    st.alpha = al_p;
                    st.acc = base + 2.0 * w_p.cross(&(axis * v)) + axis * a;
                }
                JointKind::Fixed => {
                    st.omega = w_p;
                    st.alpha = al_p;
                    st.acc = base;
                }
            }
        }
        for (i, b) in self.bodies.iter().enumerate() {
            let (c, inertia) = (ws.bodies[i].com, ws.bodies[i].inertia);
            let st = &mut s[i];
            let a_c = st.acc + st.alpha.cross(&c) + st.omega.cross(&st.omega.cross(&c));
            let force = b.mass * a_c;
            st.force = force;
            st.moment =
                inertia * st.alpha + st.omega.cross(&(inertia * st.omega)) + c.cross(&force);
        }
        tau.fill(0.0);
        for (j, axis) in self.joints.iter().zip(&ws.axes).rev() {
            let (p, c) = (j.parent, j.child);
            let r = frames[c].translation - frames[p].translation;
            let (fc, nc) = (s[c].force, s[c].moment);
            if let Some((i, m, _)) = j.source {
                let t = match j.kind {
                    JointKind::Prismatic => axis.dot(&fc),
                    _ => axis.dot(&nc),
                };
                tau[i] += m * t;
            }
            s[p].force += fc;
            s[p].moment += nc + r.cross(&fc);
        }
    }
}
