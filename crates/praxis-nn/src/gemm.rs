/// Up to this many rows of `A` (a policy acting in a few environments), `A·B` is computed
/// row by row as `n`-wide multiply-adds instead of by matrixmultiply, whose packing costs
/// more than the product at that size.
const SMALL_BATCH: usize = 8;

/// `C ← A·B + β·C` for row-major matrices, with optional transposes: `A` is `m × k`
/// (stored `k × m` when `a_t`), `B` is `k × n` (stored `n × k` when `b_t`), `C` is `m × n`.
///
/// # Panics
/// When a slice is too short for its dimensions (a programming error inside praxis).
#[allow(clippy::too_many_arguments)]
pub fn gemm(
    m: usize,
    k: usize,
    n: usize,
    a: &[f32],
    a_t: bool,
    b: &[f32],
    b_t: bool,
    beta: f32,
    c: &mut [f32],
) {
    assert!(
        a.len() >= m * k && b.len() >= k * n && c.len() >= m * n,
        "gemm: slices too short"
    );
    if m == 0 || n == 0 {
        return;
    }
    let (rsa, csa) = if a_t {
        (1, m as isize)
    } else {
        (k as isize, 1)
    };
    let (rsb, csb) = if b_t {
        (1, k as isize)
    } else {
        (n as isize, 1)
    };
    if m <= SMALL_BATCH && !a_t && !b_t {
        crate::wide::small_gemm(m, k, n, a, b, beta, c);
        return;
    }
    // SAFETY: the asserts above guarantee every index the kernel touches is in bounds.
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            a.as_ptr(),
            rsa,
            csa,
            b.as_ptr(),
            rsb,
            csb,
            beta,
            c.as_mut_ptr(),
            n as isize,
            1,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gemm_with_transposes_matches_naive() {
        let (m, k, n) = (3, 4, 2);
        let a: Vec<f32> = (0..m * k).map(|i| i as f32 * 0.5 - 2.0).collect();
        let b: Vec<f32> = (0..k * n).map(|i| 1.0 - i as f32 * 0.25).collect();
        let naive = |i: usize, j: usize| (0..k).map(|p| a[i * k + p] * b[p * n + j]).sum::<f32>();
        let mut c = vec![0.0; m * n];
        gemm(m, k, n, &a, false, &b, false, 0.0, &mut c);
        let at: Vec<f32> = (0..k * m).map(|i| a[(i % m) * k + i / m]).collect();
        let bt: Vec<f32> = (0..n * k).map(|i| b[(i % k) * n + i / k]).collect();
        let mut c2 = vec![1.0; m * n];
        gemm(m, k, n, &at, true, &bt, true, 0.0, &mut c2);
        for i in 0..m {
            for j in 0..n {
                assert!((c[i * n + j] - naive(i, j)).abs() < 1e-5);
                assert!((c2[i * n + j] - naive(i, j)).abs() < 1e-5);
            }
        }
    }
}

/// Σ xᵢ² of a gradient or parameter vector, for gradient-norm clipping: sixteen f32 lanes
/// summed per block of 16 (so the loop vectorises), blocks accumulated in f64.
pub fn sum_squares(x: &[f32]) -> f64 {
    let mut total = 0.0f64;
    let whole = x.len() / 16 * 16;
    let (body, rest) = x.split_at(whole);
    for block in body.chunks(1024) {
        let mut lanes = [0.0f32; 16];
        for c in block.chunks_exact(16) {
            for (l, v) in lanes.iter_mut().zip(c) {
                *l += v * v;
            }
        }
        total += lanes.iter().map(|&l| l as f64).sum::<f64>();
    }
    total + rest.iter().map(|&v| (v as f64) * (v as f64)).sum::<f64>()
}

/// `x *= s` in place.
pub fn scale(x: &mut [f32], s: f32) {
    x.iter_mut().for_each(|v| *v *= s);
}

#[cfg(test)]
mod sum_squares_tests {
    use super::sum_squares;

    #[test]
    fn sum_squares_matches_the_plain_sum() {
        for n in [0usize, 1, 15, 16, 17, 1000, 20_000, 20_011] {
            let x: Vec<f32> = (0..n)
                .map(|i| ((i * 37 % 101) as f32 - 50.0) * 0.01)
                .collect();
            let plain: f64 = x.iter().map(|&v| (v as f64).powi(2)).sum();
            assert!(
                (sum_squares(&x) - plain).abs() <= 1e-6 * plain.max(1.0),
                "n {n}"
            );
        }
    }
}
