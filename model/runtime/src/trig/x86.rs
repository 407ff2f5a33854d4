//! The kernel on x86-64's SIMD lanes: two in SSE2 (the baseline), four in AVX2. Each lane runs
//! the scalar kernel's operations in its order, so it gives the scalar kernel's bits.

/// The body of [`kernel`](crate::trig::kernel::kernel) over a SIMD vector, written once for SSE2
/// (two lanes) and AVX2 (four). The names it uses are imported at each use under the same aliases;
/// the operations are those of the scalar kernel, one for one, so every lane gives the scalar
/// kernel's bits.
macro_rules! simd_kernel {
    () => {
        /// [`crate::trig::kernel::kernel`] on every lane of `x`.
        ///
        /// # Safety
        /// Needs the module's instruction set, and FMA where `F`.
        #[inline(always)]
        unsafe fn kernel<const F: bool>(x: V) -> (V, V) {
            use crate::trig::kernel::{
                C1, C2, C3, C4, C5, C6, INV_PIO2, PIO2_1, PIO2_2, PIO2_2T, S1, S2, S3, S4, S5, S6,
                TO_INT,
            };
            // SAFETY: the caller guarantees the module's instruction set (and FMA where `F`);
            // the intrinsics touch no memory.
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
pub(super) mod sse2 {
    use core::arch::x86_64::{
        __m128d as V, _mm_add_epi64 as add_epi64, _mm_add_pd as add_pd, _mm_and_pd as and_pd,
        _mm_and_si128 as and_si, _mm_andnot_pd as andnot_pd, _mm_castpd_si128 as castpd_si,
        _mm_castsi128_pd as castsi_pd, _mm_cvtsd_f64, _mm_mul_pd as mul_pd, _mm_or_pd as or_pd,
        _mm_set_pd, _mm_set1_epi64x as set1_epi64x, _mm_set1_pd as set1_pd,
        _mm_setzero_si128 as setzero_si, _mm_slli_epi64 as slli_epi64, _mm_sub_epi64 as sub_epi64,
        _mm_sub_pd as sub_pd, _mm_unpackhi_pd, _mm_xor_pd as xor_pd,
    };

    use crate::lanes::sse2::madd;

    simd_kernel!();

    /// Angles `from..K`, two at a time, the second lane empty when one is left; fused where `F`.
    ///
    /// # Safety
    /// With `F`, the processor must have FMA. (SSE2 is part of the x86-64 baseline.)
    #[inline(always)]
    pub(in crate::trig) unsafe fn sin_cos_from<const K: usize, const F: bool>(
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
#[cfg_attr(not(target_feature = "avx2"), allow(dead_code))]
pub(super) mod avx2 {
    use core::arch::x86_64::{
        __m256d as V, _mm256_add_epi64 as add_epi64, _mm256_add_pd as add_pd,
        _mm256_and_pd as and_pd, _mm256_and_si256 as and_si, _mm256_andnot_pd as andnot_pd,
        _mm256_castpd_si256 as castpd_si, _mm256_castsi256_pd as castsi_pd, _mm256_loadu_pd,
        _mm256_mul_pd as mul_pd, _mm256_or_pd as or_pd, _mm256_set1_epi64x as set1_epi64x,
        _mm256_set1_pd as set1_pd, _mm256_setzero_si256 as setzero_si,
        _mm256_slli_epi64 as slli_epi64, _mm256_storeu_pd, _mm256_sub_epi64 as sub_epi64,
        _mm256_sub_pd as sub_pd, _mm256_xor_pd as xor_pd,
    };

    use crate::lanes::avx2::madd;

    simd_kernel!();

    /// Every angle: four at a time while more than two are left, the rest in SSE2; unfused.
    ///
    /// # Safety
    /// The processor must have AVX2.
    #[cfg_attr(not(target_feature = "avx2"), allow(dead_code))]
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(in crate::trig) unsafe fn sin_cos<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
        // SAFETY: the caller guarantees AVX2.
        unsafe { blocks::<K, false>(angles) }
    }

    /// [`sin_cos`] with fused multiply–adds.
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(in crate::trig) unsafe fn sin_cos_fma<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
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

/// The scalar kernel with fused multiply–adds: for one angle, where a vector's other lanes
/// would be empty. The same bits as a fused lane.
pub(super) mod scalar {
    use core::arch::x86_64::{_mm_cvtsd_f64, _mm_fmadd_sd, _mm_set_sd};

    use crate::trig::kernel::kernel_by;

    /// `a * b + c`, rounded once.
    ///
    /// # Safety
    /// The processor must have FMA.
    #[inline(always)]
    unsafe fn fmadd(a: f64, b: f64, c: f64) -> f64 {
        // SAFETY: the caller guarantees FMA; no memory is touched.
        unsafe { _mm_cvtsd_f64(_mm_fmadd_sd(_mm_set_sd(a), _mm_set_sd(b), _mm_set_sd(c))) }
    }

    /// The sine and cosine of `x`, fused.
    ///
    /// # Safety
    /// The processor must have FMA.
    #[inline]
    #[target_feature(enable = "fma")]
    pub(in crate::trig) unsafe fn sin_cos_fma(x: f64) -> (f64, f64) {
        // SAFETY: this function's own requirement.
        kernel_by(x, |a, b, c| unsafe { fmadd(a, b, c) })
    }
}
