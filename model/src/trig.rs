//! The sines and cosines of generated code, all joints in one call.
//!
//! Every generated function starts with the sine and cosine of each joint angle (and of sums of
//! angles about parallel axes), and for `f64` those calls are a large share of its time: the
//! platform's `sin` and `cos` each reduce the argument and evaluate a polynomial on their own,
//! one angle at a time, behind a call the compiler cannot see into. [`sin_cos`] takes the
//! function's angles together and, for `f64`, evaluates one branch-free kernel over all of them,
//! inlined: two angles at a time in SSE2 on x86-64 (every x86-64 processor has it), one at a
//! time elsewhere. Any other scalar (`f32`, dual numbers, …) goes to its own
//! [`ComplexField::sin_cos`], unchanged.
//!
//! # Accuracy
//!
//! The kernel is the classic one of fdlibm (Sun Microsystems, freely redistributable): the
//! argument is reduced by `π/2` in three parts (Cody–Waite), then the minimax polynomials of
//! fdlibm's `__kernel_sin` and `__kernel_cos` are evaluated on `[-π/4, π/4]`. Its error is within
//! about one unit in the last place of the exact value for `|x| ≤ 10⁵` rad, which the tests check
//! against the platform's functions. Outside that range, and for a NaN or an infinity, every
//! angle of the call goes to [`ComplexField::sin_cos`]: nothing is reduced carelessly and no
//! input gives a silently wrong result.
//!
//! The kernel uses only IEEE-754 additions, multiplications and bit operations (no fused
//! multiply-add), the SSE2 lanes the same operations in the same order as the scalar version, so
//! its results are the same bits on every platform and with every `target-cpu`.

// The kernel's constants are written with fdlibm's digits, so they can be checked against it;
// each parses to the same f64 as its shortest form.
#![allow(clippy::excessive_precision)]

use core::any::Any;

use nalgebra::{ComplexField, RealField};

/// Beyond this magnitude the fast path is not used (the three-part reduction is exact for
/// quotients below 2²⁰, far above this).
pub const FAST_PATH_LIMIT: f64 = 1.0e5;

/// The sine and cosine of each angle, `[(sin a, cos a), …]`, in the order given.
///
/// For `f64` this is the vectorisable kernel described in the [module documentation](self);
/// for any other scalar it is `a.sin_cos()` for each angle.
///
/// ```
/// let [(s, c), (s2, c2)] = dh_model::trig::sin_cos([0.5_f64, -3.0]);
/// assert!((s - 0.5_f64.sin()).abs() < 1e-16 && (c - 0.5_f64.cos()).abs() < 1e-16);
/// assert!((s2 - (-3.0_f64).sin()).abs() < 1e-16 && (c2 - (-3.0_f64).cos()).abs() < 1e-16);
/// ```
#[inline(always)]
pub fn sin_cos<T: RealField + Copy, const K: usize>(angles: [T; K]) -> [(T, T); K] {
    if let Some(x) = (&angles as &dyn Any).downcast_ref::<[f64; K]>() {
        let out = sin_cos_f64(*x);
        if let Some(out) = (&out as &dyn Any).downcast_ref::<[(T, T); K]>() {
            return *out;
        }
    }
    angles.map(|a| a.sin_cos())
}

/// [`sin_cos`] for `f64`: the kernel when every angle is within [`FAST_PATH_LIMIT`], otherwise
/// [`ComplexField::sin_cos`] for each.
#[inline(always)]
pub fn sin_cos_f64<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
    let mut fast = true;
    for a in angles {
        // False for a NaN, so NaN and the infinities take the slow path.
        fast &= abs(a) <= FAST_PATH_LIMIT;
    }
    if !fast {
        return angles.map(ComplexField::sin_cos);
    }
    #[cfg(target_arch = "x86_64")]
    {
        sse2::sin_cos(angles)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        angles.map(kernel)
    }
}

const SIGN: u64 = 1 << 63;

fn abs(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & !SIGN)
}

// On x86-64 the SSE2 lanes are used; the scalar kernel stays as their reference in the tests.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
#[inline(always)]
fn with_sign_of(magnitude: f64, sign: f64) -> f64 {
    f64::from_bits((magnitude.to_bits() & !SIGN) | (sign.to_bits() & SIGN))
}

// The constants below are fdlibm's (e_rem_pio2.c, k_sin.c, k_cos.c), under its notice:
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunPro, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely granted,
//   provided that this notice is preserved.

// π/2 in three parts: the first two have 33 significant bits, so `n * PIO2_1` and `n * PIO2_2`
// are exact for |n| < 2²⁰; the third is the rest, rounded (fdlibm's pio2_1, pio2_2, pio2_2t).
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
/// 1.5 · 2⁵²: adding it rounds to an integer, which then sits in the low bits of the mantissa.
const TO_INT: f64 = 6_755_399_441_055_744.0;

// fdlibm __kernel_sin: sin(r) ≈ r + r³ (S1 + r² S2 + … + r¹⁰ S6) on [-π/4, π/4].
const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
// fdlibm __kernel_cos: cos(r) ≈ 1 − r²/2 + r⁴ (C1 + r² C2 + … + r¹⁰ C6).
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// sin and cos of `x`, `|x| ≤ FAST_PATH_LIMIT`, without branches.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    // x = n π/2 + r, |r| ≤ π/4 (a little more at ties, which the polynomials still cover).
    let t = x * INV_PIO2 + TO_INT;
    let n = t - TO_INT;
    let quadrant = t.to_bits();
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_2T;

    let z = r * r;
    let w = z * z;
    // The sine polynomial by Estrin's scheme (a shorter dependency chain than Horner's).
    let sp = (S1 + z * S2) + w * ((S3 + z * S4) + w * (S5 + z * S6));
    // sin r has the sign of r on [-π/4, π/4]; setting it keeps sin(−0) = −0.
    let sin_r = with_sign_of(r + (z * r) * sp, r);
    // The cosine as fdlibm writes it, 1 − z/2 split so its rounding error is carried.
    let cp = z * (C1 + z * (C2 + z * C3)) + (w * w) * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus_hz = 1.0 - hz;
    let cos_r = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * cp);

    // Quadrant n mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
    let odd = quadrant & 1 != 0;
    let (a, b) = if odd { (cos_r, sin_r) } else { (sin_r, cos_r) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(a.to_bits() ^ sin_sign),
        f64::from_bits(b.to_bits() ^ cos_sign),
    )
}

/// The kernel two lanes at a time, in SSE2 (part of every x86-64 processor), instruction for
/// instruction the operations of [`kernel`], so the bits are the same.
#[cfg(target_arch = "x86_64")]
mod sse2 {
    use core::arch::x86_64::{
        __m128d, _mm_add_epi64, _mm_add_pd, _mm_and_pd, _mm_and_si128, _mm_andnot_pd,
        _mm_castpd_si128, _mm_castsi128_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_or_pd, _mm_set_pd,
        _mm_set1_epi64x, _mm_set1_pd, _mm_setzero_si128, _mm_slli_epi64, _mm_sub_epi64, _mm_sub_pd,
        _mm_unpackhi_pd, _mm_xor_pd,
    };

    use super::{
        C1, C2, C3, C4, C5, C6, INV_PIO2, PIO2_1, PIO2_2, PIO2_2T, S1, S2, S3, S4, S5, S6, TO_INT,
    };

    /// All angles, two by two (the last alone in the low lane when K is odd).
    #[inline(always)]
    pub(super) fn sin_cos<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
        let mut out = [(0.0, 0.0); K];
        let mut i = 0;
        while i < K {
            let high = if i + 1 < K { angles[i + 1] } else { 0.0 };
            // SAFETY: SSE2 is part of the x86-64 baseline, so every x86-64 processor has it; the
            // intrinsics touch no memory.
            unsafe {
                let (s, c) = kernel(_mm_set_pd(high, angles[i]));
                out[i] = (_mm_cvtsd_f64(s), _mm_cvtsd_f64(c));
                if i + 1 < K {
                    out[i + 1] = (
                        _mm_cvtsd_f64(_mm_unpackhi_pd(s, s)),
                        _mm_cvtsd_f64(_mm_unpackhi_pd(c, c)),
                    );
                }
            }
            i += 2;
        }
        out
    }

    /// [`super::kernel`] on both lanes of `x`.
    ///
    /// # Safety
    /// Needs SSE2, which every x86-64 processor has.
    #[inline(always)]
    unsafe fn kernel(x: __m128d) -> (__m128d, __m128d) {
        unsafe {
            let k = |v: f64| _mm_set1_pd(v);
            let (add, sub, mul) = (
                |a, b| _mm_add_pd(a, b),
                |a, b| _mm_sub_pd(a, b),
                |a, b| _mm_mul_pd(a, b),
            );
            let t = add(mul(x, k(INV_PIO2)), k(TO_INT));
            let n = sub(t, k(TO_INT));
            let quadrant = _mm_castpd_si128(t);
            let r = sub(
                sub(sub(x, mul(n, k(PIO2_1))), mul(n, k(PIO2_2))),
                mul(n, k(PIO2_2T)),
            );
            let z = mul(r, r);
            let w = mul(z, z);
            let sp = add(
                add(k(S1), mul(z, k(S2))),
                mul(
                    w,
                    add(add(k(S3), mul(z, k(S4))), mul(w, add(k(S5), mul(z, k(S6))))),
                ),
            );
            let sign = _mm_castsi128_pd(_mm_set1_epi64x(i64::MIN));
            let sin_r = _mm_or_pd(
                _mm_andnot_pd(sign, add(r, mul(mul(z, r), sp))),
                _mm_and_pd(sign, r),
            );
            let cp = add(
                mul(z, add(k(C1), mul(z, add(k(C2), mul(z, k(C3)))))),
                mul(mul(w, w), add(k(C4), mul(z, add(k(C5), mul(z, k(C6)))))),
            );
            let hz = mul(k(0.5), z);
            let one_minus_hz = sub(k(1.0), hz);
            let cos_r = add(
                one_minus_hz,
                add(sub(sub(k(1.0), one_minus_hz), hz), mul(z, cp)),
            );
            let one = _mm_set1_epi64x(1);
            let two = _mm_set1_epi64x(2);
            // All ones in the lanes of an odd quadrant.
            let odd = _mm_castsi128_pd(_mm_sub_epi64(
                _mm_setzero_si128(),
                _mm_and_si128(quadrant, one),
            ));
            let a = _mm_or_pd(_mm_and_pd(odd, cos_r), _mm_andnot_pd(odd, sin_r));
            let b = _mm_or_pd(_mm_and_pd(odd, sin_r), _mm_andnot_pd(odd, cos_r));
            let sin_sign = _mm_castsi128_pd(_mm_slli_epi64(_mm_and_si128(quadrant, two), 62));
            let cos_sign = _mm_castsi128_pd(_mm_slli_epi64(
                _mm_and_si128(_mm_add_epi64(quadrant, one), two),
                62,
            ));
            (_mm_xor_pd(a, sin_sign), _mm_xor_pd(b, cos_sign))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The difference in units of the last place of `reference` (its spacing at that magnitude).
    fn ulps(got: f64, reference: f64) -> f64 {
        let spacing = if reference == 0.0 {
            f64::from_bits(1)
        } else {
            let r = reference.abs();
            f64::from_bits(r.to_bits() + 1) - r
        };
        (got - reference).abs() / spacing
    }

    /// Against the platform's sin and cos, each within half an ulp or so of the exact value: so
    /// 2 ulp here bounds the kernel's own error to about 1.5 ulp.
    fn check(x: f64) {
        let [(s, c)] = sin_cos_f64([x]);
        assert!(
            ulps(s, x.sin()) <= 2.0,
            "sin({x:e}) = {s:e}, std {:e}",
            x.sin()
        );
        assert!(
            ulps(c, x.cos()) <= 2.0,
            "cos({x:e}) = {c:e}, std {:e}",
            x.cos()
        );
    }

    #[test]
    fn agrees_with_std_over_the_fast_range() {
        // A deterministic spread over [-1e5, 1e5], dense near zero where the joints live.
        let mut state: u64 = 0x2545_F491_4F6C_DD1D;
        for i in 0..400_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let scale = [4.0, 40.0, 4.0e3, FAST_PATH_LIMIT][i % 4];
            check((2.0 * u - 1.0) * scale);
        }
    }

    #[test]
    fn agrees_near_multiples_of_half_pi() {
        // The arguments where the reduction cancels most, and where each quadrant starts.
        for m in -63_000_i64..63_000 {
            let x0 = m as f64 * core::f64::consts::FRAC_PI_2;
            if x0.abs() > FAST_PATH_LIMIT {
                continue;
            }
            let mut x = x0.next_down().next_down();
            for _ in 0..5 {
                check(x);
                x = x.next_up();
            }
        }
    }

    #[test]
    fn both_lanes_give_the_scalar_kernel_bits() {
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 50.0;
            let angles = [x, -x * 0.37, x + 1.0];
            let got = sin_cos_f64(angles);
            for (a, (s, c)) in angles.into_iter().zip(got) {
                let (s0, c0) = kernel(a);
                assert_eq!(
                    (s.to_bits(), c.to_bits()),
                    (s0.to_bits(), c0.to_bits()),
                    "{a}"
                );
            }
        }
    }

    #[test]
    fn special_values() {
        let [(s, c)] = sin_cos_f64([-0.0]);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        let [(s, c)] = sin_cos_f64([0.0]);
        assert!(s == 0.0 && s.is_sign_positive() && c == 1.0);
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let [(s, c)] = sin_cos_f64([x]);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        // Tiny and subnormal angles: sin x = x exactly, cos x = 1.
        for x in [1e-300, -5e-324, 1e-9] {
            let [(s, c)] = sin_cos_f64([x]);
            assert_eq!(s, x.sin());
            assert_eq!(c, 1.0);
        }
    }

    #[test]
    fn beyond_the_fast_range_every_angle_takes_the_platform_path() {
        // One large angle sends the whole call to the platform functions, bit for bit.
        let angles = [0.3, 1.0e7, -2.0, 1.0e300];
        let got = sin_cos_f64(angles);
        for (a, (s, c)) in angles.iter().zip(got) {
            assert_eq!(s.to_bits(), a.sin().to_bits());
            assert_eq!(c.to_bits(), a.cos().to_bits());
        }
        // Just inside the limit the kernel still agrees.
        check(FAST_PATH_LIMIT);
        check(-FAST_PATH_LIMIT);
    }

    #[test]
    fn other_scalars_use_their_own_functions() {
        let [(s, c), (s2, c2)] = sin_cos([0.7_f32, -2.5]);
        assert_eq!((s, c), 0.7_f32.sin_cos());
        assert_eq!((s2, c2), (-2.5_f32).sin_cos());
    }

    #[test]
    fn f64_goes_through_the_kernel() {
        // The generic entry point gives the kernel's bits for f64, not the platform's: at this
        // angle the two differ in the last bit of the sine.
        let x = -19.998_519_200_000_004_f64;
        let [(s, _)] = sin_cos([x]);
        assert_eq!(s.to_bits(), sin_cos_f64([x])[0].0.to_bits());
        assert_ne!(s.to_bits(), x.sin().to_bits());
    }
}
