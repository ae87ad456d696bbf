//! The constraint rows of the objects' contacts, as Bullet's
//! `btSequentialImpulseConstraintSolver` sets them up: per contact point a normal row
//! (impulse ≥ 0) and two lateral friction rows on the cone |fₜ| ≤ μ·fₙ; per touching
//! pair, at its first point, a spinning row (|τ| ≤ μ_spin·fₙ about the normal) and two
//! rolling rows (|τ| ≤ μ_roll·fₙ about the tangents) where those frictions are set.
//!
//! A row's Jacobian acts on each object's velocity (v, ω): for `a`, J = [d, rₐ × d]; for
//! `b`, the negative of the same about its own centre. `m = M⁻¹Jᵀ` is the response of the
//! velocities to a unit impulse and `w = J·M⁻¹Jᵀ` its inverse effective mass.

use nalgebra::{Matrix3, Point3, Vector3};
use praxis_robot::LinkId;

use super::collision::ContactPoint;
use super::object::Object;
use super::world_robot::WorldRobot;
use crate::SimError;
use crate::articulated::dot;

/// One row: u = jₐ·Vₐ + j_b·V_b (+ j_robot·q̇ where side `a` is the robot) should reach
/// `target` within the impulse's bounds.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Row {
    pub(crate) a: usize,
    pub(crate) b: usize,
    pub(crate) ja: [f64; 6],
    pub(crate) jb: [f64; 6],
    pub(crate) ma: [f64; 6],
    pub(crate) mb: [f64; 6],
    /// Side `a` is the robot: its joint-space Jacobian row and response in
    /// `RobotRows` at this index (`ja`, `ma` are then zero).
    pub(crate) robot: Option<usize>,
    /// Whether side `a` (`b`) is an object that moves: a fixed object's velocity stays
    /// zero and a robot row's `a` side is its joints, so the sweep skips such a side.
    pub(crate) moves_a: bool,
    pub(crate) moves_b: bool,
    pub(crate) w: f64,
    /// 1/(`w` + `cfm`), the row's effective mass (0 where `w` is not positive).
    pub(crate) inv_w: f64,
    pub(crate) target: f64,
    /// Constraint force mixing of a compliant contact (m/s per N·s; 0: rigid).
    pub(crate) cfm: f64,
    /// A bounded row's coefficient: |impulse| ≤ `mu` × its normal row's impulse.
    pub(crate) mu: f64,
    /// Its normal row (index into the normal rows), for bounded rows.
    pub(crate) normal: usize,
    /// The accumulated impulse (N·s, or N·m·s for a torque row).
    pub(crate) impulse: f64,
}

/// The robot's side of the rows: per row its joint-space Jacobian j (1 × n) and the
/// joints' velocity response to a unit impulse M⁻¹jᵀ, from buffers kept between steps.
#[derive(Debug, Clone, Default)]
pub(crate) struct RobotRows {
    pub(crate) j: Vec<Vec<f64>>,
    pub(crate) aj: Vec<Vec<f64>>,
    pub(crate) used: usize,
    /// The contact point's Jacobian columns (base frame), linear and angular.
    lin: Vec<Vector3<f64>>,
    ang: Vec<Vector3<f64>>,
}

impl RobotRows {
    /// A fresh row's buffers, grown only when more rows than ever before are needed.
    fn next(&mut self, n: usize) -> usize {
        if self.used == self.j.len() {
            self.j.push(vec![0.0; n]);
            self.aj.push(vec![0.0; n]);
        }
        self.used += 1;
        self.used - 1
    }

    /// Room for `rows` rows of `n` joints.
    pub(crate) fn reserve(&mut self, rows: usize, n: usize) {
        while self.j.len() < rows {
            self.j.push(vec![0.0; n]);
            self.aj.push(vec![0.0; n]);
        }
        self.lin.resize(n, Vector3::zeros());
        self.ang.resize(n, Vector3::zeros());
    }
}

/// The rows of one step, by kind, in the order the solver visits them.
#[derive(Debug, Clone, Default)]
pub(crate) struct Rows {
    pub(crate) normal: Vec<Row>,
    /// Lateral friction rows in pairs (2k, 2k + 1) solved together on the cone.
    pub(crate) friction: Vec<Row>,
    /// Spinning and rolling rows, each in its own box.
    pub(crate) torsion: Vec<Row>,
    pub(crate) robot: RobotRows,
}

/// The objects as the rows read them: their state, the free velocities and each one's
/// world inverse inertia at the step's poses.
#[derive(Clone, Copy)]
pub(crate) struct Bodies<'a> {
    pub(crate) objects: &'a [Object],
    pub(crate) vel: &'a [[f64; 6]],
    pub(crate) inv_inertia: &'a [Matrix3<f64>],
}

/// Bullet's contact settings (PyBullet's defaults, `PhysicsServerCommandProcessor`'s
/// world setup): the contact ERP, the linear slop added to every distance.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RowSettings {
    pub(crate) dt: f64,
    pub(crate) erp: f64,
    pub(crate) linear_slop: f64,
}

/// Two unit tangents perpendicular to `n` (Bullet's `btPlaneSpace1`: for a vertical
/// normal, the world's x and y axes).
fn tangents(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    if n.z.abs() > std::f64::consts::FRAC_1_SQRT_2 {
        // Choose p in the y-z plane.
        let a = n.y * n.y + n.z * n.z;
        let k = 1.0 / a.sqrt();
        let p = Vector3::new(0.0, -n.z * k, n.y * k);
        let q = Vector3::new(a * k, -n.x * p.z, n.x * p.y);
        (q, p)
    } else {
        // Choose p in the x-y plane.
        let a = n.x * n.x + n.y * n.y;
        let k = 1.0 / a.sqrt();
        let p = Vector3::new(-n.y * k, n.x * k, 0.0);
        let q = Vector3::new(-n.z * p.y, n.z * p.x, a * k);
        (p, q)
    }
}

impl Rows {
    /// Room for `points` contact points' rows and `pairs` pairs' torsion rows.
    pub(crate) fn reserve(&mut self, points: usize, pairs: usize) {
        let grow = |v: &mut Vec<Row>, n: usize| v.reserve(n.saturating_sub(v.len()));
        grow(&mut self.normal, points);
        grow(&mut self.friction, 2 * points);
        grow(&mut self.torsion, 3 * pairs);
    }

    pub(crate) fn clear(&mut self) {
        self.robot.used = 0;
        self.normal.clear();
        self.friction.clear();
        self.torsion.clear();
    }

    /// The rows of `contacts` for the objects' current poses and (unconstrained)
    /// velocities `vel`, and the robot's where a contact is one of its links'.
    pub(crate) fn build(
        &mut self,
        bodies: Bodies<'_>,
        contacts: &[ContactPoint],
        s: RowSettings,
        mut robot: Option<&mut WorldRobot>,
    ) -> Result<(), SimError> {
        self.clear();
        let Bodies {
            objects,
            vel,
            inv_inertia,
        } = bodies;
        for c in contacts {
            let ob = &objects[c.b];
            let (mat_a, compliance) = match (c.robot, robot.as_deref()) {
                (Some((link, _)), Some(r)) => {
                    (r.materials[link.index()], r.compliance[link.index()])
                }
                _ => (objects[c.a].material, None),
            };
            let mb = ob.material;
            let mu = (mat_a.lateral_friction * mb.lateral_friction).min(10.0);
            let spin = (mat_a.spinning_friction * mb.lateral_friction
                + mb.spinning_friction * mat_a.lateral_friction)
                .min(10.0);
            let roll = (mat_a.rolling_friction * mb.lateral_friction
                + mb.rolling_friction * mat_a.lateral_friction)
                .min(10.0);
            let restitution = mat_a.restitution * mb.restitution;
            let rb = c.point_b - ob.position();
            let (t1, t2) = tangents(&c.normal);
            // The rows' directions: linear ones at the point, angular ones about an axis.
            let mut dirs = [
                (c.normal, false),
                (t1, false),
                (t2, false),
                (c.normal, true),
                (t1, true),
                (t2, true),
            ];
            let wanted = 3 + if c.first_of_pair {
                usize::from(spin > 0.0) + 2 * usize::from(roll > 0.0)
            } else {
                0
            };
            if c.first_of_pair && spin <= 0.0 {
                dirs.copy_within(4..6, 3);
            }
            let mut made = [Row::default(); 6];
            for (row, &(d, angular)) in made.iter_mut().zip(&dirs).take(wanted) {
                let (lb, ab) = if angular {
                    (Vector3::zeros(), -d)
                } else {
                    (-d, -rb.cross(&d))
                };
                *row = object_side(c.b, ob, &inv_inertia[c.b], lb, ab, false);
                match (c.robot, robot.as_deref_mut()) {
                    (Some(_), Some(_)) => {}
                    _ => {
                        let oa = &objects[c.a];
                        let ra = c.point_a - oa.position();
                        let (la, aa) = if angular {
                            (Vector3::zeros(), d)
                        } else {
                            (d, ra.cross(&d))
                        };
                        let side = object_side(c.a, oa, &inv_inertia[c.a], la, aa, true);
                        row.a = c.a;
                        row.ja = side.ja;
                        row.ma = side.ma;
                    }
                }
                row.w = dot6(&row.ja, &row.ma) + dot6(&row.jb, &row.mb);
            }
            let mut robot_u = 0.0;
            if let (Some((link, local)), Some(r)) = (c.robot, robot.as_deref_mut()) {
                robot_u =
                    self.robot_side(r, link, &local, &dirs[..wanted], &mut made[..wanted], s.dt)?;
            }
            // Normal: speculative (distance > 0) lets the gap close in one step; an overlap
            // is pushed out at ERP × depth per step (a compliant link: its spring–damper);
            // restitution from the approach speed.
            let n = &mut made[0];
            let distance = c.distance + s.linear_slop;
            let u = dot6(&n.ja, &vel[n.a]) + dot6(&n.jb, &vel[n.b]) + robot_u;
            let bounce = (-u * restitution).max(0.0);
            n.target = match compliance {
                Some((k, d)) => {
                    let soft = k * s.dt + d;
                    n.cfm = 1.0 / (soft * s.dt);
                    if c.distance > 0.0 {
                        -c.distance / s.dt
                    } else {
                        -k * c.distance / soft
                    }
                }
                None if distance > 0.0 => bounce - distance / s.dt,
                None => bounce - distance * s.erp / s.dt,
            };
            for row in &mut made[..wanted] {
                row.moves_a = row.robot.is_none() && objects[row.a].moves();
                row.moves_b = objects[row.b].moves();
            }
            let k = self.normal.len();
            self.normal.push(made[0]);
            for f in &mut made[1..3] {
                f.mu = mu;
                f.normal = k;
                self.friction.push(*f);
            }
            for (i, r) in made[3..wanted].iter_mut().enumerate() {
                let is_spin = spin > 0.0 && i == 0;
                r.mu = if is_spin { spin } else { roll };
                r.normal = k;
                self.torsion.push(*r);
            }
        }
        // Each row's effective mass 1/(w + cfm) (Bullet's `m_jacDiagABInv`; the friction,
        // spinning and rolling rows have no cfm): the sweeps multiply by it.
        for r in self
            .normal
            .iter_mut()
            .chain(&mut self.friction)
            .chain(&mut self.torsion)
        {
            r.inv_w = if r.w > 0.0 { 1.0 / (r.w + r.cfm) } else { 0.0 };
        }
        Ok(())
    }

    /// The robot's side of one contact's rows (`dirs`: world directions, angular or
    /// not, one per row of `rows`): Jacobian rows at the link point, their responses
    /// M⁻¹jᵀ = A jᵀ/Δt, their share of w; returns the normal row's robot velocity j·q̇.
    fn robot_side(
        &mut self,
        robot: &mut WorldRobot,
        link: LinkId,
        local: &Point3<f64>,
        dirs: &[(Vector3<f64>, bool)],
        rows: &mut [Row],
        dt: f64,
    ) -> Result<f64, SimError> {
        let to_base = robot.base.rotation.inverse();
        let jac = robot.arm.point_jacobian(link, local)?;
        let n = jac.cols();
        let rr = &mut self.robot;
        rr.reserve(0, n);
        for col in 0..n {
            rr.lin[col] = jac.linear(col);
            rr.ang[col] = jac.angular(col);
        }
        let (a, v) = robot.arm.solver_state();
        let mut u = 0.0;
        for (i, (row, &(d, angular))) in rows.iter_mut().zip(dirs).enumerate() {
            let k = rr.next(n);
            let d_base = to_base * d;
            for col in 0..n {
                rr.j[k][col] = if angular { rr.ang[col] } else { rr.lin[col] }.dot(&d_base);
            }
            let mut w = 0.0;
            for r in 0..n {
                let x: f64 = (0..n).map(|col| a[(r, col)] * rr.j[k][col]).sum::<f64>() / dt;
                rr.aj[k][r] = x;
                w += rr.j[k][r] * x;
            }
            if i == 0 {
                u = (0..n).map(|col| rr.j[k][col] * v[col]).sum();
            }
            row.robot = Some(k);
            row.a = row.b;
            row.w += w;
        }
        Ok(u)
    }
}

impl Row {
    /// u = J·V for the object velocities `vel` and the robot's joint velocities `qd`.
    /// A side that does not move adds nothing: skipped (the sum is the same to the bit).
    #[inline]
    pub(crate) fn velocity(&self, vel: &[[f64; 6]], qd: &[f64], robot: &RobotRows) -> f64 {
        let mut u = match (self.moves_a, self.moves_b) {
            (true, true) => dot(&self.ja, &vel[self.a]) + dot(&self.jb, &vel[self.b]),
            (false, true) => dot(&self.jb, &vel[self.b]),
            (true, false) => dot(&self.ja, &vel[self.a]),
            (false, false) => 0.0,
        };
        if let Some(k) = self.robot {
            u += dot(&robot.j[k], qd);
        }
        u
    }
}

pub(crate) fn dot6(x: &[f64; 6], y: &[f64; 6]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// One object's side of a row of Jacobian (l, a): [l, a] and its response M⁻¹[l, a]ᵀ
/// (`inv_inertia`: its world inverse inertia); as side `a` (`first`) or `b`.
fn object_side(
    index: usize,
    o: &Object,
    inv_inertia: &Matrix3<f64>,
    l: Vector3<f64>,
    a: Vector3<f64>,
    first: bool,
) -> Row {
    let w = inv_inertia * a;
    let m = o.inverse_mass();
    let j = [l.x, l.y, l.z, a.x, a.y, a.z];
    let r = [l.x * m, l.y * m, l.z * m, w.x, w.y, w.z];
    if first {
        Row {
            a: index,
            ja: j,
            ma: r,
            ..Row::default()
        }
    } else {
        Row {
            a: index,
            b: index,
            jb: j,
            mb: r,
            ..Row::default()
        }
    }
}
