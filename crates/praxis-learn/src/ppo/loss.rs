//! The per-sample PPO objective and its gradient: clipped surrogate, value loss, entropy
//! bonus of a diagonal Gaussian policy with state-independent log standard deviations.

/// ln √(2π).
const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// log π(a | μ, σ) of a diagonal Gaussian.
pub fn log_prob(action: &[f64], mean: &[f64], log_std: &[f64]) -> f64 {
    action
        .iter()
        .zip(mean)
        .zip(log_std)
        .map(|((a, m), s)| {
            let z = (a - m) / s.exp();
            -0.5 * z * z - s - HALF_LN_2PI
        })
        .sum()
}

/// The entropy of the Gaussian (nats).
pub fn entropy(log_std: &[f64]) -> f64 {
    log_std.iter().map(|s| s + 0.5 + HALF_LN_2PI).sum()
}

/// One sample's policy loss `−min(ρA, clip(ρ, 1 − ε, 1 + ε)A)` with `ρ = exp(logπ − logπ_old)`,
/// and its gradients with respect to the mean (into `d_mean`) and the log standard
/// deviations (added into `d_log_std`). Returns (loss, ρ, whether the clip was active).
#[allow(clippy::too_many_arguments)]
pub fn clipped_surrogate(
    action: &[f64],
    mean: &[f64],
    log_std: &[f64],
    old_log_prob: f64,
    advantage: f64,
    clip: f64,
    d_mean: &mut [f64],
    d_log_std: &mut [f64],
) -> (f64, f64, bool) {
    let ratio = (log_prob(action, mean, log_std) - old_log_prob).exp();
    let unclipped = ratio * advantage;
    let clipped = ratio.clamp(1.0 - clip, 1.0 + clip) * advantage;
    let loss = -unclipped.min(clipped);
    // The gradient flows through ρA when that term is the minimum.
    let active = unclipped <= clipped;
    let g = if active { -advantage * ratio } else { 0.0 };
    for i in 0..mean.len() {
        let sigma = log_std[i].exp();
        let z = (action[i] - mean[i]) / sigma;
        d_mean[i] = g * z / sigma;
        d_log_std[i] += g * (z * z - 1.0);
    }
    (loss, ratio, !active)
}
