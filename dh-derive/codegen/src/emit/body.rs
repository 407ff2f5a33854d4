//! One method's body: its inputs read, its constants bound, its sines and cosines in one batch,
//! its shared nodes bound in topological order, its guards checked and its result returned.

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::count::roots;
use super::divider::Stages;
use super::expr::{Emitter, Kind, Prec};
use super::naming::{literal, parameter, trig_name, var_ident};
use super::{Function, Shape};
use crate::graph::{Graph, Id, Node, VarKind};
use crate::tuning;

/// The body of one trait method: bindings, guards and the return value.
pub fn emit_body(function: &Function, dof: usize) -> TokenStream {
    emit_body_and_constants(function, dof).0
}

/// [`emit_body`], and the constants it binds, `k0`, `k1`, … in order.
pub fn emit_body_and_constants(function: &Function, dof: usize) -> (TokenStream, Vec<f64>) {
    let graph = &function.graph;
    let roots = roots(function);
    let nodes = graph.reachable(&roots);
    let uses = Uses::count(graph, &nodes, &roots);
    let mut em = Emitter {
        graph,
        names: HashMap::default(),
        products: HashSet::default(),
        constants: Vec::new(),
        ready: HashMap::default(),
    };
    let mut names = Names::default();
    let reads = read_inputs(&mut em, &nodes, &mut names);
    let wanted = wanted_names(function);

    // The angles of every sine and cosine, in order of first use. They are evaluated together
    // by one `sin_cos` call, after the statements their angles need (angle sums, never anything
    // trigonometric) and before everything else.
    let mut angles: Vec<Id> = Vec::new();
    for &id in &nodes {
        if let Node::Sin(a) | Node::Cos(a) = *graph.node(id)
            && !angles.contains(&a)
        {
            angles.push(a);
        }
    }
    let before_trig: HashSet<Id> = graph.reachable(&angles).into_iter().collect();
    let (mut arc_tangents, turned) = batched_arc_tangents(graph, &nodes);
    // A closed form's square roots and quotients that do not wait on one another, computed
    // together stage by stage (see `divider`); guards and what the angles need stay alone.
    let held: HashSet<Id> = before_trig
        .iter()
        .copied()
        .chain(function.guards.iter().map(|g| g.value))
        .collect();
    let stages = Stages::of(graph, &nodes, &held, !arc_tangents.is_empty());
    // The arc tangents by stage, the earliest first: the kernel takes them four or eight
    // lanes at a time, so the lanes whose values are ready early run while the later square
    // roots and quotients still wait on the divider, instead of each group waiting for its
    // latest lane. (Where nothing is batched every stage is 0 and the order stays.)
    arc_tangents.sort_by_key(|&id| stages.stage(id));
    let mut statements = Vec::new();
    let bind = |em: &mut Emitter,
                names: &mut Names,
                statements: &mut Vec<_>,
                which: &dyn Fn(Id) -> bool| {
        for &id in nodes
            .iter()
            .filter(|&&id| which(id) && !arc_tangents.contains(&id) && !turned.contains(&id))
        {
            if let Some(s) = bind_node(em, names, function, &uses, &wanted, id) {
                statements.extend(s);
            }
        }
    };
    bind(&mut em, &mut names, &mut statements, &|id| {
        before_trig.contains(&id)
    });
    if !angles.is_empty() {
        let reachable: HashSet<Id> = nodes.iter().copied().collect();
        statements.push(trig_statement(
            &mut em, &mut names, &reachable, &angles, dof,
        ));
    }
    for s in 0..stages.count() {
        let batched = stages.statements(&mut em, s, |id| match wanted.get(&id) {
            Some(n) => names.fresh(n.clone()),
            None => names.numbered("x"),
        });
        statements.extend(batched);
        bind(&mut em, &mut names, &mut statements, &|id| {
            !before_trig.contains(&id) && stages.stage(id) == s && !stages.batched(id)
        });
    }
    if !arc_tangents.is_empty() {
        statements.push(atan2_statement(&mut em, &mut names, &arc_tangents));
        for &id in &turned {
            if let Some(s) = bind_node(&mut em, &mut names, function, &uses, &wanted, id) {
                statements.extend(s);
            }
        }
    }

    let ret = return_value(&mut em, function);
    // A parameter the function does not read (G of an arm moving across gravity is
    // constant, say) is named in `let _ = ..` so that the user sees no warning.
    let unread: Vec<TokenStream> = function
        .method
        .inputs()
        .iter()
        .filter(|kind| !reads.iter().any(|r| r.0 == **kind))
        .map(|kind| {
            let name = parameter(*kind);
            quote!(let _ = #name;)
        })
        .collect();
    // A branch's number beyond the bits the closed form reads names no branch.
    let branch_check = reads
        .iter()
        .filter(|r| r.0 == VarKind::Branch)
        .map(|r| r.1 + 1)
        .max()
        .map(|bits| {
            let count = Literal::usize_unsuffixed(1 << bits);
            let name = parameter(VarKind::Branch);
            quote! {
                if #name >= #count {
                    return ::core::option::Option::None;
                }
            }
        });
    let reads: Vec<TokenStream> = reads.into_iter().map(|r| r.2).collect();
    let constants: Vec<TokenStream> = em
        .constants
        .iter()
        .map(|(v, power, name)| {
            let lit = literal(v.get());
            if *power == 0 {
                quote!(let #name: Value<Real, F> = Value::constant(#lit);)
            } else {
                let power = proc_macro2::Literal::i32_unsuffixed(i32::from(*power));
                quote!(let #name: Value<Real, F> = Value::rounding_constant(#lit, #power);)
            }
        })
        .collect();
    // Arithmetic on `Value` and `Product` fuses each product into the addition that takes
    // it where the target can (see dh-runtime); it reads as plain arithmetic.
    let value_use = if reads.is_empty() && constants.is_empty() {
        quote!()
    } else {
        quote!(
            use ::dh_model::__private::Value;
        )
    };
    let body = quote! {
        #value_use
        #(#unread)*
        #branch_check
        #(#reads)*
        #(#constants)*
        #(#statements)*
        #ret
    };
    (body, em.constants.iter().map(|(v, ..)| v.get()).collect())
}

/// How often each node is used, counting the return value and the guards; and how often as a
/// term of a sum with coefficient ±1, where a product is fused (a lone term with no constant is
/// a negation, not an addition).
struct Uses {
    all: HashMap<Id, usize>,
    in_sums: HashMap<Id, usize>,
}

impl Uses {
    fn count(graph: &Graph, nodes: &[Id], roots: &[Id]) -> Uses {
        let mut all: HashMap<Id, usize> = HashMap::default();
        let mut in_sums: HashMap<Id, usize> = HashMap::default();
        for &id in nodes {
            for op in graph.operands(id) {
                *all.entry(op).or_default() += 1;
            }
            if let Node::Sum { terms, constant } = graph.node(id)
                && (terms.len() > 1 || constant.get() != 0.0)
            {
                for &(t, c) in terms {
                    if c.get().abs() == 1.0 {
                        *in_sums.entry(t).or_default() += 1;
                    }
                }
            }
        }
        for &r in roots {
            *all.entry(r).or_default() += 1;
        }
        Uses { all, in_sums }
    }
}

/// Fresh binding names: a base name the first time, `base_2`, `base_3`… after; and the
/// counter of the numbered ones (`x1`, `s1`, …).
#[derive(Default)]
struct Names {
    taken: HashMap<String, usize>,
    counter: usize,
}

impl Names {
    fn fresh(&mut self, base: String) -> Ident {
        let n = self.taken.entry(base.clone()).or_default();
        *n += 1;
        if *n == 1 {
            format_ident!("{}", base)
        } else {
            format_ident!("{}_{}", base, n)
        }
    }

    fn numbered(&mut self, prefix: &str) -> Ident {
        self.counter += 1;
        self.fresh(format!("{prefix}{}", self.counter))
    }
}

/// Binds every input the function reads (`let q1: Value<Real, F> = Value(q[0]);`), in the
/// order of kind and joint: `(kind, joint, statement)`.
fn read_inputs(
    em: &mut Emitter,
    nodes: &[Id],
    names: &mut Names,
) -> Vec<(VarKind, usize, TokenStream)> {
    let mut reads = Vec::new();
    for &id in nodes {
        if let Node::Var(v) = em.graph.node(id) {
            let name = var_ident(v.kind, v.index);
            let source = parameter(v.kind);
            let index = Literal::usize_unsuffixed(v.index);
            let read = if v.kind == VarKind::Branch {
                // Bit `index` of the branch's number: clear, the first solution (+1).
                let bit = if v.index == 0 {
                    quote!(#source & 1)
                } else {
                    quote!((#source >> #index) & 1)
                };
                quote! {
                    let #name: Value<Real, F> =
                        Value::constant(if #bit == 0 { 1.0 } else { -1.0 });
                }
            } else {
                quote!(let #name: Value<Real, F> = Value(#source[#index]);)
            };
            reads.push((v.kind, v.index, read));
            em.names.insert(id, name);
        }
    }
    reads.sort_by_key(|r| (r.0, r.1));
    for r in &reads {
        names.fresh(var_ident(r.0, r.1).to_string());
    }
    reads
}

/// The names the outputs and the guards are bound under (`m12`, `pivot1`), where they are
/// computed (not a constant or an input).
fn wanted_names(function: &Function) -> HashMap<Id, String> {
    let mut wanted: HashMap<Id, String> = HashMap::default();
    for (id, name) in function.outputs.iter().zip(&function.output_names) {
        let atom = matches!(
            function.graph.node(*id),
            Node::Const(_) | Node::Rounding(..) | Node::Var(_)
        );
        if !name.is_empty() && !atom {
            wanted.entry(*id).or_insert_with(|| name.clone());
        }
    }
    for guard in &function.guards {
        wanted
            .entry(guard.value)
            .or_insert_with(|| guard.name.clone());
    }
    wanted
}

/// The binding of one node, where it gets one (it is used more than once, or is an output or a
/// guard), with the guard's check after it; `None` for a node written inline where it is used.
fn bind_node(
    em: &mut Emitter,
    names: &mut Names,
    function: &Function,
    uses: &Uses,
    wanted: &HashMap<Id, String>,
    id: Id,
) -> Option<Vec<TokenStream>> {
    let graph = em.graph;
    if matches!(
        graph.node(id),
        Node::Const(_) | Node::Rounding(..) | Node::Var(_) | Node::Sin(_) | Node::Cos(_)
    ) {
        return None;
    }
    let multi = uses.all.get(&id).copied().unwrap_or(0) > 1;
    let named = wanted.get(&id).cloned();
    if named.is_none() && !multi {
        return None;
    }
    let (expr, _, kind) = em.expr(id);
    let (expr, kind) = if kind == Kind::Product && tuning::rounded_once(graph, id, &uses.in_sums) {
        (quote!((#expr).value()), Kind::Value)
    } else {
        (expr, kind)
    };
    let name = match named {
        Some(n) => names.fresh(n),
        None => names.numbered("x"),
    };
    let mut statements = vec![quote!(let #name = #expr;)];
    em.names.insert(id, name.clone());
    if let Some(guard) = function.guards.iter().find(|g| g.value == id) {
        let floor = match graph.node(guard.floor) {
            Node::Const(c) if c.get() == 0.0 => quote!(::dh_model::nalgebra::zero::<Real>()),
            _ => {
                let floor = em.operand(guard.floor, Prec::Atom);
                quote!(#floor.get())
            }
        };
        // Written so that a NaN fails the check too.
        statements.push(quote! {
            if !(#name.get() > #floor) {
                return ::core::option::Option::None;
            }
        });
    }
    if kind == Kind::Product {
        em.products.insert(id);
    }
    Some(statements)
}

/// The sines and cosines of every angle: one batched `sin_cos` call for several angles or for
/// one angle's sine and cosine together, else `Value`'s `sin` or `cos` for the one sine or
/// cosine, which for `f64` is the same kernel without the other's choice and sign
/// (docs/performance.md, "One angle's sine and cosine" and "A lone sine or cosine"). Each is
/// bound as `s12`/`c12` after the joints its angle sums, or numbered where the angle is not a
/// joint sum.
fn trig_statement(
    em: &mut Emitter,
    names: &mut Names,
    reachable: &HashSet<Id>,
    angles: &[Id],
    dof: usize,
) -> TokenStream {
    let graph = em.graph;
    let mut pairs = Vec::new();
    for &a in angles {
        let suffix = trig_name(graph, a, dof);
        let mut name_for = |prefix: &str, wanted: Node| -> Option<Ident> {
            let id = graph.lookup(&wanted).filter(|id| reachable.contains(id))?;
            let name = match &suffix {
                Some(s) => names.fresh(format!("{prefix}{s}")),
                None => names.numbered(prefix),
            };
            em.names.insert(id, name.clone());
            Some(name)
        };
        let sn = name_for("s", Node::Sin(a));
        let cn = name_for("c", Node::Cos(a));
        pairs.push((sn, cn));
    }
    match (&pairs[..], angles) {
        // Alone, the angle is the receiver of a method call.
        ([(Some(sn), None)], &[a]) => {
            let arg = em.operand(a, Prec::Atom);
            quote!(let #sn = #arg.sin();)
        }
        ([(None, Some(cn))], &[a]) => {
            let arg = em.operand(a, Prec::Atom);
            quote!(let #cn = #arg.cos();)
        }
        _ => {
            // In the batch, each angle is an array element.
            let args: Vec<TokenStream> = angles
                .iter()
                .map(|&a| em.value_operand(a, Prec::Add))
                .collect();
            let pairs = pairs.iter().map(|(s, c)| {
                let s = s.as_ref().map_or_else(|| quote!(_), |s| quote!(#s));
                let c = c.as_ref().map_or_else(|| quote!(_), |c| quote!(#c));
                quote!((#s, #c))
            });
            quote!(let [#(#pairs),*] = ::dh_model::__private::sin_cos([#(#args),*]);)
        }
    }
}

/// The arc tangents computed together by one batched `atan2` call, after everything else, and
/// the nodes that use them: every `atan2` of the function, where there are several and
/// nothing uses one but its half turn or its negation, which nothing uses in turn (they are the
/// joints a closed form returns, a wrist's second solution from its first); else none, and
/// each is written inline.
fn batched_arc_tangents(graph: &Graph, nodes: &[Id]) -> (Vec<Id>, Vec<Id>) {
    let arcs: Vec<Id> = nodes
        .iter()
        .copied()
        .filter(|&id| matches!(graph.node(id), Node::Atan2(..)))
        .collect();
    let turned: Vec<Id> = nodes
        .iter()
        .copied()
        .filter(|&id| graph.operands(id).any(|op| arcs.contains(&op)))
        .collect();
    let only_turned = turned.iter().all(|&id| match graph.node(id) {
        Node::HalfTurn(_) => true,
        _ => graph.scaled_term(id).1 == -1.0,
    });
    let turned_used = nodes
        .iter()
        .any(|&id| graph.operands(id).any(|op| turned.contains(&op)));
    if arcs.len() < 2 || !only_turned || turned_used {
        return (Vec::new(), Vec::new());
    }
    (arcs, turned)
}

/// `let [atan1, …] = ::dh_model::__private::atan2([y, …], [x, …]);`, each bound under its
/// name.
fn atan2_statement(em: &mut Emitter, names: &mut Names, arcs: &[Id]) -> TokenStream {
    let mut count = 0;
    em.batched_call(arcs, "atan2", |_| {
        count += 1;
        names.fresh(format!("atan{count}"))
    })
}

/// The result in the method's shape, each output unwrapped with `.get()`.
fn return_value(em: &mut Emitter, function: &Function) -> TokenStream {
    let outputs: Vec<TokenStream> = function
        .outputs
        .iter()
        .map(|&o| match em.graph.node(o) {
            Node::Const(c) if c.get() == 0.0 => quote!(::dh_model::nalgebra::zero::<Real>()),
            Node::Const(c) if c.get() == 1.0 => quote!(::dh_model::nalgebra::one::<Real>()),
            _ => {
                let tokens = em.operand(o, Prec::Atom);
                quote!(#tokens.get())
            }
        })
        .collect();
    let lit = Literal::usize_unsuffixed;
    match function.shape {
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
        Shape::Branch(n) => {
            let (joints, margin) = outputs.split_at(n);
            let margin = &margin[0];
            quote!(::dh_model::closed_form::one_branch([#(#joints),*], #margin))
        }
        Shape::Branches(n, k) => {
            let (joints, margins) = outputs.split_at(n * k);
            let candidates = joints.chunks(n).map(|q| quote!([#(#q),*]));
            quote!(::dh_model::IkBranches::from_candidates([#(#candidates),*], [#(#margins),*]))
        }
        Shape::Matrices(n, k) | Shape::GuardedMatrices(n, k) => {
            let matrices: Vec<TokenStream> = outputs
                .chunks(n * n)
                .map(|m| {
                    let n = lit(n);
                    quote!(::dh_model::nalgebra::SMatrix::<Real, #n, #n>::from_row_slice(&[#(#m),*]))
                })
                .collect();
            debug_assert_eq!(matrices.len(), k);
            match function.shape {
                Shape::GuardedMatrices(..) => {
                    quote!(::core::option::Option::Some((#(#matrices),*)))
                }
                _ => quote!((#(#matrices),*)),
            }
        }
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
    }
}
