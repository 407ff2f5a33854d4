//! The symbolic derivations: a robot's kinematics and dynamics as nodes of one [`Graph`], one
//! file per algorithm.
//!
//! Both DH conventions are brought to one chain of *joint frames* `J_i`, whose z axis is joint
//! `i`'s axis and whose origin lies on it:
//!
//! - `J_i = J_{i-1} · Tx(a') Rx(α') · Rz(θ_i) Tz(d_i)`, with `(a', α')` the modified row's own
//!   `(a_{i-1}, α_{i-1})`, or the standard table's previous row `(a_{i-1}, α_{i-1})`;
//! - the link frame is `B_i = J_i · E_i`, `E_i = Tx(a_i) Rx(α_i)` (standard) or the identity
//!   (modified).
//!
//! Each link's centre of mass and inertia are moved from `B_i` into `J_i` numerically, once,
//! and expressed about `J_i`'s origin (the first moment `h = m c` and `I_o`), the parameters
//! of Khalil's customised Newton–Euler formulation ([`parameters`]). Every pass then works on
//! numbers and the atoms `sin θ_i`, `cos θ_i`, so zeros and unit factors of the DH table vanish
//! as the graph is built.
//!
//! [`Model`] holds the graph and what several methods share (the poses, `M`, `C`, `G`, `U`),
//! each derived once, on first use, by the file of its algorithm.

mod base_parameters;
mod chain;
mod christoffel;
mod closed_form_ik;
mod coriolis_recursive;
mod dynamics_derivatives;
mod energy;
mod equation_of_motion;
mod from_torques;
mod jacobian;
mod jacobian_drift;
mod ldlt;
mod mass_matrix;
mod motors;
mod newton_euler;
mod parameters;
mod regressor;
mod run_time_parameters;

use dh_model::{JointKind, Placement, RobotSpec};

use crate::graph::{Graph, Id, VarKind};
pub use base_parameters::BaseParameters;
use chain::{Chain, Poses};
pub use closed_form_ik::Structure;
pub use parameters::{INERTIAL_NAMES, InertialParameters};

/// What one derivation of a method gives: the nodes it returns, in the order of the method's
/// shape, and the nodes that must be positive for the result to exist.
#[derive(Debug, Clone, Default)]
pub struct Derivation {
    /// The returned nodes.
    pub outputs: Vec<Id>,
    /// Conditions for the result to exist: each `(value, floor)` with `value > floor` (the
    /// pivots of a factorisation, each above its share of `M`'s diagonal).
    pub guards: Vec<(Id, Id)>,
}

impl From<Vec<Id>> for Derivation {
    fn from(outputs: Vec<Id>) -> Self {
        Derivation {
            outputs,
            guards: Vec::new(),
        }
    }
}

/// The symbolic inputs, one node per joint.
#[derive(Debug, Clone)]
pub(crate) struct Inputs {
    pub(crate) q: Vec<Id>,
    pub(crate) qd: Vec<Id>,
    pub(crate) qdd: Vec<Id>,
    pub(crate) tau: Vec<Id>,
}

/// One robot's symbolic model: the graph every method's nodes live in, the inputs, the
/// joint-frame chain (with the spec's parameters for kinematics and the energies, and with the
/// regrouped ones for the dynamics), and the shared quantities once derived.
#[derive(Debug, Clone)]
pub struct Model {
    /// The graph holding every node derived so far.
    pub graph: Graph,
    /// The number of joints.
    pub dof: usize,
    pub(crate) inputs: Inputs,
    /// Gravity in the arm's frame 0, for the passes written in joint frames.
    gravity: [f64; 3],
    /// Gravity in the world frame, for the passes over the world-frame poses.
    world_gravity: [f64; 3],
    base: Placement,
    tool: Placement,
    /// Each joint's armature and friction.
    motors: Vec<motors::Motor>,
    /// The spec's inertial parameters in the joint frames.
    chain: Chain,
    /// The same joints with the regrouped parameters ([`parameters::regroup`]).
    dynamics: Chain,
    poses: Option<Poses>,
    link_frames: Option<Vec<[Id; 16]>>,
    mass_matrix: Option<Vec<Id>>,
    coriolis_matrix: Option<Vec<Id>>,
    gravity_torques: Option<Vec<Id>>,
    potential_energy: Option<Id>,
    regressor: Option<Vec<Id>>,
    base_parameters: Option<BaseParameters>,
}

impl Model {
    /// The chain of a validated robot, with its inputs and its joint angles' sines and cosines.
    pub fn new(spec: &RobotSpec) -> Self {
        let mut g = Graph::new();
        let n = spec.dof();
        let mut vars = |kind| (0..n).map(|i| g.var(kind, i)).collect::<Vec<_>>();
        let inputs = Inputs {
            q: vars(VarKind::Q),
            qd: vars(VarKind::Qd),
            qdd: vars(VarKind::Qdd),
            tau: vars(VarKind::Tau),
        };
        let joints = parameters::joints(spec);
        let mut theta = Vec::with_capacity(n);
        let mut d = Vec::with_capacity(n);
        for (i, j) in joints.iter().enumerate() {
            let off = g.constant(j.offset);
            let moving = g.add(inputs.q[i], off);
            match j.kind {
                JointKind::Revolute => {
                    theta.push(moving);
                    d.push(g.constant(j.d));
                }
                JointKind::Prismatic => {
                    theta.push(g.constant(j.theta));
                    d.push(moving);
                }
            }
        }
        let cos = theta.iter().map(|&t| g.cos(t)).collect();
        let sin = theta.iter().map(|&t| g.sin(t)).collect();
        let grouped = parameters::regroup(&joints);
        // The zero of passes without velocities or accelerations, made here so that the
        // nodes keep the numbering they have always had.
        g.constant(0.0);
        let chain = Chain {
            joints,
            theta,
            d,
            cos,
            sin,
            symbolic: None,
        };
        let dynamics = Chain {
            joints: grouped,
            ..chain.clone()
        };
        Model {
            graph: g,
            dof: n,
            inputs,
            // Frame 0 is fixed in the world: its rotation only turns gravity.
            gravity: (spec.base.rotation().transpose() * spec.gravity).into(),
            world_gravity: spec.gravity.into(),
            base: spec.base,
            tool: spec.tool,
            motors: spec
                .links
                .iter()
                .map(|l| motors::Motor {
                    armature: l.armature,
                    viscous: l.viscous,
                    coulomb: l.coulomb,
                })
                .collect(),
            chain,
            dynamics,
            poses: None,
            link_frames: None,
            mass_matrix: None,
            coriolis_matrix: None,
            gravity_torques: None,
            potential_energy: None,
            regressor: None,
            base_parameters: None,
        }
    }

    /// A constant zero for each joint: the velocities or accelerations of a pass that has none.
    fn zeros(&mut self) -> Vec<Id> {
        vec![self.graph.constant(0.0); self.dof]
    }

    /// Every joint and link frame's pose and the tool's, in the world frame.
    fn poses(&mut self) -> Poses {
        if self.poses.is_none() {
            let poses = chain::poses(&mut self.graph, &self.chain, &self.base, &self.tool);
            self.poses = Some(poses);
        }
        self.poses.clone().expect("derived above")
    }

    /// Each link frame's pose, a 4 × 4 matrix row-major.
    pub fn link_frames(&mut self) -> Vec<[Id; 16]> {
        if self.link_frames.is_none() {
            let poses = self.poses();
            let frames = poses
                .link
                .iter()
                .map(|(r, p)| chain::homogeneous(&mut self.graph, r, p))
                .collect();
            self.link_frames = Some(frames);
        }
        self.link_frames.clone().expect("derived above")
    }

    /// The tool's pose in the world frame, row-major: the last link frame's without a tool.
    pub fn forward_kinematics(&mut self) -> Vec<Id> {
        if self.tool.is_identity() {
            return self.link_frames()[self.dof - 1].to_vec();
        }
        let (r, p) = self.poses().tool;
        chain::homogeneous(&mut self.graph, &r, &p).to_vec()
    }
}

#[cfg(test)]
impl Model {
    /// `ids` evaluated at `(q, q̇)`, every other input NaN: how the derivations' tests read a
    /// derivation whether or not the emitter picks it.
    pub(crate) fn values_at(&self, ids: &[Id], q: &[f64], qd: &[f64]) -> Vec<f64> {
        self.graph
            .evaluate(ids, &|v: crate::graph::Var| match v.kind {
                VarKind::Q => q[v.index],
                VarKind::Qd => qd[v.index],
                _ => f64::NAN,
            })
    }
}
