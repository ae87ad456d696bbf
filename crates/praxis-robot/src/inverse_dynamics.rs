//! Rigid-body dynamics of a [`RobotModel`] by the recursive Newton–Euler algorithm (RNEA),
//! in world coordinates and f64: joint torques for given positions, velocities and
//! accelerations, gravity torques, the joint-space mass matrix (by RNEA column by column,
//! and by the composite-rigid-body algorithm, CRBA, for forward dynamics) and the energies.
//!
//! This is praxis's independent reference for the physics: the simulation's applied
//! torques and energy accounting are tested against it.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::error::LookupError;
use crate::kinematics::{Frame, KinematicTree};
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
    dof: usize,
}

/// Per-link scratch of one RNEA pass.
#[derive(Debug, Clone, Default)]
struct LinkState {
    omega: Vector3<f64>,
    alpha: Vector3<f64>,
    /// Linear acceleration of the link-frame origin.
    acc: Vector3<f64>,
    force: Vector3<f64>,
    moment: Vector3<f64>,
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
            .collect();
        InverseDynamics {
            kinematics: KinematicTree::new(model),
            bodies,
            joints,
            dof: model.dof(),
        }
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
        let mut frames = self.kinematics.frames_buffer();
        self.kinematics.forward(q, &mut frames)?;
        Ok(self.rnea(&frames, qd, qdd, gravity))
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
        let mut frames = self.kinematics.frames_buffer();
        self.kinematics.forward(q, &mut frames)?;
        let zero = vec![0.0; self.dof];
        let inertial = self.rnea(&frames, &zero, qdd, &Vector3::zeros());
        let bias = self.rnea(&frames, qd, &zero, gravity);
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
        let mut frames = self.kinematics.frames_buffer();
        self.kinematics.forward(q, &mut frames)?;
        let zero = vec![0.0; self.dof];
        let mut m = DMatrix::zeros(self.dof, self.dof);
        let mut e = vec![0.0; self.dof];
        for k in 0..self.dof {
            e[k] = 1.0;
            let col = self.rnea(&frames, &zero, &e, &Vector3::zeros());
            m.set_column(k, &nalgebra::DVector::from_vec(col));
            e[k] = 0.0;
        }
        Ok(m)
    }

    /// The mass matrix M(q) and the bias torques C(q, q̇) q̇ + g(q) from one
    /// forward-kinematics pass into `frames` (a [`KinematicTree::frames_buffer`]): what a
    /// forward-dynamics step needs, M(q) q̈ = τ − bias.
    pub fn mass_matrix_and_bias(
        &self,
        q: &[f64],
        qd: &[f64],
        gravity: &Vector3<f64>,
        frames: &mut [Frame],
        mass: &mut DMatrix<f64>,
    ) -> Result<Vec<f64>, LookupError> {
        self.check(q)?;
        self.check(qd)?;
        if mass.nrows() != self.dof || mass.ncols() != self.dof {
            return Err(LookupError::WrongLength {
                expected: self.dof,
                got: mass.nrows(),
            });
        }
        self.kinematics.forward(q, frames)?;
        self.crba(frames, mass);
        let zero = vec![0.0; self.dof];
        Ok(self.rnea(frames, qd, &zero, gravity))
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
    fn crba(&self, frames: &[Frame], mass: &mut DMatrix<f64>) {
        let n = frames.len();
        // (mass, first moment, rotational inertia about the world origin) per subtree.
        let mut sub: Vec<(f64, Vector3<f64>, Matrix3<f64>)> = self
            .bodies
            .iter()
            .zip(frames)
            .map(|(b, f)| {
                let c = f.rotation * b.com + f.translation;
                let ic = f.rotation * b.inertia * f.rotation.transpose();
                let cx = c.cross_matrix();
                (b.mass, b.mass * c, ic - b.mass * cx * cx)
            })
            .collect();
        let mut parent_joint = vec![None; n];
        for (ji, j) in self.joints.iter().enumerate() {
            parent_joint[j.child] = Some(ji);
        }
        for j in self.joints.iter().rev() {
            let (m, h, i) = sub[j.child];
            let p = &mut sub[j.parent];
            p.0 += m;
            p.1 += h;
            p.2 += i;
        }
        // A joint's twist (angular, linear velocity of the point at the world origin).
        let twist = |j: &JointInfo| -> (Vector3<f64>, Vector3<f64>) {
            let f = &frames[j.child];
            let a = f.rotation * j.axis;
            match j.kind {
                JointKind::Prismatic => (Vector3::zeros(), a),
                _ => (a, f.translation.cross(&a)),
            }
        };
        mass.fill(0.0);
        for (ji, j) in self.joints.iter().enumerate() {
            let Some((si, mi, _)) = j.source else {
                continue;
            };
            let (w, v) = twist(j);
            let (m, h, i) = sub[j.child];
            // The subtree's momentum for the unit twist: angular about the origin, linear.
            let ang = i * w + h.cross(&v);
            let lin = m * v - h.cross(&w);
            let mut k = Some(ji);
            while let Some(ki) = k {
                let jk = &self.joints[ki];
                if let Some((sk, mk, _)) = jk.source {
                    let (wk, vk) = twist(jk);
                    let e = mi * mk * (wk.dot(&ang) + vk.dot(&lin));
                    mass[(sk, si)] += e;
                    if ki != ji {
                        mass[(si, sk)] += e;
                    }
                }
                k = parent_joint[jk.parent];
            }
        }
    }

    fn rnea(&self, frames: &[Frame], qd: &[f64], qdd: &[f64], gravity: &Vector3<f64>) -> Vec<f64> {
        let n = frames.len();
        let mut s = vec![LinkState::default(); n];
        // Gravity as an upward acceleration of the base.
        s[0].acc = -gravity;
        for j in &self.joints {
            let (p, c) = (j.parent, j.child);
            let (w_p, al_p, a_p) = (s[p].omega, s[p].alpha, s[p].acc);
            let r = frames[c].translation - frames[p].translation;
            let axis = frames[c].rotation * j.axis;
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
            let f = &frames[i];
            let c = f.rotation * b.com;
            let inertia = f.rotation * b.inertia * f.rotation.transpose();
            let st = &mut s[i];
            let a_c = st.acc + st.alpha.cross(&c) + st.omega.cross(&st.omega.cross(&c));
            let force = b.mass * a_c;
            st.force = force;
            st.moment =
                inertia * st.alpha + st.omega.cross(&(inertia * st.omega)) + c.cross(&force);
        }
        let mut tau = vec![0.0; self.dof];
        for j in self.joints.iter().rev() {
            let (p, c) = (j.parent, j.child);
            let r = frames[c].translation - frames[p].translation;
            let (fc, nc) = (s[c].force, s[c].moment);
            if let Some((i, m, _)) = j.source {
                let axis = frames[c].rotation * j.axis;
                let t = match j.kind {
                    JointKind::Prismatic => axis.dot(&fc),
                    _ => axis.dot(&nc),
                };
                tau[i] += m * t;
            }
            s[p].force += fc;
            s[p].moment += nc + r.cross(&fc);
        }
        tau
    }
}
