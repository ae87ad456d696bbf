//! A fixed-base robot simulated on its joint coordinates alone — no rapier bodies: the
//! mass matrix M(q) and the bias torques C(q, q̇) q̇ + g(q) come from praxis-robot's
//! recursive Newton–Euler algorithm ([`InverseDynamics`]), and each step is semi-implicit
//! Euler, v ← v + Δt M⁻¹(τ − bias), q ← q + Δt v.
//!
//! Its actuators are [`VelocityMotors`], the position motors of PyBullet
//! (`POSITION_CONTROL`), which panda-gym drives: each step every motor asks for the joint
//! velocity v* = k_p (q_target − q)/Δt + v + k_d (0 − v) (PyBullet's k_p = 0.1, k_d = 1,
//! the target clamped into the joint limits) with a torque no larger than its force limit,
//! and the torques are the solution of that box-constrained problem: the joints whose
//! torque stays within its limit reach v* exactly, the others push with their full force.
//! (PyBullet reaches the same solution iteratively; checked to ≈0.1 mm of end-effector
//! position per 0.04 s env step by `scripts/panda_gym_replay.py`.)
//!
//! Joint position limits are inelastic stops: a joint that would pass one stops on it.
//! The only contact is an optional compliant [`GroundContact`] (a table top touched at given
//! points of the links, as PyBullet's soft contacts with stiffness, damping and Coulomb
//! friction); while a point touches it, motors and contacts are solved together by
//! projected Gauss–Seidel, as PyBullet does (up to 50 sweeps, warm-started). An env that needs
//! other contacts checks collisions kinematically.

use nalgebra::{DMatrix, DVector, Point3, Vector3};
use praxis_robot::{Frame, InverseDynamics, Jacobian, LinkId, RobotModel};

use crate::error::{check_length, check_vector};
use crate::joint_controller::effort_scale;
use crate::{Coupling, JointController, SimError};

/// How [`ArticulatedRobot::step_controlled`] integrates a step (the torques held over it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// v ← v + Δt·q̈(q, v), q ← q + Δt·v: one dynamics pass per step; the energy error
    /// grows by O(Δt) per unit time (≈ 1 % per second of a free swing at 1 ms).
    #[default]
    SemiImplicitEuler,
    /// Classic fourth-order Runge–Kutta: four dynamics passes per step, energy error
    /// O(Δt⁴) (≈ 10⁻⁷ of the swing's energy over 10 s at 1 ms).
    RungeKutta4,
}

/// PyBullet's position motors; see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityMotors {
    /// Fraction of the position error the motor asks to close per step (PyBullet's
    /// `positionGain`, default 0.1).
    pub position_gain: f64,
    /// Weight of the velocity error (PyBullet's `velocityGain`, default 1).
    pub velocity_gain: f64,
    /// Largest torque (N·m) or force (N) of each joint's motor, in joint-vector order.
    pub max_force: Vec<f64>,
}

impl VelocityMotors {
    /// PyBullet's default gains with the given force limits.
    pub fn bullet(max_force: Vec<f64>) -> VelocityMotors {
        VelocityMotors {
            position_gain: 0.1,
            velocity_gain: 1.0,
            max_force,
        }
    }
}

/// A compliant horizontal surface the robot can press on: the half-space below `height`
/// (robot base frame) within the rectangle `x` × `y`, touched at the lowest of each link's
/// candidate points. The normal force is the implicit spring–damper
/// f = k·(penetration after the step) − d·(normal velocity) ≥ 0, friction is Coulomb's
/// (|fₜ| ≤ μ f along each horizontal axis, a box approximation as PyBullet's).
#[derive(Debug, Clone, PartialEq)]
pub struct GroundContact {
    /// Height of the surface (m).
    pub height: f64,
    /// Extent along x (m): (low, high).
    pub x: (f64, f64),
    /// Extent along y (m).
    pub y: (f64, f64),
    /// Candidate contact points, in each link's frame; the lowest one of a link touches.
    pub points: Vec<(LinkId, Vec<Point3<f64>>)>,
    /// Contact stiffness k (N/m).
    pub stiffness: f64,
    /// Contact damping d (N·s/m).
    pub damping: f64,
    /// Friction coefficient μ.
    pub friction: f64,
}

/// Projected Gauss–Seidel sweeps while a contact is active (PyBullet's default).
const CONTACT_SWEEPS: usize = 50;
/// The sweeps stop early once no row's velocity changes by more than this (m/s or rad/s;
/// PyBullet's default `solverResidualThreshold`).
const CONTACT_RESIDUAL: f64 = 1e-7;

/// One row of the contact solve: v' · j = target (with compliance `cfm`), force in
/// `[lo, hi]` (for friction rows: ± μ times the force of row `normal`).
#[derive(Debug, Clone)]
struct Row {
    j: DVector<f64>,
    target: f64,
    cfm: f64,
    lo: f64,
    hi: f64,
    friction_of: Option<(usize, f64)>,
}

/// A fixed-base robot on its joint coordinates; see the module documentation.
#[derive(Debug, Clone)]
pub struct ArticulatedRobot {
    dynamics: InverseDynamics,
    frames: Vec<Frame>,
    mass: DMatrix<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    /// Positions at the start of the last step.
    q_prev: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Velocity and effort limits per joint.
    max_velocity: Vec<f64>,
    max_effort: Vec<f64>,
    /// M(q)ᵢᵢ at the rest pose (the independent loops' inertia).
    rest_inertia: Vec<f64>,
    limits_on: bool,
    /// Joints welded at their position (as `SimRobot` welds the joints a DoF mask
    /// disables): no velocity, and the dynamics solved on the others alone.
    locked: Vec<bool>,
    integrator: Integrator,
    gravity: Vector3<f64>,
    timestep: f64,
    /// Motor torques of the last step.
    torques: Vec<f64>,
    /// Σ |τᵢ·Δqᵢ| of the last controlled step (J).
    work_abs: f64,
    ground: Option<GroundContact>,
    /// Contact forces of the last step, per `ground.points` entry (normal, two tangents).
    contact_forces: Vec<[f64; 3]>,
    jacobian: Jacobian,
}

impl ArticulatedRobot {
    /// The robot at rest in its rest pose, stepped by `timestep` seconds under `gravity`.
    pub fn new(
        model: &RobotModel,
        timestep: f64,
        gravity: Vector3<f64>,
    ) -> Result<ArticulatedRobot, SimError> {
        if !(timestep.is_finite() && timestep > 0.0) {
            return Err(SimError::InvalidParameter {
                field: "timestep",
                value: timestep,
                why: "must be positive",
            });
        }
        let n = model.dof();
        let (lower, upper) = model
            .actuated_joints()
            .iter()
            .map(|&j| {
                model
                    .joint(j)
                    .limits
                    .as_ref()
                    .map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper))
            })
            .unzip();
        let (max_velocity, max_effort) = model
            .actuated_joints()
            .iter()
            .map(|&j| {
                model
                    .joint(j)
                    .limits
                    .as_ref()
                    .map_or((f64::INFINITY, f64::INFINITY), |l| (l.velocity, l.effort))
            })
            .unzip();
        let dynamics = InverseDynamics::new(model);
        let rest_mass = dynamics.mass_matrix(model.rest_pose())?;
        let rest_inertia = (0..n).map(|i| rest_mass[(i, i)]).collect();
        Ok(ArticulatedRobot {
            max_velocity,
            max_effort,
            rest_inertia,
            limits_on: true,
            locked: vec![false; n],
            integrator: Integrator::default(),
            frames: dynamics.kinematics().frames_buffer(),
            dynamics,
            mass: DMatrix::zeros(n, n),
            q: model.rest_pose().to_vec(),
            v: vec![0.0; n],
            q_prev: model.rest_pose().to_vec(),
            lower,
            upper,
            gravity,
            timestep,
            torques: vec![0.0; n],
            work_abs: 0.0,
            ground: None,
            contact_forces: Vec::new(),
            jacobian: Jacobian::zeros(n),
        })
    }

    /// Turn the joint position limits (inelastic stops, the motors' target clamp) on or off
    /// (on by default; off for checks of the bare dynamics).
    pub fn set_limits(&mut self, on: bool) {
        self.limits_on = on;
    }

    /// Weld the joints a mask disables at their current positions (they keep them, with
    /// zero velocity; the others move as the robot with those joints fixed).
    pub fn lock_disabled(&mut self, mask: &praxis_robot::DofMask) {
        for (i, l) in self.locked.iter_mut().enumerate() {
            *l = !mask.is_enabled(i);
            if *l {
                self.v[i] = 0.0;
            }
        }
    }

    /// Choose the integrator of [`ArticulatedRobot::step_controlled`].
    pub fn set_integrator(&mut self, integrator: Integrator) {
        self.integrator = integrator;
    }

    /// Joint accelerations M(q)⁻¹(τ − bias(q, v)) (forward dynamics).
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<DVector<f64>, SimError> {
        let bias = self.dynamics.mass_matrix_and_bias(
            q,
            v,
            &self.gravity,
            &mut self.frames,
            &mut self.mass,
        )?;
        solve_unlocked(&self.mass, &self.locked, tau, &bias)
    }

    /// Kinetic plus potential energy of the current state (J; potential zero at the base).
    pub fn energy(&self) -> Result<f64, SimError> {
        Ok(self.dynamics.kinetic_energy(&self.q, &self.v)?
            + self.dynamics.potential_energy(&self.q, &self.gravity)?)
    }

    /// One step under praxis's [`JointController`] (the law `SimRobot` applies on rapier):
    /// in position or velocity mode each joint's commanded acceleration a*, turned into
    /// τ = bias + s·M(q)a* (computed torque; s ≤ 1 keeps every joint within its effort
    /// limit; the bias holds gravity only with `gravity_compensation`) or gᵢ + Mᵢᵢ(rest)·a*ᵢ
    /// (independent loops); in torque mode the targets are the torques, held over the step
    /// and integrated by the chosen [`Integrator`]. Returns the step's signed joint work
    /// Σ τ·Δq (J; for semi-implicit Euler Σ τ·ω·Δt with the step's final ω).
    pub fn step_controlled(
        &mut self,
        targets: &[f64],
        controller: &JointController,
    ) -> Result<f64, SimError> {
        let n = self.q.len();
        check_vector("targets", targets, n)?;
        let dt = self.timestep;
        let bias = self.dynamics.mass_matrix_and_bias(
            &self.q,
            &self.v,
            &self.gravity,
            &mut self.frames,
            &mut self.mass,
        )?;
        let accel: Vec<Option<f64>> = (0..n)
            .map(|i| {
                controller.acceleration(targets[i], self.q[i], self.v[i], self.max_velocity[i], dt)
            })
            .collect();
        let g = if controller.gravity_compensation {
            self.gravity
        } else {
            Vector3::zeros()
        };
        let mut tau = vec![0.0; n];
        match controller.coupling {
            _ if accel.iter().all(Option::is_none) => tau.copy_from_slice(targets),
            Coupling::Independent => {
                let gravity = if controller.gravity_compensation {
                    self.dynamics.gravity_torques(&self.q, &g)?
                } else {
                    vec![0.0; n]
                };
                for i in 0..n {
                    tau[i] = accel[i].map_or(targets[i], |a| gravity[i] + self.rest_inertia[i] * a);
                }
            }
            Coupling::ComputedTorque => {
                let a = DVector::from_iterator(n, accel.iter().map(|a| a.unwrap_or(0.0)));
                let inertial = &self.mass * a;
                let controller_bias = if controller.gravity_compensation {
                    bias.clone()
                } else {
                    let zero = vec![0.0; n];
                    self.dynamics.torques(&self.q, &self.v, &zero, &g)?
                };
                let scale = effort_scale(
                    (0..n)
                        .filter(|&i| accel[i].is_some())
                        .map(|i| (inertial[i], controller_bias[i], self.max_effort[i])),
                );
                for i in 0..n {
                    tau[i] = match accel[i] {
                        Some(_) => controller_bias[i] + scale * inertial[i],
                        None => targets[i],
                    };
                }
            }
        }
        for (t, limit) in tau.iter_mut().zip(&self.max_effort) {
            *t = t.clamp(-limit, *limit);
        }
        self.q_prev.copy_from_slice(&self.q);
        match self.integrator {
            Integrator::SemiImplicitEuler => {
                let accel = solve_unlocked(&self.mass, &self.locked, &tau, &bias)?;
                for i in 0..n {
                    self.v[i] += dt * accel[i];
                    self.q[i] += dt * self.v[i];
                }
            }
            Integrator::RungeKutta4 => {
                let (q0, v0) = (self.q.clone(), self.v.clone());
                let shift = |x: &[f64], d: &[f64], h: f64| -> Vec<f64> {
                    x.iter().zip(d).map(|(a, b)| a + h * b).collect()
                };
                let a1 = self.forward_dynamics(&q0, &v0, &tau)?;
                let (q1, v1) = (
                    shift(&q0, &v0, dt / 2.0),
                    shift(&v0, a1.as_slice(), dt / 2.0),
                );
                let a2 = self.forward_dynamics(&q1, &v1, &tau)?;
                let (q2, v2) = (
                    shift(&q0, &v1, dt / 2.0),
                    shift(&v0, a2.as_slice(), dt / 2.0),
                );
                let a3 = self.forward_dynamics(&q2, &v2, &tau)?;
                let (q3, v3) = (shift(&q0, &v2, dt), shift(&v0, a3.as_slice(), dt));
                let a4 = self.forward_dynamics(&q3, &v3, &tau)?;
                for i in 0..n {
                    self.q[i] = q0[i] + dt / 6.0 * (v0[i] + 2.0 * v1[i] + 2.0 * v2[i] + v3[i]);
                    self.v[i] = v0[i] + dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
                }
            }
        }
        // The work of torques held over the step: τ·Δq, exact for either integrator.
        let mut work = 0.0;
        self.work_abs = 0.0;
        for (i, t) in tau.iter().enumerate() {
            work += t * (self.q[i] - self.q_prev[i]);
            self.work_abs += (t * (self.q[i] - self.q_prev[i])).abs();
        }
        self.torques.copy_from_slice(&tau);
        self.finish_step()?;
        Ok(work)
    }

    /// After a step's integration: joints past a position limit stop on it (when limits are
    /// on), and a non-finite state is a blow-up.
    fn finish_step(&mut self) -> Result<(), SimError> {
        for i in 0..self.q.len() {
            if self.limits_on && (self.q[i] < self.lower[i] || self.q[i] > self.upper[i]) {
                self.q[i] = self.q[i].clamp(self.lower[i], self.upper[i]);
                self.v[i] = 0.0;
            }
        }
        match (0..self.q.len()).find(|&i| !(self.q[i].is_finite() && self.v[i].is_finite())) {
            Some(i) => Err(SimError::NonFinite {
                joint: format!("joint {i}"),
                steps: 0,
            }),
            None => Ok(()),
        }
    }

    /// Add (or remove) the compliant ground.
    pub fn set_ground(&mut self, ground: Option<GroundContact>) {
        self.contact_forces = vec![[0.0; 3]; ground.as_ref().map_or(0, |g| g.points.len())];
        self.ground = ground;
    }

    /// The ground's normal force on each link of [`GroundContact::points`] in the last
    /// step (N; 0 where it did not touch).
    pub fn ground_forces(&self) -> Vec<f64> {
        self.contact_forces.iter().map(|f| f[0]).collect()
    }

    /// Joint positions (rad or m), in joint-vector order.
    pub fn positions(&self) -> &[f64] {
        &self.q
    }

    /// Joint positions at the start of the last step (after [`ArticulatedRobot::set_state`]:
    /// the positions set). PyBullet reports link poses from these: its cached link
    /// transforms are updated before a step's positions are, so they lag one step behind.
    pub fn previous_positions(&self) -> &[f64] {
        &self.q_prev
    }

    /// Joint velocities (rad/s or m/s).
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }

    /// The motor torques of the last step (N·m or N).
    pub fn torques(&self) -> &[f64] {
        &self.torques
    }

    /// Σ |τᵢ·Δqᵢ| of the last [`ArticulatedRobot::step_controlled`] (J): the joints' work
    /// counted without sign, as `RobotState::step_energy_abs` on rapier (thesis Eq 3.9).
    pub fn step_energy_abs(&self) -> f64 {
        self.work_abs
    }

    /// The physics timestep (s).
    pub fn timestep(&self) -> f64 {
        self.timestep
    }

    /// Place the robot (as PyBullet's `resetJointState`): positions and velocities.
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError> {
        let n = self.q.len();
        check_vector("positions", q, n)?;
        check_vector("velocities", v, n)?;
        self.q.copy_from_slice(q);
        self.q_prev.copy_from_slice(q);
        self.v.copy_from_slice(v);
        self.torques.fill(0.0);
        self.contact_forces.iter_mut().for_each(|f| *f = [0.0; 3]);
        Ok(())
    }

    /// One step with the motors driving towards `targets`; returns the joint work of the
    /// step, Σ |τ·ω·Δt| (J).
    pub fn step(&mut self, targets: &[f64], motors: &VelocityMotors) -> Result<f64, SimError> {
        let n = self.q.len();
        check_vector("targets", targets, n)?;
        check_length("max_force", &motors.max_force, n)?;
        let dt = self.timestep;
        let bias = self.dynamics.mass_matrix_and_bias(
            &self.q,
            &self.v,
            &self.gravity,
            &mut self.frames,
            &mut self.mass,
        )?;
        let chol = cholesky(self.mass.clone())?;
        // Free motion v_free = v − Δt M⁻¹ bias; torques τ add Δt M⁻¹ τ.
        let v_free =
            DVector::from_column_slice(&self.v) - chol.solve(&DVector::from_vec(bias)) * dt;
        let wanted: Vec<f64> = (0..n)
            .map(|i| {
                let target = targets[i].clamp(self.lower[i], self.upper[i]);
                motors.position_gain * (target - self.q[i]) / dt + self.v[i]
                    - motors.velocity_gain * self.v[i]
            })
            .collect();
        let contacts = self.contact_rows(dt)?;
        let wanted_v = DVector::from_column_slice(&wanted);
        // Every motor within its force (the usual case): τ = M (wanted − v_free)/Δt and the
        // joints reach `wanted` exactly; otherwise the box-constrained solve.
        let all_free = &self.mass * (&wanted_v - &v_free) / dt;
        let within = all_free
            .iter()
            .zip(&motors.max_force)
            .all(|(t, l)| t.abs() <= *l);
        let (tau, v_new) = if contacts.is_empty() && within {
            self.contact_forces.iter_mut().for_each(|f| *f = [0.0; 3]);
            (all_free, wanted_v)
        } else {
            let a = chol.inverse() * dt;
            if contacts.is_empty() {
                let tau = box_solve(&a, &v_free, &wanted, &motors.max_force);
                let v_new = &v_free + &a * &tau;
                self.contact_forces.iter_mut().for_each(|f| *f = [0.0; 3]);
                (tau, v_new)
            } else {
                self.solve_with_contacts(&a, v_free, &wanted, &motors.max_force, contacts)
            }
        };
        let mut energy = 0.0;
        self.q_prev.copy_from_slice(&self.q);
        for i in 0..n {
            self.v[i] = v_new[i];
            self.q[i] += dt * v_new[i];
            self.torques[i] = tau[i];
            energy += (tau[i] * v_new[i] * dt).abs();
        }
        self.finish_step()?;
        Ok(energy)
    }
}

impl ArticulatedRobot {
    /// The ground's contact rows for the current state: per touching link, its lowest
    /// candidate point's normal row and two friction rows. Returns (link entry, rows).
    fn contact_rows(&mut self, dt: f64) -> Result<Vec<(usize, [Row; 3])>, SimError> {
        let Some(g) = &self.ground else {
            return Ok(Vec::new());
        };
        let kinematics = self.dynamics.kinematics();
        let mut out = Vec::new();
        for (entry, (link, candidates)) in g.points.iter().enumerate() {
            // The link frames of the current positions (left by the mass-matrix pass).
            let frame = self.frames[link.index()];
            let lowest = candidates
                .iter()
                .map(|p| (p, frame.transform_point(p)))
                .min_by(|a, b| a.1.z.total_cmp(&b.1.z));
            let Some((local, world)) = lowest else {
                continue;
            };
            let inside = (g.x.0..=g.x.1).contains(&world.x) && (g.y.0..=g.y.1).contains(&world.y);
            let penetration = g.height - world.z;
            if !inside || penetration <= 0.0 {
                continue;
            }
            kinematics.jacobian(&self.q, *link, local, &mut self.frames, &mut self.jacobian)?;
            let n = self.q.len();
            let jac = &self.jacobian;
            let row = |dir: Vector3<f64>| DVector::from_fn(n, |c, _| jac.linear(c).dot(&dir));
            // Friction per horizontal world axis (on panda-gym's sliding fingertips this
            // agrees better with PyBullet than Bullet's own sliding-direction frame did here).
            let (t1, t2) = (Vector3::x(), Vector3::y());
            // Implicit spring–damper: v_n' + f/(k·Δt + d) = k·penetration/(k·Δt + d).
            let soft = g.stiffness * dt + g.damping;
            let normal = Row {
                j: row(Vector3::z()),
                target: g.stiffness * penetration / soft,
                cfm: 1.0 / soft,
                lo: 0.0,
                hi: f64::INFINITY,
                friction_of: None,
            };
            let tangent = |dir| Row {
                j: row(dir),
                target: 0.0,
                cfm: 0.0,
                lo: 0.0,
                hi: 0.0,
                friction_of: Some((0, g.friction)),
            };
            out.push((entry, [normal, tangent(t1), tangent(t2)]));
        }
        Ok(out)
    }

    /// Motors and contacts together by projected Gauss–Seidel (motor rows, then each
    /// contact's normal and friction rows), warm-started from the last step's solution.
    fn solve_with_contacts(
        &mut self,
        a: &DMatrix<f64>,
        v_free: DVector<f64>,
        wanted: &[f64],
        limit: &[f64],
        contacts: Vec<(usize, [Row; 3])>,
    ) -> (DVector<f64>, DVector<f64>) {
        let n = wanted.len();
        let mut tau = DVector::from_column_slice(&self.torques);
        for i in 0..n {
            tau[i] = tau[i].clamp(-limit[i], limit[i]);
        }
        let mut forces: Vec<[f64; 3]> = contacts
            .iter()
            .map(|(e, _)| self.contact_forces[*e])
            .collect();
        // Joint-space response of each contact row: A jᵀ, and its effective inverse mass.
        let responses: Vec<[(DVector<f64>, f64); 3]> = contacts
            .iter()
            .map(|(_, rows)| {
                rows.clone().map(|r| {
                    let aj = a * &r.j;
                    let w = r.j.dot(&aj);
                    (aj, w)
                })
            })
            .collect();
        let mut v = &v_free + a * &tau;
        for (f, resp) in forces.iter().zip(&responses) {
            for k in 0..3 {
                v.axpy(f[k], &resp[k].0, 1.0);
            }
        }
        for _ in 0..CONTACT_SWEEPS {
            // The largest velocity change of a row in this sweep.
            let mut change: f64 = 0.0;
            for i in 0..n {
                let w = a[(i, i)];
                let new = (tau[i] + (wanted[i] - v[i]) / w).clamp(-limit[i], limit[i]);
                let d = new - tau[i];
                if d != 0.0 {
                    v.axpy(d, &a.column(i), 1.0);
                    tau[i] = new;
                    change = change.max((d * w).abs());
                }
            }
            for ((_, rows), (f, resp)) in contacts.iter().zip(forces.iter_mut().zip(&responses)) {
                for k in 0..3 {
                    let r = &rows[k];
                    let (lo, hi) = match r.friction_of {
                        Some((normal, mu)) => (-mu * f[normal], mu * f[normal]),
                        None => (r.lo, r.hi),
                    };
                    let u = r.j.dot(&v);
                    let new =
                        (f[k] + (r.target - u - r.cfm * f[k]) / (resp[k].1 + r.cfm)).clamp(lo, hi);
                    let d = new - f[k];
                    if d != 0.0 {
                        v.axpy(d, &resp[k].0, 1.0);
                        f[k] = new;
                        change = change.max((d * resp[k].1).abs());
                    }
                }
            }
            if change < CONTACT_RESIDUAL {
                break;
            }
        }
        self.contact_forces.iter_mut().for_each(|f| *f = [0.0; 3]);
        for ((e, _), f) in contacts.iter().zip(&forces) {
            self.contact_forces[*e] = *f;
        }
        (tau, v)
    }
}

/// The Cholesky factor of a mass matrix; one that is not positive definite (a physics
/// blow-up) is an error.
fn cholesky(m: DMatrix<f64>) -> Result<nalgebra::Cholesky<f64, nalgebra::Dyn>, SimError> {
    m.cholesky().ok_or_else(|| SimError::NonFinite {
        joint: "mass matrix (not positive definite)".into(),
        steps: 0,
    })
}

/// Joint accelerations M⁻¹(τ − bias) with the locked joints held still: the unlocked
/// joints' block of M solved alone, the locked joints' accelerations zero.
fn solve_unlocked(
    mass: &DMatrix<f64>,
    locked: &[bool],
    tau: &[f64],
    bias: &[f64],
) -> Result<DVector<f64>, SimError> {
    let free: Vec<usize> = (0..tau.len()).filter(|&i| !locked[i]).collect();
    let m = DMatrix::from_fn(free.len(), free.len(), |r, c| mass[(free[r], free[c])]);
    let rhs = DVector::from_iterator(free.len(), free.iter().map(|&i| tau[i] - bias[i]));
    let chol = cholesky(m)?;
    let a = chol.solve(&rhs);
    let mut out = DVector::zeros(tau.len());
    for (r, &i) in free.iter().enumerate() {
        out[i] = a[r];
    }
    Ok(out)
}

/// The torques τ, |τᵢ| ≤ limitᵢ, for which v_free + A τ reaches `wanted` on every joint whose
/// torque is within its limit; the others are held at ± their limit. Active set: solve for
/// all free joints, fix the one furthest beyond its limit at that limit, repeat.
fn box_solve(
    a: &DMatrix<f64>,
    v_free: &DVector<f64>,
    wanted: &[f64],
    limit: &[f64],
) -> DVector<f64> {
    let n = wanted.len();
    let mut tau = DVector::zeros(n);
    let mut free = vec![true; n];
    for _ in 0..=n {
        let idx: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
        if idx.is_empty() {
            break;
        }
        // A_ff τ_f = wanted_f − v_free_f − A_fc τ_c
        let mut m = DMatrix::zeros(idx.len(), idx.len());
        let mut rhs = DVector::zeros(idx.len());
        for (r, &i) in idx.iter().enumerate() {
            rhs[r] = wanted[i] - v_free[i];
            for k in (0..n).filter(|&k| !free[k]) {
                rhs[r] -= a[(i, k)] * tau[k];
            }
            for (c, &k) in idx.iter().enumerate() {
                m[(r, c)] = a[(i, k)];
            }
        }
        let Some(sol) = m.lu().solve(&rhs) else {
            break;
        };
        for (r, &i) in idx.iter().enumerate() {
            tau[i] = sol[r];
        }
        let worst = idx
            .iter()
            .copied()
            .filter(|&i| tau[i].abs() > limit[i])
            .max_by(|&i, &k| (tau[i].abs() / limit[i]).total_cmp(&(tau[k].abs() / limit[k])));
        match worst {
            None => break,
            Some(i) => {
                tau[i] = limit[i].copysign(tau[i]);
                free[i] = false;
            }
        }
    }
    tau
}

#[cfg(test)]
mod tests {
    use super::*;
    use praxis_robot::bundled;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    #[test]
    fn unsaturated_motors_close_the_position_gain_of_the_error_each_step() {
        let panda = bundled::panda();
        let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
        let q0 = arm.positions().to_vec();
        let motors = VelocityMotors::bullet(vec![1e6; 9]);
        // Holding still, the motor torques are gravity's (RNEA).
        arm.step(&q0, &motors).unwrap();
        let g = InverseDynamics::new(&panda)
            .gravity_torques(&q0, &G)
            .unwrap();
        for (t, g) in arm.torques().iter().zip(&g) {
            assert!((t - g).abs() < 1e-9 * (1.0 + g.abs()), "{t} vs {g}");
        }
        for (q, q0) in arm.positions().iter().zip(&q0) {
            assert!((q - q0).abs() < 1e-15);
        }
        let q0 = arm.positions().to_vec();
        let mut target = q0.clone();
        target[3] += 0.001;
        arm.step(&target, &motors).unwrap();
        // Every joint reaches v* exactly: joint 4 moves 10 % of its error, the rest hold still
        // against gravity.
        for (i, (&q, &q0)) in arm.positions().iter().zip(&q0).enumerate() {
            let expect = if i == 3 { 0.0001 } else { 0.0 };
            assert!((q - q0 - expect).abs() < 1e-12, "joint {i}: {}", q - q0);
        }
    }

    #[test]
    fn saturated_motors_push_with_their_limit_and_the_rest_still_track() {
        let panda = bundled::panda();
        let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
        let mut target = arm.positions().to_vec();
        target[0] += 1.0;
        let mut limits = vec![1e6; 9];
        limits[0] = 5.0;
        arm.step(&target, &VelocityMotors::bullet(limits)).unwrap();
        assert_eq!(arm.torques()[0], 5.0);
        assert!(arm.velocities()[0] > 0.0 && arm.velocities()[0] < 0.1 / 0.002);
        for i in 1..9 {
            assert!(
                arm.velocities()[i].abs() < 1e-9,
                "joint {i}: {}",
                arm.velocities()[i]
            );
        }
    }

    #[test]
    fn limits_stop_the_joint_and_bad_input_is_refused() {
        let panda = bundled::panda();
        let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
        let mut q = arm.positions().to_vec();
        q[3] = -0.0001; // joint 4's upper limit is 0
        let mut v = vec![0.0; 9];
        v[3] = 5.0;
        arm.set_state(&q, &v).unwrap();
        arm.step(&q, &VelocityMotors::bullet(vec![0.001; 9]))
            .unwrap();
        assert_eq!(arm.positions()[3], 0.0);
        assert_eq!(arm.velocities()[3], 0.0);
        assert!(
            arm.step(&q[..3], &VelocityMotors::bullet(vec![1.0; 9]))
                .is_err()
        );
        q[0] = f64::NAN;
        assert!(arm.set_state(&q, &v).is_err());
        assert!(ArticulatedRobot::new(&panda, 0.0, G).is_err());
    }

    #[test]
    fn a_ground_pushes_back_as_its_spring_and_friction_holds_the_point() {
        let panda = bundled::panda_gym();
        let tip = panda.link_id("panda_leftfinger").unwrap();
        let point = Point3::new(0.0, 0.01, 0.0548);
        let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
        let mut q = arm.positions().to_vec();
        q[..7].copy_from_slice(&[0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79]);
        q[7] = 0.0;
        q[8] = 0.0;
        arm.set_state(&q, &[0.0; 9]).unwrap();
        let fk = praxis_robot::KinematicTree::new(&panda);
        let mut frames = fk.frames_buffer();
        let start = fk
            .forward_link(&q, tip, &mut frames)
            .unwrap()
            .transform_point(&point);
        let k = 30000.0;
        arm.set_ground(Some(GroundContact {
            height: start.z + 0.003,
            x: (-1.0, 1.0),
            y: (-1.0, 1.0),
            points: vec![(tip, vec![point])],
            stiffness: k,
            damping: 1000.0,
            friction: 0.5,
        }));
        // The motors hold the pose against the ground 3 mm into the fingertip: at rest the
        // contact force is the spring's, k × penetration.
        let motors = VelocityMotors::bullet(vec![
            87.0, 87.0, 87.0, 87.0, 12.0, 120.0, 120.0, 170.0, 170.0,
        ]);
        for _ in 0..500 {
            arm.step(&q, &motors).unwrap();
        }
        let now = fk
            .forward_link(arm.positions(), tip, &mut frames)
            .unwrap()
            .transform_point(&point);
        let penetration = start.z + 0.003 - now.z;
        let force = arm.ground_forces()[0];
        assert!(penetration > 0.002 && penetration < 0.0031, "{penetration}");
        assert!(
            (force - k * penetration).abs() < 0.02 * force,
            "{force} vs {}",
            k * penetration
        );
        // Static friction holds the point sideways.
        assert!((now.x - start.x).abs() < 1e-3 && (now.y - start.y).abs() < 1e-3);
        // Without the ground there is no force.
        arm.set_ground(None);
        assert!(arm.ground_forces().is_empty());
    }
}
