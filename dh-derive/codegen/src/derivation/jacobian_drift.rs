//! `J̇ q̇`: the end point's acceleration when `q̈ = 0`, the drift term of operational-space
//! control (`ẍ = J q̈ + J̇ q̇`), by differentiating the twist `J q̇` along the motion.

use super::Model;
use crate::graph::{Direction, Id, Var, VarKind};

impl Model {
    /// `J̇(q, q̇) q̇`, rows `[v; w]`: `Σ_k ∂(J q̇)/∂q_k q̇_k`, with `q̇` held constant inside
    /// the partial derivatives (which is what `J̇ q̇` is: `(Σ_k ∂J/∂q_k q̇_k) q̇`).
    pub fn jacobian_drift(&mut self) -> Vec<Id> {
        let n = self.dof;
        let jacobian = self.jacobian();
        let qd = self.inputs.qd.clone();
        let twist: Vec<Id> = (0..6)
            .map(|r| {
                let terms: Vec<Id> = (0..n)
                    .map(|i| self.graph.mul(jacobian[r * n + i], qd[i]))
                    .collect();
                self.graph.sum(&terms)
            })
            .collect();
        twist
            .iter()
            .map(|&t| {
                let terms: Vec<Id> = (0..n)
                    .map(|index| {
                        let var = Var {
                            kind: VarKind::Q,
                            index,
                        };
                        let d = self.graph.derivative(t, Direction::Partial(var));
                        self.graph.mul(d, qd[index])
                    })
                    .collect();
                self.graph.sum(&terms)
            })
            .collect()
    }
}
