//! The constraint rows of the objects' contacts, as Bullet's
//! `btSequentialImpulseConstraintSolver` sets them up: per contact point a normal row
//! (impulse ≥ 0) and two lateral friction rows on the cone |fₜ| ≤ μ·fₙ; per touching
//! pair, at its first point, a spinning row (|τ| ≤ μ_spin·fₙ about the normal) and two
//! rolling rows (|τ| ≤ μ_roll·fₙ about the tangents) where those frictions are set.
//!
//! A row's Jacobian acts on each object's velocity (v, ω): for `a`, J = [d, rₐ × d]; for
//! `b`, the negative of the same about its own centre. `m = M⁻¹Jᵀ` is the response of the
//! velocities to a unit impulse and `w = J·M⁻¹Jᵀ` its inverse effective mass.

use nalgebra::Vector3;

use super::collision::ContactPoint;
use super::object::Object;

/// One row: u = jₐ·Vₐ + j_b·V_b should reach `target` within the impulse's bounds.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Row {
    pub(crate) a: usize,
    pub(crate) b: usize,
    pub(crate) ja: [f64; 6],
    pub(crate) jb: [f64; 6],
    pub(crate) ma: [f64; 6],
    pub(crate) mb: [f64; 6],
    pub(crate) w: f64,
    pub(crate) target: f64,
    /// A bounded row's coefficient: |impulse| ≤ `mu` × its normal row's impulse.
    pub(crate) mu: f64,
    /// Its normal row (index into the normal rows), for bounded rows.
    pub(crate) normal: usize,
    /// The accumulated impulse (N·s, or N·m·s for a torque row).
    pub(crate) impulse: f64,
}

/// The rows of one step, by kind, in the order the solver visits them.
#[derive(Debug, Clone, Default)]
pub(crate) struct Rows {
    pub(crate) normal: Vec<Row>,
    /// Lateral friction rows in pairs (2k, 2k + 1) solved together on the cone.
    pub(crate) friction: Vec<Row>,
    /// Spinning and rolling rows, each in its own box.
    pub(crate) torsion: Vec<Row>,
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
        self.normal.clear();
        self.friction.clear();
        self.torsion.clear();
    }

    /// The rows of `contacts` for the objects' current poses and (unconstrained)
    /// velocities `vel`.
    pub(crate) fn build(
        &mut self,
        objects: &[Object],
        vel: &[[f64; 6]],
        contacts: &[ContactPoint],
        s: RowSettings,
    ) {
        self.clear();
        for c in contacts {
            let (oa, ob) = (&objects[c.a], &objects[c.b]);
            let (ma, mb) = (oa.material, ob.material);
            let mu = (ma.lateral_friction * mb.lateral_friction).min(10.0);
            let spin = (ma.spinning_friction * mb.lateral_friction
                + mb.spinning_friction * ma.lateral_friction)
                .min(10.0);
            let roll = (ma.rolling_friction * mb.lateral_friction
                + mb.rolling_friction * ma.lateral_friction)
                .min(10.0);
            let restitution = ma.restitution * mb.restitution;
            let ra = c.point_a - oa.position();
            let rb = c.point_b - ob.position();
            let linear = |d: Vector3<f64>| row(c, oa, ob, d, ra.cross(&d), -d, -rb.cross(&d));
            let angular =
                |d: Vector3<f64>| row(c, oa, ob, Vector3::zeros(), d, Vector3::zeros(), -d);

            // Normal: speculative (distance > 0) lets the gap close in one step; an overlap
            // is pushed out at ERP × depth per step; restitution from the approach speed.
            let mut n = linear(c.normal);
            let distance = c.distance + s.linear_slop;
            let u = n.velocity(vel);
            let bounce = (-u * restitution).max(0.0);
            n.target = if distance > 0.0 {
                bounce - distance / s.dt
            } else {
                bounce - distance * s.erp / s.dt
            };
            let k = self.normal.len();
            self.normal.push(n);
            let (t1, t2) = tangents(&c.normal);
            for t in [t1, t2] {
                let mut f = linear(t);
                f.mu = mu;
                f.normal = k;
                self.friction.push(f);
            }
            if c.first_of_pair {
                if spin > 0.0 {
                    let mut r = angular(c.normal);
                    r.mu = spin;
                    r.normal = k;
                    self.torsion.push(r);
                }
                if roll > 0.0 {
                    for t in [t1, t2] {
                        let mut r = angular(t);
                        r.mu = roll;
                        r.normal = k;
                        self.torsion.push(r);
                    }
                }
            }
        }
    }
}

impl Row {
    /// u = J·V for the velocities `vel`.
    pub(crate) fn velocity(&self, vel: &[[f64; 6]]) -> f64 {
        dot6(&self.ja, &vel[self.a]) + dot6(&self.jb, &vel[self.b])
    }
}

pub(crate) fn dot6(x: &[f64; 6], y: &[f64; 6]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// A row of Jacobian (la, aa) on `a` and (lb, ab) on `b`.
fn row(
    c: &ContactPoint,
    oa: &Object,
    ob: &Object,
    la: Vector3<f64>,
    aa: Vector3<f64>,
    lb: Vector3<f64>,
    ab: Vector3<f64>,
) -> Row {
    let response = |o: &Object, l: Vector3<f64>, a: Vector3<f64>| {
        let w = o.inverse_inertia_world() * a;
        let m = o.inverse_mass();
        [l.x * m, l.y * m, l.z * m, w.x, w.y, w.z]
    };
    let ja = [la.x, la.y, la.z, aa.x, aa.y, aa.z];
    let jb = [lb.x, lb.y, lb.z, ab.x, ab.y, ab.z];
    let ma = response(oa, la, aa);
    let mb = response(ob, lb, ab);
    Row {
        a: c.a,
        b: c.b,
        w: dot6(&ja, &ma) + dot6(&jb, &mb),
        ja,
        jb,
        ma,
        mb,
        ..Row::default()
    }
}
