//! Factoring: a factor that several products of one sum share is multiplied in once.
//! `x a + x b` becomes `x (a + b)`, one multiplication where there were two.
//!
//! The dynamics' sums are sums of products of sines, cosines, velocities and the links'
//! constants, and their terms share factors: the Christoffel symbols' `q̇_k` and the
//! rotations' sines reach many products of one sum. Compaction spreads a sum used once into
//! the sum that uses it, and the like terms it collects there are terms with every factor in
//! common. This pass finds those with one factor in common.

use rustc_hash::FxHashMap;

use super::{Graph, Id, Node};

/// One term of a sum while it is factored: its factors (repeats kept) and its number.
#[derive(Debug, Clone)]
struct Term {
    factors: Vec<Id>,
    coefficient: f64,
}

impl Graph {
    /// A new graph computing `outputs` with every sum's product terms factored
    /// ([`Graph::sum_of_products`]); returns it and the outputs' ids in it. Each output's
    /// value is unchanged up to rounding.
    ///
    /// A product term is taken apart where the sum is its one use, and with
    /// `shared_products` also where it is used elsewhere (it is computed anyway there, but its
    /// factors may be shared here); with `nested`, the products nested in it are opened the
    /// same way (`(x y) z` as `x y z`). Otherwise a product stays one factor.
    pub fn factored(
        &self,
        outputs: &[Id],
        shared_products: bool,
        nested: bool,
    ) -> (Graph, Vec<Id>) {
        let nodes = self.reachable(outputs);
        let mut users = self.users(&nodes);
        for &o in outputs {
            users[o.0 as usize] += 1;
        }
        let mut out = Graph::new();
        // Each node's image in `out`, by id.
        let mut images: Vec<Option<Id>> = vec![None; self.nodes.len()];
        let takes_apart = |x: Id| {
            matches!(self.node(x), Node::Prod(_)) && (shared_products || users[x.0 as usize] == 1)
        };
        for &id in &nodes {
            let map = |x: &Id| images[x.0 as usize].expect("operands come first");
            let new = match self.node(id) {
                Node::Sum { terms, constant } => {
                    let terms = terms
                        .iter()
                        .map(|&(t, c)| {
                            let mut term = Term {
                                factors: Vec::new(),
                                coefficient: c.get(),
                            };
                            // The term's factors, through the products nested in it that
                            // it may take apart.
                            let mut open = vec![t];
                            while let Some(x) = open.pop() {
                                if takes_apart(x) && (nested || x == t) {
                                    open.extend(self.operands(x));
                                    continue;
                                }
                                let (k, parts) = out.factor_parts(map(&x));
                                term.coefficient *= k;
                                term.factors.extend(parts);
                            }
                            term
                        })
                        .collect();
                    out.sum_of_products(constant.get(), terms)
                }
                Node::Prod(f) => {
                    let f: Vec<Id> = f.iter().map(map).collect();
                    out.product_of(&f)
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

    /// `constant + Σ coefficient · Π factors`, with the factor the most product terms share
    /// multiplied in once, `f (Σ coefficient · Π rest)`, the rest factored the same way, and
    /// again for the terms left, until no two products share a factor. Each step spares one
    /// multiplication fewer than the terms it takes, and costs no addition: the terms' sum
    /// moves inside. Ties go to the first factor by id, so the result is deterministic.
    fn sum_of_products(&mut self, mut constant: f64, mut terms: Vec<Term>) -> Id {
        let mut done: Vec<(Id, f64)> = Vec::new();
        while let Some(shared) = most_shared(&terms) {
            let (with, without): (Vec<Term>, Vec<Term>) = terms
                .into_iter()
                .partition(|t| t.factors.len() >= 2 && t.factors.contains(&shared));
            terms = without;
            let rest = with
                .into_iter()
                .map(|mut t| {
                    let at = t.factors.iter().position(|&f| f == shared).expect("taken");
                    t.factors.remove(at);
                    t
                })
                .collect();
            let inner = self.sum_of_products(0.0, rest);
            let product = self.product_of(&[shared, inner]);
            done.push(self.scaled_term(product));
        }
        for t in terms {
            if t.factors.is_empty() {
                constant += t.coefficient;
                continue;
            }
            let product = self.product_of(&t.factors);
            let (core, k) = self.scaled_term(product);
            done.push((core, k * t.coefficient));
        }
        self.factored_sum(constant, done)
    }

    /// `id` as a number and factors ([`Graph::product_parts`]), but a scaled atom whole:
    /// hoisting made it a factor that products share (`h = k s₂`), and it stays one.
    fn factor_parts(&self, id: Id) -> (f64, Vec<Id>) {
        if self.is_scaled_atom(id) {
            (1.0, vec![id])
        } else {
            self.product_parts(id)
        }
    }

    /// `Π items`, the scaled atoms among them kept as factors ([`Graph::factor_parts`]).
    fn product_of(&mut self, items: &[Id]) -> Id {
        let kept: Vec<Id> = items
            .iter()
            .copied()
            .filter(|&x| self.is_scaled_atom(x))
            .collect();
        self.product_keeping(items, |x| kept.contains(&x))
    }
}

/// The factor that the most terms of two or more factors have, where two or more do; the
/// first by id among equals.
fn most_shared(terms: &[Term]) -> Option<Id> {
    let mut counts: FxHashMap<Id, usize> = FxHashMap::default();
    for t in terms.iter().filter(|t| t.factors.len() >= 2) {
        for (k, &f) in t.factors.iter().enumerate() {
            // Each factor once per term, repeats (`x x`) counted once.
            if !t.factors[..k].contains(&f) {
                *counts.entry(f).or_default() += 1;
            }
        }
    }
    counts
        .into_iter()
        .filter(|&(_, n)| n >= 2)
        .max_by_key(|&(f, n)| (n, std::cmp::Reverse(f)))
        .map(|(f, _)| f)
}
