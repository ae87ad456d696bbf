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
//! sweeps from zero; see `solve_pgs`), not from the exact solution of that box-constrained
//! problem: where motors saturate the two differ, and the difference grows into millimetres
//! of end effector over an episode, so praxis follows PyBullet's iterations (checked
//! against recorded panda-gym trajectories by `crates/praxis-env/tests/panda_gym_reach.rs`).
//!
//! Joint position limits are inelastic stops: a joint that would pass one stops on it.
//! The only contact is an optional compliant [`GroundContact`] (a table top touched at given
//! points of the links, as PyBullet's soft contacts with stiffness, damping and Coulomb
//! friction on PyBullet's friction cone); motors and contacts are solved together in the same
//! sweeps. An env that needs other contacts checks collisions kinematically.

// The step's dense linear algebra indexes several per-joint vectors by the same joint.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector, Point3, Vector3};
use praxis_robot::{DynamicsWorkspace, InverseDynamics, Jacobian, LinkId, RobotModel};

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

/// A compliant horizontal surface the robot can press on: the half-space below `height`
/// (robot base frame) within the rectangle `x` × `y`, touched at the lowest of each link's
/// candidate points. The normal force is the implicit spring–damper
/// f = k·(penetration after the step) − d·(normal velocity) ≥ 0, friction is Coulomb's
/// on the cone |fₜ| ≤ μ f (the two horizontal axes solved together, as PyBullet's
/// implicit cone friction).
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
    /// Gap (m) within which a point above the surface is already a contact: a speculative
    /// one, whose normal force only stops it from closing more than the gap in one step
    /// (Bullet's contact breaking threshold; 0: only touching points are contacts).
    pub speculative: f64,
}

/// Projected Gauss–Seidel sweeps per step at most (PyBullet's default `numSolverIterations`).
const PGS_SWEEPS: usize = 50;
/// The sweeps stop once the largest squared velocity change of a row in a sweep is at most
/// this ((m/s)² or (rad/s)²; PyBullet's default `solverResidualThreshold`, which Bullet
/// compares with the squared change).
const PGS_RESIDUAL: f64 = 1e-7;

/// One contact row: v' · j = target (with compliance `cfm`); `aj` = A jᵀ is the joint-space
/// response to a unit force and `w` = j·A jᵀ its inverse effective mass.
#[derive(Debug, Clone)]
struct Row {
    j: DVector<f64>,
    aj: DVector<f64>,
    w: f64,
    target: f64,
    cfm: f64,
}

impl Row {
    fn new(n: usize) -> Row {
        Row {
            j: DVector::zeros(n),
            aj: DVector::zeros(n),
            w: 0.0,
            target: 0.0,
            cfm: 0.0,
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
        Ok(())
    }

    /// One step with the motors driving towards `targets`; returns the joint work of the
    /// step, Σ |τ·ω·Δt| (J). Allocates nothing.
    pub fn step(&mut self, targets: &[f64], motors: &VelocityMotors) -> Result<f64, SimError> {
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
        self.solve_pgs(&motors.max_force, dt)?;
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

    /// The ground's contact rows for the current state, into `contact_rows`: per touching
    /// link (listed in `touching`), its lowest candidate point's normal row and two
    /// friction rows.
    fn find_contacts(&mut self, dt: f64) -> Result<(), SimError> {
        self.touching.clear();
        let Some(g) = &self.ground else {
            return Ok(());
        };
        let kinematics = self.dynamics.kinematics();
        for (entry, (link, candidates)) in g.points.iter().enumerate() {
            // The link frames of the current positions (left by the mass-matrix pass).
            let frame = self.ws.frames()[link.index()];
            let lowest = candidates
                .iter()
                .map(|p| (p, frame.transform_point(p)))
                .min_by(|a, b| a.1.z.total_cmp(&b.1.z));
            let Some((local, world)) = lowest else {
                continue;
            };
            let inside = (g.x.0..=g.x.1).contains(&world.x) && (g.y.0..=g.y.1).contains(&world.y);
            let penetration = g.height - world.z;
            if !inside || penetration <= -g.speculative.max(0.0) {
                continue;
            }
            kinematics.jacobian(
                &self.q,
                *link,
                local,
                self.ws.frames_mut(),
                &mut self.jacobian,
            )?;
            // Friction along the world's horizontal axes (PyBullet's frame for a horizontal
            // contact normal).
            // Implicit spring–damper: v_n' + f/(k·Δt + d) = k·penetration/(k·Δt + d); a point
            // still above the surface by a gap h: v_n' + f/(k·Δt + d) = −h/Δt (as Bullet).
            let soft = g.stiffness * dt + g.damping;
            let rows = &mut self.contact_rows[entry];
            for (k, (row, dir)) in rows
                .iter_mut()
                .zip([Vector3::z(), Vector3::x(), Vector3::y()])
                .enumerate()
            {
                for c in 0..self.q.len() {
                    row.j[c] = self.jacobian.linear(c).dot(&dir);
                }
                if k == 0 {
                    row.target = if penetration > 0.0 {
                        g.stiffness * penetration / soft
                    } else {
                        penetration / dt
                    };
                    row.cfm = 1.0 / soft;
                } else {
                    row.target = 0.0;
                    row.cfm = 0.0;
                }
            }
            self.touching.push(entry);
        }
        Ok(())
    }

    /// Motors and contacts together by PyBullet's projected Gauss–Seidel (Bullet's
    /// `btMultiBodyConstraintSolver`), into the scratch's `tau` and `v_new`, on A = Δt M⁻¹
    /// from zero forces: per sweep the motor rows (in reverse joint order on even sweeps,
    /// forward on odd ones), then every contact's normal row, then its two friction rows
    /// together, projected onto the friction cone |fₜ| ≤ μ fₙ (Bullet's implicit cone
    /// friction: forces outside it scaled onto it); at most [`PGS_SWEEPS`] sweeps, ending
    /// once no row's velocity changes by more than √[`PGS_RESIDUAL`] in a sweep. Not the
    /// exact solution of the box-constrained problem: PyBullet's, to its iterations
    /// (panda-gym's motion depends on them).
    fn solve_pgs(&mut self, limit: &[f64], dt: f64) -> Result<(), SimError> {
        let n = self.q.len();
        let s = &mut self.scratch;
        // A = Δt M⁻¹ column by column from one Cholesky factor, and the free motion
        // v_free = v − A·bias.
        for r in 0..n {
            for c in 0..n {
                s.sub[r * n + c] = self.mass[(r, c)];
            }
        }
        spd_factor(&mut s.sub, n)?;
        for c in 0..n {
            s.rhs.fill(0.0);
            s.rhs[c] = 1.0;
            spd_substitute(&s.sub, n, &mut s.rhs);
            for r in 0..n {
                s.inverse[(r, c)] = dt * s.rhs[r];
            }
        }
        let a = &s.inverse;
        for r in 0..n {
            s.v_free[r] = self.v[r] - (0..n).map(|c| a[(r, c)] * s.bias[c]).sum::<f64>();
        }
        for &e in &self.touching {
            for row in &mut self.contact_rows[e] {
                row.aj.gemv(1.0, a, &row.j, 0.0);
                row.w = row.j.dot(&row.aj);
            }
        }
        let mu = self.ground.as_ref().map_or(0.0, |g| g.friction);
        s.tau.fill(0.0);
        self.contact_forces.iter_mut().for_each(|f| *f = [0.0; 3]);
        let v = &mut s.v_new;
        v.copy_from(&s.v_free);
        for sweep in 0..PGS_SWEEPS {
            // The largest squared velocity change of a row in this sweep.
            let mut residual: f64 = 0.0;
            // A's columns as slices (column-major storage): the hot loop on plain arrays.
            let columns = a.as_slice();
            let vs = v.as_mut_slice();
            for k in 0..n {
                let i = if sweep % 2 == 1 { k } else { n - 1 - k };
                let column = &columns[i * n..(i + 1) * n];
                let w = column[i];
                let new = (s.tau[i] + (s.wanted[i] - vs[i]) / w).clamp(-limit[i], limit[i]);
                let d = new - s.tau[i];
                if d != 0.0 {
                    for (x, c) in vs.iter_mut().zip(column) {
                        *x += d * c;
                    }
                    s.tau[i] = new;
                    residual = residual.max((d * w).powi(2));
                }
            }
            for &e in &self.touching {
                let f = &mut self.contact_forces[e];
                let r = &self.contact_rows[e][0];
                let u = r.j.dot(v);
                let new = (f[0] + (r.target - u - r.cfm * f[0]) / (r.w + r.cfm)).max(0.0);
                let d = new - f[0];
                if d != 0.0 {
                    v.axpy(d, &r.aj, 1.0);
                    f[0] = new;
                    residual = residual.max((d * r.w).powi(2));
                }
            }
            for &e in &self.touching {
                let f = &mut self.contact_forces[e];
                let [_, ra, rb] = &self.contact_rows[e];
                // Both rows' unprojected forces from the same velocities, then the cone.
                let sum_a = f[1] + (ra.target - ra.j.dot(v)) / ra.w;
                let sum_b = f[2] + (rb.target - rb.j.dot(v)) / rb.w;
                let limit = mu * f[0];
                let norm = sum_a.hypot(sum_b);
                let (fa, fb) = if norm <= limit {
                    (sum_a, sum_b)
                } else if limit > 0.0 {
                    (sum_a * limit / norm, sum_b * limit / norm)
                } else {
                    (0.0, 0.0)
                };
                let (da, db) = (fa - f[1], fb - f[2]);
                v.axpy(da, &ra.aj, 1.0);
                v.axpy(db, &rb.aj, 1.0);
                f[1] = fa;
                f[2] = fb;
                residual = residual.max((da * ra.w + db * rb.w).powi(2));
            }
            if residual <= PGS_RESIDUAL {
                break;
            }
        }
        Ok(())
    }
}

impl Scratch {
    /// Joint accelerations M⁻¹(τ − bias) of the scratch's torques and bias into
    /// `stages[out]`, the locked joints held still: the unlocked joints' block of M solved
    /// alone, the locked joints' accelerations zero.
    fn solve_unlocked(
        &mut self,
        mass: &DMatrix<f64>,
        locked: &[bool],
        out: usize,
    ) -> Result<(), SimError> {
        self.idx.clear();
        self.idx.extend((0..locked.len()).filter(|&i| !locked[i]));
        let k = self.idx.len();
        for (r, &i) in self.idx.iter().enumerate() {
            self.rhs[r] = self.tau[i] - self.bias[i];
            for (c, &j) in self.idx.iter().enumerate() {
                self.sub[r * k + c] = mass[(i, j)];
            }
        }
        spd_solve(&mut self.sub[..k * k], k, &mut self.rhs[..k])?;
        let a = &mut self.stages[out];
        a.fill(0.0);
        for (r, &i) in self.idx.iter().enumerate() {
            a[i] = self.rhs[r];
        }
        Ok(())
    }
}

/// Cholesky factor L (Lᵀ L = A, lower triangle, row-major) of a k × k symmetric positive
/// definite matrix in place; a matrix that is not (a physics blow-up) is an error.
fn spd_factor(a: &mut [f64], k: usize) -> Result<(), SimError> {
    for j in 0..k {
        let mut d = a[j * k + j];
        for p in 0..j {
            d -= a[j * k + p] * a[j * k + p];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(SimError::NonFinite {
                joint: "mass matrix (not positive definite)".into(),
                steps: 0,
            });
        }
        let d = d.sqrt();
        a[j * k + j] = d;
        for i in j + 1..k {
            let mut x = a[i * k + j];
            for p in 0..j {
                x -= a[i * k + p] * a[j * k + p];
            }
            a[i * k + j] = x / d;
        }
    }
    Ok(())
}

/// Solve L Lᵀ x = b in place with the factor of [`spd_factor`].
fn spd_substitute(l: &[f64], k: usize, b: &mut [f64]) {
    for i in 0..k {
        let mut x = b[i];
        for p in 0..i {
            x -= l[i * k + p] * b[p];
        }
        b[i] = x / l[i * k + i];
    }
    for i in (0..k).rev() {
        let mut x = b[i];
        for p in i + 1..k {
            x -= l[p * k + i] * b[p];
        }
        b[i] = x / l[i * k + i];
    }
}

/// Solve A x = b in place for a symmetric positive definite A (overwritten by its factor).
fn spd_solve(a: &mut [f64], k: usize, b: &mut [f64]) -> Result<(), SimError> {
    spd_factor(a, k)?;
    spd_substitute(a, k, b);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use praxis_robot::bundled;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    /// What PyBullet's sweeps leave of a row's velocity error: they stop once a sweep changes
    /// no row's velocity by more than √PGS_RESIDUAL (≈ 3·10⁻⁴ rad/s).
    const PGS_TOLERANCE: f64 = 1e-3;

    #[test]
    fn unsaturated_motors_close_the_position_gain_of_the_error_each_step() {
        let panda = bundled::panda();
        let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
        let q0 = arm.positions().to_vec();
        let motors = VelocityMotors::bullet(vec![1e6; 9]);
        // Holding still, the motor torques are gravity's (RNEA), to the sweeps' tolerance.
        arm.step(&q0, &motors).unwrap();
        let g = InverseDynamics::new(&panda)
            .gravity_torques(&q0, &G)
            .unwrap();
        for (t, g) in arm.torques().iter().zip(&g) {
            assert!((t - g).abs() < 0.1, "{t} vs {g}");
        }
        for v in arm.velocities() {
            assert!(v.abs() < PGS_TOLERANCE, "{v}");
        }
        let q0 = arm.positions().to_vec();
        let v0 = arm.velocities().to_vec();
        let mut target = q0.clone();
        target[3] += 0.001;
        arm.step(&target, &motors).unwrap();
        // Every joint reaches v* = k_p·error/Δt + v − k_d·v: joint 4 moves 10 % of its error,
        // the rest hold still against gravity.
        for (i, &v) in arm.velocities().iter().enumerate() {
            let wanted = 0.1 * (target[i] - q0[i]) / 0.002;
            assert!(
                (v - wanted).abs() < PGS_TOLERANCE,
                "joint {i}: {v} vs {wanted} (was {})",
                v0[i]
            );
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
                arm.velocities()[i].abs() < PGS_TOLERANCE,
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
            speculative: 0.0,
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

    #[test]
    fn a_speculative_contact_brakes_a_point_closing_fast_and_leaves_one_at_rest_alone() {
        let panda = bundled::panda_gym();
        let tip = panda.link_id("panda_leftfinger").unwrap();
        let point = Point3::new(0.0, 0.01, 0.0548);
        let fk = praxis_robot::KinematicTree::new(&panda);
        let mut frames = fk.frames_buffer();
        let q = vec![0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79, 0.0, 0.0];
        let z = |q: &[f64], frames: &mut Vec<_>| {
            fk.forward_link(q, tip, frames)
                .unwrap()
                .transform_point(&point)
                .z
        };
        let start = z(&q, &mut frames);
        // The fingertip's vertical speed per rad/s of joint 4 (the elbow).
        let mut ahead = q.clone();
        ahead[3] += 1e-4;
        let rate = (z(&ahead, &mut frames) - start) / 1e-4;
        assert!(rate.abs() > 0.1, "{rate}");
        let gap = 0.0005;
        let ground = |speculative| GroundContact {
            height: start - gap,
            x: (-1.0, 1.0),
            y: (-1.0, 1.0),
            points: vec![(tip, vec![point])],
            stiffness: 30000.0,
            damping: 1000.0,
            friction: 0.5,
            speculative,
        };
        // One step from 0.5 mm above the surface, coasting (motors too weak to matter)
        // towards it at 2 m/s: the depth reached and the normal force.
        let mut v = vec![0.0; 9];
        v[3] = -2.0 / rate;
        let coast = |speculative, v: &[f64], frames: &mut Vec<_>| {
            let mut arm = ArticulatedRobot::new(&panda, 0.002, G).unwrap();
            arm.set_ground(Some(ground(speculative)));
            arm.set_state(&q, v).unwrap();
            arm.step(&q, &VelocityMotors::bullet(vec![1e-9; 9]))
                .unwrap();
            (
                start - gap - z(arm.positions(), frames),
                arm.ground_forces()[0],
            )
        };
        // Without a speculative contact the point is not a contact until it is below: 3.5 mm
        // in after the step, no force yet.
        let (depth, force) = coast(0.0, &v, &mut frames);
        assert!(
            (depth - 0.0035).abs() < 3e-4 && force == 0.0,
            "{depth} {force}"
        );
        // Within the 1.25 mm gap it is one: braked (by the soft contact) already in this step.
        let (braked, force) = coast(0.00125, &v, &mut frames);
        assert!(force > 100.0 && braked < depth - 0.001, "{braked} {force}");
        // At rest it is a contact that pushes nothing.
        let (_, force) = coast(0.00125, &[0.0; 9], &mut frames);
        assert_eq!(force, 0.0);
    }
}
