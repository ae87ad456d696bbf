//! Numeric inverse kinematics: damped least squares (Levenberg–Marquardt step control)
//! within joint limits, with seeded random restarts. The classical baseline the learned
//! controllers are compared with.

use nalgebra::{Isometry3, Matrix6, Point3, Rotation3, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::LookupError;
use crate::kinematics::{Frame, Jacobian, KinematicTree};
use crate::{DofMask, LinkId, RobotModel};

/// What the end-effector should reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// A world position (m) of the end-effector point; orientation is free.
    Position(Vector3<f64>),
    /// A full world pose of the end-effector frame.
    Pose(Isometry3<f64>),
}

/// A converged solution.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The full joint vector (disabled joints at the initial values).
    pub q: Vec<f64>,
    /// Remaining position error (m).
    pub position_error: f64,
    /// Remaining orientation error (rad; 0 for position targets).
    pub orientation_error: f64,
    /// Iterations used over all attempts.
    pub iterations: usize,
    /// Random restarts used (0: converged from the initial guess).
    pub restarts: usize,
}

/// Why a solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// No attempt reached the tolerances.
    #[error(
        "IK did not converge after {restarts} restarts and {iterations} iterations: best position error {best_position_error:.6} m, orientation error {best_orientation_error:.6} rad"
    )]
    NotConverged {
        /// Smallest position error seen (m).
        best_position_error: f64,
        /// Orientation error at that point (rad).
        best_orientation_error: f64,
        /// Iterations used.
        iterations: usize,
        /// Restarts used.
        restarts: usize,
        /// The best joint vector found.
        best: Vec<f64>,
    },
    /// The target has a NaN or infinite coordinate.
    #[error("IK target is not finite")]
    TargetNotFinite,
    /// A bad initial joint vector.
    #[error(transparent)]
    Lookup(#[from] LookupError),
}

/// Configures an [`IkSolver`].
#[derive(Debug, Clone)]
pub struct IkSolverBuilder<'m> {
    model: &'m RobotModel,
    link: LinkId,
    point: Point3<f64>,
    mask: DofMask,
    max_iterations: usize,
    restarts: usize,
    position_tolerance: f64,
    orientation_tolerance: f64,
    seed: u64,
}

impl<'m> IkSolverBuilder<'m> {
    /// Defaults: the model's end effector, all DoF, 100 iterations per attempt, 50 restarts,
    /// tolerances 0.1 mm and 1 mrad, seed 0.
    pub fn new(model: &'m RobotModel) -> Self {
        IkSolverBuilder {
            model,
            link: model.end_effector(),
            point: Point3::origin(),
            mask: DofMask::all(model),
            max_iterations: 100,
            restarts: 50,
            position_tolerance: 1e-4,
            orientation_tolerance: 1e-3,
            seed: 0,
        }
    }
    /// The link whose frame (or `point` in it) is placed.
    pub fn link(mut self, link: LinkId) -> Self {
        self.link = link;
        self
    }
    /// A point fixed in the link frame (default: the frame origin).
    pub fn point(mut self, point: Point3<f64>) -> Self {
        self.point = point;
        self
    }
    /// The joints IK may move; the others keep their initial values.
    pub fn dof_mask(mut self, mask: DofMask) -> Self {
        self.mask = mask;
        self
    }
    /// Iterations per attempt.
    pub fn max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n.max(1);
        self
    }
    /// Random restarts after the first attempt.
    pub fn restarts(mut self, n: usize) -> Self {
        self.restarts = n;
        self
    }
    /// Position tolerance (m).
    pub fn position_tolerance(mut self, tol: f64) -> Self {
        self.position_tolerance = tol;
        self
    }
    /// Orientation tolerance (rad).
    pub fn orientation_tolerance(mut self, tol: f64) -> Self {
        self.orientation_tolerance = tol;
        self
    }
    /// Seed of the restart sampler.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Build the solver.
    pub fn build(self) -> IkSolver {
        let model = self.model;
        let kin = KinematicTree::new(model);
        let ranges = (0..model.dof())
            .map(|i| {
                model
                    .actuated_joint(i)
                    .limits
                    .map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper))
            })
            .collect();
        let sampling = (0..model.dof()).map(|i| model.sampling_range(i)).collect();
        IkSolver {
            frames: kin.frames_buffer(),
            jac: Jacobian::zeros(kin.dof()),
            kin,
            rest: model.rest_pose().to_vec(),
            ranges,
            sampling,
            link: self.link,
            point: self.point,
            mask: self.mask,
            max_iterations: self.max_iterations,
            restarts: self.restarts,
            position_tolerance: self.position_tolerance,
            orientation_tolerance: self.orientation_tolerance,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
        }
    }
}

/// A reusable IK solver (owns its buffers and its seeded restart RNG).
#[derive(Debug, Clone)]
pub struct IkSolver {
    kin: KinematicTree,
    frames: Vec<Frame>,
    jac: Jacobian,
    rest: Vec<f64>,
    ranges: Vec<(f64, f64)>,
    sampling: Vec<(f64, f64)>,
    link: LinkId,
    point: Point3<f64>,
    mask: DofMask,
    max_iterations: usize,
    restarts: usize,
    position_tolerance: f64,
    orientation_tolerance: f64,
    rng: ChaCha8Rng,
}

/// Error vector (position, then orientation as a rotation vector) of frame `f` to `target`.
fn error(target: &IkTarget, f: &Frame, point: &Point3<f64>) -> (Vector6<f64>, f64, f64) {
    let p = f.rotation * point.coords + f.translation;
    match target {
        IkTarget::Position(t) => {
            let e = t - p;
            (Vector6::new(e.x, e.y, e.z, 0.0, 0.0, 0.0), e.norm(), 0.0)
        }
        IkTarget::Pose(t) => {
            let e = t.translation.vector - p;
            let current = Rotation3::from_matrix_unchecked(f.rotation);
            let w = (t.rotation.to_rotation_matrix() * current.transpose()).scaled_axis();
            (
                Vector6::new(e.x, e.y, e.z, w.x, w.y, w.z),
                e.norm(),
                w.norm(),
            )
        }
    }
}

impl IkSolver {
    /// Solve from the rest pose (first attempt), then from random restarts.
    pub fn solve(&mut self, target: &IkTarget) -> Result<IkSolution, IkError> {
        let init = self.rest.clone();
        self.solve_from(target, &init)
    }

    /// Solve starting from `initial` (a full joint vector; disabled joints keep its values).
    pub fn solve_from(
        &mut self,
        target: &IkTarget,
        initial: &[f64],
    ) -> Result<IkSolution, IkError> {
        let finite = match target {
            IkTarget::Position(p) => p.iter().all(|v| v.is_finite()),
            IkTarget::Pose(t) => {
                t.translation.vector.iter().all(|v| v.is_finite())
                    && t.rotation.coords.iter().all(|v| v.is_finite())
            }
        };
        if !finite {
            return Err(IkError::TargetNotFinite);
        }
        if initial.len() != self.kin.dof() {
            return Err(LookupError::WrongLength {
                expected: self.kin.dof(),
                got: initial.len(),
            }
            .into());
        }
        let rows = match target {
            IkTarget::Position(_) => 3,
            IkTarget::Pose(_) => 6,
        };
        let clamped: Vec<f64> = initial
            .iter()
            .zip(&self.ranges)
            .map(|(&v, &(lo, hi))| v.clamp(lo, hi))
            .collect();
        let mut q = clamped.clone();
        let mut trial = clamped.clone();
        let mut best = (f64::INFINITY, f64::INFINITY, clamped.clone());
        let mut iterations = 0;
        for attempt in 0..=self.restarts {
            q.copy_from_slice(&clamped);
            if attempt > 0 {
                for &i in self.mask.indices() {
                    let (lo, hi) = self.sampling[i];
                    q[i] = self.rng.random_range(lo..=hi);
                }
            }
            let (pe, oe) = self.descend(target, rows, &mut q, &mut trial, &mut iterations)?;
            if pe <= self.position_tolerance && oe <= self.orientation_tolerance {
                return Ok(IkSolution {
                    q,
                    position_error: pe,
                    orientation_error: oe,
                    iterations,
                    restarts: attempt,
                });
            }
            if pe < best.0 {
                best = (pe, oe, q.clone());
            }
        }
        Err(IkError::NotConverged {
            best_position_error: best.0,
            best_orientation_error: best.1,
            iterations,
            restarts: self.restarts,
            best: best.2,
        })
    }

    /// One attempt: damped least-squares steps from `q` until the tolerances are met, the
    /// step control gives up (a local minimum or the joint limits) or the iterations run out.
    /// Leaves the final joint vector in `q` and returns its (position, orientation) errors.
    fn descend(
        &mut self,
        target: &IkTarget,
        rows: usize,
        q: &mut Vec<f64>,
        trial: &mut Vec<f64>,
        iterations: &mut usize,
    ) -> Result<(f64, f64), IkError> {
        let mut lambda = 1e-3;
        let tip = self
            .kin
            .jacobian(q, self.link, &self.point, &mut self.frames, &mut self.jac)?;
        let (mut e, mut pe, mut oe) = error(target, &tip, &self.point);
        for _ in 0..self.max_iterations {
            if pe <= self.position_tolerance && oe <= self.orientation_tolerance {
                break;
            }
            *iterations += 1;
            // A = J Jᵀ + λ I over the enabled columns (6×6, unused rows set to identity).
            let mut a = Matrix6::<f64>::zeros();
            for &c in self.mask.indices() {
                let col = self.jac.column(c);
                for r in 0..rows {
                    for s in 0..rows {
                        a[(r, s)] += col[r] * col[s];
                    }
                }
            }
            for d in 0..6 {
                a[(d, d)] += if d < rows { lambda } else { 1.0 };
            }
            let Some(chol) = a.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let y = chol.solve(&e);
            trial.copy_from_slice(q);
            for &c in self.mask.indices() {
                let col = self.jac.column(c);
                let dq: f64 = (0..rows).map(|r| col[r] * y[r]).sum();
                let (lo, hi) = self.ranges[c];
                trial[c] = (q[c] + dq).clamp(lo, hi);
            }
            let f = self.kin.forward_link(trial, self.link, &mut self.frames)?;
            let (e_new, pe_new, oe_new) = error(target, &f, &self.point);
            if e_new.norm_squared() < e.norm_squared() {
                std::mem::swap(q, trial);
                lambda = (lambda * 0.3).max(1e-9);
                self.kin
                    .jacobian(q, self.link, &self.point, &mut self.frames, &mut self.jac)?;
                (e, pe, oe) = (e_new, pe_new, oe_new);
            } else {
                lambda *= 10.0;
                if lambda > 1e4 {
                    break; // stuck in a local minimum or at the limits: restart
                }
            }
        }
        Ok((pe, oe))
    }
}
