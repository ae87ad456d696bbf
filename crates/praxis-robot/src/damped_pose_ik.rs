//! Damped least-squares pose IK computed the way PyBullet's `calculateInverseKinematics`
//! computes it (position and orientation of one link, no null space), so that an env driven
//! by it — `PandaReach-v0`, as panda-gym — commands the same joint targets as PyBullet.
//!
//! Each iteration, from the current estimate q: e = (target position − p, θ·axis of the
//! rotation target·current⁻¹) and Δq = (JᵀJ + D)⁻¹ Jᵀ e (computed as Jᵀ(JJᵀ + D)⁻¹e) over every DoF, with D = 0.5·I
//! (PyBullet's default joint damping) and Δq scaled down so that no entry exceeds 45°.
//! It stops after 20 iterations or once the position error measured at the start of an
//! iteration is ≤ 10⁻⁴ m (that iteration's step is still applied). The result is not
//! clamped to the joint limits (PyBullet's motors clamp their targets).

use nalgebra::{DMatrix, Matrix6, Point3, UnitQuaternion, Vector3, Vector6};

use crate::dof_mask::DofMask;
use crate::error::LookupError;
use crate::ids::LinkId;
use crate::kinematics::{Frame, Jacobian, KinematicTree};
use crate::model::RobotModel;

/// PyBullet's default damping on each joint (`jointDamping`).
pub const BULLET_IK_DAMPING: f64 = 0.5;
/// PyBullet's default iteration limit (`maxNumIterations`).
pub const BULLET_IK_ITERATIONS: usize = 20;
/// PyBullet's default position residual at which it stops (`residualThreshold`, m).
pub const BULLET_IK_RESIDUAL: f64 = 1e-4;
/// The largest change of one joint per iteration (Buss's `MaxAngleDLS`, rad).
pub const BULLET_IK_MAX_STEP: f64 = std::f64::consts::FRAC_PI_4;

/// Pose IK of one link of a robot; see the module documentation.
#[derive(Debug, Clone)]
pub struct DampedPoseIk {
    kinematics: KinematicTree,
    link: LinkId,
    damping: f64,
    iterations: usize,
    residual: f64,
    frames: Vec<Frame>,
    jacobian: Jacobian,
    /// The 6 × n Jacobian of an iteration (masked columns zero) and its step: a solve
    /// allocates only its result.
    j: DMatrix<f64>,
    step: Vec<f64>,
}

impl DampedPoseIk {
    /// IK of `link`'s frame origin with PyBullet's defaults.
    pub fn new(model: &RobotModel, link: LinkId) -> DampedPoseIk {
        let kinematics = KinematicTree::new(model);
        DampedPoseIk {
            frames: kinematics.frames_buffer(),
            jacobian: Jacobian::zeros(model.dof()),
            j: DMatrix::zeros(6, model.dof()),
            step: vec![0.0; model.dof()],
            kinematics,
            link,
            damping: BULLET_IK_DAMPING,
            iterations: BULLET_IK_ITERATIONS,
            residual: BULLET_IK_RESIDUAL,
        }
    }

    /// The joint vector that brings the link to `position` with `orientation` (both in the
    /// robot's base frame), iterated from `start`.
    pub fn solve(
        &mut self,
        start: &[f64],
        position: &Vector3<f64>,
        orientation: &UnitQuaternion<f64>,
    ) -> Result<Vec<f64>, LookupError> {
        self.solve_with(start, position, orientation, None)
    }

    /// [`DampedPoseIk::solve`] moving only the joints `mask` enables (the others' Jacobian
    /// columns are zero, so the damping holds them where they are).
    pub fn solve_masked(
        &mut self,
        start: &[f64],
        position: &Vector3<f64>,
        orientation: &UnitQuaternion<f64>,
        mask: &DofMask,
    ) -> Result<Vec<f64>, LookupError> {
        self.solve_with(start, position, orientation, Some(mask))
    }

    fn solve_with(
        &mut self,
        start: &[f64],
        position: &Vector3<f64>,
        orientation: &UnitQuaternion<f64>,
        mask: Option<&DofMask>,
    ) -> Result<Vec<f64>, LookupError> {
        let mut q = start.to_vec();
        self.solve_into(&mut q, position, orientation, mask)?;
        Ok(q)
    }

    /// The iterations of [`DampedPoseIk::solve_masked`] (all joints without a mask) in
    /// place, from the start in `q`: they allocate nothing.
    fn solve_into(
        &mut self,
        q: &mut [f64],
        position: &Vector3<f64>,
        orientation: &UnitQuaternion<f64>,
        mask: Option<&DofMask>,
    ) -> Result<(), LookupError> {
        let n = self.kinematics.dof();
        if q.len() != n {
            return Err(LookupError::WrongLength {
                expected: n,
                got: q.len(),
            });
        }
        let j = &mut self.j;
        for _ in 0..self.iterations {
            let tip = self.kinematics.jacobian(
                q,
                self.link,
                &Point3::origin(),
                &mut self.frames,
                &mut self.jacobian,
            )?;
            let dp = position - tip.translation;
            let dr = rotation_error(orientation, &tip.quaternion());
            for c in 0..n {
                let on = mask.is_none_or(|m| m.is_enabled(c));
                let (l, a) = if on {
                    (self.jacobian.linear(c), self.jacobian.angular(c))
                } else {
                    (Vector3::zeros(), Vector3::zeros())
                };
                for r in 0..3 {
                    j[(r, c)] = l[r];
                    j[(r + 3, c)] = a[r];
                }
            }
            let e = Vector6::from_iterator(dp.iter().chain(dr.iter()).copied());
            // (JᵀJ + λI)⁻¹Jᵀe = Jᵀ(JJᵀ + λI)⁻¹e for the uniform damping λ: a 6 × 6 solve.
            let mut u = Matrix6::zeros();
            for r in 0..6 {
                for c in r..6 {
                    let v: f64 = (0..n).map(|k| j[(r, k)] * j[(c, k)]).sum();
                    u[(r, c)] = v;
                    u[(c, r)] = v;
                }
                u[(r, r)] += self.damping;
            }
            let Some(y) = u.cholesky().map(|ch| ch.solve(&e)) else {
                break;
            };
            // Jᵀy, summed over J's rows in order (as nalgebra's product of Jᵀ and y).
            let step = &mut self.step;
            for (c, s) in step.iter_mut().enumerate() {
                *s = j[(0, c)] * y[0];
                for r in 1..6 {
                    *s += j[(r, c)] * y[r];
                }
            }
            let largest = step.iter().fold(0.0f64, |m, s| m.max(s.abs()));
            if largest > BULLET_IK_MAX_STEP {
                let k = BULLET_IK_MAX_STEP / largest;
                step.iter_mut().for_each(|s| *s *= k);
            }
            for (qi, s) in q.iter_mut().zip(step.iter()) {
                *qi += s;
            }
            if dp.norm() <= self.residual {
                break;
            }
        }
        Ok(())
    }
}

/// Bullet's angular error of `current` against `target`: the rotation target·current⁻¹ as
/// angle·axis, its angle in single precision and wrapped to (−π, π] as Bullet does.
fn rotation_error(target: &UnitQuaternion<f64>, current: &UnitQuaternion<f64>) -> Vector3<f64> {
    let d = target.quaternion() * current.quaternion().conjugate();
    let w = d.w.clamp(-1.0, 1.0);
    let mut angle = (2.0 * w.acos()) as f32;
    if angle > std::f32::consts::PI {
        angle -= 2.0 * std::f32::consts::PI;
    }
    let s2 = 1.0 - w * w;
    let axis = if s2 < 10.0 * f64::EPSILON {
        Vector3::x()
    } else {
        let a = Vector3::new(d.i, d.j, d.k) / s2.sqrt();
        a / a.norm()
    };
    axis * f64::from(angle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bundled;
    use nalgebra::Quaternion;

    fn down() -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(Quaternion::new(0.0, 1.0, 0.0, 0.0))
    }

    #[test]
    fn converges_onto_a_reachable_pose_and_keeps_the_gripper_down() {
        let panda = bundled::panda();
        let ee = panda.end_effector();
        let mut ik = DampedPoseIk::new(&panda, ee);
        let mut start = panda.rest_pose().to_vec();
        start[..7].copy_from_slice(&[0.0, 0.41, 0.0, -1.85, 0.0, 2.26, 0.79]);
        let fk = KinematicTree::new(&panda);
        let mut frames = fk.frames_buffer();
        let p0 = fk
            .forward_link(&start, ee, &mut frames)
            .unwrap()
            .translation;
        let goal = p0 + Vector3::new(0.02, -0.01, 0.01);
        let mut q = start.clone();
        // Repeated calls converge (one call of 20 damped iterations moves part of the way).
        for _ in 0..20 {
            q = ik.solve(&q, &goal, &down()).unwrap();
        }
        let tip = fk.forward_link(&q, ee, &mut frames).unwrap();
        assert!(
            (tip.translation - goal).norm() < 1e-4,
            "{}",
            tip.translation - goal
        );
        assert!(tip.quaternion().angle_to(&down()) < 1e-3);
        // One call moves towards the goal but, damped, not all the way.
        let once = ik.solve(&start, &goal, &down()).unwrap();
        let p1 = fk.forward_link(&once, ee, &mut frames).unwrap().translation;
        assert!((p1 - goal).norm() < (p0 - goal).norm());
        assert!((p1 - goal).norm() > 1e-4);
    }

    /// The solve as first written, on nalgebra's products (Jᵀy through a transposed
    /// copy): the allocation-free solve must give its bits.
    fn reference(
        ik: &DampedPoseIk,
        start: &[f64],
        position: &Vector3<f64>,
        orientation: &UnitQuaternion<f64>,
        mask: &DofMask,
    ) -> Vec<f64> {
        let n = ik.kinematics.dof();
        let (mut frames, mut jac) = (ik.kinematics.frames_buffer(), Jacobian::zeros(n));
        let mut q = start.to_vec();
        let mut j = DMatrix::<f64>::zeros(6, n);
        for _ in 0..ik.iterations {
            let tip = ik
                .kinematics
                .jacobian(&q, ik.link, &Point3::origin(), &mut frames, &mut jac)
                .unwrap();
            let dp = position - tip.translation;
            let dr = rotation_error(orientation, &tip.quaternion());
            for c in 0..n {
                let (l, a) = if mask.is_enabled(c) {
                    (jac.linear(c), jac.angular(c))
                } else {
                    (Vector3::zeros(), Vector3::zeros())
                };
                for r in 0..3 {
                    j[(r, c)] = l[r];
                    j[(r + 3, c)] = a[r];
                }
            }
            let e = Vector6::from_iterator(dp.iter().chain(dr.iter()).copied());
            let mut u = Matrix6::zeros();
            for r in 0..6 {
                for c in r..6 {
                    let v: f64 = (0..n).map(|k| j[(r, k)] * j[(c, k)]).sum();
                    u[(r, c)] = v;
                    u[(c, r)] = v;
                }
                u[(r, r)] += ik.damping;
            }
            let Some(y) = u.cholesky().map(|ch| ch.solve(&e)) else {
                break;
            };
            let mut step = j.transpose() * nalgebra::DVector::from_column_slice(y.as_slice());
            let largest = step.amax();
            if largest > BULLET_IK_MAX_STEP {
                step *= BULLET_IK_MAX_STEP / largest;
            }
            for (qi, s) in q.iter_mut().zip(step.iter()) {
                *qi += s;
            }
            if dp.norm() <= ik.residual {
                break;
            }
        }
        q
    }

    #[test]
    fn the_allocation_free_solve_gives_the_bits_of_nalgebras_products() {
        use rand::{Rng, SeedableRng};
        let panda = bundled::panda();
        let ee = panda.end_effector();
        let mut ik = DampedPoseIk::new(&panda, ee);
        let fk = KinematicTree::new(&panda);
        let mut frames = fk.frames_buffer();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let arm = DofMask::from_flags((0..panda.dof()).map(|i| i < 7).collect());
        let all = DofMask::all(&panda);
        for case in 0..200 {
            let start: Vec<f64> = panda
                .rest_pose()
                .iter()
                .map(|q| q + rng.random_range(-0.5..0.5))
                .collect();
            let p0 = fk
                .forward_link(&start, ee, &mut frames)
                .unwrap()
                .translation;
            // Near goals (the env's 5 cm actions) and far ones (steps clipped at 45°).
            let reach = if case % 2 == 0 { 0.05 } else { 1.0 };
            let goal = p0 + reach * Vector3::new(rng.random(), rng.random(), rng.random());
            let mask = if case % 3 == 0 { &all } else { &arm };
            let want = reference(&ik, &start, &goal, &down(), mask);
            let got = ik.solve_masked(&start, &goal, &down(), mask).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "case {case}");
        }
    }

    #[test]
    fn rotation_error_is_the_axis_angle_of_the_difference() {
        let a = UnitQuaternion::from_euler_angles(0.3, 0.0, 0.0);
        let e = rotation_error(&a, &UnitQuaternion::identity());
        assert!((e - Vector3::new(0.3, 0.0, 0.0)).norm() < 1e-6);
        // Wrapped: a rotation of 350° is −10°.
        let b = UnitQuaternion::from_euler_angles(0.0, 0.0, 350f64.to_radians());
        let e = rotation_error(&b, &UnitQuaternion::identity());
        assert!((e.z + 10f64.to_radians()).abs() < 1e-6, "{e}");
    }
}
