//! Operation counts of a function as emitted.

use rustc_hash::FxHashSet;

use super::Function;
use crate::graph::{Graph, Id, Node};

/// Operation counts of one function, as emitted. Negations are free; `trig` counts every
/// sine and cosine computed: two per angle where a function has several angles (the batched
/// `sin_cos` computes both, used or not), else those used (a `sin_cos` pair counts two).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// Sines and cosines.
    pub trig: usize,
    /// Signs and clamps (two comparisons each): the direction of Coulomb friction, and a
    /// closed form's squares that rounding may put just below zero.
    pub sign: usize,
    /// Arc tangents (`atan2`): the angles of a closed-form inverse kinematics.
    pub atan2: usize,
}

/// Counts what the emitted code computes for `function`: every node it needs, once.
pub fn count(function: &Function) -> OpCount {
    count_nodes(&function.graph, &roots(function))
}

/// Counts what computing `roots` of `graph` takes, as [`count`] does for a function.
pub fn count_nodes(graph: &Graph, roots: &[Id]) -> OpCount {
    let mut ops = OpCount::default();
    let nodes = graph.reachable(roots);
    for &id in &nodes {
        match graph.node(id) {
            Node::Const(_) | Node::Rounding(..) | Node::Var(_) => {}
            Node::Sin(_) | Node::Cos(_) => ops.trig += 1,
            Node::Sqrt(_) => ops.sqrt += 1,
            Node::Sign(_) | Node::Clamped(..) => ops.sign += 1,
            Node::Atan2(..) => ops.atan2 += 1,
            // A choice of sign, then an addition.
            Node::HalfTurn(_) => ops.add += 1,
            Node::Div(..) => ops.div += 1,
            Node::Prod(f) => ops.mul += f.len() - 1,
            Node::Sum { terms, constant } => {
                ops.add += terms.len() - 1 + usize::from(constant.get() != 0.0);
                ops.mul += terms.iter().filter(|t| t.1.get().abs() != 1.0).count();
            }
        }
    }
    let angles = angles_among(graph, &nodes);
    if angles > 1 {
        ops.trig = 2 * angles;
    }
    ops
}

/// Whether `function` takes the sines and cosines of more than one angle (in one batched
/// `sin_cos` call).
pub fn several_angles(function: &Function) -> bool {
    let graph = &function.graph;
    angles_among(graph, &graph.reachable(&roots(function))) > 1
}

/// The number of angles whose sine or cosine one of `nodes` is.
fn angles_among(graph: &Graph, nodes: &[Id]) -> usize {
    let angles: FxHashSet<Id> = nodes
        .iter()
        .filter_map(|&id| match graph.node(id) {
            Node::Sin(a) | Node::Cos(a) => Some(*a),
            _ => None,
        })
        .collect();
    angles.len()
}

/// What a function must compute: its outputs and its guards.
pub(crate) fn roots(function: &Function) -> Vec<Id> {
    let mut roots = function.outputs.clone();
    roots.extend(function.guards.iter().flat_map(|g| [g.value, g.floor]));
    roots
}

/// A one-line summary of op counts, for doc comments.
pub fn describe(ops: &OpCount) -> String {
    let signs = match ops.sign {
        0 => String::new(),
        1 => ", 1 sign".to_string(),
        k => format!(", {k} signs"),
    };
    let arc_tangents = match ops.atan2 {
        0 => String::new(),
        1 => ", 1 arc tangent".to_string(),
        k => format!(", {k} arc tangents"),
    };
    format!(
        "{} additions, {} multiplications, {} divisions, {} square roots, {} sines and cosines{signs}{arc_tangents}",
        ops.add, ops.mul, ops.div, ops.sqrt, ops.trig
    )
}
