//! The Coriolis matrix by a recursive, Christoffel-consistent construction (Echeandia and
//! Wensing, 2021), in joint frames on the regrouped parameters: the same matrix as
//! [`christoffel`](super::christoffel)'s, from the composite bodies instead of `∂M/∂q`.
//!
//! With spatial vectors in joint frame `j` (motions `(ω, u)`, `u` the velocity of the frame's
//! origin; forces `(moment about the origin, force)`), `S_j` joint `j`'s axis, `v_j` link `j`'s
//! velocity, `Ṡ_j = v_j × S_j`, `I^C_j` the composite inertia of links `j..n` and `h^C_j` their
//! momentum, Echeandia and Wensing's body-level factorisation
//! `B(I, v) = ½ (v ×* I + (I v) ×̄* − I v×)` summed over the composite is
//! `B^C_j = ½ (İ^C_j + h^C_j ×̄*)`: half the composite inertia's rate (symmetric) plus a
//! skew-symmetric part. Their
//!
//! - `F1_j = I^C_j Ṡ_j + B^C_j S_j`, `F2_j = I^C_j S_j`, `F3_j = (B^C_j)ᵀ S_j`
//!
//! then need only `F2_j` (the mass matrix's own column wrench) and its rate `Ḟ2_j`, since
//! `İ^C_j S_j = Ḟ2_j − I^C_j Ṡ_j`:
//!
//! - `F1_j = ½ (Ḟ2_j + D_j)`, `F3_j = ½ (Ḟ2_j − D_j)`, `D_j = I^C_j Ṡ_j + S_j ×* h^C_j`,
//!
//! and for `i ≤ j`, with the three carried down into frame `i`,
//! `C_ij = S_iᵀ F1_j` and `C_ji = Ṡ_iᵀ F2_j + S_iᵀ F3_j`. `Ḟ2_j`, the rate in the world of a
//! wrench that lives in frame `j`, is `v_j ×* F2_j` plus the rate of its coordinates in that
//! frame, `Σ_{m > j} ∂F2_j/∂q_m q̇_m`, taken on the graph in one
//! forward pass ([`Direction::Rate`]).

use dh_model::JointKind;

use super::Model;
use super::chain::Chain;
use super::mass_matrix::{Composite, along_axis, composite, unit_wrench, wrench_to_parent};
use super::newton_euler::cross_ez;
use crate::graph::{Direction, Graph, Id};
use crate::vector::{V3, VectorAlgebra};

/// A spatial force as the mass matrix's wrenches hold it: the force, then the moment about
/// the frame's origin.
type Wrench = (V3, V3);

impl Model {
    /// Christoffel `C(q, q̇)` by the recursive construction, n × n row-major.
    pub fn coriolis_matrix_recursive(&mut self) -> Vec<Id> {
        coriolis_matrix(&mut self.graph, &self.dynamics, &self.inputs.qd)
    }
}

/// `z × v` = `(-v_y, v_x, 0)`.
fn ez_cross(g: &mut Graph, v: V3) -> V3 {
    let zero = g.constant(0.0);
    [g.neg(v[1]), v[0], zero]
}

/// The motion `(a, b)` through a composite inertia about the origin: the wrench
/// `(m b + a × h, I a + h × b)`.
fn inertia_times(g: &mut Graph, c: &Composite, (a, b): (V3, V3)) -> Wrench {
    let mb = g.vscale(c.mass, b);
    let ah = g.cross(a, c.first_moment);
    let ia = g.mv(&c.inertia, a);
    let hb = g.cross(c.first_moment, b);
    (g.vadd(mb, ah), g.vadd(ia, hb))
}

/// `(ω, u) ×* (f, n)` = `(ω × f, ω × n + u × f)`.
fn cross_force(g: &mut Graph, (w, u): (V3, V3), (f, nn): Wrench) -> Wrench {
    let wf = g.cross(w, f);
    let wn = g.cross(w, nn);
    let uf = g.cross(u, f);
    (wf, g.vadd(wn, uf))
}

fn wrench_add(g: &mut Graph, a: Wrench, b: Wrench) -> Wrench {
    (g.vadd(a.0, b.0), g.vadd(a.1, b.1))
}

fn wrench_sub(g: &mut Graph, a: Wrench, b: Wrench) -> Wrench {
    (g.vsub(a.0, b.0), g.vsub(a.1, b.1))
}

fn wrench_half(g: &mut Graph, a: Wrench) -> Wrench {
    let half = g.constant(0.5);
    (g.vscale(half, a.0), g.vscale(half, a.1))
}

/// `Ṡ_iᵀ F` for the wrench `F` in frame `i`, with `Ṡ_i` = `(ω × z, u × z)` (revolute) or
/// `(0, ω × z)` (prismatic).
fn rate_of_axis_dot(g: &mut Graph, kind: JointKind, (w, u): (V3, V3), (f, nn): Wrench) -> Id {
    let one = g.constant(1.0);
    let wz = cross_ez(g, w, one);
    match kind {
        JointKind::Revolute => {
            let uz = cross_ez(g, u, one);
            let a = g.dot(wz, nn);
            let b = g.dot(uz, f);
            g.add(a, b)
        }
        JointKind::Prismatic => g.dot(wz, f),
    }
}

/// The construction of the module's documentation.
fn coriolis_matrix(g: &mut Graph, chain: &Chain, qd: &[Id]) -> Vec<Id> {
    let n = chain.joints.len();
    let zero3 = g.v3([0.0; 3]);
    // Each link's velocity (ω, u) in its joint frame.
    let mut velocity: Vec<(V3, V3)> = Vec::with_capacity(n);
    let (mut w, mut u) = (zero3, zero3);
    for (i, &qd_i) in qd.iter().enumerate() {
        (w, u) = chain.velocity_to_child(g, i, (w, u), qd_i);
        velocity.push((w, u));
    }
    let mut c = vec![Id(0); n * n];
    let mut child: Option<Composite> = None;
    let mut momentum: Option<Wrench> = None;
    for j in (0..n).rev() {
        let kind = chain.joints[j].kind;
        let composite_j = composite(g, chain, j, child.as_ref());
        child = Some(composite_j);
        // The composite's momentum: link j's, `(m u + ω × h, Io ω + h × u)`, and the rest's.
        let link = composite(g, chain, j, None);
        let own = inertia_times(g, &link, velocity[j]);
        let h = match momentum {
            None => own,
            Some(h) => {
                let carried = wrench_to_parent(g, chain, j + 1, h);
                wrench_add(g, own, carried)
            }
        };
        momentum = Some(h);
        let f2 = unit_wrench(g, chain, j, &composite_j);
        // Ḟ2: the frame's motion, then the coordinates' own rate.
        let moving = cross_force(g, velocity[j], f2);
        let coordinates = (
            f2.0.map(|x| g.derivative(x, Direction::Rate)),
            f2.1.map(|x| g.derivative(x, Direction::Rate)),
        );
        let f2_rate = wrench_add(g, moving, coordinates);
        // D = I^C Ṡ + S ×* h^C.
        let (wj, uj) = velocity[j];
        let one = g.constant(1.0);
        let (s_rate, s_cross_h) = match kind {
            JointKind::Revolute => {
                let a = cross_ez(g, wj, one);
                let b = cross_ez(g, uj, one);
                ((a, b), (ez_cross(g, h.0), ez_cross(g, h.1)))
            }
            JointKind::Prismatic => {
                let b = cross_ez(g, wj, one);
                ((zero3, b), (zero3, ez_cross(g, h.0)))
            }
        };
        let ic_s_rate = inertia_times(g, &composite_j, s_rate);
        let d = wrench_add(g, ic_s_rate, s_cross_h);
        let sum = wrench_add(g, f2_rate, d);
        let mut f1 = wrench_half(g, sum);
        let difference = wrench_sub(g, f2_rate, d);
        let mut f3 = wrench_half(g, difference);
        let mut f2 = f2;
        c[j * n + j] = along_axis(chain, j, f1);
        for i in (0..j).rev() {
            f1 = wrench_to_parent(g, chain, i + 1, f1);
            f2 = wrench_to_parent(g, chain, i + 1, f2);
            f3 = wrench_to_parent(g, chain, i + 1, f3);
            c[i * n + j] = along_axis(chain, i, f1);
            let a = rate_of_axis_dot(g, chain.joints[i].kind, velocity[i], f2);
            let b = along_axis(chain, i, f3);
            c[j * n + i] = g.add(a, b);
        }
    }
    c
}

#[cfg(test)]
#[path = "coriolis_tests.rs"]
mod tests;
