//! The mass and Coriolis matrices as Jacobians of Newton–Euler's torques: second derivations
//! of both, from the pass alone, differentiated forward on the graph in each acceleration or
//! velocity so that what the directions share stays shared.
//!
//! The torques are `τ = M(q) q̈ + C(q, q̇) q̇ + G(q)`, linear in `q̈`: so `M = ∂τ/∂q̈` (the
//! links' torques at `q̇ = 0` without gravity, then the armatures on the diagonal, as
//! [`mass_matrix`](super::mass_matrix) adds them). And the velocity torques (at `q̈ = 0`
//! without gravity, the links alone, as `M`'s derivatives are theirs) are the quadratic form
//! `τ_i = Σ_jk Γ_ijk q̇_j q̇_k` of the Christoffel symbols, symmetric in `j` and `k`, so
//! `∂τ_i/∂q̇_j = 2 Σ_k Γ_ijk q̇_k = 2 C_ij`: the same matrix as
//! [`christoffel`](super::christoffel)'s and the recursive construction's, not only `C q̇`.
//!
//! Where the pass is short they are the cheapest: the Planar 3R's `C` (14 multiplications
//! against 18) and the paper's 2R's `M` (3 against 4). On arms that turn in space each
//! direction carries the rotations of every link after its joint, and the composite bodies
//! and `∂M/∂q` stay cheaper.

use super::Model;
use super::newton_euler::newton_euler;
use crate::graph::{Direction, Graph, Id, Var, VarKind};

impl Model {
    /// `M(q)` as `∂τ/∂q̈` of the links' torques, the armatures then added, n × n row-major.
    pub fn mass_matrix_from_torques(&mut self) -> Vec<Id> {
        let (qdd, zeros) = (self.inputs.qdd.clone(), self.zeros());
        let tau = newton_euler(&mut self.graph, &self.dynamics, &zeros, &qdd, [0.0; 3]);
        let links = jacobian(&mut self.graph, &tau, VarKind::Qdd, 1.0);
        self.with_armatures(links)
    }

    /// Christoffel `C(q, q̇)` as `½ ∂τ/∂q̇` of the velocity torques, n × n row-major.
    pub fn coriolis_matrix_from_torques(&mut self) -> Vec<Id> {
        let (qd, zeros) = (self.inputs.qd.clone(), self.zeros());
        let tau = newton_euler(&mut self.graph, &self.dynamics, &qd, &zeros, [0.0; 3]);
        jacobian(&mut self.graph, &tau, VarKind::Qd, 0.5)
    }
}

/// `k ∂τ_i/∂x_j` for the joint variables `x` of `kind`, n × n row-major.
fn jacobian(g: &mut Graph, tau: &[Id], kind: VarKind, k: f64) -> Vec<Id> {
    let n = tau.len();
    let mut out = Vec::with_capacity(n * n);
    for &tau_i in tau {
        for index in 0..n {
            let d = g.derivative(tau_i, Direction::Partial(Var { kind, index }));
            out.push(g.scale(k, d));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use dh_model::arbitrary::robot_and_state;
    use dh_model::nalgebra::DMatrix;
    use dh_model::numeric::max_abs;
    use dh_model::{NumericModel, RobotSpec};
    use proptest::prelude::*;

    use crate::derivation::Model;
    use crate::graph::{Var, VarKind};

    /// Both mass matrices on random arms (revolute and prismatic joints, both conventions, a
    /// base and a tool, armatures) against the numeric model's, which shares no code with the
    /// generator. (The Coriolis matrix from the torques is held with the other three in
    /// `coriolis_tests.rs`.)
    fn check(spec: &RobotSpec, q: &[f64]) -> Result<(), TestCaseError> {
        let n = q.len();
        let want = NumericModel::new(spec).unwrap().mass_matrix(q);
        let scale = max_abs(&want).max(1.0);
        let mut model = Model::new(spec);
        for (name, ids) in [
            ("composite bodies", model.mass_matrix()),
            ("from the torques", model.mass_matrix_from_torques()),
        ] {
            let values = model.graph.evaluate(&ids, &|v: Var| match v.kind {
                VarKind::Q => q[v.index],
                _ => f64::NAN,
            });
            let got = DMatrix::from_row_slice(n, n, &values);
            let err = max_abs(&(&got - &want));
            prop_assert!(
                err <= 1e-10 * scale,
                "{name}: M off by {err:e}\n got {got}\nwant {want}"
            );
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn both_mass_matrices_are_the_numeric_models((spec, (q, _, _)) in robot_and_state(1..=7)) {
            check(&spec, &q)?;
        }
    }
}
