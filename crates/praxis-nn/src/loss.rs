//! Losses whose inner loops are worth a kernel of their own.

/// The quantile Huber loss (κ = 1) of Dabney et al. 2018 as TQC uses it: for `currents`,
/// M quantile estimates at τ_m = (m + ½)/M, against `atoms`, target samples,
/// `Σ_m Σ_k |τ_m − 1{δ_mk < 0}| · huber(δ_mk)` with `δ_mk = atoms_k − currents_m`.
/// Returns that sum and writes its derivative with respect to each current quantile into
/// `grad` (overwritten). Vectorised (AVX2 where the CPU has it, bitwise the same result).
///
/// # Panics
/// When `grad` and `currents` differ in length.
///
/// ```
/// let mut g = [0.0; 1];
/// // One quantile (τ = ½) at 0 and one atom at 3: |δ| > 1, so ½ · (3 − ½).
/// let l = praxis_nn::quantile_huber(&[0.0], &[3.0], &mut g);
/// assert_eq!((l, g[0]), (1.25, -0.5));
/// ```
pub fn quantile_huber(currents: &[f32], atoms: &[f32], grad: &mut [f32]) -> f32 {
    assert_eq!(grad.len(), currents.len(), "one gradient per quantile");
    let mut loss = [0.0f32];
    crate::wide::quantile_huber(currents, atoms, grad, &mut loss);
    loss[0]
}

#[cfg(test)]
mod tests {
    use super::quantile_huber;

    #[test]
    fn quantile_huber_matches_the_definition_and_its_derivative() {
        let currents = [-0.4f32, 0.1, 0.3, 1.7];
        let atoms: Vec<f32> = (0..19).map(|i| (i as f32 * 0.77).sin() * 2.0).collect();
        let plain = |c: &[f32]| -> f64 {
            let m = c.len();
            let mut total = 0.0;
            for (q, &z) in c.iter().enumerate() {
                let tau = (q as f64 + 0.5) / m as f64;
                for &t in &atoms {
                    let d = (t - z) as f64;
                    let w = (tau - if d < 0.0 { 1.0 } else { 0.0 }).abs();
                    total += w * if d.abs() > 1.0 {
                        d.abs() - 0.5
                    } else {
                        0.5 * d * d
                    };
                }
            }
            total
        };
        let mut g = [0.0f32; 4];
        let l = quantile_huber(&currents, &atoms, &mut g);
        assert!((l as f64 - plain(&currents)).abs() < 1e-4);
        for k in 0..4 {
            let (mut p, mut m) = (currents, currents);
            p[k] += 1e-3;
            m[k] -= 1e-3;
            let fd = (plain(&p) - plain(&m)) / 2e-3;
            assert!((g[k] as f64 - fd).abs() < 1e-2, "{k}: {} vs {fd}", g[k]);
        }
    }
}
