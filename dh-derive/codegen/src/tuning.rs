//! The processor-specific choices of emission, in one place. Each is measured by a benchmark
//! named beside it, with its numbers in `docs/performance.md` (the section named), and each
//! has a switch that turns it off, to measure without it. None changes what a function
//! computes, only how the emitted code is arranged; the instruction counts they were tuned on
//! are those of recent x86-64 cores (Intel's since Golden Cove, AMD's Zen).

use rustc_hash::FxHashMap as HashMap;

use crate::emit::OpCount;
use crate::graph::{Graph, Id, Node};

#[cfg(test)]
mod tests;

/// Switch: round once the products that several sums take ([`rounded_once`]).
const ROUND_SHARED_PRODUCTS_ONCE: bool = true;

/// Switch: run larger functions through `dispatch` ([`dispatched`]); off, every method runs
/// as the build targets.
const DISPATCH: bool = true;

/// Switch: order the operands of sums and products by when they are ready ([`latency`]); off,
/// they are written in the graph's canonical order.
const ORDER_BY_READINESS: bool = true;

/// Functions of fewer additions and multiplications than this, and with at most one angle, run
/// as the build targets, never through dispatch: its call costs about what fusing saves there
/// (one angle's sine and cosine taken by the scalar kernel included: dispatched, on
/// 2026-12-24, the TwoLink's inverse dynamics went from 7.4 to 8.1 ns and its M and C 7-10%
/// the other way). Bench: `verify/benches/dynamics.rs` (the TwoLink), and the same with
/// `DH_DISPATCH=0`; docs/performance.md, "Run-time dispatch" and "A lone sine or cosine".
const DISPATCH_MIN_OPS: usize = 64;

/// Whether a method with these counts is emitted through `::dh_model::__private::dispatch`:
/// it is large, or it takes the sines and cosines of several angles (dispatched, their batch
/// is the four-lane fused kernel instead of two unfused lanes, worth the call at any size).
pub(crate) fn dispatched(ops: &OpCount, several_angles: bool) -> bool {
    DISPATCH && (ops.add + ops.mul >= DISPATCH_MIN_OPS || several_angles)
}

/// The operations whose latencies order a sum's and a product's operands.
#[derive(Clone, Copy)]
pub(crate) enum Op {
    /// An addition or a multiplication.
    Arith,
    /// A division.
    Div,
    /// A square root.
    Sqrt,
    /// One block of sines and cosines.
    Trig,
}

/// Estimated latency in cycles (only the ratios matter): the emitter writes the
/// earliest-ready operands first, so that the latest arrival waits for one operation, not a
/// chain. Bench: `verify/benches/dynamics.rs`; docs/performance.md, "The sines and cosines"
/// and "Products that several sums take".
pub(crate) fn latency(op: Op) -> u32 {
    let cycles = match op {
        Op::Arith => 4,
        Op::Div => 14,
        Op::Sqrt => 18,
        Op::Trig => 40,
    };
    if ORDER_BY_READINESS { cycles } else { 0 }
}

/// Whether a bound product is rounded once, at its binding, rather than fused into each sum
/// that takes it. Fused into `k` sums it is `k` multiply–adds; rounded once, one
/// multiplication and `k` additions. On recent x86-64 cores multiplications and multiply–adds
/// issue on two floating-point ports while additions also have another, so where a function
/// is mostly products (Newton–Euler's products of the angular velocity, each in several sums
/// of the inertial terms) rounding once spreads the work. (On a core whose additions share the
/// multipliers' ports it is one operation more.) Bench: `verify/benches/dynamics.rs`, the
/// Panda's inverse dynamics; docs/performance.md, "Products that several sums take".
///
/// Not for a product with an input, a sine, a cosine or a constant as a factor: those are the
/// rotations' `c x ± s y`, which the compiler pairs into two-lane instructions as they are,
/// and rounding them once made the Panda's Coriolis matrix slower.
pub(crate) fn rounded_once(graph: &Graph, id: Id, sum_uses: &HashMap<Id, usize>) -> bool {
    let Node::Prod(factors) = graph.node(id) else {
        return false;
    };
    let computed = factors.iter().all(|&f| {
        !matches!(
            graph.node(f),
            Node::Var(_) | Node::Sin(_) | Node::Cos(_) | Node::Const(_) | Node::Rounding(..)
        )
    });
    ROUND_SHARED_PRODUCTS_ONCE && computed && sum_uses.get(&id).copied().unwrap_or(0) >= 2
}

/// What the emitter minimises where a method has several derivations: a sine, a cosine, a
/// square root or a division counted as this many additions or multiplications.
const EXPENSIVE_OP_WEIGHT: usize = 10;

/// The cost of a function with these counts, for choosing between derivations.
pub(crate) fn cost(ops: &OpCount) -> usize {
    ops.add + ops.mul + EXPENSIVE_OP_WEIGHT * (ops.trig + ops.sqrt + ops.div)
}

/// Whether code with counts `a` is to be emitted instead of code with counts `b`: it costs
/// less, and it has no more of any one operation (fewer multiplications bought with more
/// additions, or the reverse, are not taken: the times of the two do not compare so simply).
pub(crate) fn cheaper(a: &OpCount, b: &OpCount) -> bool {
    cost(a) < cost(b)
        && a.add <= b.add
        && a.mul <= b.mul
        && a.div <= b.div
        && a.sqrt <= b.sqrt
        && a.trig <= b.trig
        && a.sign <= b.sign
        && a.atan2 <= b.atan2
}
