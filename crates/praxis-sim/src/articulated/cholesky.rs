//! Dense symmetric positive definite kernels of a step (row-major, in place, allocation
//! free): the Cholesky factor, its substitution, and the unlocked joints' accelerations.

use nalgebra::DMatrix;

use super::Scratch;
use crate::SimError;

impl Scratch {
    /// Joint accelerations M⁻¹(τ − bias) of the scratch's torques and bias into
    /// `stages[out]`, the locked joints held still: the unlocked joints' block of M solved
    /// alone, the locked joints' accelerations zero.
    pub(super) fn solve_unlocked(
        &mut self,
        mass: &DMatrix<f64>,
        locked: &[bool],
        out: usize,
    ) -> Result<(), SimError> {
        self.idx.clear();
        self.idx.extend((0..locked.len()).filter(|&i| !locked[i]));
        let k = self.idx.len();
        for (r, &i) in self.idx.iter().enumerate() {
            self.rhs[r] = self.tau[i] - self.bias[i];
            for (c, &j) in self.idx.iter().enumerate() {
                self.sub[r * k + c] = mass[(i, j)];
            }
        }
        spd_solve(&mut self.sub[..k * k], k, &mut self.rhs[..k])?;
        let a = &mut self.stages[out];
        a.fill(0.0);
        for (r, &i) in self.idx.iter().enumerate() {
            a[i] = self.rhs[r];
        }
        Ok(())
    }
}

/// Cholesky factor L (Lᵀ L = A, lower triangle, row-major) of a k × k symmetric positive
/// definite matrix in place; a matrix that is not (a physics blow-up) is an error.
pub(super) fn spd_factor(a: &mut [f64], k: usize) -> Result<(), SimError> {
    for j in 0..k {
        let mut d = a[j * k + j];
        for p in 0..j {
            d -= a[j * k + p] * a[j * k + p];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(SimError::NonFinite {
                joint: "mass matrix (not positive definite)".into(),
                steps: 0,
            });
        }
        let d = d.sqrt();
        a[j * k + j] = d;
        for i in j + 1..k {
            let mut x = a[i * k + j];
            for p in 0..j {
                x -= a[i * k + p] * a[j * k + p];
            }
            a[i * k + j] = x / d;
        }
    }
    Ok(())
}

/// Solve L Lᵀ x = b in place with the factor of [`spd_factor`].
pub(super) fn spd_substitute(l: &[f64], k: usize, b: &mut [f64]) {
    forward(l, k, b);
    backward(l, k, b);
}

/// A⁻¹ into `y` (k × k, row-major: `y[i * k + c]` is row i of column c) with the factor of
/// [`spd_factor`], `x` a scratch of k. Every column gets the operations, in the same order,
/// of [`spd_substitute`] of the unit vector e_c with its forward pass started at row c
/// (above it the unit vector's zeros stay zeros, and below it they add nothing), so the
/// same bits; done for all columns at once, so the inner loops run along a row of `y`.
pub(super) fn spd_inverse(l: &[f64], k: usize, y: &mut [f64], x: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has the instructions `spd_inverse_avx2` is compiled for.
        return unsafe { spd_inverse_avx2(l, k, y, x) };
    }
    spd_inverse_sized(l, k, y, x)
}

/// [`spd_inverse_sized`] compiled with AVX2 (wider vectors for the loops along a row;
/// no fused multiply-adds, so the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn spd_inverse_avx2(l: &[f64], k: usize, y: &mut [f64], x: &mut [f64]) {
    spd_inverse_sized(l, k, y, x)
}

/// [`spd_inverse`] on fixed-size arrays for the Panda with its fingers (9) and the arm
/// alone (7), on slices otherwise.
#[inline(always)]
fn spd_inverse_sized(l: &[f64], k: usize, y: &mut [f64], x: &mut [f64]) {
    match k {
        9 => spd_inverse_n::<9>(l, y, x),
        7 => spd_inverse_n::<7>(l, y, x),
        _ => spd_inverse_any(l, k, y, x),
    }
}

/// [`spd_inverse_any`] for `N` × `N` known at compile time: the same operations in the
/// same order, on arrays (no bounds checks, constant trip counts).
#[inline(always)]
fn spd_inverse_n<const N: usize>(l: &[f64], y: &mut [f64], x: &mut [f64]) {
    let (Some(l), Some(y)) = (
        l.get(..N * N)
            .and_then(|l| <&[[f64; N]; N]>::try_from(l.as_chunks::<N>().0).ok()),
        y.get_mut(..N * N)
            .and_then(|y| <&mut [[f64; N]; N]>::try_from(y.as_chunks_mut::<N>().0).ok()),
    ) else {
        return spd_inverse_any(l, N, y, x);
    };
    let mut x: [f64; N];
    // Forward: L Y = I; column c's entries above row c are zero.
    for i in 0..N {
        x = [0.0; N];
        x[i] = 1.0;
        for p in 0..i {
            let lip = l[i][p];
            for c in 0..=p {
                x[c] -= lip * y[p][c];
            }
        }
        let d = l[i][i];
        for c in 0..N {
            y[i][c] = if c <= i { x[c] / d } else { 0.0 };
        }
    }
    // Backward: Lᵀ X = Y, from the last row up, in place.
    for i in (0..N).rev() {
        x = y[i];
        for p in i + 1..N {
            let lpi = l[p][i];
            for c in 0..N {
                x[c] -= lpi * y[p][c];
            }
        }
        let d = l[i][i];
        for c in 0..N {
            y[i][c] = x[c] / d;
        }
    }
}

/// [`spd_inverse`] for any size, on slices.
#[inline(always)]
fn spd_inverse_any(l: &[f64], k: usize, y: &mut [f64], x: &mut [f64]) {
    let (y, x) = (&mut y[..k * k], &mut x[..k]);
    // Forward: L Y = I; column c's entries above row c are zero.
    for i in 0..k {
        x.fill(0.0);
        x[i] = 1.0;
        for p in 0..i {
            let lip = l[i * k + p];
            for (xc, yc) in x[..=p].iter_mut().zip(&y[p * k..p * k + p + 1]) {
                *xc -= lip * yc;
            }
        }
        let d = l[i * k + i];
        let row = &mut y[i * k..(i + 1) * k];
        for (yc, xc) in row[..=i].iter_mut().zip(&x[..=i]) {
            *yc = xc / d;
        }
        row[i + 1..].fill(0.0);
    }
    // Backward: Lᵀ X = Y, from the last row up, in place.
    for i in (0..k).rev() {
        x.copy_from_slice(&y[i * k..(i + 1) * k]);
        for p in i + 1..k {
            let lpi = l[p * k + i];
            for (xc, yc) in x.iter_mut().zip(&y[p * k..(p + 1) * k]) {
                *xc -= lpi * yc;
            }
        }
        let d = l[i * k + i];
        for (yc, xc) in y[i * k..(i + 1) * k].iter_mut().zip(x.iter()) {
            *yc = xc / d;
        }
    }
}

/// L y = b in place.
fn forward(l: &[f64], k: usize, b: &mut [f64]) {
    for i in 0..k {
        let mut x = b[i];
        for p in 0..i {
            x -= l[i * k + p] * b[p];
        }
        b[i] = x / l[i * k + i];
    }
}

/// Lᵀ x = y in place.
fn backward(l: &[f64], k: usize, b: &mut [f64]) {
    for i in (0..k).rev() {
        let mut x = b[i];
        for p in i + 1..k {
            x -= l[p * k + i] * b[p];
        }
        b[i] = x / l[i * k + i];
    }
}

/// Solve A x = b in place for a symmetric positive definite A (overwritten by its factor).
pub(super) fn spd_solve(a: &mut [f64], k: usize, b: &mut [f64]) -> Result<(), SimError> {
    spd_factor(a, k)?;
    spd_substitute(a, k, b);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// All columns at once give each column's bits of one substitution of a unit vector.
    #[test]
    fn the_inverse_is_bitwise_the_substitutions_of_the_unit_vectors() {
        // Symmetric positive definite k × k matrices from a fixed recurrence (B Bᵀ + k I).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for k in 1..=12 {
            let b: Vec<f64> = (0..k * k).map(|_| next()).collect();
            let mut l = vec![0.0; k * k];
            for i in 0..k {
                for j in 0..k {
                    let dot: f64 = (0..k).map(|p| b[i * k + p] * b[j * k + p]).sum();
                    l[i * k + j] = dot + if i == j { k as f64 } else { 0.0 };
                }
            }
            spd_factor(&mut l, k).unwrap();
            let (mut y, mut x) = (vec![f64::NAN; k * k], vec![f64::NAN; k]);
            spd_inverse(&l, k, &mut y, &mut x);
            for c in 0..k {
                let mut e = vec![0.0; k];
                e[c] = 1.0;
                spd_substitute(&l, k, &mut e);
                for r in 0..k {
                    assert_eq!(y[r * k + c].to_bits(), e[r].to_bits(), "k {k}, ({r}, {c})");
                }
            }
        }
    }
}
