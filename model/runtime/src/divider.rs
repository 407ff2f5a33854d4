//! Square roots and quotients that generated code computes together: a closed form's that do
//! not wait on one another (dh-codegen's `emit/divider.rs` groups them).
//!
//! Both run on the processor's divider, which starts a new operation only every few cycles;
//! SSE2's two lanes go through it as one operation. The Puma 560's eight branches, whose 10
//! square roots and 5 divisions waited on it one after another, took 6–10% less time two
//! lanes at a time (docs/performance.md, "The divider two lanes at a time"). For `f64` each
//! lane is correctly rounded, as `f64::sqrt` and `/` are, so the results have the scalar
//! operations' bits; any other scalar takes its own operations, one at a time.

use nalgebra::{ComplexField, RealField};

use crate::fused::Value;
use crate::same_type::as_same;

/// `xs[k].sqrt()` for each `k`.
#[inline(always)]
pub fn sqrt<T: RealField + Copy, const K: usize, const F: bool>(
    xs: [Value<T, F>; K],
) -> [Value<T, F>; K] {
    let raw = xs.map(Value::get);
    if let Some(x) = as_same::<_, [f64; K]>(&raw) {
        let out = lanes(x, x, |a, _| ComplexField::sqrt(a), Pair::sqrt);
        if let Some(out) = as_same::<_, [T; K]>(&out) {
            return out.map(Value);
        }
    }
    raw.map(|x| Value(x.sqrt()))
}

/// `ns[k] / ds[k]` for each `k`.
#[inline(always)]
pub fn div<T: RealField + Copy, const K: usize, const F: bool>(
    ns: [Value<T, F>; K],
    ds: [Value<T, F>; K],
) -> [Value<T, F>; K] {
    let (n, d) = (ns.map(Value::get), ds.map(Value::get));
    if let (Some(a), Some(b)) = (as_same::<_, [f64; K]>(&n), as_same::<_, [f64; K]>(&d)) {
        let out = lanes(a, b, |a, b| a / b, Pair::div);
        if let Some(out) = as_same::<_, [T; K]>(&out) {
            return out.map(Value);
        }
    }
    let mut out = n;
    for (o, d) in out.iter_mut().zip(d) {
        *o /= d;
    }
    out.map(Value)
}

/// `one(a[k], b[k])` for each `k`: two lanes at a time by `two` where there is SSE2, the last
/// of an odd number alone.
#[inline(always)]
fn lanes<const K: usize>(
    a: [f64; K],
    b: [f64; K],
    one: impl Fn(f64, f64) -> f64,
    two: impl Fn(Pair, Pair) -> Pair,
) -> [f64; K] {
    let mut out = [0.0; K];
    let mut k = 0;
    while k + 1 < K {
        let r = two(Pair::load(&a, k), Pair::load(&b, k));
        r.store(&mut out, k);
        k += 2;
    }
    if k < K {
        out[k] = one(a[k], b[k]);
    }
    out
}

/// Two lanes: SSE2's on x86-64 (part of its baseline).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct Pair(core::arch::x86_64::__m128d);

/// Two lanes: two scalars.
#[cfg(not(target_arch = "x86_64"))]
#[derive(Clone, Copy)]
struct Pair([f64; 2]);

#[cfg(target_arch = "x86_64")]
impl Pair {
    #[inline(always)]
    fn load(x: &[f64], k: usize) -> Pair {
        // SAFETY: SSE2 is part of the x86-64 baseline; `k + 1 < x.len()` (the caller's loop).
        Pair(unsafe { core::arch::x86_64::_mm_loadu_pd(x[k..k + 2].as_ptr()) })
    }

    #[inline(always)]
    fn store(self, x: &mut [f64], k: usize) {
        // SAFETY: as `load`.
        unsafe { core::arch::x86_64::_mm_storeu_pd(x[k..k + 2].as_mut_ptr(), self.0) }
    }

    #[inline(always)]
    fn sqrt(self, _: Pair) -> Pair {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        Pair(unsafe { core::arch::x86_64::_mm_sqrt_pd(self.0) })
    }

    #[inline(always)]
    fn div(self, d: Pair) -> Pair {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        Pair(unsafe { core::arch::x86_64::_mm_div_pd(self.0, d.0) })
    }
}

#[cfg(not(target_arch = "x86_64"))]
impl Pair {
    #[inline(always)]
    fn load(x: &[f64], k: usize) -> Pair {
        Pair([x[k], x[k + 1]])
    }

    #[inline(always)]
    fn store(self, x: &mut [f64], k: usize) {
        x[k..k + 2].copy_from_slice(&self.0);
    }

    #[inline(always)]
    fn sqrt(self, _: Pair) -> Pair {
        Pair(self.0.map(ComplexField::sqrt))
    }

    #[inline(always)]
    fn div(self, d: Pair) -> Pair {
        Pair([self.0[0] / d.0[0], self.0[1] / d.0[1]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec::Vec;

    /// Values of every kind a square root or a quotient meets: signs, zeros, infinities,
    /// NaN, subnormals, and random magnitudes over the whole range.
    fn numbers(count: usize) -> Vec<f64> {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut out = std::vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE / 3.0,
            f64::MAX,
            2.0,
        ];
        while out.len() < count {
            let u = crate::testing::uniform(&mut x);
            let e = (crate::testing::uniform(&mut x) - 0.5) * 1400.0;
            let sign = if crate::testing::uniform(&mut x) < 0.3 {
                -1.0
            } else {
                1.0
            };
            out.push(sign * u * 2f64.powf(e));
        }
        out
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    fn check<const K: usize>(xs: &[f64], ys: &[f64]) {
        for (a, b) in xs.chunks_exact(K).zip(ys.chunks_exact(K)) {
            let x: [f64; K] = a.try_into().unwrap();
            let y: [f64; K] = b.try_into().unwrap();
            let roots = sqrt::<f64, K, true>(x.map(Value));
            let quotients = div::<f64, K, false>(x.map(Value), y.map(Value));
            for k in 0..K {
                assert!(
                    same(roots[k].0, x[k].sqrt()),
                    "sqrt({}) lane {k} of {K}",
                    x[k]
                );
                assert!(
                    same(quotients[k].0, x[k] / y[k]),
                    "{} / {} lane {k} of {K}",
                    x[k],
                    y[k]
                );
            }
        }
    }

    #[test]
    fn every_lane_has_the_scalar_operations_bits() {
        let xs = numbers(2520);
        let mut ys = numbers(2520 + 7);
        ys.drain(..7);
        check::<1>(&xs, &ys);
        check::<2>(&xs, &ys);
        check::<3>(&xs, &ys);
        check::<4>(&xs, &ys);
        check::<5>(&xs, &ys);
        check::<8>(&xs, &ys);
        check::<9>(&xs, &ys);
    }

    #[test]
    fn other_scalars_take_their_own_operations() {
        let x = [2.0f32, 9.0, -1.0];
        let r = sqrt::<f32, 3, false>(x.map(Value));
        assert_eq!(r.map(Value::get)[..2], [2f32.sqrt(), 3.0]);
        assert!(r[2].0.is_nan());
        let q = div::<f32, 3, false>(x.map(Value), [4.0f32, 3.0, 0.0].map(Value));
        assert_eq!(q.map(Value::get), [0.5, 3.0, f32::NEG_INFINITY]);
    }
}
