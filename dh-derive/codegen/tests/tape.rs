//! The flattened tape against the graph walk it flattens: bit for bit, every method, random
//! robots and states (the robots have motors, friction and base parameters where drawn), and
//! the closed-form inverse kinematics of the bundled arms that have one.

use dh_codegen::{Method, SymbolicModel};
use dh_model::arbitrary::robot_and_state;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn tape_equals_graph_walk((spec, (q, qd, qdd)) in robot_and_state(1..=6)) {
        let model = SymbolicModel::new(&spec).unwrap();
        let b = model.generated().base_parameters().map_or(0, |b| b.columns.len());
        let base: Vec<f64> = (0..b).map(|k| 0.3 + 0.1 * k as f64).collect();
        for method in Method::ALL {
            // Without base parameters their methods are not emitted, nor a closed form
            // without its structure (which random arms do not have).
            if !model.generated().has(method) {
                continue;
            }
            let count = method.inputs().len();
            // The `_with` methods take the base parameters last.
            let takes_base = method.name().ends_with("_with");
            let inputs: Vec<&[f64]> = (0..count)
                .map(|k| match k {
                    _ if takes_base && k + 1 == count => base.as_slice(),
                    0 => q.as_slice(),
                    1 => qd.as_slice(),
                    _ => qdd.as_slice(),
                })
                .collect();
            let tape = model.tape(method);
            let mut scratch = tape.scratch();
            let mut got = vec![0.0; tape.outputs()];
            tape.evaluate(&inputs, &mut scratch, &mut got);
            let want = model.evaluate(method, &inputs);
            // The walk appends each guard's value and floor after the outputs: one guard
            // per pivot of M's factors where forward dynamics is computed at all.
            let guarded = matches!(
                method,
                Method::ForwardDynamics | Method::ForwardDynamicsDerivatives
            );
            let guards = if guarded && !want.is_empty() { spec.dof() } else { 0 };
            prop_assert_eq!(
                got.len() + 2 * guards,
                want.len(),
                "{}: values written",
                method.name()
            );
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                prop_assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "{}: output {k}: tape {g:e}, graph {w:e}", method.name()
                );
            }
            // And twice on the same scratch gives the same (no state carried over).
            let mut again = vec![0.0; tape.outputs()];
            tape.evaluate(&inputs, &mut scratch, &mut again);
            prop_assert_eq!(got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                again.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
        }
    }
}

/// The closed forms, which random arms do not have: the bundled Puma's and paper arm's, at
/// the poses of a few joint vectors, every branch's signs.
#[test]
fn closed_form_tapes_equal_graph_walks() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../generated/robots/");
    for (file, methods) in [
        (
            "puma560.toml",
            [Method::ClosedFormIk, Method::ClosedFormIkBranch],
        ),
        (
            "paper-2r.toml",
            [
                Method::ClosedFormPositionIk,
                Method::ClosedFormPositionIkBranch,
            ],
        ),
    ] {
        let spec = dh_model::RobotSpec::from_toml_file(format!("{root}{file}")).unwrap();
        let model = SymbolicModel::new(&spec).unwrap();
        let numeric = dh_model::NumericModel::new(&spec).unwrap();
        for k in 0..8 {
            let q: Vec<f64> = (0..spec.dof())
                .map(|i| (0.7 * (k * 7 + i) as f64).sin() * 3.0)
                .collect();
            let pose = numeric.forward_kinematics(&q);
            let target: Vec<f64> = if spec.dof() == 2 {
                pose.fixed_view::<3, 1>(0, 3).iter().copied().collect()
            } else {
                pose.as_slice().to_vec()
            };
            let signs: Vec<f64> = (0..3)
                .map(|bit| if (k >> bit) & 1 == 0 { 1.0 } else { -1.0 })
                .collect();
            for method in methods {
                assert!(model.generated().has(method), "{file}: {}", method.name());
                let inputs: Vec<&[f64]> = if method.inputs().len() == 2 {
                    vec![&target, &signs]
                } else {
                    vec![&target]
                };
                let tape = model.tape(method);
                let mut scratch = tape.scratch();
                let mut got = vec![0.0; tape.outputs()];
                tape.evaluate(&inputs, &mut scratch, &mut got);
                let want = model.evaluate(method, &inputs);
                assert_eq!(
                    got.len(),
                    want.len(),
                    "{file} {}: values written",
                    method.name()
                );
                for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                    assert!(
                        g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                        "{file} {}: output {i}: tape {g:e}, graph {w:e}",
                        method.name()
                    );
                }
            }
        }
    }
}
