//! Compaction: a function's nodes copied into a graph of their own, sums used once merged into
//! their user.

use super::algebra::{CollectedSum, sum_cost};
use super::{Graph, Id, Node};

impl Graph {
    /// A new graph holding only what `outputs` need, with every sum that is used once merged
    /// into the sum that uses it and like terms collected again: `a x + (b x + y)` becomes
    /// `(a + b) x + y`. Returns the graph and the outputs' ids in it.
    ///
    /// Merging a sum used once, with coefficient ±1, costs no operation (its additions move into
    /// its user), so the pass only ever removes work. It is done per function, because what is used
    /// once depends on which outputs are emitted together.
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
                Node::Prod(f) => {
                    let kept: Vec<Id> = f.iter().filter(|x| shared_scaled(x)).map(map).collect();
                    let f: Vec<Id> = f.iter().map(map).collect();
                    out.product_keeping(&f, |image| kept.contains(&image))
                }
                Node::Sum { terms, constant } => {
                    let mut k = constant.get();
                    let mut merged = CollectedSum::default();
                    for &(t, c) in terms {
                        if shared_scaled(&t) && c.get().abs() == 1.0 {
                            merged.add(map(&t), c.get());
                            continue;
                        }
                        let (nt, factor) = out.scaled_term(map(&t));
                        let c = c.get() * factor;
                        // Merge a sum into this one when that is no dearer than computing it
                        // apart: spreading c over its terms may cost multiplications,
                        // collecting like terms may save some. A sum used only here is
                        // then not computed at all; one used elsewhere too still is, so it
                        // is merged only where that alone saves work here.
                        if let Node::Sum {
                            terms: inner,
                            constant: ic,
                        } = out.node(nt)
                        {
                            let ic = ic.get();
                            let spread: Vec<(Id, f64)> =
                                inner.iter().map(|&(x, ci)| (x, c * ci.get())).collect();
                            let cost_with = merged.cost_with(k + c * ic, &spread);
                            let cost_apart = merged.cost_with(k, &[(nt, c)]);
                            // The inner sum as it is: its terms distinct and not zero.
                            let scaled = inner.iter().filter(|t| t.1.get().abs() != 1.0);
                            let inner_cost = sum_cost(inner.len(), ic, scaled.count());
                            let merge = if uses[t.0 as usize] == 1 {
                                cost_with <= cost_apart + inner_cost
                            } else {
                                cost_with < cost_apart
                            };
                            if merge {
                                for (x, cx) in spread {
                                    merged.add(x, cx);
                                }
                                k += c * ic;
                                continue;
                            }
                        }
                        merged.add(nt, c);
                    }
                    out.factored_sum(k, merged.into_terms())
                }
                atom => out.copy_atom(atom, map),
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
