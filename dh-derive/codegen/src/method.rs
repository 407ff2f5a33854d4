//! The table of emitted methods: each one's name, inputs, return shape, signature, output
//! names and derivations. Emission, counting, the IR evaluator, the review pages and the
//! command line all read it; adding a method is a variant here and its derivation file.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::derivation::{Derivation, Model};
use crate::emit::{Shape, matrix_names, vector_names};
use crate::graph::VarKind::{self, Q, Qd, Qdd, Tau};

/// A method of `dh_model::Robot<N>` that the derive emits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// The last link frame's pose.
    ForwardKinematics,
    /// Every link frame's pose.
    LinkFrames,
    /// The geometric Jacobian of the last link frame's origin.
    Jacobian,
    /// The pose and the Jacobian, sharing their work.
    ForwardKinematicsAndJacobian,
    /// `M(q)`.
    MassMatrix,
    /// Christoffel `C(q, q̇)`.
    CoriolisMatrix,
    /// `G(q)`.
    GravityTorques,
    /// `τ(q, q̇, q̈)`.
    InverseDynamics,
    /// `q̈(q, q̇, τ)`, `None` where `M` is not positive definite.
    ForwardDynamics,
    /// `T(q, q̇)`.
    KineticEnergy,
    /// `U(q)`.
    PotentialEnergy,
    /// `J̇ q̇`, the end point's acceleration at `q̈ = 0`.
    JacobianDrift,
    /// `F(q̇)`, viscous and Coulomb friction.
    FrictionTorques,
    /// `Y(q, q̇, q̈)`, the torques per unit of each dynamic parameter (`dh_model::Parameters`).
    Regressor,
    /// `Y_b(q, q̇, q̈)`, the regressor's columns of the base parameters
    /// (`dh_model::BaseParameters`).
    BaseRegressor,
    /// `τ(q, q̇, q̈; β)`, inverse dynamics with the base parameters as inputs
    /// (`dh_model::BaseParameters`).
    InverseDynamicsWith,
    /// `G(q; β)` (`dh_model::BaseParameters`).
    GravityTorquesWith,
    /// `M(q; β)` (`dh_model::BaseParameters`).
    MassMatrixWith,
    /// `(∂τ/∂q, ∂τ/∂q̇)` at `(q, q̇, q̈)`.
    InverseDynamicsDerivatives,
    /// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)` at `(q, q̇, τ)`, `None` where forward dynamics is.
    ForwardDynamicsDerivatives,
    /// Every branch of a planar two-link arm's joints that put the tool at a position
    /// (`dh_model::ClosedFormPositionIk`).
    ClosedFormPositionIk,
    /// Every branch of a six-joint arm's joints that give a pose (`dh_model::ClosedFormIk`).
    ClosedFormIk,
    /// One branch of [`Method::ClosedFormPositionIk`], by its number.
    ClosedFormPositionIkBranch,
    /// One branch of [`Method::ClosedFormIk`], by its number.
    ClosedFormIkBranch,
}

/// Beyond this many joints the Coriolis matrix is derived only by the recursive construction,
/// and inverse dynamics is not also assembled as `M q̈ + C q̇ + G` (which takes the Christoffel
/// form's `C`). The Christoffel symbols of `∂M/∂q` grow as about n^3.2 in nodes, the recursive
/// construction as n². On chains of revolute joints with full inertias the Christoffel form's
/// `C` is the one emitted up to 9 joints (and the Panda's, 983 multiplications with one
/// triangle's symbols, against 1046),
/// the recursive one from 10; at 12 they take 7101 and 4492 operations, and the assembled
/// inverse dynamics 8086 against Newton–Euler's 1086. Deriving them past that only costs
/// expansion time: docs/performance.md, "Expansion time".
pub(crate) const CHRISTOFFEL_MAX_JOINTS: usize = 12;

impl Method {
    /// Every method, in the order the trait declares them (and the expansion lists them). Each
    /// method's first derivation is made in this order, so a method added at the end
    /// renumbers no node (and changes no text) of the methods before it.
    pub const ALL: [Method; 24] = [
        Method::ForwardKinematics,
        Method::LinkFrames,
        Method::Jacobian,
        Method::ForwardKinematicsAndJacobian,
        Method::MassMatrix,
        Method::CoriolisMatrix,
        Method::GravityTorques,
        Method::InverseDynamics,
        Method::ForwardDynamics,
        Method::KineticEnergy,
        Method::PotentialEnergy,
        Method::JacobianDrift,
        Method::FrictionTorques,
        Method::Regressor,
        Method::BaseRegressor,
        Method::InverseDynamicsWith,
        Method::GravityTorquesWith,
        Method::MassMatrixWith,
        Method::InverseDynamicsDerivatives,
        Method::ForwardDynamicsDerivatives,
        Method::ClosedFormPositionIk,
        Method::ClosedFormIk,
        Method::ClosedFormPositionIkBranch,
        Method::ClosedFormIkBranch,
    ];

    /// The trait method's name.
    pub fn name(self) -> &'static str {
        match self {
            Method::ForwardKinematics => "forward_kinematics",
            Method::LinkFrames => "link_frames",
            Method::Jacobian => "jacobian",
            Method::ForwardKinematicsAndJacobian => "forward_kinematics_and_jacobian",
            Method::MassMatrix => "mass_matrix",
            Method::CoriolisMatrix => "coriolis_matrix",
            Method::GravityTorques => "gravity_torques",
            Method::InverseDynamics => "inverse_dynamics",
            Method::ForwardDynamics => "forward_dynamics",
            Method::KineticEnergy => "kinetic_energy",
            Method::PotentialEnergy => "potential_energy",
            Method::JacobianDrift => "jacobian_drift",
            Method::FrictionTorques => "friction_torques",
            Method::Regressor => "regressor",
            Method::BaseRegressor => "base_regressor",
            Method::InverseDynamicsWith => "inverse_dynamics_with",
            Method::GravityTorquesWith => "gravity_torques_with",
            Method::MassMatrixWith => "mass_matrix_with",
            Method::InverseDynamicsDerivatives => "inverse_dynamics_derivatives",
            Method::ForwardDynamicsDerivatives => "forward_dynamics_derivatives",
            Method::ClosedFormPositionIk => "closed_form_position_ik",
            Method::ClosedFormIk => "closed_form_ik",
            Method::ClosedFormPositionIkBranch => "closed_form_position_ik_branch",
            Method::ClosedFormIkBranch => "closed_form_ik_branch",
        }
    }

    /// Whether the method belongs to `dh_model::Parameters` rather than `dh_model::Robot`.
    pub fn of_parameters(self) -> bool {
        matches!(self, Method::Regressor)
    }

    /// Whether the method belongs to `dh_model::BaseParameters`.
    pub fn of_base_parameters(self) -> bool {
        matches!(
            self,
            Method::BaseRegressor
                | Method::InverseDynamicsWith
                | Method::GravityTorquesWith
                | Method::MassMatrixWith
        )
    }

    /// Whether the method belongs to a closed-form inverse kinematics trait
    /// (`dh_model::ClosedFormIk`, `dh_model::ClosedFormPositionIk`), implemented only for arms
    /// whose structure has one.
    pub fn of_closed_form(self) -> bool {
        matches!(
            self,
            Method::ClosedFormPositionIk
                | Method::ClosedFormIk
                | Method::ClosedFormPositionIkBranch
                | Method::ClosedFormIkBranch
        )
    }

    /// The method called `name`.
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The vectors it takes, in order, each `N` joint values.
    pub fn inputs(self) -> &'static [VarKind] {
        match self {
            Method::ForwardKinematics
            | Method::LinkFrames
            | Method::Jacobian
            | Method::ForwardKinematicsAndJacobian
            | Method::MassMatrix
            | Method::GravityTorques
            | Method::PotentialEnergy => &[Q],
            Method::CoriolisMatrix | Method::KineticEnergy | Method::JacobianDrift => &[Q, Qd],
            Method::InverseDynamics
            | Method::Regressor
            | Method::BaseRegressor
            | Method::InverseDynamicsDerivatives => &[Q, Qd, Qdd],
            Method::InverseDynamicsWith => &[Q, Qd, Qdd, VarKind::Base],
            Method::GravityTorquesWith | Method::MassMatrixWith => &[Q, VarKind::Base],
            Method::FrictionTorques => &[Qd],
            Method::ForwardDynamics | Method::ForwardDynamicsDerivatives => &[Q, Qd, Tau],
            Method::ClosedFormPositionIk => &[VarKind::Position],
            Method::ClosedFormIk => &[VarKind::Pose],
            Method::ClosedFormPositionIkBranch => &[VarKind::Position, VarKind::Branch],
            Method::ClosedFormIkBranch => &[VarKind::Pose, VarKind::Branch],
        }
    }

    /// The shape of its result for `n` joints and `base` base parameters.
    pub fn shape(self, n: usize, base: usize) -> Shape {
        match self {
            Method::ForwardKinematics => Shape::Matrix4,
            Method::LinkFrames => Shape::Matrix4Array(n),
            Method::Jacobian => Shape::Matrix(6, n),
            Method::ForwardKinematicsAndJacobian => Shape::PoseAndJacobian(n),
            Method::MassMatrix | Method::CoriolisMatrix => Shape::Matrix(n, n),
            Method::GravityTorques | Method::InverseDynamics | Method::FrictionTorques => {
                Shape::Vector(n)
            }
            Method::ForwardDynamics => Shape::GuardedVector(n),
            Method::KineticEnergy | Method::PotentialEnergy => Shape::Scalar,
            Method::JacobianDrift => Shape::Vector(6),
            Method::Regressor => Shape::Matrix(n, dh_model::parameters::PER_JOINT * n),
            Method::BaseRegressor => Shape::Matrix(n, base),
            Method::InverseDynamicsWith | Method::GravityTorquesWith => Shape::Vector(n),
            Method::MassMatrixWith => Shape::Matrix(n, n),
            Method::InverseDynamicsDerivatives => Shape::Matrices(n, 2),
            Method::ForwardDynamicsDerivatives => Shape::GuardedMatrices(n, 3),
            Method::ClosedFormPositionIk => Shape::Branches(n, 2),
            Method::ClosedFormIk => Shape::Branches(n, 8),
            Method::ClosedFormPositionIkBranch | Method::ClosedFormIkBranch => Shape::Branch(n),
        }
    }

    /// The names of its outputs' bindings, in the order of the shape (empty: written inline
    /// in the return value), and the prefix of its guards' names.
    pub(crate) fn output_names(self, n: usize, base: usize) -> Vec<String> {
        match self {
            Method::ForwardKinematics => vec![String::new(); 16],
            Method::LinkFrames => vec![String::new(); 16 * n],
            Method::Jacobian => vec![String::new(); 6 * n],
            Method::ForwardKinematicsAndJacobian => vec![String::new(); 16 + 6 * n],
            Method::MassMatrix => matrix_names("m", n, n, n),
            Method::CoriolisMatrix => matrix_names("cm", n, n, n),
            Method::GravityTorques => vector_names("g", n),
            Method::InverseDynamics => vector_names("tau", n),
            Method::ForwardDynamics => vector_names("qdd", n),
            Method::KineticEnergy => vec!["kinetic".into()],
            Method::PotentialEnergy => vec!["potential".into()],
            Method::JacobianDrift => vec![String::new(); 6],
            Method::FrictionTorques => vector_names("friction", n),
            Method::Regressor => vec![String::new(); dh_model::parameters::PER_JOINT * n * n],
            Method::BaseRegressor => vec![String::new(); n * base],
            Method::InverseDynamicsWith => vector_names("tau", n),
            Method::GravityTorquesWith => vector_names("g", n),
            Method::MassMatrixWith => matrix_names("m", n, n, n),
            Method::InverseDynamicsDerivatives => [
                matrix_names("dtau_dq", n, n, n),
                matrix_names("dtau_dqd", n, n, n),
            ]
            .concat(),
            Method::ForwardDynamicsDerivatives => [
                matrix_names("dqdd_dq", n, n, n),
                matrix_names("dqdd_dqd", n, n, n),
                matrix_names("minv", n, n, n),
            ]
            .concat(),
            Method::ClosedFormPositionIk => vec![String::new(); 2 * n + 2],
            Method::ClosedFormIk => vec![String::new(); 8 * n + 8],
            Method::ClosedFormPositionIkBranch | Method::ClosedFormIkBranch => {
                vec![String::new(); n + 1]
            }
        }
    }

    /// The names of its guards' bindings.
    pub(crate) fn guard_names(self, n: usize) -> Vec<String> {
        match self {
            Method::ForwardDynamics | Method::ForwardDynamicsDerivatives => {
                vector_names("pivot", n)
            }
            _ => Vec::new(),
        }
    }

    /// The return type, in terms of the scalar `Real`, for `n` joints.
    pub(crate) fn return_type(self, n: usize, base: usize) -> TokenStream {
        let n_joints = n;
        let n = Literal::usize_unsuffixed(n);
        let vector = quote!(::dh_model::nalgebra::SVector<Real, #n>);
        match self {
            Method::ForwardKinematics => quote!(::dh_model::nalgebra::Matrix4<Real>),
            Method::LinkFrames => quote!([::dh_model::nalgebra::Matrix4<Real>; #n]),
            Method::Jacobian => quote!(::dh_model::nalgebra::SMatrix<Real, 6, #n>),
            Method::ForwardKinematicsAndJacobian => quote!((
                ::dh_model::nalgebra::Matrix4<Real>,
                ::dh_model::nalgebra::SMatrix<Real, 6, #n>
            )),
            Method::MassMatrix | Method::CoriolisMatrix => {
                quote!(::dh_model::nalgebra::SMatrix<Real, #n, #n>)
            }
            Method::GravityTorques | Method::InverseDynamics | Method::FrictionTorques => vector,
            Method::ForwardDynamics => quote!(::core::option::Option<#vector>),
            Method::KineticEnergy | Method::PotentialEnergy => quote!(Real),
            Method::JacobianDrift => quote!(::dh_model::nalgebra::SVector<Real, 6>),
            Method::Regressor => {
                let p = Literal::usize_unsuffixed(dh_model::parameters::PER_JOINT * n_joints);
                quote!(::dh_model::nalgebra::SMatrix<Real, #n, #p>)
            }
            Method::BaseRegressor => {
                let b = Literal::usize_unsuffixed(base);
                quote!(::dh_model::nalgebra::SMatrix<Real, #n, #b>)
            }
            Method::InverseDynamicsWith | Method::GravityTorquesWith => vector,
            Method::MassMatrixWith => quote!(::dh_model::nalgebra::SMatrix<Real, #n, #n>),
            Method::InverseDynamicsDerivatives => {
                let m = quote!(::dh_model::nalgebra::SMatrix<Real, #n, #n>);
                quote!((#m, #m))
            }
            Method::ForwardDynamicsDerivatives => {
                let m = quote!(::dh_model::nalgebra::SMatrix<Real, #n, #n>);
                quote!(::core::option::Option<(#m, #m, #m)>)
            }
            Method::ClosedFormPositionIk | Method::ClosedFormIk => {
                quote!(::dh_model::IkBranches<Real, #n>)
            }
            Method::ClosedFormPositionIkBranch | Method::ClosedFormIkBranch => {
                quote!(::core::option::Option<#vector>)
            }
        }
    }

    /// Its derivation: `None` where the result never exists (forward dynamics of a robot whose
    /// mass matrix is singular at every configuration).
    pub(crate) fn derive(self, model: &mut Model) -> Option<Derivation> {
        Some(match self {
            Method::ForwardKinematics => model.forward_kinematics().into(),
            Method::LinkFrames => model.link_frames().concat().into(),
            Method::Jacobian => model.jacobian().into(),
            Method::ForwardKinematicsAndJacobian => [model.forward_kinematics(), model.jacobian()]
                .concat()
                .into(),
            Method::MassMatrix => model.mass_matrix().into(),
            Method::CoriolisMatrix if model.dof <= CHRISTOFFEL_MAX_JOINTS => {
                model.coriolis_matrix().into()
            }
            Method::CoriolisMatrix => model.coriolis_matrix_recursive().into(),
            Method::GravityTorques => model.gravity_torques().into(),
            Method::InverseDynamics => model.inverse_dynamics(),
            Method::ForwardDynamics => return model.forward_dynamics(),
            Method::KineticEnergy => vec![model.kinetic_energy()].into(),
            Method::PotentialEnergy => vec![model.potential_energy()].into(),
            Method::JacobianDrift => model.jacobian_drift().into(),
            Method::FrictionTorques => model.friction_torques().into(),
            Method::Regressor => model.regressor().into(),
            Method::BaseRegressor => model.base_regressor().into(),
            Method::InverseDynamicsWith => model.inverse_dynamics_with().into(),
            Method::GravityTorquesWith => model.gravity_torques_with().into(),
            Method::MassMatrixWith => model.mass_matrix_with().into(),
            Method::InverseDynamicsDerivatives => model.inverse_dynamics_derivatives(false).into(),
            Method::ForwardDynamicsDerivatives => return model.forward_dynamics_derivatives(false),
            // `None`: the arm has no such closed form, and the trait is not implemented.
            Method::ClosedFormPositionIk => return model.closed_form_position_ik(false),
            Method::ClosedFormIk => return model.closed_form_ik(false),
            Method::ClosedFormPositionIkBranch => return model.closed_form_position_ik(true),
            Method::ClosedFormIkBranch => return model.closed_form_ik(true),
        })
    }

    /// Other derivations of the same result, of which the emitter takes the cheapest. They are
    /// derived after every method's first derivation, so that an alternative added later does
    /// not renumber the nodes (and reorder the text) of the methods before it.
    pub(crate) fn alternatives(self, model: &mut Model) -> Vec<Derivation> {
        let christoffel = model.dof <= CHRISTOFFEL_MAX_JOINTS;
        match self {
            Method::GravityTorques => vec![
                model.gravity_from_potential().into(),
                model.gravity_from_regrouped_potential().into(),
            ],
            Method::KineticEnergy => vec![vec![model.kinetic_energy_regrouped()].into()],
            Method::JacobianDrift => vec![
                model.jacobian_drift_recursive(false).into(),
                model.jacobian_drift_recursive(true).into(),
            ],
            Method::InverseDynamics if christoffel => {
                vec![model.inverse_dynamics_assembled().into()]
            }
            Method::CoriolisMatrix if christoffel => vec![
                model.coriolis_matrix_recursive().into(),
                model.coriolis_matrix_from_torques().into(),
                model.coriolis_matrix_from_rate().into(),
            ],
            Method::InverseDynamicsDerivatives => {
                vec![model.inverse_dynamics_derivatives(true).into()]
            }
            Method::ForwardDynamicsDerivatives => model
                .forward_dynamics_derivatives(true)
                .into_iter()
                .collect(),
            _ => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Method;
    use crate::Shape;
    use proptest::prelude::*;

    /// The entries a shape holds.
    fn entries(shape: &Shape) -> usize {
        match *shape {
            Shape::Scalar => 1,
            Shape::Vector(n) | Shape::GuardedVector(n) => n,
            Shape::Matrix(rows, columns) => rows * columns,
            Shape::Matrix4 => 16,
            Shape::Matrix4Array(n) => 16 * n,
            Shape::PoseAndJacobian(n) => 16 + 6 * n,
            Shape::Matrices(n, k) | Shape::GuardedMatrices(n, k) => k * n * n,
            Shape::Branches(n, k) => k * (n + 1),
            Shape::Branch(n) => n + 1,
            Shape::AlwaysNone => 0,
        }
    }

    /// Each derived function's outputs fill its shape and have one name each.
    fn table_fits(spec: &dh_model::RobotSpec) -> Result<(), TestCaseError> {
        let generated = crate::Generated::new(&spec.clone().validated().unwrap());
        for method in Method::ALL.into_iter().filter(|&m| generated.has(m)) {
            let f = generated.function(method);
            let name = method.name();
            prop_assert_eq!(entries(&f.shape), f.outputs.len(), "{}", name);
            if !f.outputs.is_empty() {
                prop_assert_eq!(f.output_names.len(), f.outputs.len(), "{}", name);
            }
        }
        Ok(())
    }

    #[test]
    fn each_method_is_found_by_its_name() {
        for method in Method::ALL {
            assert_eq!(Method::from_name(method.name()), Some(method));
        }
        assert_eq!(Method::from_name("mass"), None);
    }

    #[test]
    fn the_table_fits_the_closed_forms() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../generated/robots");
        for file in ["puma560", "twolink"] {
            let spec = dh_model::RobotSpec::from_toml_file(format!("{dir}/{file}.toml")).unwrap();
            table_fits(&spec).unwrap();
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]

        #[test]
        fn the_table_fits_the_derivations(spec in dh_model::arbitrary::robot_spec(1..=4)) {
            table_fits(&spec)?;
        }
    }
}
