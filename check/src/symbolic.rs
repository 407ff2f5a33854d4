//! The symbolic model's graph, evaluated, seen through [`Dynamics`]: how `dh-verify check`
//! checks any description without compiling it.

use dh_codegen::SymbolicModel;
use dh_model::nalgebra::{DMatrix, DVector, Matrix4};

use crate::properties::Dynamics;

impl Dynamics for SymbolicModel {
    fn dof(&self) -> usize {
        self.generated().dof()
    }
    fn forward_kinematics(&self, q: &[f64]) -> Matrix4<f64> {
        SymbolicModel::forward_kinematics(self, q)
    }
    fn link_frames(&self, q: &[f64]) -> Vec<Matrix4<f64>> {
        SymbolicModel::link_frames(self, q)
    }
    fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        SymbolicModel::jacobian(self, q)
    }
    fn forward_kinematics_and_jacobian(&self, q: &[f64]) -> Option<(Matrix4<f64>, DMatrix<f64>)> {
        Some(SymbolicModel::forward_kinematics_and_jacobian(self, q))
    }
    fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        SymbolicModel::mass_matrix(self, q)
    }
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        SymbolicModel::coriolis_matrix(self, q, qd)
    }
    fn gravity_torques(&self, q: &[f64]) -> DVector<f64> {
        SymbolicModel::gravity_torques(self, q)
    }
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        SymbolicModel::inverse_dynamics(self, q, qd, qdd)
    }
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Option<DVector<f64>> {
        SymbolicModel::forward_dynamics(self, q, qd, tau)
    }
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        SymbolicModel::kinetic_energy(self, q, qd)
    }
    fn potential_energy(&self, q: &[f64]) -> f64 {
        SymbolicModel::potential_energy(self, q)
    }
    fn jacobian_drift(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        SymbolicModel::jacobian_drift(self, q, qd)
    }
    fn friction_torques(&self, qd: &[f64]) -> DVector<f64> {
        SymbolicModel::friction_torques(self, qd)
    }
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        SymbolicModel::inverse_dynamics_derivatives(self, q, qd, qdd)
    }
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Option<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
        SymbolicModel::forward_dynamics_derivatives(self, q, qd, tau)
    }
    fn regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<DMatrix<f64>> {
        Some(SymbolicModel::regressor(self, q, qd, qdd))
    }
    fn with_base_parameters(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        p: &[f64],
    ) -> Option<(DVector<f64>, DVector<f64>)> {
        let beta = self.generated().base_parameters()?.to_base(p);
        let yb = self.base_regressor(q, qd, qdd)?;
        let tau = self.inverse_dynamics_with(q, qd, qdd, &beta)?;
        Some((yb * DVector::from_vec(beta), tau))
    }
}
