//! The sines and cosines of generated code, all joints in one call.
//!
//! Every generated function starts with the sine and cosine of each joint angle (and of sums of
//! angles about parallel axes), and for `f64` those calls are a large share of its time: the
//! platform's `sin` and `cos` each reduce the argument and evaluate a polynomial on their own,
//! one angle at a time, behind a call the compiler cannot see into. [`sin_cos`] takes the
//! function's angles together and, for `f64`, evaluates one branch-free kernel over all of them,
//! inlined: four angles at a time in AVX2 where the build targets it (or the fused instance of
//! generated code runs), else two at a time in SSE2 on x86-64 (every x86-64 processor has it),
//! one at a time elsewhere. Any other scalar (`f32`, dual numbers, …) goes to its own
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
//! The kernel uses only IEEE-754 additions, multiplications, fused multiply–adds and bit
//! operations. A multiply–add is fused where the build targets x86-64 processors with AVX2 and
//! FMA (`-C target-cpu=native` on most since 2013), and in the instances of generated code that
//! `fused::dispatch` runs on such processors: one rounding instead of two, and a shorter chain
//! of dependent operations, which matters because every generated function waits for its sines
//! before anything else. Elsewhere it is a multiplication and an addition. The SIMD lanes run
//! the same operations in the same order as the scalar kernel, so every lane gives the scalar
//! kernel's bits (fused or not), and the unfused kernel gives the same bits on every platform.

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
    sin_cos_with::<T, K, BUILD_FMA>(angles)
}

/// [`sin_cos`] for `f64`: the kernel when every angle is within [`FAST_PATH_LIMIT`], otherwise
/// [`ComplexField::sin_cos`] for each.
#[inline(always)]
pub fn sin_cos_f64<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
    sin_cos_f64_with::<K, BUILD_FMA>(angles)
}

/// Whether this build targets x86-64 processors with AVX2 and FMA: then [`sin_cos`] fuses.
pub(crate) const BUILD_FMA: bool = cfg!(all(
    target_arch = "x86_64",
    target_feature = "avx2",
    target_feature = "fma"
));

/// [`sin_cos`], with fused multiply–adds in the kernel where `F` and the processor has AVX2 and
/// FMA: known at build time, or detected at run time with `std`. Asked to fuse on a processor
/// without them (which `fused::dispatch` never does: only code that makes `Value<f64, true>`
/// itself can), it runs the unfused kernel out of line. So the instance that `dispatch` runs
/// carries one kernel inlined, not a second for a case it never meets: inlined, that second
/// kernel made the Puma's gravity torques twice as slow.
#[inline(always)]
pub(crate) fn sin_cos_with<T: RealField + Copy, const K: usize, const F: bool>(
    angles: [T; K],
) -> [(T, T); K] {
    if let Some(x) = (&angles as &dyn Any).downcast_ref::<[f64; K]>() {
        let out = sin_cos_f64_with::<K, F>(*x);
        if let Some(out) = (&out as &dyn Any).downcast_ref::<[(T, T); K]>() {
            return *out;
        }
    }
    angles.map(|a| a.sin_cos())
}

/// Whether the processor running this has AVX2 and FMA (always false without `std`, which
/// detects them).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn detected_avx2_fma() -> bool {
    #[cfg(feature = "std")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(feature = "std"))]
    {
        false
    }
}

#[inline(always)]
fn sin_cos_f64_with<const K: usize, const F: bool>(angles: [f64; K]) -> [(f64, f64); K] {
    let mut fast = true;
    for a in angles {
        // False for a NaN, so NaN and the infinities take the slow path.
        fast &= a.abs() <= FAST_PATH_LIMIT;
    }
    if !fast {
        // Marked cold, the calls' register saves go here rather than around the kernel, where
        // they delayed the first use of its results.
        core::hint::cold_path();
        return angles.map(ComplexField::sin_cos);
    }
    #[cfg(target_arch = "x86_64")]
    {
        if F {
            if BUILD_FMA || detected_avx2_fma() {
                // SAFETY: the processor has AVX2 and FMA, by the build's target or as detected.
                return unsafe { avx2::sin_cos_fma(angles) };
            }
            return unfused_out_of_line(angles);
        }
        #[cfg(target_feature = "avx2")]
        {
            // SAFETY: the crate is being built for processors with AVX2.
            unsafe { avx2::sin_cos(angles) }
        }
        #[cfg(not(target_feature = "avx2"))]
        {
            unfused_sse2(angles)
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        angles.map(kernel)
    }
}

/// The unfused two-lane kernel, out of line: for a call that asks to fuse on a processor
/// without AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[cold]
#[inline(never)]
fn unfused_out_of_line<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
    unfused_sse2(angles)
}

/// Every angle by the unfused kernel, two at a time in SSE2.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn unfused_sse2<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
    let mut out = [(0.0, 0.0); K];
    // SAFETY: unfused, the kernel needs only SSE2, part of the x86-64 baseline.
    unsafe { sse2::sin_cos_from::<K, false>(&angles, 0, &mut out) };
    out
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

/// `a * b + c`: one fused multiply–add where the build targets processors with FMA, else a
/// multiplication and an addition. The SIMD kernels' `madd` is the same choice, lane by lane.
#[cfg_attr(all(target_arch = "x86_64", not(test)), allow(dead_code))]
#[inline(always)]
fn madd(a: f64, b: f64, c: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if BUILD_FMA {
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
fn kernel(x: f64) -> (f64, f64) {
    kernel_by(x, madd)
}

/// [`kernel`] with `madd(a, b, c)` for each `a * b + c`: the build's [`madd`], or (for tests of
/// the fused lanes in any build) `f64::mul_add`.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
#[inline(always)]
fn kernel_by(x: f64, madd: impl Fn(f64, f64, f64) -> f64) -> (f64, f64) {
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

/// The body of [`kernel`] over a SIMD vector, written once for SSE2 (two lanes) and AVX2 (four).
/// The names it uses are imported at each use under the same aliases; the operations are those
/// of [`kernel`], one for one, so every lane gives the scalar kernel's bits.
#[cfg(target_arch = "x86_64")]
macro_rules! simd_kernel {
    () => {
        /// [`super::kernel`] on every lane of `x`.
        ///
        /// # Safety
        /// Needs the module's instruction set, and FMA where `F`.
        #[inline(always)]
        unsafe fn kernel<const F: bool>(x: V) -> (V, V) {
            use super::{
                C1, C2, C3, C4, C5, C6, INV_PIO2, PIO2_1, PIO2_2, PIO2_2T, S1, S2, S3, S4, S5, S6,
                TO_INT,
            };
            unsafe {
                let k = |v: f64| set1_pd(v);
                let t = madd::<F>(x, k(INV_PIO2), k(TO_INT));
                let n = sub_pd(t, k(TO_INT));
                let quadrant = castpd_si(t);
                let r = madd::<F>(
                    n,
                    k(-PIO2_2T),
                    madd::<F>(n, k(-PIO2_2), madd::<F>(n, k(-PIO2_1), x)),
                );
                let z = mul_pd(r, r);
                let w = mul_pd(z, z);
                let sp = madd::<F>(
                    w,
                    madd::<F>(w, madd::<F>(z, k(S6), k(S5)), madd::<F>(z, k(S4), k(S3))),
                    madd::<F>(z, k(S2), k(S1)),
                );
                let sign = castsi_pd(set1_epi64x(i64::MIN));
                let sin_r = or_pd(
                    andnot_pd(sign, madd::<F>(mul_pd(z, r), sp, r)),
                    and_pd(sign, r),
                );
                let one_minus_hz = madd::<F>(k(-0.5), z, k(1.0));
                let e = madd::<F>(k(-0.5), z, sub_pd(k(1.0), one_minus_hz));
                let pc = madd::<F>(
                    mul_pd(w, w),
                    madd::<F>(z, k(C6), k(C5)),
                    madd::<F>(w, madd::<F>(z, k(C4), k(C3)), madd::<F>(z, k(C2), k(C1))),
                );
                let cos_r = add_pd(one_minus_hz, madd::<F>(w, pc, e));
                let one = set1_epi64x(1);
                let two = set1_epi64x(2);
                // All ones in the lanes of an odd quadrant.
                let odd = castsi_pd(sub_epi64(setzero_si(), and_si(quadrant, one)));
                let a = or_pd(and_pd(odd, cos_r), andnot_pd(odd, sin_r));
                let b = or_pd(and_pd(odd, sin_r), andnot_pd(odd, cos_r));
                let sin_sign = castsi_pd(slli_epi64::<62>(and_si(quadrant, two)));
                let cos_sign = castsi_pd(slli_epi64::<62>(and_si(add_epi64(quadrant, one), two)));
                (xor_pd(a, sin_sign), xor_pd(b, cos_sign))
            }
        }
    };
}

/// The kernel two lanes at a time, in SSE2 (part of every x86-64 processor).
#[cfg(target_arch = "x86_64")]
mod sse2 {
    use core::arch::x86_64::{
        __m128d as V, _mm_add_epi64 as add_epi64, _mm_add_pd as add_pd, _mm_and_pd as and_pd,
        _mm_and_si128 as and_si, _mm_andnot_pd as andnot_pd, _mm_castpd_si128 as castpd_si,
        _mm_castsi128_pd as castsi_pd, _mm_cvtsd_f64, _mm_mul_pd as mul_pd, _mm_or_pd as or_pd,
        _mm_set_pd, _mm_set1_epi64x as set1_epi64x, _mm_set1_pd as set1_pd,
        _mm_setzero_si128 as setzero_si, _mm_slli_epi64 as slli_epi64, _mm_sub_epi64 as sub_epi64,
        _mm_sub_pd as sub_pd, _mm_unpackhi_pd, _mm_xor_pd as xor_pd,
    };

    /// `a * b + c` in each lane: one fused multiply–add where `F`.
    ///
    /// # Safety
    /// With `F`, the processor must have FMA.
    #[inline(always)]
    unsafe fn madd<const F: bool>(a: V, b: V, c: V) -> V {
        if F {
            // SAFETY: the caller guarantees FMA.
            unsafe { core::arch::x86_64::_mm_fmadd_pd(a, b, c) }
        } else {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            unsafe { add_pd(mul_pd(a, b), c) }
        }
    }

    simd_kernel!();

    /// Angles `from..K`, two at a time, the second lane empty when one is left; fused where `F`.
    ///
    /// # Safety
    /// With `F`, the processor must have FMA. (SSE2 is part of the x86-64 baseline.)
    #[inline(always)]
    pub(super) unsafe fn sin_cos_from<const K: usize, const F: bool>(
        angles: &[f64; K],
        from: usize,
        out: &mut [(f64, f64); K],
    ) {
        let mut i = from;
        while i < K {
            let high = if i + 1 < K { angles[i + 1] } else { 0.0 };
            // SAFETY: SSE2 is part of the x86-64 baseline, FMA is the caller's guarantee; the
            // intrinsics touch no memory.
            unsafe {
                let (s, c) = kernel::<F>(_mm_set_pd(high, angles[i]));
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
    }
}

/// The kernel four lanes at a time, in AVX2: used when the crate is built for a processor that
/// has it (`-C target-cpu=native` on most x86-64 machines since 2013), and tested wherever the
/// machine running the tests has it.
#[cfg(target_arch = "x86_64")]
#[cfg_attr(not(target_feature = "avx2"), allow(dead_code))]
mod avx2 {
    use core::arch::x86_64::{
        __m256d as V, _mm256_add_epi64 as add_epi64, _mm256_add_pd as add_pd,
        _mm256_and_pd as and_pd, _mm256_and_si256 as and_si, _mm256_andnot_pd as andnot_pd,
        _mm256_castpd_si256 as castpd_si, _mm256_castsi256_pd as castsi_pd, _mm256_loadu_pd,
        _mm256_mul_pd as mul_pd, _mm256_or_pd as or_pd, _mm256_set1_epi64x as set1_epi64x,
        _mm256_set1_pd as set1_pd, _mm256_setzero_si256 as setzero_si,
        _mm256_slli_epi64 as slli_epi64, _mm256_storeu_pd, _mm256_sub_epi64 as sub_epi64,
        _mm256_sub_pd as sub_pd, _mm256_xor_pd as xor_pd,
    };

    /// `a * b + c` in each lane: one fused multiply–add where `F`.
    ///
    /// # Safety
    /// Needs AVX2, and FMA where `F`.
    #[inline(always)]
    unsafe fn madd<const F: bool>(a: V, b: V, c: V) -> V {
        if F {
            // SAFETY: the caller guarantees AVX2 and FMA.
            unsafe { core::arch::x86_64::_mm256_fmadd_pd(a, b, c) }
        } else {
            // SAFETY: the caller guarantees AVX2.
            unsafe { add_pd(mul_pd(a, b), c) }
        }
    }

    simd_kernel!();

    /// Every angle: four at a time while more than two are left, the rest in SSE2; unfused.
    ///
    /// # Safety
    /// The processor must have AVX2.
    #[cfg_attr(not(target_feature = "avx2"), allow(dead_code))]
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn sin_cos<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
        // SAFETY: the caller guarantees AVX2.
        unsafe { blocks::<K, false>(angles) }
    }

    /// [`sin_cos`] with fused multiply–adds.
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn sin_cos_fma<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
        // SAFETY: the caller guarantees AVX2 and FMA.
        unsafe { blocks::<K, true>(angles) }
    }

    /// # Safety
    /// The processor must have AVX2, and FMA where `F`.
    #[inline(always)]
    unsafe fn blocks<const K: usize, const F: bool>(angles: [f64; K]) -> [(f64, f64); K] {
        let mut out = [(0.0, 0.0); K];
        let mut i = 0;
        while i + 2 < K {
            let mut x = [0.0; 4];
            let lanes = (K - i).min(4);
            x[..lanes].copy_from_slice(&angles[i..i + lanes]);
            let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
            // SAFETY: the caller guarantees AVX2 (and FMA where `F`); the loads and stores are
            // of four-element local arrays.
            unsafe {
                let (sv, cv) = kernel::<F>(_mm256_loadu_pd(x.as_ptr()));
                _mm256_storeu_pd(s.as_mut_ptr(), sv);
                _mm256_storeu_pd(c.as_mut_ptr(), cv);
            }
            for l in 0..lanes {
                out[i + l] = (s[l], c[l]);
            }
            i += 4;
        }
        // SAFETY: as above.
        unsafe { super::sse2::sin_cos_from::<K, F>(&angles, i, &mut out) };
        out
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A deterministic uniform number in [0, 1) (xorshift); the crate's other tests draw from it too.
    pub(crate) fn uniform(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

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
            let u = uniform(&mut state);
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
            let x = (uniform(&mut state) - 0.5) * 50.0;
            let angles = [x, -x * 0.37, x + 1.0];
            assert_kernel_by_bits(&angles, &sin_cos_f64(angles), madd);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_lanes_give_the_scalar_kernel_bits() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this machine: its kernel is not tested here");
            return;
        }
        let mut state: u64 = 0xD1B5_4A32_D192_ED03;
        for _ in 0..20_000 {
            let x = (uniform(&mut state) - 0.5) * 50.0;
            // Seven angles: one full block of four, then three more (a block with an empty lane).
            let angles = [x, -x * 0.37, x + 1.0, 3.0 * x, -x, x * 1e-3, x - 2.0];
            let plain = |a: f64, b: f64, c: f64| a * b + c;
            // SAFETY: AVX2 was detected above.
            assert_kernel_by_bits(&angles, &unsafe { avx2::sin_cos(angles) }, plain);
            // Six: a block of four and an SSE2 pair.
            let six: [f64; 6] = core::array::from_fn(|i| angles[i]);
            // SAFETY: as above.
            assert_kernel_by_bits(&six, &unsafe { avx2::sin_cos(six) }, plain);
            if std::is_x86_feature_detected!("fma") {
                // SAFETY: AVX2 and FMA were detected.
                let fused = unsafe { avx2::sin_cos_fma(angles) };
                assert_kernel_by_bits(&angles, &fused, f64::mul_add);
            }
        }
    }

    /// `madd` is the build's choice: fused exactly where the build targets FMA.
    #[test]
    fn madd_fuses_where_the_build_has_fma() {
        let fused = BUILD_FMA;
        let mut state: u64 = 0x6A09_E667_F3BC_C909;
        let mut differ = 0;
        for _ in 0..10_000 {
            let (a, b, c) = (
                uniform(&mut state) - 0.5,
                uniform(&mut state) * 3.0,
                uniform(&mut state) - 0.5,
            );
            let expected = if fused { a.mul_add(b, c) } else { a * b + c };
            assert_eq!(madd(a, b, c).to_bits(), expected.to_bits());
            differ += usize::from(a.mul_add(b, c) != a * b + c);
        }
        // Inputs where fusing changes the result, so the check above tells the two apart.
        assert!(differ > 100, "{differ}");
    }

    /// Each of `got` is the kernel's result with `madd` for its angle, bit for bit.
    fn assert_kernel_by_bits(
        angles: &[f64],
        got: &[(f64, f64)],
        madd: impl Fn(f64, f64, f64) -> f64 + Copy,
    ) {
        for (&a, &(s, c)) in angles.iter().zip(got) {
            let (s0, c0) = kernel_by(a, madd);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (s0.to_bits(), c0.to_bits()),
                "{a}"
            );
        }
    }

    /// Asked to fuse (as generated code compiled for AVX2 and FMA at run time is), the kernel
    /// fuses exactly where the processor has both, in any build; asked not to, it does not.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn fused_and_unfused_kernels_on_request() {
        let can_fuse = detected_avx2_fma();
        if !can_fuse {
            eprintln!("no AVX2 and FMA on this machine: the fused kernel is not tested here");
        }
        let fused = |a: f64, b: f64, c: f64| if can_fuse { a.mul_add(b, c) } else { a * b + c };
        let plain = |a: f64, b: f64, c: f64| a * b + c;
        let mut state: u64 = 0x3C6E_F372_FE94_F82B;
        for _ in 0..20_000 {
            let x = (uniform(&mut state) - 0.5) * 50.0;
            let seven = [x, -x * 0.37, x + 1.0, 3.0 * x, -x, x * 1e-3, x - 2.0];
            let six: [f64; 6] = core::array::from_fn(|i| seven[i]);
            assert_kernel_by_bits(&seven, &sin_cos_f64_with::<7, true>(seven), fused);
            assert_kernel_by_bits(&six, &sin_cos_f64_with::<6, true>(six), fused);
            assert_kernel_by_bits(&seven, &sin_cos_f64_with::<7, false>(seven), plain);
        }
        // The out-of-line path that a request to fuse takes without AVX2 and FMA, on any
        // machine: the unfused kernel.
        let seven = [0.3, -1.2, 2.9, 7.0, -40.0, 1e-3, 3.0];
        assert_kernel_by_bits(&seven, &unfused_out_of_line(seven), plain);
        // And the fused kernel is as accurate as the plain one.
        for i in 0..100_000 {
            let u = uniform(&mut state);
            let x = (2.0 * u - 1.0) * [4.0, 40.0, 4.0e3, FAST_PATH_LIMIT][i % 4];
            let [(s, c)] = sin_cos_f64_with::<1, true>([x]);
            assert!(ulps(s, x.sin()) <= 2.0 && ulps(c, x.cos()) <= 2.0, "{x:e}");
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
