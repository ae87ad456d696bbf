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
//! There are no contacts: an env that needs them checks collisions kinematically.

use nalgebra::{DMatrix, DVector, Vector3};
use praxis_robot::{Frame, InverseDynamics, RobotModel};

use crate::SimError;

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
    gravity: Vector3<f64>,
    timestep: f64,
    /// Motor torques of the last step.
    torques: Vec<f64>,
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
        let dynamics = InverseDynamics::new(model);
        Ok(ArticulatedRobot {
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
        })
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

    /// The physics timestep (s).
    pub fn timestep(&self) -> f64 {
        self.timestep
    }

    /// Place the robot (as PyBullet's `resetJointState`): positions and velocities.
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError> {
        let n = self.q.len();
        for (what, x) in [("positions", q), ("velocities", v)] {
            if x.len() != n {
                return Err(SimError::WrongLength {
                    what,
                    expected: n,
                    got: x.len(),
                });
            }
            if let Some((index, &value)) = x.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(SimError::NotFinite { what, index, value });
            }
        }
        self.q.copy_from_slice(q);
        self.q_prev.copy_from_slice(q);
        self.v.copy_from_slice(v);
        self.torques.fill(0.0);
        Ok(())
    }

    /// One step with the motors driving towards `targets`; returns the joint work of the
    /// step, Σ |τ·ω·Δt| (J).
    pub fn step(&mut self, targets: &[f64], motors: &VelocityMotors) -> Result<f64, SimError> {
        let n = self.q.len();
        for (what, x) in [("targets", targets), ("max_force", &motors.max_force[..])] {
            if x.len() != n {
                return Err(SimError::WrongLength {
                    what,
                    expected: n,
                    got: x.len(),
                });
            }
        }
        if let Some((index, &value)) = targets.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(SimError::NotFinite {
                what: "targets",
                index,
                value,
            });
        }
        let dt = self.timestep;
        let bias = self.dynamics.mass_matrix_and_bias(
            &self.q,
            &self.v,
            &self.gravity,
            &mut self.frames,
            &mut self.mass,
        )?;
        let Some(chol) = self.mass.clone().cholesky() else {
            return Err(SimError::NonFinite {
                joint: "mass matrix (not positive definite)".into(),
                steps: 0,
            });
        };
        // Velocity response to torque: v' = v_free + A τ with A = Δt M⁻¹.
        let a = chol.inverse() * dt;
        let v_free = DVector::from_column_slice(&self.v) - &a * DVector::from_vec(bias);
        let wanted: Vec<f64> = (0..n)
            .map(|i| {
                let target = targets[i].clamp(self.lower[i], self.upper[i]);
                motors.position_gain * (target - self.q[i]) / dt + self.v[i]
                    - motors.velocity_gain * self.v[i]
            })
            .collect();
        let tau = box_solve(&a, &v_free, &wanted, &motors.max_force);
        let v_new = v_free + &a * &tau;
        let mut energy = 0.0;
        self.q_prev.copy_from_slice(&self.q);
        for i in 0..n {
            self.v[i] = v_new[i];
            self.q[i] += dt * v_new[i];
            if self.q[i] < self.lower[i] || self.q[i] > self.upper[i] {
                self.q[i] = self.q[i].clamp(self.lower[i], self.upper[i]);
                self.v[i] = 0.0;
            }
            self.torques[i] = tau[i];
            energy += (tau[i] * v_new[i] * dt).abs();
        }
        if let Some(i) = (0..n).find(|&i| !(self.q[i].is_finite() && self.v[i].is_finite())) {
            return Err(SimError::NonFinite {
                joint: format!("joint {i}"),
                steps: 0,
            });
        }
        Ok(energy)
    }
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
}
