//! Inverse dynamics with the base parameters as run-time inputs: one Newton–Euler pass whose
//! inertial parameters are nodes of those inputs, for identified values and payloads.
//!
//! The base parameters stand for the full parameter vector that has each kept parameter equal
//! to its base parameter and every dropped one zero: its torques are `Y_b β`, the torques of any
//! parameters with those base parameters. The zeros fold away as the graph is built, as the
//! regrouped parameters' do in the numeric pass.

use dh_model::parameters::PER_JOINT;

use super::Model;
use super::chain::{Chain, Inertial};
use super::newton_euler::newton_euler;
use super::parameters::Joint;
use crate::graph::{Graph, Id, VarKind};
use crate::vector::{M3, V3, VectorAlgebra};

impl Model {
    /// The full parameters as nodes of the base-parameter inputs (each kept parameter its base
    /// parameter, every dropped one zero), and the chain with those inertial parameters; `None`
    /// without base parameters.
    fn run_time_chain(&mut self) -> Option<(Vec<Id>, Chain)> {
        let base = self.base_parameters()?;
        let n = self.dof;
        let g = &mut self.graph;
        let zero = g.constant(0.0);
        let mut p = vec![zero; PER_JOINT * n];
        for (b, &column) in base.columns.iter().enumerate() {
            p[column] = g.var(VarKind::Base, b);
        }
        let symbolic = (0..n)
            .map(|j| {
                let own: [Id; 10] = core::array::from_fn(|k| p[PER_JOINT * j + k]);
                in_joint_frame(g, &self.chain.joints[j], &own)
            })
            .collect();
        let chain = Chain {
            symbolic: Some(symbolic),
            ..self.chain.clone()
        };
        Some((p, chain))
    }

    /// `G(q; β)`, `n` torques (none without base parameters).
    pub fn gravity_torques_with(&mut self) -> Vec<Id> {
        let Some((_, chain)) = self.run_time_chain() else {
            return Vec::new();
        };
        let zeros = self.zeros();
        newton_euler(&mut self.graph, &chain, &zeros, &zeros, self.gravity)
    }

    /// `M(q; β)`, `n × n` row-major (none without base parameters): the composite rigid
    /// bodies with the run-time parameters, and the armatures on the diagonal.
    pub fn mass_matrix_with(&mut self) -> Vec<Id> {
        let Some((p, chain)) = self.run_time_chain() else {
            return Vec::new();
        };
        let n = self.dof;
        let mut m = super::mass_matrix::mass_matrix(&mut self.graph, &chain);
        for i in 0..n {
            m[i * n + i] = self.graph.add(m[i * n + i], p[PER_JOINT * i + 10]);
        }
        m
    }

    /// `τ(q, q̇, q̈; β)`, `n` torques (none without base parameters).
    pub fn inverse_dynamics_with(&mut self) -> Vec<Id> {
        let Some((p, chain)) = self.run_time_chain() else {
            return Vec::new();
        };
        let (qd, qdd) = (self.inputs.qd.clone(), self.inputs.qdd.clone());
        let links = newton_euler(&mut self.graph, &chain, &qd, &qdd, self.gravity);
        links
            .into_iter()
            .enumerate()
            .map(|(j, tau)| {
                // The armature and friction parameters times their regressor columns.
                let at = PER_JOINT * j + 10;
                let columns = self.motor_columns(j);
                let mut terms = vec![tau];
                for (k, column) in columns.into_iter().enumerate() {
                    terms.push(self.graph.mul(p[at + k], column));
                }
                self.graph.sum(&terms)
            })
            .collect()
    }
}

/// The link-frame parameters `p` (about the link frame's origin, the layout of
/// `dh_model::parameters`) as nodes, moved into the joint frame: the same map as
/// `parameters::with_link_parameters`, with `E = Tx(a) Rx(α)` and `t = (a, 0, 0)`:
/// `h_J = R h + m t`, `I_J = R I Rᵀ − (h' tᵀ + t h'ᵀ) + 2 (t·h') 1 − m (t tᵀ − |t|² 1)`.
fn in_joint_frame(g: &mut Graph, joint: &Joint, p: &[Id; 10]) -> Inertial {
    let (c, s) = (joint.tool_cos_alpha, joint.tool_sin_alpha);
    let r = g.m3([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]);
    let rt = g.m3([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]);
    let io: M3 = [[p[0], p[1], p[2]], [p[1], p[3], p[4]], [p[2], p[4], p[5]]];
    let h: V3 = g.mv(&r, [p[6], p[7], p[8]]);
    let m = p[9];
    let ri = g.mm(&r, &io);
    let mut inertia = g.mm(&ri, &rt);
    let a = joint.tool_a;
    if a != 0.0 {
        // With t = (a, 0, 0): -(h' tᵀ + t h'ᵀ) puts -2a h'x, -a h'y, -a h'z in row and column
        // 0; 2 (t·h') 1 adds 2a h'x on the diagonal; -m (t tᵀ - a² 1) adds m a² to (1,1), (2,2).
        let ahy = g.scale(-a, h[1]);
        let ahz = g.scale(-a, h[2]);
        let two_ahx = g.scale(2.0 * a, h[0]);
        let ma2 = g.scale(a * a, m);
        let diagonal = g.add(two_ahx, ma2);
        inertia[0][1] = g.add(inertia[0][1], ahy);
        inertia[1][0] = inertia[0][1];
        inertia[0][2] = g.add(inertia[0][2], ahz);
        inertia[2][0] = inertia[0][2];
        inertia[1][1] = g.add(inertia[1][1], diagonal);
        inertia[2][2] = g.add(inertia[2][2], diagonal);
    }
    let am = g.scale(a, m);
    let first_moment = [g.add(h[0], am), h[1], h[2]];
    Inertial {
        mass: m,
        first_moment,
        inertia,
    }
}
