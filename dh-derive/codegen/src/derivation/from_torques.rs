//! The Coriolis matrix as a Jacobian of Newton–Euler's torques: a derivation from the pass
//! alone, differentiated forward on the graph in each velocity so that what the directions
//! share stays shared.
//!
//! The velocity torques (at `q̈ = 0` without gravity, the links alone, as `M`'s derivatives
//! are theirs) are the quadratic form
//! `τ_i = Σ_jk Γ_ijk q̇_j q̇_k` of the Christoffel symbols, symmetric in `j` and `k`, so
//! `∂τ_i/∂q̇_j = 2 Σ_k Γ_ijk q̇_k = 2 C_ij`: the same matrix as
//! [`christoffel`](super::christoffel)'s and the recursive construction's, not only `C q̇`.
//!
//! Where the pass is short it is the cheapest: the Planar 3R's `C` (14 multiplications
//! against 18). On arms that turn in space each direction carries the rotations of every
//! link after its joint, and the symbols of `∂M/∂q` stay cheaper. (The mass matrix as
//! `∂τ/∂q̈` was tried the same way: it was cheaper only on the paper's 2R, 3 multiplications
//! against 4, until hoisting a number most uses share gave the composite bodies' M the same 3.)

use super::Model;
use super::newton_euler::newton_euler;
use crate::graph::{Direction, Graph, Id, Var, VarKind};

impl Model {
    /// Christoffel `C(q, q̇)` as `½ ∂τ/∂q̇` of the velocity torques, n × n row-major.
    pub fn coriolis_matrix_from_torques(&mut self) -> Vec<Id> {
        let (qd, zeros) = (self.inputs.qd.clone(), self.zeros());
        let tau = newton_euler(&mut self.graph, &self.dynamics, &qd, &zeros, [0.0; 3]);
        jacobian(&mut self.graph, &tau, VarKind::Qd, 0.5)
    }
}

/// `k ∂τ_i/∂x_j` for the joint variables `x` of `kind`, n × n row-major.
fn jacobian(g: &mut Graph, tau: &[Id], kind: VarKind, k: f64) -> Vec<Id> {
    let n = tau.len();
    let mut out = Vec::with_capacity(n * n);
    for &tau_i in tau {
        for index in 0..n {
            let d = g.derivative(tau_i, Direction::Partial(Var { kind, index }));
            out.push(g.scale(k, d));
        }
    }
    out
}
