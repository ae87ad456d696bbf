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
        let mu = self.ground.as_ref().map_or(0.0, |g| g.friction);
        let s = &mut self.scratch;
        let a = &s.inverse;
        let v = &mut s.v_new;
        // A's columns as slices (column-major storage): the hot loop on plain arrays.
        let rows = MotorRows {
            columns: a.as_slice(),
            inv_w: &s.inv_w,
            wanted: &s.wanted,
            limit,
        };
        let forward = sweep % 2 == 1;
        let mut residual = motor_rows(rows, s.tau.as_mut_slice(), v.as_mut_slice(), forward);
        for &e in &self.touching {
            let f = &mut self.contact_forces[e];
            let r = &self.contact_rows[e][0];
            let u = dot(r.j.as_slice(), v.as_slice());
            let new = (f[0] + (r.target - u - r.cfm * f[0]) * r.inv_w).max(0.0);
            let d = new - f[0];
            if d != 0.0 {
                add_scaled(v.as_mut_slice(), d, r.aj.as_slice());
                f[0] = new;
                residual = residual.max((d * r.w).powi(2));
            }
        }
        for &e in &self.touching {
            let f = &mut self.contact_forces[e];
            let [_, ra, rb] = &self.contact_rows[e];
            // Both rows' unprojected forces from the same velocities, then the cone.
            let sum_a = f[1] + (ra.target - dot(ra.j.as_slice(), v.as_slice())) * ra.inv_w;
            let sum_b = f[2] + (rb.target - dot(rb.j.as_slice(), v.as_slice())) * rb.inv_w;
            let limit = mu * f[0];
            let (fa, fb) = onto_cone(sum_a, sum_b, limit);
            let (da, db) = (fa - f[1], fb - f[2]);
            add_scaled(v.as_mut_slice(), da, ra.aj.as_slice());
            add_scaled(v.as_mut_slice(), db, rb.aj.as_slice());
            f[1] = fa;
            f[2] = fb;
            residual = residual.max((da * ra.w + db * rb.w).powi(2));
        }
        residual
    }
}

/// y += a·x (the bits of nalgebra's `axpy(a, x, 1.0)`: a·x + 1·y), on plain slices.
#[inline(always)]
fn add_scaled(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// (`a`, `b`) projected onto the disc of radius `limit` ≥ 0 (Bullet's implicit cone
/// friction: scaled onto it when outside). Inside, the common case, it takes no square
/// root (comparing squares; sqrt(a² + b²), not libm's slower `hypot`, where it scales:
/// impulses are far from overflow).
#[inline(always)]
pub(crate) fn onto_cone(a: f64, b: f64, limit: f64) -> (f64, f64) {
    let squared = a * a + b * b;
    if squared <= limit * limit {
        (a, b)
    } else if limit > 0.0 {
        let k = limit / squared.sqrt();
        (a * k, b * k)
    } else {
        (0.0, 0.0)
    }
}

/// Σ xᵢyᵢ over equally long `x` and `y` in three partial sums (of i mod 3), added at
/// the end: the sweep's rows wait on a third of one running sum's chain of additions.
#[inline(always)]
pub(crate) fn dot(x: &[f64], y: &[f64]) -> f64 {
    let ((xc, xr), (yc, yr)) = (x.as_chunks::<3>(), y.as_chunks::<3>());
    let mut s = [0.0; 3];
    for (a, b) in xc.iter().zip(yc) {
        s[0] += a[0] * b[0];
        s[1] += a[1] * b[1];
        s[2] += a[2] * b[2];
    }
    for (k, (a, b)) in xr.iter().zip(yr).enumerate() {
        s[k] += a * b;
    }
    (s[0] + s[1]) + s[2]
}

/// The motor rows' data for a sweep: A's columns (column-major, n × n), each row's
/// effective mass 1/Aᵢᵢ, wanted velocity and force bound.
#[derive(Clone, Copy)]
struct MotorRows<'a> {
    columns: &'a [f64],
    inv_w: &'a [f64],
    wanted: &'a [f64],
    limit: &'a [f64],
}

/// One sweep over the motor rows of an n-joint robot (n = `x.len()`) on the velocities `x`
/// and forces `f`: row i's force moves toward the wanted velocity through A's column i,
/// within ±`limit[i]`, in reverse joint order unless `forward`; the largest squared
/// velocity change of a row. Every multiply-add is fused (one rounding): on the CPUs
/// that have the instruction it shortens the chain each row waits on, elsewhere libm's
/// `fma` gives the same bits.
fn motor_rows(rows: MotorRows, f: &mut [f64], x: &mut [f64], forward: bool) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has the instructions `motor_rows_fma` is compiled for.
        return unsafe { motor_rows_fma(rows, f, x, forward) };
    }
    motor_rows_sized(rows, f, x, forward)
}

/// [`motor_rows_sized`] compiled with the FMA instructions.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
fn motor_rows_fma(rows: MotorRows, f: &mut [f64], x: &mut [f64], forward: bool) -> f64 {
    motor_rows_sized(rows, f, x, forward)
}

/// [`motor_rows`] on fixed-size arrays for the Panda with its fingers (9) and the arm
/// alone (7), any size otherwise.
#[inline(always)]
fn motor_rows_sized(rows: MotorRows, f: &mut [f64], x: &mut [f64], forward: bool) -> f64 {
    match x.len() {
        9 => motor_rows_n::<9>(rows, f, x, forward),
        7 => motor_rows_n::<7>(rows, f, x, forward),
        _ => motor_rows_any(rows, f, x, forward),
    }
}

/// [`motor_rows`] for any number of joints, on slices.
#[inline(always)]
fn motor_rows_any(rows: MotorRows, f: &mut [f64], x: &mut [f64], forward: bool) -> f64 {
    let n = x.len();
    let mut residual: f64 = 0.0;
    for k in 0..n {
        let i = if forward { k } else { n - 1 - k };
        let column = &rows.columns[i * n..(i + 1) * n];
        let change = motor_row(i, column, rows, x, f);
        if change > residual {
            residual = change;
        }
    }
    residual
}

/// [`motor_rows_any`] for `N` joints known at compile time: the velocities and forces
/// local arrays and every index a constant, so that they stay in registers; the same
/// operations in the same order, so the same bits.
#[inline(always)]
fn motor_rows_n<const N: usize>(
    rows: MotorRows,
    f: &mut [f64],
    x: &mut [f64],
    forward: bool,
) -> f64 {
    let (cols, []) = rows.columns.as_chunks::<N>() else {
        return motor_rows_any(rows, f, x, forward);
    };
    let (Ok(xv), Ok(fv), Ok(cols), true) = (
        <&mut [f64; N]>::try_from(&mut *x),
        <&mut [f64; N]>::try_from(&mut *f),
        <&[[f64; N]; N]>::try_from(cols),
        rows.inv_w.len() == N && rows.wanted.len() == N && rows.limit.len() == N,
    ) else {
        return motor_rows_any(rows, f, x, forward);
    };
    let (mut xl, mut fl) = (*xv, *fv);
    let mut residual: f64 = 0.0;
    // The rows written out with constant indices (a loop over i keeps the velocities in
    // memory); a macro, not a closure, so that they are compiled with the caller's
    // target features.
    macro_rules! row {
        ($i:expr) => {{
            let next = if forward {
                $i + 1
            } else {
                ($i as usize).wrapping_sub(1)
            };
            let change = motor_row_next($i, next, &cols[$i], rows, &mut xl, &mut fl);
            // `max` for the finite changes a sweep makes, without its NaN handling.
            if change > residual {
                residual = change;
            }
        }};
    }
    macro_rules! in_order {
        ($($i:literal)*) => {{
            if N == [$($i),*].len() {
                if forward {
                    $(row!($i);)*
                } else {
                    in_order!(@rev [$($i)*] []);
                }
                true
            } else {
                false
            }
        }};
        (@rev [] [$($r:literal)*]) => { $(row!($r);)* };
        (@rev [$first:literal $($rest:literal)*] [$($r:literal)*]) => {
            in_order!(@rev [$($rest)*] [$first $($r)*])
        };
    }
    let unrolled = in_order!(0 1 2 3 4 5 6 7 8) || in_order!(0 1 2 3 4 5 6);
    if !unrolled {
        residual = motor_rows_any(rows, &mut fl, &mut xl, forward);
    }
    *xv = xl;
    *fv = fl;
    residual
}

/// Motor row `i`'s new force from its velocity `xi` and force `old`: f + (wanted − xᵢ)/Aᵢᵢ
/// within ±limit, with the part that does not wait on xᵢ formed first.
#[inline(always)]
fn motor_force(i: usize, rows: MotorRows, xi: f64, old: f64) -> f64 {
    let (inv_w, limit) = (rows.inv_w[i], rows.limit[i]);
    let start = rows.wanted[i].mul_add(inv_w, old);
    let free = (-xi).mul_add(inv_w, start);
    // `free.clamp(-limit, limit)`, written out: std's is not inlined into the FMA build.
    if free < -limit {
        -limit
    } else if free > limit {
        limit
    } else {
        free
    }
}

/// A velocity `x` moved by a row's force change from `old` to `new` through its entry `c`
/// of A's column: x + (new − old)·c as x − old·c + new·c, so that the chain to the next row
/// waits on one multiply-add after the clamp, not on a subtraction too.
#[inline(always)]
fn moved(x: f64, c: f64, old: f64, new: f64) -> f64 {
    new.mul_add(c, (-old).mul_add(c, x))
}

/// Motor row `i` (its column of A `column`): the force `f[i]` moved toward the wanted
/// velocity within its bound, the velocities `x` moved by the change; the squared
/// velocity change (0 without a change).
#[inline(always)]
fn motor_row(i: usize, column: &[f64], rows: MotorRows, x: &mut [f64], f: &mut [f64]) -> f64 {
    let (old, new) = (f[i], motor_force(i, rows, x[i], f[i]));
    if new == old {
        return 0.0;
    }
    for (xj, c) in x.iter_mut().zip(column) {
        *xj = moved(*xj, *c, old, new);
    }
    f[i] = new;
    ((new - old) * column[i]).powi(2)
}

/// [`motor_row`] with the next row's velocity `x[next]` (if any) moved first and alone,
/// so that the next row does not wait on a vector of velocities.
#[inline(always)]
fn motor_row_next<const N: usize>(
    i: usize,
    next: usize,
    column: &[f64; N],
    rows: MotorRows,
    x: &mut [f64; N],
    f: &mut [f64; N],
) -> f64 {
    let (old, new) = (f[i], motor_force(i, rows, x[i], f[i]));
    if new == old {
        return 0.0;
    }
    if next < N {
        let c = column[next];
        x[next] = moved(x[next], c, old, new);
    }
    for j in 0..N {
        if j != next {
            let c = column[j];
            x[j] = moved(x[j], c, old, new);
        }
    }
    f[i] = new;
    ((new - old) * column[i]).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A sweep's rows for `n` joints: an A with a dominant diagonal, wanted velocities,
    /// bounds that clamp some rows.
    fn problem(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut columns = vec![0.0; n * n];
        for c in 0..n {
            for r in 0..=c {
                let x = if r == c {
                    rng.random_range(1.0..3.0)
                } else {
                    rng.random_range(-0.3..0.3)
                };
                columns[c * n + r] = x;
                columns[r * n + c] = x;
            }
        }
        let inv_w = (0..n).map(|i| 1.0 / columns[i * n + i]).collect();
        let wanted = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let limit = (0..n).map(|_| rng.random_range(0.1..1.5)).collect();
        (columns, inv_w, wanted, limit)
    }

    /// The sweeps the step runs (on this CPU: with FMA where it has it) give the bits of
    /// the portable code (libm's correctly rounded `fma`), for the unrolled sizes and any
    /// other; and they converge to the bounded solution's stationarity.
    #[test]
    fn motor_sweeps_give_the_same_bits_on_every_cpu() {
        for n in [9, 7, 4] {
            let (columns, inv_w, wanted, limit) = problem(n, n as u64);
            let rows = MotorRows {
                columns: &columns,
                inv_w: &inv_w,
                wanted: &wanted,
                limit: &limit,
            };
            let (mut f1, mut x1) = (vec![0.0; n], vec![0.0; n]);
            let (mut f2, mut x2) = (vec![0.0; n], vec![0.0; n]);
            let mut last = f64::INFINITY;
            for sweep in 0..60 {
                let forward = sweep % 2 == 1;
                let r1 = motor_rows(rows, &mut f1, &mut x1, forward);
                let r2 = motor_rows_any(rows, &mut f2, &mut x2, forward);
                assert_eq!(r1.to_bits(), r2.to_bits(), "n {n}, sweep {sweep}");
                last = r1;
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&x1), bits(&x2), "n {n}");
            assert_eq!(bits(&f1), bits(&f2), "n {n}");
            assert!(last < 1e-20, "n {n}: still changing by {last}");
            // Converged: every row at its wanted velocity or pushing at its bound.
            for i in 0..n {
                let at_bound = (f1[i].abs() - limit[i]).abs() < 1e-12;
                assert!(
                    at_bound || (x1[i] - wanted[i]).abs() < 1e-9,
                    "n {n}, row {i}"
                );
                assert!(f1[i].abs() <= limit[i], "n {n}, row {i}");
            }
            // Some row of each problem is clamped, so the bound's branch is exercised.
            assert!((0..n).any(|i| f1[i].abs() == limit[i]), "n {n}");
        }
    }

    #[test]
    fn the_cone_scales_onto_its_rim_and_keeps_what_is_inside() {
        assert_eq!(onto_cone(0.3, 0.4, 1.0), (0.3, 0.4));
        let (a, b) = onto_cone(3.0, 4.0, 1.0);
        assert!((a - 0.6).abs() < 1e-15 && (b - 0.8).abs() < 1e-15);
        assert_eq!(onto_cone(3.0, 4.0, 0.0), (0.0, 0.0));
        assert_eq!(onto_cone(0.0, 0.0, 0.0), (0.0, 0.0));
    }

    #[test]
    fn the_dot_product_in_three_sums_is_the_dot_product() {
        for n in 0..12 {
            let x: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.37).collect();
            let y: Vec<f64> = (0..n).map(|i| 0.5 - i as f64 * 0.11).collect();
            let plain: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
            assert!(
                (dot(&x, &y) - plain).abs() <= 1e-13 * (1.0 + plain.abs()),
                "n {n}"
            );
        }
    }
}
