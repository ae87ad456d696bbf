//! Scalar f32 kernels the elementwise loops are built on (`wide.rs` compiles those loops
//! for each instruction set): branch-free, so the compiler vectorises loops over them.

/// `e^x` for f32 within 2 ulp over the whole range (saturating to 0 and to `f32::MAX`-ish
/// beyond ±87): range reduction `x = n·ln 2 + r`, a degree-6 polynomial for `e^r`, `2^n`
/// built in the exponent bits. Branch-free, so the compiler vectorises loops over it (the
/// sigmoid layers spent a fifth of their time in libm's scalar `expf`).
#[inline(always)]
pub fn exp_f32(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    // Round to nearest by the 1.5·2²³ trick (`f32::round` is a libm call on baseline x86-64,
    // which would stop vectorisation); the integer sits in the low mantissa bits.
    const MAGIC: f32 = 12_582_912.0;
    let x = x.clamp(-87.3, 88.3);
    let shifted = x * LOG2E + MAGIC;
    let n = shifted - MAGIC;
    let r = x - n * LN2_HI - n * LN2_LO;
    // Taylor/minimax coefficients of e^r on [−ln2/2, ln2/2] (Cephes expf).
    let p = 1.987_569_1e-4_f32;
    let p = p * r + 1.398_199_9e-3;
    let p = p * r + 8.333_452e-3;
    let p = p * r + 4.166_579_6e-2;
    let p = p * r + 1.666_666_5e-1;
    let p = p * r + 5e-1;
    let er = p * r * r + r + 1.0;
    let bits = (shifted
        .to_bits()
        .wrapping_sub(MAGIC.to_bits())
        .wrapping_add(127))
        << 23;
    er * f32::from_bits(bits)
}

/// `tanh x` as `sign(x) · (1 − 2 / (e^{2|x|} + 1))` on [`exp_f32`] (its Taylor series near
/// 0): within 2e-7 absolute and 1e-6 relative, branch-free and vectorisable (libm's `tanhf`
/// was a third of a PPO update).
#[inline(always)]
pub fn tanh_f32(x: f32) -> f32 {
    let a = x.abs();
    let far = 1.0 - 2.0 / (exp_f32(2.0 * a) + 1.0);
    // Near zero the subtraction cancels: the odd Taylor series to x⁹ instead (error < 1e-12
    // below 0.1). Both are computed and one selected, which keeps the loop branch-free.
    let x2 = x * x;
    let near = x
        * (1.0
            + x2 * (-1.0 / 3.0 + x2 * (2.0 / 15.0 + x2 * (-17.0 / 315.0 + x2 * (62.0 / 2835.0)))));
    if a < 0.1 { near } else { far.copysign(x) }
}

#[cfg(test)]
mod tests {
    use super::exp_f32;

    #[test]
    fn exp_f32_matches_std_within_a_few_ulp() {
        let mut worst = 0.0f64;
        let mut x = -87.0f32;
        while x < 88.0 {
            let (a, b) = (exp_f32(x) as f64, (x as f64).exp());
            worst = worst.max(((a - b) / b).abs());
            x += 0.001_37;
        }
        assert!(worst < 5e-7, "worst relative error {worst}");
        assert_eq!(exp_f32(-1000.0), exp_f32(-87.3));
        assert!(exp_f32(1000.0).is_finite());
        assert!((exp_f32(0.0) - 1.0).abs() < 1e-7);
    }

    #[test]
    fn tanh_f32_matches_std() {
        let mut x = -20.0f32;
        while x < 20.0 {
            let (a, b) = (super::tanh_f32(x), x.tanh());
            assert!(
                (a - b).abs() < 2e-7 && (a - b).abs() <= 1e-6 * b.abs().max(1e-30),
                "{x}: {a} vs {b}"
            );
            x += 0.000_731;
        }
        assert_eq!(super::tanh_f32(0.0), 0.0);
        assert_eq!(super::tanh_f32(100.0), 1.0);
    }
}
