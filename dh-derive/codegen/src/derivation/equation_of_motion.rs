//! Inverse dynamics assembled as `M q̈ + C q̇ + G`: another route to Newton–Euler's torques,
//! cheaper for some small arms.

use super::Model;
use crate::graph::Id;

impl Model {
    /// `M q̈ + C q̇ + G + F(q̇)`.
    pub fn inverse_dynamics_assembled(&mut self) -> Vec<Id> {
        let n = self.dof;
        let (m, c, g) = (
            self.mass_matrix(),
            self.coriolis_matrix(),
            self.gravity_torques(),
        );
        (0..n)
            .map(|i| {
                let mut terms = vec![g[i], self.friction(i)];
                for j in 0..n {
                    terms.push(self.graph.mul(m[i * n + j], self.inputs.qdd[j]));
                    terms.push(self.graph.mul(c[i * n + j], self.inputs.qd[j]));
                }
                self.graph.sum(&terms)
            })
            .collect()
    }
}
