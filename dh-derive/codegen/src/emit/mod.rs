//! Emission: each function a chain of `let` bindings in topological order, then the return
//! value. A node used once is written inline where it is used; a node used more than once, an
//! output, a trigonometric atom and a guard get a binding of their own. Constants are bound
//! once at the top (`k0`, `k1`, ...), so formulas read like a textbook's.
//!
//! The arithmetic is on `::dh_model::__private::Value`: inputs and constants are wrapped, outputs
//! unwrapped with `.get()`. A multiplication gives a `Product`, which the addition that takes it
//! fuses into one multiply–add where the target has one; a bound product of two computed
//! values that several sums take is rounded once instead (`.value()`; see `tuning::rounded_once`).
//! So that the emitter knows where a `Value` is required (an angle of the batched `sin_cos`), it
//! tracks each expression's kind.
//!
//! A closed form's transcendental work is batched: its arc tangents in one call, last, and its
//! square roots and quotients that do not wait on one another in one call per stage
//! (`divider`), so that they run in a SIMD kernel's lanes instead of one after another.

mod body;
mod count;
mod divider;
mod expr;
mod naming;
mod schedule;
#[cfg(test)]
mod tests;

pub use body::{emit_body, emit_body_and_constants};
pub(crate) use count::roots;
pub use count::{OpCount, count, count_nodes, describe, several_angles};
pub use naming::{literal, matrix_names, parameter, vector_names};

use crate::Method;
use crate::graph::{Graph, Id};

/// The shape of a function's return value.
#[derive(Debug, Clone)]
pub enum Shape {
    /// A scalar.
    Scalar,
    /// A column vector of `n` entries.
    Vector(usize),
    /// A matrix, row-major.
    Matrix(usize, usize),
    /// `Matrix4`, row-major.
    Matrix4,
    /// An array of `Matrix4`, each row-major.
    Matrix4Array(usize),
    /// A `Matrix4` and a 6 × n matrix, both row-major, as a tuple.
    PoseAndJacobian(usize),
    /// `Option` of a column vector; `None` unless every guard is positive.
    GuardedVector(usize),
    /// A tuple of `k` square `n × n` matrices, each row-major: `Matrices(n, k)`.
    Matrices(usize, usize),
    /// `Option` of a tuple of `k` square `n × n` matrices; `None` unless every guard is
    /// positive.
    GuardedMatrices(usize, usize),
    /// `dh_model::IkBranches` from `k` candidate branches of `n` joints each (row after row),
    /// then one margin per branch: `Branches(n, k)`.
    Branches(usize, usize),
    /// `Option` of one branch of `n` joints, then its margin: `None` unless every joint is
    /// finite and the margin not negative.
    Branch(usize),
    /// Always `None`: the result never exists (forward dynamics of a robot whose mass matrix
    /// is singular at every configuration).
    AlwaysNone,
}

/// A condition for a function's result to exist: `value > floor`, checked where `value` is
/// bound, under its name.
#[derive(Debug, Clone)]
pub struct Guard {
    /// The node that must exceed the floor.
    pub value: Id,
    /// The floor.
    pub floor: Id,
    /// The name `value` is bound under.
    pub name: String,
}

/// One function to emit: its own graph (compacted to what it needs), its outputs, the names
/// they are given, and its guards.
#[derive(Debug, Clone)]
pub struct Function {
    /// The trait method it implements.
    pub method: Method,
    /// The nodes of this function only.
    pub graph: Graph,
    /// The nodes returned, in the order of the shape.
    pub outputs: Vec<Id>,
    /// The name of each output's binding (empty: written inline in the return value).
    pub output_names: Vec<String>,
    /// Nodes that must be positive for the result to exist, with their names.
    pub guards: Vec<Guard>,
    /// The return shape.
    pub shape: Shape,
}
