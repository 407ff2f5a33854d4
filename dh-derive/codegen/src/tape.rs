//! A function's graph flattened into a straight list of instructions over a dense value array,
//! for evaluating one function many times without compiling it: identification evaluates the
//! base regressor once per logged sample, millions of times.
//!
//! [`SymbolicModel::evaluate`](crate::SymbolicModel::evaluate) walks the graph afresh on every
//! call (it finds the reachable nodes, allocates a value per node of the whole graph); a
//! [`Tape`] does that once. It computes exactly what the graph walk computes, operation for
//! operation, and a test holds the two equal.

use crate::graph::{Graph, Id, Node, Var, VarKind, clamped, half_turn, sign};

/// One instruction: its result goes to the next slot.
#[derive(Debug, Clone, Copy)]
enum Op {
    Sin(u32),
    Cos(u32),
    /// `constant + Σ coefficient · slot` over `terms[start..start + len]`.
    Sum {
        start: u32,
        len: u32,
        constant: f64,
    },
    /// `Π slot` over `factors[start..start + len]`.
    Prod {
        start: u32,
        len: u32,
    },
    Div(u32, u32),
    Sqrt(u32),
    Sign(u32),
    Atan2(u32, u32),
    HalfTurn(u32),
    Clamped(u32, u32),
}

/// A function ready for repeated evaluation; see the module documentation.
#[derive(Debug, Clone)]
pub struct Tape {
    /// The values of the constant slots; the other slots are overwritten on every call.
    initial: Vec<f64>,
    /// `(slot, input, component)`: slot takes `inputs[input][component]`.
    reads: Vec<(u32, usize, usize)>,
    /// Written, in order, to the slots after the constants and inputs.
    ops: Vec<Op>,
    first_op: usize,
    terms: Vec<(u32, f64)>,
    factors: Vec<u32>,
    outputs: Vec<u32>,
    input_lengths: Vec<usize>,
}

impl Tape {
    /// Flattens `graph`'s part that `outputs` depend on. `kinds` are the function's inputs in
    /// order, `lengths` the number of values each has.
    pub(crate) fn new(graph: &Graph, outputs: &[Id], kinds: &[VarKind], lengths: &[usize]) -> Tape {
        let reachable = graph.reachable(outputs);
        let mut slot = vec![u32::MAX; reachable.last().map_or(0, |i| i.0 as usize + 1)];
        let mut initial = Vec::new();
        let mut reads = Vec::new();
        // Constants and inputs first, so that one array prefix holds everything not computed.
        for &id in &reachable {
            match graph.node(id) {
                Node::Const(c) | Node::Rounding(c, _) => {
                    slot[id.0 as usize] = initial.len() as u32;
                    initial.push(c.get());
                }
                Node::Var(Var { kind, index }) => {
                    let input = kinds
                        .iter()
                        .position(|k| k == kind)
                        .expect("a function reads only its own inputs");
                    slot[id.0 as usize] = initial.len() as u32;
                    reads.push((initial.len() as u32, input, *index));
                    initial.push(f64::NAN);
                }
                _ => {}
            }
        }
        let first_op = initial.len();
        let mut ops = Vec::new();
        let mut terms = Vec::new();
        let mut factors = Vec::new();
        let at = |slot: &[u32], id: Id| slot[id.0 as usize];
        for &id in &reachable {
            let op = match graph.node(id) {
                Node::Const(_) | Node::Rounding(..) | Node::Var(_) => continue,
                Node::Sin(a) => Op::Sin(at(&slot, *a)),
                Node::Cos(a) => Op::Cos(at(&slot, *a)),
                Node::Sqrt(a) => Op::Sqrt(at(&slot, *a)),
                Node::Sign(a) => Op::Sign(at(&slot, *a)),
                Node::Atan2(y, x) => Op::Atan2(at(&slot, *y), at(&slot, *x)),
                Node::HalfTurn(a) => Op::HalfTurn(at(&slot, *a)),
                Node::Clamped(a, b) => Op::Clamped(at(&slot, *a), at(&slot, *b)),
                Node::Div(a, b) => Op::Div(at(&slot, *a), at(&slot, *b)),
                Node::Sum { terms: t, constant } => {
                    let start = terms.len() as u32;
                    terms.extend(t.iter().map(|(x, c)| (at(&slot, *x), c.get())));
                    Op::Sum {
                        start,
                        len: t.len() as u32,
                        constant: constant.get(),
                    }
                }
                Node::Prod(f) => {
                    let start = factors.len() as u32;
                    factors.extend(f.iter().map(|x| at(&slot, *x)));
                    Op::Prod {
                        start,
                        len: f.len() as u32,
                    }
                }
            };
            slot[id.0 as usize] = (first_op + ops.len()) as u32;
            ops.push(op);
        }
        Tape {
            initial,
            reads,
            ops,
            first_op,
            terms,
            factors,
            outputs: outputs.iter().map(|&o| at(&slot, o)).collect(),
            input_lengths: lengths.to_vec(),
        }
    }

    /// The number of values [`Tape::evaluate`] writes.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// A work array for [`Tape::evaluate`]; reuse it across calls (one per thread).
    pub fn scratch(&self) -> Vec<f64> {
        let mut s = self.initial.clone();
        s.resize(self.first_op + self.ops.len(), f64::NAN);
        s
    }

    /// Evaluates the function at `inputs` (one slice per input, in the order the method takes
    /// them) into `out`, using `scratch` from [`Tape::scratch`].
    ///
    /// # Panics
    /// If the inputs, `scratch` or `out` do not have the lengths this tape was made for.
    pub fn evaluate(&self, inputs: &[&[f64]], scratch: &mut [f64], out: &mut [f64]) {
        assert_eq!(
            inputs.len(),
            self.input_lengths.len(),
            "one slice per input"
        );
        for (v, &len) in inputs.iter().zip(&self.input_lengths) {
            assert_eq!(v.len(), len, "expected {len} values, got {}", v.len());
        }
        assert_eq!(
            scratch.len(),
            self.first_op + self.ops.len(),
            "a scratch of this tape"
        );
        assert_eq!(out.len(), self.outputs.len(), "one value per output");
        for &(s, input, component) in &self.reads {
            scratch[s as usize] = inputs[input][component];
        }
        for (k, op) in self.ops.iter().enumerate() {
            let v = |s: u32| scratch[s as usize];
            let value = match *op {
                Op::Sin(a) => v(a).sin(),
                Op::Cos(a) => v(a).cos(),
                Op::Sqrt(a) => v(a).sqrt(),
                Op::Sign(a) => sign(v(a)),
                Op::Atan2(y, x) => v(y).atan2(v(x)),
                Op::HalfTurn(a) => half_turn(v(a)),
                Op::Clamped(a, b) => clamped(v(a), v(b)),
                Op::Div(a, b) => v(a) / v(b),
                // The same order of operations as the graph walk, so the results are equal.
                Op::Sum {
                    start,
                    len,
                    constant,
                } => self.terms[start as usize..(start + len) as usize]
                    .iter()
                    .fold(constant, |acc, &(t, c)| acc + c * v(t)),
                Op::Prod { start, len } => self.factors[start as usize..(start + len) as usize]
                    .iter()
                    .map(|&f| v(f))
                    .product(),
            };
            scratch[self.first_op + k] = value;
        }
        for (o, &s) in out.iter_mut().zip(&self.outputs) {
            *o = scratch[s as usize];
        }
    }
}
