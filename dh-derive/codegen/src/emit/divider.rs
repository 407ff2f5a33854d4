//! The square roots and quotients of a closed form that do not wait on one another, each
//! kind computed together in one call, stage by stage.
//!
//! A closed-form inverse kinematics waits on the processor's divider: the Puma 560's eight
//! branches take 10 square roots and 5 divisions besides their arc tangents, and the divider
//! starts a new one only every few cycles; SSE2's two lanes go through it as one. The
//! stage of a node counts the square roots and divisions on its longest path from the inputs;
//! the square roots of one stage (and the quotients of one) depend on none of one another, so
//! each kind goes to `::dh_model::__private::sqrt` (or `div`) as one array, two lanes at a
//! time. For `f64` every lane is rounded as the scalar operation is (both are correctly
//! rounded), so the bits do not change; any other scalar takes its own operations.

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use proc_macro2::{Ident, TokenStream};

use super::expr::Emitter;
use crate::graph::{Graph, Id, Node};

/// A function's nodes by stage, and the square roots and quotients computed together.
#[derive(Default)]
pub(super) struct Stages {
    /// Each node's stage, for every node of the function (none where nothing is batched).
    stage: HashMap<Id, usize>,
    /// Per stage, the square roots then the quotients computed together (two or more of a
    /// kind; a lone one is written inline as before).
    batches: Vec<(Vec<Id>, Vec<Id>)>,
    /// Every node of `batches`.
    batched: HashSet<Id>,
}

impl Stages {
    /// The stages of `nodes` (in topological order), where `batch` (the function computes its
    /// arc tangents together: a closed form) and two square roots or two quotients share a
    /// stage; else one stage, and nothing is batched. `held` are the
    /// nodes that are never batched: those evaluated before the sines and cosines, and the
    /// guards.
    pub(super) fn of(graph: &Graph, nodes: &[Id], held: &HashSet<Id>, batch: bool) -> Stages {
        if !batch {
            return Stages::default();
        }
        let mut stage: HashMap<Id, usize> = HashMap::default();
        let mut roots: Vec<Vec<Id>> = Vec::new();
        let mut quotients: Vec<Vec<Id>> = Vec::new();
        for &id in nodes {
            let before = graph
                .operands(id)
                .map(|op| stage.get(&op).copied().unwrap_or(0))
                .max()
                .unwrap_or(0);
            let divides = matches!(graph.node(id), Node::Sqrt(_) | Node::Div(..));
            let s = if divides { before + 1 } else { before };
            stage.insert(id, s);
            if divides && !held.contains(&id) {
                let kind = if matches!(graph.node(id), Node::Sqrt(_)) {
                    &mut roots
                } else {
                    &mut quotients
                };
                if kind.len() <= s {
                    kind.resize(s + 1, Vec::new());
                }
                kind[s].push(id);
            }
        }
        let depth = roots.len().max(quotients.len());
        let several = |kind: &Vec<Vec<Id>>, s: usize| {
            kind.get(s)
                .filter(|ids| ids.len() > 1)
                .cloned()
                .unwrap_or_default()
        };
        let batches: Vec<(Vec<Id>, Vec<Id>)> = (0..depth)
            .map(|s| (several(&roots, s), several(&quotients, s)))
            .collect();
        let batched: HashSet<Id> = batches
            .iter()
            .flat_map(|(r, q)| r.iter().chain(q))
            .copied()
            .collect();
        if batched.is_empty() {
            // Nothing to compute together: the nodes keep their order.
            return Stages::default();
        }
        Stages {
            stage,
            batches,
            batched,
        }
    }

    /// The number of stages: every node's is below it.
    pub(super) fn count(&self) -> usize {
        self.stage.values().max().map_or(1, |&s| s + 1)
    }

    /// A node's stage (0 for every node where nothing is batched).
    pub(super) fn stage(&self, id: Id) -> usize {
        self.stage.get(&id).copied().unwrap_or(0)
    }

    /// Whether a node is computed in a batch.
    pub(super) fn batched(&self, id: Id) -> bool {
        self.batched.contains(&id)
    }

    /// The batched statements of stage `s`: `let [x7, x9] = ::dh_model::__private::sqrt([..]);`
    /// then the same of `div`, each node bound under the name `name` gives it.
    pub(super) fn statements(
        &self,
        em: &mut Emitter,
        s: usize,
        mut name: impl FnMut(Id) -> Ident,
    ) -> Vec<TokenStream> {
        let Some((roots, quotients)) = self.batches.get(s) else {
            return Vec::new();
        };
        [(roots, "sqrt"), (quotients, "div")]
            .into_iter()
            .filter(|(ids, _)| !ids.is_empty())
            .map(|(ids, function)| em.batched_call(ids, function, &mut name))
            .collect()
    }
}
