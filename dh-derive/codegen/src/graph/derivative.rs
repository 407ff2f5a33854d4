//! Symbolic differentiation on the graph, memoised, so that the derivatives of shared
//! subexpressions stay shared.

use super::{Graph, Id, Node, Var, VarKind};

/// A direction of differentiation: `∂/∂var`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// The partial derivative in one variable.
    Partial(Var),
    /// The rate along the motion: `d/dt` with every joint position moving at its velocity
    /// (`dq_i/dt = q̇_i`) and every other input held, one forward pass instead of one partial
    /// derivative per joint.
    Rate,
}

impl Graph {
    /// The derivative of `id` in direction `dir`, memoised on the graph.
    pub fn derivative(&mut self, id: Id, dir: Direction) -> Id {
        if let Some(&d) = self.derivatives.get(&(id, dir)) {
            return d;
        }
        let d = match self.node(id).clone() {
            Node::Const(_) | Node::Rounding(..) => self.constant(0.0),
            Node::Var(v) => match dir {
                Direction::Partial(w) if w == v => self.constant(1.0),
                Direction::Partial(_) => self.constant(0.0),
                Direction::Rate if v.kind == VarKind::Q => self.var(VarKind::Qd, v.index),
                Direction::Rate => self.constant(0.0),
            },
            Node::Sin(a) => {
                let da = self.derivative(a, dir);
                let c = self.cos(a);
                self.mul(c, da)
            }
            Node::Cos(a) => {
                let da = self.derivative(a, dir);
                let s = self.sin(a);
                let p = self.mul(s, da);
                self.neg(p)
            }
            Node::Sum { terms, .. } => {
                let parts: Vec<Id> = terms
                    .iter()
                    .map(|&(t, c)| {
                        let dt = self.derivative(t, dir);
                        self.scale(c.get(), dt)
                    })
                    .collect();
                self.sum(&parts)
            }
            Node::Prod(factors) => {
                let mut parts = Vec::new();
                for i in 0..factors.len() {
                    // Repeated factors: differentiate each occurrence once, the rest unchanged.
                    let df = self.derivative(factors[i], dir);
                    if self.is(df, 0.0) {
                        continue;
                    }
                    let mut rest: Vec<Id> = factors
                        .iter()
                        .enumerate()
                        .filter(|&(j, _)| j != i)
                        .map(|(_, &f)| f)
                        .collect();
                    rest.push(df);
                    parts.push(self.product(&rest));
                }
                self.sum(&parts)
            }
            Node::Div(a, b) => {
                let (da, db) = (self.derivative(a, dir), self.derivative(b, dir));
                // (da b - a db) / b² = da / b - (a / b) (db / b)
                let q = self.div(a, b);
                let t1 = self.div(da, b);
                let r = self.div(db, b);
                let t2 = self.mul(q, r);
                self.sub(t1, t2)
            }
            // Constant on each side of zero; at zero, where it jumps, none exists, and the
            // derivative of Coulomb friction is taken to be that of its sides.
            Node::Sign(_) => self.constant(0.0),
            Node::Sqrt(a) => {
                let da = self.derivative(a, dir);
                let two_root = self.scale(2.0, id);
                self.div(da, two_root)
            }
            // (x dy - y dx) / (x² + y²)
            Node::Atan2(y, x) => {
                let (dy, dx) = (self.derivative(y, dir), self.derivative(x, dir));
                let (x_dy, y_dx) = (self.mul(x, dy), self.mul(y, dx));
                let numerator = self.sub(x_dy, y_dx);
                let (xx, yy) = (self.mul(x, x), self.mul(y, y));
                let r2 = self.add(xx, yy);
                self.div(numerator, r2)
            }
            Node::HalfTurn(a) => self.derivative(a, dir),
            // The square's slope above zero and none below, where it is clamped (half of it at
            // zero itself, where the two sides differ; none where the value is NaN either: no
            // derivation differentiates a closed form, but every node has a derivative).
            Node::Clamped(a, _) => {
                let da = self.derivative(a, dir);
                let side = self.sign(a);
                let half_side = self.scale(0.5, side);
                let half = self.constant(0.5);
                let above = self.add(half_side, half);
                self.mul(above, da)
            }
        };
        self.derivatives.insert((id, dir), d);
        d
    }
}
