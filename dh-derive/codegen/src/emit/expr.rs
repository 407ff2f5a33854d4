//! One node as an expression: written inline from its operands, or its binding's name; with
//! its precedence and whether it is a `Product` (which an addition fuses) or a `Value`.

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use crate::graph::{Graph, Id, Node, Num};

/// The type of an emitted expression: `::dh_model::__private::Value`, or `Product` for one whose
/// last operation is a multiplication (which an addition then fuses).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Value,
    Product,
}

/// How tightly an expression binds: whether it needs parentheses as an operand.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Prec {
    Add,
    Mul,
    Atom,
}

/// The state of one function's emission: the names bound so far and the constants.
pub(super) struct Emitter<'g> {
    pub(super) graph: &'g Graph,
    /// Names of bound nodes and inputs.
    pub(super) names: HashMap<Id, Ident>,
    /// The bound nodes whose expression is a [`Kind::Product`].
    pub(super) products: HashSet<Id>,
    /// Constants by value and by their power of the scalar's precision (0 for a plain number,
    /// [`Node::Rounding`]'s otherwise), with their names.
    pub(super) constants: Vec<(Num, i8, Ident)>,
    /// Memo of [`Emitter::ready`].
    pub(super) ready: HashMap<Id, u32>,
}

impl<'g> Emitter<'g> {
    pub(super) fn constant_ident(&mut self, v: f64) -> Ident {
        self.constant_ident_of(v, 0)
    }

    /// The binding of the number `v` of the scalar's precision `power` ([`Node::Rounding`];
    /// 0 for a plain number).
    fn constant_ident_of(&mut self, v: f64, power: i8) -> Ident {
        let num = Num::new(v);
        if let Some((.., id)) = self
            .constants
            .iter()
            .find(|(n, p, _)| *n == num && *p == power)
        {
            return id.clone();
        }
        let id = format_ident!("k{}", self.constants.len());
        self.constants.push((num, power, id.clone()));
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

    pub(super) fn operand(&mut self, id: Id, at_least: Prec) -> TokenStream {
        self.operand_kind(id, at_least).0
    }

    pub(super) fn operand_kind(&mut self, id: Id, at_least: Prec) -> (TokenStream, Kind) {
        let (tokens, prec, kind) = self.expr(id);
        if prec < at_least {
            (quote!((#tokens)), kind)
        } else {
            (tokens, kind)
        }
    }

    /// A node as a `Value`: `x.value()` where its expression is a `Product`.
    pub(super) fn value_operand(&mut self, id: Id, at_least: Prec) -> TokenStream {
        let (tokens, prec, kind) = self.expr(id);
        match kind {
            Kind::Value if prec < at_least => quote!((#tokens)),
            Kind::Value => tokens,
            Kind::Product if prec < Prec::Atom => quote!((#tokens).value()),
            Kind::Product => quote!(#tokens.value()),
        }
    }

    /// `let [n1, n2, …] = ::dh_model::__private::function([a1, a2, …], [b1, b2, …]);`: one
    /// call of the runtime for nodes of one kind (arc tangents, square roots, quotients), an
    /// array for each operand, each node then bound under the name `name` gives it.
    pub(super) fn batched_call(
        &mut self,
        ids: &[Id],
        function: &str,
        mut name: impl FnMut(Id) -> Ident,
    ) -> TokenStream {
        let mut args: Vec<Vec<TokenStream>> = Vec::new();
        for &id in ids {
            for (position, op) in self.graph.operands(id).enumerate() {
                if args.len() <= position {
                    args.push(Vec::new());
                }
                args[position].push(self.value_operand(op, Prec::Add));
            }
        }
        let bound: Vec<Ident> = ids
            .iter()
            .map(|&id| {
                let n = name(id);
                self.names.insert(id, n.clone());
                n
            })
            .collect();
        let function = format_ident!("{}", function);
        let args = args.iter().map(|a| quote!([#(#a),*]));
        quote!(let [#(#bound),*] = ::dh_model::__private::#function(#(#args),*);)
    }

    /// The expression of a node: its name if bound, else its operation written inline.
    pub(super) fn expr(&mut self, id: Id) -> (TokenStream, Prec, Kind) {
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
            Node::Rounding(c, power) => {
                // Bound as it is, sign and all (the derivations make them positive).
                let id = self.constant_ident_of(c.get(), power);
                (quote!(#id), Prec::Atom, Kind::Value)
            }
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
            Node::Sign(a) => {
                let a = self.operand(a, Prec::Atom);
                (quote!(#a.sign()), Prec::Atom, Kind::Value)
            }
            Node::Atan2(y, x) => {
                let y = self.operand(y, Prec::Atom);
                let x = self.operand(x, Prec::Add);
                (quote!(#y.atan2(#x)), Prec::Atom, Kind::Value)
            }
            Node::HalfTurn(a) => {
                let a = self.operand(a, Prec::Atom);
                (quote!(#a.half_turn()), Prec::Atom, Kind::Value)
            }
            Node::Clamped(a, b) => {
                let a = self.operand(a, Prec::Atom);
                let b = self.operand(b, Prec::Add);
                (quote!(#a.clamped(#b)), Prec::Atom, Kind::Value)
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
