//! The objects' projected Gauss–Seidel (Bullet's `btSequentialImpulseConstraintSolver`,
//! with PyBullet's sweep count and stopping rule): from zero impulses, each sweep visits
//! every normal row (impulse ≥ 0), then every pair of friction rows together, projected
//! onto the cone |fₜ| ≤ μ·fₙ (Bullet's implicit cone friction), then the spinning and
//! rolling rows, each in its box ±μ·fₙ; at most `sweeps` sweeps, ending once no row's
//! velocity changes by more than √`residual` in one.

use super::contact_rows::{Row, Rows};

/// Apply impulse change `d` of `row` to the velocities.
fn apply(row: &Row, d: f64, vel: &mut [[f64; 6]]) {
    for (x, m) in vel[row.a].iter_mut().zip(&row.ma) {
        *x += d * m;
    }
    for (x, m) in vel[row.b].iter_mut().zip(&row.mb) {
        *x += d * m;
    }
}

/// Solve `rows` on the velocities `vel` (changed in place); the sweeps it took.
pub(crate) fn solve(rows: &mut Rows, vel: &mut [[f64; 6]], sweeps: usize, residual: f64) -> usize {
    for sweep in 0..sweeps {
        let mut worst: f64 = 0.0;
        for r in rows.normal.iter_mut() {
            if r.w <= 0.0 {
                continue;
            }
            let new = (r.impulse + (r.target - r.velocity(vel)) / r.w).max(0.0);
            let d = new - r.impulse;
            if d != 0.0 {
                apply(r, d, vel);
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
            let sa = ra.impulse + (ra.target - ra.velocity(vel)) / ra.w;
            let sb = rb.impulse + (rb.target - rb.velocity(vel)) / rb.w;
            let norm = sa.hypot(sb);
            let (fa, fb) = if norm <= limit {
                (sa, sb)
            } else if limit > 0.0 {
                (sa * limit / norm, sb * limit / norm)
            } else {
                (0.0, 0.0)
            };
            let (da, db) = (fa - ra.impulse, fb - rb.impulse);
            apply(ra, da, vel);
            apply(rb, db, vel);
            ra.impulse = fa;
            rb.impulse = fb;
            worst = worst.max((da * ra.w + db * rb.w).powi(2));
        }
        for r in rows.torsion.iter_mut() {
            if r.w <= 0.0 {
                continue;
            }
            let limit = r.mu * rows.normal[r.normal].impulse;
            let new = (r.impulse + (r.target - r.velocity(vel)) / r.w).clamp(-limit, limit);
            let d = new - r.impulse;
            if d != 0.0 {
                apply(r, d, vel);
                r.impulse = new;
                worst = worst.max((d * r.w).powi(2));
            }
        }
        if worst <= residual {
            return sweep + 1;
        }
    }
    sweeps
}
