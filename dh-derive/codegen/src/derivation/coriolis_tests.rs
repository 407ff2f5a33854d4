//! The four derivations of the Coriolis matrix, each evaluated on the graph whether or not
//! the emitter picks it, on random arms (revolute and prismatic joints, both conventions, a
//! base and a tool): against the numeric model's `C` (the polarisation of Newton–Euler's
//! velocity torques, which shares no code with the generator), and each with `Ṁ − 2C`
//! skew-symmetric.

use dh_model::arbitrary::robot_and_state;
use dh_model::nalgebra::DMatrix;
use dh_model::numeric::max_abs;
use dh_model::{NumericModel, RobotSpec};
use proptest::prelude::*;

use crate::derivation::Model;
use crate::graph::{Direction, Id};
use crate::method::{CHRISTOFFEL_MAX_JOINTS, Method};

/// `ids` (n × n, row-major) at `(q, q̇)`.
fn evaluate(model: &Model, ids: &[Id], q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = q.len();
    DMatrix::from_row_slice(n, n, &model.values_at(ids, q, qd))
}

fn check(spec: &RobotSpec, q: &[f64], qd: &[f64]) -> Result<(), TestCaseError> {
    let numeric = NumericModel::new(spec).unwrap();
    let want = numeric.coriolis_matrix(q, qd);
    let scale = max_abs(&numeric.mass_matrix(q)).max(1.0) * 10.0;
    let mut model = Model::new(spec);
    let christoffel = model.coriolis_matrix();
    let recursive = model.coriolis_matrix_recursive();
    let from_torques = model.coriolis_matrix_from_torques();
    let from_rate = model.coriolis_matrix_from_rate();
    // Ṁ on the graph, along the motion: the rate the skew-symmetry is about.
    let m = model.mass_matrix();
    let m_rate: Vec<Id> = m
        .iter()
        .map(|&x| model.graph.derivative(x, Direction::Rate))
        .collect();
    let m_rate = evaluate(&model, &m_rate, q, qd);
    for (name, ids) in [
        ("Christoffel", christoffel),
        ("recursive", recursive),
        ("from the torques", from_torques),
        ("symbols below the diagonal", from_rate),
    ] {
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
    fn every_derivation_is_christoffel((spec, (q, qd, _)) in robot_and_state(1..=7)) {
        check(&spec, &q, &qd)?;
    }
}

/// A chain of `n` revolute joints with full inertias and a right angle every third joint.
fn chain(n: usize) -> RobotSpec {
    let mut text =
        String::from("name = \"chain\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n");
    for i in 0..n {
        let alpha = if i % 3 == 2 {
            "1.5707963267948966"
        } else {
            "0.0"
        };
        text += &format!(
            "[[link]]\na = 0.3\nd = {}\nalpha = {alpha}\nmass = 1.{i}\ncom = [-0.2, 0.01, 0.03]\n\
             inertia = [0.01, 0.02, 0.03, 0.001, 0.002, 0.003]\n",
            (i % 2) as f64 * 0.1
        );
    }
    RobotSpec::from_toml_str(&text).unwrap()
}

/// Up to `CHRISTOFFEL_MAX_JOINTS` the Coriolis matrix is first derived as the Christoffel form, the
/// recursive construction, the torques' Jacobian and the symbols of one triangle its alternatives,
/// and inverse dynamics is also assembled from `C`; past it the recursive construction is the only
/// derivation of `C` and inverse dynamics has no alternative. (The ids are hash-consed: deriving a
/// form again gives the same ones.)
#[test]
fn long_chains_derive_only_the_recursive_coriolis_matrix() {
    for n in [CHRISTOFFEL_MAX_JOINTS, CHRISTOFFEL_MAX_JOINTS + 1] {
        let mut model = Model::new(&chain(n));
        let derived = Method::CoriolisMatrix.derive(&mut model).unwrap().outputs;
        let alternatives = Method::CoriolisMatrix.alternatives(&mut model);
        let assembled = Method::InverseDynamics.alternatives(&mut model);
        let recursive = model.coriolis_matrix_recursive();
        if n <= CHRISTOFFEL_MAX_JOINTS {
            assert_eq!(derived, model.coriolis_matrix(), "{n} joints");
            let alternatives: Vec<Vec<Id>> = alternatives.into_iter().map(|d| d.outputs).collect();
            let from_torques = model.coriolis_matrix_from_torques();
            let from_rate = model.coriolis_matrix_from_rate();
            assert_eq!(
                alternatives,
                vec![recursive, from_torques, from_rate],
                "{n} joints"
            );
            assert_eq!(assembled.len(), 1, "{n} joints");
        } else {
            assert_eq!(derived, recursive, "{n} joints");
            assert!(alternatives.is_empty(), "{n} joints");
            assert!(assembled.is_empty(), "{n} joints");
        }
    }
}
