//! Forward dynamics: the bias torques subtracted, then `M`'s unrolled `L D Lᵀ` factorisation.

use dh_model::PIVOT_TOLERANCE;

use super::{Derivation, Model};
use crate::graph::{Graph, Id};

impl Model {
    /// `q̈ = M⁻¹ (τ - C q̇ - G)`, guarded by the factorisation's pivots; `None` when
    /// `M` is singular at every configuration.
    pub fn forward_dynamics(&mut self) -> Option<Derivation> {
        let m = self.mass_matrix();
        let bias = self.bias_torques();
        let rhs: Vec<Id> = (0..self.dof)
            .map(|i| self.graph.sub(self.inputs.tau[i], bias[i]))
            .collect();
        let (outputs, guards) = solve_ldlt(&mut self.graph, &m, &rhs)?;
        Some(Derivation { outputs, guards })
    }
}

/// `qdd = M⁻¹ rhs` by an unrolled `L D Lᵀ` factorisation. Returns the solution and each
/// pivot `D_j` with its floor `PIVOT_TOLERANCE · M_jj`, which the pivot must exceed for a
/// result (`dh_model::PIVOT_TOLERANCE`); `None` when a pivot is a constant that does not, so
/// that `M` is singular at every configuration (a joint that moves no mass and no inertia).
#[allow(clippy::type_complexity)]
fn solve_ldlt(g: &mut Graph, m: &[Id], rhs: &[Id]) -> Option<(Vec<Id>, Vec<(Id, Id)>)> {
    let n = rhs.len();
    let mut l = vec![Id(0); n * n];
    let mut d = vec![Id(0); n];
    let mut guards = Vec::with_capacity(n);
    for j in 0..n {
        // u_jk = L_jk D_k, reused by every row below j.
        let u: Vec<Id> = (0..j).map(|k| g.mul(l[j * n + k], d[k])).collect();
        let mut dj = m[j * n + j];
        for (k, &ujk) in u.iter().enumerate() {
            let t = g.mul(l[j * n + k], ujk);
            dj = g.sub(dj, t);
        }
        let floor = g.scale(PIVOT_TOLERANCE, m[j * n + j]);
        if let (Some(pivot), Some(floor)) = (g.as_const(dj), g.as_const(floor))
            && pivot <= floor
        {
            return None;
        }
        d[j] = dj;
        guards.push((dj, floor));
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for (k, &ujk) in u.iter().enumerate() {
                let t = g.mul(l[i * n + k], ujk);
                s = g.sub(s, t);
            }
            l[i * n + j] = g.div(s, dj);
        }
    }
    // L y = rhs, then Lᵀ x = y / D.
    let mut y = rhs.to_vec();
    for i in 0..n {
        for k in 0..i {
            let t = g.mul(l[i * n + k], y[k]);
            y[i] = g.sub(y[i], t);
        }
    }
    let mut x: Vec<Id> = (0..n).map(|i| g.div(y[i], d[i])).collect();
    for i in (0..n).rev() {
        for k in i + 1..n {
            let t = g.mul(l[k * n + i], x[k]);
            x[i] = g.sub(x[i], t);
        }
    }
    Some((x, guards))
}
