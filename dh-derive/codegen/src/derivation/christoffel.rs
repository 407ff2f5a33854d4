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

/// The Christoffel matrix `C_ij = Σ_k Γ_ijk qd_k`, written as `C = (Ṁ + W - Wᵀ) / 2` with
/// `Ṁ_ij = Σ_k ∂_k M_ij qd_k` and `W_ij = ∂_j (M qd)_i = Σ_k ∂_j M_ik qd_k`, so that
/// `Ṁ - 2C = Wᵀ - W` is skew-symmetric by construction.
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
    let combo = |g: &mut Graph, pick: &dyn Fn(usize) -> Id| -> Id {
        let terms: Vec<Id> = (0..n).map(|k| g.mul(pick(k), qd[k])).collect();
        g.sum(&terms)
    };
    let mut c = vec![Id(0); n * n];
    for i in 0..n {
        for j in 0..n {
            let mdot = combo(g, &|k| dm[k][i * n + j]);
            let w_ij = combo(g, &|k| dm[j][i * n + k]);
            let w_ji = combo(g, &|k| dm[i][j * n + k]);
            let s = g.add(mdot, w_ij);
            let s = g.sub(s, w_ji);
            c[i * n + j] = g.scale(0.5, s);
        }
    }
    c
}
