//! Hoisting constant factors: a node whose every use scales it by the same number is computed
//! already scaled, so that its users no longer multiply.
//!
//! The Christoffel symbols' `½`, the double angles' `2` and a link's mass or length reach many
//! products as the same number: the paper's 2R had `h = a c₂ − b s₂` and `C` of `k (q̇₂ h)`,
//! `k (q̇₂ h + q̇₁ h)` and `−k (q̇₁ h)`, where `h' = (k a) c₂ − (k b) s₂`, no dearer than `h`,
//! makes it `q̇₂ h'`, `q̇₂ h' + q̇₁ h'` and `−q̇₁ h'`. A sum takes the number into its
//! coefficients, a product passes it to one of its factors that can take it.

use std::collections::HashMap;

use super::{Graph, Id, Node};

/// Which factor of a product takes the number its users scale it by, where none is scaled
/// by it already. Neither is best for every function; the emitter tries both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Taker {
    /// The first factor whose uses are not mixed (an input or a sine among them, which
    /// cannot take it: the product then keeps it).
    First,
    /// Of the sums and products that take it without a multiplication more, the one with
    /// the most users (taken once, it spares all of them).
    MostUsed,
}

/// What the uses of a node seen so far scale it by.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Uses {
    /// All by this magnitude.
    Scaled(f64),
    /// By different magnitudes.
    Mixed,
}

fn record(uses: &mut HashMap<Id, Uses>, id: Id, scale: f64) {
    let next = match uses.get(&id) {
        None => Uses::Scaled(scale),
        Some(Uses::Scaled(k)) if *k == scale => Uses::Scaled(scale),
        Some(_) => Uses::Mixed,
    };
    uses.insert(id, next);
}

/// Whether a node can be computed already scaled at no cost: a sum (in its coefficients) or
/// a product (in one of its factors). An input or a sine cannot: a product takes a number out
/// of its factors (a product's constant is always its own coefficient), so `k s` would
/// become `k` again wherever `s` meets a product.
fn takes_factors(node: &Node) -> bool {
    matches!(node, Node::Sum { .. } | Node::Prod(_))
}

/// Whether a node takes a number without a multiplication more: a sum whose every term has
/// a coefficient other than ±1 (which the number only changes) or can pass the number on, a
/// product with a factor that can.
fn takes_freely(graph: &Graph, node: &Node) -> bool {
    match node {
        Node::Sum { terms, .. } => terms
            .iter()
            .all(|&(t, c)| c.get().abs() != 1.0 || takes_factors(graph.node(t))),
        Node::Prod(factors) => factors.iter().any(|&f| takes_factors(graph.node(f))),
        _ => false,
    }
}

impl Graph {
    /// A new graph computing `outputs` with every node whose uses all scale it by one number
    /// `k ≠ 1` replaced by `k` times itself; returns it and the outputs' ids in it. Each
    /// output's value is unchanged up to rounding.
    pub fn hoisted(&self, outputs: &[Id], taker: Taker) -> (Graph, Vec<Id>) {
        let nodes = self.reachable(outputs);
        let users = self.users(&nodes);
        let mut uses: HashMap<Id, Uses> = HashMap::new();
        for &o in outputs {
            record(&mut uses, o, 1.0);
        }
        // Users come after what they use, so walking down the ids sees every use of a node
        // before the node: its factor is known when it is reached.
        let mut factor: HashMap<Id, f64> = HashMap::new();
        for &id in nodes.iter().rev() {
            let k = match (self.node(id), uses.get(&id)) {
                (node, Some(&Uses::Scaled(k))) if takes_freely(self, node) => k,
                _ => 1.0,
            };
            factor.insert(id, k);
            match self.node(id) {
                Node::Sum { terms, .. } => {
                    for &(t, c) in terms {
                        record(&mut uses, t, (k * c.get()).abs());
                    }
                }
                Node::Prod(factors) => {
                    // One factor takes the product's number: one already scaled by it
                    // elsewhere, else as `taker` says.
                    let free = |f: &&Id| !matches!(uses.get(f), Some(Uses::Mixed));
                    let taker = factors
                        .iter()
                        .find(|f| matches!(uses.get(f), Some(Uses::Scaled(s)) if *s == k))
                        .or_else(|| match taker {
                            Taker::First => factors.iter().find(free),
                            Taker::MostUsed => factors
                                .iter()
                                .filter(free)
                                .filter(|f| takes_freely(self, self.node(**f)))
                                .max_by_key(|f| {
                                    (users.get(f).copied().unwrap_or(0), std::cmp::Reverse(**f))
                                }),
                        })
                        .copied();
                    for &f in factors {
                        record(&mut uses, f, if Some(f) == taker { k } else { 1.0 });
                    }
                }
                _ => {
                    for op in self.operands(id) {
                        record(&mut uses, op, 1.0);
                    }
                }
            }
        }
        let mut out = Graph::new();
        // Each node's image is its factor times its value.
        let mut map: HashMap<Id, Id> = HashMap::new();
        for &id in &nodes {
            let k = factor[&id];
            let op = |x: Id| {
                debug_assert_eq!(factor[&x], 1.0, "an operand used unscaled");
                map[&x]
            };
            let new = match self.node(id).clone() {
                Node::Prod(factors) => {
                    let mut rest = k;
                    let images: Vec<Id> = factors
                        .iter()
                        .map(|f| {
                            rest /= factor[f];
                            map[f]
                        })
                        .collect();
                    let p = out.product(&images);
                    out.scale(rest, p)
                }
                Node::Sum { terms, constant } => {
                    let terms: Vec<(Id, f64)> = terms
                        .iter()
                        .map(|&(t, c)| {
                            let (image, inner) = out.scaled_term(map[&t]);
                            (image, k * c.get() / factor[&t] * inner)
                        })
                        .collect();
                    out.factored_sum(k * constant.get(), terms)
                }
                // Only sums and products take a factor, and what the others use is used
                // unscaled: they are copied as they are.
                Node::Const(c) => out.constant(c.get()),
                Node::Var(v) => out.var(v.kind, v.index),
                Node::Sin(a) => out.sin(op(a)),
                Node::Cos(a) => out.cos(op(a)),
                Node::Sqrt(a) => out.sqrt(op(a)),
                Node::Sign(a) => out.sign(op(a)),
                Node::Atan2(y, x) => out.atan2(op(y), op(x)),
                Node::Div(a, b) => out.div(op(a), op(b)),
            };
            map.insert(id, new);
        }
        let outputs = outputs.iter().map(|o| map[o]).collect();
        (out, outputs)
    }
}
