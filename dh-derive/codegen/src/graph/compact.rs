//! Compaction: a function's nodes copied into a graph of their own, sums used once merged into
//! their user.

use super::algebra::sum_cost;
use super::{Graph, Id, Node};

impl Graph {
    /// A new graph holding only what `outputs` need, with every sum that is used once merged
    /// into the sum that uses it and like terms collected again: `a x + (b x + y)` becomes
    /// `(a + b) x + y`. Returns the graph and the outputs' ids in it.
    ///
    /// Merging a sum used once, with coefficient ±1, costs no operation (its additions move
    /// into its user), so the pass only ever removes work. It is done per function, because what is used once depends
    /// on which outputs are emitted together.
    pub fn compact(&self, outputs: &[Id]) -> (Graph, Vec<Id>) {
        let nodes = self.reachable(outputs);
        let mut uses = self.users(&nodes);
        for &o in outputs {
            uses[o.0 as usize] += 1;
        }
        // Scaled atoms that products keep as a factor (hoisting's `h = k s`, shared): kept
        // whole, in products and where a sum adds them as they are.
        let mut shared_scaled = vec![false; self.nodes.len()];
        for &id in &nodes {
            if let Node::Prod(factors) = self.node(id) {
                for &f in factors {
                    if self.is_scaled_atom(f) {
                        shared_scaled[f.0 as usize] = true;
                    }
                }
            }
        }
        let shared_scaled = |x: &Id| shared_scaled[x.0 as usize];
        let mut out = Graph::new();
        // Each node's image in `out`, by id.
        let mut images: Vec<Option<Id>> = vec![None; self.nodes.len()];
        for &id in &nodes {
            let map = |x: &Id| images[x.0 as usize].expect("operands come first");
            let new = match self.node(id) {
                Node::Const(c) => out.constant(c.get()),
                Node::Var(v) => out.var(v.kind, v.index),
                Node::Sin(a) => out.sin(map(a)),
                Node::Cos(a) => out.cos(map(a)),
                Node::Sqrt(a) => out.sqrt(map(a)),
                Node::Sign(a) => out.sign(map(a)),
                Node::Atan2(y, x) => out.atan2(map(y), map(x)),
                Node::HalfTurn(a) => out.half_turn(map(a)),
                Node::Div(a, b) => out.div(map(a), map(b)),
                Node::Prod(f) => {
                    let kept: Vec<Id> = f.iter().filter(|x| shared_scaled(x)).map(map).collect();
                    let f: Vec<Id> = f.iter().map(map).collect();
                    out.product_keeping(&f, |image| kept.contains(&image))
                }
                Node::Sum { terms, constant } => {
                    let mut k = constant.get();
                    let mut merged: Vec<(Id, f64)> = Vec::new();
                    for &(t, c) in terms {
                        if shared_scaled(&t) && c.get().abs() == 1.0 {
                            merged.push((map(&t), c.get()));
                            continue;
                        }
                        let (nt, factor) = out.scaled_term(map(&t));
                        let c = c.get() * factor;
                        let inner = match out.node(nt) {
                            Node::Sum {
                                terms: inner,
                                constant: ic,
                            } => Some((inner.clone(), ic.get())),
                            _ => None,
                        };
                        // Merge a sum into this one when that is no dearer than computing it
                        // apart: spreading c over its terms may cost multiplications,
                        // collecting like terms may save some. A sum used only here is
                        // then not computed at all; one used elsewhere too still is, so it
                        // is merged only where that alone saves work here.
                        if let Some((inner, ic)) = inner {
                            let mut with = merged.clone();
                            with.extend(inner.iter().map(|(x, ci)| (*x, c * ci.get())));
                            let mut apart = merged.clone();
                            apart.push((nt, c));
                            let inner_terms: Vec<(Id, f64)> =
                                inner.iter().map(|(x, ci)| (*x, ci.get())).collect();
                            let cost_with = sum_cost(k + c * ic, &with);
                            let merge = if uses[t.0 as usize] == 1 {
                                cost_with <= sum_cost(k, &apart) + sum_cost(ic, &inner_terms)
                            } else {
                                cost_with < sum_cost(k, &apart)
                            };
                            if merge {
                                merged = with;
                                k += c * ic;
                                continue;
                            }
                        }
                        merged.push((nt, c));
                    }
                    out.factored_sum(k, merged)
                }
            };
            images[id.0 as usize] = Some(new);
        }
        let outputs = outputs
            .iter()
            .map(|o| images[o.0 as usize].expect("an output is reached"))
            .collect();
        (out, outputs)
    }
}
