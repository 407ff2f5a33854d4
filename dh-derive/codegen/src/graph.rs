//! The expression DAG: an arena of hash-consed nodes, one per distinct subexpression.
//!
//! Nodes are built only through [`Graph`]'s constructors, which apply local algebra as they go:
//! constant folding, `0`/`1`/`-1` elimination, canonical operand order for sums and products,
//! and collection of like terms (`x + 2x = 3x`, `x - x = 0`). Because a node is created only
//! after its operands, ids are a topological order: evaluation and emission walk them upward.
//!
//! Sums are linear combinations `c0 + Σ c_k t_k` of distinct terms; a sum used as an operand of
//! another sum is not flattened into it, so a partial sum shared by several expressions is
//! computed once. Products are flattened (they are cheap and flattening finds more sharing).

use std::collections::HashMap;

/// A node's index in its graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// The kind of an input variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VarKind {
    /// Joint position `q`.
    Q,
    /// Joint velocity `qd`.
    Qd,
    /// Joint acceleration `qdd`.
    Qdd,
    /// Joint torque `tau`.
    Tau,
}

/// An input variable: a kind and a joint index (0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var {
    /// The kind.
    pub kind: VarKind,
    /// The joint (0-based).
    pub index: usize,
}

/// A finite `f64` held by its bits, so nodes can be hashed; `-0.0` is stored as `0.0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Num(u64);

impl Num {
    /// Wraps a finite value.
    pub fn new(v: f64) -> Num {
        debug_assert!(v.is_finite(), "non-finite constant {v}");
        Num(if v == 0.0 {
            0.0f64.to_bits()
        } else {
            v.to_bits()
        })
    }
    /// The value.
    pub fn get(self) -> f64 {
        f64::from_bits(self.0)
    }
}

/// One distinct subexpression.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Node {
    /// A number.
    Const(Num),
    /// An input.
    Var(Var),
    /// `sin` of an angle expression.
    Sin(Id),
    /// `cos` of an angle expression.
    Cos(Id),
    /// `constant + Σ coeff * term`: at least one term, terms distinct and sorted, no zero
    /// coefficient, and not a lone term with coefficient 1 and no constant.
    Sum {
        /// `(term, coefficient)`, sorted by term.
        terms: Vec<(Id, Num)>,
        /// The constant part.
        constant: Num,
    },
    /// A product of two or more non-constant, non-product factors, sorted, repeats kept.
    Prod(Vec<Id>),
    /// `numerator / denominator`.
    Div(Id, Id),
    /// Square root.
    Sqrt(Id),
}

/// The arena.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    derivatives: HashMap<(Id, Direction), Id>,
}

/// A direction of differentiation: `∂/∂var`, or the time derivative along the joint motion
/// (`dq/dt = qd`, `dqd/dt = qdd`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// The partial derivative in one variable.
    Partial(Var),
    /// `d/dt` with `dq_i/dt = qd_i` and `dqd_i/dt = qdd_i`.
    Time,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.0 as usize]
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("fewer than 2^32 nodes"));
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        id
    }

    /// A constant.
    pub fn constant(&mut self, v: f64) -> Id {
        self.intern(Node::Const(Num::new(v)))
    }

    /// An input variable.
    pub fn var(&mut self, kind: VarKind, index: usize) -> Id {
        self.intern(Node::Var(Var { kind, index }))
    }

    /// The value of a constant node.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(n) => Some(n.get()),
            _ => None,
        }
    }

    /// Whether `id` is the constant `v`.
    pub fn is(&self, id: Id, v: f64) -> bool {
        self.as_const(id) == Some(v)
    }

    /// `id` as a linear combination: its constant and its terms with their coefficients.
    /// A scaled term `c * t` is unwrapped to `(t, c)`; any other sum stays one term, so that
    /// a shared partial sum is not recomputed inside every sum that uses it.
    fn linear_parts(&self, id: Id) -> (f64, Vec<(Id, f64)>) {
        match self.node(id) {
            Node::Const(c) => (c.get(), vec![]),
            Node::Sum { terms, constant } if terms.len() == 1 => {
                (constant.get(), vec![(terms[0].0, terms[0].1.get())])
            }
            _ => (0.0, vec![(id, 1.0)]),
        }
    }

    /// Builds the canonical node for `constant + Σ coeff * term`.
    fn make_sum(&mut self, constant: f64, terms: Vec<(Id, f64)>) -> Id {
        let merged = collect_terms(terms);
        match merged.as_slice() {
            [] => self.constant(constant),
            [(t, c)] if *c == 1.0 && constant == 0.0 => *t,
            // A sum and its negation are one node: a sum is stored with its first term
            // positive, and one that would start negative is the negation (a scaled term, free)
            // of one that does. So `a - b` and `b - a`, `x + k` and `-x - k`, share their
            // additions.
            [(_, c), ..] if *c < 0.0 && (merged.len() > 1 || constant != 0.0) => {
                let terms = merged.into_iter().map(|(t, c)| (t, Num::new(-c))).collect();
                let positive = self.intern(Node::Sum {
                    terms,
                    constant: Num::new(-constant),
                });
                self.intern(Node::Sum {
                    terms: vec![(positive, Num::new(-1.0))],
                    constant: Num::new(0.0),
                })
            }
            _ => {
                let terms = merged.into_iter().map(|(t, c)| (t, Num::new(c))).collect();
                self.intern(Node::Sum {
                    terms,
                    constant: Num::new(constant),
                })
            }
        }
    }

    /// `constant + Σ coeff * term` with terms sharing a coefficient magnitude other than 1
    /// grouped: `k a + k b - k c` becomes `k (a + b - c)`, one multiplication instead of three.
    fn factored_sum(&mut self, constant: f64, terms: Vec<(Id, f64)>) -> Id {
        let collected = collect_terms(terms);
        let mut groups: Vec<(f64, Vec<(Id, f64)>)> = Vec::new();
        let mut rest = Vec::new();
        for (t, c) in collected {
            let m = c.abs();
            if m == 1.0 {
                rest.push((t, c));
                continue;
            }
            match groups.iter_mut().find(|g| g.0 == m) {
                Some(g) => g.1.push((t, c.signum())),
                None => groups.push((m, vec![(t, c.signum())])),
            }
        }
        for (m, members) in groups {
            if members.len() == 1 {
                rest.push((members[0].0, m * members[0].1));
            } else {
                let inner = self.make_sum(0.0, members);
                let (inner, sign) = self.scaled_term(inner);
                rest.push((inner, m * sign));
            }
        }
        self.make_sum(constant, rest)
    }

    /// A scaled term `k * t` (the negation of a sum, say) as `(t, k)`; any other node as
    /// `(id, 1)`.
    pub(crate) fn scaled_term(&self, id: Id) -> (Id, f64) {
        match self.node(id) {
            Node::Sum { terms, constant } if terms.len() == 1 && constant.get() == 0.0 => {
                (terms[0].0, terms[0].1.get())
            }
            _ => (id, 1.0),
        }
    }

    /// `Σ items`.
    pub fn sum(&mut self, items: &[Id]) -> Id {
        let mut constant = 0.0;
        let mut terms = Vec::new();
        for &item in items {
            let (c, t) = self.linear_parts(item);
            constant += c;
            terms.extend(t);
        }
        self.make_sum(constant, terms)
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        self.sum(&[a, b])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.sum(&[a, nb])
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        self.scale(-1.0, a)
    }

    /// `k * a` for a number `k`.
    pub fn scale(&mut self, k: f64, a: Id) -> Id {
        if k == 0.0 {
            return self.constant(0.0);
        }
        match self.node(a).clone() {
            Node::Const(c) => self.constant(k * c.get()),
            // A scaled term stays a scaled term; a longer sum becomes one scaled term.
            Node::Sum { terms, constant } if terms.len() == 1 => {
                self.make_sum(k * constant.get(), vec![(terms[0].0, k * terms[0].1.get())])
            }
            _ => self.make_sum(0.0, vec![(a, k)]),
        }
    }

    /// The coefficient and the factors of `id` as a product.
    fn product_parts(&self, id: Id) -> (f64, Vec<Id>) {
        match self.node(id) {
            Node::Const(c) => (c.get(), vec![]),
            Node::Sum { terms, constant } if terms.len() == 1 && constant.get() == 0.0 => {
                let (k, f) = self.product_parts(terms[0].0);
                (k * terms[0].1.get(), f)
            }
            _ => (1.0, vec![id]),
        }
    }

    /// `Π items`.
    pub fn product(&mut self, items: &[Id]) -> Id {
        let mut k = 1.0;
        let mut factors = Vec::new();
        for &item in items {
            let (c, f) = self.product_parts(item);
            k *= c;
            factors.extend(f);
        }
        if k == 0.0 {
            return self.constant(0.0);
        }
        factors.sort();
        let core = match factors.len() {
            0 => return self.constant(k),
            1 => factors[0],
            _ => self.intern(Node::Prod(factors)),
        };
        self.scale(k, core)
    }

    /// `a * b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        self.product(&[a, b])
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let Some(d) = self.as_const(b) {
            return self.scale(1.0 / d, a);
        }
        if a == b {
            return self.constant(1.0);
        }
        if self.is(a, 0.0) {
            return a;
        }
        self.intern(Node::Div(a, b))
    }

    /// `sqrt(a)`.
    pub fn sqrt(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(v) => self.constant(v.sqrt()),
            None => self.intern(Node::Sqrt(a)),
        }
    }

    /// `sin(a)`.
    pub fn sin(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(v) => self.constant(exact_sin(v)),
            None => self.intern(Node::Sin(a)),
        }
    }

    /// `cos(a)`.
    pub fn cos(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(v) => self.constant(exact_cos(v)),
            None => self.intern(Node::Cos(a)),
        }
    }

    /// The derivative of `id` in direction `dir`, memoised on the graph.
    pub fn derivative(&mut self, id: Id, dir: Direction) -> Id {
        if let Some(&d) = self.derivatives.get(&(id, dir)) {
            return d;
        }
        let d = match self.node(id).clone() {
            Node::Const(_) => self.constant(0.0),
            Node::Var(v) => match dir {
                Direction::Partial(w) if w == v => self.constant(1.0),
                Direction::Partial(_) => self.constant(0.0),
                Direction::Time => match v.kind {
                    VarKind::Q => self.var(VarKind::Qd, v.index),
                    VarKind::Qd => self.var(VarKind::Qdd, v.index),
                    // Accelerations and torques are held constant.
                    VarKind::Qdd | VarKind::Tau => self.constant(0.0),
                },
            },
            Node::Sin(a) => {
                let da = self.derivative(a, dir);
                let c = self.cos(a);
                self.mul(c, da)
            }
            Node::Cos(a) => {
                let da = self.derivative(a, dir);
                let s = self.sin(a);
                let p = self.mul(s, da);
                self.neg(p)
            }
            Node::Sum { terms, .. } => {
                let parts: Vec<Id> = terms
                    .iter()
                    .map(|&(t, c)| {
                        let dt = self.derivative(t, dir);
                        self.scale(c.get(), dt)
                    })
                    .collect();
                self.sum(&parts)
            }
            Node::Prod(factors) => {
                let mut parts = Vec::new();
                for i in 0..factors.len() {
                    // Repeated factors: differentiate each occurrence once, the rest unchanged.
                    let df = self.derivative(factors[i], dir);
                    if self.is(df, 0.0) {
                        continue;
                    }
                    let mut rest: Vec<Id> = factors
                        .iter()
                        .enumerate()
                        .filter(|&(j, _)| j != i)
                        .map(|(_, &f)| f)
                        .collect();
                    rest.push(df);
                    parts.push(self.product(&rest));
                }
                self.sum(&parts)
            }
            Node::Div(a, b) => {
                let (da, db) = (self.derivative(a, dir), self.derivative(b, dir));
                // (da b - a db) / b² = da / b - (a / b) (db / b)
                let q = self.div(a, b);
                let t1 = self.div(da, b);
                let r = self.div(db, b);
                let t2 = self.mul(q, r);
                self.sub(t1, t2)
            }
            Node::Sqrt(a) => {
                let da = self.derivative(a, dir);
                let two_root = self.scale(2.0, id);
                self.div(da, two_root)
            }
        };
        self.derivatives.insert((id, dir), d);
        d
    }

    /// Evaluates `outputs` (and only the nodes they depend on) with the inputs given by
    /// `input`.
    pub fn evaluate(&self, outputs: &[Id], input: &dyn Fn(Var) -> f64) -> Vec<f64> {
        let upto = outputs.iter().map(|i| i.0 as usize + 1).max().unwrap_or(0);
        let mut values = vec![f64::NAN; upto];
        for Id(k) in self.reachable(outputs) {
            let k = k as usize;
            values[k] = match &self.nodes[k] {
                Node::Const(c) => c.get(),
                Node::Var(v) => input(*v),
                Node::Sin(a) => values[a.0 as usize].sin(),
                Node::Cos(a) => values[a.0 as usize].cos(),
                Node::Sum { terms, constant } => {
                    terms.iter().fold(constant.get(), |acc, (t, c)| {
                        acc + c.get() * values[t.0 as usize]
                    })
                }
                Node::Prod(f) => f.iter().map(|t| values[t.0 as usize]).product(),
                Node::Div(a, b) => values[a.0 as usize] / values[b.0 as usize],
                Node::Sqrt(a) => values[a.0 as usize].sqrt(),
            };
        }
        outputs.iter().map(|o| values[o.0 as usize]).collect()
    }

    /// A new graph holding only what `outputs` need, with every sum that is used once merged
    /// into the sum that uses it and like terms collected again: `a x + (b x + y)` becomes
    /// `(a + b) x + y`. Returns the graph and the outputs' ids in it.
    ///
    /// Merging a sum used once, with coefficient ±1, costs no operation (its additions move
    /// into its user), so the pass only ever removes work. It is done per function, because what is used once depends
    /// on which outputs are emitted together.
    pub fn compact(&self, outputs: &[Id]) -> (Graph, Vec<Id>) {
        let nodes = self.reachable(outputs);
        let mut uses: HashMap<Id, usize> = HashMap::new();
        for &id in &nodes {
            for op in self.operands(id) {
                *uses.entry(op).or_default() += 1;
            }
        }
        for &o in outputs {
            *uses.entry(o).or_default() += 1;
        }
        let mut out = Graph::new();
        let mut map: HashMap<Id, Id> = HashMap::new();
        for &id in &nodes {
            let new = match self.node(id).clone() {
                Node::Const(c) => out.constant(c.get()),
                Node::Var(v) => out.var(v.kind, v.index),
                Node::Sin(a) => out.sin(map[&a]),
                Node::Cos(a) => out.cos(map[&a]),
                Node::Sqrt(a) => out.sqrt(map[&a]),
                Node::Div(a, b) => out.div(map[&a], map[&b]),
                Node::Prod(f) => {
                    let f: Vec<Id> = f.iter().map(|x| map[x]).collect();
                    out.product(&f)
                }
                Node::Sum { terms, constant } => {
                    let mut k = constant.get();
                    let mut merged: Vec<(Id, f64)> = Vec::new();
                    for (t, c) in terms {
                        let (nt, factor) = out.scaled_term(map[&t]);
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
                            let merge = if uses.get(&t) == Some(&1) {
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
            map.insert(id, new);
        }
        let outputs = outputs.iter().map(|o| map[o]).collect();
        (out, outputs)
    }

    /// Every node `outputs` depend on, in topological (id) order.
    pub fn reachable(&self, outputs: &[Id]) -> Vec<Id> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.0 as usize], true) {
                continue;
            }
            stack.extend(self.operands(id));
        }
        (0..self.nodes.len())
            .filter(|&k| seen[k])
            .map(|k| Id(k as u32))
            .collect()
    }

    /// The direct operands of a node.
    pub fn operands(&self, id: Id) -> Vec<Id> {
        match self.node(id) {
            Node::Const(_) | Node::Var(_) => vec![],
            Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) => vec![*a],
            Node::Sum { terms, .. } => terms.iter().map(|t| t.0).collect(),
            Node::Prod(f) => f.clone(),
            Node::Div(a, b) => vec![*a, *b],
        }
    }
}

/// Like terms collected: sorted by term, coefficients of a repeated term added, zeros dropped.
fn collect_terms(mut terms: Vec<(Id, f64)>) -> Vec<(Id, f64)> {
    terms.sort_by_key(|t| t.0);
    let mut merged: Vec<(Id, f64)> = Vec::with_capacity(terms.len());
    for (t, c) in terms {
        match merged.last_mut() {
            Some((last, lc)) if *last == t => *lc += c,
            _ => merged.push((t, c)),
        }
    }
    merged.retain(|(_, c)| *c != 0.0);
    merged
}

/// What a sum costs as emitted: additions plus multiplications by coefficients other than ±1.
fn sum_cost(constant: f64, terms: &[(Id, f64)]) -> usize {
    let terms = collect_terms(terms.to_vec());
    if terms.is_empty() {
        return 0;
    }
    terms.len() - 1
        + usize::from(constant != 0.0)
        + terms.iter().filter(|t| t.1.abs() != 1.0).count()
}

/// Angles within this of a multiple of π/2 are taken to be exactly that multiple, so that
/// `cos(π/2)` is 0 rather than the 6e-17 left by rounding π/2 to an `f64`.
pub const RIGHT_ANGLE_SNAP: f64 = 1e-12;

fn quarter_turns(v: f64) -> Option<i64> {
    let k = (v / std::f64::consts::FRAC_PI_2).round();
    ((v - k * std::f64::consts::FRAC_PI_2).abs() < RIGHT_ANGLE_SNAP).then_some(k as i64)
}

/// `sin(v)`, exact at multiples of π/2.
pub fn exact_sin(v: f64) -> f64 {
    match quarter_turns(v).map(|k| k.rem_euclid(4)) {
        Some(0) | Some(2) => 0.0,
        Some(1) => 1.0,
        Some(3) => -1.0,
        _ => v.sin(),
    }
}

/// `cos(v)`, exact at multiples of π/2.
pub fn exact_cos(v: f64) -> f64 {
    match quarter_turns(v).map(|k| k.rem_euclid(4)) {
        Some(1) | Some(3) => 0.0,
        Some(0) => 1.0,
        Some(2) => -1.0,
        _ => v.cos(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_algebra() {
        let mut g = Graph::new();
        let x = g.var(VarKind::Q, 0);
        let y = g.var(VarKind::Q, 1);
        let zero = g.constant(0.0);
        let one = g.constant(1.0);
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(x, one), x);
        let x0 = g.mul(x, zero);
        assert!(g.is(x0, 0.0));
        let xmx = g.sub(x, x);
        assert!(g.is(xmx, 0.0));
        // Canonical order: x + y and y + x are one node; x*y and y*x too.
        let (xpy, ypx) = (g.add(x, y), g.add(y, x));
        assert_eq!(xpy, ypx);
        let xy = g.mul(x, y);
        assert_eq!(xy, g.mul(y, x));
        // Like terms: x + 2x = 3x.
        let two_x = g.scale(2.0, x);
        let three_x = g.add(x, two_x);
        assert_eq!(three_x, g.scale(3.0, x));
        // Constant folding.
        let (a, b) = (g.constant(2.0), g.constant(3.5));
        let ab = g.mul(a, b);
        assert!(g.is(ab, 7.0));
        // (-x)(-y) = xy.
        let (nx, ny) = (g.neg(x), g.neg(y));
        assert_eq!(g.mul(nx, ny), xy);
        // A sum and its negation share one node: y - x is -(x - y), and -x - 3 is -(x + 3).
        let (xmy, ymx) = (g.sub(x, y), g.sub(y, x));
        assert_eq!(ymx, g.neg(xmy));
        assert_eq!(g.neg(ymx), xmy);
        let three = g.constant(3.0);
        let xp3 = g.add(x, three);
        let nxm3 = g.sub(nx, three);
        assert_eq!(nxm3, g.neg(xp3));
        let v = |id| g.evaluate(&[id], &|var: Var| if var.index == 0 { 2.0 } else { 5.0 })[0];
        assert_eq!((v(ymx), v(xmy), v(nxm3)), (3.0, -3.0, -5.0));
    }

    #[test]
    fn right_angles_are_exact() {
        assert_eq!(exact_cos(std::f64::consts::FRAC_PI_2), 0.0);
        assert_eq!(exact_sin(-std::f64::consts::FRAC_PI_2), -1.0);
        assert_eq!(exact_cos(std::f64::consts::PI), -1.0);
        assert_eq!(exact_sin(0.3), 0.3f64.sin());
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mut g = Graph::new();
        let (x, y) = (g.var(VarKind::Q, 0), g.var(VarKind::Q, 1));
        let s = g.add(x, y);
        let sin = g.sin(s);
        let xy = g.mul(x, sin);
        let root = g.sqrt(xy);
        let f = g.div(root, y);
        let dfx = g.derivative(
            f,
            Direction::Partial(Var {
                kind: VarKind::Q,
                index: 0,
            }),
        );
        let at = |x0: f64, y0: f64| move |v: Var| if v.index == 0 { x0 } else { y0 };
        let h = 1e-6;
        let fd = (g.evaluate(&[f], &at(0.4 + h, 0.7))[0] - g.evaluate(&[f], &at(0.4 - h, 0.7))[0])
            / (2.0 * h);
        let exact = g.evaluate(&[dfx], &at(0.4, 0.7))[0];
        assert!((fd - exact).abs() < 1e-8, "{fd} vs {exact}");
    }
}
