//! Both derivations of `∂τ/∂q̇`, the Newton–Euler pass differentiated in `q̇` and
//! `2 C + ∂F/∂q̇`, each evaluated on the graph whether or not the emitter picks it, on random
//! arms (revolute and prismatic joints, both conventions, friction and armature on some
//! joints): each against the numeric model's central differences, which share no code with
//! the generator, and against each other; and forward dynamics' derivatives by each.
//!
//! The emitted code is checked against the numeric model too (dh-codegen's
//! `against_numeric`), but only in the derivation the emitter took; and the property
//! `(∂τ/∂q̇) q̇ = 2 C q̇ + F_v q̇` says little of the second, which is built from `C`.

use dh_model::arbitrary::robot_and_state;
use dh_model::nalgebra::DMatrix;
use dh_model::numeric::max_abs;
use dh_model::{NumericModel, RobotSpec};
use proptest::prelude::*;

use crate::derivation::Model;
use crate::graph::{Id, Var, VarKind};

/// `ids` as `count` row-major n × n matrices at `(q, q̇, q̈ or τ)`.
fn evaluate(model: &Model, ids: &[Id], state: [&[f64]; 3], count: usize) -> Vec<DMatrix<f64>> {
    let n = state[0].len();
    let values = model.graph.evaluate(ids, &|v: Var| match v.kind {
        VarKind::Q => state[0][v.index],
        VarKind::Qd => state[1][v.index],
        VarKind::Qdd | VarKind::Tau => state[2][v.index],
        _ => f64::NAN,
    });
    (0..count)
        .map(|k| DMatrix::from_row_slice(n, n, &values[k * n * n..(k + 1) * n * n]))
        .collect()
}

fn check(spec: &RobotSpec, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<(), TestCaseError> {
    let numeric = NumericModel::new(spec).unwrap();
    let speed = qd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
    let viscous = spec.links.iter().fold(0.0_f64, |a, l| a.max(l.viscous));
    let scale = max_abs(&numeric.mass_matrix(q)).max(1.0) * speed + viscous;
    let (_, want) = numeric.inverse_dynamics_derivatives(q, qd, qdd);
    let mut model = Model::new(spec);
    let by_pass = model.inverse_dynamics_derivatives(false);
    let by_coriolis = model.inverse_dynamics_derivatives(true);
    let n = q.len();
    prop_assert_eq!(
        &by_pass[..n * n],
        &by_coriolis[..n * n],
        "∂τ/∂q is one derivation"
    );
    let pass = evaluate(&model, &by_pass, [q, qd, qdd], 2).remove(1);
    let twice_c = evaluate(&model, &by_coriolis, [q, qd, qdd], 2).remove(1);
    for (name, got) in [("the pass in q̇", &pass), ("2 C + ∂F/∂q̇", &twice_c)] {
        let err = max_abs(&(got - &want));
        prop_assert!(
            err <= 1e-9 * scale,
            "∂τ/∂q̇ by {name} off by {err:e}\n got {got}\nwant {want}"
        );
    }
    let apart = max_abs(&(&pass - &twice_c));
    prop_assert!(apart <= 1e-12 * scale, "the two ∂τ/∂q̇ differ by {apart:e}");

    // Forward dynamics' derivatives by each, at the torques of (q, q̇, q̈): the same to the
    // rounding `M⁻¹` magnifies, where `M` is far enough from singular to compare.
    let tau = numeric.inverse_dynamics(q, qd, qdd);
    let m = numeric.mass_matrix(q);
    let eig = m.clone().symmetric_eigenvalues();
    if eig.min() <= 1e-6 * eig.max() {
        return Ok(());
    }
    let magnification = eig.max() / eig.min() / eig.min();
    let (Some(a), Some(b)) = (
        model.forward_dynamics_derivatives(false),
        model.forward_dynamics_derivatives(true),
    ) else {
        return Err(TestCaseError::fail(
            "forward dynamics' derivatives not derived",
        ));
    };
    let a = evaluate(&model, &a.outputs, [q, qd, tau.as_slice()], 2).remove(1);
    let b = evaluate(&model, &b.outputs, [q, qd, tau.as_slice()], 2).remove(1);
    let apart = max_abs(&(&a - &b));
    prop_assert!(
        apart <= 1e-12 * magnification * scale,
        "the two ∂q̈/∂q̇ differ by {apart:e}"
    );
    // And each is `−M⁻¹ ∂τ/∂q̇` of the numeric model's differences.
    let want_fd = -(m.clone().try_inverse().unwrap() * &want);
    let err = max_abs(&(&b - &want_fd));
    prop_assert!(
        err <= 1e-9 * magnification * scale,
        "∂q̈/∂q̇ by 2 C off by {err:e}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn both_velocity_jacobians_match_the_numeric_model((spec, (q, qd, qdd)) in robot_and_state(1..=6)) {
        check(&spec, &q, &qd, &qdd)?;
    }
}
