//! A fixed-base robot simulated on its joint coordinates alone — no rapier bodies: the
//! mass matrix M(q) and the bias torques C(q, q̇) q̇ + g(q) come from praxis-robot's
//! recursive Newton–Euler algorithm ([`InverseDynamics`]), and each step is semi-implicit
//! Euler, v ← v + Δt M⁻¹(τ − bias), q ← q + Δt v.
//!
//! Its actuators are [`VelocityMotors`], the position motors of PyBullet
//! (`POSITION_CONTROL`), which panda-gym drives: each step every motor asks for the joint
//! velocity v* = k_p (q_target − q)/Δt + v + k_d (0 − v) (PyBullet's k_p = 0.1, k_d = 1,
//! the target clamped into the joint limits) with a torque no larger than its force limit.
//! The torques come from PyBullet's own iterative solve (projected Gauss–Seidel, up to 50
//! sweeps from zero; see `pgs.rs`), not from the exact solution of that box-constrained
//! problem: where motors saturate the two differ, and the difference grows into millimetres
//! of end effector over an episode, so praxis follows PyBullet's iterations (checked
//! against recorded panda-gym trajectories by `crates/praxis-env/tests/panda_gym_reach.rs`).
//!
//! Joint position limits are inelastic stops: a joint that would pass one stops on it.
//! The only contact is an optional compliant [`GroundContact`] (a table top touched at given
//! points of the links, as PyBullet's soft contacts with stiffness, damping and Coulomb
//! friction on PyBullet's friction cone); motors and contacts are solved together in the same
//! sweeps. An env that needs other contacts checks collisions kinematically.

//!
//! Its files: this one the robot, its state and its steps; `contact.rs` the ground's
//! contact rows; `pgs.rs` the projected Gauss–Seidel solve of motors and contacts;
//! `cholesky.rs` the dense symmetric positive definite kernels.

// The step's dense linear algebra indexes several per-joint vectors by the same joint.
#![allow(clippy::needless_range_loop)]

mod cholesky;
mod contact;
mod pgs;
#[cfg(test)]
mod tests;

use nalgebra::Point3;
use nalgebra::{DMatrix, DVector, Vector3};
use praxis_robot::{DynamicsWorkspace, Frame, InverseDynamics, Jacobian, LinkId, RobotModel};

pub use self::contact::GroundContact;
use self::contact::Row;
pub(crate) use self::pgs::{PGS_RESIDUAL, PGS_SWEEPS, dot, onto_cone};
use crate::error::{check_length, check_vector};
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

/// The buffers of a step, made once so that a step allocates nothing.
#[derive(Debug, Clone)]
struct Scratch {
    /// Bias torques C(q, q̇) q̇ + g(q) of the step's state.
    bias: Vec<f64>,
    /// The motors' wanted velocities v*.
    wanted: Vec<f64>,
    tau: Vec<f64>,
    /// Joint indices of a sub-problem.
    idx: Vec<usize>,
    /// A k × k symmetric positive definite sub-matrix and its Cholesky factor (row-major).
    sub: Vec<f64>,
    rhs: Vec<f64>,
    /// A = Δt M⁻¹ (for the contact solve).
    inverse: DMatrix<f64>,
    /// M⁻¹ row-major, as the factor's substitutions leave it.
    inverse_rows: Vec<f64>,
    /// The motor rows' effective masses 1/Aᵢᵢ.
    inv_w: Vec<f64>,
    v_free: DVector<f64>,
    v_new: DVector<f64>,
    /// Commanded accelerations of the joint controller (`None`: a torque command).
    accel: Vec<Option<f64>>,
    /// Per-joint vectors of the controller and of the Runge–Kutta stages.
    work: [Vec<f64>; 3],
    stages: [Vec<f64>; 4],
    zero: Vec<f64>,
}

impl Scratch {
    fn new(n: usize) -> Scratch {
        let z = || vec![0.0; n];
        Scratch {
            bias: z(),
            wanted: z(),
            tau: z(),
            idx: Vec::with_capacity(n),
            sub: vec![0.0; n * n],
            rhs: z(),
            inverse: DMatrix::zeros(n, n),
            inverse_rows: vec![0.0; n * n],
            inv_w: z(),
            v_free: DVector::zeros(n),
            v_new: DVector::zeros(n),
            accel: vec![None; n],
            work: [z(), z(), z()],
            stages: [z(), z(), z(), z()],
            zero: z(),
        }
    }
}

/// A fixed-base robot on its joint coordinates; see the module documentation.
#[derive(Debug, Clone)]
pub struct ArticulatedRobot {
    dynamics: InverseDynamics,
    ws: DynamicsWorkspace,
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
    /// The contact rows of each `ground.points` entry, and the entries touching this step.
    contact_rows: Vec<[Row; 3]>,
    touching: Vec<usize>,
    jacobian: Jacobian,
    scratch: Scratch,
    /// The actuated joints' names (for errors).
    joint_names: Vec<String>,
    /// Steps since construction or the last `set_state` (for errors).
    steps: u64,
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
            ws: dynamics.workspace(),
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
            contact_rows: Vec::new(),
            touching: Vec::new(),
            jacobian: Jacobian::zeros(n),
            scratch: Scratch::new(n),
            joint_names: model
                .actuated_joints()
                .iter()
                .map(|&j| model.joint(j).name.clone())
                .collect(),
            steps: 0,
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

    /// M(q) and the bias torques of state (q, v) into `self.mass` and the scratch.
    fn dynamics_at(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError> {
        self.dynamics.mass_matrix_and_bias(
            q,
            v,
            &self.gravity,
            &mut self.ws,
            &mut self.mass,
            &mut self.scratch.bias,
        )?;
        Ok(())
    }

    /// [`ArticulatedRobot::dynamics_at`] of the current state.
    fn dynamics_now(&mut self) -> Result<(), SimError> {
        let q = std::mem::take(&mut self.q);
        let v = std::mem::take(&mut self.v);
        let done = self.dynamics_at(&q, &v);
        self.q = q;
        self.v = v;
        done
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
    /// Σ τ·Δq (J; for semi-implicit Euler Σ τ·ω·Δt with the step's final ω). Allocates
    /// nothing.
    pub fn step_controlled(
        &mut self,
        targets: &[f64],
        controller: &JointController,
    ) -> Result<f64, SimError> {
        let n = self.q.len();
        check_vector("targets", targets, n)?;
        let dt = self.timestep;
        self.dynamics_now()?;
        let s = &mut self.scratch;
        for i in 0..n {
            s.accel[i] =
                controller.acceleration(targets[i], self.q[i], self.v[i], self.max_velocity[i], dt);
        }
        let g = if controller.gravity_compensation {
            self.gravity
        } else {
            Vector3::zeros()
        };
        let [held, inertial, _] = &mut s.work;
        let model_based = s.accel.iter().any(Option::is_some);
        match controller.coupling {
            _ if !model_based => {}
            Coupling::Independent => {
                if controller.gravity_compensation {
                    self.dynamics
                        .bias_into(&self.q, &s.zero, &g, &mut self.ws, held)?;
                } else {
                    held.fill(0.0);
                }
                for i in 0..n {
                    inertial[i] = self.rest_inertia[i] * s.accel[i].unwrap_or(0.0);
                }
            }
            Coupling::ComputedTorque => {
                for i in 0..n {
                    inertial[i] = (0..n)
                        .map(|k| self.mass[(i, k)] * s.accel[k].unwrap_or(0.0))
                        .sum();
                }
                if controller.gravity_compensation {
                    held.copy_from_slice(&s.bias);
                } else {
                    self.dynamics
                        .bias_into(&self.q, &self.v, &g, &mut self.ws, held)?;
                }
            }
        }
        controller.torques(
            &s.accel,
            targets,
            held,
            inertial,
            &self.max_effort,
            &mut s.tau,
        );
        self.q_prev.copy_from_slice(&self.q);
        match self.integrator {
            Integrator::SemiImplicitEuler => {
                self.scratch.solve_unlocked(&self.mass, &self.locked, 0)?;
                let accel = &self.scratch.stages[0];
                for i in 0..n {
                    self.v[i] += dt * accel[i];
                    self.q[i] += dt * self.v[i];
                }
            }
            Integrator::RungeKutta4 => self.runge_kutta(dt)?,
        }
        // The work of torques held over the step: τ·Δq, exact for either integrator.
        let mut work = 0.0;
        self.work_abs = 0.0;
        for (i, t) in self.scratch.tau.iter().enumerate() {
            work += t * (self.q[i] - self.q_prev[i]);
            self.work_abs += (t * (self.q[i] - self.q_prev[i])).abs();
        }
        self.torques.copy_from_slice(&self.scratch.tau);
        self.finish_step()?;
        Ok(work)
    }

    /// Classic fourth-order Runge–Kutta from (q, v) under the scratch's torques: stage k's
    /// accelerations in `stages[k]`.
    fn runge_kutta(&mut self, dt: f64) -> Result<(), SimError> {
        let n = self.q.len();
        let mut qs = std::mem::take(&mut self.scratch.work[0]);
        let mut vs = std::mem::take(&mut self.scratch.work[1]);
        let mut sum = std::mem::take(&mut self.scratch.work[2]);
        qs.copy_from_slice(&self.q);
        vs.copy_from_slice(&self.v);
        sum.fill(0.0);
        let mut result = Ok(());
        for stage in 0..4 {
            // Stage k's state: q + c·v_{k−1}, v + c·a_{k−1} (c = Δt/2, Δt/2, Δt).
            if stage > 0 {
                let c = if stage == 3 { dt } else { dt / 2.0 };
                let a = &self.scratch.stages[stage - 1];
                for i in 0..n {
                    qs[i] = self.q[i] + c * vs[i];
                    vs[i] = self.v[i] + c * a[i];
                }
            }
            result = self
                .dynamics_at(&qs, &vs)
                .and_then(|()| self.scratch.solve_unlocked(&self.mass, &self.locked, stage));
            if result.is_err() {
                break;
            }
            let weight = if stage == 1 || stage == 2 { 2.0 } else { 1.0 };
            for i in 0..n {
                sum[i] += weight * vs[i];
            }
        }
        if result.is_ok() {
            let a = &self.scratch.stages;
            for i in 0..n {
                self.q[i] += dt / 6.0 * sum[i];
                self.v[i] += dt / 6.0 * (a[0][i] + 2.0 * a[1][i] + 2.0 * a[2][i] + a[3][i]);
            }
        }
        self.scratch.work[0] = qs;
        self.scratch.work[1] = vs;
        self.scratch.work[2] = sum;
        result
    }

    /// After a step's integration: joints past a position limit stop on it (when limits are
    /// on), and a non-finite state is a blow-up.
    fn finish_step(&mut self) -> Result<(), SimError> {
        self.steps += 1;
        for i in 0..self.q.len() {
            if self.limits_on && (self.q[i] < self.lower[i] || self.q[i] > self.upper[i]) {
                self.q[i] = self.q[i].clamp(self.lower[i], self.upper[i]);
                self.v[i] = 0.0;
            }
        }
        match (0..self.q.len()).find(|&i| !(self.q[i].is_finite() && self.v[i].is_finite())) {
            Some(i) => Err(SimError::NonFinite {
                joint: self.joint_names[i].clone(),
                steps: self.steps,
            }),
            None => Ok(()),
        }
    }

    /// Add (or remove) the compliant ground.
    pub fn set_ground(&mut self, ground: Option<GroundContact>) {
        let entries = ground.as_ref().map_or(0, |g| g.points.len());
        let n = self.q.len();
        self.contact_forces = vec![[0.0; 3]; entries];
        self.contact_rows = (0..entries)
            .map(|_| [Row::new(n), Row::new(n), Row::new(n)])
            .collect();
        self.touching = Vec::with_capacity(entries);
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
        self.steps = 0;
        Ok(())
    }

    /// One step with the motors driving towards `targets`; returns the joint work of the
    /// step, Σ |τ·ω·Δt| (J). Allocates nothing.
    pub fn step(&mut self, targets: &[f64], motors: &VelocityMotors) -> Result<f64, SimError> {
        self.begin_motor_step(targets, motors)?;
        for sweep in 0..PGS_SWEEPS {
            if self.pgs_sweep(sweep, &motors.max_force) <= PGS_RESIDUAL {
                break;
            }
        }
        self.end_motor_step()
    }

    /// A motor step up to its solve: the dynamics of the current state, the motors' wanted
    /// velocities, the ground's contact rows and the solver's set-up (`pgs_prepare`).
    pub(crate) fn begin_motor_step(
        &mut self,
        targets: &[f64],
        motors: &VelocityMotors,
    ) -> Result<(), SimError> {
        let n = self.q.len();
        check_vector("targets", targets, n)?;
        check_length("max_force", &motors.max_force, n)?;
        let dt = self.timestep;
        self.dynamics_now()?;
        for i in 0..n {
            let target = targets[i].clamp(self.lower[i], self.upper[i]);
            self.scratch.wanted[i] = motors.position_gain * (target - self.q[i]) / dt + self.v[i]
                - motors.velocity_gain * self.v[i];
        }
        self.find_contacts(dt)?;
        self.pgs_prepare(dt)
    }

    /// The link frames (base frame) of the current positions, as the step's dynamics left
    /// them (valid between `begin_motor_step` and `end_motor_step`).
    pub(crate) fn link_frames(&self) -> &[Frame] {
        self.ws.frames()
    }

    /// The Jacobian (base frame) of the point `local` fixed in `link`, at the current
    /// positions.
    pub(crate) fn point_jacobian(
        &mut self,
        link: LinkId,
        local: &Point3<f64>,
    ) -> Result<&Jacobian, SimError> {
        // The step's dynamics left every link frame of the current positions.
        self.dynamics.kinematics().jacobian_at_frames(
            link,
            local,
            self.ws.frames(),
            &mut self.jacobian,
        )?;
        Ok(&self.jacobian)
    }

    /// The solve's A = Δt M⁻¹ and the velocities being solved (between
    /// `begin_motor_step` and `end_motor_step`).
    pub(crate) fn solver_state(&mut self) -> (&DMatrix<f64>, &mut DVector<f64>) {
        (&self.scratch.inverse, &mut self.scratch.v_new)
    }

    /// A motor step after its solve: the solved velocities integrated; the joint work.
    pub(crate) fn end_motor_step(&mut self) -> Result<f64, SimError> {
        let n = self.q.len();
        let dt = self.timestep;
        let mut energy = 0.0;
        self.q_prev.copy_from_slice(&self.q);
        let s = &self.scratch;
        for i in 0..n {
            self.v[i] = s.v_new[i];
            self.q[i] += dt * s.v_new[i];
            self.torques[i] = s.tau[i];
            energy += (s.tau[i] * s.v_new[i] * dt).abs();
        }
        self.finish_step()?;
        Ok(energy)
    }
}
