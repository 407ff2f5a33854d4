//! The kernel on x86-64's SIMD lanes: two in SSE2 (the baseline), four in AVX2, eight in
//! AVX-512. Each lane runs the scalar kernel's operations in its order, so it gives the scalar
//! kernel's bits.

/// The body of [`kernel_by`](super::kernel_by) over a SIMD vector, written once for SSE2 (two
/// lanes), AVX2 (four) and AVX-512 (eight). The names it uses are imported at each use under
/// the same aliases; `simd_kernel!(with its own select)` leaves `select` to the module.
macro_rules! simd_kernel {
    () => {
        /// `mask ? a : b`, lane by lane.
        ///
        /// # Safety
        /// Needs the module's instruction set.
        #[inline(always)]
        unsafe fn select(mask: V, a: V, b: V) -> V {
            // SAFETY: the caller guarantees the module's instruction set.
            unsafe { or_pd(and_pd(mask, a), andnot_pd(mask, b)) }
        }

        simd_kernel!(with its own select);
    };
    (with its own select) => {
        /// The lanes that hold a NaN: where the kernel met a NaN, `(0, 0)` or an infinity
        /// (it gives NaN for each, see [`super::super::atan2_f64`]).
        ///
        /// # Safety
        /// Needs the module's instruction set.
        #[inline(always)]
        unsafe fn nan(v: V) -> V {
            // SAFETY: the caller guarantees the module's instruction set.
            unsafe { unordered(v, v) }
        }

        /// [`super::super::kernel_by`] on every lane of `(y, x)`.
        ///
        /// # Safety
        /// Needs the module's instruction set, and FMA where `F`.
        #[inline(always)]
        unsafe fn kernel<const F: bool>(y: V, x: V) -> V {
            use super::super::constants::{
                ATAN_HALF_HI, ATAN_HALF_LO, ATAN_ONE_HI, ATAN_ONE_LO, PI_HI, PI_LO, PIO2_HI,
                PIO2_LO, T,
            };
            // SAFETY: the caller guarantees the module's instruction set (and FMA where `F`);
            // the intrinsics touch no memory.
            unsafe {
                let k = |v: f64| set1_pd(v);
                let sign = k(-0.0);
                let (ax, ay) = (andnot_pd(sign, x), andnot_pd(sign, y));
                let above = gt(ay, ax);
                // min(a, b) is `a < b ? a : b`, max(a, b) `a > b ? a : b`, as the scalar's.
                let (num, den) = (min_pd(ax, ay), max_pd(ax, ay));
                let middle = ge(num, mul_pd(k(0.4375), den));
                let high = ge(num, mul_pd(k(0.6875), den));
                let two = k(2.0);
                let n = select(
                    high,
                    sub_pd(num, den),
                    select(middle, sub_pd(mul_pd(two, num), den), num),
                );
                let d = select(
                    high,
                    add_pd(num, den),
                    select(middle, add_pd(mul_pd(two, den), num), den),
                );
                let nan = add_pd(add_pd(sub_pd(x, x), sub_pd(y, y)), sub_pd(d, d));
                let t = div_pd(n, d);
                let range_hi = select(high, k(ATAN_ONE_HI), and_pd(middle, k(ATAN_HALF_HI)));
                let range_lo = select(high, k(ATAN_ONE_LO), and_pd(middle, k(ATAN_HALF_LO)));
                let left = lt(x, k(0.0));
                let negative = and_pd(xor_pd(above, left), sign);
                let b_hi = select(above, k(PIO2_HI), and_pd(left, k(PI_HI)));
                let b_lo = select(above, k(PIO2_LO), and_pd(left, k(PI_LO)));
                let (s_hi, s_lo) = (xor_pd(range_hi, negative), xor_pd(range_lo, negative));
                let base_hi = add_pd(b_hi, s_hi);
                let back = sub_pd(base_hi, b_hi);
                let rounding = add_pd(sub_pd(b_hi, sub_pd(base_hi, back)), sub_pd(s_hi, back));
                let base_lo = add_pd(add_pd(add_pd(rounding, b_lo), s_lo), nan);
                let z = mul_pd(t, t);
                let w = mul_pd(z, z);
                let tz = mul_pd(t, z);
                let w2 = mul_pd(w, w);
                let w4 = mul_pd(w2, w2);
                let q0 = madd::<F>(
                    madd::<F>(k(T[3]), z, k(T[2])),
                    w,
                    madd::<F>(k(T[1]), z, k(T[0])),
                );
                let q1 = madd::<F>(
                    madd::<F>(k(T[7]), z, k(T[6])),
                    w,
                    madd::<F>(k(T[5]), z, k(T[4])),
                );
                let q2 = madd::<F>(k(T[10]), w, madd::<F>(k(T[9]), z, k(T[8])));
                let p = madd::<F>(q2, w4, madd::<F>(q1, w2, q0));
                let core = madd::<F>(xor_pd(tz, sign), p, t);
                let v = add_pd(base_hi, add_pd(xor_pd(core, negative), base_lo));
                or_pd(andnot_pd(sign, v), and_pd(sign, y))
            }
        }
    };
}

/// The kernel two lanes at a time, in SSE2 (part of every x86-64 processor).
pub(super) mod sse2 {
    use core::arch::x86_64::{
        __m128d as V, _mm_add_pd as add_pd, _mm_and_pd as and_pd, _mm_andnot_pd as andnot_pd,
        _mm_cmpge_pd, _mm_cmpgt_pd, _mm_cmplt_pd, _mm_cmpunord_pd, _mm_cvtsd_f64,
        _mm_div_pd as div_pd, _mm_max_pd as max_pd, _mm_min_pd as min_pd, _mm_movemask_pd,
        _mm_mul_pd as mul_pd, _mm_or_pd as or_pd, _mm_set_pd, _mm_set1_pd as set1_pd,
        _mm_setzero_pd, _mm_sub_pd as sub_pd, _mm_unpackhi_pd, _mm_xor_pd as xor_pd,
    };

    use crate::lanes::sse2::madd;

    /// The lanes where `a > b`, all ones (false for a NaN, as the scalar comparison).
    ///
    /// # Safety
    /// SSE2, part of the x86-64 baseline.
    #[inline(always)]
    unsafe fn gt(a: V, b: V) -> V {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_cmpgt_pd(a, b) }
    }

    /// The lanes where `a >= b`.
    ///
    /// # Safety
    /// SSE2, part of the x86-64 baseline.
    #[inline(always)]
    unsafe fn ge(a: V, b: V) -> V {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_cmpge_pd(a, b) }
    }

    /// The lanes where `a` or `b` is a NaN.
    ///
    /// # Safety
    /// SSE2, part of the x86-64 baseline.
    #[inline(always)]
    unsafe fn unordered(a: V, b: V) -> V {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_cmpunord_pd(a, b) }
    }

    /// The lanes where `a < b`.
    ///
    /// # Safety
    /// SSE2, part of the x86-64 baseline.
    #[inline(always)]
    unsafe fn lt(a: V, b: V) -> V {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_cmplt_pd(a, b) }
    }

    simd_kernel!();

    /// Pairs `from..K`, two at a time, the second lane `(0, 1)` when one is left; fused
    /// where `F`. Whether one of their values is NaN.
    ///
    /// # Safety
    /// With `F`, the processor must have FMA. (SSE2 is part of the x86-64 baseline.)
    #[inline(always)]
    pub(in crate::arc_tangent) unsafe fn atan2_from<const K: usize, const F: bool>(
        ys: &[f64; K],
        xs: &[f64; K],
        from: usize,
        out: &mut [f64; K],
    ) -> bool {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        let mut flagged = unsafe { _mm_setzero_pd() };
        let mut i = from;
        while i < K {
            let (y1, x1) = if i + 1 < K {
                (ys[i + 1], xs[i + 1])
            } else {
                (0.0, 1.0)
            };
            // SAFETY: SSE2 is part of the x86-64 baseline, FMA is the caller's guarantee; the
            // intrinsics touch no memory.
            unsafe {
                let (y, x) = (_mm_set_pd(y1, ys[i]), _mm_set_pd(x1, xs[i]));
                let v = kernel::<F>(y, x);
                flagged = or_pd(flagged, nan(v));
                out[i] = _mm_cvtsd_f64(v);
                if i + 1 < K {
                    out[i + 1] = _mm_cvtsd_f64(_mm_unpackhi_pd(v, v));
                }
            }
            i += 2;
        }
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_movemask_pd(flagged) != 0 }
    }
}

/// The kernel four lanes at a time, in AVX2: used when the crate is built for a processor that
/// has it, or in the instance of generated code that `dispatch` runs where the processor has
/// AVX2 and FMA.
#[cfg_attr(not(target_feature = "avx2"), allow(dead_code))]
pub(super) mod avx2 {
    use core::arch::x86_64::{
        __m256d as V, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LT_OQ, _CMP_UNORD_Q, _mm256_add_pd as add_pd,
        _mm256_and_pd as and_pd, _mm256_andnot_pd as andnot_pd, _mm256_cmp_pd,
        _mm256_div_pd as div_pd, _mm256_max_pd as max_pd, _mm256_min_pd as min_pd,
        _mm256_movemask_pd, _mm256_mul_pd as mul_pd, _mm256_or_pd as or_pd, _mm256_set_pd,
        _mm256_set1_pd as set1_pd, _mm256_setzero_pd, _mm256_storeu_pd, _mm256_sub_pd as sub_pd,
        _mm256_xor_pd as xor_pd,
    };

    use crate::lanes::avx2::madd;

    /// The lanes where `a > b`, all ones (false for a NaN, as the scalar comparison).
    ///
    /// # Safety
    /// Needs AVX2.
    #[inline(always)]
    unsafe fn gt(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX2.
        unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(a, b) }
    }

    /// The lanes where `a >= b`.
    ///
    /// # Safety
    /// Needs AVX2.
    #[inline(always)]
    unsafe fn ge(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX2.
        unsafe { _mm256_cmp_pd::<_CMP_GE_OQ>(a, b) }
    }

    /// The lanes where `a < b`.
    ///
    /// # Safety
    /// Needs AVX2.
    #[inline(always)]
    unsafe fn lt(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX2.
        unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(a, b) }
    }

    /// The lanes where `a` or `b` is a NaN.
    ///
    /// # Safety
    /// Needs AVX2.
    #[inline(always)]
    unsafe fn unordered(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX2.
        unsafe { _mm256_cmp_pd::<_CMP_UNORD_Q>(a, b) }
    }

    simd_kernel!();

    /// Every pair: four at a time while more than two are left, the rest in SSE2; unfused.
    /// Whether one of their values is NaN.
    ///
    /// # Safety
    /// The processor must have AVX2.
    #[cfg_attr(not(target_feature = "avx2"), allow(dead_code))]
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(in crate::arc_tangent) unsafe fn atan2<const K: usize>(
        ys: [f64; K],
        xs: [f64; K],
    ) -> ([f64; K], bool) {
        // SAFETY: the caller guarantees AVX2.
        unsafe { blocks::<K, false>(ys, xs) }
    }

    /// [`atan2`] with fused multiply–adds.
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(in crate::arc_tangent) unsafe fn atan2_fma<const K: usize>(
        ys: [f64; K],
        xs: [f64; K],
    ) -> ([f64; K], bool) {
        // SAFETY: the caller guarantees AVX2 and FMA.
        unsafe { blocks::<K, true>(ys, xs) }
    }

    /// # Safety
    /// The processor must have AVX2, and FMA where `F`.
    #[inline(always)]
    unsafe fn blocks<const K: usize, const F: bool>(
        ys: [f64; K],
        xs: [f64; K],
    ) -> ([f64; K], bool) {
        // SAFETY: the caller's guarantee.
        unsafe { blocks_from::<K, F>(ys, xs, 0, [0.0; K]) }
    }

    /// Pairs `from..K` into `out`, as [`blocks`] takes them.
    ///
    /// # Safety
    /// The processor must have AVX2, and FMA where `F`.
    #[inline(always)]
    pub(super) unsafe fn blocks_from<const K: usize, const F: bool>(
        ys: [f64; K],
        xs: [f64; K],
        from: usize,
        mut out: [f64; K],
    ) -> ([f64; K], bool) {
        // SAFETY: the caller guarantees AVX2.
        let mut flagged = unsafe { _mm256_setzero_pd() };
        let mut i = from;
        // Lanes past the end take (0, 1).
        let at = |v: &[f64; K], j: usize, pad: f64| if j < K { v[j] } else { pad };
        while i + 2 < K {
            let lanes = (K - i).min(4);
            // SAFETY: the caller guarantees AVX2 (and FMA where `F`). The lanes are set from
            // values, not loaded from a freshly written array (whose four stores a load of
            // all four cannot take from the store buffer: a stall of some ten cycles).
            let r = unsafe {
                let y = _mm256_set_pd(at(&ys, i + 3, 0.0), at(&ys, i + 2, 0.0), ys[i + 1], ys[i]);
                let x = _mm256_set_pd(at(&xs, i + 3, 1.0), at(&xs, i + 2, 1.0), xs[i + 1], xs[i]);
                let v = kernel::<F>(y, x);
                flagged = or_pd(flagged, nan(v));
                v
            };
            let mut v = [0.0; 4];
            // SAFETY: a store to a four-element local array.
            unsafe { _mm256_storeu_pd(v.as_mut_ptr(), r) };
            out[i..i + lanes].copy_from_slice(&v[..lanes]);
            i += 4;
        }
        // SAFETY: as above.
        let rest = unsafe { super::sse2::atan2_from::<K, F>(&ys, &xs, i, &mut out) };
        // SAFETY: the caller guarantees AVX2.
        let some_nan = unsafe { _mm256_movemask_pd(flagged) != 0 } || rest;
        (out, some_nan)
    }
}

/// The kernel eight lanes at a time, in AVX-512 F and DQ: for the fused kernel on a processor
/// that has them, in a build for such processors and in the instance of generated code that
/// `dispatch` runs. Its lanes give the bits of AVX2's (the scalar kernel's, fused), so that the
/// processor does not change the results.
///
/// The kernel's body is the one of SSE2 and AVX2: a comparison gives a vector of all-ones and
/// all-zeros lanes, as theirs do (DQ has the bitwise operations of `f64` lanes and the moves
/// between masks and lanes). Only the select is this module's own, one blend under the
/// comparison's mask register, which the compiler takes back from the lanes (and mostly folds
/// into masked additions and subtractions).
pub(super) mod avx512 {
    use core::arch::x86_64::{
        __m512d as V, __mmask8, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LT_OQ, _CMP_UNORD_Q,
        _mm512_add_pd as add_pd, _mm512_and_pd as and_pd, _mm512_andnot_pd as andnot_pd,
        _mm512_castpd_si512, _mm512_castsi512_pd, _mm512_cmp_pd_mask, _mm512_div_pd as div_pd,
        _mm512_fmadd_pd, _mm512_mask_blend_pd, _mm512_max_pd as max_pd, _mm512_min_pd as min_pd,
        _mm512_movepi64_mask, _mm512_movm_epi64, _mm512_mul_pd as mul_pd, _mm512_or_pd as or_pd,
        _mm512_set_pd, _mm512_set1_pd as set1_pd, _mm512_storeu_pd, _mm512_sub_pd as sub_pd,
        _mm512_xor_pd as xor_pd,
    };

    /// `a * b + c` in each lane: one fused multiply–add where `F` (AVX-512 F has it).
    ///
    /// # Safety
    /// Needs AVX-512 F.
    #[inline(always)]
    unsafe fn madd<const F: bool>(a: V, b: V, c: V) -> V {
        // SAFETY: the caller guarantees AVX-512 F.
        unsafe {
            if F {
                _mm512_fmadd_pd(a, b, c)
            } else {
                add_pd(mul_pd(a, b), c)
            }
        }
    }

    /// A comparison's mask as lanes of all ones (true) and all zeros (false).
    ///
    /// # Safety
    /// Needs AVX-512 DQ.
    #[inline(always)]
    unsafe fn lanes(m: __mmask8) -> V {
        // SAFETY: the caller guarantees AVX-512 DQ.
        unsafe { _mm512_castsi512_pd(_mm512_movm_epi64(m)) }
    }

    /// The mask of the lanes whose sign bit is set: of [`lanes`]' lanes, the mask they came
    /// from.
    ///
    /// # Safety
    /// Needs AVX-512 DQ.
    #[inline(always)]
    unsafe fn mask(v: V) -> __mmask8 {
        // SAFETY: the caller guarantees AVX-512 DQ.
        unsafe { _mm512_movepi64_mask(_mm512_castpd_si512(v)) }
    }

    /// The lanes where `a > b` (false for a NaN, as the scalar comparison).
    ///
    /// # Safety
    /// Needs AVX-512 F and DQ.
    #[inline(always)]
    unsafe fn gt(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX-512 F and DQ.
        unsafe { lanes(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(a, b)) }
    }

    /// The lanes where `a >= b`.
    ///
    /// # Safety
    /// Needs AVX-512 F and DQ.
    #[inline(always)]
    unsafe fn ge(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX-512 F and DQ.
        unsafe { lanes(_mm512_cmp_pd_mask::<_CMP_GE_OQ>(a, b)) }
    }

    /// The lanes where `a < b`.
    ///
    /// # Safety
    /// Needs AVX-512 F and DQ.
    #[inline(always)]
    unsafe fn lt(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX-512 F and DQ.
        unsafe { lanes(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, b)) }
    }

    /// The lanes where `a` or `b` is a NaN.
    ///
    /// # Safety
    /// Needs AVX-512 F and DQ.
    #[inline(always)]
    unsafe fn unordered(a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX-512 F and DQ.
        unsafe { lanes(_mm512_cmp_pd_mask::<_CMP_UNORD_Q>(a, b)) }
    }

    /// `m ? a : b`, lane by lane, as one blend under the comparison's mask register (the
    /// compiler takes it back from the lanes `lanes` made of it).
    ///
    /// # Safety
    /// Needs AVX-512 F and DQ.
    #[inline(always)]
    unsafe fn select(m: V, a: V, b: V) -> V {
        // SAFETY: the caller guarantees AVX-512 F and DQ.
        unsafe { _mm512_mask_blend_pd(mask(m), b, a) }
    }

    simd_kernel!(with its own select);

    /// Every pair, fused: eight at a time while more than four are left, the rest as AVX2's
    /// [`atan2_fma`](super::avx2::atan2_fma) takes them. Whether one of their values is NaN.
    ///
    /// In a build that does not target AVX-512 this is a call that is not inlined; the
    /// Puma 560's closed form still gained by it (docs/performance.md, "Eight lanes for the
    /// arc tangents").
    ///
    /// # Safety
    /// The processor must have AVX-512 F and DQ.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
    pub(in crate::arc_tangent) unsafe fn atan2_fma<const K: usize>(
        ys: [f64; K],
        xs: [f64; K],
    ) -> ([f64; K], bool) {
        let mut out = [0.0; K];
        let mut some_nan = false;
        let mut i = 0;
        while i + 4 < K {
            // SAFETY: the caller guarantees AVX-512 F and DQ.
            some_nan |= unsafe { block(&ys, &xs, i, &mut out) };
            i += 8;
        }
        // SAFETY: AVX-512's processors have AVX2 and FMA (the target features above).
        let (out, rest_nan) = unsafe { super::avx2::blocks_from::<K, true>(ys, xs, i, out) };
        (out, some_nan || rest_nan)
    }

    /// Pairs `i..i + 8` into `out` (lanes past the end take `(0, 1)`); whether one of their
    /// values is NaN.
    ///
    /// # Safety
    /// Needs AVX-512 F and DQ.
    #[inline(always)]
    unsafe fn block<const K: usize>(
        ys: &[f64; K],
        xs: &[f64; K],
        i: usize,
        out: &mut [f64; K],
    ) -> bool {
        let at = |v: &[f64; K], j: usize, pad: f64| if j < K { v[j] } else { pad };
        let y: [f64; 8] = core::array::from_fn(|l| at(ys, i + l, 0.0));
        let x: [f64; 8] = core::array::from_fn(|l| at(xs, i + l, 1.0));
        let mut r = [0.0; 8];
        // SAFETY: the caller guarantees AVX-512 F and DQ; the store is to a local array of
        // eight.
        // As in AVX2, the lanes are set from values, not loaded from the arrays.
        let flagged = unsafe {
            let y = _mm512_set_pd(y[7], y[6], y[5], y[4], y[3], y[2], y[1], y[0]);
            let x = _mm512_set_pd(x[7], x[6], x[5], x[4], x[3], x[2], x[1], x[0]);
            let v = kernel::<true>(y, x);
            _mm512_storeu_pd(r.as_mut_ptr(), v);
            mask(nan(v)) != 0
        };
        let lanes = (K - i).min(8);
        out[i..i + lanes].copy_from_slice(&r[..lanes]);
        flagged
    }
}
