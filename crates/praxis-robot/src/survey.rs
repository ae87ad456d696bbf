//! Measurements of a robot model that the CLI prints: a survey of random poses (collision
//! statistics, position IK to their end-effector positions) and the kinematics throughput
//! on one thread. The figures are plain structs, so they can be printed, compared with a
//! peer's, or written as JSON.

use std::time::Instant;

use nalgebra::Point3;
use rand::SeedableRng;

use crate::{
    CollisionChecker, Contact, DofMask, IkError, IkSolverBuilder, IkTarget, Jacobian,
    KinematicTree, LookupError, ModelError, RobotModel,
};

/// Errors of a survey.
#[derive(Debug, thiserror::Error)]
pub enum SurveyError {
    /// The model cannot be checked for collisions.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A joint or link name that is not in the model.
    #[error(transparent)]
    Lookup(#[from] LookupError),
    /// The IK solver failed (other than by not converging).
    #[error(transparent)]
    Ik(#[from] IkError),
}

/// What [`survey_poses`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseSurvey {
    /// The end effector's position at the rest pose (m).
    pub rest_tip: [f64; 3],
    /// Whether the rest pose is collision-free.
    pub rest_free: bool,
    /// Random poses drawn.
    pub poses: usize,
    /// Of them, collision-free.
    pub free: usize,
    /// Of them, with a link below the floor.
    pub floor: usize,
    /// Of them, self-colliding.
    pub self_colliding: usize,
    /// Position IK solves (targets: the poses' end-effector positions) that converged.
    pub ik_solved: usize,
    /// Mean iterations per solve.
    pub ik_iterations: f64,
    /// Mean wall time per solve (ms).
    pub ik_ms: f64,
    /// Largest position error of a converged solve (m).
    pub ik_worst_error: f64,
}

/// Draw `poses` random in-limit poses of the joints `dof` (the others at rest), seeded by
/// `seed`; count their collisions; solve position IK to each one's end-effector position.
pub fn survey_poses(
    model: &RobotModel,
    dof: &[&str],
    poses: usize,
    seed: u64,
) -> Result<PoseSurvey, SurveyError> {
    let kin = KinematicTree::new(model);
    let mut frames = kin.frames_buffer();
    let ee = model.end_effector();
    let rest = kin
        .forward_link(model.rest_pose(), ee, &mut frames)?
        .translation;
    let checker = CollisionChecker::new(model)?;
    let mask = DofMask::from_names(model, dof)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut s = PoseSurvey {
        rest_tip: [rest.x, rest.y, rest.z],
        rest_free: checker.check(model.rest_pose())?.is_free(),
        poses,
        free: 0,
        floor: 0,
        self_colliding: 0,
        ik_solved: 0,
        ik_iterations: 0.0,
        ik_ms: 0.0,
        ik_worst_error: 0.0,
    };
    let mut qs = Vec::with_capacity(poses);
    for _ in 0..poses {
        let mut q = model.rest_pose().to_vec();
        mask.sample(model, &mut rng, &mut q);
        let report = checker.check(&q)?;
        s.free += usize::from(report.is_free());
        let any = |f: fn(&Contact) -> bool| usize::from(report.contacts.iter().any(f));
        s.floor += any(|c| matches!(c, Contact::Floor { .. }));
        s.self_colliding += any(|c| matches!(c, Contact::SelfCollision { .. }));
        qs.push(q);
    }
    let mut solver = IkSolverBuilder::new(model)
        .dof_mask(mask)
        .seed(seed)
        .build();
    let mut iterations = 0usize;
    let start = Instant::now();
    for q in &qs {
        let t = kin.forward_link(q, ee, &mut frames)?.translation;
        match solver.solve(&IkTarget::Position(t)) {
            Ok(sol) => {
                s.ik_solved += 1;
                iterations += sol.iterations;
                s.ik_worst_error = s.ik_worst_error.max(sol.position_error);
            }
            Err(IkError::NotConverged { iterations: i, .. }) => iterations += i,
            Err(e) => return Err(e.into()),
        }
    }
    let n = poses.max(1) as f64;
    s.ik_iterations = iterations as f64 / n;
    s.ik_ms = 1e3 * start.elapsed().as_secs_f64() / n;
    Ok(s)
}

/// What [`kinematics_throughput`] measured (one thread).
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicsThroughput {
    /// Random joint vectors of the FK, Jacobian and collision measurements.
    pub samples: usize,
    /// IK solves of each kind.
    pub ik_samples: usize,
    /// Forward kinematics of the end effector per second.
    pub fk_samples_per_s: f64,
    /// Nanoseconds per FK.
    pub fk_ns_per_sample: f64,
    /// Nanoseconds per end-effector Jacobian.
    pub jacobian_ns: f64,
    /// Nanoseconds per collision check.
    pub collision_check_ns: f64,
    /// Fraction of the random joint vectors that collide.
    pub collision_fraction: f64,
    /// Milliseconds per position IK solve (the 7 arm joints of a Panda, or `ik_dof`).
    pub ik_ms_per_solve: f64,
    /// Fraction of position solves that converged.
    pub ik_success_rate: f64,
    /// Milliseconds per full-pose IK solve with every joint (as TRAC-IK's benchmark).
    pub ik_pose_ms_per_solve: f64,
    /// Fraction of pose solves that converged.
    pub ik_pose_success_rate: f64,
}

impl KinematicsThroughput {
    /// The figures by name, in order (for printing and JSON).
    pub fn figures(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("samples", self.samples as f64),
            ("ik_samples", self.ik_samples as f64),
            ("fk_samples_per_s", self.fk_samples_per_s),
            ("fk_ns_per_sample", self.fk_ns_per_sample),
            ("jacobian_ns", self.jacobian_ns),
            ("collision_check_ns", self.collision_check_ns),
            ("collision_fraction", self.collision_fraction),
            ("ik_ms_per_solve", self.ik_ms_per_solve),
            ("ik_success_rate", self.ik_success_rate),
            ("ik_pose_ms_per_solve", self.ik_pose_ms_per_solve),
            ("ik_pose_success_rate", self.ik_pose_success_rate),
        ]
    }
}

/// FK, Jacobian, collision-check and IK throughput on `samples` random in-limit joint
/// vectors (seeded); `ik_samples` of them (at most `samples`) are IK targets: their
/// end-effector position for position IK with the joints `ik_dof`, their full grasp-frame
/// pose for pose IK with every joint.
pub fn kinematics_throughput(
    model: &RobotModel,
    ik_dof: &[&str],
    samples: usize,
    ik_samples: usize,
    seed: u64,
) -> Result<KinematicsThroughput, SurveyError> {
    let kin = KinematicTree::new(model);
    let ee = model.end_effector();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let all = DofMask::all(model);
    let n = samples.max(1);
    let dof = model.dof();
    let mut qs = vec![0.0; n * dof];
    for row in qs.chunks_exact_mut(dof) {
        row.copy_from_slice(model.rest_pose());
        all.sample(model, &mut rng, row);
    }
    let mut frames = kin.frames_buffer();
    let mut sink = 0.0;
    let timed = |f: &mut dyn FnMut() -> Result<(), SurveyError>| -> Result<f64, SurveyError> {
        let t = Instant::now();
        f()?;
        Ok(t.elapsed().as_secs_f64())
    };
    let fk_s = timed(&mut || {
        for row in qs.chunks_exact(dof) {
            sink += kin.forward_link(row, ee, &mut frames)?.translation.z;
        }
        Ok(())
    })?;
    let mut jac = Jacobian::zeros(dof);
    let jac_s = timed(&mut || {
        for row in qs.chunks_exact(dof) {
            let f = kin.jacobian(row, ee, &Point3::origin(), &mut frames, &mut jac)?;
            sink += f.translation.x;
        }
        Ok(())
    })?;
    let checker = CollisionChecker::new(model)?;
    let mut scratch = checker.scratch();
    let mut colliding = 0usize;
    let col_s = timed(&mut || {
        for row in qs.chunks_exact(dof) {
            colliding += usize::from(checker.check_with(row, &mut scratch)?.is_some());
        }
        Ok(())
    })?;
    let m = ik_samples.clamp(1, n);
    let solve_all = |solver: &mut crate::IkSolver, targets: &[IkTarget]| {
        let mut solved = 0usize;
        let s = timed(&mut || {
            for t in targets {
                match solver.solve(t) {
                    Ok(_) => solved += 1,
                    Err(IkError::NotConverged { .. }) => {}
                    Err(e) => return Err(e.into()),
                }
            }
            Ok(())
        })?;
        Ok::<_, SurveyError>((s, solved))
    };
    let mut position = Vec::with_capacity(m);
    let mut pose = Vec::with_capacity(m);
    for row in qs.chunks_exact(dof).take(m) {
        let f = kin.forward_link(row, ee, &mut frames)?;
        position.push(IkTarget::Position(f.translation));
        pose.push(IkTarget::Pose(f.to_isometry()));
    }
    let mut solver = IkSolverBuilder::new(model)
        .dof_mask(DofMask::from_names(model, ik_dof)?)
        .seed(seed)
        .build();
    let (ik_s, solved) = solve_all(&mut solver, &position)?;
    let mut pose_solver = IkSolverBuilder::new(model).seed(seed).build();
    let (pose_s, pose_solved) = solve_all(&mut pose_solver, &pose)?;
    std::hint::black_box(sink);
    Ok(KinematicsThroughput {
        samples: n,
        ik_samples: m,
        fk_samples_per_s: n as f64 / fk_s,
        fk_ns_per_sample: 1e9 * fk_s / n as f64,
        jacobian_ns: 1e9 * jac_s / n as f64,
        collision_check_ns: 1e9 * col_s / n as f64,
        collision_fraction: colliding as f64 / n as f64,
        ik_ms_per_solve: 1e3 * ik_s / m as f64,
        ik_success_rate: solved as f64 / m as f64,
        ik_pose_ms_per_solve: 1e3 * pose_s / m as f64,
        ik_pose_success_rate: pose_solved as f64 / m as f64,
    })
}
