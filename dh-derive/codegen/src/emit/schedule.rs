//! The order operands are written in: earliest ready first, by the latencies of
//! [`crate::tuning::latency`], so that the latest arrival waits for one operation, not a chain.

use super::expr::Emitter;
use crate::graph::{Id, Node, Num};
use crate::tuning::{Op, latency};

impl<'g> Emitter<'g> {
    /// When the value of a node is ready, in cycles from the start, if each sum and product
    /// is evaluated left to right in the order [`Emitter::expr`] writes it: the earliest-ready
    /// operands first, so that the latest arrival waits for one operation, not a chain.
    pub(super) fn ready(&mut self, id: Id) -> u32 {
        if let Some(&r) = self.ready.get(&id) {
            return r;
        }
        let r = match self.graph.node(id).clone() {
            Node::Const(_) | Node::Rounding(..) | Node::Var(_) => 0,
            Node::Sin(a) | Node::Cos(a) => self.ready(a) + latency(Op::Trig),
            Node::Sqrt(a) => self.ready(a) + latency(Op::Sqrt),
            Node::Sign(a) | Node::HalfTurn(a) => self.ready(a) + latency(Op::Arith),
            Node::Atan2(y, x) => self.ready(y).max(self.ready(x)) + latency(Op::Trig),
            Node::Div(a, b) => self.ready(a).max(self.ready(b)) + latency(Op::Div),
            // A comparison and a select on the square, the slack's beside it.
            Node::Clamped(a, b) => self.ready(a).max(self.ready(b)) + 2 * latency(Op::Arith),
            Node::Prod(factors) => {
                let times: Vec<u32> = self.by_readiness(&factors).iter().map(|f| f.1).collect();
                chain(&times)
            }
            Node::Sum { terms, constant } => {
                let mut times: Vec<u32> = self.sum_order(&terms).iter().map(|t| t.2).collect();
                if constant.get() != 0.0 {
                    times.insert(1.min(times.len()), 0);
                }
                chain(&times)
            }
        };
        self.ready.insert(id, r);
        r
    }

    /// Factors with their ready times, earliest first (ties in canonical order).
    pub(super) fn by_readiness(&mut self, factors: &[Id]) -> Vec<(Id, u32)> {
        let mut out: Vec<(Id, u32)> = factors.iter().map(|&f| (f, self.ready(f))).collect();
        out.sort_by_key(|f| f.1);
        out
    }

    /// A sum's terms `(term, coefficient, ready time of coefficient * term)` in the order they
    /// are written: earliest ready first, except that a positive term leads when that costs no
    /// latency (it is the second), so that `b - a` is written rather than `-a + b`.
    pub(super) fn sum_order(&mut self, terms: &[(Id, Num)]) -> Vec<(Id, f64, u32)> {
        let mut out: Vec<(Id, f64, u32)> = terms
            .iter()
            .map(|&(t, c)| {
                let c = c.get();
                let mul = if c.abs() == 1.0 {
                    0
                } else {
                    latency(Op::Arith)
                };
                (t, c, self.ready(t) + mul)
            })
            .collect();
        out.sort_by_key(|t| (t.2, t.1 < 0.0));
        // The first two terms meet in one operation, in either order, so a positive second
        // term leads at no cost. A positive term further on is ready strictly later than the
        // second (at equal times the sort puts positives first): leading, it would delay
        // the chain.
        if out.len() > 1 && out[0].1 < 0.0 && out[1].1 > 0.0 {
            out.swap(0, 1);
        }
        out
    }
}

/// The ready time of a left-to-right chain of operations on operands ready at `times`.
fn chain(times: &[u32]) -> u32 {
    let mut t = times[0];
    for &next in &times[1..] {
        t = t.max(next) + latency(Op::Arith);
    }
    t
}
