//! The processor policy of generated code, in one place: whether the build's own code fuses
//! multiply–adds ([`FUSED`]), whether it targets AVX2 and FMA ([`BUILD_FMA`]), and whether a
//! call runs the instance compiled for those instructions instead ([`dispatch`]).
//!
//! What each choice is worth, measured, is in `docs/performance.md` ("Fused multiply–add" and
//! "Run-time dispatch").

/// Whether products are fused into additions, for `f64` and `f32`, in code compiled for this
/// build's target: the default of [`Value`](crate::__private::Value)'s `F`. (The instances
/// [`dispatch`] picks at run time fuse regardless.)
///
/// It depends on the target alone, never on a Cargo feature, so that no crate in a dependency
/// graph can change the bits generated code returns by switching a feature on. Without `std`
/// the multiply–add is `libm`'s, which rounds once as the instruction does.
pub const FUSED: bool = cfg!(any(target_feature = "fma", target_arch = "aarch64"));

/// Whether this build targets x86-64 processors with AVX2 and FMA: then the sine kernel runs
/// four fused lanes in the build's own code.
pub(crate) const BUILD_FMA: bool = cfg!(all(
    target_arch = "x86_64",
    target_feature = "avx2",
    target_feature = "fma"
));

/// Whether this build targets x86-64 processors with AVX-512 F and DQ: then the fused arc
/// tangent kernel runs eight lanes, inlined.
pub(crate) const BUILD_AVX512: bool = cfg!(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    target_feature = "avx512dq"
));

/// Whether the processor running this has AVX2 and FMA (always false without the `dispatch`
/// feature, which detects them through `std`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn detected_avx2_fma() -> bool {
    #[cfg(feature = "dispatch")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(feature = "dispatch"))]
    {
        false
    }
}

/// Whether the processor running this has AVX-512 F and DQ (always false without the
/// `dispatch` feature): then the fused arc tangent kernel runs eight lanes, in a call that is
/// not inlined where the build does not target them.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn detected_avx512() -> bool {
    #[cfg(feature = "dispatch")]
    {
        std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512dq")
    }
    #[cfg(not(feature = "dispatch"))]
    {
        false
    }
}

/// Whether generated code may run its variant compiled for AVX2 and FMA; see [`dispatch`].
#[cfg(all(target_arch = "x86_64", feature = "dispatch"))]
static DISPATCH: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(true);

/// Turns the run-time choice of generated code on (the default) or off. Off, every generated
/// function runs the code of the build's own target, so that its results are the same bits on
/// every processor the build runs on. It takes effect for calls that start after it.
///
/// ```
/// dh_runtime::set_dispatch(false);
/// assert!(!dh_runtime::dispatches::<f64>());
/// dh_runtime::set_dispatch(true);
/// ```
pub fn set_dispatch(on: bool) {
    #[cfg(all(target_arch = "x86_64", feature = "dispatch"))]
    DISPATCH.store(on, core::sync::atomic::Ordering::Relaxed);
    #[cfg(not(all(target_arch = "x86_64", feature = "dispatch")))]
    let _ = on;
}

/// Runs `fused` or `plain`, two instances of one generated body: `fused` compiled for AVX2 and
/// FMA, with values that fuse, where this build does not assume those instructions but the
/// processor running it has them (as most x86-64 processors since 2013 do); `plain` everywhere
/// else. So a default x86-64 build, which targets the SSE2 baseline, still runs fused
/// arithmetic and the four-lane sine kernel on such a processor.
///
/// Only for `f64` and `f32`, with the `dispatch` feature (which detects the processor's
/// features through `std`, once), on x86-64, and while [`set_dispatch`] has not turned it off.
/// The detection costs a load and a test per call; the fused instance is a call that is not
/// inlined.
#[inline(always)]
pub fn dispatch<T: 'static, R>(plain: impl FnOnce() -> R, fused: impl FnOnce() -> R) -> R {
    #[cfg(all(target_arch = "x86_64", feature = "dispatch"))]
    if dispatches::<T>() {
        // SAFETY: `dispatches` is true only where the processor has AVX2 and FMA.
        return unsafe { with_avx2_fma(fused) };
    }
    let _ = fused;
    plain()
}

/// Whether generated code runs its instance compiled for AVX2 and FMA for scalar `T`, here and
/// now: on an x86-64 processor that has them, in a build that does not already target them,
/// with the `dispatch` feature, unless [`set_dispatch`] turned it off.
#[inline(always)]
pub fn dispatches<T: 'static>() -> bool {
    #[cfg(all(target_arch = "x86_64", feature = "dispatch"))]
    {
        // A build that targets AVX2 and FMA already runs the fused instance as its own.
        !BUILD_FMA
            && crate::fused::fuses::<T, true>()
            && DISPATCH.load(core::sync::atomic::Ordering::Relaxed)
            && detected_avx2_fma()
    }
    #[cfg(not(all(target_arch = "x86_64", feature = "dispatch")))]
    {
        false
    }
}

/// `f()`, compiled for processors with AVX2 and FMA (with it the body `f` inlines).
///
/// # Safety
/// The processor must have AVX2 and FMA.
#[cfg(all(target_arch = "x86_64", feature = "dispatch"))]
#[target_feature(enable = "avx2,fma")]
unsafe fn with_avx2_fma<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fused::Value;

    /// The only test of this binary that sets the switch, so no other sees it change.
    #[test]
    fn dispatch_picks_the_fused_instance_where_the_processor_fuses() {
        #[cfg(target_arch = "x86_64")]
        let expected = cfg!(feature = "dispatch") && !BUILD_FMA && detected_avx2_fma();
        #[cfg(not(target_arch = "x86_64"))]
        let expected = false;
        assert_eq!(dispatches::<f64>(), expected);
        assert_eq!(dispatches::<f32>(), expected);
        assert!(!dispatches::<i64>());
        // (1 + 2⁻³⁰)(1 − 2⁻³⁰) − 1: −2⁻⁶⁰ with one rounding, 0 with two.
        let e = 2f64.powi(-30);
        let run = || {
            dispatch::<f64, _>(
                || (Value::<f64>(1.0 + e) * Value(1.0 - e) - Value(1.0)).get(),
                || (Value::<f64, true>(1.0 + e) * Value(1.0 - e) - Value(1.0)).get(),
            )
        };
        let fused = FUSED || expected;
        assert_eq!(run(), if fused { -(2f64.powi(-60)) } else { 0.0 });
        set_dispatch(false);
        assert!(!dispatches::<f64>());
        assert_eq!(run(), if FUSED { -(2f64.powi(-60)) } else { 0.0 });
        set_dispatch(true);
        assert_eq!(dispatches::<f64>(), expected);
    }
}
