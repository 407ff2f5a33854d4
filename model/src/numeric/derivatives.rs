//! The partial derivatives of inverse and forward dynamics by central differences of this
//! model's own Newton–Euler and forward dynamics: the judge of the generated derivatives,
//! sharing neither their algorithm (differentiation of the recursion in the graph) nor their
//! identity (`∂q̈/∂x = −M⁻¹ ∂τ/∂x`).
//!
//! In `q̇` the rigid body's torques are quadratic, so a central difference of any step is
//! exact up to rounding: it is taken with step 1. In `q` the five-point stencil of step
//! [`lagrangian::STENCIL_STEP`] errs by about `1e-12` of the torques' scale, and forward
//! dynamics' central difference of step [`FORWARD_STEP`] by about `4e-11`. Coulomb friction
//! is held at its value at the state: its derivative is taken to be zero, as the generated
//! code takes it (it is constant on each side of `q̇ = 0`, where it jumps); viscous friction's
//! is its coefficient.

use nalgebra::{DMatrix, DVector};

use super::lagrangian::{STENCIL_STEP, VELOCITY_STEP, five_point};
use super::{NumericModel, ldlt};
use crate::error::ModelError;

/// The step of the central difference of forward dynamics in `q`: its error, `h² q̈‴ / 6` and
/// the rounding `ε |q̈| / h`, is then about `4e-11` of `q̈`'s scale (for a `q̈` whose third
/// derivative in an angle is of its own size, as sines' are). At large angles the rounding of
/// each angle (`ε |q|`) over the step adds `ε |q| / h` relatively: a judge comparing with it
/// must allow that.
pub const FORWARD_STEP: f64 = 1e-5;

fn moved(x: &[f64], i: usize, h: f64) -> Vec<f64> {
    let mut y = x.to_vec();
    y[i] += h;
    y
}

impl NumericModel {
    /// The Coulomb part of the friction at `qd` (viscous friction left out).
    fn coulomb_torques(&self, qd: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            self.dof(),
            self.spec
                .links
                .iter()
                .zip(qd)
                .map(|(l, &v)| l.friction(v) - l.viscous * v),
        )
    }

    /// `(∂τ/∂q, ∂τ/∂q̇)` of [`NumericModel::inverse_dynamics`] at `(q, qd, qdd)`.
    pub fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        self.check("q", q);
        self.check("qd", qd);
        self.check("qdd", qdd);
        let n = self.dof();
        let held = self.coulomb_torques(qd);
        // Inverse dynamics with Coulomb friction held at its value at `qd`.
        let tau = |q: &[f64], v: &[f64]| {
            self.inverse_dynamics(q, v, qdd) - self.coulomb_torques(v) + &held
        };
        let mut dq = DMatrix::zeros(n, n);
        let mut dqd = DMatrix::zeros(n, n);
        for j in 0..n {
            dq.set_column(j, &five_point(|h| tau(&moved(q, j, h), qd), STENCIL_STEP));
            let h = VELOCITY_STEP;
            dqd.set_column(
                j,
                &((tau(q, &moved(qd, j, h)) - tau(q, &moved(qd, j, -h))) / (2.0 * h)),
            );
        }
        (dq, dqd)
    }

    /// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)` of [`NumericModel::forward_dynamics`] at `(q, qd, tau)`; an
    /// error where forward dynamics is one, at the state or at a point of the stencil.
    #[allow(clippy::type_complexity)]
    pub fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>), ModelError> {
        self.check("q", q);
        self.check("qd", qd);
        self.check("tau", tau);
        let n = self.dof();
        let held = self.coulomb_torques(qd);
        let tau = DVector::from_column_slice(tau);
        // Forward dynamics with Coulomb friction held at its value at `qd`: the torque given
        // gains back the Coulomb torque at `v` that forward dynamics takes off.
        let fd = |q: &[f64], v: &[f64]| {
            let given = &tau - &held + self.coulomb_torques(v);
            self.forward_dynamics(q, v, given.as_slice())
        };
        // Where `M⁻¹` exists is the factorisation's rule; its value is nalgebra's LU inverse,
        // another route than the generated code's `L D Lᵀ`.
        let m = self.mass_matrix(q);
        let sizes = self.mass_matrix_term_sizes(q);
        ldlt::factor(&m, &sizes).map_err(|_| ModelError::SingularMassMatrix)?;
        let inverse = m
            .clone()
            .try_inverse()
            .ok_or(ModelError::SingularMassMatrix)?;
        let zeros = vec![0.0; n];
        let mut dq = DMatrix::zeros(n, n);
        let mut dqd = DMatrix::zeros(n, n);
        for j in 0..n {
            // Each point of this difference is a whole forward dynamics (n + 1 Newton–Euler
            // passes for M and the bias): two points, not the stencil's four.
            let h = FORWARD_STEP;
            let (plus, minus) = (fd(&moved(q, j, h), qd)?, fd(&moved(q, j, -h), qd)?);
            dq.set_column(j, &((plus - minus) / (2.0 * h)));
            // M is that of `q` at every point of this difference: q̈ = M⁻¹ (τ − bias(q̇)).
            let h = VELOCITY_STEP;
            let at = |v: &[f64]| {
                let bias = self.inverse_dynamics(q, v, &zeros) - self.coulomb_torques(v) + &held;
                ldlt::solve(&m, &(&tau - bias), &sizes).ok_or(ModelError::SingularMassMatrix)
            };
            let (p, m) = (at(&moved(qd, j, h))?, at(&moved(qd, j, -h))?);
            dqd.set_column(j, &((p - m) / (2.0 * h)));
        }
        Ok((dq, dqd, inverse))
    }
}
