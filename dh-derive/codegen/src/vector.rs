//! Small vectors and matrices of graph nodes, with the operations the derivations need.

use crate::graph::{Graph, Id};

/// A 3-vector of nodes.
pub type V3 = [Id; 3];
/// A 3 × 3 matrix of nodes, row-major.
pub type M3 = [[Id; 3]; 3];

/// The graph together with the vector algebra over its nodes.
pub trait VectorAlgebra {
    /// A constant vector.
    fn v3(&mut self, v: [f64; 3]) -> V3;
    /// A constant matrix.
    fn m3(&mut self, m: [[f64; 3]; 3]) -> M3;
    /// `a + b`.
    fn vadd(&mut self, a: V3, b: V3) -> V3;
    /// `a - b`.
    fn vsub(&mut self, a: V3, b: V3) -> V3;
    /// `k a` for a node `k`.
    fn vscale(&mut self, k: Id, a: V3) -> V3;
    /// `a · b`.
    fn dot(&mut self, a: V3, b: V3) -> Id;
    /// `a × b`.
    fn cross(&mut self, a: V3, b: V3) -> V3;
    /// `m a`.
    fn mv(&mut self, m: &M3, a: V3) -> V3;
    /// `a b`.
    fn mm(&mut self, a: &M3, b: &M3) -> M3;
}

impl VectorAlgebra for Graph {
    fn v3(&mut self, v: [f64; 3]) -> V3 {
        v.map(|x| self.constant(x))
    }
    fn m3(&mut self, m: [[f64; 3]; 3]) -> M3 {
        m.map(|row| self.v3(row))
    }
    fn vadd(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|i| self.add(a[i], b[i]))
    }
    fn vsub(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|i| self.sub(a[i], b[i]))
    }
    fn vscale(&mut self, k: Id, a: V3) -> V3 {
        a.map(|x| self.mul(k, x))
    }
    fn dot(&mut self, a: V3, b: V3) -> Id {
        let p = [0, 1, 2].map(|i| self.mul(a[i], b[i]));
        self.sum(&p)
    }
    fn cross(&mut self, a: V3, b: V3) -> V3 {
        [(1, 2), (2, 0), (0, 1)].map(|(i, j)| {
            let l = self.mul(a[i], b[j]);
            let r = self.mul(a[j], b[i]);
            self.sub(l, r)
        })
    }
    fn mv(&mut self, m: &M3, a: V3) -> V3 {
        [0, 1, 2].map(|i| self.dot(m[i], a))
    }
    fn mm(&mut self, a: &M3, b: &M3) -> M3 {
        [0, 1, 2].map(|i| {
            [0, 1, 2].map(|j| {
                let col = [b[0][j], b[1][j], b[2][j]];
                self.dot(a[i], col)
            })
        })
    }
}
