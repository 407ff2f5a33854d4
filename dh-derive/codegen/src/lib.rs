//! The symbolic engine of **dhrobot**: a robot's kinematics and dynamics derived on a
//! hash-consed expression DAG ([`graph`]), emitted as straight-line Rust ([`emit`]), counted,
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
//! "#).unwrap();
//! let code = dh_codegen::expand_pretty(&spec, "Pendulum");
//! assert!(code.contains("impl ::dh_model::Robot<1> for Pendulum"));
//! let model = dh_codegen::SymbolicModel::new(&spec).unwrap();
//! assert!((model.mass_matrix(&[0.3])[(0, 0)] - 2.0).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

pub mod derive;
pub mod emit;
mod evaluate;
pub mod graph;
pub mod vector;

use dh_model::{Convention, JointKind, RobotSpec};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

pub use emit::{Function, OpCount, Shape};
pub use evaluate::SymbolicModel;

use derive::Derived;
use emit::{matrix_names, vector_names};
use graph::Id;

/// A robot's derived functions, ready to emit, count or evaluate.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The derivations.
    pub derived: Derived,
    /// The trait methods, in the order the trait declares them.
    pub functions: Vec<Function>,
}

impl Generated {
    /// Derives every function of `spec`, which must be valid ([`RobotSpec::validate`]; the
    /// derive, the CLI and [`SymbolicModel::new`] check it first).
    ///
    /// # Panics
    /// On a spec with non-finite numbers, which validation rejects.
    pub fn new(spec: &RobotSpec) -> Self {
        use graph::VarKind::{Q, Qd, Qdd, Tau};
        let d = derive::derive(spec);
        let n = d.dof;
        let function = |name,
                        inputs: &[graph::VarKind],
                        outputs: &[Id],
                        names: Vec<String>,
                        guards: &[(Id, String)],
                        shape| {
            let mut roots = outputs.to_vec();
            roots.extend(guards.iter().map(|g| g.0));
            let (graph, ids) = d.graph.compact(&roots);
            let (outputs, guard_ids) = ids.split_at(outputs.len());
            Function {
                name,
                inputs: inputs.to_vec(),
                graph,
                outputs: outputs.to_vec(),
                output_names: names,
                guards: guard_ids
                    .iter()
                    .zip(guards)
                    .map(|(id, (_, name))| (*id, name.clone()))
                    .collect(),
                shape,
            }
        };
        // Where the same function has two derivations, emit the cheaper (a sine or cosine
        // counted as ten operations).
        let cheaper = |a: Function, b: Function| -> Function {
            let cost = |f: &Function| {
                let o = emit::count(f);
                o.add + o.mul + 10 * (o.trig + o.sqrt + o.div)
            };
            if cost(&b) < cost(&a) { b } else { a }
        };
        let unnamed = |k: usize| vec![String::new(); k];
        let frames: Vec<Id> = d.link_frames.iter().flatten().copied().collect();
        let (fd_outputs, fd_pivots, fd_shape) = match &d.forward_dynamics {
            Some((x, pivots)) => (x.clone(), pivots.clone(), Shape::GuardedVector(n)),
            None => (vec![], vec![], Shape::AlwaysNone),
        };
        let pivots: Vec<(Id, String)> = fd_pivots
            .iter()
            .zip(vector_names("pivot", n))
            .map(|(id, name)| (*id, name))
            .collect();
        let functions = vec![
            function(
                "forward_kinematics",
                &[Q],
                &d.forward_kinematics,
                unnamed(16),
                &[],
                Shape::Matrix4,
            ),
            function(
                "link_frames",
                &[Q],
                &frames,
                unnamed(16 * n),
                &[],
                Shape::Matrix4Array(n),
            ),
            function(
                "jacobian",
                &[Q],
                &d.jacobian,
                unnamed(6 * n),
                &[],
                Shape::Matrix(6, n),
            ),
            function(
                "forward_kinematics_and_jacobian",
                &[Q],
                &[d.forward_kinematics.to_vec(), d.jacobian.clone()].concat(),
                unnamed(16 + 6 * n),
                &[],
                Shape::PoseAndJacobian(n),
            ),
            function(
                "mass_matrix",
                &[Q],
                &d.mass_matrix,
                matrix_names("m", n, n, n),
                &[],
                Shape::Matrix(n, n),
            ),
            function(
                "coriolis_matrix",
                &[Q, Qd],
                &d.coriolis_matrix,
                matrix_names("cm", n, n, n),
                &[],
                Shape::Matrix(n, n),
            ),
            cheaper(
                function(
                    "gravity_torques",
                    &[Q],
                    &d.gravity_torques,
                    vector_names("g", n),
                    &[],
                    Shape::Vector(n),
                ),
                function(
                    "gravity_torques",
                    &[Q],
                    &d.gravity_from_potential,
                    vector_names("g", n),
                    &[],
                    Shape::Vector(n),
                ),
            ),
            cheaper(
                function(
                    "inverse_dynamics",
                    &[Q, Qd, Qdd],
                    &d.inverse_dynamics,
                    vector_names("tau", n),
                    &[],
                    Shape::Vector(n),
                ),
                function(
                    "inverse_dynamics",
                    &[Q, Qd, Qdd],
                    &d.inverse_dynamics_assembled,
                    vector_names("tau", n),
                    &[],
                    Shape::Vector(n),
                ),
            ),
            function(
                "forward_dynamics",
                &[Q, Qd, Tau],
                &fd_outputs,
                vector_names("qdd", n),
                &pivots,
                fd_shape,
            ),
            function(
                "kinetic_energy",
                &[Q, Qd],
                &[d.kinetic_energy],
                vec!["kinetic".into()],
                &[],
                Shape::Scalar,
            ),
            function(
                "potential_energy",
                &[Q],
                &[d.potential_energy],
                vec!["potential".into()],
                &[],
                Shape::Scalar,
            ),
        ];
        Generated {
            derived: d,
            functions,
        }
    }

    /// The operation count of every function, in trait order.
    pub fn op_counts(&self) -> Vec<(&'static str, OpCount)> {
        self.functions
            .iter()
            .map(|f| (f.name, emit::count(f)))
            .collect()
    }

    /// The function called `name`.
    pub fn function(&self, name: &str) -> Option<&Function> {
        self.functions.iter().find(|f| f.name == name)
    }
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
                }
            }
        })
        .collect();
    quote! {
        ::dh_model::RobotSpec {
            name: ::core::convert::From::from(#name),
            convention: #convention,
            gravity: ::dh_model::nalgebra::Vector3::new(#(#gravity),*),
            links: ::core::convert::From::from([#(#links),*]),
        }
    }
}

/// The `impl dh_model::Robot<N> for <ty>` block for a valid `spec`.
pub fn expand(spec: &RobotSpec, ty: &str) -> TokenStream {
    let ident = format_ident!("{}", ty);
    expand_for(spec, &quote!(), &quote!(#ident), &quote!())
}

/// [`expand`] for a type given as tokens, with the impl's generics and where clause (the derive
/// passes the struct's own). The methods' scalar parameter is named `Real`, not `T`, so that a
/// struct generic over `T` does not collide with it.
pub fn expand_for(
    spec: &RobotSpec,
    impl_generics: &TokenStream,
    ty: &TokenStream,
    where_clause: &TokenStream,
) -> TokenStream {
    let generated = Generated::new(spec);
    let n = Literal::usize_unsuffixed(spec.dof());
    let name = &spec.name;
    let real = quote!(Real: ::dh_model::nalgebra::RealField + ::core::marker::Copy);
    let vector = quote!(::dh_model::nalgebra::SVector<Real, #n>);
    let methods: Vec<TokenStream> = generated
        .functions
        .iter()
        .map(|f| {
            let body = emit::emit_body(f, spec.dof());
            let ops = emit::count(f);
            let doc = match f.shape {
                Shape::AlwaysNone => " Always `None`: the mass matrix is singular at every configuration (a joint moves no mass and no inertia).".to_string(),
                _ => format!(" Straight-line code: {}.", emit::describe(&ops)),
            };
            let ident = format_ident!("{}", f.name);
            let (params, ret) = match f.name {
                "forward_kinematics" => (
                    quote!(q: &#vector),
                    quote!(::dh_model::nalgebra::Matrix4<Real>),
                ),
                "link_frames" => (
                    quote!(q: &#vector),
                    quote!([::dh_model::nalgebra::Matrix4<Real>; #n]),
                ),
                "jacobian" => (
                    quote!(q: &#vector),
                    quote!(::dh_model::nalgebra::SMatrix<Real, 6, #n>),
                ),
                "forward_kinematics_and_jacobian" => (
                    quote!(q: &#vector),
                    quote!((
                        ::dh_model::nalgebra::Matrix4<Real>,
                        ::dh_model::nalgebra::SMatrix<Real, 6, #n>
                    )),
                ),
                "mass_matrix" => (
                    quote!(q: &#vector),
                    quote!(::dh_model::nalgebra::SMatrix<Real, #n, #n>),
                ),
                "coriolis_matrix" => (
                    quote!(q: &#vector, qd: &#vector),
                    quote!(::dh_model::nalgebra::SMatrix<Real, #n, #n>),
                ),
                "gravity_torques" => (quote!(q: &#vector), quote!(#vector)),
                "inverse_dynamics" => (
                    quote!(q: &#vector, qd: &#vector, qdd: &#vector),
                    quote!(#vector),
                ),
                "forward_dynamics" => (
                    quote!(q: &#vector, qd: &#vector, tau: &#vector),
                    quote!(::core::option::Option<#vector>),
                ),
                "kinetic_energy" => (quote!(q: &#vector, qd: &#vector), quote!(Real)),
                "potential_energy" => (quote!(q: &#vector), quote!(Real)),
                other => unreachable!("no signature for {other}"),
            };
            let args: Vec<Ident> = f.inputs.iter().map(|&kind| emit::parameter(kind)).collect();
            let inner = if ops.add + ops.mul < DISPATCH_MIN_OPS && !emit::batches_trig(f) {
                quote! {
                    const F: bool = ::dh_model::__private::FUSED;
                    #body
                }
            } else {
                // The body once, generic over whether its arithmetic fuses: `dispatch` runs it
                // compiled for AVX2 and FMA where the processor has them and the build does not
                // assume them, else as the build targets.
                quote! {
                    #[inline(always)]
                    fn body<#real, const F: bool>(#params) -> #ret {
                        #body
                    }
                    ::dh_model::__private::dispatch::<Real, _>(
                        || body::<Real, { ::dh_model::__private::FUSED }>(#(#args),*),
                        || body::<Real, true>(#(#args),*),
                    )
                }
            };
            quote! {
                #[doc = #doc]
                #[inline]
                fn #ident<#real>(&self, #params) -> #ret {
                    #inner
                }
            }
        })
        .collect();
    let spec_body = spec_literal(spec);
    quote! {
        #[automatically_derived]
        // Values the user wrote close to a named constant (alpha = 1.5708) are theirs to keep.
        #[allow(clippy::approx_constant)]
        impl #impl_generics ::dh_model::Robot<#n> for #ty #where_clause {
            const NAME: &'static str = #name;
            fn spec(&self) -> ::dh_model::RobotSpec {
                #spec_body
            }
            #(#methods)*
        }
    }
}

/// Functions of fewer additions and multiplications than this, and without a batched
/// `sin_cos`, run as the build targets, never through `dh_model::fused::dispatch`: its call
/// would cost about what fusing saves (the TwoLink's one-angle mass matrix took 7.1 ns
/// dispatched against 6.4 ns). A batched `sin_cos` is worth the call at any size: dispatched,
/// it is the four-lane fused kernel instead of two lanes unfused (the Puma's gravity torques,
/// 32 operations, 27 → 15 ns in a default build).
const DISPATCH_MIN_OPS: usize = 64;

/// [`expand`], formatted by prettyplease: what a reviewer reads.
pub fn expand_pretty(spec: &RobotSpec, ty: &str) -> String {
    let tokens = expand(spec, ty);
    let file: syn::File = syn::parse2(tokens).expect("the generator emits valid Rust");
    prettyplease::unparse(&file)
}
