//! The flattened tape against the graph walk it flattens: bit for bit, every method, random
//! robots and states (the robots have motors, friction and base parameters where drawn).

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
            // The walk appends each guard's value and floor after the outputs.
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
