//! Arithmetic for generated code that fuses each product into the addition that consumes it.
//!
//! Generated code is mostly sums of products, `k0 * x1 - c2 * x3 + …`. Where the target has a
//! fused multiply–add instruction (x86-64 built with the `fma` feature, e.g. `-C target-cpu=native`
//! on any recent processor, and every AArch64 processor), one instruction can do each product and
//! its addition, with one rounding instead of two, and fewer instructions (measured in
//! `docs/performance.md`, "Fused multiply–add").
//!
//! Rust never fuses `a * b + c` by itself, so generated code computes with two wrapper types:
//! [`Value`], a rounded value, and [`Product`], a product `a * b` that keeps its factors.
//! Multiplying gives a `Product`; adding a `Product` to anything gives a `Value` through one
//! fused multiply–add. The source still reads `k0 + k1 * c2`. Where nothing is fused, every
//! operation is the plain one in the order written, so the results are the same bits as ordinary
//! arithmetic on `T`. That is so on targets without the instruction and for scalars other than
//! `f64` and `f32` (dual numbers, say, whose multiply–add would be done in software).
//!
//! Whether a `Value` fuses is its parameter `F`: by default [`FUSED`](crate::cpu::FUSED), the
//! build's own choice (its target's, never a feature's). Generated code writes each function's body
//! once, generic over `F`, and calls it through [`dispatch`](crate::cpu::dispatch): where the build
//! does not assume FMA (a default x86-64 build targets the SSE2 baseline) but the processor running
//! it has AVX2 and FMA, the body runs as an instance with `F = true` compiled for those
//! instructions, fused arithmetic and the four-lane sine kernel included, what
//! `-C target-cpu=native` gives (measured in `docs/performance.md`).
//! [`set_dispatch`](crate::set_dispatch) turns the choice off, for results that are the same bits
//! on every processor.
//!
//! ```
//! use dh_runtime::__private::Value;
//! let (a, b, c) = (Value::<f64>(0.5), Value(3.0), Value(-1.0));
//! let r = (c + a * b).get();
//! assert_eq!(r, 0.5);
//! ```

use core::any::TypeId;
use core::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::RealField;

use crate::cpu::FUSED;

/// How far below zero [`Value::clamped`] takes a square as zero, in machine epsilons of the
/// scalar times the square's scale: a few hundred roundings of a sum of squares, 2⁻⁴³ of the
/// scale in `f64` (so a target out of a Puma's or a UR5's reach by about 10⁻¹⁴ m counts as
/// reached) and 2⁻¹⁴ in `f32`.
pub const CLAMP_TOLERANCE: f64 = 512.0;

/// A rounded value in generated arithmetic, fused into additions where `F` (by default, where
/// [`FUSED`](crate::cpu::FUSED)) for `f64` and `f32`.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Value<T, const F: bool = FUSED>(pub T);

/// The product `a * b` of two values. Added to anything it becomes one fused multiply–add where `F`
/// (by default, where [`FUSED`](crate::cpu::FUSED)); used any other way it is the rounded product.
///
/// The rounded product is computed where the product is written (and dropped by the compiler
/// where a fused addition makes it unused), so unfused code runs the same operations in the
/// same order as plain arithmetic.
#[derive(Clone, Copy, Debug)]
pub struct Product<T, const F: bool = FUSED> {
    a: T,
    b: T,
    ab: T,
}

#[inline(always)]
pub(crate) fn fuses<T: 'static, const F: bool>() -> bool {
    F && (TypeId::of::<T>() == TypeId::of::<f64>() || TypeId::of::<T>() == TypeId::of::<f32>())
}

// The four ways a product meets an addition, with the decision to fuse as a parameter so that
// both branches are tested on any machine. Unfused, each is the plain expression with its
// operands in the order written: two-operand SSE code is scheduled by that order, and the
// bits are the same as plain arithmetic's.
#[inline(always)]
fn product_plus<T: RealField + Copy, const F: bool>(fuse: bool, p: Product<T, F>, c: T) -> T {
    if fuse { p.a.mul_add(p.b, c) } else { p.ab + c }
}

#[inline(always)]
fn product_minus<T: RealField + Copy, const F: bool>(fuse: bool, p: Product<T, F>, c: T) -> T {
    if fuse { p.a.mul_add(p.b, -c) } else { p.ab - c }
}

#[inline(always)]
fn plus_product<T: RealField + Copy, const F: bool>(fuse: bool, c: T, p: Product<T, F>) -> T {
    if fuse { p.a.mul_add(p.b, c) } else { c + p.ab }
}

#[inline(always)]
fn minus_product<T: RealField + Copy, const F: bool>(fuse: bool, c: T, p: Product<T, F>) -> T {
    if fuse {
        (-p.a).mul_add(p.b, c)
    } else {
        c - p.ab
    }
}

/// `T`'s machine epsilon. A number for `f64` and `f32`, where `default_epsilon` would be a
/// call that is not inlined across crates without link-time optimisation, in the middle of
/// generated code (it doubled a closed form's time so).
#[inline(always)]
fn epsilon<T: RealField + Copy>() -> T {
    if TypeId::of::<T>() == TypeId::of::<f64>() {
        nalgebra::convert(f64::EPSILON)
    } else if TypeId::of::<T>() == TypeId::of::<f32>() {
        nalgebra::convert(f64::from(f32::EPSILON))
    } else {
        T::default_epsilon()
    }
}

impl<T: RealField + Copy, const F: bool> Value<T, F> {
    /// The wrapped value.
    #[inline(always)]
    pub fn get(self) -> T {
        self.0
    }

    /// Itself, as [`Product::value`] is the rounded product: either can stand where a
    /// `Value` is required.
    #[inline(always)]
    pub fn value(self) -> Value<T, F> {
        self
    }

    /// A constant, converted from `f64` as `nalgebra::convert` does.
    #[inline(always)]
    pub fn constant(x: f64) -> Self {
        Value(nalgebra::convert(x))
    }

    /// A constant of the scalar's precision: `x` times `(ε_T / ε_f64)^power`, `T`'s machine
    /// epsilon over `f64`'s (`2²⁹` for `f32`, 1 for `f64` and any other scalar), so that a
    /// number set against `f64`'s rounding (a lean that must outweigh it, a threshold just
    /// above it) keeps its place against `T`'s. For `f64` it is `x` exactly.
    #[inline(always)]
    pub fn rounding_constant(x: f64, power: i32) -> Self {
        let ratio = if TypeId::of::<T>() == TypeId::of::<f32>() {
            f64::from(f32::EPSILON) / f64::EPSILON
        } else {
            1.0
        };
        // A power of two each step, so exact; `powi` is not in `core`.
        let mut scaled = x;
        for _ in 0..power.unsigned_abs() {
            scaled = if power > 0 {
                scaled * ratio
            } else {
                scaled / ratio
            };
        }
        Value(nalgebra::convert(scaled))
    }

    /// The sign: 1 above zero, -1 below, 0 at zero (`signum` gives 1 there), NaN for NaN.
    /// The direction of Coulomb friction.
    #[inline(always)]
    pub fn sign(self) -> Self {
        let (zero, one) = (T::zero(), T::one());
        // Selects rather than nested branches, which the compiler kept as branches in SSE2
        // and AVX2 code (a closed form's test for an exact singularity cost it 12% so):
        // these it blends. A zero (of either sign) and a NaN are their own sign.
        let above = if self.0 > zero { one } else { zero };
        let below = if self.0 < zero { one } else { zero };
        #[allow(clippy::eq_op)]
        let own = self.0 == zero || self.0 != self.0;
        Value(if own { self.0 } else { above - below })
    }

    /// A square that rounding may have put just below zero, clamped: itself where it is not
    /// below zero, zero where it is below by no more than [`CLAMP_TOLERANCE`] times `T`'s
    /// machine epsilon times `scale` (the size of the numbers it was computed from, squared),
    /// NaN where it is further below, or where it or `scale` is NaN.
    ///
    /// A closed form's elbow or shoulder has two solutions that meet where this square is zero
    /// (the arm stretched straight, folded, or the wrist centre where the shoulders meet), and
    /// a reachable target must not lose them to rounding; a target further out has none. Two
    /// comparisons and two selects, no branch, where building it from [`Value::sign`] took two
    /// signs, a product, a sum and a second square root on the solutions' critical path.
    #[inline(always)]
    pub fn clamped(self, scale: impl Into<Value<T, F>>) -> Self {
        let zero = T::zero();
        let tolerance = epsilon::<T>() * nalgebra::convert::<f64, T>(CLAMP_TOLERANCE);
        let slack = self.0 + tolerance * scale.into().0;
        // NaN < 0 is false, so a NaN square stays NaN; a NaN slack fails the second test.
        let at_least_zero = if self.0 < zero { zero } else { self.0 };
        let nan = nalgebra::convert::<f64, T>(f64::NAN);
        Value(if slack >= zero { at_least_zero } else { nan })
    }

    /// The square root.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Value(self.0.sqrt())
    }

    /// The sine: for `f64` the kernel's ([`crate::trig::sin`]), fused where `F` and the
    /// processor has FMA.
    #[inline(always)]
    pub fn sin(self) -> Self {
        Value(crate::trig::one_with::<T, F>(self.0, false))
    }

    /// The cosine: for `f64` the kernel's ([`crate::trig::cos`]), fused where `F` and the
    /// processor has FMA.
    #[inline(always)]
    pub fn cos(self) -> Self {
        Value(crate::trig::one_with::<T, F>(self.0, true))
    }

    /// The sine and the cosine, as [`sin_cos`] gives them for one angle.
    #[inline(always)]
    pub fn sin_cos(self) -> (Self, Self) {
        let [sc] = sin_cos([self]);
        sc
    }

    /// The angle of the point `(x, self)`, in `(-π, π]`.
    #[inline(always)]
    pub fn atan2(self, x: impl Into<Value<T, F>>) -> Self {
        Value(self.0.atan2(x.into().0))
    }

    /// The angle turned by half a turn, in `(-π, π]` for an angle in it: `self - π` where
    /// the sign is positive, `self + π` where negative. For `self = atan2(y, x)` it is
    /// `atan2(-y, -x)`, signed zeros included, within an ulp.
    ///
    /// Without a branch (the sign is copied), which a closed form's random targets would
    /// mispredict half the time.
    #[inline(always)]
    pub fn half_turn(self) -> Self {
        Value(self.0 - T::pi().copysign(self.0))
    }
}

impl<T: RealField + Copy, const F: bool> Product<T, F> {
    /// The product, rounded.
    #[inline(always)]
    pub fn get(self) -> T {
        self.ab
    }

    /// The rounded product as a [`Value`].
    #[inline(always)]
    pub fn value(self) -> Value<T, F> {
        Value(self.ab)
    }

    /// The square root of the product.
    #[inline(always)]
    pub fn sqrt(self) -> Value<T, F> {
        self.value().sqrt()
    }

    /// The sign of the product (see [`Value::sign`]).
    #[inline(always)]
    pub fn sign(self) -> Value<T, F> {
        self.value().sign()
    }

    /// The product clamped as a square (see [`Value::clamped`]).
    #[inline(always)]
    pub fn clamped(self, scale: impl Into<Value<T, F>>) -> Value<T, F> {
        self.value().clamped(scale)
    }

    /// The sine of the product.
    #[inline(always)]
    pub fn sin(self) -> Value<T, F> {
        self.value().sin()
    }

    /// The cosine of the product.
    #[inline(always)]
    pub fn cos(self) -> Value<T, F> {
        self.value().cos()
    }

    /// The sine and the cosine of the product.
    #[inline(always)]
    pub fn sin_cos(self) -> (Value<T, F>, Value<T, F>) {
        self.value().sin_cos()
    }

    /// The angle of the point `(x, self)`, in `(-π, π]`.
    #[inline(always)]
    pub fn atan2(self, x: impl Into<Value<T, F>>) -> Value<T, F> {
        self.value().atan2(x)
    }
}

impl<T: RealField + Copy, const F: bool> From<Product<T, F>> for Value<T, F> {
    #[inline(always)]
    fn from(p: Product<T, F>) -> Self {
        p.value()
    }
}

/// The sine and cosine of each angle, by [`crate::trig::sin_cos`]; its kernel with fused
/// multiply–adds where `F` and the processor has AVX2 and FMA.
#[inline(always)]
pub fn sin_cos<T: RealField + Copy, const K: usize, const F: bool>(
    angles: [Value<T, F>; K],
) -> [(Value<T, F>, Value<T, F>); K] {
    crate::trig::sin_cos_with::<T, K, F>(angles.map(Value::get)).map(|(s, c)| (Value(s), Value(c)))
}

/// `atan2(ys[k], xs[k])` for each `k`, by [`crate::arc_tangent::atan2`]; its kernel with fused
/// multiply–adds where `F` and the processor has AVX2 and FMA.
#[inline(always)]
pub fn atan2<T: RealField + Copy, const K: usize, const F: bool>(
    ys: [Value<T, F>; K],
    xs: [Value<T, F>; K],
) -> [Value<T, F>; K] {
    crate::arc_tangent::atan2_with::<T, K, F>(ys.map(Value::get), xs.map(Value::get)).map(Value)
}

#[inline(always)]
fn product<T: RealField + Copy, const F: bool>(a: T, b: T) -> Product<T, F> {
    Product { a, b, ab: a * b }
}

impl<T: RealField + Copy, const F: bool> Neg for Value<T, F> {
    type Output = Value<T, F>;
    #[inline(always)]
    fn neg(self) -> Value<T, F> {
        Value(-self.0)
    }
}

impl<T: RealField + Copy, const F: bool> Neg for Product<T, F> {
    type Output = Product<T, F>;
    #[inline(always)]
    fn neg(self) -> Product<T, F> {
        Product {
            a: -self.a,
            b: self.b,
            ab: -self.ab,
        }
    }
}

/// `impl Op<R> for L`, its body an expression of the operands `l` and `r`.
macro_rules! binary {
    ($op:ident, $method:ident, $left:ident, $right:ident => $out:ident, |$l:ident, $r:ident| $body:expr) => {
        impl<T: RealField + Copy, const F: bool> $op<$right<T, F>> for $left<T, F> {
            type Output = $out<T, F>;
            #[inline(always)]
            fn $method(self, r: $right<T, F>) -> $out<T, F> {
                let ($l, $r) = (self, r);
                $body
            }
        }
    };
}

/// [`binary!`] for the four pairings of `Value` and `Product`, with one body: where an
/// operation does not fuse, each operand is its rounded value (`get`).
macro_rules! every_pairing {
    ($op:ident, $method:ident => $out:ident, |$l:ident, $r:ident| $body:expr) => {
        binary!($op, $method, Value, Value => $out, |$l, $r| $body);
        binary!($op, $method, Product, Value => $out, |$l, $r| $body);
        binary!($op, $method, Value, Product => $out, |$l, $r| $body);
        binary!($op, $method, Product, Product => $out, |$l, $r| $body);
    };
}

// Additions: a product on either side is fused into it.
binary!(Add, add, Value, Value => Value, |l, r| Value(l.0 + r.0));
binary!(Sub, sub, Value, Value => Value, |l, r| Value(l.0 - r.0));
binary!(Add, add, Product, Value => Value, |l, r| Value(product_plus(fuses::<T, F>(), l, r.0)));
binary!(Sub, sub, Product, Value => Value, |l, r| Value(product_minus(fuses::<T, F>(), l, r.0)));
binary!(Add, add, Value, Product => Value, |l, r| Value(plus_product(fuses::<T, F>(), l.0, r)));
binary!(Sub, sub, Value, Product => Value, |l, r| Value(minus_product(fuses::<T, F>(), l.0, r)));
// Of two products the left one, written first, is rounded and the right one fused into the
// sum: generated sums list their terms earliest-ready first, so the left one can be rounded
// early.
binary!(Add, add, Product, Product => Value, |l, r| l.value() + r);
binary!(Sub, sub, Product, Product => Value, |l, r| l.value() - r);

// A product of anything is a product of the rounded operands; a quotient is rounded.
every_pairing!(Mul, mul => Product, |l, r| product(l.get(), r.get()));
every_pairing!(Div, div => Value, |l, r| Value(l.get() / r.get()));

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec::Vec;

    fn numbers() -> impl Iterator<Item = f64> {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        core::iter::repeat_with(move || (crate::testing::uniform(&mut x) - 0.5) * 8.0)
    }

    fn same(x: f64, y: f64) -> bool {
        x.to_bits() == y.to_bits()
    }

    /// The sign is 1 above zero and −1 below (infinities included), a zero's own (either sign)
    /// at zero and NaN for NaN, for `f64` and `f32`, as Coulomb friction and a closed form's
    /// test for an exact singularity read it.
    #[test]
    fn the_sign_is_one_minus_one_or_the_numbers_own() {
        let cases = [
            (2.5f64, 1.0f64),
            (1e-310, 1.0),
            (f64::INFINITY, 1.0),
            (-3.0, -1.0),
            (-1e-310, -1.0),
            (f64::NEG_INFINITY, -1.0),
            (0.0, 0.0),
            (-0.0, -0.0),
        ];
        for (x, want) in cases {
            assert!(same(Value::<f64>(x).sign().0, want), "sign({x:e})");
            // ±1e-310 is a zero of its sign in f32.
            let (x, want) = (x as f32, want as f32);
            let want = if x == 0.0 { x } else { want };
            assert_eq!(
                Value::<f32>(x).sign().0.to_bits(),
                want.to_bits(),
                "sign({x:e}), f32"
            );
        }
        assert!(Value::<f64>(f64::NAN).sign().0.is_nan());
        assert!(Value::<f32>(f32::NAN).sign().0.is_nan());
    }

    /// A clamped square keeps itself at or above zero, is zero within its tolerance below
    /// (2⁻⁴³ of the scale in `f64`, 2⁻¹⁴ in `f32`) and NaN beyond it or for NaN, in both
    /// scalars and both kinds of arithmetic.
    #[test]
    fn a_clamped_square_is_itself_zero_or_nan() {
        fn check<T: RealField + Copy, const F: bool>(bound: f64) {
            let clamp = |x: f64, scale: f64| -> f64 {
                let got =
                    Value::<T, F>(nalgebra::convert(x)).clamped(Value(nalgebra::convert(scale)));
                nalgebra::try_convert(got.0).unwrap_or(f64::NAN)
            };
            let scale = 4.0;
            for x in [0.0, 2f64.powi(-100), 0.25, 3.0, f64::INFINITY] {
                assert_eq!(clamp(x, scale), x, "{x:e} stays");
            }
            let within = -bound * scale;
            // (−0 stays −0, whose root is −0.)
            for x in [-0.0, within / 1024.0, within / 2.0, within] {
                assert_eq!(clamp(x, scale), 0.0, "{x:e} is zero");
            }
            for x in [
                within * 1.01,
                within * 4.0,
                -1.0,
                f64::NEG_INFINITY,
                f64::NAN,
            ] {
                assert!(clamp(x, scale).is_nan(), "{x:e} is out of reach");
            }
            assert!(clamp(0.5, f64::NAN).is_nan(), "a NaN scale");
        }
        let bound = CLAMP_TOLERANCE * f64::EPSILON;
        assert_eq!(bound, 2f64.powi(-43));
        check::<f64, false>(bound);
        check::<f64, true>(bound);
        let bound = CLAMP_TOLERANCE * f64::from(f32::EPSILON);
        assert_eq!(bound, 2f64.powi(-14));
        check::<f32, false>(bound);
        check::<f32, true>(bound);
    }

    /// A constant of the scalar's precision is `x ε_T^p / ε_f64^p`: the number itself in
    /// `f64`, in `f32` that times `2^(29 p)`, which is a power of two (each digit kept), and
    /// the same against `f32`'s epsilon as the `f64` number against `f64`'s.
    #[test]
    fn a_rounding_constant_keeps_its_place_against_the_scalars_epsilon() {
        for (x, p) in [(1e-28, 2), (300.0 * f64::EPSILON, 1), (0.75, 0), (5e-3, -1)] {
            assert_eq!(Value::<f64>::rounding_constant(x, p).0, x);
            let f32_value = f64::from(Value::<f32>::rounding_constant(x, p).0);
            let want = x * 2f64.powi(29 * p);
            assert!((f32_value - want).abs() <= want * 1e-7, "{x:e}, {p}");
            let ratio = |v: f64, eps: f64| v / eps.powi(p);
            let (a, b) = (
                ratio(x, f64::EPSILON),
                ratio(f32_value, f64::from(f32::EPSILON)),
            );
            assert!(
                (a - b).abs() <= a.abs() * 1e-7,
                "{x:e}, {p}: {a:e} against {b:e}"
            );
        }
    }

    /// The half turn of `atan2(y, x)` is `atan2(-y, -x)` to an ulp of π in every quadrant and on
    /// every axis, signed zeros included (`+0` turns to `-π`, `-0` to `π`), for `f64` and
    /// `f32`.
    #[test]
    fn a_half_turn_is_the_arc_tangent_of_the_negated_pair() {
        let values = [
            0.0f64, -0.0, 1.0, -1.0, 0.3, -2.5, 1e-300, -7e150, 3.0, -1e-3,
        ];
        for &y in &values {
            for &x in &values {
                let got = Value::<f64, false>(y.atan2(x)).half_turn().get();
                let want = (-y).atan2(-x);
                // An ulp of π at most: an angle that rounded to π turns to 0, whatever the
                // sign of what it lost.
                let ulp = f64::EPSILON * want.abs().max(core::f64::consts::PI);
                assert!(
                    (got - want).abs() <= ulp,
                    "({y:e}, {x:e}): {got:e}, not {want:e}"
                );
                assert!(want.abs() <= ulp || got.is_sign_negative() == want.is_sign_negative());
                let (y, x) = (y as f32, x as f32);
                let got = Value::<f32, false>(y.atan2(x)).half_turn().get();
                let want = (-y).atan2(-x);
                let ulp = f32::EPSILON * want.abs().max(core::f32::consts::PI);
                assert!(
                    (got - want).abs() <= ulp,
                    "({y:e}, {x:e}): {got:e}, not {want:e}"
                );
            }
        }
        assert_eq!(
            Value::<f64, false>(0.0).half_turn().get(),
            -core::f64::consts::PI
        );
        assert_eq!(
            Value::<f64, false>(-0.0).half_turn().get(),
            core::f64::consts::PI
        );
        assert!(Value::<f64, false>(f64::NAN).half_turn().get().is_nan());
    }

    #[test]
    fn unfused_rules_are_plain_arithmetic_bit_for_bit() {
        let v: Vec<f64> = numbers().take(3 * 4000).collect();
        for w in v.chunks(3) {
            let (a, b, c) = (w[0], w[1], w[2]);
            let p = product::<f64, FUSED>(a, b);
            assert!(same(product_plus(false, p, c), a * b + c));
            assert!(same(product_minus(false, p, c), a * b - c));
            assert!(same(plus_product(false, c, p), c + a * b));
            assert!(same(minus_product(false, c, p), c - a * b));
            assert!(same(product_plus(false, -p, c), -a * b + c));
        }
    }

    #[test]
    fn fused_rules_round_once() {
        let v: Vec<f64> = numbers().take(3 * 4000).collect();
        for w in v.chunks(3) {
            let (a, b, c) = (w[0], w[1], w[2]);
            let p = product::<f64, FUSED>(a, b);
            assert!(same(product_plus(true, p, c), a.mul_add(b, c)));
            assert!(same(product_minus(true, p, c), a.mul_add(b, -c)));
            assert!(same(plus_product(true, c, p), a.mul_add(b, c)));
            assert!(same(minus_product(true, c, p), (-a).mul_add(b, c)));
            assert!(same(product_plus(true, -p, c), (-a).mul_add(b, c)));
        }
        // (1 + 2⁻³⁰)(1 − 2⁻³⁰) − 1 = −2⁻⁶⁰ exactly; rounding the product first gives 0.
        let e = 2f64.powi(-30);
        let p = product::<f64, FUSED>(1.0 + e, 1.0 - e);
        let tiny = 2f64.powi(-60);
        assert_eq!(product_minus(true, p, 1.0), -tiny);
        assert_eq!(product_plus(true, p, -1.0), -tiny);
        assert_eq!(plus_product(true, -1.0, p), -tiny);
        assert_eq!(minus_product(true, 1.0, p), tiny);
        assert_eq!(product_minus(false, p, 1.0), 0.0);
    }

    /// The operators apply the rules with this build's choice, for every pairing of operands.
    #[test]
    fn operators_follow_the_rules() {
        let f = fuses::<f64, FUSED>();
        assert_eq!(f, FUSED);
        let v: Vec<f64> = numbers().take(4 * 2000).collect();
        for w in v.chunks(4) {
            let (a, b, c, d) = (
                Value::<f64>(w[0]),
                Value::<f64>(w[1]),
                Value::<f64>(w[2]),
                Value::<f64>(w[3]),
            );
            let (pab, pcd) = (
                product::<f64, FUSED>(w[0], w[1]),
                product::<f64, FUSED>(w[2], w[3]),
            );
            assert!(same((a * b + c).get(), product_plus(f, pab, w[2])));
            assert!(same((c + a * b).get(), plus_product(f, w[2], pab)));
            assert!(same((a * b - c).get(), product_minus(f, pab, w[2])));
            assert!(same((c - a * b).get(), minus_product(f, w[2], pab)));
            assert!(same(
                (a * b + c * d).get(),
                product_plus(f, pcd, w[0] * w[1])
            ));
            assert!(same(
                (a * b - c * d).get(),
                minus_product(f, w[0] * w[1], pcd)
            ));
            assert!(same((-(a * b) + c).get(), product_plus(f, -pab, w[2])));
            assert!(same((a * b * c).get(), w[0] * w[1] * w[2]));
            assert!(same((a * (b * c)).get(), w[0] * (w[1] * w[2])));
            assert!(same((a * b * (c * d)).get(), w[0] * w[1] * (w[2] * w[3])));
            assert!(same((a * b / c).get(), w[0] * w[1] / w[2]));
            assert!(same((a / (b * c)).get(), w[0] / (w[1] * w[2])));
            assert!(same((a * b / (c * d)).get(), w[0] * w[1] / (w[2] * w[3])));
            assert!(same((a / b).get(), w[0] / w[1]));
            assert!(same((a + b - c).get(), w[0] + w[1] - w[2]));
            assert!(same((-a).get(), -w[0]));
            assert!(same((a * b).sqrt().get(), (w[0] * w[1]).sqrt()));
            assert!(same(Value::from(a * b).get(), w[0] * w[1]));
            assert!(same((a * b).value().get(), w[0] * w[1]) && same(a.value().get(), w[0]));
        }
    }

    /// `f32` is fused exactly when `f64` is. The choice is by type, so no other scalar (dual
    /// numbers, say) is: theirs would be a software fused multiply–add, or none.
    #[test]
    fn f32_is_fused_as_f64_is() {
        assert_eq!(fuses::<f32, FUSED>(), FUSED);
        let e = 2f32.powi(-13);
        let (a, b, c) = (
            Value::<f32>(1.0 + e),
            Value::<f32>(1.0 - e),
            Value::<f32>(-1.0),
        );
        let expected = if FUSED { -e * e } else { 0.0 };
        assert_eq!((a * b + c).get(), expected);
    }

    #[test]
    fn sines_and_cosines_match_the_trig_module() {
        let angles = [0.3, -1.2, 2.5];
        let wrapped = sin_cos(angles.map(Value::<f64>));
        let plain = crate::trig::sin_cos(angles);
        for (w, p) in wrapped.iter().zip(&plain) {
            assert!(same(w.0.get(), p.0) && same(w.1.get(), p.1));
        }
        // One angle's methods give the batch's bits, fused or not, where the batch's kernel
        // (not the platform's functions) computes them.
        let x = -19.998_519_200_000_004_f64;
        let [(s3, c3), _, _] = crate::trig::sin_cos_with::<f64, 3, false>([x, 0.1, 0.2]);
        assert_ne!(
            s3.to_bits(),
            x.sin().to_bits(),
            "the kernel and the platform differ here"
        );
        let (s, c) = Value::<f64, false>(x).sin_cos();
        assert!(same(s.get(), s3) && same(c.get(), c3));
        assert!(same(Value::<f64, false>(x).sin().get(), s3));
        assert!(same(Value::<f64, false>(x).cos().get(), c3));
        let [(s3, c3), _, _] = crate::trig::sin_cos_with::<f64, 3, true>([1.5, 0.1, 0.2]);
        let p = Value::<f64, true>(0.5_f64) * Value::<f64, true>(3.0);
        assert!(same(p.sin().get(), s3) && same(p.cos().get(), c3));
        assert_eq!(Value::<f32>(0.7).sin().get(), 0.7_f32.sin());
        assert!(same(Value::<f64>::constant(9.81).get(), 9.81));
    }
}
