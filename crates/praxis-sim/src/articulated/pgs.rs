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
use super::cholesky::{spd_factor, spd_inverse};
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
        // A = Δt M⁻¹ from one Cholesky factor, and the free motion v_free = v − A·bias.
        for r in 0..n {
            for c in 0..n {
                s.sub[r * n + c] = self.mass[(r, c)];
            }
        }
        spd_factor(&mut s.sub, n)?;
        spd_inverse(&s.sub, n, &mut s.inverse_rows, &mut s.rhs);
        for r in 0..n {
            for c in 0..n {
                s.inverse[(r, c)] = dt * s.inverse_rows[r * n + c];
            }
        }
        let a = &s.inverse;
        for i in 0..n {
            // Each motor row's effective mass 1/(j A jᵀ) = 1/Aᵢᵢ (Bullet's `m_jacDiagABInv`:
            // the sweeps multiply by it).
            s.inv_w[i] = 1.0 / a[(i, i)];
        }
        for r in 0..n {
            s.v_free[r] = self.v[r] - (0..n).map(|c| a[(r, c)] * s.bias[c]).sum::<f64>();
        }
        for &e in &self.touching {
            for row in &mut self.contact_rows[e] {
                row.aj.gemv(1.0, a, &row.j, 0.0);
                row.w = row.j.dot(&row.aj);
                row.inv_w = 1.0 / (row.w + row.cfm);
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
        // A's columns as slices (column-major storage): the hot loop on plain arrays.
        let columns = a.as_slice();
        let vs = v.as_mut_slice();
        let forward = sweep % 2 == 1;
        let mut residual = match n {
            // The Panda with its fingers, and the arm alone: the rows' loop unrolled with
            // the velocities in registers (the same operations in the same order).
            9 => motor_rows::<9>(columns, &s.inv_w, &mut s.tau, &s.wanted, limit, vs, forward),
            7 => motor_rows::<7>(columns, &s.inv_w, &mut s.tau, &s.wanted, limit, vs, forward),
            _ => motor_rows_any(columns, &s.inv_w, &mut s.tau, &s.wanted, limit, vs, forward),
        };
        for &e in &self.touching {
            let f = &mut self.contact_forces[e];
            let r = &self.contact_rows[e][0];
            let u = r.j.dot(v);
            let new = (f[0] + (r.target - u - r.cfm * f[0]) * r.inv_w).max(0.0);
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
            let sum_a = f[1] + (ra.target - ra.j.dot(v)) * ra.inv_w;
            let sum_b = f[2] + (rb.target - rb.j.dot(v)) * rb.inv_w;
            let limit = mu * f[0];
            // sqrt(a² + b²), not libm's slower `hypot`: forces are far from overflow.
            let norm = (sum_a * sum_a + sum_b * sum_b).sqrt();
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

/// One sweep over the motor rows of an n-joint robot (n = `v.len()`): row i's force moves
/// toward the wanted velocity through A's column i (`inv_w[i]` = 1/Aᵢᵢ), within
/// ±`limit[i]`, in reverse joint order unless `forward`; the largest squared velocity
/// change of a row.
#[inline]
fn motor_rows_any(
    columns: &[f64],
    inv_w: &[f64],
    tau: &mut [f64],
    wanted: &[f64],
    limit: &[f64],
    v: &mut [f64],
    forward: bool,
) -> f64 {
    let n = v.len();
    let mut residual: f64 = 0.0;
    for k in 0..n {
        let i = if forward { k } else { n - 1 - k };
        let column = &columns[i * n..(i + 1) * n];
        residual = residual.max(motor_row(i, column, inv_w[i], wanted[i], limit[i], v, tau));
    }
    residual
}

/// [`motor_rows_any`] for `N` joints known at compile time, on local copies of the
/// velocities and forces (kept in registers): the same function, so the same bits.
#[inline]
fn motor_rows<const N: usize>(
    columns: &[f64],
    inv_w: &[f64],
    tau: &mut [f64],
    wanted: &[f64],
    limit: &[f64],
    v: &mut [f64],
    forward: bool,
) -> f64 {
    let (Ok(vv), Ok(t)) = (
        <&mut [f64; N]>::try_from(&mut *v),
        <&mut [f64; N]>::try_from(&mut *tau),
    ) else {
        return motor_rows_any(columns, inv_w, tau, wanted, limit, v, forward);
    };
    let (mut x, mut f) = (*vv, *t);
    let residual = motor_rows_any(columns, inv_w, &mut f, wanted, limit, &mut x, forward);
    *vv = x;
    *t = f;
    residual
}

/// Motor row `i`: its force `f[i]` updated, the velocities `x` moved by the change through
/// A's column i; the squared velocity change (0 without a change).
#[inline(always)]
fn motor_row(
    i: usize,
    column: &[f64],
    inv_w: f64,
    wanted: f64,
    limit: f64,
    x: &mut [f64],
    f: &mut [f64],
) -> f64 {
    let new = (f[i] + (wanted - x[i]) * inv_w).clamp(-limit, limit);
    let d = new - f[i];
    if d == 0.0 {
        return 0.0;
    }
    for (xj, c) in x.iter_mut().zip(column) {
        *xj += d * c;
    }
    f[i] = new;
    (d * column[i]).powi(2)
}
