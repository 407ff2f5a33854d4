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
use super::dynamics_derivatives::jacobian_in;
use super::newton_euler::newton_euler;
use crate::graph::{Id, VarKind};

impl Model {
    /// Christoffel `C(q, q̇)` as `½ ∂τ/∂q̇` of the velocity torques, n × n row-major.
    pub fn coriolis_matrix_from_torques(&mut self) -> Vec<Id> {
        let (qd, zeros) = (self.inputs.qd.clone(), self.zeros());
        let g = &mut self.graph;
        let tau = newton_euler(g, &self.dynamics, &qd, &zeros, [0.0; 3]);
        let jacobian = jacobian_in(g, &tau, VarKind::Qd);
        jacobian.into_iter().map(|d| g.scale(0.5, d)).collect()
    }
}
