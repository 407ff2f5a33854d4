//! The expression DAG: an arena of hash-consed nodes, one per distinct subexpression.
//!
//! Nodes are built only through [`Graph`]'s constructors, which apply local algebra as they go:
//! constant folding, `0`/`1`/`-1` elimination, canonical operand order for sums and products,
//! and collection of like terms (`x + 2x = 3x`, `x - x = 0`). Because a node is created only
//! after its operands, ids are a topological order: evaluation and emission walk them upward.
//!
//! Sums are linear combinations `c0 + Σ c_k t_k` of distinct terms; a sum used as an operand of
//! another sum is not flattened into it, so a partial sum shared by several expressions is
//! computed once. A product used as a factor of another stays one factor too
//! (`(x y) z`); factoring ([`Graph::factored`]) opens those its term alone uses.

use rustc_hash::FxHashMap;

mod algebra;
mod compact;
mod derivative;
mod factor;
mod hoist;
#[cfg(test)]
mod tests;

pub use algebra::{exact_cos, exact_sin};
pub use derivative::Direction;
pub use hoist::Taker;

/// 1 above zero, -1 below, 0 at zero (and NaN for NaN): unlike `f64::signum`, which gives 1
/// at zero.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}

/// `a` turned by half a turn, in `(-π, π]` for `a` in it: `a - π` where `a`'s sign is
/// positive, `a + π` where negative. So `atan2(-y, -x)` from `atan2(y, x)`, zeros included
/// (`+0` gives `-π`, `-0` gives `π`), within an ulp.
pub fn half_turn(a: f64) -> f64 {
    a - core::f64::consts::PI.copysign(a)
}

/// `square` clamped at zero within its tolerance of `scale` (see [`Node::Clamped`]), as the
/// generated code computes it in `f64`.
pub fn clamped(square: f64, scale: f64) -> f64 {
    dh_model::__private::Value::<f64, false>(square)
        .clamped(dh_model::__private::Value(scale))
        .get()
}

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
    /// A base parameter (its index among the base parameters, not a joint).
    Base,
    /// An entry of a target pose, a `Matrix4` (its column-major index, 0 to 15).
    Pose,
    /// A coordinate of a target position, a `Vector3` (0 to 2).
    Position,
    /// The sign of one two-way choice of a closed form's branch: +1 where bit `index` of the
    /// branch's number is clear (the first solution), −1 where it is set.
    Branch,
}

impl VarKind {
    /// How many values an input of this kind has, for `n` joints and `base` base parameters.
    pub fn length(self, n: usize, base: usize) -> usize {
        match self {
            VarKind::Q | VarKind::Qd | VarKind::Qdd | VarKind::Tau => n,
            VarKind::Base => base,
            VarKind::Pose => 16,
            VarKind::Position => 3,
            VarKind::Branch => 3,
        }
    }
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
    /// `(x, power)`: a number of the scalar's precision, `x (ε_T / ε_f64)^power` with `ε_T`
    /// the scalar's machine epsilon: `x` in `f64` (and here), `x 2^(29 power)` in `f32`. A
    /// number set against rounding (a closed form's lean, which must outweigh the rounding of
    /// what it leans, and stay far below its digits); never folded with other numbers.
    Rounding(Num, i8),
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
    /// A product of two or more non-constant factors, sorted, repeats kept; a factor may be
    /// a product itself.
    Prod(Vec<Id>),
    /// `numerator / denominator`.
    Div(Id, Id),
    /// Square root.
    Sqrt(Id),
    /// The sign: 1 above zero, -1 below, 0 at zero (Coulomb friction's direction).
    Sign(Id),
    /// `atan2(y, x)`, the angle of `(x, y)` in `(-π, π]`: the joint angles of a closed-form
    /// inverse kinematics.
    Atan2(Id, Id),
    /// An angle in `(-π, π]` turned by half a turn, back into `(-π, π]`: `atan2(-y, -x)`
    /// from `atan2(y, x)` (a closed form's second wrist solution), one addition where the
    /// arc tangent would be a second.
    HalfTurn(Id),
    /// `(square, scale)`: a square that rounding may have put just below zero, taken as zero
    /// there. Itself where it is not below zero; zero where it is below by no more than a few
    /// hundred roundings of `scale` (`dh_runtime`'s `CLAMP_TOLERANCE` machine epsilons of the
    /// scalar, times `scale`); NaN further below, or where either is NaN. The square under a
    /// closed form's root where its two solutions meet (an elbow stretched straight).
    Clamped(Id, Id),
}

/// The arena.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    index: FxHashMap<Node, Id>,
    derivatives: FxHashMap<(Id, Direction), Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.0 as usize]
    }

    /// The id of `node` if the graph holds it: a hash lookup, as egg's `lookup`, instead of a
    /// scan of the nodes.
    pub fn lookup(&self, node: &Node) -> Option<Id> {
        self.index.get(node).copied()
    }

    pub(crate) fn intern(&mut self, node: Node) -> Id {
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

    /// A number of the scalar's precision ([`Node::Rounding`]); a plain constant for
    /// `power` 0.
    pub fn rounding(&mut self, x: f64, power: i8) -> Id {
        if power == 0 {
            return self.constant(x);
        }
        self.intern(Node::Rounding(Num::new(x), power))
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

    /// Evaluates `outputs` (and only the nodes they depend on) with the inputs given by
    /// `input`.
    pub fn evaluate(&self, outputs: &[Id], input: &dyn Fn(Var) -> f64) -> Vec<f64> {
        let upto = outputs.iter().map(|i| i.0 as usize + 1).max().unwrap_or(0);
        let mut values = vec![f64::NAN; upto];
        for Id(k) in self.reachable(outputs) {
            let k = k as usize;
            values[k] = match &self.nodes[k] {
                Node::Const(c) | Node::Rounding(c, _) => c.get(),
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
                Node::Sign(a) => sign(values[a.0 as usize]),
                Node::Atan2(y, x) => values[y.0 as usize].atan2(values[x.0 as usize]),
                Node::HalfTurn(a) => half_turn(values[a.0 as usize]),
                Node::Clamped(a, b) => clamped(values[a.0 as usize], values[b.0 as usize]),
            };
        }
        outputs.iter().map(|o| values[o.0 as usize]).collect()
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

    /// How many of `nodes` use each node as an operand, by id (a table as long as the graph).
    pub fn users(&self, nodes: &[Id]) -> Vec<usize> {
        let mut users = vec![0; self.nodes.len()];
        for &id in nodes {
            for op in self.operands(id) {
                users[op.0 as usize] += 1;
            }
        }
        users
    }

    /// The direct operands of a node, in order.
    pub fn operands(&self, id: Id) -> Operands<'_> {
        match self.node(id) {
            Node::Const(_) | Node::Rounding(..) | Node::Var(_) => Operands::Fixed([Id(0); 2], 0..0),
            Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) | Node::Sign(a) | Node::HalfTurn(a) => {
                Operands::Fixed([*a, *a], 0..1)
            }
            Node::Sum { terms, .. } => Operands::Terms(terms.iter()),
            Node::Prod(f) => Operands::Factors(f.iter()),
            Node::Div(a, b) | Node::Atan2(a, b) | Node::Clamped(a, b) => {
                Operands::Fixed([*a, *b], 0..2)
            }
        }
    }
}

/// The direct operands of a node ([`Graph::operands`]), read in place: the walks over a
/// graph ask for them once per node, and a vector each time was an allocation each.
#[derive(Debug, Clone)]
pub enum Operands<'a> {
    /// One or two operands held here, the range saying which.
    Fixed([Id; 2], std::ops::Range<usize>),
    /// A sum's terms.
    Terms(std::slice::Iter<'a, (Id, Num)>),
    /// A product's factors.
    Factors(std::slice::Iter<'a, Id>),
}

impl Iterator for Operands<'_> {
    type Item = Id;

    fn next(&mut self) -> Option<Id> {
        match self {
            Operands::Fixed(ids, range) => range.next().map(|k| ids[k]),
            Operands::Terms(terms) => terms.next().map(|t| t.0),
            Operands::Factors(factors) => factors.next().copied(),
        }
    }
}
