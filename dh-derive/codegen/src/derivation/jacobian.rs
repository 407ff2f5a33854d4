//! The geometric Jacobian, by cross products of the joint axes with the arms to the end.

use dh_model::JointKind;

use super::Model;
use super::chain::{Chain, Poses};
use crate::graph::{Graph, Id};
use crate::vector::VectorAlgebra;

impl Model {
    /// The geometric Jacobian of the tool point, 6 × n row-major, rows `[v; w]`, world frame.
    pub fn jacobian(&mut self) -> Vec<Id> {
        let poses = self.poses();
        jacobian(&mut self.graph, &self.chain, &poses)
    }
}

/// The geometric Jacobian of the tool point.
fn jacobian(g: &mut Graph, chain: &Chain, poses: &Poses) -> Vec<Id> {
    let n = chain.joints.len();
    let end = poses.tool.1;
    let zero = g.constant(0.0);
    let mut jac = vec![zero; 6 * n];
    for i in 0..n {
        let (r, p) = &poses.joint[i];
        let z = [r[0][2], r[1][2], r[2][2]];
        let (lin, ang) = match chain.joints[i].kind {
            JointKind::Revolute => {
                let arm = g.vsub(end, *p);
                (g.cross(z, arm), z)
            }
            JointKind::Prismatic => (z, [zero; 3]),
        };
        for k in 0..3 {
            jac[k * n + i] = lin[k];
            jac[(k + 3) * n + i] = ang[k];
        }
    }
    jac
}
