//! The objects' projected Gauss–Seidel (Bullet's `btSequentialImpulseConstraintSolver`,
//! with PyBullet's sweep count): from zero impulses, each sweep visits every normal row
//! (impulse ≥ 0; a compliant one with its constraint force mixing), then every pair of
//! friction rows together, projected onto the cone |fₜ| ≤ μ·fₙ (Bullet's implicit cone
//! friction), then the spinning and rolling rows, each in its box ±μ·fₙ. A row whose side
//! `a` is the robot moves the robot's joint velocities too, so that a world with a robot
//! sweeps its motor rows (`articulated/pgs.rs`) and these in one loop.

use super::contact_rows::{RobotRows, Row, Rows};
use crate::articulated::onto_cone;

/// Apply impulse change `d` of `row` to the velocities.
#[inline]
fn apply(row: &Row, d: f64, vel: &mut [[f64; 6]], qd: &mut [f64], robot: &RobotRows) {
    if row.moves_a {
        for (x, m) in vel[row.a].iter_mut().zip(&row.ma) {
            *x += d * m;
        }
    }
    if row.moves_b {
        for (x, m) in vel[row.b].iter_mut().zip(&row.mb) {
            *x += d * m;
        }
    }
    if let Some(k) = row.robot {
        for (x, m) in qd.iter_mut().zip(&robot.aj[k]) {
            *x += d * m;
        }
    }
}

/// One sweep over `rows` on the object velocities `vel` and the robot's joint velocities
/// `qd` (empty without a robot), changed in place; the largest squared velocity change of
/// a row in it.
pub(crate) fn sweep(rows: &mut Rows, vel: &mut [[f64; 6]], qd: &mut [f64]) -> f64 {
    let robot = &rows.robot;
    let mut worst: f64 = 0.0;
    for r in rows.normal.iter_mut() {
        if r.w <= 0.0 {
            continue;
        }
        let u = r.velocity(vel, qd, robot);
        let new = (r.impulse + (r.target - u - r.cfm * r.impulse) * r.inv_w).max(0.0);
        let d = new - r.impulse;
        if d != 0.0 {
            apply(r, d, vel, qd, robot);
            r.impulse = new;
            worst = worst.max((d * r.w).powi(2));
        }
    }
    for pair in rows.friction.chunks_exact_mut(2) {
        let [ra, rb] = pair else { continue };
        if ra.w <= 0.0 || rb.w <= 0.0 {
            continue;
        }
        let limit = ra.mu * rows.normal[ra.normal].impulse;
        // Both rows' unprojected impulses from the same velocities, then the cone.
        let sa = ra.impulse + (ra.target - ra.velocity(vel, qd, robot)) * ra.inv_w;
        let sb = rb.impulse + (rb.target - rb.velocity(vel, qd, robot)) * rb.inv_w;
        let (fa, fb) = onto_cone(sa, sb, limit);
        let (da, db) = (fa - ra.impulse, fb - rb.impulse);
        apply(ra, da, vel, qd, robot);
        apply(rb, db, vel, qd, robot);
        ra.impulse = fa;
        rb.impulse = fb;
        worst = worst.max((da * ra.w + db * rb.w).powi(2));
    }
    for r in rows.torsion.iter_mut() {
        if r.w <= 0.0 {
            continue;
        }
        let limit = r.mu * rows.normal[r.normal].impulse;
        let u = r.velocity(vel, qd, robot);
        let new = (r.impulse + (r.target - u) * r.inv_w).clamp(-limit, limit);
        let d = new - r.impulse;
        if d != 0.0 {
            apply(r, d, vel, qd, robot);
            r.impulse = new;
            worst = worst.max((d * r.w).powi(2));
        }
    }
    worst
}

/// Solve `rows` without a robot: sweeps until none changes a velocity by more than
/// √`residual`, at most `sweeps`; the sweeps it took.
pub(crate) fn solve(rows: &mut Rows, vel: &mut [[f64; 6]], sweeps: usize, residual: f64) -> usize {
    for k in 0..sweeps {
        if sweep(rows, vel, &mut []) <= residual {
            return k + 1;
        }
    }
    sweeps
}
