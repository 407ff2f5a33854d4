//! The emission policies as docs/performance.md states them, with the switches on as
//! shipped: each rule's edges.

use rustc_hash::FxHashMap as HashMap;

use super::*;
use crate::graph::VarKind;

fn ops(add: usize, mul: usize) -> OpCount {
    OpCount {
        add,
        mul,
        ..OpCount::default()
    }
}

/// "Functions under 64 operations with at most one angle are emitted without `dispatch`";
/// any function with two or more angles is dispatched.
#[test]
fn dispatch_takes_large_functions_and_several_angles() {
    assert!(!dispatched(&ops(40, 23), false));
    assert!(dispatched(&ops(40, 24), false));
    assert!(dispatched(&ops(64, 0), false));
    assert!(dispatched(&ops(0, 64), false));
    assert!(dispatched(&ops(2, 1), true));
    assert!(!dispatched(&ops(0, 0), false));
}

/// Operands are ordered by when they are ready: an addition or multiplication is the
/// quickest, then a division, a square root, a block of sines and cosines.
#[test]
fn latencies_order_the_operations() {
    let [arith, div, sqrt, trig] = [Op::Arith, Op::Div, Op::Sqrt, Op::Trig].map(latency);
    assert!(0 < arith && arith < div && div < sqrt && sqrt < trig);
}

/// A product is rounded once where at least two sums take it and no factor is an input, a
/// sine, a cosine or a constant.
#[test]
fn products_of_computed_values_that_two_sums_take_are_rounded_once() {
    let mut g = Graph::new();
    let (x, y, z) = (
        g.var(VarKind::Q, 0),
        g.var(VarKind::Q, 1),
        g.var(VarKind::Qd, 0),
    );
    let (a, b) = (g.add(x, y), g.add(y, z));
    let computed = g.mul(a, b);
    let s = g.sin(x);
    let with_sine = g.mul(a, s);
    let with_input = g.mul(a, z);
    let uses = |n: usize| HashMap::from_iter([(computed, n), (with_sine, n), (with_input, n)]);
    assert!(rounded_once(&g, computed, &uses(2)));
    assert!(rounded_once(&g, computed, &uses(5)));
    assert!(!rounded_once(&g, computed, &uses(1)));
    assert!(!rounded_once(&g, computed, &HashMap::default()));
    assert!(!rounded_once(&g, with_sine, &uses(2)));
    assert!(!rounded_once(&g, with_input, &uses(2)));
    // Not a product.
    assert!(!rounded_once(&g, a, &HashMap::from_iter([(a, 3)])));
}

/// A sine, a cosine, a square root or a division weighs ten additions or multiplications.
#[test]
fn cost_weighs_the_expensive_operations() {
    let c = |o: OpCount| cost(&o);
    assert_eq!(c(ops(3, 5)), 8);
    for expensive in [
        OpCount {
            trig: 1,
            ..ops(3, 5)
        },
        OpCount {
            sqrt: 1,
            ..ops(3, 5)
        },
        OpCount {
            div: 1,
            ..ops(3, 5)
        },
    ] {
        assert_eq!(c(expensive), 18);
    }
    assert_eq!(
        c(OpCount {
            trig: 2,
            sqrt: 1,
            div: 3,
            ..ops(1, 2)
        }),
        63
    );
}

/// Taken only where it costs less and has no more of any one operation.
#[test]
fn cheaper_means_less_and_no_more_of_anything() {
    let base = OpCount {
        add: 10,
        mul: 10,
        div: 1,
        sqrt: 1,
        trig: 2,
        sign: 1,
        atan2: 1,
    };
    assert!(cheaper(&OpCount { mul: 9, ..base }, &base));
    assert!(cheaper(&OpCount { add: 9, ..base }, &base));
    assert!(!cheaper(&base, &base));
    assert!(!cheaper(&OpCount { mul: 11, ..base }, &base));
    // Cheaper in cost, but more of one operation: not taken.
    for more in [
        OpCount {
            mul: 11,
            add: 1,
            ..base
        },
        OpCount {
            add: 11,
            mul: 1,
            ..base
        },
        OpCount {
            div: 2,
            add: 0,
            mul: 0,
            ..base
        },
        OpCount {
            sqrt: 2,
            add: 0,
            mul: 0,
            ..base
        },
        OpCount {
            trig: 3,
            add: 0,
            mul: 0,
            ..base
        },
        OpCount {
            sign: 2,
            add: 0,
            mul: 0,
            ..base
        },
        OpCount {
            atan2: 2,
            add: 0,
            mul: 0,
            ..base
        },
    ] {
        assert!(cost(&more) < cost(&base), "{more:?}");
        assert!(!cheaper(&more, &base), "{more:?}");
    }
}
