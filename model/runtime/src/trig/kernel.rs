//! The scalar kernel: fdlibm's argument reduction and polynomials, one angle at a time, and
//! the constants the SIMD lanes share.

// The kernel's constants are written with fdlibm's digits, so they can be checked against it;
// each parses to the same f64 as its shortest form.
#![allow(clippy::excessive_precision)]

// The constants below are fdlibm's (e_rem_pio2.c, k_sin.c, k_cos.c), under its notice:
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunPro, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely granted,
//   provided that this notice is preserved.

// π/2 in three parts: the first two have 33 significant bits, so `n * PIO2_1` and `n * PIO2_2`
// are exact for |n| < 2²⁰; the third is the rest, rounded (fdlibm's pio2_1, pio2_2, pio2_2t).
pub(super) const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
pub(super) const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
pub(super) const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
pub(super) const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
/// 1.5 · 2⁵²: adding it rounds to an integer, which then sits in the low bits of the mantissa.
pub(super) const TO_INT: f64 = 6_755_399_441_055_744.0;

// fdlibm __kernel_sin: sin(r) ≈ r + r³ (S1 + r² S2 + … + r¹⁰ S6) on [-π/4, π/4].
pub(super) const S1: f64 = -1.666_666_666_666_663_243_48e-01;
pub(super) const S2: f64 = 8.333_333_333_322_489_461_24e-03;
pub(super) const S3: f64 = -1.984_126_982_985_794_931_34e-04;
pub(super) const S4: f64 = 2.755_731_370_707_006_767_89e-06;
pub(super) const S5: f64 = -2.505_076_025_340_686_341_95e-08;
pub(super) const S6: f64 = 1.589_690_995_211_550_102_21e-10;
// fdlibm __kernel_cos: cos(r) ≈ 1 − r²/2 + r⁴ (C1 + r² C2 + … + r¹⁰ C6).
pub(super) const C1: f64 = 4.166_666_666_666_660_190_37e-02;
pub(super) const C2: f64 = -1.388_888_888_887_410_957_49e-03;
pub(super) const C3: f64 = 2.480_158_728_947_672_941_78e-05;
pub(super) const C4: f64 = -2.755_731_435_139_066_330_35e-07;
pub(super) const C5: f64 = 2.087_572_321_298_174_827_90e-09;
pub(super) const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `a * b + c`: one fused multiply–add where the build targets processors with FMA, else a
/// multiplication and an addition. The SIMD kernels' `madd` is the same choice, lane by lane.
#[cfg_attr(all(target_arch = "x86_64", not(test)), allow(dead_code))]
#[inline(always)]
pub(super) fn madd(a: f64, b: f64, c: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::BUILD_FMA {
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_fmadd_sd, _mm_set_sd};
        // SAFETY: with BUILD_FMA the crate is being built for processors with FMA; no memory
        // is touched.
        return unsafe { _mm_cvtsd_f64(_mm_fmadd_sd(_mm_set_sd(a), _mm_set_sd(b), _mm_set_sd(c))) };
    }
    a * b + c
}

/// sin and cos of `x`, `|x| ≤ FAST_PATH_LIMIT`, without branches.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
#[inline(always)]
pub(super) fn kernel(x: f64) -> (f64, f64) {
    kernel_by(x, madd)
}

/// [`kernel`] with `madd(a, b, c)` for each `a * b + c`: the build's [`madd`], or (for tests of
/// the fused lanes in any build) `f64::mul_add`.
#[inline(always)]
pub(super) fn kernel_by(x: f64, madd: impl Fn(f64, f64, f64) -> f64) -> (f64, f64) {
    let (sin_r, cos_r, quadrant) = reduced(x, madd);
    // Quadrant n mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
    (
        quarter_turns(sin_r, cos_r, quadrant),
        quarter_turns(sin_r, cos_r, quadrant.wrapping_add(1)),
    )
}

/// `x = n π/2 + r`: `(sin r, cos r, n)`, `n` in the low bits (as the bits of the rounded
/// quotient plus 1.5 · 2⁵², which are `n` modulo 2⁵¹).
#[inline(always)]
fn reduced(x: f64, madd: impl Fn(f64, f64, f64) -> f64) -> (f64, f64, u64) {
    // x = n π/2 + r, |r| ≤ π/4 (a little more at ties, which the polynomials still cover).
    let t = madd(x, INV_PIO2, TO_INT);
    let n = t - TO_INT;
    let quadrant = t.to_bits();
    let r = madd(n, -PIO2_2T, madd(n, -PIO2_2, madd(n, -PIO2_1, x)));

    let z = r * r;
    let w = z * z;
    // The sine polynomial by Estrin's scheme (a shorter dependency chain than Horner's):
    // (S1 + z S2) + w ((S3 + z S4) + w (S5 + z S6)).
    let sp = madd(
        w,
        madd(w, madd(z, S6, S5), madd(z, S4, S3)),
        madd(z, S2, S1),
    );
    // sin r has the sign of r on [-π/4, π/4]; setting it keeps sin(−0) = −0.
    let sin_r = madd(z * r, sp, r).copysign(r);
    // The cosine as fdlibm writes it, 1 − z/2 split so its rounding error is carried:
    // (1 − z/2) + (e + w Pc), with e the rounding error of 1 − z/2 (exact, as 1 − (1 − z/2)
    // and z/2 are) and Pc = C1 + z C2 + … + z⁵ C6 by Estrin's scheme.
    let one_minus_hz = madd(-0.5, z, 1.0);
    let e = madd(-0.5, z, 1.0 - one_minus_hz);
    let pc = madd(
        w * w,
        madd(z, C6, C5),
        madd(w, madd(z, C4, C3), madd(z, C2, C1)),
    );
    let cos_r = one_minus_hz + madd(w, pc, e);
    (sin_r, cos_r, quadrant)
}

/// `sin(r + n π/2)` from `sin r` and `cos r`: `s`, `c`, `−s`, `−c` for `n` mod 4 = 0 … 3.
#[inline(always)]
fn quarter_turns(sin_r: f64, cos_r: f64, n: u64) -> f64 {
    // A select of the bits, marked unpredictable. Of the values, the compiler branched to
    // evaluate only the polynomial it takes, and random angles mispredict half the time. Of
    // the bits, it selects without a branch for a pair, and for a lone sine or cosine with
    // AVX-512; for a lone one in SSE2 and AVX2 builds it still branches. In SSE2 that
    // measured faster than masks that computed both polynomials, even on random angles
    // (docs/performance.md, "A lone sine or cosine").
    let v = core::hint::select_unpredictable(n & 1 != 0, cos_r.to_bits(), sin_r.to_bits());
    f64::from_bits(v ^ ((n & 2) << 62))
}
