//! The Coriolis matrix as half the Jacobian in `q̇` of the velocity torques: a third
//! derivation of the Christoffel `C`, from the Newton–Euler pass alone.
//!
//! The velocity torques (Newton–Euler at `q̈ = 0` without gravity, the links alone, as the
//! mass matrix is theirs) are the quadratic form `τ_i = Σ_jk Γ_ijk q̇_j q̇_k` of the
//! Christoffel symbols, symmetric in `j` and `k`, so
//! `∂τ_i/∂q̇_j = 2 Σ_k Γ_ijk q̇_k = 2 C_ij`: the same matrix as
//! [`christoffel`](super::christoffel)'s and the recursive construction's. The pass is
//! differentiated forward in each velocity on the graph, so what the directions share stays
//! shared. On a planar arm, where the pass is short, it is the cheapest of the three (the
//! Planar 3R's `C`: 14 multiplications against 18); on arms that turn in space it costs more.

use super::Model;
use super::newton_euler::newton_euler;
use crate::graph::{Direction, Id, Var, VarKind};

impl Model {
    /// Christoffel `C(q, q̇)` as `½ ∂τ/∂q̇` of the velocity torques, n × n row-major.
    pub fn coriolis_matrix_from_torques(&mut self) -> Vec<Id> {
        let n = self.dof;
        let (qd, zeros) = (self.inputs.qd.clone(), self.zeros());
        let g = &mut self.graph;
        let tau = newton_euler(g, &self.dynamics, &qd, &zeros, [0.0; 3]);
        let mut c = Vec::with_capacity(n * n);
        for &tau_i in &tau {
            for index in 0..n {
                let d = g.derivative(
                    tau_i,
                    Direction::Partial(Var {
                        kind: VarKind::Qd,
                        index,
                    }),
                );
                c.push(g.scale(0.5, d));
            }
        }
        c
    }
}
