//! The IR evaluator: the generated functions computed straight from the graph, so that any
//! spec can be checked numerically without compiling its code.

use dh_model::nalgebra::{DMatrix, DVector, Matrix4};
use dh_model::{ModelError, RobotSpec};

use crate::Generated;
use crate::graph::{Var, VarKind};

/// A robot's generated functions, evaluated in `f64` from the expression graph.
#[derive(Debug, Clone)]
pub struct SymbolicModel {
    generated: Generated,
}

impl SymbolicModel {
    /// Validates `spec` and derives its functions.
    pub fn new(spec: &RobotSpec) -> Result<Self, ModelError> {
        spec.validate().map_err(ModelError::InvalidSpec)?;
        Ok(SymbolicModel {
            generated: Generated::new(spec),
        })
    }

    /// The derivations behind this model.
    pub fn generated(&self) -> &Generated {
        &self.generated
    }

    fn n(&self) -> usize {
        self.generated.derived.dof
    }

    /// Evaluates the emitted function `name`'s graph: its outputs, then its guards.
    fn eval(&self, name: &str, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Vec<f64> {
        let n = self.n();
        for v in [q, qd, qdd, tau] {
            assert!(
                v.is_empty() || v.len() == n,
                "expected {n} joint values, got {}",
                v.len()
            );
        }
        let f = self.generated.function(name).expect("a generated function");
        let mut roots = f.outputs.clone();
        roots.extend(f.guards.iter().map(|g| g.0));
        f.graph.evaluate(&roots, &|v: Var| {
            let source = match v.kind {
                VarKind::Q => q,
                VarKind::Qd => qd,
                VarKind::Qdd => qdd,
                VarKind::Tau => tau,
            };
            source[v.index]
        })
    }

    /// The last link frame's pose.
    pub fn forward_kinematics(&self, q: &[f64]) -> Matrix4<f64> {
        Matrix4::from_row_slice(&self.eval("forward_kinematics", q, &[], &[], &[]))
    }

    /// Every link frame's pose.
    pub fn link_frames(&self, q: &[f64]) -> Vec<Matrix4<f64>> {
        self.eval("link_frames", q, &[], &[], &[])
            .chunks(16)
            .map(Matrix4::from_row_slice)
            .collect()
    }

    /// The geometric Jacobian, 6 × n.
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(6, self.n(), &self.eval("jacobian", q, &[], &[], &[]))
    }

    /// The pose and the Jacobian, from their shared function.
    pub fn forward_kinematics_and_jacobian(&self, q: &[f64]) -> (Matrix4<f64>, DMatrix<f64>) {
        let v = self.eval("forward_kinematics_and_jacobian", q, &[], &[], &[]);
        (
            Matrix4::from_row_slice(&v[..16]),
            DMatrix::from_row_slice(6, self.n(), &v[16..]),
        )
    }

    /// `M(q)`.
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(
            self.n(),
            self.n(),
            &self.eval("mass_matrix", q, &[], &[], &[]),
        )
    }

    /// `C(q, qd)`.
    pub fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        let v = self.eval("coriolis_matrix", q, qd, &[], &[]);
        DMatrix::from_row_slice(self.n(), self.n(), &v)
    }

    /// `G(q)`.
    pub fn gravity_torques(&self, q: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.eval("gravity_torques", q, &[], &[], &[]))
    }

    /// Newton–Euler `tau`.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.eval("inverse_dynamics", q, qd, qdd, &[]))
    }

    /// `qdd`, or `None` where a pivot of `M`'s factorisation is not positive.
    pub fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Option<DVector<f64>> {
        let n = self.n();
        // M singular at every configuration: no function was emitted to evaluate.
        self.generated.derived.forward_dynamics.as_ref()?;
        let v = self.eval("forward_dynamics", q, qd, &[], tau);
        v[n..]
            .iter()
            .all(|p| *p > 0.0)
            .then(|| DVector::from_column_slice(&v[..n]))
    }

    /// `T`.
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.eval("kinetic_energy", q, qd, &[], &[])[0]
    }

    /// `U`.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        self.eval("potential_energy", q, &[], &[], &[])[0]
    }
}
