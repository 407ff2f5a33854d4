//! Emission: each function a chain of `let` bindings in topological order, then the return
//! value. A node used once is written inline where it is used; a node used more than once, an
//! output, a trigonometric atom and a pivot get a binding of their own. Constants are bound
//! once at the top (`k0`, `k1`, ...), so formulas read like a textbook's.
//!
//! The arithmetic is on `::dh_model::__private::Value`: inputs and constants are wrapped, outputs
//! unwrapped with `.get()`. A multiplication gives a `Product`, which the addition that takes it
//! fuses into one multiply–add where the target has one; a bound product of two computed
//! values that several sums take is rounded once instead (`.value()`; see `rounded_once`).
//! So that the emitter knows where a `Value` is required (an angle of the batched `sin_cos`), it
//! tracks each expression's kind.

use std::collections::{HashMap, HashSet};

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::graph::{Graph, Id, Node, Num, VarKind};

/// The shape of a function's return value.
#[derive(Debug, Clone)]
pub enum Shape {
    /// A scalar.
    Scalar,
    /// A column vector of `n` entries.
    Vector(usize),
    /// A matrix, row-major.
    Matrix(usize, usize),
    /// `Matrix4`, row-major.
    Matrix4,
    /// An array of `Matrix4`, each row-major.
    Matrix4Array(usize),
    /// A `Matrix4` and a 6 × n matrix, both row-major, as a tuple.
    PoseAndJacobian(usize),
    /// `Option` of a column vector; `None` unless every guard is positive.
    GuardedVector(usize),
    /// Always `None`: the result never exists (forward dynamics of a robot whose mass matrix
    /// is singular at every configuration).
    AlwaysNone,
}

/// One function to emit: its own graph (compacted to what it needs), its outputs, the names
/// they are given, and its guards.
#[derive(Debug, Clone)]
pub struct Function {
    /// The trait method's name.
    pub name: &'static str,
    /// The parameters it takes, in order.
    pub inputs: Vec<VarKind>,
    /// The nodes of this function only.
    pub graph: Graph,
    /// The nodes returned, in the order of the shape.
    pub outputs: Vec<Id>,
    /// The name of each output's binding (empty: written inline in the return value).
    pub output_names: Vec<String>,
    /// Nodes that must be positive for the result to exist, with their names.
    pub guards: Vec<(Id, String)>,
    /// The return shape.
    pub shape: Shape,
}

/// Operation counts of one function, as emitted. Negations are free; `trig` counts every
/// sine and cosine computed: two per angle where a function has several angles (the batched
/// `sin_cos` computes both, used or not), else those used (a `sin_cos` pair counts two).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// Sines and cosines.
    pub trig: usize,
}

/// Counts what the emitted code computes for `function`: every node it needs, once.
pub fn count(function: &Function) -> OpCount {
    let graph = &function.graph;
    let mut ops = OpCount::default();
    for id in graph.reachable(&roots(function)) {
        match graph.node(id) {
            Node::Const(_) | Node::Var(_) => {}
            Node::Sin(_) | Node::Cos(_) => ops.trig += 1,
            Node::Sqrt(_) => ops.sqrt += 1,
            Node::Div(..) => ops.div += 1,
            Node::Prod(f) => ops.mul += f.len() - 1,
            Node::Sum { terms, constant } => {
                ops.add += terms.len() - 1 + usize::from(constant.get() != 0.0);
                ops.mul += terms.iter().filter(|t| t.1.get().abs() != 1.0).count();
            }
        }
    }
    let angles = angles(function);
    if angles > 1 {
        ops.trig = 2 * angles;
    }
    ops
}

/// Whether `function` takes its sines and cosines in one batched `sin_cos` call: it has more
/// than one angle.
pub fn batches_trig(function: &Function) -> bool {
    angles(function) > 1
}

/// The number of angles whose sine or cosine `function` uses.
fn angles(function: &Function) -> usize {
    let graph = &function.graph;
    let angles: HashSet<Id> = graph
        .reachable(&roots(function))
        .into_iter()
        .filter_map(|id| match graph.node(id) {
            Node::Sin(a) | Node::Cos(a) => Some(*a),
            _ => None,
        })
        .collect();
    angles.len()
}

/// What a function must compute: its outputs and its guards.
fn roots(function: &Function) -> Vec<Id> {
    let mut roots = function.outputs.clone();
    roots.extend(function.guards.iter().map(|g| g.0));
    roots
}

/// The type of an emitted expression: `::dh_model::__private::Value`, or `Product` for one whose
/// last operation is a multiplication (which an addition then fuses).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Value,
    Product,
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Add,
    Mul,
    Atom,
}

struct Emitter<'g> {
    graph: &'g Graph,
    /// Names of bound nodes and inputs.
    names: HashMap<Id, Ident>,
    /// The bound nodes whose expression is a [`Kind::Product`].
    products: HashSet<Id>,
    /// Constants by value, with their names.
    constants: Vec<(Num, Ident)>,
    /// Memo of [`Emitter::ready`].
    ready: HashMap<Id, u32>,
}

/// Estimated latencies in cycles, for ordering the operands of sums and products (only their
/// ratios matter): a floating-point add or multiply, a divide, a square root, and one block of
/// sines and cosines.
const LATENCY_ARITH: u32 = 4;
const LATENCY_DIV: u32 = 14;
const LATENCY_SQRT: u32 = 18;
const LATENCY_TRIG: u32 = 40;

fn index_suffix(indices: &[usize], dof: usize) -> String {
    let one_based: Vec<String> = indices.iter().map(|i| (i + 1).to_string()).collect();
    if dof >= 10 {
        one_based.join("_")
    } else {
        one_based.concat()
    }
}

impl<'g> Emitter<'g> {
    /// When the value of a node is ready, in cycles from the start, if each sum and product
    /// is evaluated left to right in the order [`Emitter::expr`] writes it: the earliest-ready
    /// operands first, so that the latest arrival waits for one operation, not a chain.
    fn ready(&mut self, id: Id) -> u32 {
        if let Some(&r) = self.ready.get(&id) {
            return r;
        }
        let r = match self.graph.node(id).clone() {
            Node::Const(_) | Node::Var(_) => 0,
            Node::Sin(a) | Node::Cos(a) => self.ready(a) + LATENCY_TRIG,
            Node::Sqrt(a) => self.ready(a) + LATENCY_SQRT,
            Node::Div(a, b) => self.ready(a).max(self.ready(b)) + LATENCY_DIV,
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
    fn by_readiness(&mut self, factors: &[Id]) -> Vec<(Id, u32)> {
        let mut out: Vec<(Id, u32)> = factors.iter().map(|&f| (f, self.ready(f))).collect();
        out.sort_by_key(|f| f.1);
        out
    }

    /// A sum's terms `(term, coefficient, ready time of coefficient * term)` in the order they
    /// are written: earliest ready first, except that a positive term leads when that costs no
    /// latency, so that `b - a` is written rather than `-a + b`.
    fn sum_order(&mut self, terms: &[(Id, Num)]) -> Vec<(Id, f64, u32)> {
        let mut out: Vec<(Id, f64, u32)> = terms
            .iter()
            .map(|&(t, c)| {
                let c = c.get();
                let mul = if c.abs() == 1.0 { 0 } else { LATENCY_ARITH };
                (t, c, self.ready(t) + mul)
            })
            .collect();
        out.sort_by_key(|t| (t.2, t.1 < 0.0));
        if out[0].1 < 0.0
            && let Some(p) = out.iter().position(|t| t.1 > 0.0)
            && (p == 1 || out[p].2 <= out[1].2)
        {
            let positive = out.remove(p);
            out.insert(0, positive);
        }
        out
    }

    fn constant_ident(&mut self, v: f64) -> Ident {
        let num = Num::new(v);
        if let Some((_, id)) = self.constants.iter().find(|(n, _)| *n == num) {
            return id.clone();
        }
        let id = format_ident!("k{}", self.constants.len());
        self.constants.push((num, id.clone()));
        id
    }

    /// A number: `k3`, or `-k3` for a negative one, sharing the binding of its magnitude.
    fn number(&mut self, v: f64) -> (TokenStream, Prec, Kind) {
        let id = self.constant_ident(v.abs());
        if v < 0.0 {
            (quote!(-#id), Prec::Mul, Kind::Value)
        } else {
            (quote!(#id), Prec::Atom, Kind::Value)
        }
    }

    fn operand(&mut self, id: Id, at_least: Prec) -> TokenStream {
        self.operand_kind(id, at_least).0
    }

    fn operand_kind(&mut self, id: Id, at_least: Prec) -> (TokenStream, Kind) {
        let (tokens, prec, kind) = self.expr(id);
        if prec < at_least {
            (quote!((#tokens)), kind)
        } else {
            (tokens, kind)
        }
    }

    /// A node as a `Value`: `x.value()` where its expression is a `Product`.
    fn value_operand(&mut self, id: Id, at_least: Prec) -> TokenStream {
        let (tokens, prec, kind) = self.expr(id);
        match kind {
            Kind::Value if prec < at_least => quote!((#tokens)),
            Kind::Value => tokens,
            Kind::Product if prec < Prec::Atom => quote!((#tokens).value()),
            Kind::Product => quote!(#tokens.value()),
        }
    }

    /// The expression of a node: its name if bound, else its operation written inline.
    fn expr(&mut self, id: Id) -> (TokenStream, Prec, Kind) {
        if let Some(name) = self.names.get(&id) {
            let kind = if self.products.contains(&id) {
                Kind::Product
            } else {
                Kind::Value
            };
            return (quote!(#name), Prec::Atom, kind);
        }
        match self.graph.node(id).clone() {
            Node::Const(c) => self.number(c.get()),
            Node::Var(_) => unreachable!("inputs are always bound"),
            Node::Sin(a) => {
                let a = self.operand(a, Prec::Atom);
                (quote!(#a.sin()), Prec::Atom, Kind::Value)
            }
            Node::Cos(a) => {
                let a = self.operand(a, Prec::Atom);
                (quote!(#a.cos()), Prec::Atom, Kind::Value)
            }
            Node::Sqrt(a) => {
                let a = self.operand(a, Prec::Atom);
                (quote!(#a.sqrt()), Prec::Atom, Kind::Value)
            }
            Node::Div(a, b) => {
                let a = self.operand(a, Prec::Mul);
                let b = self.operand(b, Prec::Atom);
                (quote!(#a / #b), Prec::Mul, Kind::Value)
            }
            Node::Prod(factors) => {
                let ordered = self.by_readiness(&factors);
                let parts: Vec<TokenStream> = ordered
                    .iter()
                    .map(|&(f, _)| self.operand(f, Prec::Atom))
                    .collect();
                let mut out = parts[0].clone();
                for p in &parts[1..] {
                    out = quote!(#out * #p);
                }
                (out, Prec::Mul, Kind::Product)
            }
            Node::Sum { terms, constant } => {
                // The negation of a sum written here is that sum with its signs turned:
                // `c5 * c23 - s5 * x10`, not `-(s5 * x10 - c5 * c23)`.
                let (t, factor) = self.graph.scaled_term(id);
                let (terms, constant) = match self.graph.node(t) {
                    Node::Sum {
                        terms: inner,
                        constant: k,
                    } if t != id && factor == -1.0 && !self.names.contains_key(&t) => (
                        inner
                            .iter()
                            .map(|&(x, c)| (x, Num::new(-c.get())))
                            .collect(),
                        Num::new(-k.get()),
                    ),
                    _ => (terms, constant),
                };
                let ordered = self.sum_order(&terms);
                let mut out: Option<TokenStream> = None;
                let k = constant.get();
                // One term and no constant adds nothing: the kind is the term's. Any
                // addition makes a `Value`.
                let mut kind = Kind::Value;
                let single = terms.len() == 1 && k == 0.0;
                for (i, (t, c, _)) in ordered.into_iter().enumerate() {
                    let magnitude = c.abs();
                    let term = if magnitude == 1.0 {
                        // A later term of a sum needs no parentheses only if it is not a sum.
                        let at = if out.is_none() && c > 0.0 {
                            Prec::Add
                        } else {
                            Prec::Mul
                        };
                        let (tokens, term_kind) = self.operand_kind(t, at);
                        if single {
                            kind = term_kind;
                        }
                        tokens
                    } else {
                        let k = self.constant_ident(magnitude);
                        let x = self.operand(t, Prec::Atom);
                        if single {
                            kind = Kind::Product;
                        }
                        quote!(#k * #x)
                    };
                    out = Some(match (out, c < 0.0) {
                        (None, false) => term,
                        (None, true) => quote!(-#term),
                        (Some(o), false) => quote!(#o + #term),
                        (Some(o), true) => quote!(#o - #term),
                    });
                    // The constant is ready from the start: it joins the first term.
                    if i == 0 && k != 0.0 {
                        let lit = self.constant_ident(k.abs());
                        let o = out.take().expect("a term was just written");
                        out = Some(if k > 0.0 {
                            quote!(#o + #lit)
                        } else {
                            quote!(#o - #lit)
                        });
                    }
                }
                (out.expect("a sum has terms"), Prec::Add, kind)
            }
        }
    }
}

/// The ready time of a left-to-right chain of operations on operands ready at `times`.
fn chain(times: &[u32]) -> u32 {
    let mut t = times[0];
    for &next in &times[1..] {
        t = t.max(next) + LATENCY_ARITH;
    }
    t
}

/// A readable name for `sin`/`cos` of an angle: `c12` for `cos(q1 + q2)`, with `o` appended
/// when the angle has a constant offset.
fn trig_name(graph: &Graph, angle: Id, dof: usize) -> Option<String> {
    let mut joints = Vec::new();
    let mut offset = false;
    match graph.node(angle) {
        Node::Var(v) if v.kind == VarKind::Q => joints.push(v.index),
        Node::Sum { terms, constant } => {
            offset = constant.get() != 0.0;
            for (t, c) in terms {
                match graph.node(*t) {
                    Node::Var(v) if v.kind == VarKind::Q && c.get() == 1.0 => joints.push(v.index),
                    _ => return None,
                }
            }
        }
        _ => return None,
    }
    joints.sort();
    Some(format!(
        "{}{}",
        index_suffix(&joints, dof),
        if offset { "o" } else { "" }
    ))
}

fn var_ident(kind: VarKind, index: usize) -> Ident {
    let prefix = match kind {
        VarKind::Q => "q",
        VarKind::Qd => "qd",
        VarKind::Qdd => "qdd",
        VarKind::Tau => "tau",
    };
    format_ident!("{}{}", prefix, index + 1)
}

/// The trait method's parameter holding an input kind.
pub fn parameter(kind: VarKind) -> Ident {
    format_ident!(
        "{}",
        match kind {
            VarKind::Q => "q",
            VarKind::Qd => "qd",
            VarKind::Qdd => "qdd",
            VarKind::Tau => "tau",
        }
    )
}

/// The constants of `core::f64::consts` a literal is written as when it equals one exactly,
/// so that `alpha: FRAC_PI_2` reads as meant.
const NAMED: &[(&str, f64)] = &[
    ("PI", std::f64::consts::PI),
    ("TAU", std::f64::consts::TAU),
    ("FRAC_PI_2", std::f64::consts::FRAC_PI_2),
    ("FRAC_PI_3", std::f64::consts::FRAC_PI_3),
    ("FRAC_PI_4", std::f64::consts::FRAC_PI_4),
    ("FRAC_PI_6", std::f64::consts::FRAC_PI_6),
    ("FRAC_PI_8", std::f64::consts::FRAC_PI_8),
    ("SQRT_2", std::f64::consts::SQRT_2),
    ("FRAC_1_SQRT_2", std::f64::consts::FRAC_1_SQRT_2),
];

/// An `f64` literal that reads back to exactly `v`.
pub fn literal(v: f64) -> TokenStream {
    let magnitude = match NAMED.iter().find(|(_, c)| *c == v.abs()) {
        Some((name, _)) => {
            let name = format_ident!("{}", name);
            quote!(::core::f64::consts::#name)
        }
        None => {
            let lit = Literal::f64_unsuffixed(v.abs());
            quote!(#lit)
        }
    };
    if v < 0.0 {
        quote!(-#magnitude)
    } else {
        magnitude
    }
}

/// The body of one trait method: bindings, guards and the return value.
pub fn emit_body(function: &Function, dof: usize) -> TokenStream {
    let graph = &function.graph;
    let roots = roots(function);
    let nodes = graph.reachable(&roots);

    // How often each node is used, counting the return value and the guards; and how often as
    // a term of a sum with coefficient ±1, where a product is fused (a lone term with no
    // constant is a negation, not an addition).
    let mut uses: HashMap<Id, usize> = HashMap::new();
    let mut sum_uses: HashMap<Id, usize> = HashMap::new();
    for &id in &nodes {
        for op in graph.operands(id) {
            *uses.entry(op).or_default() += 1;
        }
        if let Node::Sum { terms, constant } = graph.node(id)
            && (terms.len() > 1 || constant.get() != 0.0)
        {
            for &(t, c) in terms {
                if c.get().abs() == 1.0 {
                    *sum_uses.entry(t).or_default() += 1;
                }
            }
        }
    }
    for &r in &roots {
        *uses.entry(r).or_default() += 1;
    }

    let mut em = Emitter {
        graph,
        names: HashMap::new(),
        products: HashSet::new(),
        constants: Vec::new(),
        ready: HashMap::new(),
    };
    let mut statements: Vec<TokenStream> = Vec::new();

    // Inputs.
    let mut input_reads = Vec::new();
    for &id in &nodes {
        if let Node::Var(v) = graph.node(id) {
            let name = var_ident(v.kind, v.index);
            let source = parameter(v.kind);
            let index = Literal::usize_unsuffixed(v.index);
            input_reads.push((
                v.kind,
                v.index,
                quote!(let #name: Value<Real, F> = Value(#source[#index]);),
            ));
            em.names.insert(id, name);
        }
    }
    input_reads.sort_by_key(|r| (r.0, r.1));

    // Names of outputs and guards.
    let mut wanted: HashMap<Id, String> = HashMap::new();
    for (id, name) in function.outputs.iter().zip(&function.output_names) {
        if !name.is_empty() && !matches!(graph.node(*id), Node::Const(_) | Node::Var(_)) {
            wanted.entry(*id).or_insert_with(|| name.clone());
        }
    }
    for (id, name) in &function.guards {
        wanted.entry(*id).or_insert_with(|| name.clone());
    }

    let mut taken: HashMap<String, usize> = HashMap::new();
    let mut fresh = |base: String| -> Ident {
        let n = taken.entry(base.clone()).or_default();
        *n += 1;
        if *n == 1 {
            format_ident!("{}", base)
        } else {
            format_ident!("{}_{}", base, n)
        }
    };
    for r in &input_reads {
        fresh(var_ident(r.0, r.1).to_string());
    }

    // Every angle whose sine or cosine is used, in order of first use. They are evaluated
    // together by one `::dh_model::__private::sin_cos` call, after the statements their angles
    // need (angle sums, never anything trigonometric) and before everything else.
    let mut angles: Vec<Id> = Vec::new();
    for &id in &nodes {
        if let Node::Sin(a) | Node::Cos(a) = *graph.node(id)
            && !angles.contains(&a)
        {
            angles.push(a);
        }
    }
    let before_trig: HashSet<Id> = graph.reachable(&angles).into_iter().collect();

    let mut counter = 0usize;
    for pass in [Pass::Angles, Pass::Rest] {
        if pass == Pass::Rest && !angles.is_empty() {
            let mut pairs = Vec::new();
            let mut args = Vec::new();
            for &a in &angles {
                let suffix = trig_name(graph, a, dof);
                let mut name_for = |prefix: &str, wanted: Node| -> Option<Ident> {
                    let id = graph_lookup(graph, &nodes, wanted)?;
                    let name = match &suffix {
                        Some(s) => fresh(format!("{prefix}{s}")),
                        None => {
                            counter += 1;
                            fresh(format!("{prefix}{counter}"))
                        }
                    };
                    em.names.insert(id, name.clone());
                    Some(name)
                };
                let sn = name_for("s", Node::Sin(a));
                let cn = name_for("c", Node::Cos(a));
                pairs.push((sn, cn));
                // Alone it is the receiver of a method call; in the batch an array element.
                args.push(if angles.len() == 1 {
                    em.operand(a, Prec::Atom)
                } else {
                    em.value_operand(a, Prec::Add)
                });
            }
            // One angle: the platform's own functions, as fast alone as the batched kernel.
            // More: one batched call.
            statements.push(match (&pairs[..], &args[..]) {
                ([(Some(sn), Some(cn))], [arg]) => quote!(let (#sn, #cn) = #arg.sin_cos();),
                ([(Some(sn), None)], [arg]) => quote!(let #sn = #arg.sin();),
                ([(None, Some(cn))], [arg]) => quote!(let #cn = #arg.cos();),
                _ => {
                    let pairs = pairs.iter().map(|(s, c)| {
                        let s = s.as_ref().map_or_else(|| quote!(_), |s| quote!(#s));
                        let c = c.as_ref().map_or_else(|| quote!(_), |c| quote!(#c));
                        quote!((#s, #c))
                    });
                    quote!(let [#(#pairs),*] = ::dh_model::__private::sin_cos([#(#args),*]);)
                }
            });
        }
        for &id in &nodes {
            let node = graph.node(id);
            if matches!(
                node,
                Node::Const(_) | Node::Var(_) | Node::Sin(_) | Node::Cos(_)
            ) || before_trig.contains(&id) != (pass == Pass::Angles)
            {
                continue;
            }
            let multi = uses.get(&id).copied().unwrap_or(0) > 1;
            let named = wanted.get(&id).cloned();
            if named.is_none() && !multi {
                continue;
            }
            let (expr, _, kind) = em.expr(id);
            let (expr, kind) = if kind == Kind::Product && rounded_once(graph, id, &sum_uses) {
                (quote!((#expr).value()), Kind::Value)
            } else {
                (expr, kind)
            };
            let name = match named {
                Some(n) => fresh(n),
                None => {
                    counter += 1;
                    fresh(format!("x{counter}"))
                }
            };
            statements.push(quote!(let #name = #expr;));
            if function.guards.iter().any(|g| g.0 == id) {
                statements.push(quote! {
                    if !(#name.get() > ::dh_model::nalgebra::zero::<Real>()) {
                        return ::core::option::Option::None;
                    }
                });
            }
            em.names.insert(id, name);
            if kind == Kind::Product {
                em.products.insert(id);
            }
        }
    }

    let outputs: Vec<TokenStream> = function
        .outputs
        .iter()
        .map(|&o| match graph.node(o) {
            Node::Const(c) if c.get() == 0.0 => quote!(::dh_model::nalgebra::zero::<Real>()),
            Node::Const(c) if c.get() == 1.0 => quote!(::dh_model::nalgebra::one::<Real>()),
            _ => {
                let tokens = em.operand(o, Prec::Atom);
                quote!(#tokens.get())
            }
        })
        .collect();
    let lit = Literal::usize_unsuffixed;
    let ret = match function.shape {
        Shape::Scalar => quote!(#(#outputs)*),
        Shape::Vector(n) => {
            let n = lit(n);
            quote!(::dh_model::nalgebra::SVector::<Real, #n>::from_column_slice(&[#(#outputs),*]))
        }
        Shape::GuardedVector(n) => {
            let n = lit(n);
            quote!(::core::option::Option::Some(
                ::dh_model::nalgebra::SVector::<Real, #n>::from_column_slice(&[#(#outputs),*])
            ))
        }
        Shape::AlwaysNone => quote!(::core::option::Option::None),
        Shape::Matrix(r, c) => {
            let (r, c) = (lit(r), lit(c));
            quote!(::dh_model::nalgebra::SMatrix::<Real, #r, #c>::from_row_slice(&[#(#outputs),*]))
        }
        Shape::Matrix4 => quote!(::dh_model::nalgebra::Matrix4::new(#(#outputs),*)),
        Shape::PoseAndJacobian(n) => {
            let (pose, jac) = outputs.split_at(16);
            let n = lit(n);
            quote!((
                ::dh_model::nalgebra::Matrix4::new(#(#pose),*),
                ::dh_model::nalgebra::SMatrix::<Real, 6, #n>::from_row_slice(&[#(#jac),*]),
            ))
        }
        Shape::Matrix4Array(k) => {
            let frames: Vec<TokenStream> = outputs
                .chunks(16)
                .map(|m| quote!(::dh_model::nalgebra::Matrix4::new(#(#m),*)))
                .collect();
            debug_assert_eq!(frames.len(), k);
            quote!([#(#frames),*])
        }
    };
    // A parameter the function does not read (G of an arm moving across gravity is
    // constant, say) is named in `let _ = ..` so that the user sees no warning.
    let unread: Vec<TokenStream> = function
        .inputs
        .iter()
        .filter(|kind| !input_reads.iter().any(|r| r.0 == **kind))
        .map(|kind| {
            let name = parameter(*kind);
            quote!(let _ = #name;)
        })
        .collect();
    let reads: Vec<TokenStream> = input_reads.into_iter().map(|r| r.2).collect();
    let constants: Vec<TokenStream> = em
        .constants
        .iter()
        .map(|(v, name)| {
            let lit = literal(v.get());
            quote!(let #name: Value<Real, F> = Value::constant(#lit);)
        })
        .collect();
    // Arithmetic on `Value` and `Product` fuses each product into the addition that takes
    // it where the target can (see `dh_model::fused`); it reads as plain arithmetic.
    let value_use = if reads.is_empty() && constants.is_empty() {
        quote!()
    } else {
        quote!(
            use ::dh_model::__private::Value;
        )
    };
    quote! {
        #value_use
        #(#unread)*
        #(#reads)*
        #(#constants)*
        #(#statements)*
        #ret
    }
}

/// Whether a bound product is rounded once, at its binding, rather than fused into each sum
/// that takes it. Fused into `k` sums it is `k` multiply–adds; rounded once, one
/// multiplication and `k` additions. On recent x86-64 cores (Intel's since Golden Cove, AMD's
/// Zen) multiplications and multiply–adds issue on two floating-point ports while additions
/// also have another, so where a function is mostly products (Newton–Euler's products of the
/// angular velocity, each in several sums of the inertial terms) rounding once spreads the
/// work: the Panda's inverse dynamics takes 9% less time on the project's test machine. (On a
/// core whose additions share the multipliers' ports it is one operation more.)
///
/// Not for a product with an input, a sine, a cosine or a constant as a factor: those are the
/// rotations' `c x ± s y`, which the compiler pairs into two-lane instructions as they are,
/// and rounding them once cost the Panda's Coriolis matrix 5%.
fn rounded_once(graph: &Graph, id: Id, sum_uses: &HashMap<Id, usize>) -> bool {
    let Node::Prod(factors) = graph.node(id) else {
        return false;
    };
    let computed = factors.iter().all(|&f| {
        !matches!(
            graph.node(f),
            Node::Var(_) | Node::Sin(_) | Node::Cos(_) | Node::Const(_)
        )
    });
    computed && sum_uses.get(&id).copied().unwrap_or(0) >= 2
}

/// The two passes over a function's nodes: the angles of its trigonometry first, then the rest.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pass {
    Angles,
    Rest,
}

fn graph_lookup(graph: &Graph, nodes: &[Id], wanted: Node) -> Option<Id> {
    nodes.iter().copied().find(|&id| *graph.node(id) == wanted)
}

/// Names `prefix{i}{j}` (1-based) for a matrix's entries, row-major.
pub fn matrix_names(prefix: &str, rows: usize, cols: usize, dof: usize) -> Vec<String> {
    let mut out = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        for j in 0..cols {
            out.push(format!("{prefix}{}", index_suffix(&[i, j], dof)));
        }
    }
    out
}

/// Names `prefix{i}` (1-based) for a vector's entries.
pub fn vector_names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}

/// A one-line summary of op counts, for doc comments.
pub fn describe(ops: &OpCount) -> String {
    format!(
        "{} additions, {} multiplications, {} divisions, {} square roots, {} sines and cosines",
        ops.add, ops.mul, ops.div, ops.sqrt, ops.trig
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The binding of `name` in the emitted body, as text.
    fn binding(body: &str, name: &str) -> String {
        let start = body
            .find(&format!("let {name} ="))
            .unwrap_or_else(|| panic!("no binding {name} in {body}"));
        body[start..].split(" ;").next().unwrap().to_string()
    }

    #[test]
    fn products_of_computed_values_in_several_sums_are_rounded_once() {
        let mut g = Graph::new();
        let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
        let (a, b) = (g.add(q1, q2), g.sub(q2, q3));
        let c = g.cos(q1);
        // Products of two computed values: in two sums, in one sum and a product, in one sum.
        let (ab, aa, bb) = (g.mul(a, b), g.mul(a, a), g.mul(b, b));
        // A product with a cosine factor, in two sums.
        let ca = g.mul(c, a);
        let mut outputs = Vec::new();
        for (x, y) in [(ab, q1), (ab, q3), (aa, q2), (bb, q1), (ca, q1), (ca, q2)] {
            outputs.push(g.add(x, y));
        }
        outputs.push(g.mul(aa, q3));
        outputs.push(bb);
        let (graph, outputs) = g.compact(&outputs);
        let n = outputs.len();
        let function = Function {
            name: "test",
            inputs: vec![VarKind::Q],
            graph,
            outputs,
            output_names: vec![String::new(); n],
            guards: Vec::new(),
            shape: Shape::Vector(n),
        };
        let body = emit_body(&function, 3).to_string();
        // x1 = q1 + q2 and x2 = q2 - q3 are the computed values.
        assert_eq!(binding(&body, "x1"), "let x1 = q1 + q2");
        assert_eq!(binding(&body, "x2"), "let x2 = q2 - q3");
        // `a * b`, in two sums, is rounded once; `a * a` (one sum and a product), `b * b`
        // (one sum and an output) and `a cos q1` (a cosine factor) stay products.
        assert_eq!(binding(&body, "x3"), "let x3 = (x1 * x2) . value ()");
        assert_eq!(binding(&body, "x4"), "let x4 = x1 * x1");
        assert_eq!(binding(&body, "x5"), "let x5 = x2 * x2");
        assert_eq!(binding(&body, "x6"), "let x6 = x1 * c1");
    }
}
