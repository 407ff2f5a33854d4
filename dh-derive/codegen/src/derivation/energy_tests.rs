//! Both derivations of the kinetic energy and both gradients of the potential energy, each
//! evaluated on the graph whether or not the emitter picks it, on random arms (revolute and
//! prismatic joints, both conventions, rotors, a base and a tool): against the numeric model's
//! energy (each link's from its centre of mass's velocity by its Jacobian, and the rotors') and
//! its gravity torques (a Newton–Euler pass at rest), which share no code with the generator.

use dh_model::NumericModel;
use dh_model::arbitrary::robot_and_state;
use proptest::prelude::*;

use crate::derivation::Model;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn both_kinetic_energies_are_the_numeric_models(
        (spec, (q, qd, _)) in robot_and_state(1..=7)
    ) {
        let want = NumericModel::new(&spec).unwrap().kinetic_energy(&q, &qd);
        let mut model = Model::new(&spec);
        let links = model.kinetic_energy();
        let regrouped = model.kinetic_energy_regrouped();
        let values = model.values_at(&[links, regrouped], &q, &qd);
        // T is a sum of positive terms: its own size is its scale.
        let scale = want.abs().max(1e-12);
        for (name, got) in [("the spec's parameters", values[0]), ("regrouped", values[1])] {
            prop_assert!(
                (got - want).abs() <= 1e-12 * scale,
                "{name}: T = {got:e}, want {want:e}"
            );
        }
    }

    /// Both gradients of the potential energy (the spec's parameters and the regrouped ones)
    /// against the numeric model's gravity torques (a Newton–Euler pass at rest).
    #[test]
    fn both_potential_gradients_are_the_gravity_torques(
        (spec, (q, qd, _)) in robot_and_state(1..=7)
    ) {
        let numeric = NumericModel::new(&spec).unwrap();
        let want = numeric.gravity_torques(&q);
        let scale = dh_model::numeric::max_abs(&numeric.mass_matrix(&q)).max(1.0) * 10.0;
        let mut model = Model::new(&spec);
        let own = model.gravity_from_potential();
        let regrouped = model.gravity_from_regrouped_potential();
        for (name, ids) in [("the spec's parameters", own), ("regrouped", regrouped)] {
            let got = model.values_at(&ids, &q, &qd);
            for (g, w) in got.iter().zip(want.iter()) {
                prop_assert!((g - w).abs() <= 1e-10 * scale, "{name}: G = {got:?}, want {want}");
            }
        }
    }
}
