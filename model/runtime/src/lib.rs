//! What **dhrobot**'s generated code calls at run time, and nothing else: the batched sine and
//! cosine kernel ([`trig`]), the batched arc tangent ([`arc_tangent`]), square roots and
//! quotients two lanes at a time, arithmetic that fuses each product into the addition that
//! takes it, and the choice of the instance compiled for AVX2 and FMA ([`set_dispatch`]).
//!
//! `no_std`, and the only crate of the workspace with `unsafe` code (SIMD intrinsics and a
//! function compiled for AVX2 and FMA). Generated code reaches it through
//! `dh_model::__private`, as serde's generated code reaches `serde::__private`: those items
//! may change in any release. The documented switches are [`set_dispatch`] and
//! [`dispatches`], re-exported by `dh_model`.
//!
//! Features: `dispatch` (default) detects AVX2 and FMA at run time, through `std`. The bits
//! generated code returns depend on the build's target, on whether dispatch runs, and on nothing
//! else: no other feature changes them.

#![no_std]

#[cfg(any(test, feature = "dispatch"))]
extern crate std;

pub mod arc_tangent;
mod cpu;
mod divider;
mod fused;
#[cfg(target_arch = "x86_64")]
mod lanes;
mod same_type;
#[cfg(test)]
mod testing;
pub mod trig;

pub use cpu::{dispatches, set_dispatch};

/// What generated code names: not part of the documented API, free to change.
#[doc(hidden)]
pub mod __private {
    pub use crate::cpu::{FUSED, dispatch};
    pub use crate::divider::{div, sqrt};
    pub use crate::fused::{CLAMP_TOLERANCE, Product, Value, atan2, sin_cos};
}
