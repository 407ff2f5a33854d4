//! What the SIMD kernels (`trig`, `arc_tangent`) share: the multiply–add of their lanes, one
//! fused operation where the kernel is asked to fuse, else a multiplication and an addition.

/// On SSE2's two lanes (the x86-64 baseline).
pub(crate) mod sse2 {
    use core::arch::x86_64::{__m128d as V, _mm_add_pd, _mm_mul_pd};

    /// `a * b + c` in each lane: one fused multiply–add where `F`.
    ///
    /// # Safety
    /// With `F`, the processor must have FMA.
    #[inline(always)]
    pub(crate) unsafe fn madd<const F: bool>(a: V, b: V, c: V) -> V {
        if F {
            // SAFETY: the caller guarantees FMA.
            unsafe { core::arch::x86_64::_mm_fmadd_pd(a, b, c) }
        } else {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            unsafe { _mm_add_pd(_mm_mul_pd(a, b), c) }
        }
    }
}

/// On AVX2's four lanes.
pub(crate) mod avx2 {
    use core::arch::x86_64::{__m256d as V, _mm256_add_pd, _mm256_mul_pd};

    /// `a * b + c` in each lane: one fused multiply–add where `F`.
    ///
    /// # Safety
    /// Needs AVX2, and FMA where `F`.
    #[inline(always)]
    pub(crate) unsafe fn madd<const F: bool>(a: V, b: V, c: V) -> V {
        if F {
            // SAFETY: the caller guarantees AVX2 and FMA.
            unsafe { core::arch::x86_64::_mm256_fmadd_pd(a, b, c) }
        } else {
            // SAFETY: the caller guarantees AVX2.
            unsafe { _mm256_add_pd(_mm256_mul_pd(a, b), c) }
        }
    }
}
