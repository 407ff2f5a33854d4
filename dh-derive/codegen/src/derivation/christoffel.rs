//! The Coriolis matrix of Christoffel symbols, from the mass matrix's partial derivatives.

use super::Model;
use crate::graph::{Direction, Graph, Id, Var, VarKind};

impl Model {
    /// Christoffel `C(q, q̇)`, n × n row-major.
    pub fn coriolis_matrix(&mut self) -> Vec<Id> {
        if self.coriolis_matrix.is_none() {
            let m = self.mass_matrix();
            let dm = mass_matrix_partials(&mut self.graph, &m, self.dof);
            let c = coriolis_matrix(&mut self.graph, &dm, &self.inputs.qd);
            self.coriolis_matrix = Some(c);
        }
        self.coriolis_matrix.clone().expect("derived above")
    }

    /// Christoffel `C(q, q̇)` with the symbols summed on and below the diagonal only, and
    /// above it `C_ij = Ṁ_ij − C_ji`, n × n row-major.
    ///
    /// `Ṁ_ij = Σ_k ∂_k M_ij q̇_k` has a term only for each `k` that `M_ij` depends on, where
    /// `C_ij` sums a symbol for every `k`, and its terms are single partials where each
    /// symbol adds three. On the Panda that leaves 983 multiplications and 745 additions
    /// against 994 and 811; on the other bundled arms it saves nothing or costs more
    /// multiplications, and the emitter keeps the whole matrix of symbols.
    pub fn coriolis_matrix_from_rate(&mut self) -> Vec<Id> {
        let n = self.dof;
        let m = self.mass_matrix();
        let dm = mass_matrix_partials(&mut self.graph, &m, n);
        let qd = &self.inputs.qd;
        let g = &mut self.graph;
        let mut c = vec![Id(0); n * n];
        for i in 0..n {
            for j in 0..=i {
                c[i * n + j] = christoffel_entry(g, &dm, qd, i, j);
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                let terms: Vec<Id> = (0..n).map(|k| g.mul(dm[k][i * n + j], qd[k])).collect();
                let rate = g.sum(&terms);
                c[i * n + j] = g.sub(rate, c[j * n + i]);
            }
        }
        c
    }
}

/// `∂M/∂q_k` for each joint `k`, each n × n row-major, memoised on the graph (symmetric, so
/// the upper triangle is differentiated).
fn mass_matrix_partials(g: &mut Graph, m: &[Id], n: usize) -> Vec<Vec<Id>> {
    let mut dm = vec![vec![Id(0); n * n]; n];
    for (k, dm_k) in dm.iter_mut().enumerate() {
        let var = Var {
            kind: VarKind::Q,
            index: k,
        };
        for i in 0..n {
            for j in i..n {
                let d = g.derivative(m[i * n + j], Direction::Partial(var));
                dm_k[i * n + j] = d;
                dm_k[j * n + i] = d;
            }
        }
    }
    dm
}

/// `C_ij = Σ_k Γ_ijk q̇_k`, `Γ_ijk = ½ (∂_k M_ij + ∂_j M_ik − ∂_i M_jk)`.
fn christoffel_entry(g: &mut Graph, dm: &[Vec<Id>], qd: &[Id], i: usize, j: usize) -> Id {
    let n = qd.len();
    let terms: Vec<Id> = (0..n)
        .map(|k| {
            let s = g.add(dm[k][i * n + j], dm[j][i * n + k]);
            let s = g.sub(s, dm[i][j * n + k]);
            let symbol = g.scale(0.5, s);
            g.mul(symbol, qd[k])
        })
        .collect();
    g.sum(&terms)
}

/// The Christoffel matrix `C_ij = Σ_k Γ_ijk q̇_k`, each symbol of the first kind
/// `Γ_ijk = ½ (∂_k M_ij + ∂_j M_ik − ∂_i M_jk)` summed before it meets its velocity, so that
/// `C_ij + C_ji = Σ_k ∂_k M_ij q̇_k = Ṁ_ij` (`Ṁ − 2C` skew-symmetric) by construction.
/// Written as `(Ṁ + W − Wᵀ) / 2`, with `W_ij = ∂_j (M q̇)_i`, the same matrix took more
/// operations on every bundled arm (before hoisting, the Panda's 1054 multiplications against
/// 1014 this way).
fn coriolis_matrix(g: &mut Graph, dm: &[Vec<Id>], qd: &[Id]) -> Vec<Id> {
    let n = qd.len();
    let mut c = vec![Id(0); n * n];
    for i in 0..n {
        for j in 0..n {
            c[i * n + j] = christoffel_entry(g, dm, qd, i, j);
        }
    }
    c
}
