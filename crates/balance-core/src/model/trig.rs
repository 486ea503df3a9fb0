//! `sin` and `cos` of one angle together, inlined, for the joint transforms
//! of every rigid-body algorithm (one call per revolute joint per call).
//!
//! The platform's `sincos` is an out-of-line call with a general range
//! reduction; joint angles are small, so a Cody-Waite reduction by `pi/2`
//! (the constants of fdlibm / musl `__rem_pio2`, three 33-bit parts whose
//! products with the quadrant count are exact) and fdlibm's minimax kernels
//! on `[-pi/4, pi/4]` (musl `__sin` / `__cos`, error below 1 ulp) give the
//! same values to within an ulp at a fraction of the cost. Arguments
//! outside `|x| < 2^19 pi/2`, reduced arguments that cancel to nearly zero
//! (`x` within `1e-6` of a multiple of `pi/2`, where the neglected tail of
//! `pi/2` would cost relative precision) and non-finite arguments go to the
//! platform functions.

/// `(sin x, cos x)`.
#[inline(always)]
#[allow(clippy::excessive_precision)] // fdlibm's pi/2 parts as published
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.570_796_326_734_125_6; // first 33 bits of pi/2
    const PIO2_2: f64 = 6.077_100_506_303_966e-11; // next 33 bits
    const PIO2_3: f64 = 2.022_266_248_711_166_5e-21; // next 33 bits
    const TOINT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52: round to integer
    // |x| < 2^19 pi/2 keeps n * PIO2_k exact (n has at most 20 bits).
    if x.abs() < 823_549.0 {
        let fnum = (x * INV_PIO2 + TOINT) - TOINT;
        let r = ((x - fnum * PIO2_1) - fnum * PIO2_2) - fnum * PIO2_3;
        if r.abs() > 1e-6 {
            let s = kernel_sin(r);
            let c = kernel_cos(r);
            // fnum is an integer below 2^20 in magnitude: the cast is exact.
            return match (fnum as i64) & 3 {
                0 => (s, c),
                1 => (c, -s),
                2 => (-s, -c),
                _ => (-c, s),
            };
        }
    }
    (crate::math::float::sin(x), crate::math::float::cos(x))
}

/// `sin x` on `[-pi/4, pi/4]` (musl `__sin` with a zero tail).
#[inline(always)]
#[allow(clippy::excessive_precision)] // fdlibm's coefficients as published
fn kernel_sin(x: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_2e-1;
    const S2: f64 = 8.333_333_333_322_489e-3;
    const S3: f64 = -1.984_126_982_985_795e-4;
    const S4: f64 = 2.755_731_370_707_006_8e-6;
    const S5: f64 = -2.505_076_025_340_686_3e-8;
    const S6: f64 = 1.589_690_995_211_55e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x + v * (S1 + z * r)
}

/// `cos x` on `[-pi/4, pi/4]` (musl `__cos` with a zero tail).
#[inline(always)]
#[allow(clippy::excessive_precision)] // fdlibm's coefficients as published
fn kernel_cos(x: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_660_2e-2;
    const C2: f64 = -1.388_888_888_887_411e-3;
    const C3: f64 = 2.480_158_728_947_673e-5;
    const C4: f64 = -2.755_731_435_139_066_3e-7;
    const C5: f64 = 2.087_572_321_298_175e-9;
    const C6: f64 = -1.135_964_755_778_819_5e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + z * r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::{cos, sin};

    /// Error in units of the spacing of doubles near `reference`.
    fn ulps(x: f64, reference: f64) -> f64 {
        let spacing = f64::EPSILON * reference.abs().max(f64::MIN_POSITIVE);
        (x - reference).abs() / spacing
    }

    #[test]
    fn agrees_with_the_platform_to_an_ulp_over_joint_ranges_and_beyond() {
        let mut state = 42u64;
        let mut worst = 0.0f64;
        for i in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            // Joint ranges (|x| < 4), then up to 1e4 rad.
            let x = if i % 2 == 0 {
                8.0 * u - 4.0
            } else {
                2e4 * u - 1e4
            };
            let (s, c) = sin_cos(x);
            worst = worst.max(ulps(s, sin(x))).max(ulps(c, cos(x)));
        }
        #[cfg(feature = "std")]
        std::eprintln!("sin_cos worst disagreement with the platform: {worst} ulp");
        // Both sides are within an ulp of the exact value, so within two of
        // each other.
        assert!(worst <= 2.0, "worst disagreement {worst} ulp");
    }

    #[test]
    fn special_arguments() {
        use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        for x in [
            0.0,
            -0.0,
            1e-300,
            1e-9,
            FRAC_PI_4,
            FRAC_PI_2,
            -FRAC_PI_2,
            PI,
            3.0 * FRAC_PI_2,
            1e6,
            -1e12,
            1e300,
        ] {
            let (s, c) = sin_cos(x);
            assert!(ulps(s, sin(x)) <= 2.0, "sin({x}) = {s} vs {}", sin(x));
            assert!(ulps(c, cos(x)) <= 2.0, "cos({x}) = {c} vs {}", cos(x));
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
        // The sign of zero is kept: sin(-0) = -0.
        assert!(sin_cos(-0.0).0.is_sign_negative());
    }
}
