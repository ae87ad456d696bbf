//! The arm as cognition learning's task: a reach is FK and the collision check of a
//! commanded pose; System 1 the IK network, System 2 the PSO (or numeric IK) over the
//! enabled joints; `fit` retrains System 1 on the accepted reaches.

use praxis_nn::{Adam, cosine_decay};
use praxis_robot::{CollisionChecker, IkError, IkSolverBuilder, IkTarget, KinematicTree};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::{CognitionPoint, ReachCognitionConfig, ReachSample, System2Kind};
use crate::cognition::{Attempt, Attempts, CognitionTask, Episode, Who};
use crate::ik::supervised::LossKind;
use crate::ik::task_space::TaskSpaceLoss;
use crate::ik::{IkController, IkLearnError, evaluate};

pub(super) struct ReachTask<'a> {
    pub(super) config: &'a ReachCognitionConfig,
    pub(super) controller: IkController,
    pub(super) kinematics: KinematicTree,
    pub(super) checker: CollisionChecker,
    pub(super) scratch: praxis_robot::CollisionScratch,
    /// (low, high) of each enabled joint: commands are `[0, 1]` over these.
    pub(super) ranges: Vec<(f64, f64)>,
    pub(super) data: Vec<ReachSample>,
    pub(super) reaches: u64,
    pub(super) held_out: &'a [[f64; 3]],
    /// The training targets (rows of the task-space loss).
    pub(super) targets: &'a [[f64; 3]],
    pub(super) curve: Vec<CognitionPoint>,
}

/// Where a reach went.
pub(super) struct Reached {
    position: [f64; 3],
    joints: Vec<f64>,
}

impl ReachTask<'_> {
    pub(super) fn joints_of(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(&self.ranges)
            .map(|(v, (lo, hi))| lo + v.clamp(0.0, 1.0) * (hi - lo))
            .collect()
    }

    pub(super) fn score(&mut self) -> Result<(), IkLearnError> {
        let acc = evaluate(
            &self.controller,
            self.controller.net.params(),
            self.held_out,
        )?;
        self.curve.push(CognitionPoint {
            retrain: self.curve.len() as u64,
            reaches: self.reaches,
            samples: self.data.len(),
            mean_error_mm: 1e3 * acc.mean_error,
            success: success_rate(&self.controller, self.held_out, self.config.accept_distance)?,
        });
        Ok(())
    }
}

impl ReachTask<'_> {
    /// Numeric IK as System 2: solve from System 1's proposal on the kinematic model, then
    /// execute the solution once (the episode's one simulated reach).
    pub(super) fn numeric_episode(
        &mut self,
        target: [f64; 3],
        start: &[f64],
        seed: u64,
    ) -> Result<Episode, IkLearnError> {
        let model = self.controller.model();
        let mask = self.controller.mask().clone();
        let mut q0 = model.rest_pose().to_vec();
        mask.expand(&self.joints_of(start), model.rest_pose(), &mut q0)?;
        let mut solver = IkSolverBuilder::new(model)
            .dof_mask(mask.clone())
            .seed(seed)
            .build();
        let goal = IkTarget::Position(nalgebra::Vector3::new(target[0], target[1], target[2]));
        let q = match solver.solve_from(&goal, &q0) {
            Ok(s) => s.q,
            Err(IkError::NotConverged { best, .. }) => best,
            Err(IkError::TargetNotFinite) => {
                return Err(IkLearnError::Config {
                    field: "targets",
                    why: "a target is not finite".into(),
                });
            }
            Err(IkError::Lookup(e)) => return Err(e.into()),
        };
        let x: Vec<f64> = mask
            .indices()
            .iter()
            .zip(&self.ranges)
            .map(|(&i, (lo, hi))| ((q[i] - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect();
        let (a, outcome) = self.attempt(target, &x, Who::System2)?;
        if a.accepted {
            self.remember(&x, &outcome);
        }
        Ok(Episode {
            best_fitness: vec![a.fitness],
            mean_fitness: vec![a.fitness],
            solution: a.accepted.then(|| x.clone()),
            best: x,
            attempts: 1,
        })
    }
}

impl Attempts for ReachTask<'_> {
    type Target = [f64; 3];
    type Outcome = Reached;
    type Error = IkLearnError;

    fn attempt(
        &mut self,
        target: [f64; 3],
        x: &[f64],
        _: Who,
    ) -> Result<(Attempt, Reached), IkLearnError> {
        self.reaches += 1;
        let joints = self.joints_of(x);
        let model = self.controller.model();
        let mut q = model.rest_pose().to_vec();
        self.controller
            .mask()
            .expand(&joints, model.rest_pose(), &mut q)?;
        let mut frames = self.kinematics.frames_buffer();
        let p = self
            .kinematics
            .forward_link(&q, model.end_effector(), &mut frames)?
            .translation;
        let position = [p.x, p.y, p.z];
        let d = ((p.x - target[0]).powi(2) + (p.y - target[1]).powi(2) + (p.z - target[2]).powi(2))
            .sqrt();
        let crashed = !matches!(self.checker.check_with(&q, &mut self.scratch), Ok(None));
        let fitness = -(d + if crashed {
            self.config.crash_penalty
        } else {
            0.0
        });
        let accepted = !crashed && d <= self.config.accept_distance;
        Ok((Attempt { fitness, accepted }, Reached { position, joints }))
    }

    /// The correction joins the data labelled with where the hand went; an earlier sample
    /// that reached within `accept_distance` of it is replaced (the newest posture wins, as
    /// in the pitching game).
    fn remember(&mut self, _: &[f64], r: &Reached) {
        let near = |s: &ReachSample| {
            let d2: f64 = (0..3).map(|k| (s.reached[k] - r.position[k]).powi(2)).sum();
            d2.sqrt() <= self.config.accept_distance
        };
        self.data.retain(|s| !near(s));
        self.data.push(ReachSample {
            reached: r.position,
            joints: r.joints.clone(),
        });
    }
}

impl CognitionTask for ReachTask<'_> {
    fn propose(&mut self, target: [f64; 3]) -> Vec<f64> {
        let q = self.controller.solve(target);
        self.controller
            .mask()
            .indices()
            .iter()
            .zip(&self.ranges)
            .map(|(&i, (lo, hi))| ((q[i] - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect()
    }

    fn spread(&self, _: usize, _: [f64; 3], _: &Reached, failures: u32) -> Vec<f64> {
        let s = (self.config.spread * self.config.spread_growth.powi(failures as i32)).min(0.5);
        vec![s; self.ranges.len()]
    }

    fn own_system2(
        &mut self,
        target: [f64; 3],
        start: &[f64],
        seed: u64,
    ) -> Option<Result<Episode, IkLearnError>> {
        if self.config.system2 != System2Kind::Numeric {
            return None;
        }
        Some(self.numeric_episode(target, start, seed))
    }

    fn retrain(&mut self, retrains: u64) -> Result<(), IkLearnError> {
        if !retrains.is_multiple_of(self.config.retrain_every as u64) {
            return Ok(());
        }
        let plan = FitPlan {
            epochs: self.config.retrain_epochs,
            targets: self.targets,
            seed: self.config.seed.wrapping_add(retrains),
        };
        fit(&mut self.controller, &self.data, plan, self.config)?;
        self.score()
    }

    fn attempts(&self) -> u64 {
        self.reaches
    }
}

/// How [`fit`] trains System 1.
#[derive(Debug, Clone, Copy)]
pub struct FitPlan<'t> {
    /// Epochs over the rows.
    pub epochs: usize,
    /// The training targets: rows of the task-space loss (unused by the joint loss).
    pub targets: &'t [[f64; 3]],
    /// Seed of the minibatch order.
    pub seed: u64,
}

/// Fit `controller`'s network (from its current weights). With the `joint` System 1 loss
/// (seed 000's; the thesis's joint loss): MSE of the normalised joints of the accepted
/// samples `data`. With `task-space`: the squared position error through FK's Jacobian
/// (the robot model) on every training target and every accepted sample's reached
/// position, plus `anchor_weight` times the joint MSE on the accepted samples, which
/// keeps System 1 on the branch of the redundant arm System 2's corrections found. Adam,
/// seeded minibatches; the task-space loss's learning rate decays (cosine) to 1e-3 of
/// `learning_rate` over the plan's epochs, the joint loss's stays constant (seed 000's).
pub fn fit(
    controller: &mut IkController,
    data: &[ReachSample],
    plan: FitPlan,
    config: &ReachCognitionConfig,
) -> Result<(), IkLearnError> {
    let task_space = config.system1_loss == LossKind::TaskSpace;
    let free = if task_space { plan.targets.len() } else { 0 };
    let rows = free + data.len();
    if rows == 0 || plan.epochs == 0 {
        return Ok(());
    }
    let n = controller.mask().count();
    // Row r < free: training target r (no label); else accepted sample r − free.
    let (mut x, mut y) = (Vec::new(), Vec::new());
    let mut positions = Vec::with_capacity(rows);
    for t in &plan.targets[..free] {
        controller.encode(t, &mut x);
        positions.push(*t);
    }
    for s in data {
        controller.encode(&s.reached, &mut x);
        controller.label(&s.joints, &mut y);
        positions.push(s.reached);
    }
    let mut net = controller.net.clone();
    let kinematics = KinematicTree::new(controller.model());
    let loss = TaskSpaceLoss::new(controller, &kinematics, config.rest_weight);
    let anchor = config.anchor_weight;
    let mut adam = Adam::new(net.num_params(), config.learning_rate as f32);
    let mut grads = vec![0.0f32; net.num_params()];
    let mut order: Vec<usize> = (0..rows).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(plan.seed);
    let (mut bx, mut bt, mut bl) = (Vec::new(), Vec::new(), Vec::new());
    let steps = (plan.epochs * rows.div_ceil(config.batch)).max(1);
    for _ in 0..plan.epochs {
        order.shuffle(&mut rng);
        for chunk in order.chunks(config.batch) {
            if task_space {
                let p = adam.steps() as f64 / steps as f64;
                adam.lr = cosine_decay(config.learning_rate, 1e-3 * config.learning_rate, p) as f32;
            }
            bx.clear();
            bt.clear();
            bl.clear();
            for &i in chunk {
                bx.extend_from_slice(&x[3 * i..3 * i + 3]);
                bt.push(positions[i]);
                bl.push(i.checked_sub(free));
            }
            net.loss_and_gradient(&bx, chunk.len(), 256, &mut grads, |first, out, g| {
                let mut scratch = loss.scratch();
                let mut sum = 0.0;
                for (r, (row, grow)) in out.chunks_exact(n).zip(g.chunks_exact_mut(n)).enumerate() {
                    let label = bl[first + r].map(|j| &y[n * j..n * j + n]);
                    if !task_space {
                        // The joint loss alone, in f32 as seed 000's runs were computed.
                        let mut row_sum = 0.0;
                        for ((gi, &o), &l) in grow.iter_mut().zip(row).zip(label.unwrap_or(&[])) {
                            let d = o - l;
                            row_sum += (d * d) as f64;
                            *gi = 2.0 * d / n as f32;
                        }
                        sum += row_sum / n as f64;
                        continue;
                    }
                    sum += loss.row(bt[first + r], row, grow, &mut scratch);
                    if let Some(label) = label {
                        for ((gi, &o), &l) in grow.iter_mut().zip(row).zip(label) {
                            let d = (o - l) as f64;
                            sum += anchor * d * d / n as f64;
                            *gi += (2.0 * anchor * d / n as f64) as f32;
                        }
                    }
                }
                sum
            });
            let scale = 1.0 / chunk.len() as f32;
            grads.iter_mut().for_each(|g| *g *= scale);
            adam.step(net.params_mut(), &grads);
        }
    }
    controller.net.set_params(net.params())?;
    Ok(())
}

/// The held-out success rate: reached within `accept` and collision-free.
pub(super) fn success_rate(
    controller: &IkController,
    targets: &[[f64; 3]],
    accept: f64,
) -> Result<f64, IkLearnError> {
    let errors = crate::ik::PoseErrors::new(controller)?.of_params(
        controller,
        controller.net.params(),
        targets,
    );
    let ok = errors.iter().filter(|(d, c)| !c && *d <= accept).count();
    Ok(ok as f64 / targets.len().max(1) as f64)
}
