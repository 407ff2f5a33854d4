//! The sines and cosines of generated code, all joints in one call.
//!
//! Every generated function starts with the sine and cosine of each joint angle (and of sums of
//! angles about parallel axes), and for `f64` those calls are a large share of its time: the
//! platform's `sin` and `cos` each reduce the argument and evaluate a polynomial on their own,
//! one angle at a time, behind a call the compiler cannot see into. [`sin_cos`] takes the
//! function's angles together and, for `f64`, evaluates one branch-free kernel over all of them,
//! inlined: four angles at a time in AVX2 where the build targets it (or the fused instance of
//! generated code runs), else two at a time in SSE2 on x86-64 (every x86-64 processor has it),
//! one at a time elsewhere; one angle alone takes the scalar kernel, and [`sin`] and [`cos`]
//! give one of its two values. Any other scalar (`f32`, dual numbers, …) goes to its own
//! [`ComplexField::sin_cos`], unchanged.
//!
//! # Accuracy
//!
//! The kernel is the classic one of fdlibm (Sun Microsystems, freely redistributable): the
//! argument is reduced by `π/2` in three parts (Cody–Waite), then the minimax polynomials of
//! fdlibm's `__kernel_sin` and `__kernel_cos` are evaluated on `[-π/4, π/4]`. Measured over a
//! million angles per range against the platform's functions (glibc's, within 0.51 ulp of the
//! exact value): at most 1 ulp apart for `|x| ≤ 100` rad, at most 2 ulp on `[100, 10⁵]`, a
//! mean of 0.13–0.21 ulp. Against the exact value that is up to about 2.5 ulp (2.34 found with a
//! high-precision reference). The tests hold the kernel to 2 ulp of the platform's over the
//! whole range. Outside it, and for a NaN or an infinity, every angle of the call goes to
//! [`ComplexField::sin_cos`]: nothing is reduced carelessly.
//!
//! The angle a generated function passes is sometimes a sum, `q2 + q3` for rotations about
//! parallel axes, computed first and rounded: its sine is then accurate relative to the
//! rounded sum, an absolute error of about `|q2 + q3| · 2⁻⁵³`. That is below 1e-12 for angles
//! within ±1000 turns and grows with them (17% at 10¹⁴ rad): continuous joints that turn
//! without end should have their angles reduced to `(-π, π]` by the caller.
//!
//! The kernel uses only IEEE-754 additions, multiplications, fused multiply–adds and bit
//! operations. A multiply–add is fused where the build targets x86-64 processors with AVX2 and FMA
//! (`-C target-cpu=native` on most since 2013), and in the instances of generated code that
//! [`dispatch`](crate::__private::dispatch) runs on such processors: one rounding instead of two,
//! and a shorter chain of dependent operations, which matters because every generated function
//! waits for its sines before anything else. Elsewhere it is a multiplication and an addition. The
//! SIMD lanes run the same operations in the same order as the scalar kernel, so every lane gives
//! the scalar kernel's bits (fused or not), and the unfused kernel gives the same bits on every
//! platform.

use crate::same_type::as_same;

use nalgebra::{ComplexField, RealField};

use crate::cpu::{BUILD_FMA, detected_avx2_fma};

mod kernel;
#[cfg(test)]
mod tests;
#[cfg(target_arch = "x86_64")]
mod x86;

/// Beyond this magnitude the fast path is not used (the three-part reduction is exact for
/// quotients below 2²⁰, far above this).
pub const FAST_PATH_LIMIT: f64 = 1.0e5;

/// The sine and cosine of each angle, `[(sin a, cos a), …]`, in the order given.
///
/// For `f64` this is the vectorisable kernel described in the [module documentation](self);
/// for any other scalar it is `a.sin_cos()` for each angle.
///
/// ```
/// let [(s, c), (s2, c2)] = dh_runtime::trig::sin_cos([0.5_f64, -3.0]);
/// assert!((s - 0.5_f64.sin()).abs() < 1e-16 && (c - 0.5_f64.cos()).abs() < 1e-16);
/// assert!((s2 - (-3.0_f64).sin()).abs() < 1e-16 && (c2 - (-3.0_f64).cos()).abs() < 1e-16);
/// ```
#[inline(always)]
pub fn sin_cos<T: RealField + Copy, const K: usize>(angles: [T; K]) -> [(T, T); K] {
    sin_cos_with::<T, K, BUILD_FMA>(angles)
}

/// [`sin_cos`] for `f64`: the kernel when every angle is within [`FAST_PATH_LIMIT`], otherwise
/// [`ComplexField::sin_cos`] for each.
#[cfg(test)]
#[inline(always)]
pub(crate) fn sin_cos_f64<const K: usize>(angles: [f64; K]) -> [(f64, f64); K] {
    sin_cos_f64_with::<K, BUILD_FMA>(angles)
}

/// [`sin_cos`], with fused multiply–adds in the kernel where `F` and the processor has AVX2 and
/// FMA: known at build time, or detected at run time with `std`. Asked to fuse on a processor
/// without them (which [`dispatch`](crate::__private::dispatch) never does: only code that makes
/// `Value<f64, true>` itself can), it runs the unfused kernel out of line. So the instance that
/// `dispatch` runs carries one kernel inlined, not a second for a case it never meets: inlined,
/// that second kernel made small functions much slower (`docs/performance.md`, "Run-time
/// dispatch").
#[inline(always)]
pub(crate) fn sin_cos_with<T: RealField + Copy, const K: usize, const F: bool>(
    angles: [T; K],
) -> [(T, T); K] {
    if let Some(x) = as_same::<_, [f64; K]>(&angles) {
        let out = sin_cos_f64_with::<K, F>(x);
        if let Some(out) = as_same::<_, [(T, T); K]>(&out) {
            return out;
        }
    }
    angles.map(|a| a.sin_cos())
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
        if K == 1 {
            // One angle: the scalar kernel, the same bits as a lane's. A vector with its other
            // lanes empty took more instructions (docs/performance.md, "A lone sine or
            // cosine").
            return angles.map(scalar_sin_cos::<F>);
        }
        if F {
            if BUILD_FMA || detected_avx2_fma() {
                // SAFETY: the processor has AVX2 and FMA, by the build's target or as detected.
                return unsafe { x86::avx2::sin_cos_fma(angles) };
            }
            // The call gets a copy made here. Given the array itself, the compiler kept it in
            // memory for the whole function and read the kernel's lanes back from it, one
            // vector load from scalar stores just made: a store-forwarding stall that
            // tripled the TwoLink's FK + Jacobian (docs/performance.md, "A stall in the
            // default build").
            return unfused_out_of_line(core::hint::black_box(angles));
        }
        #[cfg(target_feature = "avx2")]
        {
            // SAFETY: the crate is being built for processors with AVX2.
            unsafe { x86::avx2::sin_cos(angles) }
        }
        #[cfg(not(target_feature = "avx2"))]
        {
            unfused_sse2(angles)
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        angles.map(kernel::kernel)
    }
}

/// The sine of one angle: for `f64` the kernel's, the same bits as [`sin_cos`]'s sine of it
/// but without the cosine's sign and choice (about half the platform's time in a loop, where
/// the platform's branches on the range mispredict: docs/performance.md, "A lone sine or
/// cosine"); for any other scalar, [`ComplexField::sin`].
///
/// ```
/// let x = 2.5_f64;
/// assert_eq!(dh_runtime::trig::sin(x).to_bits(), dh_runtime::trig::sin_cos([x])[0].0.to_bits());
/// ```
#[inline(always)]
pub fn sin<T: RealField + Copy>(x: T) -> T {
    one_with::<T, BUILD_FMA>(x, false)
}

/// The cosine of one angle, as [`sin`] is the sine: the same bits as [`sin_cos`]'s cosine.
///
/// ```
/// let x = -0.75_f64;
/// assert_eq!(dh_runtime::trig::cos(x).to_bits(), dh_runtime::trig::sin_cos([x])[0].1.to_bits());
/// ```
#[inline(always)]
pub fn cos<T: RealField + Copy>(x: T) -> T {
    one_with::<T, BUILD_FMA>(x, true)
}

/// [`sin`], or [`cos`] where `cosine`, fused as [`sin_cos_with`] is where `F`.
#[inline(always)]
pub(crate) fn one_with<T: RealField + Copy, const F: bool>(x: T, cosine: bool) -> T {
    // The pair's path, one value kept: inlined, the other value's choice and sign are dead
    // code, so this is the lone computation.
    let [(s, c)] = sin_cos_with::<T, 1, F>([x]);
    if cosine { c } else { s }
}

/// `a * b + c` as a multiplication and an addition: the unfused kernel's.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn plain(a: f64, b: f64, c: f64) -> f64 {
    a * b + c
}

/// The scalar kernel's sine and cosine, fused where `F` as [`sin_cos_f64_with`]'s lanes are.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn scalar_sin_cos<const F: bool>(x: f64) -> (f64, f64) {
    if F {
        if BUILD_FMA || detected_avx2_fma() {
            // SAFETY: the processor has FMA, by the build's target or as detected.
            return unsafe { x86::scalar::sin_cos_fma(x) };
        }
        return unfused_scalar_out_of_line(x);
    }
    kernel::kernel_by(x, plain)
}

/// The unfused scalar kernel, out of line: for a call that asks to fuse on a processor
/// without FMA, which generated code never makes (as [`unfused_out_of_line`]).
#[cfg(target_arch = "x86_64")]
#[cold]
#[inline(never)]
fn unfused_scalar_out_of_line(x: f64) -> (f64, f64) {
    kernel::kernel_by(x, plain)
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
    unsafe { x86::sse2::sin_cos_from::<K, false>(&angles, 0, &mut out) };
    out
}
