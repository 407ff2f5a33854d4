//! Hoisting constant factors: a node whose every use scales it by the same number is computed
//! already scaled, so that its users no longer multiply.
//!
//! The Christoffel symbols' `½`, the double angles' `2` and a link's mass or length reach many
//! products as the same number: the paper's 2R had `h = a c₂ − b s₂` and `C` of `k (q̇₂ h)`,
//! `k (q̇₂ h + q̇₁ h)` and `−k (q̇₁ h)`, where `h' = (k a) c₂ − (k b) s₂`, no dearer than `h`,
//! makes it `q̇₂ h'`, `q̇₂ h' + q̇₁ h'` and `−q̇₁ h'`. A sum takes the number into its
//! coefficients, a product passes it to one of its factors that can take it. An input or a
//! sine takes it as one multiplication, `h = k s₂`, which the products sharing `s₂` then
//! share: the TwoLink's `C` is `q̇₂ h`, `q̇₂ h + q̇₁ h` and `q̇₁ h` (negated), three
//! multiplications where `k (q̇₂ s₂)`, `k (q̇₂ s₂ + q̇₁ s₂)` and `k (q̇₁ s₂)` took five.
//! And a sum whose uses scale it by different numbers can take the one most of them share:
//! `0.2 h` and `0.4 h` become `h'` and `2 h'`.

use super::algebra::is_atom;
use super::{Graph, Id, Node};

/// Which factor of a product takes the number its users scale it by, where none is scaled
/// by it already. Neither is best for every function; the emitter tries both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Taker {
    /// The first factor whose uses are not mixed.
    First,
    /// Of the factors that take it without a multiplication more, else of the inputs, sines
    /// and other atoms (one multiplication, shared), the one with the most users (taken
    /// once, it spares all of them).
    MostUsed,
}

/// The magnitudes a node may take as its factor: numbers a few orders of magnitude beyond
/// any arm's masses, lengths and inertias, so that the products and quotients of a few of
/// them with a sum's coefficients stay far from overflow and underflow. A spec with extreme
/// values (a mass of 1e-320 kg) keeps those numbers where they are: divided by one, a
/// coefficient became infinite, and the emitted code returned NaN.
const HOISTABLE: std::ops::RangeInclusive<f64> = 1.0 / (1u64 << 60) as f64..=(1u64 << 60) as f64;

/// Whether `k` may be hoisted ([`HOISTABLE`]).
fn hoistable(k: f64) -> bool {
    HOISTABLE.contains(&k.abs())
}

/// Whether a number the rebuilt graph forms from nonzero ones can stand for them: a normal
/// number, far enough below overflow that a sum of a few of them stays finite. Where one
/// cannot, [`Graph::hoisted`] gives up rather than emit a coefficient rounded to 0 or ∞.
fn representable(x: f64) -> bool {
    x.is_normal() && x.abs() <= f64::MAX / (1u64 << 32) as f64
}

/// What the uses of a node seen so far scale it by.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Uses {
    /// All by this magnitude.
    Scaled(f64),
    /// By different magnitudes.
    Mixed,
}

/// The magnitude each use of each node seen so far scales it by, by id.
#[derive(Debug)]
struct Magnitudes(Vec<Vec<f64>>);

impl Magnitudes {
    /// No uses yet, for a graph of `len` nodes.
    fn new(len: usize) -> Self {
        Magnitudes(vec![Vec::new(); len])
    }

    fn record(&mut self, id: Id, scale: f64) {
        self.0[id.0 as usize].push(scale);
    }

    /// The magnitudes of the uses of `id` seen so far.
    fn of(&self, id: Id) -> &[f64] {
        &self.0[id.0 as usize]
    }

    /// What the uses of `id` scale it by, if it has any yet.
    fn uses(&self, id: Id) -> Option<Uses> {
        let all = self.of(id);
        let first = *all.first()?;
        Some(if all.iter().all(|&m| m == first) {
            Uses::Scaled(first)
        } else {
            Uses::Mixed
        })
    }
}

/// For a node whose uses scale it by different magnitudes: the one to take, that leaves the
/// most uses without a multiplication, counting each use it gives one (a use by 1); `None`
/// where no magnitude spares more than it costs.
fn most_spared(magnitudes: &[f64]) -> Option<f64> {
    let unscaled = magnitudes.iter().filter(|&&m| m == 1.0).count();
    let mut best: Option<(usize, f64)> = None;
    for &m in magnitudes {
        if m == 1.0 {
            continue;
        }
        let spared = magnitudes.iter().filter(|&&x| x == m).count();
        if spared > unscaled && best.is_none_or(|(b, _)| spared > b) {
            best = Some((spared, m));
        }
    }
    best.map(|(_, m)| m)
}

/// Whether a node can be computed already scaled at no cost: a sum (in its coefficients) or
/// a product (in one of its factors).
fn takes_factors(node: &Node) -> bool {
    matches!(node, Node::Sum { .. } | Node::Prod(_))
}

/// Whether a node can take the number all its uses scale it by: a sum or product that takes
/// it freely; with `scale_atoms`, also any product (one of its factors takes it, or it keeps
/// it as one multiplication that its users no longer make) and an atom ([`is_atom`]: one
/// multiplication, its image `k x` a scaled atom that products keep as a factor,
/// [`Graph::product_keeping`]).
/// Where what takes it ends up costing a multiplication it did not spare, compaction takes
/// the number back out ([`Graph::compact`]).
fn takes(graph: &Graph, node: &Node, scale_atoms: bool) -> bool {
    takes_freely(graph, node) || (scale_atoms && (matches!(node, Node::Prod(_)) || is_atom(node)))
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
    /// output's value is unchanged up to rounding. `None` where a coefficient of the new
    /// graph would not be a normal number of moderate size ([`representable`]: a spec with
    /// extreme values), so that no output is rounded to 0 or ∞.
    ///
    /// With `scale_atoms`, inputs, sines and the other atoms take numbers too (`h = k s₂`,
    /// one multiplication that the products sharing it no longer make); without, only sums
    /// and products take one. Neither is best for every function; the emitter tries both.
    ///
    /// With `mixed`, also a sum whose uses scale it by different magnitudes takes the one
    /// that spares the most of them ([`most_spared`]), the others then scaling it by their
    /// ratio to it, where every use is by a sum or a product (`0.2 h` and `0.4 h` become
    /// `h'` and `2 h'`, one multiplication fewer).
    pub fn hoisted(
        &self,
        outputs: &[Id],
        taker: Taker,
        scale_atoms: bool,
        mixed: bool,
    ) -> Option<(Graph, Vec<Id>)> {
        let nodes = self.reachable(outputs);
        let users = self.users(&nodes);
        let mut uses = Magnitudes::new(self.nodes.len());
        // Nodes an output or an atom uses as they are: they keep their value.
        let mut fixed = vec![false; self.nodes.len()];
        for &o in outputs {
            uses.record(o, 1.0);
            fixed[o.0 as usize] = true;
        }

        // Users come after what they use, so walking down the ids sees every use of a node
        // before the node: its factor is known when it is reached.
        // Each node's factor, by id; 1 for those not reached.
        let mut factor = vec![1.0; self.nodes.len()];
        for &id in nodes.iter().rev() {
            let k = match (self.node(id), uses.uses(id)) {
                (node, Some(Uses::Scaled(k))) if takes(self, node, scale_atoms) && hoistable(k) => {
                    k
                }
                (node @ Node::Sum { .. }, Some(Uses::Mixed))
                    if mixed && !fixed[id.0 as usize] && takes_freely(self, node) =>
                {
                    most_spared(uses.of(id))
                        .filter(|&m| hoistable(m))
                        .unwrap_or(1.0)
                }
                _ => 1.0,
            };
            factor[id.0 as usize] = k;
            match self.node(id) {
                Node::Sum { terms, .. } => {
                    for &(t, c) in terms {
                        uses.record(t, (k * c.get()).abs());
                    }
                }
                Node::Prod(factors) => {
                    // One factor takes the product's number: one already scaled by it
                    // elsewhere, else as `taker` says.
                    let free = |f: &&Id| !matches!(uses.uses(**f), Some(Uses::Mixed));
                    let taker = factors
                        .iter()
                        .find(|f| matches!(uses.uses(**f), Some(Uses::Scaled(s)) if s == k))
                        .or_else(|| match taker {
                            Taker::First => factors.iter().find(free),
                            Taker::MostUsed => factors
                                .iter()
                                .filter(free)
                                .filter(|f| takes(self, self.node(**f), scale_atoms))
                                .max_by_key(|f| {
                                    (
                                        takes_freely(self, self.node(**f)),
                                        users[f.0 as usize],
                                        std::cmp::Reverse(**f),
                                    )
                                }),
                        })
                        .copied();
                    for &f in factors {
                        uses.record(f, if Some(f) == taker { k } else { 1.0 });
                    }
                }
                _ => {
                    for op in self.operands(id) {
                        uses.record(op, 1.0);
                        fixed[op.0 as usize] = true;
                    }
                }
            }
        }
        let mut out = Graph::new();
        // Each node's image is its factor times its value.
        let mut map: Vec<Option<Id>> = vec![None; self.nodes.len()];
        let image = |map: &[Option<Id>], x: Id| map[x.0 as usize].expect("operands come first");
        let factor_of = |x: &Id| factor[x.0 as usize];
        for &id in &nodes {
            let k = factor_of(&id);
            let op = |x: Id| {
                debug_assert_eq!(factor_of(&x), 1.0, "an operand used unscaled");
                image(&map, x)
            };
            let new = match self.node(id) {
                Node::Prod(factors) => {
                    let mut rest = k;
                    let images: Vec<Id> = factors
                        .iter()
                        .map(|f| {
                            rest /= factor_of(f);
                            image(&map, *f)
                        })
                        .collect();
                    // An atom's image computed scaled stays a factor, shared.
                    let kept: Vec<Id> = factors
                        .iter()
                        .filter(|f| factor_of(f) != 1.0 && is_atom(self.node(**f)))
                        .map(|f| image(&map, *f))
                        .collect();
                    // The numbers the product will multiply together, as it will.
                    let mut coefficient = 1.0;
                    for &image in images.iter().filter(|i| !kept.contains(i)) {
                        coefficient *= out.product_parts(image).0;
                        if !representable(coefficient) {
                            return None;
                        }
                    }
                    if !representable(rest) || !representable(rest * coefficient) {
                        return None;
                    }
                    let p = out.product_keeping(&images, |image| kept.contains(&image));
                    out.scale(rest, p)
                }
                Node::Sum { terms, constant } => {
                    let terms: Vec<(Id, f64)> = terms
                        .iter()
                        .map(|&(t, c)| {
                            // An atom computed scaled is added as it is, not unscaled
                            // again: the products that share it compute it anyway.
                            let (term, inner) = if factor_of(&t) != 1.0 && is_atom(self.node(t)) {
                                (image(&map, t), 1.0)
                            } else {
                                out.scaled_term(image(&map, t))
                            };
                            (term, k * c.get() / factor_of(&t) * inner)
                        })
                        .collect();
                    // Every coefficient is nonzero (a zero one is no term): a zero here
                    // is one rounded away.
                    let scaled_constant = k * constant.get();
                    if terms.iter().any(|t| !representable(t.1))
                        || (constant.get() != 0.0 && !representable(scaled_constant))
                    {
                        return None;
                    }
                    out.factored_sum(scaled_constant, terms)
                }
                // What an atom uses is used unscaled: it is copied as it is, then scaled by
                // its own factor.
                Node::Const(c) => out.constant(c.get()),
                atom => {
                    let plain = out.copy_atom(atom, |x| op(*x));
                    out.scale(k, plain)
                }
            };
            map[id.0 as usize] = Some(new);
        }
        let outputs = outputs.iter().map(|&o| image(&map, o)).collect();
        Some((out, outputs))
    }
}
