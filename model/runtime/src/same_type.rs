//! How the kernels, written for `f64`, serve a scalar type that generated code leaves generic.

use core::any::Any;

/// A copy of `value` as a `B`, where `A` is `B`; else `None`.
///
/// The kernels take `[f64; K]` and the generated code passes `[T; K]`: where `T` is `f64`
/// the arrays go through (the check is on types, so the compiler resolves it and the copy
/// is elided); any other scalar (`f32`, dual numbers, …) takes its own operations.
#[inline(always)]
pub(crate) fn as_same<A: 'static, B: 'static + Copy>(value: &A) -> Option<B> {
    (value as &dyn Any).downcast_ref::<B>().copied()
}
