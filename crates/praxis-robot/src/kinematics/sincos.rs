//! A combined sine/cosine for joint angles: one range reduction and two short polynomials
//! instead of two separate libm calls (`f64::sin_cos` calls `sin` and `cos`). Accurate to
//! a few ulp for |x| < 2^20 rad; larger arguments fall back to the standard library.

// The coefficients keep the digits they are published with.
#![allow(clippy::excessive_precision)]

use std::f64::consts::FRAC_2_PI;

// π/2 split so that k · PIO2_HI is exact for |k| < 2^20 (the first 33 bits of π/2).
const PIO2_HI: f64 = 1.570_796_326_734_125_614_17;
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;

// Minimax polynomial coefficients for sin and cos on [−π/4, π/4] (as in fdlibm).
const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1_048_576.0 {
        return x.sin_cos();
    }
    // Round to nearest by the 1.5·2^52 trick (no libm call on baseline x86-64).
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let k = (x * FRAC_2_PI + ROUND) - ROUND;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_std_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for i in 0..=n {
            let x = -20.0 + 40.0 * i as f64 / n as f64;
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 5e-16, "worst error {worst}");
        for x in [
            0.0,
            -0.0,
            1e-300,
            std::f64::consts::FRAC_PI_2,
            1e7,
            f64::NAN,
        ] {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            assert!((s - es).abs() < 1e-15 || (s.is_nan() && es.is_nan()), "{x}");
            assert!((c - ec).abs() < 1e-15 || (c.is_nan() && ec.is_nan()), "{x}");
        }
    }
}
