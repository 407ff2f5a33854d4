//! The Coriolis matrix of Christoffel symbols, from the mass matrix's partial derivatives.

use super::Model;
use crate::graph::{Direction, Graph, Id, Var, VarKind};

impl Model {
    /// Christoffel `C(q, q̇)`, n × n row-major.
    pub fn coriolis_matrix(&mut self) -> Vec<Id> {
        if self.coriolis_matrix.is_none() {
            let m = self.mass_matrix();
            let q: Vec<Var> = (0..self.dof)
                .map(|index| Var {
                    kind: VarKind::Q,
                    index,
                })
                .collect();
            let c = coriolis_matrix(&mut self.graph, &m, &q, &self.inputs.qd);
            self.coriolis_matrix = Some(c);
        }
        self.coriolis_matrix.clone().expect("derived above")
    }
}

/// The Christoffel matrix `C_ij = Σ_k Γ_ijk q̇_k`, each symbol of the first kind
/// `Γ_ijk = ½ (∂_k M_ij + ∂_j M_ik − ∂_i M_jk)` summed before it meets its velocity, so that
/// `C_ij + C_ji = Σ_k ∂_k M_ij q̇_k = Ṁ_ij` (`Ṁ − 2C` skew-symmetric) by construction.
/// Written as `(Ṁ + W − Wᵀ) / 2`, with `W_ij = ∂_j (M q̇)_i`, the same matrix took more
/// operations on every bundled arm (before hoisting, the Panda's 1054 multiplications against
/// 1014 this way).
fn coriolis_matrix(g: &mut Graph, m: &[Id], q: &[Var], qd: &[Id]) -> Vec<Id> {
    let n = qd.len();
    // ∂M/∂q_k, memoised on the graph (symmetric, so the upper triangle is enough).
    let mut dm = vec![vec![Id(0); n * n]; n];
    for (k, var) in q.iter().enumerate() {
        for i in 0..n {
            for j in i..n {
                let d = g.derivative(m[i * n + j], Direction::Partial(*var));
                dm[k][i * n + j] = d;
                dm[k][j * n + i] = d;
            }
        }
    }
    let mut c = vec![Id(0); n * n];
    for i in 0..n {
        for j in 0..n {
            let terms: Vec<Id> = (0..n)
                .map(|k| {
                    let s = g.add(dm[k][i * n + j], dm[j][i * n + k]);
                    let s = g.sub(s, dm[i][j * n + k]);
                    let symbol = g.scale(0.5, s);
                    g.mul(symbol, qd[k])
                })
                .collect();
            c[i * n + j] = g.sum(&terms);
        }
    }
    c
}
