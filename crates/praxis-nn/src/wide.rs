//! Elementwise loops compiled twice: for the baseline target and for AVX2 (8 f32 lanes
//! instead of SSE2's 4), picked at run time. Only AVX2, not FMA: every operation rounds as
//! in the baseline build, so results are bitwise the same on every x86-64 CPU.

use crate::scalar::{exp_f32, tanh_f32};

macro_rules! elementwise {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $ty:ty),*) $body:block)*) => {$(
        $(#[$doc])*
        pub(crate) fn $name($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $ty),*) $body
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU supports AVX2, checked just above.
                    unsafe { avx2($($arg),*) };
                    return;
                }
            }
            $body
        }
    )*};
}

elementwise! {
    /// `x ← tanh x`.
    tanh(x: &mut [f32]) {
        x.iter_mut().for_each(|v| *v = tanh_f32(*v))
    }
    /// `x ← 1 / (1 + e^{−x})`.
    sigmoid(x: &mut [f32]) {
        x.iter_mut().for_each(|v| *v = 1.0 / (1.0 + exp_f32(-*v)))
    }
    /// `grad ← grad · (1 − y²)`.
    tanh_backprop(y: &[f32], grad: &mut [f32]) {
        grad.iter_mut().zip(y).for_each(|(g, y)| *g *= 1.0 - y * y)
    }
    /// One Adam update of every parameter (see [`crate::Adam::step`]).
    adam(params: &mut [f32], grads: &[f32], m: &mut [f32], v: &mut [f32], k: [f32; 5]) {
        let [b1, b2, eps, step, inv_sqrt_b2t] = k;
        for (((p, &g), m), v) in params.iter_mut().zip(grads).zip(m.iter_mut()).zip(v.iter_mut()) {
            *m = b1 * *m + (1.0 - b1) * g;
            *v = b2 * *v + (1.0 - b2) * g * g;
            *p -= step * *m / (v.sqrt() * inv_sqrt_b2t + eps);
        }
    }
    /// `C ← A·B + β·C` (row-major, no transposes) one row of `C` at a time: `β·c` then one
    /// `c += a_rk · B_k` per `k`, vectorised along the row.
    small_gemm(m: usize, k: usize, n: usize, a: &[f32], b: &[f32], beta: f32, c: &mut [f32]) {
        for (r, row) in c[..m * n].chunks_exact_mut(n).enumerate() {
            if beta == 0.0 {
                row.fill(0.0);
            } else if beta != 1.0 {
                row.iter_mut().for_each(|x| *x *= beta);
            }
            for (&x, b_row) in a[r * k..(r + 1) * k].iter().zip(b.chunks_exact(n)) {
                row.iter_mut().zip(b_row).for_each(|(y, &w)| *y += x * w);
            }
        }
    }
    /// The quantile Huber loss (κ = 1) of `currents` (M quantiles, τ_m = (m + ½)/M)
    /// against `atoms`: `out[m] ← ∂/∂current_m of Σ_atoms`, `loss[0] += Σ_m Σ_atoms`, each
    /// quantile's sum over the atoms in eight lanes (fixed order: fixed result).
    quantile_huber(currents: &[f32], atoms: &[f32], out: &mut [f32], loss: &mut [f32]) {
        let m = currents.len();
        for (q, (&current, o)) in currents.iter().zip(out.iter_mut()).enumerate() {
            let tau = (q as f32 + 0.5) / m as f32;
            let (mut l, mut g) = ([0.0f32; 8], [0.0f32; 8]);
            let mut chunks = atoms.chunks_exact(8);
            for c in &mut chunks {
                for j in 0..8 {
                    let delta = c[j] - current;
                    let w = if delta < 0.0 { 1.0 - tau } else { tau };
                    let a = delta.abs();
                    let huber = if a > 1.0 { a - 0.5 } else { 0.5 * delta * delta };
                    l[j] += w * huber;
                    g[j] -= w * delta.clamp(-1.0, 1.0);
                }
            }
            let (mut ls, mut gs) = (0.0f32, 0.0f32);
            for j in 0..8 {
                ls += l[j];
                gs += g[j];
            }
            for &t in chunks.remainder() {
                let delta = t - current;
                let w = if delta < 0.0 { 1.0 - tau } else { tau };
                let a = delta.abs();
                ls += w * if a > 1.0 { a - 0.5 } else { 0.5 * delta * delta };
                gs -= w * delta.clamp(-1.0, 1.0);
            }
            *o = gs;
            loss[0] += ls;
        }
    }
}
