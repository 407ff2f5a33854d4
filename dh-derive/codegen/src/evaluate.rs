//! The IR evaluator: the generated functions computed straight from the graph, so that any
//! spec can be checked numerically without compiling its code.

use dh_model::nalgebra::{DMatrix, DVector, Matrix4, Vector3};
use dh_model::{ModelError, RobotSpec};

use crate::graph::Var;
use crate::tape::Tape;
use crate::{Generated, Method, Shape};

/// A robot's generated functions, evaluated in `f64` from the expression graph.
#[derive(Debug, Clone)]
pub struct SymbolicModel {
    generated: Generated,
}

impl SymbolicModel {
    /// Validates `spec` and derives its functions.
    pub fn new(spec: &RobotSpec) -> Result<Self, ModelError> {
        let spec = spec.clone().validated().map_err(ModelError::InvalidSpec)?;
        Ok(SymbolicModel {
            generated: Generated::new(&spec),
        })
    }

    /// The derivations behind this model.
    pub fn generated(&self) -> &Generated {
        &self.generated
    }

    fn n(&self) -> usize {
        self.generated.dof
    }

    /// Evaluates `method`'s graph at `inputs`, one slice of joint values per entry of
    /// [`Method::inputs`] in its order: its outputs in the order of its shape, then each guard's
    /// value and floor.
    ///
    /// # Panics
    /// If the inputs are not one slice of `n` values per input of the method.
    pub fn evaluate(&self, method: Method, inputs: &[&[f64]]) -> Vec<f64> {
        let n = self.n();
        let kinds = method.inputs();
        assert_eq!(
            inputs.len(),
            kinds.len(),
            "{} takes {kinds:?}",
            method.name()
        );
        let base = self
            .generated
            .base_parameters()
            .map_or(0, |b| b.columns.len());
        for (v, kind) in inputs.iter().zip(kinds) {
            let expected = kind.length(n, base);
            assert_eq!(
                v.len(),
                expected,
                "expected {expected} values, got {}",
                v.len()
            );
        }
        let f = self.generated.function(method);
        let mut roots = f.outputs.clone();
        roots.extend(f.guards.iter().flat_map(|g| [g.value, g.floor]));
        f.graph.evaluate(&roots, &|v: Var| {
            let k = kinds
                .iter()
                .position(|&kind| kind == v.kind)
                .expect("a function reads only its own inputs");
            inputs[k][v.index]
        })
    }

    /// `method` flattened for repeated evaluation: the same values as [`SymbolicModel::evaluate`]
    /// without the graph walk per call. Its outputs are the method's, without the guards.
    pub fn tape(&self, method: Method) -> Tape {
        let kinds = method.inputs();
        let base = self
            .generated
            .base_parameters()
            .map_or(0, |b| b.columns.len());
        let lengths: Vec<usize> = kinds.iter().map(|k| k.length(self.n(), base)).collect();
        let f = self.generated.function(method);
        Tape::new(&f.graph, &f.outputs, kinds, &lengths)
    }

    /// The last link frame's pose.
    pub fn forward_kinematics(&self, q: &[f64]) -> Matrix4<f64> {
        Matrix4::from_row_slice(&self.evaluate(Method::ForwardKinematics, &[q]))
    }

    /// Every link frame's pose.
    pub fn link_frames(&self, q: &[f64]) -> Vec<Matrix4<f64>> {
        self.evaluate(Method::LinkFrames, &[q])
            .chunks(16)
            .map(Matrix4::from_row_slice)
            .collect()
    }

    /// The geometric Jacobian, 6 × n.
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(6, self.n(), &self.evaluate(Method::Jacobian, &[q]))
    }

    /// The pose and the Jacobian, from their shared function.
    pub fn forward_kinematics_and_jacobian(&self, q: &[f64]) -> (Matrix4<f64>, DMatrix<f64>) {
        let v = self.evaluate(Method::ForwardKinematicsAndJacobian, &[q]);
        (
            Matrix4::from_row_slice(&v[..16]),
            DMatrix::from_row_slice(6, self.n(), &v[16..]),
        )
    }

    /// `M(q)`.
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.n(), self.n(), &self.evaluate(Method::MassMatrix, &[q]))
    }

    /// `C(q, qd)`.
    pub fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        let v = self.evaluate(Method::CoriolisMatrix, &[q, qd]);
        DMatrix::from_row_slice(self.n(), self.n(), &v)
    }

    /// `G(q)`.
    pub fn gravity_torques(&self, q: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.evaluate(Method::GravityTorques, &[q]))
    }

    /// Newton–Euler `tau`.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.evaluate(Method::InverseDynamics, &[q, qd, qdd]))
    }

    /// `qdd`, or `None` where a pivot of `M`'s factorisation is not above `PIVOT_TOLERANCE · M_jj`.
    pub fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Option<DVector<f64>> {
        let n = self.n();
        // M singular at every configuration: the method always returns `None`.
        if let Shape::AlwaysNone = self.generated.function(Method::ForwardDynamics).shape {
            return None;
        }
        let v = self.evaluate(Method::ForwardDynamics, &[q, qd, tau]);
        v[n..]
            .chunks(2)
            .all(|guard| guard[0] > guard[1])
            .then(|| DVector::from_column_slice(&v[..n]))
    }

    /// `T`.
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.evaluate(Method::KineticEnergy, &[q, qd])[0]
    }

    /// `J̇ q̇`, rows `[v; w]`.
    pub fn jacobian_drift(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.evaluate(Method::JacobianDrift, &[q, qd]))
    }

    /// `F(q̇)`.
    pub fn friction_torques(&self, qd: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.evaluate(Method::FrictionTorques, &[qd]))
    }

    /// `Y(q, q̇, q̈)`, `n × 14 n` (the layout of `dh_model::parameters`).
    pub fn regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DMatrix<f64> {
        let n = self.n();
        let width = dh_model::parameters::PER_JOINT * n;
        DMatrix::from_row_slice(n, width, &self.evaluate(Method::Regressor, &[q, qd, qdd]))
    }

    /// `Y_b(q, q̇, q̈)`, `n × B`: the regressor's columns of the base parameters; `None`
    /// without the `base-parameters` feature.
    pub fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<DMatrix<f64>> {
        let b = self.generated.base_parameters()?.columns.len();
        Some(DMatrix::from_row_slice(
            self.n(),
            b,
            &self.evaluate(Method::BaseRegressor, &[q, qd, qdd]),
        ))
    }

    /// `τ(q, q̇, q̈; β)`: inverse dynamics with the base parameters `base`; `None` without the
    /// `base-parameters` feature.
    pub fn inverse_dynamics_with(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        base: &[f64],
    ) -> Option<DVector<f64>> {
        self.generated.base_parameters()?;
        Some(DVector::from_vec(
            self.evaluate(Method::InverseDynamicsWith, &[q, qd, qdd, base]),
        ))
    }

    /// `G(q; β)`; `None` without the `base-parameters` feature.
    pub fn gravity_torques_with(&self, q: &[f64], base: &[f64]) -> Option<DVector<f64>> {
        self.generated.base_parameters()?;
        Some(DVector::from_vec(
            self.evaluate(Method::GravityTorquesWith, &[q, base]),
        ))
    }

    /// `M(q; β)`; `None` without the `base-parameters` feature.
    pub fn mass_matrix_with(&self, q: &[f64], base: &[f64]) -> Option<DMatrix<f64>> {
        self.generated.base_parameters()?;
        let n = self.n();
        Some(DMatrix::from_row_slice(
            n,
            n,
            &self.evaluate(Method::MassMatrixWith, &[q, base]),
        ))
    }

    /// `(∂τ/∂q, ∂τ/∂q̇)` at `(q, q̇, q̈)`.
    pub fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let v = self.evaluate(Method::InverseDynamicsDerivatives, &[q, qd, qdd]);
        let (dq, dqd) = v.split_at(n * n);
        (
            DMatrix::from_row_slice(n, n, dq),
            DMatrix::from_row_slice(n, n, dqd),
        )
    }

    /// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)` at `(q, q̇, τ)`, or `None` where forward dynamics is.
    #[allow(clippy::type_complexity)]
    pub fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Option<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
        let n = self.n();
        if let Shape::AlwaysNone = self
            .generated
            .function(Method::ForwardDynamicsDerivatives)
            .shape
        {
            return None;
        }
        let v = self.evaluate(Method::ForwardDynamicsDerivatives, &[q, qd, tau]);
        let (matrices, guards) = v.split_at(3 * n * n);
        if !guards.chunks(2).all(|guard| guard[0] > guard[1]) {
            return None;
        }
        let m = |k: usize| DMatrix::from_row_slice(n, n, &matrices[k * n * n..(k + 1) * n * n]);
        Some((m(0), m(1), m(2)))
    }

    /// `U`.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        self.evaluate(Method::PotentialEnergy, &[q])[0]
    }

    /// Every branch of the closed-form inverse kinematics of a six-joint arm that reaches
    /// `pose`, each with its number; `None` if the arm has no such closed form.
    pub fn closed_form_ik(&self, pose: &Matrix4<f64>) -> Option<Vec<(usize, DVector<f64>)>> {
        self.branches(Method::ClosedFormIk, pose.as_slice())
    }

    /// Every branch of a planar two-link arm's closed form that puts the tool point at
    /// `position`, each with its number; `None` if the arm has no such closed form.
    pub fn closed_form_position_ik(
        &self,
        position: &Vector3<f64>,
    ) -> Option<Vec<(usize, DVector<f64>)>> {
        self.branches(Method::ClosedFormPositionIk, position.as_slice())
    }

    /// Branch `branch` of the closed form of a six-joint arm, computed alone; `None` if it does
    /// not reach `pose`, if `branch` is 8 or more, or if the arm has no such closed form.
    pub fn closed_form_ik_branch(
        &self,
        pose: &Matrix4<f64>,
        branch: usize,
    ) -> Option<DVector<f64>> {
        self.one_branch(Method::ClosedFormIkBranch, pose.as_slice(), branch, 8)
    }

    /// Branch `branch` (0 or 1) of a planar two-link arm's closed form, computed alone.
    pub fn closed_form_position_ik_branch(
        &self,
        position: &Vector3<f64>,
        branch: usize,
    ) -> Option<DVector<f64>> {
        self.one_branch(
            Method::ClosedFormPositionIkBranch,
            position.as_slice(),
            branch,
            2,
        )
    }

    fn one_branch(
        &self,
        method: Method,
        target: &[f64],
        branch: usize,
        count: usize,
    ) -> Option<DVector<f64>> {
        if !self.generated.has(method) || branch >= count {
            return None;
        }
        let n = self.n();
        let signs: Vec<f64> = (0..3)
            .map(|k| if (branch >> k) & 1 == 0 { 1.0 } else { -1.0 })
            .collect();
        let v = self.evaluate(method, &[target, &signs]);
        let (q, margin) = v.split_at(n);
        reaches(q, margin[0]).then(|| DVector::from_column_slice(q))
    }

    /// The branches of a closed form, kept as `dh_model::IkBranches` keeps them: every joint
    /// finite, the margin not negative.
    fn branches(&self, method: Method, target: &[f64]) -> Option<Vec<(usize, DVector<f64>)>> {
        if !self.generated.has(method) {
            return None;
        }
        let n = self.n();
        let v = self.evaluate(method, &[target]);
        let k = v.len() / (n + 1);
        let (joints, margins) = v.split_at(n * k);
        Some(
            joints
                .chunks(n)
                .zip(margins)
                .enumerate()
                .filter(|(_, (q, m))| reaches(q, **m))
                .map(|(b, (q, _))| (b, DVector::from_column_slice(q)))
                .collect(),
        )
    }
}

/// Whether a closed form's branch reaches its target, as `dh_model::IkBranches` and
/// `dh_model::closed_form::one_branch` keep it: every joint finite, the margin not negative.
fn reaches(q: &[f64], margin: f64) -> bool {
    margin >= 0.0 && q.iter().all(|x| x.is_finite())
}
