//! The arc tangents of generated code, all of a function's in one call.
//!
//! A closed-form inverse kinematics returns every branch's joint angles as `atan2(y, x)` of
//! values it has computed: 34 of them for a six-joint arm's eight branches, each a call of the
//! platform's `atan2` (10 to 15 ns apiece, most of the function's time). [`atan2`] takes them
//! together and, for `f64`, evaluates one branch-free kernel over all of them, inlined: four
//! pairs at a time in AVX2 with fused multiply–adds where the processor has them (the
//! instance of generated code that `dispatch` runs), eight at a time where it also has
//! AVX-512 F and DQ (a call of its own unless the build targets them), else two at a time in
//! SSE2 on x86-64, one at a time elsewhere. Any other scalar (`f32`, dual numbers, …) goes to
//! its own [`RealField::atan2`], unchanged. Every lane runs the scalar kernel's operations in
//! its order, so it gives the scalar kernel's bits (fused or not).
//!
//! # Accuracy
//!
//! The kernel is fdlibm's `atan` (Sun Microsystems, freely redistributable): the ratio of the
//! smaller magnitude to the larger is brought into `|t| < 7/16` by one of three reductions
//! (`atan(1/2)` and `π/4` split in two parts), then fdlibm's polynomial; the quadrant is set
//! with `π/2` and `π` split in two parts. The reductions are computed from `x` and `y` with a
//! single division. Over four million points of every quadrant and magnitude (and ratios at
//! each reduction's edge) it is within 1 ulp of glibc's `atan2`; the tests hold it to 2 ulp of
//! the platform's. A pair with both values zero or one infinite (where `atan2` is defined by
//! limits), or with the larger magnitude beyond a third of `f64::MAX` (where the reduction
//! would overflow), goes to [`RealField::atan2`], the other pairs of the call staying with
//! the kernel; a NaN gives NaN, as it must (a branch without a solution).

use crate::same_type::as_same;

use nalgebra::RealField;

use crate::cpu::{BUILD_AVX512, BUILD_FMA, detected_avx2_fma, detected_avx512};

#[cfg(test)]
mod tests;
#[cfg(target_arch = "x86_64")]
mod x86;

// fdlibm s_atan.c, under its notice:
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunPro, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely granted,
//   provided that this notice is preserved.
#[allow(clippy::excessive_precision)]
pub(super) mod constants {
    /// atan(1/2), high and low parts.
    pub const ATAN_HALF_HI: f64 = 4.636_476_090_008_060_935_15e-01;
    pub const ATAN_HALF_LO: f64 = 2.269_877_745_296_168_709_24e-17;
    /// atan(1) = π/4, high and low parts (the high parts of π/4, π/2 and π are the `f64`s
    /// nearest them, as fdlibm's).
    pub const ATAN_ONE_HI: f64 = core::f64::consts::FRAC_PI_4;
    pub const ATAN_ONE_LO: f64 = 3.061_616_997_868_383_017_93e-17;
    /// π/2 and π, high and low parts.
    pub const PIO2_HI: f64 = core::f64::consts::FRAC_PI_2;
    pub const PIO2_LO: f64 = 6.123_233_995_736_766_035_87e-17;
    pub const PI_HI: f64 = core::f64::consts::PI;
    pub const PI_LO: f64 = 1.224_646_799_147_353_207_17e-16;
    /// atan(t) ≈ t − t z (T0 + T1 z + … + T10 z¹⁰), z = t², |t| < 7/16.
    pub const T: [f64; 11] = [
        3.333_333_333_333_293_180_27e-01,
        -1.999_999_999_987_648_324_76e-01,
        1.428_571_427_250_346_637_11e-01,
        -1.111_111_040_546_235_578_80e-01,
        9.090_887_133_436_506_561_96e-02,
        -7.691_876_205_044_829_994_95e-02,
        6.661_073_137_387_531_206_69e-02,
        -5.833_570_133_790_573_486_45e-02,
        4.976_877_994_615_932_360_17e-02,
        -3.653_157_274_421_691_552_70e-02,
        1.628_582_011_536_578_236_23e-02,
    ];
}
use constants::*;

/// `atan2(ys[k], xs[k])` for each `k`, in `(-π, π]`.
///
/// For `f64` the kernel described in the [module documentation](self); for any other scalar
/// `y.atan2(x)` for each pair.
///
/// ```
/// let [a, b] = dh_runtime::arc_tangent::atan2([1.0_f64, -0.5], [2.0, -3.0]);
/// assert!((a - 1.0_f64.atan2(2.0)).abs() < 1e-16);
/// assert!((b - (-0.5_f64).atan2(-3.0)).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn atan2<T: RealField + Copy, const K: usize>(ys: [T; K], xs: [T; K]) -> [T; K] {
    atan2_with::<T, K, BUILD_FMA>(ys, xs)
}

/// [`atan2`], with fused multiply–adds in the kernel where `F` and the processor has AVX2 and
/// FMA (as [`crate::trig`]'s `sin_cos_with`: asked to fuse on a processor without them, it
/// runs the unfused kernel out of line).
#[inline(always)]
pub(crate) fn atan2_with<T: RealField + Copy, const K: usize, const F: bool>(
    ys: [T; K],
    xs: [T; K],
) -> [T; K] {
    if let (Some(y), Some(x)) = (as_same::<_, [f64; K]>(&ys), as_same::<_, [f64; K]>(&xs)) {
        let out = atan2_f64::<K, F>(y, x);
        if let Some(out) = as_same::<_, [T; K]>(&out) {
            return out;
        }
    }
    let mut out = ys;
    for (o, x) in out.iter_mut().zip(xs) {
        *o = o.atan2(x);
    }
    out
}

/// [`atan2`] for `f64`: the kernel, and the platform for a pair that is `(0, 0)`, has an
/// infinity or is too large for the kernel's reduction.
///
/// The kernel gives NaN for such a pair (`0 / 0`, or the NaN it carries for the others), so
/// the lanes test only their values for NaN as they go (one comparison a lane); where one is,
/// each NaN value whose pair holds no NaN is taken from the platform, and a NaN whose pair
/// holds one (a branch without a solution) stays. Testing the pairs instead, in the lanes,
/// took nine operations a lane.
#[inline(always)]
fn atan2_f64<const K: usize, const F: bool>(ys: [f64; K], xs: [f64; K]) -> [f64; K] {
    let (mut out, some_nan) = kernel_lanes::<K, F>(ys, xs);
    if some_nan {
        core::hint::cold_path();
        for k in 0..K {
            if out[k].is_nan() && !ys[k].is_nan() && !xs[k].is_nan() {
                out[k] = ys[k].atan2(xs[k]);
            }
        }
    }
    out
}

/// The kernel on every pair, and whether some value is NaN.
#[inline(always)]
fn kernel_lanes<const K: usize, const F: bool>(ys: [f64; K], xs: [f64; K]) -> ([f64; K], bool) {
    #[cfg(target_arch = "x86_64")]
    {
        if F {
            if BUILD_AVX512 || detected_avx512() {
                // SAFETY: the processor has AVX-512 F and DQ, by the build's target or as
                // detected.
                return unsafe { x86::avx512::atan2_fma(ys, xs) };
            }
            if BUILD_FMA || detected_avx2_fma() {
                // SAFETY: the processor has AVX2 and FMA, by the build's target or as detected.
                return unsafe { x86::avx2::atan2_fma(ys, xs) };
            }
            return unfused_out_of_line(ys, xs);
        }
        #[cfg(target_feature = "avx2")]
        {
            // SAFETY: the crate is being built for processors with AVX2.
            unsafe { x86::avx2::atan2(ys, xs) }
        }
        #[cfg(not(target_feature = "avx2"))]
        {
            unfused_sse2(ys, xs)
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let out = core::array::from_fn(|k| kernel(ys[k], xs[k]));
        let some_nan = out.iter().any(|v: &f64| v.is_nan());
        (out, some_nan)
    }
}

/// Whether `atan2(y, x)` is defined by a limit, which the kernel does not take: both zero, or
/// either infinite. (A NaN is not: the kernel carries it.) The tests' classification of the
/// pairs they try.
#[cfg(test)]
pub(crate) fn unusual(y: f64, x: f64) -> bool {
    let (ax, ay) = (x.abs(), y.abs());
    (ax == f64::INFINITY) | (ay == f64::INFINITY) | ((ax == 0.0) & (ay == 0.0))
}

/// The unfused two-lane kernel, out of line: for a call that asks to fuse on a processor
/// without AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[cold]
#[inline(never)]
fn unfused_out_of_line<const K: usize>(ys: [f64; K], xs: [f64; K]) -> ([f64; K], bool) {
    unfused_sse2(ys, xs)
}

/// Every pair by the unfused kernel, two at a time in SSE2.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn unfused_sse2<const K: usize>(ys: [f64; K], xs: [f64; K]) -> ([f64; K], bool) {
    let mut out = [0.0; K];
    // SAFETY: unfused, the kernel needs only SSE2, part of the x86-64 baseline.
    let some_nan = unsafe { x86::sse2::atan2_from::<K, false>(&ys, &xs, 0, &mut out) };
    (out, some_nan)
}

/// `a` where `choose`, else `b`, by bit masks, as the lanes select.
#[inline(always)]
fn select(choose: bool, a: f64, b: f64) -> f64 {
    let mask = u64::from(choose).wrapping_neg();
    f64::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

/// `a * b + c` unfused: the scalar kernel's, and the lanes' where not fused.
#[inline(always)]
fn plain_madd(a: f64, b: f64, c: f64) -> f64 {
    a * b + c
}

/// `atan2(y, x)` for a pair neither `(0, 0)` nor with an infinity, unfused.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
#[inline(always)]
pub(crate) fn kernel(y: f64, x: f64) -> f64 {
    kernel_by(y, x, plain_madd)
}

/// [`kernel`] with `madd(a, b, c)` for each `a * b + c` (the lanes' order of operations, one
/// for one): unfused, or (for tests of the fused lanes) `f64::mul_add`.
///
/// The closed form waits for its last angle, so the kernel's latency is the function's: the
/// work that does not depend on the ratio (the choices, and the constant that sets the
/// quadrant) runs beside the division and the polynomial, not after them.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
#[inline(always)]
pub(crate) fn kernel_by(y: f64, x: f64, madd: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    // Below the diagonal the angle is atan(ay / ax); above it π/2 − atan(ax / ay). `min` and
    // `max` (as the lanes compute them, for numbers) lose a NaN: `nan` carries it.
    let above = ay > ax;
    let (num, den) = (min(ax, ay), max(ax, ay));
    // t = num / den in [0, 1], reduced into |t'| < 7/16 (fdlibm's first three ranges) from
    // num and den directly, with one division: t' = t, (2t − 1)/(2 + t) from 7/16,
    // (t − 1)/(t + 1) from 11/16.
    let middle = num >= 0.4375 * den;
    let high = num >= 0.6875 * den;
    let n = select(high, num - den, select(middle, 2.0 * num - den, num));
    let d = select(high, num + den, select(middle, 2.0 * den + num, den));
    // 0; NaN where x or y is NaN or infinite, or where `d` overflows (`den` beyond a third
    // of the largest `f64`, where `n / d` would be a wrong number): the caller takes the
    // platform's value for the last two.
    #[allow(clippy::eq_op)]
    let nan = ((x - x) + (y - y)) + (d - d);
    let t = n / d;
    // The result is B + s (atan(reduction) + t − t z P(z)), with B ∈ {0, π/2, π} and s = ±1
    // by the octant: `base` = B + s atan(reduction) as a high part and a low one (an exact
    // two-sum), while the division runs.
    let (range_hi, range_lo) = (
        select(high, ATAN_ONE_HI, select(middle, ATAN_HALF_HI, 0.0)),
        select(high, ATAN_ONE_LO, select(middle, ATAN_HALF_LO, 0.0)),
    );
    let left = x < 0.0;
    let negative = above != left;
    let (b_hi, b_lo) = (
        select(above, PIO2_HI, select(left, PI_HI, 0.0)),
        select(above, PIO2_LO, select(left, PI_LO, 0.0)),
    );
    let (s_hi, s_lo) = (flip(negative, range_hi), flip(negative, range_lo));
    let base_hi = b_hi + s_hi;
    let back = base_hi - b_hi;
    let rounding = (b_hi - (base_hi - back)) + (s_hi - back);
    let base_lo = ((rounding + b_lo) + s_lo) + nan;
    // atan t ≈ t − t z P(z), P(z) = T0 + T1 z + … + T10 z¹⁰ by Estrin's scheme.
    let z = t * t;
    let w = z * z;
    let tz = t * z;
    let w2 = w * w;
    let w4 = w2 * w2;
    let q0 = madd(madd(T[3], z, T[2]), w, madd(T[1], z, T[0]));
    let q1 = madd(madd(T[7], z, T[6]), w, madd(T[5], z, T[4]));
    let q2 = madd(T[10], w, madd(T[9], z, T[8]));
    let p = madd(q2, w4, madd(q1, w2, q0));
    let core = madd(-tz, p, t);
    (base_hi + (flip(negative, core) + base_lo)).copysign(y)
}

/// `-v` where `negate`, else `v`, by its sign bit.
#[inline(always)]
fn flip(negate: bool, v: f64) -> f64 {
    f64::from_bits(v.to_bits() ^ (u64::from(negate) << 63))
}

/// The smaller of two numbers (either for a NaN, which `nan` carries).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    select(a < b, a, b)
}

/// The larger of two numbers (either for a NaN).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    select(a > b, a, b)
}
