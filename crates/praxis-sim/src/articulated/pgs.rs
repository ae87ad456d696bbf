//! Motors and contacts solved together by PyBullet's projected Gauss–Seidel (Bullet's
//! `btMultiBodyConstraintSolver`, with its sweep count and stopping rule), on
//! A = Δt M⁻¹ from zero forces: per sweep the motor rows (in reverse joint order on even
//! sweeps, forward on odd ones), then every ground contact's normal row, then its two
//! friction rows together, projected onto the friction cone |fₜ| ≤ μ fₙ (Bullet's implicit
//! cone friction: forces outside it scaled onto it); at most [`PGS_SWEEPS`] sweeps,
//! ending once no row's velocity changes by more than √[`PGS_RESIDUAL`] in a sweep. Not
//! the exact solution of the box-constrained problem: PyBullet's, to its iterations
//! (panda-gym's motion depends on them). `pgs_prepare` sets a step's solve up and
//! `pgs_sweep` runs one sweep, so that a world with objects can sweep their rows in the
//! same loop (`objects/`).

// The solve indexes several per-joint vectors by the same joint.
#![allow(clippy::needless_range_loop)]

use super::ArticulatedRobot;
use super::cholesky::{spd_factor, spd_inverse_column};
use crate::SimError;

/// Projected Gauss–Seidel sweeps per step at most (PyBullet's default `numSolverIterations`).
pub(crate) const PGS_SWEEPS: usize = 50;
/// The sweeps stop once the largest squared velocity change of a row in a sweep is at most
/// this ((m/s)² or (rad/s)²; PyBullet's default `solverResidualThreshold`, which Bullet
/// compares with the squared change).
pub(crate) const PGS_RESIDUAL: f64 = 1e-7;

impl ArticulatedRobot {
    /// The solve's set-up: A = Δt M⁻¹, the free motion, the contact rows' responses, zero
    /// forces; the velocities start at the free motion.
    pub(crate) fn pgs_prepare(&mut self, dt: f64) -> Result<(), SimError> {
        let n = self.q.len();
        let s = &mut self.scratch;
        // A = Δt M⁻¹ column by column from one Cholesky factor, and the free motion
        // v_free = v − A·bias.
        for r in 0..n {
            for c in 0..n {
                s.sub[r * n + c] = self.mass[(r, c)];
            }
        }
        spd_factor(&mut s.sub, n)?;
        for c in 0..n {
            spd_inverse_column(&s.sub, n, c, &mut s.rhs);
            for r in 0..n {
                s.inverse[(r, c)] = dt * s.rhs[r];
            }
        }
        let a = &s.inverse;
        for r in 0..n {
            s.v_free[r] = self.v[r] - (0..n).map(|c| a[(r, c)] * s.bias[c]).sum::<f64>();
        }
        for &e in &self.touching {
            for row in &mut self.contact_rows[e] {
                row.aj.gemv(1.0, a, &row.j, 0.0);
                row.w = row.j.dot(&row.aj);
            }
        }
        s.tau.fill(0.0);
        self.contact_forces.iter_mut().for_each(|f| *f = [0.0; 3]);
        s.v_new.copy_from(&s.v_free);
        Ok(())
    }

    /// One sweep over the motor rows and the ground's contact rows (sweep number `sweep`
    /// sets the motor order); the largest squared velocity change of a row in it.
    pub(crate) fn pgs_sweep(&mut self, sweep: usize, limit: &[f64]) -> f64 {
        let n = self.q.len();
        let mu = self.ground.as_ref().map_or(0.0, |g| g.friction);
        let s = &mut self.scratch;
        let a = &s.inverse;
        let v = &mut s.v_new;
        let mut residual: f64 = 0.0;
        // A's columns as slices (column-major storage): the hot loop on plain arrays.
        let columns = a.as_slice();
        let vs = v.as_mut_slice();
        for k in 0..n {
            let i = if sweep % 2 == 1 { k } else { n - 1 - k };
            let column = &columns[i * n..(i + 1) * n];
            let w = column[i];
            let new = (s.tau[i] + (s.wanted[i] - vs[i]) / w).clamp(-limit[i], limit[i]);
            let d = new - s.tau[i];
            if d != 0.0 {
                for (x, c) in vs.iter_mut().zip(column) {
                    *x += d * c;
                }
                s.tau[i] = new;
                residual = residual.max((d * w).powi(2));
            }
        }
        for &e in &self.touching {
            let f = &mut self.contact_forces[e];
            let r = &self.contact_rows[e][0];
            let u = r.j.dot(v);
            let new = (f[0] + (r.target - u - r.cfm * f[0]) / (r.w + r.cfm)).max(0.0);
            let d = new - f[0];
            if d != 0.0 {
                v.axpy(d, &r.aj, 1.0);
                f[0] = new;
                residual = residual.max((d * r.w).powi(2));
            }
        }
        for &e in &self.touching {
            let f = &mut self.contact_forces[e];
            let [_, ra, rb] = &self.contact_rows[e];
            // Both rows' unprojected forces from the same velocities, then the cone.
            let sum_a = f[1] + (ra.target - ra.j.dot(v)) / ra.w;
            let sum_b = f[2] + (rb.target - rb.j.dot(v)) / rb.w;
            let limit = mu * f[0];
            let norm = sum_a.hypot(sum_b);
            let (fa, fb) = if norm <= limit {
                (sum_a, sum_b)
            } else if limit > 0.0 {
                (sum_a * limit / norm, sum_b * limit / norm)
            } else {
                (0.0, 0.0)
            };
            let (da, db) = (fa - f[1], fb - f[2]);
            v.axpy(da, &ra.aj, 1.0);
            v.axpy(db, &rb.aj, 1.0);
            f[1] = fa;
            f[2] = fb;
            residual = residual.max((da * ra.w + db * rb.w).powi(2));
        }
        residual
    }
}
