//! Arithmetic for generated code that fuses each product into the addition that consumes it.
//!
//! Generated code is mostly sums of products, `k0 * x1 - c2 * x3 + …`. Where the target has a
//! fused multiply–add instruction (x86-64 built with the `fma` feature, e.g. `-C target-cpu=native`
//! on any recent processor, and every AArch64 processor), one instruction can do each product and
//! its addition, with one rounding instead of two. The Panda's inverse dynamics, for one, needs
//! 29% fewer floating-point instructions.
//!
//! Rust never fuses `a * b + c` by itself, so generated code computes with two wrapper types:
//! [`Value`], a rounded value, and [`Product`], a product `a * b` that keeps its factors.
//! Multiplying gives a `Product`; adding a `Product` to anything gives a `Value` through one
//! fused multiply–add. The source still reads `k0 + k1 * c2`. Where nothing is fused, every
//! operation is the plain one in the order written, so the results are the same bits as ordinary
//! arithmetic on `T`. That is so on targets without the instruction, in builds without `std`
//! (`core` has no `mul_add`, and a library's would be done in software), and for scalars other
//! than `f64` and `f32` (dual numbers, say).
//!
//! ```
//! use dh_model::fused::Value;
//! let (a, b, c) = (Value(0.5_f64), Value(3.0), Value(-1.0));
//! let r = (c + a * b).get();
//! assert_eq!(r, 0.5);
//! ```

use core::any::TypeId;
use core::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::RealField;

/// Whether products are fused into additions, for `f64` and `f32`, in this build.
pub const FUSED: bool = cfg!(all(
    feature = "std",
    any(target_feature = "fma", target_arch = "aarch64")
));

/// A rounded value in generated arithmetic.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Value<T>(pub T);

/// The product `a * b` of two values. Added to anything it becomes one fused multiply–add
/// where [`FUSED`]; used any other way it is the rounded product.
///
/// The rounded product is computed where the product is written (and dropped by the compiler
/// where a fused addition makes it unused), so unfused code runs the same operations in the
/// same order as plain arithmetic.
#[derive(Clone, Copy, Debug)]
pub struct Product<T> {
    a: T,
    b: T,
    ab: T,
}

#[inline(always)]
fn fuses<T: 'static>() -> bool {
    FUSED && (TypeId::of::<T>() == TypeId::of::<f64>() || TypeId::of::<T>() == TypeId::of::<f32>())
}

// The four ways a product meets an addition, with the decision to fuse as a parameter so that
// both branches are tested on any machine. Unfused, each is the plain expression with its
// operands in the order written: two-operand SSE code is scheduled by that order, and the
// bits are the same as plain arithmetic's.
#[inline(always)]
fn product_plus<T: RealField + Copy>(fuse: bool, p: Product<T>, c: T) -> T {
    if fuse { p.a.mul_add(p.b, c) } else { p.ab + c }
}

#[inline(always)]
fn product_minus<T: RealField + Copy>(fuse: bool, p: Product<T>, c: T) -> T {
    if fuse { p.a.mul_add(p.b, -c) } else { p.ab - c }
}

#[inline(always)]
fn plus_product<T: RealField + Copy>(fuse: bool, c: T, p: Product<T>) -> T {
    if fuse { p.a.mul_add(p.b, c) } else { c + p.ab }
}

#[inline(always)]
fn minus_product<T: RealField + Copy>(fuse: bool, c: T, p: Product<T>) -> T {
    if fuse {
        (-p.a).mul_add(p.b, c)
    } else {
        c - p.ab
    }
}

impl<T: RealField + Copy> Value<T> {
    /// The wrapped value.
    #[inline(always)]
    pub fn get(self) -> T {
        self.0
    }

    /// Itself, as [`Product::value`] is the rounded product: either can stand where a
    /// `Value` is required.
    #[inline(always)]
    pub fn value(self) -> Value<T> {
        self
    }

    /// A constant, converted from `f64` as `nalgebra::convert` does.
    #[inline(always)]
    pub fn constant(x: f64) -> Self {
        Value(nalgebra::convert(x))
    }

    /// The square root.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Value(self.0.sqrt())
    }

    /// The sine.
    #[inline(always)]
    pub fn sin(self) -> Self {
        Value(self.0.sin())
    }

    /// The cosine.
    #[inline(always)]
    pub fn cos(self) -> Self {
        Value(self.0.cos())
    }

    /// The sine and the cosine.
    #[inline(always)]
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.0.sin_cos();
        (Value(s), Value(c))
    }
}

impl<T: RealField + Copy> Product<T> {
    /// The product, rounded.
    #[inline(always)]
    pub fn get(self) -> T {
        self.ab
    }

    /// The rounded product as a [`Value`].
    #[inline(always)]
    pub fn value(self) -> Value<T> {
        Value(self.ab)
    }

    /// The square root of the product.
    #[inline(always)]
    pub fn sqrt(self) -> Value<T> {
        self.value().sqrt()
    }

    /// The sine of the product.
    #[inline(always)]
    pub fn sin(self) -> Value<T> {
        self.value().sin()
    }

    /// The cosine of the product.
    #[inline(always)]
    pub fn cos(self) -> Value<T> {
        self.value().cos()
    }

    /// The sine and the cosine of the product.
    #[inline(always)]
    pub fn sin_cos(self) -> (Value<T>, Value<T>) {
        self.value().sin_cos()
    }
}

impl<T: RealField + Copy> From<Product<T>> for Value<T> {
    #[inline(always)]
    fn from(p: Product<T>) -> Self {
        p.value()
    }
}

/// The sine and cosine of each angle, by [`crate::trig::sin_cos`].
#[inline(always)]
pub fn sin_cos<T: RealField + Copy, const K: usize>(
    angles: [Value<T>; K],
) -> [(Value<T>, Value<T>); K] {
    crate::trig::sin_cos(angles.map(Value::get)).map(|(s, c)| (Value(s), Value(c)))
}

#[inline(always)]
fn product<T: RealField + Copy>(a: T, b: T) -> Product<T> {
    Product { a, b, ab: a * b }
}

impl<T: RealField + Copy> Neg for Value<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn neg(self) -> Value<T> {
        Value(-self.0)
    }
}

impl<T: RealField + Copy> Neg for Product<T> {
    type Output = Product<T>;
    #[inline(always)]
    fn neg(self) -> Product<T> {
        Product {
            a: -self.a,
            b: self.b,
            ab: -self.ab,
        }
    }
}

impl<T: RealField + Copy> Add for Value<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn add(self, r: Value<T>) -> Value<T> {
        Value(self.0 + r.0)
    }
}

impl<T: RealField + Copy> Sub for Value<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn sub(self, r: Value<T>) -> Value<T> {
        Value(self.0 - r.0)
    }
}

impl<T: RealField + Copy> Add<Value<T>> for Product<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn add(self, r: Value<T>) -> Value<T> {
        Value(product_plus(fuses::<T>(), self, r.0))
    }
}

impl<T: RealField + Copy> Sub<Value<T>> for Product<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn sub(self, r: Value<T>) -> Value<T> {
        Value(product_minus(fuses::<T>(), self, r.0))
    }
}

impl<T: RealField + Copy> Add<Product<T>> for Value<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn add(self, r: Product<T>) -> Value<T> {
        Value(plus_product(fuses::<T>(), self.0, r))
    }
}

impl<T: RealField + Copy> Sub<Product<T>> for Value<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn sub(self, r: Product<T>) -> Value<T> {
        Value(minus_product(fuses::<T>(), self.0, r))
    }
}

/// The left product, written first, is rounded; the right one is fused into the sum. Generated
/// sums list their terms earliest-ready first, so the left one can be rounded early.
impl<T: RealField + Copy> Add for Product<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn add(self, r: Product<T>) -> Value<T> {
        self.value() + r
    }
}

impl<T: RealField + Copy> Sub for Product<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn sub(self, r: Product<T>) -> Value<T> {
        self.value() - r
    }
}

impl<T: RealField + Copy> Mul for Value<T> {
    type Output = Product<T>;
    #[inline(always)]
    fn mul(self, r: Value<T>) -> Product<T> {
        product(self.0, r.0)
    }
}

impl<T: RealField + Copy> Mul<Value<T>> for Product<T> {
    type Output = Product<T>;
    #[inline(always)]
    fn mul(self, r: Value<T>) -> Product<T> {
        product(self.ab, r.0)
    }
}

impl<T: RealField + Copy> Mul<Product<T>> for Value<T> {
    type Output = Product<T>;
    #[inline(always)]
    fn mul(self, r: Product<T>) -> Product<T> {
        product(self.0, r.ab)
    }
}

impl<T: RealField + Copy> Mul for Product<T> {
    type Output = Product<T>;
    #[inline(always)]
    fn mul(self, r: Product<T>) -> Product<T> {
        product(self.ab, r.ab)
    }
}

impl<T: RealField + Copy> Div for Value<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn div(self, r: Value<T>) -> Value<T> {
        Value(self.0 / r.0)
    }
}

impl<T: RealField + Copy> Div<Value<T>> for Product<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn div(self, r: Value<T>) -> Value<T> {
        Value(self.ab / r.0)
    }
}

impl<T: RealField + Copy> Div<Product<T>> for Value<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn div(self, r: Product<T>) -> Value<T> {
        Value(self.0 / r.ab)
    }
}

impl<T: RealField + Copy> Div for Product<T> {
    type Output = Value<T>;
    #[inline(always)]
    fn div(self, r: Product<T>) -> Value<T> {
        Value(self.ab / r.ab)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers() -> impl Iterator<Item = f64> {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        core::iter::repeat_with(move || (crate::trig::tests::uniform(&mut x) - 0.5) * 8.0)
    }

    fn same(x: f64, y: f64) -> bool {
        x.to_bits() == y.to_bits()
    }

    #[test]
    fn unfused_rules_are_plain_arithmetic_bit_for_bit() {
        let v: Vec<f64> = numbers().take(3 * 4000).collect();
        for w in v.chunks(3) {
            let (a, b, c) = (w[0], w[1], w[2]);
            let p = product(a, b);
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
            let p = product(a, b);
            assert!(same(product_plus(true, p, c), a.mul_add(b, c)));
            assert!(same(product_minus(true, p, c), a.mul_add(b, -c)));
            assert!(same(plus_product(true, c, p), a.mul_add(b, c)));
            assert!(same(minus_product(true, c, p), (-a).mul_add(b, c)));
            assert!(same(product_plus(true, -p, c), (-a).mul_add(b, c)));
        }
        // (1 + 2⁻³⁰)(1 − 2⁻³⁰) − 1 = −2⁻⁶⁰ exactly; rounding the product first gives 0.
        let e = 2f64.powi(-30);
        let p = product(1.0 + e, 1.0 - e);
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
        let f = fuses::<f64>();
        assert_eq!(f, FUSED);
        let v: Vec<f64> = numbers().take(4 * 2000).collect();
        for w in v.chunks(4) {
            let (a, b, c, d) = (Value(w[0]), Value(w[1]), Value(w[2]), Value(w[3]));
            let (pab, pcd) = (product(w[0], w[1]), product(w[2], w[3]));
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
        assert_eq!(fuses::<f32>(), FUSED);
        let e = 2f32.powi(-13);
        let (a, b, c) = (Value(1.0 + e), Value(1.0 - e), Value(-1.0f32));
        let expected = if FUSED { -e * e } else { 0.0 };
        assert_eq!((a * b + c).get(), expected);
    }

    #[test]
    fn sines_and_cosines_match_the_trig_module() {
        let angles = [0.3, -1.2, 2.5];
        let wrapped = sin_cos(angles.map(Value));
        let plain = crate::trig::sin_cos(angles);
        for (w, p) in wrapped.iter().zip(&plain) {
            assert!(same(w.0.get(), p.0) && same(w.1.get(), p.1));
        }
        let (s, c) = Value(0.7_f64).sin_cos();
        assert!(same(s.get(), 0.7_f64.sin()) && same(c.get(), 0.7_f64.cos()));
        assert!(same(Value(0.7_f64).sin().get(), 0.7_f64.sin()));
        assert!(same(
            (Value(0.5_f64) * Value(3.0)).cos().get(),
            1.5_f64.cos()
        ));
        assert!(same(Value::<f64>::constant(9.81).get(), 9.81));
    }
}
