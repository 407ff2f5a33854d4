//! `J̇ q̇`: the end point's acceleration when `q̈ = 0`, the drift term of operational-space
//! control (`ẍ = J q̈ + J̇ q̇`): by differentiating the twist `J q̇` along the motion, or by
//! Newton–Euler's outward pass; the emitter takes the cheaper.

use dh_model::JointKind;

use super::Model;
use super::newton_euler::u_matrix;
use crate::graph::{Direction, Graph, Id, Var, VarKind};
use crate::vector::{V3, VectorAlgebra};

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

    /// `J̇(q, q̇) q̇` by Newton–Euler's outward pass with `q̈ = 0`: each joint origin's
    /// acceleration `a_i = a_{i-1} + U_{i-1} (p_i − p_{i-1})` (`U = [ω̇]× + [ω]×[ω]×`, a
    /// slider's `2 q̇_i ω × z_i` added), `ω̇_i = ω̇_{i-1} + q̇_i ω_{i-1} × z_i` for a revolute
    /// joint, and the tool point's `a_n + U_n (p_tool − p_n)` with `ω̇_n`. O(n) where the
    /// twist's derivative is O(n²): the Panda's drift takes 191 multiplications against 629.
    ///
    /// It runs in the world frame, on the poses the Jacobian is made of, so that it takes the
    /// poses' sines and cosines (the summed angle of parallel axes): written in joint frames,
    /// as inverse dynamics is, it took each joint angle's own as well, and the last joint's,
    /// which the tool point on its axis does not depend on (the Panda's 12 became 14).
    ///
    /// Each arm's `U r` is `U`'s nine products (after its six of `ω`), or `by_cross_products`
    /// `ω̇ × r + ω × (ω × r)`: three more multiplications and three fewer additions where
    /// every vector is full, dearer where `ω` has zeros (a planar arm's). The emitter takes
    /// the cheaper: the Puma's 113 multiplications by cross products against 136 by the
    /// twist's derivative (and 108 by `U`, with 73 additions against 67).
    pub fn jacobian_drift_recursive(&mut self, by_cross_products: bool) -> Vec<Id> {
        let poses = self.poses();
        let qd = self.inputs.qd.clone();
        let g = &mut self.graph;
        let zero = g.constant(0.0);
        let zero3 = [zero; 3];
        // Link i-1's ω, ω̇ and its joint frame origin's acceleration, world frame.
        let (mut w, mut dw, mut a) = (zero3, zero3, zero3);
        let mut origin = poses.joint[0].1;
        for (i, (&qd_i, (r, p))) in qd.iter().zip(&poses.joint).enumerate() {
            let z = [r[0][2], r[1][2], r[2][2]];
            let arm = g.vsub(*p, origin);
            let moved = transport(g, (w, dw), arm, by_cross_products);
            a = g.vadd(a, moved);
            let wz = g.cross(w, z);
            let turn = g.vscale(qd_i, wz);
            match self.chain.joints[i].kind {
                JointKind::Revolute => {
                    let spin = g.vscale(qd_i, z);
                    w = g.vadd(w, spin);
                    dw = g.vadd(dw, turn);
                }
                JointKind::Prismatic => {
                    let two = g.constant(2.0);
                    let coriolis = g.vscale(two, turn);
                    a = g.vadd(a, coriolis);
                }
            }
            origin = *p;
        }
        let arm = g.vsub(poses.tool.1, origin);
        let moved = transport(g, (w, dw), arm, by_cross_products);
        let linear = g.vadd(a, moved);
        [linear, dw].concat()
    }
}

/// `ω̇ × r + ω × (ω × r)`, the acceleration of a point `r` from a link's origin relative to
/// the origin's: by Khalil's `U` ([`u_matrix`]) or by the cross products themselves.
fn transport(g: &mut Graph, (w, dw): (V3, V3), r: V3, by_cross_products: bool) -> V3 {
    if by_cross_products {
        let turning = g.cross(dw, r);
        let circling = g.cross(w, r);
        let inward = g.cross(w, circling);
        g.vadd(turning, inward)
    } else {
        let u = u_matrix(g, w, dw);
        g.mv(&u, r)
    }
}

#[cfg(test)]
#[path = "jacobian_drift_tests.rs"]
mod tests;
