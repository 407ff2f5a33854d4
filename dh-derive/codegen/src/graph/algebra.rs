//! Local algebra at construction: each constructor folds constants, drops zeros and unit
//! factors, orders commutative operands canonically and collects like terms.

use super::{Graph, Id, Node, Num};

impl Graph {
    /// `id` as a linear combination: its constant and its terms with their coefficients.
    /// A scaled term `c * t` is unwrapped to `(t, c)`; any other sum stays one term, so that
    /// a shared partial sum is not recomputed inside every sum that uses it.
    pub(super) fn linear_parts(&self, id: Id) -> (f64, Vec<(Id, f64)>) {
        match self.node(id) {
            Node::Const(c) => (c.get(), vec![]),
            Node::Sum { terms, constant } if terms.len() == 1 => {
                (constant.get(), vec![(terms[0].0, terms[0].1.get())])
            }
            _ => (0.0, vec![(id, 1.0)]),
        }
    }

    /// Builds the canonical node for `constant + Σ coeff * term`.
    pub(super) fn make_sum(&mut self, constant: f64, terms: Vec<(Id, f64)>) -> Id {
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
    pub(super) fn factored_sum(&mut self, constant: f64, terms: Vec<(Id, f64)>) -> Id {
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
        match self.node(a) {
            &Node::Const(c) => self.constant(k * c.get()),
            // A scaled term stays a scaled term; a longer sum becomes one scaled term.
            Node::Sum { terms, constant } if terms.len() == 1 => {
                let (constant, term) = (constant.get(), (terms[0].0, terms[0].1.get()));
                self.make_sum(k * constant, vec![(term.0, k * term.1)])
            }
            _ => self.make_sum(0.0, vec![(a, k)]),
        }
    }

    /// The coefficient and the factors of `id` as a product.
    pub(super) fn product_parts(&self, id: Id) -> (f64, Vec<Id>) {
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
        self.product_keeping(items, |_| false)
    }

    /// `Π items`, as [`Graph::product`] but with every item that is a scaled atom (see
    /// [`Graph::is_scaled_atom`]) and for which `keep` holds left a factor as it is, not
    /// unwrapped into the product's number: `q̇₂ h` with `h = k s₂` computed once and shared
    /// by every product that uses it, where [`Graph::product`] would make each `k (q̇₂ s₂)`.
    pub(super) fn product_keeping(&mut self, items: &[Id], keep: impl Fn(Id) -> bool) -> Id {
        let mut k = 1.0;
        let mut factors = Vec::new();
        for &item in items {
            if keep(item) && self.is_scaled_atom(item) {
                factors.push(item);
                continue;
            }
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

    /// Whether `id` is a scaled atom: `k x` with `k ≠ ±1` and `x` neither a number, a sum nor
    /// a product (an input, a sine, a square root, …). Only hoisting makes one a factor of a
    /// product ([`Graph::product_keeping`]); [`Graph::product`] takes its number out.
    pub(super) fn is_scaled_atom(&self, id: Id) -> bool {
        match self.node(id) {
            Node::Sum { terms, constant } if terms.len() == 1 && constant.get() == 0.0 => {
                terms[0].1.get().abs() != 1.0 && is_atom(self.node(terms[0].0))
            }
            _ => false,
        }
    }

    /// `a * b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        self.product(&[a, b])
    }

    /// `a / b`. A denominator that is the constant zero (a pivot of a mass matrix singular by
    /// construction) stays a division: folding it would make an infinite constant, which no
    /// literal can hold; the code that divides by a pivot guards it.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let Some(d) = self.as_const(b)
            && d != 0.0
        {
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
            // A negative number's root is NaN, which no constant holds: it stays a node.
            Some(v) if v >= 0.0 => self.constant(v.sqrt()),
            _ => self.intern(Node::Sqrt(a)),
        }
    }

    /// `sign(a)`: 1, -1 or 0.
    pub fn sign(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(v) => self.constant(super::sign(v)),
            None => self.intern(Node::Sign(a)),
        }
    }

    /// `atan2(y, x)`.
    ///
    /// Where the graph already has the angle of `(-x, -y)`, of `(x, -y)` or of `(-x, y)`, this
    /// one is that angle turned by half a turn, negated, or both: one addition at most, where
    /// an arc tangent is the dearest operation a closed form has (its wrist's second solution
    /// is the first's `q4 ± π, -q5, q6 ± π`; a planar elbow's is `-q2`).
    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        if let (Some(y), Some(x)) = (self.as_const(y), self.as_const(x)) {
            return self.constant(y.atan2(x));
        }
        let (neg_y, neg_x) = (self.neg(y), self.neg(x));
        if let Some(opposite) = self.lookup(&Node::Atan2(neg_y, neg_x)) {
            return self.half_turn(opposite);
        }
        // atan2 is odd in y, signed zeros included: atan2(-y, x) = -atan2(y, x), and
        // atan2(y, -x) = atan2(-(-y), -x), the half turn of -atan2(-y, x).
        if let Some(mirrored) = self.lookup(&Node::Atan2(neg_y, x)) {
            return self.neg(mirrored);
        }
        if let Some(mirrored) = self.lookup(&Node::Atan2(y, neg_x)) {
            let negated = self.neg(mirrored);
            return self.half_turn(negated);
        }
        self.intern(Node::Atan2(y, x))
    }

    /// `a` turned by half a turn, in `(-π, π]` ([`super::half_turn`]).
    pub fn half_turn(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(v) => self.constant(super::half_turn(v)),
            None => self.intern(Node::HalfTurn(a)),
        }
    }

    /// `square` clamped at zero within its tolerance of `scale` ([`Node::Clamped`]).
    pub fn clamped(&mut self, square: Id, scale: Id) -> Id {
        let folded = match (self.as_const(square), self.as_const(scale)) {
            (Some(a), Some(b)) => Some(super::clamped(a, b)),
            _ => None,
        };
        match folded {
            // Out of reach everywhere, NaN, which no constant holds: it stays a node.
            Some(v) if !v.is_nan() => self.constant(v),
            _ => self.intern(Node::Clamped(square, scale)),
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

    /// A number or an atom of another graph ([`is_atom`]), its operands mapped into this one by
    /// `map`: how compaction, hoisting and factoring copy what they do not rebuild.
    pub(super) fn copy_atom(&mut self, node: &Node, map: impl Fn(&Id) -> Id) -> Id {
        match node {
            Node::Const(c) => self.constant(c.get()),
            Node::Rounding(c, p) => self.rounding(c.get(), *p),
            Node::Var(v) => self.var(v.kind, v.index),
            Node::Sin(a) => self.sin(map(a)),
            Node::Cos(a) => self.cos(map(a)),
            Node::Sqrt(a) => self.sqrt(map(a)),
            Node::Sign(a) => self.sign(map(a)),
            Node::Atan2(y, x) => self.atan2(map(y), map(x)),
            Node::HalfTurn(a) => self.half_turn(map(a)),
            Node::Clamped(a, b) => self.clamped(map(a), map(b)),
            Node::Div(a, b) => self.div(map(a), map(b)),
            Node::Sum { .. } | Node::Prod(_) => unreachable!("sums and products are rebuilt"),
        }
    }
}

/// Whether a node is an atom: anything but a number, a sum or a product (an input, a sine, a
/// square root, …).
pub(super) fn is_atom(node: &Node) -> bool {
    !matches!(node, Node::Const(_) | Node::Sum { .. } | Node::Prod(_))
}

/// Like terms collected: sorted by term, coefficients of a repeated term added, zeros dropped.
pub(super) fn collect_terms(mut terms: Vec<(Id, f64)>) -> Vec<(Id, f64)> {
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

/// A sum's terms collected as they are added: each term's coefficient, the terms in the order
/// they first came, and the counts its cost needs. So what adding more terms would cost is
/// known from those terms alone, where collecting the whole sum again for each question made
/// compacting a sum of `k` sums `O(k²)`.
#[derive(Debug, Default)]
pub(super) struct CollectedSum {
    coefficients: rustc_hash::FxHashMap<Id, f64>,
    order: Vec<Id>,
    /// Terms whose coefficient is not zero.
    nonzero: usize,
    /// Of those, the ones whose coefficient is not ±1 (a multiplication each).
    scaled: usize,
}

/// What a sum of `terms` terms costs as emitted, `scaled` of them by a coefficient other than
/// ±1: an addition fewer than its terms, one for a constant, a multiplication per scaled term.
/// Nothing for no terms.
pub(super) fn sum_cost(terms: usize, constant: f64, scaled: usize) -> usize {
    if terms == 0 {
        return 0;
    }
    terms - 1 + usize::from(constant != 0.0) + scaled
}

/// `(terms, scaled)` as counted by [`CollectedSum`] once a term's coefficient goes from
/// `before` (none: a new term) to `after`.
fn recounted((terms, scaled): (usize, usize), before: Option<f64>, after: f64) -> (usize, usize) {
    let counts = |c: f64| {
        (
            usize::from(c != 0.0),
            usize::from(c != 0.0 && c.abs() != 1.0),
        )
    };
    let (was, was_scaled) = counts(before.unwrap_or(0.0));
    let (is, is_scaled) = counts(after);
    (terms + is - was, scaled + is_scaled - was_scaled)
}

impl CollectedSum {
    /// `term`'s coefficient after `c` more of it: added to what it has, in the order added
    /// (as collecting the terms in that order would add them).
    fn after(&self, term: Id, c: f64) -> (Option<f64>, f64) {
        let before = self.coefficients.get(&term).copied();
        (before, before.map_or(c, |b| b + c))
    }

    /// Adds `c` times `term`.
    pub(super) fn add(&mut self, term: Id, c: f64) {
        let (before, after) = self.after(term, c);
        (self.nonzero, self.scaled) = recounted((self.nonzero, self.scaled), before, after);
        if before.is_none() {
            self.order.push(term);
        }
        self.coefficients.insert(term, after);
    }

    /// What the sum would cost as emitted ([`sum_cost`]) with `constant` and `more` added,
    /// each of `more`'s terms at most once (a canonical sum's terms are distinct).
    pub(super) fn cost_with(&self, constant: f64, more: &[(Id, f64)]) -> usize {
        let mut counts = (self.nonzero, self.scaled);
        for &(term, c) in more {
            let (before, after) = self.after(term, c);
            counts = recounted(counts, before, after);
        }
        sum_cost(counts.0, constant, counts.1)
    }

    /// The terms with their coefficients, in the order they first came (zeros included).
    pub(super) fn into_terms(self) -> Vec<(Id, f64)> {
        let coefficients = self.coefficients;
        self.order
            .into_iter()
            .map(|t| (t, coefficients[&t]))
            .collect()
    }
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
