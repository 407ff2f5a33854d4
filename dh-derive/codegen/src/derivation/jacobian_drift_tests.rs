//! The three derivations of `J̇ q̇`, each evaluated on the graph whether or not the emitter picks
//! it, on random arms (revolute and prismatic joints, both conventions, a base and a tool):
//! against the numeric model's (the derivative of its own Jacobian times `q̇` along the
//! motion, by a five-point stencil, which shares no code with the generator) and against
//! each other, which are the same number by different algebra.

use dh_model::arbitrary::robot_and_state;
use dh_model::nalgebra::DVector;
use dh_model::numeric::max_abs;
use dh_model::{NumericModel, RobotSpec};
use proptest::prelude::*;

use crate::derivation::Model;
use crate::graph::Id;

/// `ids` at `(q, q̇)`.
fn evaluate(model: &Model, ids: &[Id], q: &[f64], qd: &[f64]) -> DVector<f64> {
    DVector::from_vec(model.values_at(ids, q, qd))
}

fn check(spec: &RobotSpec, q: &[f64], qd: &[f64]) -> Result<(), TestCaseError> {
    let numeric = NumericModel::new(spec).unwrap();
    let want = numeric.jacobian_drift(q, qd);
    // The drift's scale: |q̇|² times the arm's reach, at least one.
    let reach = max_abs(&numeric.jacobian(q)).max(1.0);
    let speed = qd.iter().map(|v| v * v).sum::<f64>().max(1.0);
    let scale = reach * speed;
    let mut model = Model::new(spec);
    let twist = model.jacobian_drift();
    let by_u = model.jacobian_drift_recursive(false);
    let by_cross_products = model.jacobian_drift_recursive(true);
    let twist = evaluate(&model, &twist, q, qd);
    let by_u = evaluate(&model, &by_u, q, qd);
    let by_cross_products = evaluate(&model, &by_cross_products, q, qd);
    for (name, got) in [
        ("the twist's derivative", &twist),
        ("the outward pass by U", &by_u),
        ("the outward pass by cross products", &by_cross_products),
    ] {
        let err = max_abs(&(got - &want));
        prop_assert!(
            err <= 1e-8 * scale,
            "{name}: J̇ q̇ off by {err:e}\n got {got}\nwant {want}"
        );
    }
    for other in [&by_u, &by_cross_products] {
        let apart = max_abs(&(&twist - other));
        prop_assert!(
            apart <= 1e-12 * scale,
            "the derivations differ by {apart:e}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn every_derivation_is_the_jacobians_rate_times_the_velocity(
        (spec, (q, qd, _)) in robot_and_state(1..=7)
    ) {
        check(&spec, &q, &qd)?;
    }
}
