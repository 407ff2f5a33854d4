//! The symbolic engine of **dhrobot**: a robot's kinematics and dynamics derived on a
//! hash-consed expression DAG, one derivation file per algorithm, each method of one table
//! ([`Method`]), emitted as straight-line Rust ([`expand`]), counted ([`Generated::op_counts`])
//! and evaluated without compiling ([`SymbolicModel`]).
//!
//! A plain library over `proc_macro2`, so that the derive macro, the command line, the
//! snapshot tests and the benches all use one generator.
//!
//! ```
//! let spec = dh_model::RobotSpec::from_toml_str(r#"
//!     name = "pendulum"
//!     convention = "standard"
//!     gravity = [0.0, -9.81, 0.0]
//!     [[link]]
//!     a = 1.0
//!     mass = 2.0
//! "#).unwrap().validated().unwrap();
//! let code = dh_codegen::expand_pretty(&spec, "Pendulum").unwrap();
//! assert!(code.contains("impl ::dh_model::Robot<1> for Pendulum"));
//! let model = dh_codegen::SymbolicModel::new(&spec).unwrap();
//! assert!((model.mass_matrix(&[0.3])[(0, 0)] - 2.0).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

mod derivation;
mod emit;
mod evaluate;
mod graph;
mod method;
mod tape;
mod tuning;
mod vector;

use dh_model::{Convention, JointKind, Placement, RobotSpec, ValidSpec};
use proc_macro2::{Group, Ident, Literal, TokenStream, TokenTree};
use quote::{format_ident, quote};

pub use derivation::{BaseParameters, INERTIAL_NAMES, InertialParameters, Structure};
pub use emit::OpCount;
pub use evaluate::SymbolicModel;
pub use method::Method;
pub use tape::Tape;

use derivation::{Derivation, Model};
use emit::{Function, Guard, Shape};

/// A robot's derived functions, ready to emit, count or evaluate.
#[derive(Debug, Clone)]
pub struct Generated {
    dof: usize,
    /// The trait methods, in the order the trait declares them ([`Method::ALL`]).
    functions: Vec<Function>,
    /// The base parameters, with the `base-parameters` feature.
    base: Option<BaseParameters>,
    /// The structure of the closed-form inverse kinematics, where the arm has one.
    closed_form: Option<Structure>,
}

impl Generated {
    /// Derives every method of `spec`.
    pub fn new(spec: &ValidSpec) -> Self {
        let mut model = Model::new(spec);
        let n = model.dof;
        // The base parameters come from the regressor's nodes once every method before them
        // is derived, so that finding them renumbers no node of those methods. Without them
        // their methods are not derived and their trait is not implemented.
        // Methods are derived in the order of `Method::ALL`, so one added at its end renumbers
        // no node of those before it.
        let mut methods: Vec<Method> = Vec::new();
        let mut first: Vec<Option<Derivation>> = Vec::new();
        let mut base = None;
        let mut base_found = false;
        for m in Method::ALL {
            if m.of_base_parameters() {
                if !base_found {
                    base = model.base_parameters();
                    base_found = true;
                }
                if base.is_none() {
                    continue;
                }
            }
            let derived = m.derive(&mut model);
            // A closed form the arm's structure does not have is not emitted at all.
            if m.of_closed_form() && derived.is_none() {
                continue;
            }
            first.push(derived);
            methods.push(m);
        }
        let closed_form = model.closed_form_structure();
        let b = base.as_ref().map_or(0, |base| base.columns.len());
        let functions = methods
            .iter()
            .zip(first)
            .map(|(&method, first)| {
                let Some(first) = first else {
                    return function(&model, method, &Derivation::default(), Shape::AlwaysNone, b);
                };
                let shape = method.shape(n, b);
                // Each derivation as it would be emitted (factored where cheaper), so that
                // the choice is between the counts the code will have.
                let emitted = |f: Function| factored(&f).unwrap_or(f);
                let mut best = emitted(function(&model, method, &first, shape.clone(), b));
                for other in method.alternatives(&mut model) {
                    let candidate = emitted(function(&model, method, &other, shape.clone(), b));
                    if tuning::cheaper(&emit::count(&candidate), &emit::count(&best)) {
                        best = candidate;
                    }
                }
                best
            })
            .collect();
        Generated {
            dof: n,
            functions,
            base,
            closed_form,
        }
    }

    /// The structure of the arm's closed-form inverse kinematics, if it has one.
    pub fn closed_form_structure(&self) -> Option<Structure> {
        self.closed_form
    }

    /// Whether `method` is emitted for this arm: every method is, but the base parameters'
    /// without them and a closed-form inverse kinematics the arm's structure does not have.
    pub fn has(&self, method: Method) -> bool {
        self.functions.iter().any(|f| f.method == method)
    }

    /// The base parameters: which regressor columns are kept, and each one's expression in
    /// the full parameters; `None` without the `base-parameters` feature.
    pub fn base_parameters(&self) -> Option<&BaseParameters> {
        self.base.as_ref()
    }

    /// The number of base parameters (0 without them).
    fn base_count(&self) -> usize {
        self.base.as_ref().map_or(0, |b| b.columns.len())
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The operation count of every method, in trait order.
    pub fn op_counts(&self) -> Vec<(Method, OpCount)> {
        self.functions
            .iter()
            .map(|f| (f.method, emit::count(f)))
            .collect()
    }

    /// One method as [`expand_pretty`] formats it, indented as there, from its doc line to its
    /// closing brace: what a review page or a test reads of one method.
    pub fn method_pretty(&self, method: Method) -> String {
        let tokens = method_tokens(
            self.function(method),
            self.dof,
            self.base_count(),
            &scalar_bound(),
        );
        let file: syn::File =
            syn::parse2(quote!(impl Robot { #tokens })).expect("the generator emits valid Rust");
        let text = prettyplease::unparse(&file);
        let body: Vec<&str> = text.lines().skip(1).take_while(|l| *l != "}").collect();
        body.join("\n") + "\n"
    }

    /// The constants `method`'s body binds, `k0`, `k1`, … in order: positive numbers, which
    /// the body writes negated where a term needs.
    pub fn constants(&self, method: Method) -> Vec<f64> {
        emit::emit_body_and_constants(self.function(method), self.dof).1
    }

    /// The function of `method`.
    pub(crate) fn function(&self, method: Method) -> &Function {
        self.functions
            .iter()
            .find(|f| f.method == method)
            .expect("every method is derived")
    }
}

/// One method's function: its derivation's nodes compacted into a graph of their own, named.
fn function(
    model: &Model,
    method: Method,
    derivation: &Derivation,
    shape: Shape,
    base: usize,
) -> Function {
    let n = model.dof;
    let mut roots = derivation.outputs.clone();
    roots.extend(
        derivation
            .guards
            .iter()
            .flat_map(|&(value, floor)| [value, floor]),
    );
    let (graph, ids) = cheapest_hoisting(model.graph.compact(&roots));
    let (outputs, guards) = ids.split_at(derivation.outputs.len());
    // Compaction simplifies again, and may find a pivot to be the constant it always was
    // (zero, for a joint that only repeats the motion of those before it): then the method
    // always returns `None`, as when the derivation saw it. A constant guard is not bound in
    // the emitted code, so it must not be left to the check.
    let never_passes = guards.chunks(2).any(|pair| {
        matches!(
            (graph.as_const(pair[0]), graph.as_const(pair[1])),
            // Constants are finite, so `<=` is the negation of `>`.
            (Some(value), Some(floor)) if value <= floor
        )
    });
    if never_passes {
        return function(
            model,
            method,
            &Derivation::default(),
            Shape::AlwaysNone,
            base,
        );
    }
    Function {
        method,
        graph,
        outputs: outputs.to_vec(),
        output_names: if outputs.is_empty() {
            Vec::new()
        } else {
            method.output_names(n, base)
        },
        guards: guards
            .chunks(2)
            .zip(method.guard_names(n))
            .map(|(pair, name)| Guard {
                value: pair[0],
                floor: pair[1],
                name,
            })
            .collect(),
        shape,
    }
}

/// A compacted graph with its constant factors hoisted, then compacted again, where that
/// leaves less to compute. Hoisting is tried without and with atoms taking numbers, without
/// and with sums taking the number most of their uses share, and with the two ways of
/// choosing which factor takes a number ([`graph::Taker`]) in both orders, each chain from
/// the graph as compacted: the way tried first can leave a graph from which
/// the other finds nothing, where alone it would have found more (the paper's 2R's `C`: 7
/// multiplications, 6 after `First`, 4 after `MostUsed` alone). The first chain is the one
/// that was tried alone before atoms could take numbers, and a later chain's result is
/// taken only where it is cheaper still, so no count rises over it. (The chains with sums
/// taking a shared number come last: their results are kept only where cheaper still.)
fn cheapest_hoisting(compacted: (graph::Graph, Vec<graph::Id>)) -> (graph::Graph, Vec<graph::Id>) {
    hoisting_by(compacted, &HOISTING_CHAINS)
}

/// One chain of hoisting: whether atoms take numbers, whether sums take the number most of
/// their uses share, and the two ways of choosing the factor that takes a number, in order.
type HoistingChain = (bool, bool, [graph::Taker; 2]);

/// The chains [`cheapest_hoisting`] tries, in order.
const HOISTING_CHAINS: [HoistingChain; 8] = {
    use graph::Taker::{First, MostUsed};
    [
        (false, false, [First, MostUsed]),
        (false, false, [MostUsed, First]),
        (true, false, [First, MostUsed]),
        (true, false, [MostUsed, First]),
        (false, true, [First, MostUsed]),
        (false, true, [MostUsed, First]),
        (true, true, [First, MostUsed]),
        (true, true, [MostUsed, First]),
    ]
};

/// The chains tried again on a factored graph ([`factored`]). On the eight bundled arms the
/// other six spared one multiplication more in all (the Planar 3R's `inverse_dynamics_with`),
/// and took three times as long.
const REFACTORED_HOISTING_CHAINS: [HoistingChain; 2] = [HOISTING_CHAINS[0], HOISTING_CHAINS[4]];

/// The cheapest of `chains` applied to `compacted` ([`cheapest_hoisting`]).
fn hoisting_by(
    compacted: (graph::Graph, Vec<graph::Id>),
    chains: &[HoistingChain],
) -> (graph::Graph, Vec<graph::Id>) {
    use graph::{Graph, Id};
    // Each graph kept with its count, so that no graph is counted twice.
    type Counted = ((Graph, Vec<Id>), OpCount);
    let cost = |g: &(Graph, Vec<Id>)| emit::count_nodes(&g.0, &g.1);
    let compacted_cost = cost(&compacted);
    let mut best: Option<Counted> = None;
    for &(scale_atoms, mixed, order) in chains {
        let mut current: Option<Counted> = None;
        for taker in order {
            let (from, from_cost) = current
                .as_ref()
                .map_or((&compacted, &compacted_cost), |(g, c)| (g, c));
            // A graph with numbers hoisting cannot scale stays as it is.
            let Some((hoisted, ids)) = from.0.hoisted(&from.1, taker, scale_atoms, mixed) else {
                continue;
            };
            let candidate = hoisted.compact(&ids);
            let candidate_cost = cost(&candidate);
            if tuning::cheaper(&candidate_cost, from_cost) {
                current = Some((candidate, candidate_cost));
            }
        }
        if let Some(current) = current {
            let so_far = best.as_ref().map_or(&compacted_cost, |(_, c)| c);
            if tuning::cheaper(&current.1, so_far) {
                best = Some(current);
            }
        }
    }
    best.map_or(compacted, |(graph, _)| graph)
}

/// `function` with its sums' shared factors multiplied in once ([`graph::Graph::factored`]),
/// where that leaves less to compute.
fn factored(function: &Function) -> Option<Function> {
    let roots = emit::roots(function);
    let unfactored = emit::count(function);
    let mut best: Option<((graph::Graph, Vec<graph::Id>), OpCount)> = None;
    for (shared, nested) in [(false, false), (true, false), (false, true), (true, true)] {
        let (graph, ids) = function.graph.factored(&roots, shared, nested);
        let candidate = graph.compact(&ids);
        let cost = emit::count_nodes(&candidate.0, &candidate.1);
        if best
            .as_ref()
            .is_none_or(|b| tuning::cost(&cost) < tuning::cost(&b.1))
        {
            best = Some((candidate, cost));
        }
    }
    let (factored, cost) = best?;
    // Where no sum had a factor to share, the graph is the one hoisting already made.
    if tuning::cost(&cost) >= tuning::cost(&unfactored) {
        return None;
    }
    let (graph, ids) = hoisting_by(factored, &REFACTORED_HOISTING_CHAINS);
    let cheaper = tuning::cheaper(&emit::count_nodes(&graph, &ids), &unfactored);
    let (outputs, guards) = ids.split_at(function.outputs.len());
    cheaper.then(|| Function {
        graph,
        outputs: outputs.to_vec(),
        guards: function
            .guards
            .iter()
            .zip(guards.chunks(2))
            .map(|(g, pair)| Guard {
                value: pair[0],
                floor: pair[1],
                name: g.name.clone(),
            })
            .collect(),
        method: function.method,
        output_names: function.output_names.clone(),
        shape: function.shape.clone(),
    })
}

/// The `spec()` method's body: the validated description, SI units, as a literal.
fn spec_literal(spec: &RobotSpec) -> TokenStream {
    let name = &spec.name;
    let convention = match spec.convention {
        Convention::Standard => quote!(::dh_model::Convention::Standard),
        Convention::Modified => quote!(::dh_model::Convention::Modified),
    };
    let gravity: Vec<TokenStream> = spec.gravity.iter().map(|v| emit::literal(*v)).collect();
    let links: Vec<TokenStream> = spec
        .links
        .iter()
        .map(|l| {
            let joint = match l.joint {
                JointKind::Revolute => quote!(::dh_model::JointKind::Revolute),
                JointKind::Prismatic => quote!(::dh_model::JointKind::Prismatic),
            };
            let [a, alpha, d, theta, offset, mass] =
                [l.a, l.alpha, l.d, l.theta, l.offset, l.mass].map(emit::literal);
            let com = if l.com.iter().all(|v| *v == 0.0) {
                quote!(::dh_model::nalgebra::Vector3::zeros())
            } else {
                let c = l.com.iter().map(|v| emit::literal(*v));
                quote!(::dh_model::nalgebra::Vector3::new(#(#c),*))
            };
            let inertia = if l.inertia.iter().all(|v| *v == 0.0) {
                quote!(::dh_model::nalgebra::Matrix3::zeros())
            } else {
                // Matrix3::new takes rows; nalgebra stores columns, so read the transpose.
                let t = l.inertia.transpose();
                let i = t.iter().map(|v| emit::literal(*v));
                quote!(::dh_model::nalgebra::Matrix3::new(#(#i),*))
            };
            let limits = match l.limits {
                Some((lo, hi)) => {
                    let (lo, hi) = (emit::literal(lo), emit::literal(hi));
                    quote!(::core::option::Option::Some((#lo, #hi)))
                }
                None => quote!(::core::option::Option::None),
            };
            let lumped = l.lumped_inertia;
            let [armature, viscous, c_pos, c_neg] =
                [l.armature, l.viscous, l.coulomb[0], l.coulomb[1]].map(emit::literal);
            quote! {
                ::dh_model::LinkSpec {
                    joint: #joint,
                    a: #a,
                    alpha: #alpha,
                    d: #d,
                    theta: #theta,
                    offset: #offset,
                    mass: #mass,
                    com: #com,
                    inertia: #inertia,
                    limits: #limits,
                    lumped_inertia: #lumped,
                    armature: #armature,
                    viscous: #viscous,
                    coulomb: [#c_pos, #c_neg],
                }
            }
        })
        .collect();
    let [base, tool] = [&spec.base, &spec.tool].map(placement_literal);
    quote! {
        ::dh_model::RobotSpec {
            name: ::core::convert::From::from(#name),
            convention: #convention,
            gravity: ::dh_model::nalgebra::Vector3::new(#(#gravity),*),
            links: ::core::convert::From::from([#(#links),*]),
            base: #base,
            tool: #tool,
        }
    }
}

/// A base or tool placement as a literal: the identity by name.
fn placement_literal(p: &Placement) -> TokenStream {
    if p.is_identity() {
        return quote!(::dh_model::Placement::IDENTITY);
    }
    let xyz = p.xyz.iter().map(|v| emit::literal(*v));
    let rpy = p.rpy.iter().map(|v| emit::literal(*v));
    quote! {
        ::dh_model::Placement {
            xyz: ::dh_model::nalgebra::Vector3::new(#(#xyz),*),
            rpy: ::dh_model::nalgebra::Vector3::new(#(#rpy),*),
        }
    }
}

/// The `impl dh_model::Robot<N> for <ty>` block.
pub fn expand(spec: &ValidSpec, ty: &str) -> Result<TokenStream, InvalidTypeName> {
    let ident: Ident = syn::parse_str(ty).map_err(|_| InvalidTypeName(ty.to_string()))?;
    Ok(expand_for(spec, &quote!(), &quote!(#ident), &quote!()))
}

/// A type name [`expand`] cannot write an impl for: not a Rust identifier, or a keyword
/// (`Self`, `fn`), or with generics (`Foo<T>`: the derive handles those from the struct).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InvalidTypeName(pub String);

impl std::fmt::Display for InvalidTypeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` is not a type name the impl can be for; accepted: a Rust identifier that is not a keyword, such as `MyArm` (no generics, spaces or leading digit)",
            self.0
        )
    }
}

impl std::error::Error for InvalidTypeName {}

/// [`expand`] for a type given as tokens, with the impl's generics and where clause (the derive
/// passes the struct's own). The methods' scalar parameter is named `Real`, or `DhReal` where
/// the impl's generics already use `Real`, so that no struct's generics collide with it.
pub fn expand_for(
    spec: &ValidSpec,
    impl_generics: &TokenStream,
    ty: &TokenStream,
    where_clause: &TokenStream,
) -> TokenStream {
    let generated = Generated::new(spec);
    let n = Literal::usize_unsuffixed(spec.dof());
    let name = &spec.name;
    let real = scalar_bound();
    let taken = identifiers(impl_generics);
    let (closed_form_functions, rest): (Vec<&Function>, Vec<&Function>) = generated
        .functions
        .iter()
        .partition(|f| f.method.of_closed_form());
    let (base_functions, rest): (Vec<&Function>, Vec<&Function>) = rest
        .into_iter()
        .partition(|f| f.method.of_base_parameters());
    let (parameter_functions, robot_functions): (Vec<&Function>, Vec<&Function>) =
        rest.into_iter().partition(|f| f.method.of_parameters());
    // The methods' scalar parameter, renamed in each impl's items where the impl's generics
    // use `Real`. `F` needs no such care: the bodies declare their own (a local constant, or
    // the inner function's parameter), which shadows an impl's.
    let own_scalar = |items: TokenStream| {
        if taken.iter().any(|t| t == "Real") {
            rename(items, "Real", "DhReal")
        } else {
            items
        }
    };
    let emit_all = |functions: Vec<&Function>| -> TokenStream {
        let methods = functions
            .into_iter()
            .map(|f| method_tokens(f, spec.dof(), generated.base_count(), &real));
        quote!(#(#methods)*)
    };
    let methods = own_scalar(emit_all(robot_functions));
    let parameter_methods = own_scalar(emit_all(parameter_functions));
    let base_methods = emit_all(base_functions);
    let base_impl = generated.base.as_ref().map(|base| {
        let (base_trait, items) =
            base_parameters_impl(base, &spec.parameters(), spec.dof(), base_methods);
        let items = own_scalar(items);
        quote! {
            #[automatically_derived]
            #[allow(clippy::approx_constant)]
            impl #impl_generics #base_trait for #ty #where_clause {
                #items
            }
        }
    });
    // One impl per trait: every branch and one branch of the same closed form.
    let (pose_functions, position_functions): (Vec<&Function>, Vec<&Function>) =
        closed_form_functions
            .into_iter()
            .partition(|f| matches!(f.method, Method::ClosedFormIk | Method::ClosedFormIkBranch));
    let closed_form_impls = [
        (pose_functions, quote!(::dh_model::ClosedFormIk<#n>)),
        (
            position_functions,
            quote!(::dh_model::ClosedFormPositionIk<#n>),
        ),
    ]
    .into_iter()
    .filter(|(functions, _)| !functions.is_empty())
    .map(|(functions, tr)| {
        let structure = generated
            .closed_form
            .expect("a closed form is derived only for its structure")
            .describe();
        let methods = functions
            .into_iter()
            .map(|f| method_tokens(f, spec.dof(), 0, &real));
        let items = own_scalar(quote!(#(#methods)*));
        quote! {
            #[automatically_derived]
            #[allow(clippy::approx_constant)]
            impl #impl_generics #tr for #ty #where_clause {
                const STRUCTURE: &'static str = #structure;
                #items
            }
        }
    });
    let spec_body = spec_literal(spec);
    let p = Literal::usize_unsuffixed(dh_model::parameters::PER_JOINT * spec.dof());
    let names = dh_model::parameters::parameter_names(spec.dof());
    let values = spec.parameters().into_iter().map(emit::literal);
    quote! {
        #[automatically_derived]
        // Values the user wrote close to a named constant (alpha = 1.5708) are theirs to keep.
        #[allow(clippy::approx_constant)]
        impl #impl_generics ::dh_model::Robot<#n> for #ty #where_clause {
            const NAME: &'static str = #name;
            fn spec(&self) -> ::dh_model::RobotSpec {
                #spec_body
            }
            #methods
        }

        #[automatically_derived]
        #[allow(clippy::approx_constant)]
        impl #impl_generics ::dh_model::Parameters<#n, #p> for #ty #where_clause {
            const PARAMETER_NAMES: [&'static str; #p] = [#(#names),*];
            fn parameters(&self) -> ::dh_model::nalgebra::SVector<f64, #p> {
                ::dh_model::nalgebra::SVector::<f64, #p>::from_column_slice(&[#(#values),*])
            }
            #parameter_methods
        }

        #base_impl

        #(#closed_form_impls)*
    }
}

/// `::dh_model::BaseParameters<N, P, B>` and the items of its impl: the generated methods
/// (`methods`) with the names, the description's values and the linear map.
fn base_parameters_impl(
    base: &BaseParameters,
    parameters: &[f64],
    dof: usize,
    methods: TokenStream,
) -> (TokenStream, TokenStream) {
    let n = Literal::usize_unsuffixed(dof);
    let p = Literal::usize_unsuffixed(parameters.len());
    let b = Literal::usize_unsuffixed(base.columns.len());
    let names = base.names();
    let values = base.to_base(parameters).into_iter().map(emit::literal);
    // Each base parameter as written: its own parameter plus each absorbed one times its
    // coefficient (a coefficient of ±1 written as an addition or a subtraction).
    let maps = base.combinations.iter().map(|terms| {
        let mut sum = TokenStream::new();
        for (i, &(k, c)) in terms.iter().enumerate() {
            let entry = Literal::usize_unsuffixed(k);
            let term = if c.abs() == 1.0 {
                quote!(p[#entry])
            } else {
                let c = emit::literal(c.abs());
                quote!(p[#entry] * ::dh_model::nalgebra::convert::<f64, Real>(#c))
            };
            sum = match (i, c < 0.0) {
                (0, false) => term,
                (0, true) => quote!(-#term),
                (_, false) => quote!(#sum + #term),
                (_, true) => quote!(#sum - #term),
            };
        }
        sum
    });
    let items = quote! {
            const BASE_PARAMETER_NAMES: [&'static str; #b] = [#(#names),*];
            fn base_parameters(&self) -> ::dh_model::nalgebra::SVector<f64, #b> {
                ::dh_model::nalgebra::SVector::<f64, #b>::from_column_slice(&[#(#values),*])
            }
            fn to_base<Real: ::dh_model::nalgebra::RealField + ::core::marker::Copy>(
                &self,
                p: &::dh_model::nalgebra::SVector<Real, #p>,
            ) -> ::dh_model::nalgebra::SVector<Real, #b> {
                ::dh_model::nalgebra::SVector::<Real, #b>::from_column_slice(&[#(#maps),*])
            }
            #methods
    };
    (quote!(::dh_model::BaseParameters<#n, #p, #b>), items)
}

/// Every identifier in `tokens`.
fn identifiers(tokens: &TokenStream) -> Vec<String> {
    tokens
        .clone()
        .into_iter()
        .flat_map(|tree| match tree {
            TokenTree::Ident(i) => vec![i.to_string()],
            TokenTree::Group(g) => identifiers(&g.stream()),
            _ => Vec::new(),
        })
        .collect()
}

/// `tokens` with every identifier `from` written `to`.
fn rename(tokens: TokenStream, from: &str, to: &str) -> TokenStream {
    tokens
        .into_iter()
        .map(|tree| match tree {
            TokenTree::Ident(i) if i == from => TokenTree::Ident(Ident::new(to, i.span())),
            TokenTree::Group(g) => {
                let mut renamed = Group::new(g.delimiter(), rename(g.stream(), from, to));
                renamed.set_span(g.span());
                TokenTree::Group(renamed)
            }
            other => other,
        })
        .collect()
}

/// The generated methods' scalar parameter and its bounds.
fn scalar_bound() -> TokenStream {
    quote!(Real: ::dh_model::nalgebra::RealField + ::core::marker::Copy)
}

/// One trait method: its doc line, signature and body, run through
/// `::dh_model::__private::dispatch` where [`tuning::dispatched`] says so.
fn method_tokens(f: &Function, dof: usize, base: usize, real: &TokenStream) -> TokenStream {
    let n = Literal::usize_unsuffixed(dof);
    let vector = quote!(::dh_model::nalgebra::SVector<Real, #n>);
    let body = emit::emit_body(f, dof);
    let ops = emit::count(f);
    let doc = match f.shape {
        Shape::AlwaysNone => " Always `None`: the mass matrix is singular at every configuration (a joint moves no mass and no inertia).".to_string(),
        _ => format!(" Straight-line code: {}.", emit::describe(&ops)),
    };
    let ident = format_ident!("{}", f.method.name());
    let inputs = f.method.inputs();
    let params: Vec<TokenStream> = inputs
        .iter()
        .map(|&kind| {
            let p = emit::parameter(kind);
            match kind {
                graph::VarKind::Base => {
                    let b = Literal::usize_unsuffixed(base);
                    quote!(#p: &::dh_model::nalgebra::SVector<Real, #b>)
                }
                graph::VarKind::Pose => quote!(#p: &::dh_model::nalgebra::Matrix4<Real>),
                graph::VarKind::Position => quote!(#p: &::dh_model::nalgebra::Vector3<Real>),
                graph::VarKind::Branch => quote!(#p: usize),
                _ => quote!(#p: &#vector),
            }
        })
        .collect();
    let ret = f.method.return_type(dof, base);
    let args: Vec<Ident> = inputs.iter().map(|&kind| emit::parameter(kind)).collect();
    let inner = if !tuning::dispatched(&ops, emit::several_angles(f)) {
        quote! {
            const F: bool = ::dh_model::__private::FUSED;
            #body
        }
    } else {
        // The body once, generic over whether its arithmetic fuses: `dispatch` runs it
        // compiled for AVX2 and FMA where the processor has them and the build does not
        // assume them, else as the build targets. The fused closure must inline into
        // `dispatch`'s function compiled for AVX2 and FMA: a body too large for the inliner's
        // own choice (the Panda's derivatives) would otherwise be compiled apart, without
        // them, and call the library's `fma` for every fused operation (10× slower). The plain
        // closure has the build's own features wherever it is compiled.
        quote! {
            #[inline(always)]
            fn body<#real, const F: bool>(#(#params),*) -> #ret {
                #body
            }
            ::dh_model::__private::dispatch::<Real, _>(
                || body::<Real, { ::dh_model::__private::FUSED }>(#(#args),*),
                #[inline(always)]
                || body::<Real, true>(#(#args),*),
            )
        }
    };
    quote! {
        #[doc = #doc]
        #[inline]
        fn #ident<#real>(&self, #(#params),*) -> #ret {
            #inner
        }
    }
}

/// [`expand`], formatted by prettyplease: what a reviewer reads.
pub fn expand_pretty(spec: &ValidSpec, ty: &str) -> Result<String, InvalidTypeName> {
    let tokens = expand(spec, ty)?;
    let file: syn::File = syn::parse2(tokens).expect("the generator emits valid Rust");
    Ok(prettyplease::unparse(&file))
}
