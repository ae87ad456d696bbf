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
    forward_from(l, k, 0, b);
    backward(l, k, b);
}

/// Column `c` of A⁻¹ into `b` with the factor of [`spd_factor`]: [`spd_substitute`] of the
/// unit vector e_c, its forward pass started at row c (above it the unit vector's zeros
/// stay zeros, and below it they add nothing: the same values as the full pass).
pub(super) fn spd_inverse_column(l: &[f64], k: usize, c: usize, b: &mut [f64]) {
    b[..k].fill(0.0);
    b[c] = 1.0;
    forward_from(l, k, c, b);
    backward(l, k, b);
}

/// L y = b in place, where b's entries above row `from` are zero.
fn forward_from(l: &[f64], k: usize, from: usize, b: &mut [f64]) {
    for i in from..k {
        let mut x = b[i];
        for p in from..i {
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
