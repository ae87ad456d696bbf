//! [`Expert`]: a scripted policy for each panda-gym task, written against the observation
//! alone (the layouts of docs/env.md, panda-gym's and praxis's alike), so it drives
//! panda-gym's envs as it drives praxis's — the fidelity statistics compare the two with it
//! — and records demonstrations (`praxis env record`).
//!
//! Each expert decides an end-effector displacement (in action units: 1 = 5 cm) and, where
//! the gripper is free, a finger command, from the geometry it sees: nothing is remembered
//! between steps except, for the joint-space ids, the estimate of the joints (below).
//!
//! * Reach: straight to the goal.
//! * Push, Slide: above a point 5 cm behind the object (opposite the goal), down to the
//!   object's centre height, then through it towards the goal.
//! * PickAndPlace: fingers open above the cube, down around it, closed; carried at a safe
//!   height, then down to the goal, and held there.
//! * Stack: `object1` picked and placed on its goal, released, then `object2` onto it.
//! * Flip: the end effector cannot turn (panda-gym's IK holds the gripper down), so the
//!   expert turns the cube about z only, by pushing one side of a face: it reaches the
//!   goals whose best yaw-only rotation is within the threshold (about one in five of
//!   uniformly random goals) and reports the rest as they end.
//!
//! For the `Joints` ids the same end-effector decision is turned into joint moves through
//! the robot model (model knowledge: PyBullet's pose IK on the Panda's kinematics, as the
//! end-effector ids use it): the expert keeps an estimate of the joints, starting at the
//! neutral pose (recognised in the observation) and corrected each step by IK onto the
//! observed end-effector position.

use praxis_robot::{DampedPoseIk, DofMask, KinematicTree, bundled};

use super::arm::ee_action_targets;
use super::panda_task::{Control, parse_task_id};
use super::task::{CUBE, GoalKind, TaskKind};
use crate::EnvError;
use crate::tasks::panda_reach::{REACH_ACTION_SCALE, REACH_BASE, REACH_NEUTRAL};

/// Closed enough on a cube to hold it (m of finger width; a cube is 0.04).
const GRASPED_WIDTH: f64 = 0.05;
/// Open enough to go down around a cube.
const OPEN_WIDTH: f64 = 0.07;
/// Below this width the fingers have closed on nothing (a 4 cm cube holds them near 4 cm).
const HELD_WIDTH: f64 = 0.025;
/// The height above an object the gripper travels at (m).
const CLEARANCE: f64 = 0.06;

/// A scripted policy for one panda-gym task id; see the module documentation.
pub struct Expert {
    kind: TaskKind,
    control: Control,
    /// The joint-space ids' model, IK and estimate of the joints.
    joints: Option<JointEstimate>,
}

impl std::fmt::Debug for Expert {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Expert")
            .field("kind", &self.kind)
            .field("control", &self.control)
            .finish_non_exhaustive()
    }
}

struct JointEstimate {
    ik: DampedPoseIk,
    mask: DofMask,
    q: Vec<f64>,
    neutral: Vec<f64>,
    neutral_ee: [f64; 3],
}

/// What the expert sees: the parts of a flat observation.
struct View<'a> {
    ee: [f64; 3],
    ee_velocity: [f64; 3],
    width: f64,
    /// Per object: position, orientation (Euler angles or quaternion), velocities.
    objects: Vec<&'a [f64]>,
    goal: &'a [f64],
}

fn p3(x: &[f64]) -> [f64; 3] {
    [x[0], x[1], x[2]]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

fn dist_xy(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The action that moves the end effector from `ee` towards `to` (1 = 5 cm), clipped.
fn toward(ee: [f64; 3], to: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| ((to[k] - ee[k]) / REACH_ACTION_SCALE).clamp(-1.0, 1.0))
}

/// [`toward`] with the end effector's velocity damped: the target less the distance the
/// current velocity would cover in one step (0.04 s), so that fast moves do not overshoot.
fn toward_damped(v: &View, to: [f64; 3]) -> [f64; 3] {
    let ahead = [0, 1, 2].map(|k| v.ee[k] + STEP_SECONDS * v.ee_velocity[k]);
    toward(ahead, to)
}

/// An env step's duration (s): 20 × 2 ms.
const STEP_SECONDS: f64 = 0.04;

impl Expert {
    /// The expert of a panda-gym task id (`PandaPickAndPlace-v3`, …; the `Dense` ids share
    /// their sparse twin's expert).
    pub fn new(id: &str) -> Result<Expert, EnvError> {
        let (kind, control, _) = parse_task_id(id).ok_or_else(|| EnvError::UnknownEnv {
            id: id.to_owned(),
            known: "the panda-gym task ids, Panda{Reach,Push,Slide,PickAndPlace,Stack,Flip}\
                    {,Joints}{,Dense}-v3"
                .into(),
        })?;
        let joints = match control {
            Control::EndEffector => None,
            Control::Joints => Some(JointEstimate::new()?),
        };
        Ok(Expert {
            kind,
            control,
            joints,
        })
    }

    /// The task.
    pub fn kind(&self) -> TaskKind {
        self.kind
    }

    /// Values of the flat observation it reads: `observation`, `achieved_goal`,
    /// `desired_goal` end to end.
    pub fn observation_dim(&self) -> usize {
        self.kind.observation_dim() + 2 * self.kind.goal_kind().dim()
    }

    /// Forget the episode (the joint estimate back to the neutral pose).
    pub fn reset(&mut self) {
        if let Some(j) = &mut self.joints {
            j.q.clone_from(&j.neutral);
        }
    }

    /// The action for a flat observation (`observation`, `achieved_goal`, `desired_goal`
    /// end to end; float32-rounded values are fine). A wrong length is an error naming it.
    pub fn act(&mut self, obs: &[f64]) -> Result<Vec<f64>, EnvError> {
        let expected = self.observation_dim();
        let bad = |why: String| EnvError::ExpertObservation {
            task: self.kind.name(),
            expected,
            why,
        };
        if obs.len() != expected {
            return Err(bad(format!("got {} values", obs.len())));
        }
        if let Some(i) = obs.iter().position(|x| !x.is_finite()) {
            return Err(bad(format!("value {i} is {}", obs[i])));
        }
        let view = self.view(obs);
        let (motion, fingers) = match self.kind {
            TaskKind::Reach => (toward(view.ee, p3(view.goal)), 0.0),
            TaskKind::Push | TaskKind::Slide => (push(&view, p3(view.objects[0])), 0.0),
            TaskKind::PickAndPlace => pick_and_place(&view, 0, p3(view.goal), false),
            TaskKind::Stack => stack(&view),
            TaskKind::Flip => (flip(&view), 0.0),
        };
        let mut action = match (&mut self.joints, self.control) {
            (Some(j), Control::Joints) => j.joint_action(&view, &motion)?,
            _ => motion.to_vec(),
        };
        if !self.kind.gripper_blocked() {
            action.push(fingers);
        }
        Ok(action)
    }

    fn view<'a>(&self, obs: &'a [f64]) -> View<'a> {
        let gripper = usize::from(!self.kind.gripper_blocked());
        let per_object = self.kind.object_observation_dim();
        let n = self.kind.object_count();
        let start = 6 + gripper;
        let g = self.kind.goal_kind().dim();
        View {
            ee: p3(&obs[0..3]),
            ee_velocity: p3(&obs[3..6]),
            width: if gripper == 1 { obs[6] } else { 0.0 },
            objects: (0..n)
                .map(|i| &obs[start + i * per_object..start + (i + 1) * per_object])
                .collect(),
            goal: &obs[obs.len() - g..],
        }
    }
}

/// Push or Slide: above a point 5 cm behind the object, down to its centre height, then
/// through it towards the goal (2 cm past it).
fn push(v: &View, obj: [f64; 3]) -> [f64; 3] {
    let aim = v.goal;
    let d = [aim[0] - obj[0], aim[1] - obj[1]];
    let n = d[0].hypot(d[1]).max(1e-9);
    let u = [d[0] / n, d[1] / n];
    let behind = [obj[0] - 0.05 * u[0], obj[1] - 0.05 * u[1]];
    let along = (obj[0] - v.ee[0]) * u[0] + (obj[1] - v.ee[1]) * u[1];
    let across = ((obj[0] - v.ee[0]) * -u[1] + (obj[1] - v.ee[1]) * u[0]).abs();
    if along > 0.03 && across < 0.01 && v.ee[2] < 0.03 {
        return toward(
            v.ee,
            [aim[0] + 0.02 * u[0], aim[1] + 0.02 * u[1], CUBE / 2.0],
        );
    }
    if (v.ee[0] - behind[0]).hypot(v.ee[1] - behind[1]) < 0.01 {
        return toward(v.ee, [behind[0], behind[1], CUBE / 2.0]);
    }
    toward(v.ee, [behind[0], behind[1], CLEARANCE])
}

/// Pick object `i` and carry it to `goal` (its centre there); `release` opens the fingers
/// once it is there. Returns the motion and the finger command.
fn pick_and_place(v: &View, i: usize, goal: [f64; 3], release: bool) -> ([f64; 3], f64) {
    let obj = p3(v.objects[i]);
    // Held: the fingers closed on the cube's width, the cube between them. The closed pair
    // squeezes with equal saturated forces, so it slides along its axis under the carry's
    // inertia (by up to 2 cm in PyBullet as here): the cube may be that far off the centre.
    let held = (HELD_WIDTH..GRASPED_WIDTH).contains(&v.width) && dist(obj, v.ee) < 0.035;
    if held {
        if release && dist(obj, goal) < 0.01 {
            return ([0.0; 3], 1.0);
        }
        // Carried with the cube where the fingers hold it: the end effector's target is the
        // goal shifted by the cube's offset in the grasp; high above the table until over
        // the goal.
        let offset = [0, 1, 2].map(|k| v.ee[k] - obj[k]);
        let high = (CUBE / 2.0 + CLEARANCE).max(goal[2]);
        let z = if dist_xy(obj, goal) > 0.02 {
            high
        } else {
            goal[2]
        };
        let to = [goal[0] + offset[0], goal[1] + offset[1], z + offset[2]];
        return (limit(toward_damped(v, to), 0.6), -1.0);
    }
    let low = v.ee[2] < obj[2] + 0.03;
    let off = dist_xy(v.ee, obj);
    if off > if low { 0.015 } else { 0.008 } {
        // Not over the object: up first when low (not to sweep it or others), then over it
        // at the clearance height, fingers open.
        let z = obj[2] + CLEARANCE;
        let to = if low && off > 0.03 {
            [v.ee[0], v.ee[1], z]
        } else {
            [obj[0], obj[1], z.min(v.ee[2].max(obj[2] + 0.01))]
        };
        return (toward_damped(v, to), 1.0);
    }
    if v.width < OPEN_WIDTH {
        // Over the object with the fingers not open: open them, holding still.
        return (limit(toward_damped(v, [obj[0], obj[1], v.ee[2]]), 0.3), 1.0);
    }
    let mut a = toward_damped(v, obj);
    // Down at most 2 cm a step.
    a[2] = a[2].max(-0.4);
    // Around it and centred (an off-centre grasp leaves the fingers squeezing the cube
    // off the hand's middle, where the pair drifts as in PyBullet): close.
    if (v.ee[2] - obj[2]).abs() > 0.008 || off > 0.007 {
        return (a, 1.0);
    }
    (a, -1.0)
}

/// `a` scaled down to at most `m` in every entry.
fn limit(a: [f64; 3], m: f64) -> [f64; 3] {
    let big = a.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    if big > m { a.map(|x| x * m / big) } else { a }
}

/// Stack: `object1` onto its goal and released, then `object2` onto its goal on top.
fn stack(v: &View) -> ([f64; 3], f64) {
    let o1 = p3(v.objects[0]);
    let (g1, g2) = (p3(&v.goal[0..3]), p3(&v.goal[3..6]));
    if dist(o1, g1) > 0.015 {
        return pick_and_place(v, 0, g1, true);
    }
    // object1 placed. Still holding it: open and rise.
    if v.width < OPEN_WIDTH && dist(o1, v.ee) < 0.03 {
        return ([0.0, 0.0, 1.0], 1.0);
    }
    // object2 released just above its goal on object1.
    let above = [g2[0], g2[1], g2[2] + 0.005];
    pick_and_place(v, 1, above, true)
}

/// Flip: turn the cube about z towards the goal's best yaw by pushing one side of a face.
fn flip(v: &View) -> [f64; 3] {
    let o = v.objects[0];
    let obj = p3(o);
    let q = [o[3], o[4], o[5], o[6]];
    let g = v.goal;
    // The cube's yaw (about z) and the goal's best yaw-only rotation: ψ* = 2·atan2(z*, w*).
    let yaw = 2.0 * q[2].atan2(q[3]);
    let target = 2.0 * g[2].atan2(g[3]);
    let mut err = (target - yaw).rem_euclid(std::f64::consts::TAU);
    if err > std::f64::consts::PI {
        err -= std::f64::consts::TAU;
    }
    if err.abs() < 0.05 || GoalKind::Orientation.distance(&q, g) < 0.1 {
        // Close enough (or already within half the threshold): back off upwards.
        return toward(v.ee, [v.ee[0], v.ee[1], obj[2] + CLEARANCE]);
    }
    // Push the face whose outward normal is the cube's local −x, at its +y side for a
    // positive turn (−y for a negative one), along +x: a torque about z of the turn's sign.
    let (s, c) = yaw.sin_cos();
    let x_axis = [c, s];
    let y_axis = [-s, c];
    let side = err.signum() * 0.012;
    let half = CUBE / 2.0;
    let contact = [
        obj[0] - (half + 0.012) * x_axis[0] + side * y_axis[0],
        obj[1] - (half + 0.012) * x_axis[1] + side * y_axis[1],
    ];
    let at_face = dist_xy(v.ee, [contact[0], contact[1], 0.0]) < 0.01;
    let low = v.ee[2] < obj[2] + 0.015;
    if low && (at_face || pushing(v, obj, x_axis)) {
        let through = [
            obj[0] + 0.02 * x_axis[0] + side * y_axis[0],
            obj[1] + 0.02 * x_axis[1] + side * y_axis[1],
            obj[2],
        ];
        let a = toward(v.ee, through);
        return a.map(|x| 0.4 * x);
    }
    if at_face {
        return toward(v.ee, [contact[0], contact[1], obj[2]]);
    }
    toward(v.ee, [contact[0], contact[1], obj[2] + CLEARANCE])
}

/// Whether the end effector is against the cube's −x face, within its width.
fn pushing(v: &View, obj: [f64; 3], x_axis: [f64; 2]) -> bool {
    let rel = [v.ee[0] - obj[0], v.ee[1] - obj[1]];
    let along = rel[0] * x_axis[0] + rel[1] * x_axis[1];
    let across = (-rel[0] * x_axis[1] + rel[1] * x_axis[0]).abs();
    along < -0.015 && along > -0.045 && across < 0.02
}

impl JointEstimate {
    fn new() -> Result<JointEstimate, EnvError> {
        let model = bundled::panda_gym();
        let neutral = REACH_NEUTRAL.to_vec();
        let kinematics = KinematicTree::new(&model);
        let mut frames = kinematics.frames_buffer();
        let ee = kinematics.forward_link(&neutral, model.end_effector(), &mut frames)?;
        let neutral_ee = [0, 1, 2].map(|k| ee.translation[k] + REACH_BASE[k]);
        Ok(JointEstimate {
            ik: DampedPoseIk::new(&model, model.end_effector()),
            mask: DofMask::from_names(&model, &bundled::PANDA_ARM)?,
            q: neutral.clone(),
            neutral,
            neutral_ee,
        })
    }

    /// Joint moves (7, in action units) that make the end-effector motion `motion`.
    fn joint_action(&mut self, v: &View, motion: &[f64; 3]) -> Result<Vec<f64>, EnvError> {
        // An episode's first observation: the neutral pose at rest.
        if v.ee_velocity.iter().all(|x| x.abs() < 1e-6) && dist(v.ee, self.neutral_ee) < 1e-4 {
            self.q.clone_from(&self.neutral);
        }
        // The estimate onto the observed end effector (no motion: IK to where it is).
        self.q = ee_action_targets(&mut self.ik, &self.q, v.ee, &[0.0; 3], &self.mask)?;
        let target = ee_action_targets(&mut self.ik, &self.q, v.ee, motion, &self.mask)?;
        let action: Vec<f64> = (0..7)
            .map(|k| ((target[k] - self.q[k]) / REACH_ACTION_SCALE).clamp(-1.0, 1.0))
            .collect();
        for (k, a) in action.iter().enumerate() {
            self.q[k] += REACH_ACTION_SCALE * a;
        }
        Ok(action)
    }
}
