//! Forward dynamics: the bias torques subtracted, then `M`'s unrolled `L D Lᵀ` factorisation.

use dh_model::PIVOT_TOLERANCE;

use super::{Derivation, Model};
use crate::graph::{Graph, Id};

impl Model {
    /// `q̈ = M⁻¹ (τ - C q̇ - G)`, guarded by the factorisation's pivots; `None` when
    /// `M` is singular at every configuration.
    pub fn forward_dynamics(&mut self) -> Option<Derivation> {
        let (factors, outputs) = self.factored_forward_dynamics()?;
        Some(Derivation {
            outputs,
            guards: factors.guards,
        })
    }

    /// `M`'s factors and `q̈ = M⁻¹ (τ - C q̇ - G - F)` solved with them, which forward
    /// dynamics and its derivatives share; `None` when a pivot is a constant at or below its
    /// floor (`dh_model::PIVOT_TOLERANCE`), so that `M` is singular at every configuration (a
    /// joint that moves no mass and no inertia).
    pub(super) fn factored_forward_dynamics(&mut self) -> Option<(Factors, Vec<Id>)> {
        let m = self.mass_matrix();
        let bias = self.bias_torques();
        let rhs: Vec<Id> = (0..self.dof)
            .map(|i| self.graph.sub(self.inputs.tau[i], bias[i]))
            .collect();
        let factors = Factors::new(&mut self.graph, &m)?;
        let qdd = factors.solve(&mut self.graph, &rhs);
        Some((factors, qdd))
    }
}

/// `M = L D Lᵀ`, unrolled: `L` unit lower triangular, `D` the pivots, each with its guard.
#[derive(Debug, Clone)]
pub(super) struct Factors {
    /// `L`, n × n row-major (the strict lower triangle is set).
    pub(super) l: Vec<Id>,
    /// The pivots.
    pub(super) d: Vec<Id>,
    /// Each pivot with its floor `PIVOT_TOLERANCE · M_jj`.
    pub(super) guards: Vec<(Id, Id)>,
}

impl Factors {
    /// The factors of `m` (n × n row-major); `None` when a pivot is a constant at or below its
    /// floor, so that `M` is singular at every configuration.
    pub(super) fn new(g: &mut Graph, m: &[Id]) -> Option<Factors> {
        let n = m.len().isqrt();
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
        Some(Factors { l, d, guards })
    }

    /// `M⁻¹ rhs`: `L y = rhs`, then `Lᵀ x = y / D`.
    pub(super) fn solve(&self, g: &mut Graph, rhs: &[Id]) -> Vec<Id> {
        let (n, l, d) = (rhs.len(), &self.l, &self.d);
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
        x
    }

    /// `M⁻¹`, n × n row-major and exactly symmetric: `W = L⁻¹` (unit lower triangular), then
    /// `M⁻¹_ij = Σ_{k ≥ max(i, j)} W_ki W_kj / D_k`, the lower triangle computed and mirrored.
    /// Each pivot is inverted once; `M⁻¹`'s entries are then dot products, free of the long
    /// dependency chains of `n` triangular solves.
    pub(super) fn inverse(&self, g: &mut Graph) -> Vec<Id> {
        let n = self.d.len();
        let l = &self.l;
        let one = g.constant(1.0);
        let zero = g.constant(0.0);
        let mut w = vec![zero; n * n];
        for j in 0..n {
            w[j * n + j] = one;
            for i in j + 1..n {
                let terms: Vec<Id> = (j..i).map(|k| g.mul(l[i * n + k], w[k * n + j])).collect();
                let s = g.sum(&terms);
                w[i * n + j] = g.neg(s);
            }
        }
        let inverse_d: Vec<Id> = self.d.iter().map(|&d| g.div(one, d)).collect();
        let mut out = vec![zero; n * n];
        for i in 0..n {
            for j in 0..=i {
                let terms: Vec<Id> = (i..n)
                    .map(|k| g.product(&[w[k * n + i], w[k * n + j], inverse_d[k]]))
                    .collect();
                let s = g.sum(&terms);
                out[i * n + j] = s;
                out[j * n + i] = s;
            }
        }
        out
    }
}
