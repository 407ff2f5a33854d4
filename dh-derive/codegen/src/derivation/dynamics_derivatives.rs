//! The partial derivatives of inverse and forward dynamics, for optimal control: `∂τ/∂q` by
//! the Newton–Euler pass differentiated in the graph (forward mode, one direction per joint,
//! memoised, so the derivatives of shared subexpressions stay shared), `∂τ/∂q̇` the same way
//! or as twice the Coriolis matrix plus friction's derivative (the emitter takes the cheaper),
//! and forward dynamics' through
//! `∂q̈/∂x = −M⁻¹ ∂τ/∂x` on the `L D Lᵀ` factors of `M` it already has.
//!
//! Coulomb friction's torque is constant on each side of `q̇ = 0` and jumps there: its
//! derivative is taken to be that of its sides, zero. Viscous friction's is its coefficient.

use super::{Derivation, Model};
use crate::graph::{Direction, Graph, Id, Var, VarKind};
use crate::method::CHRISTOFFEL_MAX_JOINTS;

impl Model {
    /// `∂τ/∂q` then `∂τ/∂q̇` at `(q, q̇, q̈)`, each n × n row-major (`∂τ/∂q̈` is `M`).
    ///
    /// `∂τ/∂q` differentiates the Newton–Euler pass; so does `∂τ/∂q̇`, or, `by_coriolis`, it
    /// is `2 C + ∂F/∂q̇` ([`Model::velocity_jacobian_by_coriolis`]).
    pub fn inverse_dynamics_derivatives(&mut self, by_coriolis: bool) -> Vec<Id> {
        let tau = self.inverse_dynamics().outputs;
        let mut out = jacobian_in(&mut self.graph, &tau, VarKind::Q);
        out.extend(self.velocity_jacobian(&tau, by_coriolis));
        out
    }

    /// `∂τ/∂q̇` of the torques `tau`: the pass differentiated, or `by_coriolis`
    /// [`Model::velocity_jacobian_by_coriolis`].
    fn velocity_jacobian(&mut self, tau: &[Id], by_coriolis: bool) -> Vec<Id> {
        if by_coriolis {
            self.velocity_jacobian_by_coriolis()
        } else {
            jacobian_in(&mut self.graph, tau, VarKind::Qd)
        }
    }

    /// `∂τ/∂q̇ = 2 C + ∂F/∂q̇`, n × n row-major.
    ///
    /// The links' velocity torques `C(q, q̇) q̇ = Σ_jk Γ_ijk q̇_j q̇_k` are a quadratic form in
    /// `q̇` whose Christoffel symbols are symmetric in `j` and `k`, so their Jacobian in `q̇` is
    /// `2 Σ_k Γ_ilk q̇_k = 2 C_il`. The rotors' armature only adds to `M`, and friction `F(q̇)`
    /// is the rest (its viscous coefficients on the diagonal). `C` is the Christoffel symbols'
    /// up to [`CHRISTOFFEL_MAX_JOINTS`], the recursive construction's beyond: on the bundled
    /// spatial arms this takes 8–22% fewer multiplications than differentiating the
    /// Newton–Euler pass in `q̇` (which is `2 C` by way of
    /// [`Model::coriolis_matrix_from_torques`]). Derived as an alternative
    /// ([`crate::method::Method::alternatives`]): derived first, it shifted the nodes of the
    /// Coriolis alternatives derived after it, and hoisting, which depends on their order,
    /// made the Planar 3R's `C` two multiplications dearer.
    fn velocity_jacobian_by_coriolis(&mut self) -> Vec<Id> {
        let coriolis = if self.dof <= CHRISTOFFEL_MAX_JOINTS {
            self.coriolis_matrix()
        } else {
            self.coriolis_matrix_recursive()
        };
        let friction = self.friction_torques();
        let g = &mut self.graph;
        let friction_jacobian = jacobian_in(g, &friction, VarKind::Qd);
        coriolis
            .into_iter()
            .zip(friction_jacobian)
            .map(|(c, f)| {
                let twice = g.scale(2.0, c);
                g.add(twice, f)
            })
            .collect()
    }

    /// `∂q̈/∂q`, `∂q̈/∂q̇` and `M⁻¹` at `(q, q̇, τ)`, each n × n row-major, guarded by the
    /// pivots of forward dynamics; `None` when `M` is singular at every configuration.
    ///
    /// Inverse dynamics is the identity `ID(q, q̇, FD(q, q̇, τ)) = τ`; differentiated,
    /// `∂τ/∂x + M ∂q̈/∂x = 0` with `∂τ/∂x` taken at fixed `q̈` and evaluated at `q̈ = FD`.
    /// `τ = M(q) q̈ + b(q, q̇)` is affine in `q̈`, so `∂τ/∂q̇ = ∂b/∂q̇` and
    /// `∂τ/∂q_k = ∂b/∂q_k + (∂M/∂q_k) q̈`: only that last product waits for forward dynamics'
    /// solution, where differentiating the Newton–Euler pass at `q̈ = FD` would run its whole
    /// recursion after it.
    ///
    /// `∂τ/∂q̇` as [`Model::inverse_dynamics_derivatives`] takes it.
    pub fn forward_dynamics_derivatives(&mut self, by_coriolis: bool) -> Option<Derivation> {
        let n = self.dof;
        let (factors, qdd) = self.factored_forward_dynamics()?;
        let (m, bias) = (self.mass_matrix(), self.bias_torques());
        let g = &mut self.graph;
        let mut dtau_dq = jacobian_in(g, &bias, VarKind::Q);
        for k in 0..n {
            let dir = Direction::Partial(Var {
                kind: VarKind::Q,
                index: k,
            });
            for i in 0..n {
                let mut terms = vec![dtau_dq[i * n + k]];
                for (j, &a) in qdd.iter().enumerate() {
                    let dm = g.derivative(m[i * n + j], dir);
                    terms.push(g.mul(dm, a));
                }
                dtau_dq[i * n + k] = g.sum(&terms);
            }
        }
        let dtau_dqd = self.velocity_jacobian(&bias, by_coriolis);
        let g = &mut self.graph;
        let inverse = factors.inverse(g);
        let mut outputs = Vec::with_capacity(3 * n * n);
        for block in [&dtau_dq, &dtau_dqd] {
            for i in 0..n {
                for j in 0..n {
                    let terms: Vec<Id> = (0..n)
                        .map(|k| g.mul(inverse[i * n + k], block[k * n + j]))
                        .collect();
                    let s = g.sum(&terms);
                    outputs.push(g.neg(s));
                }
            }
        }
        outputs.extend(inverse);
        Some(Derivation {
            outputs,
            guards: factors.guards,
        })
    }
}

/// `∂f_i/∂x_j` for the joint variables `x` of `kind`, n × n row-major.
pub(super) fn jacobian_in(g: &mut Graph, f: &[Id], kind: VarKind) -> Vec<Id> {
    let n = f.len();
    let mut out = Vec::with_capacity(n * n);
    for &fi in f {
        for index in 0..n {
            out.push(g.derivative(fi, Direction::Partial(Var { kind, index })));
        }
    }
    out
}

#[cfg(test)]
#[path = "dynamics_derivatives_tests.rs"]
mod tests;
