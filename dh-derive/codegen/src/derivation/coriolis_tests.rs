//! Both derivations of the Coriolis matrix, each evaluated on the graph whether or not the
//! emitter picks it, on random arms (revolute and prismatic joints, both conventions, a base
//! and a tool): against the numeric model's `C` (the polarisation of Newton–Euler's velocity
//! torques, which shares no code with the generator), and each with `Ṁ − 2C` skew-symmetric.

use dh_model::arbitrary::robot_and_state;
use dh_model::nalgebra::DMatrix;
use dh_model::numeric::max_abs;
use dh_model::{NumericModel, RobotSpec};
use proptest::prelude::*;

use crate::derivation::Model;
use crate::graph::{Direction, Id, Var, VarKind};

/// `ids` (n × n, row-major) at `(q, q̇)`.
fn evaluate(model: &Model, ids: &[Id], q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = q.len();
    let values = model.graph.evaluate(ids, &|v: Var| match v.kind {
        VarKind::Q => q[v.index],
        VarKind::Qd => qd[v.index],
        _ => f64::NAN,
    });
    DMatrix::from_row_slice(n, n, &values)
}

fn check(spec: &RobotSpec, q: &[f64], qd: &[f64]) -> Result<(), TestCaseError> {
    let numeric = NumericModel::new(spec).unwrap();
    let want = numeric.coriolis_matrix(q, qd);
    let scale = max_abs(&numeric.mass_matrix(q)).max(1.0) * 10.0;
    let mut model = Model::new(spec);
    let christoffel = model.coriolis_matrix();
    let recursive = model.coriolis_matrix_recursive();
    // Ṁ on the graph, along the motion: the rate the skew-symmetry is about.
    let m = model.mass_matrix();
    let m_rate: Vec<Id> = m
        .iter()
        .map(|&x| model.graph.derivative(x, Direction::Rate))
        .collect();
    let m_rate = evaluate(&model, &m_rate, q, qd);
    for (name, ids) in [("Christoffel", christoffel), ("recursive", recursive)] {
        let got = evaluate(&model, &ids, q, qd);
        let err = max_abs(&(&got - &want));
        prop_assert!(
            err <= 1e-9 * scale,
            "{name} C off by {err:e}\n got {got}\nwant {want}"
        );
        let n_matrix = &m_rate - 2.0 * &got;
        let skew = max_abs(&(&n_matrix + n_matrix.transpose()));
        prop_assert!(skew <= 1e-12 * scale, "{name}: Ṁ − 2C not skew ({skew:e})");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn both_derivations_are_christoffel((spec, (q, qd, _)) in robot_and_state(1..=7)) {
        check(&spec, &q, &qd)?;
    }
}
