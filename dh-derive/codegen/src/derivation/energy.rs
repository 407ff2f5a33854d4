//! The kinetic and potential energies, with the spec's own (not regrouped) parameters, and the
//! gravity torques as the potential's gradient.

use super::Model;
use super::chain::{Chain, Poses};
use crate::graph::{Direction, Graph, Id, Var, VarKind};
use crate::vector::VectorAlgebra;

impl Model {
    /// `T(q, q̇)`, the rotors' included.
    pub fn kinetic_energy(&mut self) -> Id {
        let links = kinetic_energy(&mut self.graph, &self.chain, &self.inputs.qd);
        self.with_rotor_energy(links)
    }

    /// `T(q, q̇)` on the regrouped parameters ([`super::parameters::regroup`]), the rotors'
    /// included: the part of each link that regrouping moves to its parent, or for joint 1
    /// drops, turns about the axis it is symmetric about, so its kinetic energy is unchanged
    /// (or, for the base's share, zero), while the products it removes vanish from `T`.
    pub fn kinetic_energy_regrouped(&mut self) -> Id {
        let links = kinetic_energy(&mut self.graph, &self.dynamics, &self.inputs.qd);
        self.with_rotor_energy(links)
    }

    /// `U(q)`.
    pub fn potential_energy(&mut self) -> Id {
        if self.potential_energy.is_none() {
            let poses = self.poses();
            let u = potential_energy(&mut self.graph, &self.chain, &poses, self.world_gravity);
            self.potential_energy = Some(u);
        }
        self.potential_energy.expect("derived above")
    }

    /// `G = ∂U/∂q` with `U` on the regrouped parameters, which is a constant below the spec's
    /// (joint 1's dropped share does not move) that the gradient does not see.
    pub fn gravity_from_regrouped_potential(&mut self) -> Vec<Id> {
        let poses = self.poses();
        let u = potential_energy(&mut self.graph, &self.dynamics, &poses, self.world_gravity);
        gradient(&mut self.graph, u, self.dof)
    }

    /// `G = ∂U/∂q`: another route to the gravity torques, cheaper for small planar arms.
    pub fn gravity_from_potential(&mut self) -> Vec<Id> {
        let u = self.potential_energy();
        gradient(&mut self.graph, u, self.dof)
    }
}

/// `∂u/∂q`.
fn gradient(g: &mut Graph, u: Id, dof: usize) -> Vec<Id> {
    (0..dof)
        .map(|index| {
            let var = Var {
                kind: VarKind::Q,
                index,
            };
            g.derivative(u, Direction::Partial(var))
        })
        .collect()
}

/// `T = Σ m v·v / 2 + v·(ω × h) + ω·I_o ω / 2`, with the velocities of each joint frame's
/// origin from an outward pass.
fn kinetic_energy(g: &mut Graph, chain: &Chain, qd: &[Id]) -> Id {
    let zero3 = g.v3([0.0; 3]);
    let (mut w, mut v) = (zero3, zero3);
    let mut total = Vec::new();
    for (i, &qd_i) in qd.iter().enumerate() {
        (w, v) = chain.velocity_to_child(g, i, (w, v), qd_i);
        let h = chain.first_moment(g, i);
        let io = chain.inertia(g, i);
        let vv = g.dot(v, v);
        let half_m = g.constant(0.5 * chain.joints[i].mass);
        total.push(g.mul(half_m, vv));
        let wh = g.cross(w, h);
        total.push(g.dot(v, wh));
        let iow = g.mv(&io, w);
        let wiw = g.dot(w, iow);
        total.push(g.scale(0.5, wiw));
    }
    g.sum(&total)
}

/// `U = -g · Σ (m p_i + R_i h_i)` over the joint frames' world-frame poses.
fn potential_energy(g: &mut Graph, chain: &Chain, poses: &Poses, gravity: [f64; 3]) -> Id {
    let mut total = Vec::new();
    for (i, (r, p)) in poses.joint.iter().enumerate() {
        let h = chain.first_moment(g, i);
        let rh = g.mv(r, h);
        let m = g.constant(chain.joints[i].mass);
        let mp = g.vscale(m, *p);
        let moment = g.vadd(mp, rh);
        let gv = g.v3(gravity.map(|x| -x));
        total.push(g.dot(gv, moment));
    }
    g.sum(&total)
}

#[cfg(test)]
#[path = "energy_tests.rs"]
mod tests;
